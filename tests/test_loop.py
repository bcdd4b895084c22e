"""run_episodes: the record it returns, truncation, evaluation and seeding."""

import inspect
import re
import warnings

import gymnasium as gym
import numpy as np
import pandas as pd
import pytest

import rlnotes as rl
from rlnotes import agents as A
from rlnotes.learn.loop import Transition, rollout

RIGHT = 1  # in the random walk


class Scripted:
    """The assignment's template agent, without ``end_episode``: a fixed action."""

    def __init__(self, action):
        self.action, self.seen = action, []

    def predict(self, s):
        return self.action

    def learn(self, s, a, r, s1, t):
        self.seen.append((s, a, r, s1, t))


class Counting(A.SarsaAgent):
    """SARSA that records when ``end_episode`` is called."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.ends = 0

    def end_episode(self):
        self.ends += 1
        super().end_episode()


def test_columns_dtypes_and_values():
    env = gym.make("rlnotes/RandomWalk-v0")
    agent = Scripted(RIGHT)
    frame = rl.run_episodes(agent, env, 3)
    assert list(frame.columns) == [
        "episode",
        "steps",
        "return",
        "terminated",
        "truncated",
    ]
    assert frame.dtypes.to_dict() == {
        "episode": np.dtype("int64"),
        "steps": np.dtype("int64"),
        "return": np.dtype("float64"),
        "terminated": np.dtype("bool"),
        "truncated": np.dtype("bool"),
    }
    assert frame.to_dict("list") == {
        "episode": [0, 1, 2],
        "steps": [3, 3, 3],  # C -> D -> E -> right end
        "return": [1.0, 1.0, 1.0],
        "terminated": [True, True, True],
        "truncated": [False, False, False],
    }
    assert agent.seen[:3] == [
        (3, 1, 0.0, 4, False),
        (4, 1, 0.0, 5, False),
        (5, 1, 1.0, 6, True),
    ]


def test_return_is_the_undiscounted_sum_on_the_cliff():
    env = gym.make("CliffWalking-v1")
    agent = A.QLearningAgent(0.5, 1.0, n_actions=4, epsilon=1.0, seed=0)
    frame = rl.run_episodes(agent, env, 5, seed=0)
    # -1 per step, -100 (instead of -1) per fall into the cliff
    falls = (-frame["return"] - frame["steps"]) / 99
    assert np.allclose(falls, np.round(falls)) and frame["terminated"].all()


def test_max_steps_truncates_and_ends_the_episode():
    env = gym.make("CliffWalking-v1")
    agent = Counting(0.5, 1.0, n_actions=4, epsilon=1.0, seed=0)
    frame = rl.run_episodes(agent, env, 4, max_steps=10, seed=0)
    assert (frame["steps"] == 10).all() and frame["truncated"].all()
    assert not frame["terminated"].any()
    assert agent.ends == 4 and agent.episode == 4
    assert agent._pending is None  # the next action chosen in learn was dropped


def test_time_limit_truncation_from_the_environment():
    env = gym.make("CliffWalking-v1", max_episode_steps=7)
    agent = Counting(0.5, 1.0, n_actions=4, epsilon=1.0, seed=0)
    frame = rl.run_episodes(agent, env, 3)
    assert (frame["steps"] == 7).all() and frame["truncated"].all()
    assert agent.ends == 3


def test_truncated_step_bootstraps_terminal_step_does_not():
    env = gym.make("rlnotes/RandomWalk-v0")
    agent = A.QLearningAgent(1.0, 1.0, n_actions=2, epsilon=0.0, seed=0)
    agent.Q[3] = [0.0, 1.0]  # go right from C
    agent.Q[4] = [0.0, 0.25]
    frame = rl.run_episodes(agent, env, 1, max_steps=1)  # C -> D, then time is up
    assert frame["truncated"][0] and not frame["terminated"][0]
    assert agent.Q[3][1] == 0.25  # lr = 1: Q(C, right) = 0 + max Q(D)
    agent.Q[5] = [0.0, 1.0]
    agent.Q[6] = [5.0, 5.0]  # never used: the right end is terminal
    agent.Q[4] = [0.0, 1.0]
    rl.run_episodes(agent, env, 1)
    assert agent.Q[5][1] == 1.0


def test_episodes_ending_on_the_last_allowed_step_are_terminated_not_truncated():
    env = gym.make("rlnotes/RandomWalk-v0")
    frame = rl.run_episodes(Scripted(RIGHT), env, 2, max_steps=3)
    assert frame["terminated"].all() and not frame["truncated"].any()


def test_learn_false_changes_nothing():
    env = gym.make("rlnotes/Maze-5x5-v0")
    agent = A.SarsaLambdaAgent(0.5, 0.95, n_actions=4, epsilon=0.2, seed=0)
    rl.run_episodes(agent, env, 20, seed=0)
    snapshot = {s: q.copy() for s, q in agent.Q.items()}
    episode = agent.episode
    frame = rl.run_episodes(agent, env, 5, learn=False)
    assert len(frame) == 5
    assert agent.Q.keys() == snapshot.keys()
    for s, q in snapshot.items():
        np.testing.assert_array_equal(agent.Q[s], q)
    assert agent.episode == episode and agent.E == {}


def test_seeds_make_runs_reproducible():
    def run(agent_seed, env_seed):
        env = gym.make("rlnotes/GridWorld4x3-v0")  # slippery: the env's RNG matters
        agent = A.QLearningAgent(0.5, 1.0, n_actions=4, seed=agent_seed)
        return rl.run_episodes(agent, env, 30, seed=env_seed)

    pd.testing.assert_frame_equal(run(1, 2), run(1, 2))
    assert not run(1, 2).equals(run(3, 2))
    assert not run(1, 2).equals(run(1, 4))


def test_seed_resets_the_environment_on_the_first_episode_only():
    env = gym.make("rlnotes/GridWorld4x3-v0")
    frame = rl.run_episodes(Scripted(0), env, 8, seed=5)  # always "up", slipping
    assert frame[["steps", "return"]].drop_duplicates().shape[0] > 1
    manual = [
        len(list(rollout(env, lambda s: 0, seed=5 if i == 0 else None)))
        for i in range(8)
    ]
    assert manual == frame["steps"].tolist()
    pd.testing.assert_frame_equal(rl.run_episodes(Scripted(0), env, 8, seed=5), frame)


def test_rollout_is_lazy():
    env = gym.make("rlnotes/RandomWalk-v0")
    actions = []
    steps = rollout(env, lambda s: actions.append(s) or RIGHT, seed=0)
    first = next(steps)
    assert first == Transition(3, RIGHT, 0.0, 4, False, False) and actions == [3]
    assert [t.s for t in steps] == [4, 5] and actions == [3, 4, 5]


def test_progress_bar_is_tqdm_and_off_by_default(capsys):
    env = gym.make("rlnotes/RandomWalk-v0")
    rl.run_episodes(Scripted(RIGHT), env, 3, progress=True)
    err = capsys.readouterr().err
    assert "episodes: 100%" in err and "3/3" in err  # tqdm's bar, on stderr
    rl.run_episodes(Scripted(RIGHT), env, 3)
    assert capsys.readouterr() == ("", "")


def test_zero_episodes_give_an_empty_frame():
    env = gym.make("rlnotes/RandomWalk-v0")
    frame = rl.run_episodes(Scripted(RIGHT), env, 0)
    assert len(frame) == 0 and list(frame.columns)[:2] == ["episode", "steps"]


def test_bad_arguments():
    env = gym.make("rlnotes/RandomWalk-v0")
    with pytest.raises(ValueError, match="episodes must be >= 0"):
        rl.run_episodes(Scripted(RIGHT), env, -1)
    with pytest.raises(TypeError, match="episodes must be an integer"):
        rl.run_episodes(Scripted(RIGHT), env, 2.0)
    with pytest.raises(ValueError, match="max_steps must be >= 1"):
        rl.run_episodes(Scripted(RIGHT), env, 1, max_steps=0)
    with pytest.raises(TypeError, match=r"agent must have predict\(s\) and learn"):
        rl.run_episodes(object(), env, 1)


# -- nothing hangs: the default episode limit ------------------------------------------
def cycle_env():
    """An MDPEnv of a two-state cycle with no terminal state: it never terminates."""
    P = np.array([[[0.0, 1.0]], [[1.0, 0.0]]])  # one action: swap states
    return rl.envs.MDPEnv(rl.MDP(P, np.full((2, 1), -1.0), 0.9))


def test_run_episodes_ends_a_never_terminating_episode_with_a_warning():
    env = cycle_env()
    agent = A.QLearningAgent(0.5, 0.9, n_actions=1, seed=0)
    with pytest.warns(
        rl.loop.EpisodeLimitWarning,
        match=r"run_episodes: 2 of 2 episodes did not terminate within "
        r"max_steps=10000 steps and were truncated",
    ):
        frame = rl.run_episodes(agent, env, 2)
    assert frame["steps"].tolist() == [rl.loop.MAX_STEPS] * 2
    assert frame["truncated"].all() and not frame["terminated"].any()
    assert agent.episode == 2  # end_episode() was called after each cut


def test_a_limit_chosen_by_the_caller_or_the_environment_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any warning fails the test
        frame = rl.run_episodes(Scripted(0), cycle_env(), 3, max_steps=5)
        assert (frame["steps"] == 5).all() and frame["truncated"].all()
        limited = gym.make("CliffWalking-v1", max_episode_steps=20)
        frame = rl.run_episodes(Scripted(0), limited, 2)  # "up" for ever
        assert (frame["steps"] == 20).all() and frame["truncated"].all()
        # max_steps=None: no limit, as before (this episode terminates)
        walk = gym.make("rlnotes/RandomWalk-v0")
        assert (
            rl.run_episodes(Scripted(RIGHT), walk, 1, max_steps=None)["steps"][0] == 3
        )


def test_every_registered_id_has_a_step_limit():
    for env_id, (_, limit) in rl.envs.ENV_IDS.items():
        assert isinstance(limit, int) and limit >= 200, env_id
        assert gym.spec(env_id).max_episode_steps == limit
        assert gym.make(env_id).spec.max_episode_steps == limit


def test_a_greedy_agent_stuck_against_a_wall_is_cut_by_the_time_limit():
    # Q-learning with epsilon 0 and pessimistic Q = -5 in the maze: the lecture's
    # agent that walks into the wall for ever (chapter 7); the env's limit ends it.
    maze = gym.make("rlnotes/Maze-5x5-v0")
    agent = A.QLearningAgent(0.99, 0.95, n_actions=4, epsilon=0.0, initial_value=-5.0)
    frame = rl.run_episodes(agent, maze, 3, seed=0)
    assert (frame["steps"] == 200).all() and frame["truncated"].all()


# -- what an env and an agent must have; the limit warning's line; progress ------------


class ResetOnly:
    def reset(self, seed=None):
        return 0, {}


class StepOnly:
    def step(self, action):
        return 0, 0.0, True, False, {}


@pytest.mark.parametrize("env", [object(), ResetOnly(), StepOnly(), None])
def test_run_episodes_names_an_env_without_reset_and_step(env):
    with pytest.raises(TypeError, match=r"env must be a gymnasium environment"):
        rl.run_episodes(Scripted(RIGHT), env, 1)


def test_run_episodes_takes_any_env_with_reset_and_step():
    class Both(ResetOnly, StepOnly):
        pass

    frame = rl.run_episodes(Scripted(0), Both(), 2)
    assert frame["steps"].tolist() == [1, 1] and frame["terminated"].all()
    walk = gym.make("rlnotes/RandomWalk-v0")
    assert rl.run_episodes(Scripted(RIGHT), walk, 1)["steps"][0] == 3


def test_the_default_limit_is_the_documented_10_000_steps():
    assert rl.loop.MAX_STEPS == 10_000
    for fn in (rl.run_episodes, rl.mc.mc_prediction, rl.td.td0_prediction):
        assert inspect.signature(fn).parameters["max_steps"].default == 10_000


@pytest.mark.parametrize(
    "call",
    [
        lambda env: rl.run_episodes(
            rl.agents.QLearningAgent(0.5, 0.9, n_actions=1), env, 1
        ),
        lambda env: rl.mc.mc_prediction(env, [[1.0], [1.0]], 1, gamma=0.9),
        lambda env: rl.td.td0_prediction(env, [[1.0], [1.0]], 1, alpha=0.1, gamma=0.9),
        lambda env: rl.td.n_step_td_prediction(
            env, [[1.0], [1.0]], 1, n=2, alpha=0.1, gamma=0.9
        ),
        lambda env: rl.td.td_lambda_prediction(
            env, [[1.0], [1.0]], 1, lam=0.5, alpha=0.1, gamma=0.9
        ),
    ],
)
def test_the_limit_warning_points_at_the_callers_line(call):
    """stacklevel: the warning names the line that called run_episodes (or the
    prediction method), here this file, not rlnotes' internals."""
    with pytest.warns(rl.loop.EpisodeLimitWarning) as record:
        call(cycle_env())
    assert len(record) == 1 and record[0].filename == __file__
    # The line of the call itself (inside the lambda), not the test's line below.
    code = call.__code__
    assert code.co_firstlineno <= record[0].lineno <= code.co_firstlineno + 2


def test_the_progress_bar_counts_episodes(capsys):
    env = gym.make("rlnotes/RandomWalk-v0")
    rl.run_episodes(Scripted(RIGHT), env, 2, progress=True)
    err = capsys.readouterr().err
    assert "episodes: 100%" in err and "2/2 [" in err
    assert re.search(r"episode/s|s/episode", err)  # the unit, whatever the rate


class PredictOnly:
    def predict(self, s):
        return RIGHT


class LearnOnly:
    def learn(self, s, a, r, s1, t):
        pass


@pytest.mark.parametrize("agent", [PredictOnly(), LearnOnly()], ids=type)
def test_an_agent_needs_both_predict_and_learn(agent):
    """An agent missing either method is refused before any episode runs."""
    env = gym.make("rlnotes/RandomWalk-v0")
    with pytest.raises(TypeError, match=r"^agent must have predict\(s\) and learn"):
        rl.run_episodes(agent, env, 1)
