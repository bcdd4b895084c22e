"""Planning and learning (Sutton & Barto chapter 8): the mazes, the agents, the runs."""

import numpy as np
import pytest

import rlnotes as rl
from rlnotes import planning
from rlnotes.learn.planning import (
    DynaQAgent,
    DynaQPlusAgent,
    PrioritizedSweepingAgent,
    dyna_q_runs,
    greedy_path_length,
    updates_until_optimal,
)


def shortest(maze) -> int:
    return greedy_path_length(rl.dp.value_iteration(maze).Q, maze)


# --- the mazes -------------------------------------------------------------------


def test_dyna_maze_shortest_path_is_14_steps():
    # S&B Example 8.1: "the shortest path ... 14 steps"; exact (value iteration).
    maze = rl.examples.dyna_maze()
    assert maze.layout.shape == (6, 9)
    assert maze.layout.start == (2, 0)
    assert len(maze.layout.walls) == 7
    assert shortest(maze) == 14
    V = rl.dp.value_iteration(maze).V
    assert V[maze.index((2, 0))] == pytest.approx(0.95**13, rel=1e-9)


def test_changing_mazes_shortest_paths():
    # Blocking maze: the short way (10 steps) closes, a longer one (16) opens;
    # shortcut maze: the reverse. Exact.
    blocking = [shortest(rl.examples.blocking_maze(c)) for c in (False, True)]
    shortcut = [shortest(rl.examples.shortcut_maze(c)) for c in (False, True)]
    assert blocking == [10, 16]
    assert shortcut == [16, 10]


def test_changing_maze_rejects_non_bool():
    with pytest.raises(TypeError, match="changed must be a bool"):
        rl.examples.blocking_maze("yes")


# --- the agents ------------------------------------------------------------------


def transitions(seed=0, n=200):
    rng = np.random.default_rng(seed)
    s = 0
    for _ in range(n):
        a = int(rng.integers(2))
        s1 = min(max(s + (1 if a else -1), 0), 5)
        t = s1 == 5
        yield s, a, float(t), s1, bool(t)
        s = 0 if t else s1


def test_dyna_q_without_planning_is_q_learning():
    dyna = DynaQAgent(0.3, 0.9, n_actions=2, planning_steps=0, seed=1)
    q = rl.agents.QLearningAgent(0.3, 0.9, n_actions=2, seed=1)
    for tr in transitions():
        dyna.learn(*tr)
        q.learn(*tr)
    for s in range(6):
        assert np.array_equal(dyna.Q.peek(s), q.Q.peek(s))
    assert dyna.updates == dyna.steps == 200


def test_dyna_q_counts_and_model():
    agent = DynaQAgent(0.5, 0.9, n_actions=2, planning_steps=7, seed=0)
    for tr in transitions(n=50):
        agent.learn(*tr)
    assert agent.updates == 50 * 8
    assert agent.model[(4, 1)] == (1.0, 5, True)
    assert set(agent._seen) == {s for (s, _a) in agent.model}


def test_dyna_q_plus_bonus_grows_with_time_untried():
    agent = DynaQPlusAgent(1.0, 0.9, n_actions=2, planning_steps=0, kappa=0.1)
    for _ in range(9):
        agent.learn(0, 0, 0.0, 0, False)
    agent.learn(0, 1, 0.0, 1, False)
    r_old, _, _ = agent.simulated(0, 0)  # last tried one step ago
    r_new, _, _ = agent.simulated(0, 1)  # tried just now
    assert r_old == pytest.approx(0.1)
    assert r_new == 0.0
    assert agent.simulated(1, 0) == (pytest.approx(0.1 * np.sqrt(10)), 1, False)


def test_prioritized_sweeping_queue_holds_each_pair_once():
    agent = PrioritizedSweepingAgent(0.5, 0.9, n_actions=2, planning_steps=0)
    agent.learn(0, 1, 1.0, 1, True)
    agent.learn(0, 1, 1.0, 1, True)  # same pair again, same priority
    assert len(agent) == 1
    agent.plan(10)
    assert len(agent) == 0 and agent.updates == 1
    assert agent.Q[0][1] == 0.5


def test_agents_reject_bad_parameters():
    with pytest.raises(ValueError, match="planning_steps must be >= 0"):
        DynaQAgent(0.1, 0.9, n_actions=4, planning_steps=-1)
    with pytest.raises(TypeError, match="planning_steps must be an integer"):
        DynaQAgent(0.1, 0.9, n_actions=4, planning_steps=2.5)
    with pytest.raises(ValueError, match="kappa must be > 0"):
        DynaQPlusAgent(0.1, 0.9, n_actions=4, kappa=0)
    with pytest.raises(ValueError, match="theta must be > 0"):
        PrioritizedSweepingAgent(0.1, 0.9, n_actions=4, theta=-1.0)


def test_prioritized_sweeping_needs_fewer_updates_than_dyna_q():
    # S&B Example 8.4 (Figure "Prioritized sweeping on mazes"): on the Dyna maze
    # prioritized sweeping finds the optimal path with several times fewer updates
    # than Dyna-Q (n = 5). We measured medians of about 1 000 against 6 000 over
    # five seeds; the test asks for a factor of 2, well inside the spread.
    maze = rl.examples.dyna_maze()

    def median(cls):
        return np.median(
            [
                updates_until_optimal(
                    cls(0.5, 0.95, n_actions=4, planning_steps=5, seed=s), maze
                )
                for s in range(5)
            ]
        )

    assert 2 * median(PrioritizedSweepingAgent) < median(DynaQAgent)


def test_updates_until_optimal_rejects_plain_agents():
    with pytest.raises(TypeError, match="count its updates"):
        updates_until_optimal(object(), rl.examples.dyna_maze())


# --- the runs (S&B Figures 8.2, 8.5) ------------------------------------------------


@pytest.fixture(scope="module")
def figure_8_2():
    # S&B average 30 runs; 10 suffice for the qualitative claims below.
    return rl.experiments.figure_8_2(runs=10, episodes=20, seed=1)


def test_figure_8_2_planning_agents_learn_in_a_few_episodes(figure_8_2):
    # S&B: with n = 50 the agent "found the optimal path by the third episode"
    # (about 14 steps, plus epsilon-greedy detours: we see about 17). Tolerance:
    # episodes 3-20 average under 22 steps, and episode 2 under 80.
    steps = figure_8_2[50].mean(axis=0)
    assert steps[2:].mean() < 22
    assert steps[1] < 80
    assert steps[2:].min() >= 14  # no episode is shorter than the shortest path


def test_figure_8_2_no_planning_takes_far_longer(figure_8_2):
    # S&B: the nonplanning agent (n = 0) takes about 25 episodes to reach
    # (near-)optimal performance. Episodes 2-10 average hundreds of steps
    # (we see 300-600), at least 5 times those of n = 50, and n = 5 lies between.
    mean = {n: s[:, 1:10].mean() for n, s in figure_8_2.items()}
    assert mean[0] > 150
    assert mean[0] > 5 * mean[50]
    assert mean[50] < mean[5] < mean[0]


def test_runner_matches_the_agents():
    # The vectorised runs and DynaQAgent run the same algorithm: compare the mean
    # length of episodes 2-10 (n = 5, 12 runs each); the runs' spread (standard
    # error about 15 %) makes a factor of 1.6 a safe bound.
    maze = rl.examples.dyna_maze()
    runs = dyna_q_runs(maze, 12, planning_steps=5, episodes=10, seed=3).steps
    env = rl.envs.GridWorldEnv(maze)
    agent_steps = []
    for seed in range(12):
        agent = DynaQAgent(0.1, 0.95, n_actions=4, planning_steps=5, seed=seed)
        out = rl.run_episodes(agent, env, 10, seed=seed)
        agent_steps.append(out["steps"].to_numpy())
    a, b = np.mean(agent_steps, axis=0)[1:].mean(), runs[:, 1:].mean()
    assert 1 / 1.6 < a / b < 1.6


def test_figure_8_5_only_dyna_q_plus_finds_the_shortcut():
    # S&B Figure 8.5: after the shortcut opens, Dyna-Q keeps the long way (its
    # greedy path stays 16 or more steps in every run) while Dyna-Q+ finds the
    # 10-step one and earns reward faster. Fixed seed, 3 runs, n = 10 (see the chapter).
    out = rl.experiments.figure_8_5(runs=3, planning_steps=10, seed=0)
    after = rl.examples.shortcut_maze(changed=True)
    assert (out["Dyna-Q"].path_lengths(after) >= 16).all()
    late = {k: v.rewards[:, -1500:].sum(axis=1).mean() for k, v in out.items()}
    # Long way: at best 1500 / 16 = 94 rewards; the shortcut allows 150.
    assert late["Dyna-Q"] < 94
    assert late["Dyna-Q+"] > 1.2 * late["Dyna-Q"]


def test_runner_bad_input():
    maze = rl.examples.dyna_maze()
    with pytest.raises(ValueError, match="exactly one of episodes and steps"):
        dyna_q_runs(maze, 2, planning_steps=1)
    with pytest.raises(ValueError, match="change_at must be 1 increasing"):
        dyna_q_runs((maze, maze), 2, planning_steps=1, steps=10, change_at=())
    with pytest.raises(TypeError, match="GridMDP"):
        dyna_q_runs(rl.examples.student_mdp(), 2, planning_steps=1, steps=5)
    with pytest.raises(ValueError, match="kappa must be >= 0"):
        dyna_q_runs(maze, 2, planning_steps=1, steps=5, kappa=-1.0)
    with pytest.raises(ValueError, match="same shape"):
        dyna_q_runs(
            (maze, rl.examples.blocking_maze()),
            2,
            planning_steps=1,
            steps=5,
            change_at=(2,),
        )


def test_value_iteration_needs_13_sweeps_on_the_dyna_maze():
    # The chapter's comparison (Example 8.4 figure): value iteration's greedy path
    # from S is optimal after 13 sweeps (values spread one cell per sweep and S is
    # 14 steps away), 13 x 46 x 4 = 2392 pair backups. Exact.
    maze = rl.examples.dyna_maze()
    lengths = [
        greedy_path_length(rl.dp.value_iteration(maze, max_sweeps=k).Q, maze)
        for k in (12, 13)
    ]
    assert lengths[0] > 14 and lengths[1] == 14
    assert 13 * int((~maze.terminal).sum()) * maze.n_actions == 2392


def _play_changing(agent, mazes, steps, change):
    """``agent`` on ``mazes[0]``, switched to ``mazes[1]`` after ``change`` real
    steps (an agent standing in a new wall walks out with the old moves)."""
    tables = [planning._deterministic(m) for m in mazes]
    s, rewards = mazes[0].layout.start, np.zeros(steps)
    for k in range(steps):
        phase = int(k >= change)
        if s not in mazes[phase].states:
            phase = 0
        m, (nxt, rew, term) = mazes[phase], tables[phase]
        i = m.index(s)
        a = agent.predict(s)
        j = int(nxt[i, a])
        s1, r, done = m.states[j], float(rew[i, a]), bool(term[j])
        agent.learn(s, a, r, s1, done)
        rewards[k] = r
        s = m.layout.start if done else s1
    return rewards


def test_runner_matches_the_agents_on_the_blocking_maze():
    # The chapter says the runs of Figure 8.4 are the agents' algorithm, so that
    # Dyna-Q's slow recovery is Dyna-Q's. Compare the mean total reward of 2000
    # steps (change at 1000; alpha 1, n = 10), 16 runs each, for Dyna-Q and
    # Dyna-Q+. Single runs differ by tens of rewards (standard error of a mean of
    # 16 about 10 %); a factor of 1.4 is a safe bound.
    mazes = (rl.examples.blocking_maze(), rl.examples.blocking_maze(changed=True))
    for kappa in (0.0, 1e-4):
        out = dyna_q_runs(
            mazes,
            16,
            planning_steps=10,
            steps=2000,
            change_at=(1000,),
            alpha=1.0,
            kappa=kappa,
            seed=4,
        )
        totals = []
        for seed in range(16):
            if kappa:
                agent = DynaQPlusAgent(
                    1.0, 0.95, n_actions=4, planning_steps=10, kappa=kappa, seed=seed
                )
            else:
                agent = DynaQAgent(1.0, 0.95, n_actions=4, planning_steps=10, seed=seed)
            totals.append(_play_changing(agent, mazes, 2000, 1000).sum())
        a, b = np.mean(totals), out.rewards.sum(axis=1).mean()
        assert 1 / 1.4 < a / b < 1.4, (kappa, a, b)


def test_figure_8_4_dyna_q_plus_recovers_more_often():
    # The chapter's Figure 8.4 (100 runs, seed 0): 2000 steps after the change
    # most Dyna-Q+ greedy paths take the new 16-step path (printed: 78 of 100),
    # fewer than half of Dyna-Q's (printed: 39), and Dyna-Q+ ends with more reward.
    out = rl.experiments.figure_8_4(runs=100, seed=0)
    after = rl.examples.blocking_maze(changed=True)
    found = {k: int((v.path_lengths(after) <= 16).sum()) for k, v in out.items()}
    assert found == {"Dyna-Q": 39, "Dyna-Q+": 78}
    total = {k: v.rewards.sum(axis=1).mean() for k, v in out.items()}
    assert total["Dyna-Q+"] > 1.5 * total["Dyna-Q"]


def test_dyna_q_runs_takes_planning_steps_and_kappa_per_run():
    maze = rl.examples.dyna_maze()
    one = planning.dyna_q_runs(maze, 3, planning_steps=5, episodes=4, seed=2)
    each = planning.dyna_q_runs(maze, 3, planning_steps=[5, 5, 5], episodes=4, seed=2)
    assert np.array_equal(one.steps, each.steps) and np.array_equal(one.Q, each.Q)
    mixed = planning.dyna_q_runs(
        maze, 2, planning_steps=[0, 50], kappa=[0.0, 1e-3], episodes=4, seed=2
    )
    assert mixed.steps.shape == (2, 4)
    with pytest.raises(ValueError, match=r"planning_steps must be one value or one"):
        planning.dyna_q_runs(maze, 3, planning_steps=[5, 5], episodes=4)
    with pytest.raises(ValueError, match=r"kappa must be >= 0"):
        planning.dyna_q_runs(maze, 2, planning_steps=5, kappa=[0.0, -1.0], episodes=4)
