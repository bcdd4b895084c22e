"""MC and TD(0) prediction: exact updates, the random walk (S&B Example 6.2), the
exact values of dynamic programming, many runs at once (runs=), and what they refuse."""

import warnings
from itertools import pairwise

import gymnasium as gym
import numpy as np
import pytest
import scipy.sparse

import rlnotes as rl
from rlnotes import td
from rlnotes.learn.mc import mc_prediction
from rlnotes.learn.td import td0_prediction
from rlnotes.mdp.returns import returns

TRUE = np.arange(1, 6) / 6  # A..E
UNIFORM = np.full((7, 2), 0.5)


@pytest.fixture
def walk():
    return gym.make("rlnotes/RandomWalk-v0")


def scripted(actions):
    """A policy playing ``actions`` in order, whatever the state."""
    it = iter(actions)
    return lambda s, rng: next(it)


def rms(H):
    return np.sqrt(((H[:, 1:6] - TRUE) ** 2).mean(axis=1))


# -- exact updates on scripted episodes ---------------------------------------------
def test_mc_first_visit_and_every_visit_returns(walk):
    # C -> D -> C -> D -> E -> right end: returns 0.9^4 .. 1 with gamma 0.9
    path = [1, 0, 1, 1, 1]
    first = mc_prediction(walk, scripted(path), 1, first_visit=True, gamma=0.9)
    every = mc_prediction(walk, scripted(path), 1, first_visit=False, gamma=0.9)
    np.testing.assert_allclose(first, [0, 0, 0, 0.9**4, 0.9**3, 1.0, 0])
    np.testing.assert_allclose(
        every, [0, 0, 0, (0.9**4 + 0.9**2) / 2, (0.9**3 + 0.9) / 2, 1.0, 0]
    )


def test_mc_sample_means_and_constant_alpha(walk):
    # episode 1 ends right (return 1 from C), episode 2 ends left (return 0)
    path = [1, 1, 1, 0, 0, 0]
    means = mc_prediction(walk, scripted(path), 2, gamma=1.0, V0=0.5)
    assert means[3] == 0.5 and means[4] == 1.0 and means[2] == 0.0
    constant = mc_prediction(walk, scripted(path), 2, alpha=0.1, gamma=1.0, V0=0.5)
    assert constant[3] == pytest.approx(0.5 + 0.1 * 0.5 - 0.1 * (0.55))


def test_td0_one_episode_by_hand(walk):
    V = td0_prediction(walk, scripted([1, 1, 1]), 1, alpha=0.5, gamma=1.0, V0=0.5)
    # C: 0.5 + 0.5 (0 + 0.5 - 0.5); D likewise; E: 0.5 + 0.5 (1 + 0 - 0.5)
    np.testing.assert_allclose(V, [0.5, 0.5, 0.5, 0.5, 0.5, 0.75, 0.0])


def test_history_rows_are_the_estimates_after_each_episode(walk):
    for method, args in (
        (mc_prediction, dict(gamma=1.0)),
        (td0_prediction, dict(alpha=0.1, gamma=1.0)),
    ):
        H = method(walk, UNIFORM, 20, **args, seed=3, history=True)
        V = method(walk, UNIFORM, 20, **args, seed=3)
        assert H.shape == (20, 7)
        np.testing.assert_array_equal(H[-1], V)
        assert not np.array_equal(H[0], H[-1])


def test_callable_and_array_policies_reproducible(walk):
    pi = lambda s, rng: int(rng.integers(2))  # noqa: E731
    a = td0_prediction(walk, pi, 50, alpha=0.1, gamma=1.0, seed=1)
    np.testing.assert_array_equal(
        a, td0_prediction(walk, pi, 50, alpha=0.1, gamma=1.0, seed=1)
    )
    assert not np.array_equal(
        a, td0_prediction(walk, pi, 50, alpha=0.1, gamma=1.0, seed=2)
    )
    always_right = np.tile([0.0, 1.0], (7, 1))
    V = mc_prediction(walk, always_right, 5, gamma=0.5, seed=0)
    np.testing.assert_allclose(V[3:6], [0.25, 0.5, 1.0])


def test_truncated_episodes_mc_skips_td_bootstraps(walk):
    V = mc_prediction(walk, UNIFORM, 10, gamma=1.0, seed=0, V0=0.5, max_steps=1)
    np.testing.assert_array_equal(V, np.full(7, 0.5))  # no complete episode
    V = td0_prediction(
        walk, scripted([1] * 10), 10, alpha=0.5, gamma=1.0, V0=0.5, max_steps=1
    )
    assert V[3] == 0.5  # bootstrapped from D: 0.5 + 0.5 (0 + 0.5 - 0.5)
    V = td0_prediction(
        walk, scripted([1] * 10), 10, alpha=0.5, gamma=0.5, V0=0.5, max_steps=1
    )
    # V(C) <- V(C) + 0.5 (0.5 * 0.5 - V(C)) = V(C) / 2 + 0.125, ten times from 0.5
    assert V[3] == pytest.approx(0.25 + 0.25 * 0.5**10)


# -- Sutton & Barto Example 6.2: the random walk --------------------------------------
def test_td_and_mc_converge_to_the_true_values(walk):
    td = td0_prediction(walk, UNIFORM, 1000, alpha=0.01, gamma=1.0, seed=0, V0=0.5)
    mc = mc_prediction(walk, UNIFORM, 1000, gamma=1.0, seed=0)
    assert np.abs(td[1:6] - TRUE).max() < 0.05
    assert np.abs(mc[1:6] - TRUE).max() < 0.05
    assert td[0] == td[6] == mc[0] == mc[6] == 0.0  # terminal ends


@pytest.fixture(scope="module")
def example_6_2():
    """RMS error over A..E after each episode, averaged over 100 runs (Figure 6.2).

    The 100 runs are played side by side from the walk's model (``runs=100``), from
    the same seed for every method, so all see the same episodes.
    """
    walk = gym.make("rlnotes/RandomWalk-v0")
    kw = dict(V0=0.5, history=True, runs=100)

    def curve(H):  # (runs, episodes, 7) -> mean RMS error after each episode
        return np.mean([rms(h) for h in H], axis=0)

    curves = {}
    for alpha in (0.05, 0.1, 0.15):
        curves["TD", alpha] = curve(
            td0_prediction(walk, UNIFORM, 100, alpha=alpha, gamma=1.0, seed=0, **kw)
        )
    for alpha in (0.01, 0.02, 0.03, 0.04):
        curves["MC", alpha] = curve(
            mc_prediction(
                walk,
                UNIFORM,
                100,
                first_visit=False,
                alpha=alpha,
                gamma=1.0,
                seed=0,
                **kw,
            )
        )
    return curves


def test_td_beats_mc_on_the_random_walk(example_6_2):
    td = {a: c for (m, a), c in example_6_2.items() if m == "TD"}
    mc = {a: c for (m, a), c in example_6_2.items() if m == "MC"}
    # every TD step size beats every MC step size, averaged over the 100 episodes ...
    assert max(c.mean() for c in td.values()) < min(c.mean() for c in mc.values())
    # ... and after the 100th episode
    assert max(c[-1] for c in td.values()) < min(c[-1] for c in mc.values())
    # the figure's end points: TD alpha 0.05 lowest, about 0.04; MC about 0.1
    assert td[0.05][-1] == pytest.approx(0.036, abs=0.01)
    assert all(0.07 < c[-1] < 0.12 for c in mc.values())


def test_errors_start_at_v0s_rms(example_6_2):
    v0_rms = np.sqrt(np.mean((0.5 - TRUE) ** 2))  # 0.2357
    for curve in example_6_2.values():
        assert curve[0] < v0_rms and curve[-1] < curve[0]


# -- many runs at once, sampled from the model (runs=) -------------------------------
def model_episodes(walk, runs, episodes, seed):
    """The state sequences (S_0 .. S_T) of each run's episodes, as runs= samples."""
    from rlnotes.learn._episodes import ModelRuns

    source = ModelRuns(walk, UNIFORM, runs, episodes, seed, rl.loop.MAX_STEPS)
    paths = [[] for _ in range(runs)]
    for _ in range(episodes):
        S, _, ok, last = source.arrays(False)
        for k in range(runs):
            T = int(ok[:, k].sum())  # every walk episode terminates
            paths[k].append([*S[:T, k].tolist(), int(last[k])])
    return paths


@pytest.mark.parametrize(
    "method, args",
    [
        (td0_prediction, dict(alpha=0.3, gamma=0.9)),
        (td.n_step_td_prediction, dict(n=3, alpha=0.3, gamma=0.9)),
        (td.n_step_td_prediction, dict(n=40, alpha=0.2, gamma=0.9)),  # all tails
        (td.td_lambda_prediction, dict(lam=0.7, alpha=0.2, gamma=0.9)),
        (
            td.td_lambda_prediction,
            dict(lam=0.7, alpha=0.2, gamma=0.9, traces="replacing"),
        ),
        (mc_prediction, dict(gamma=0.9, first_visit=True)),
        (mc_prediction, dict(gamma=0.9, first_visit=False, alpha=0.2)),
        (mc_prediction, dict(gamma=1.0, first_visit=False)),
    ],
)
def test_runs_are_the_one_run_estimator_on_the_model_episodes(walk, method, args):
    # each row of runs= is exactly what one run stepping the env computes from the
    # same episodes, replayed through the env by their actions
    H = method(walk, UNIFORM, episodes=6, seed=4, V0=0.5, history=True, runs=5, **args)
    assert H.shape == (5, 6, 7)
    paths = model_episodes(walk, 5, 6, 4)
    for k in range(5):
        assert all(p[0] == 3 for p in paths[k])  # every episode starts in C
        actions = [int(b > a) for p in paths[k] for a, b in pairwise(p)]
        one = method(walk, scripted(actions), episodes=6, V0=0.5, history=True, **args)
        np.testing.assert_array_equal(H[k], one)
    V = method(walk, UNIFORM, episodes=6, seed=4, V0=0.5, runs=5, **args)
    np.testing.assert_array_equal(V, H[:, -1])


def test_runs_sample_the_model():
    # a stochastic MDP with rewards that depend on s': first-visit MC from one
    # episode per run is unbiased, so the mean over runs is V_pi within 5 s.e.
    P = np.zeros((3, 2, 3))
    P[0, 0] = [0.5, 0.3, 0.2]
    P[0, 1] = [0.0, 0.6, 0.4]
    P[1, 0] = [0.2, 0.0, 0.8]
    P[1, 1] = [0.7, 0.1, 0.2]
    P[2, :, 2] = 1.0
    reward = np.zeros((3, 2, 3))
    reward[0, :, 1], reward[1, :, 2], reward[0, 0, 0] = 2.0, 5.0, -1.0
    R = (P * reward).sum(axis=2)
    mdp = rl.MDP(P, R, 0.9, terminal=np.array([False, False, True]))
    env = rl.envs.MDPEnv(mdp, start=0, reward=reward)
    pi = np.array([[0.3, 0.7], [0.6, 0.4], [0.5, 0.5]])
    G = mc_prediction(env, pi, 1, gamma=0.9, seed=1, runs=20_000)[:, 0]
    V = rl.dp.policy_evaluation(mdp, pi)
    assert abs(G.mean() - V[0]) < 5 * G.std() / np.sqrt(len(G))
    # TD(0) with small steps over many episodes: every run near V_pi
    V_td = td0_prediction(env, pi, 400, alpha=0.02, gamma=0.9, seed=2, runs=50)
    assert np.abs(V_td.mean(axis=0)[:2] - V[:2]).max() < 0.1
    assert np.all(V_td[:, 2] == 0.0)  # the terminal state entered


def test_runs_truncation_and_the_episode_limit_warning(walk):
    V = mc_prediction(walk, UNIFORM, 10, gamma=1.0, seed=0, V0=0.5, max_steps=1, runs=4)
    np.testing.assert_array_equal(V, np.full((4, 7), 0.5))  # no complete episode
    V = td0_prediction(
        walk, UNIFORM, 1, alpha=0.5, gamma=0.5, V0=0.5, max_steps=1, runs=4
    )
    # one step from C to B or D, both at 0.5: V(C) <- 0.5 + 0.5 (0.5 * 0.5 - 0.5)
    np.testing.assert_array_equal(V[:, 3], np.full(4, 0.375))
    P = np.array([[[0.0, 1.0]], [[1.0, 0.0]]])  # two states swapping, no terminal
    env = rl.envs.MDPEnv(rl.MDP(P, np.full((2, 1), -1.0), 0.9))
    with pytest.warns(rl.loop.EpisodeLimitWarning, match="td0_prediction: 3 of 3"):
        V = td0_prediction(
            env, np.ones((2, 1)), 1, alpha=0.1, gamma=0.9, seed=0, runs=3
        )
    assert np.all(V < -1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the env's TimeLimit (1000) is no warning
        mc_prediction(walk, UNIFORM, 3, gamma=1.0, seed=0, runs=2, max_steps=None)


def test_runs_bad_input(walk):
    with pytest.raises(TypeError, match="runs= needs the policy as an"):
        td0_prediction(walk, scripted([1]), 1, alpha=0.1, gamma=1.0, runs=2)
    with pytest.raises(TypeError, match="runs= needs an rlnotes MDPEnv"):
        mc_prediction(
            gym.make("FrozenLake-v1"), np.full((16, 4), 0.25), 1, gamma=1.0, runs=2
        )
    noisy = rl.wrappers.RewardNoise(walk, 0.1)
    with pytest.raises(TypeError, match="the wrapper RewardNoise may change"):
        td0_prediction(noisy, UNIFORM, 1, alpha=0.1, gamma=1.0, runs=2)
    with pytest.raises(ValueError, match="runs must be >= 1"):
        mc_prediction(walk, UNIFORM, 1, gamma=1.0, runs=0)
    with pytest.raises(ValueError, match="policy row 'B' sums to 0.9"):
        mc_prediction(
            walk,
            np.vstack([UNIFORM[:2], [0.5, 0.4], UNIFORM[3:]]),
            1,
            gamma=1.0,
            runs=2,
        )
    bias = rl.envs.MDPEnv(rl.examples.maximization_bias(3), start="A")
    with pytest.raises(
        ValueError, match="to action 1, which is not allowed in state 'L'"
    ):
        td0_prediction(bias, np.full((4, 3), 1 / 3), 1, alpha=0.1, gamma=1.0, runs=2)


# -- against dynamic programming ------------------------------------------------------
def test_mc_matches_policy_evaluation_on_the_4x3_world():
    env = gym.make("rlnotes/GridWorld4x3-v0", observation="index")
    mdp = env.unwrapped.mdp
    pi = rl.uniform_policy(mdp)
    V = mc_prediction(env, pi, 2000, gamma=1.0, seed=0)
    np.testing.assert_allclose(V, rl.dp.policy_evaluation(mdp, pi), atol=0.1)


# -- bad input -------------------------------------------------------------------------
def test_bad_arguments(walk):
    with pytest.raises(ValueError, match=r"alpha must be in \(0, 1\]"):
        td0_prediction(walk, UNIFORM, 1, alpha=0.0, gamma=1.0)
    with pytest.raises(TypeError, match="alpha must be a real number"):
        td0_prediction(walk, UNIFORM, 1, alpha=None, gamma=1.0)
    with pytest.raises(ValueError, match=r"alpha must be in \(0, 1\]"):
        mc_prediction(walk, UNIFORM, 1, alpha=2.0, gamma=1.0)
    with pytest.raises(ValueError, match=r"gamma must be in \[0, 1\]"):
        mc_prediction(walk, UNIFORM, 1, gamma=1.5)
    with pytest.raises(ValueError, match="episodes must be >= 1"):
        td0_prediction(walk, UNIFORM, 0, alpha=0.1, gamma=1.0)
    with pytest.raises(ValueError, match=r"policy must have shape \(7, 2\)"):
        mc_prediction(walk, np.full((7, 3), 1 / 3), 1, gamma=1.0)
    with pytest.raises(ValueError, match="policy row state 2 sums to 0.9"):
        mc_prediction(
            walk, np.vstack([UNIFORM[:2], [0.5, 0.4], UNIFORM[3:]]), 1, gamma=1.0
        )
    with pytest.raises(ValueError, match=r"V0 must have shape \(7,\)"):
        td0_prediction(walk, UNIFORM, 1, alpha=0.1, gamma=1.0, V0=np.zeros(5))
    with pytest.raises(TypeError, match="Discrete observation and action spaces"):
        mc_prediction(
            gym.make("rlnotes/Maze-5x5-v0"), np.full((17, 4), 0.25), 1, gamma=1.0
        )


# -- nothing hangs: the default episode limit ------------------------------------------
def test_prediction_on_a_never_terminating_env_ends_with_a_warning():
    P = np.array([[[0.0, 1.0]], [[1.0, 0.0]]])  # two states swapping, no terminal
    env = rl.envs.MDPEnv(rl.MDP(P, np.full((2, 1), -1.0), 0.9))
    pi = np.ones((2, 1))
    with pytest.warns(
        rl.loop.EpisodeLimitWarning,
        match=r"mc_prediction: 2 of 2 episodes did not terminate within "
        r"max_steps=10000",
    ):
        V = mc_prediction(env, pi, 2, gamma=0.9, seed=0)
    np.testing.assert_array_equal(V, [0.0, 0.0])  # truncated episodes are not used
    with pytest.warns(rl.loop.EpisodeLimitWarning, match="td0_prediction: 1 of 1"):
        V = td0_prediction(env, pi, 1, alpha=0.1, gamma=0.9, seed=0)
    assert np.all(V < -1)  # it learned from the 10 000 steps it made


def test_prediction_max_steps_chosen_by_the_caller(walk):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for method, args in (
            (mc_prediction, dict(gamma=1.0)),
            (td0_prediction, dict(alpha=0.1, gamma=1.0)),
        ):
            method(walk, UNIFORM, 20, **args, seed=0, max_steps=2)
            method(walk, UNIFORM, 20, **args, seed=0, max_steps=None)
    for bad, error in ((0, ValueError), (2.5, TypeError)):
        with pytest.raises(error, match="max_steps must be"):
            mc_prediction(walk, UNIFORM, 1, gamma=1.0, max_steps=bad)
        with pytest.raises(error, match="max_steps must be"):
            td0_prediction(walk, UNIFORM, 1, alpha=0.1, gamma=1.0, max_steps=bad)


# -- both spaces Discrete, draws in range, an env's own limit, V0 named ----------------

METHODS = {
    "mc": lambda env, pi, n, **kw: mc_prediction(env, pi, n, gamma=1.0, **kw),
    "td": lambda env, pi, n, **kw: td0_prediction(
        env, pi, n, alpha=0.1, gamma=1.0, **kw
    ),
}


class Spaces(gym.Env):
    def __init__(self, observation_space, action_space):
        self.observation_space, self.action_space = observation_space, action_space


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(
    "spaces",
    [
        (gym.spaces.Discrete(3), gym.spaces.Box(-1.0, 1.0, (1,))),
        (gym.spaces.Box(-1.0, 1.0, (1,)), gym.spaces.Discrete(2)),
    ],
)
def test_both_spaces_must_be_discrete(method, spaces):
    with pytest.raises(TypeError, match="needs Discrete observation and action"):
        METHODS[method](Spaces(*spaces), lambda s, rng: 0, 1)


class AlmostOne:
    """A generator whose draws are all just below 1: the last action's end."""

    def random(self):
        return 1.0 - 1e-12


@pytest.mark.parametrize("method", METHODS)
def test_rows_summing_to_one_within_tolerance_never_draw_out_of_range(
    method, monkeypatch, walk
):
    """A policy row may sum to 1 - 5e-9 (within the check's tolerance); the
    cumulative row is normalised, so a draw near 1 still picks the last action."""
    pi = np.full((7, 2), 0.5)
    pi[:, 1] -= 5e-9  # "right" drawn for u >= 0.5
    monkeypatch.setattr(np.random, "default_rng", lambda seed=None: AlmostOne())
    V = METHODS[method](walk, pi, 1, V0=0.0, seed=0, max_steps=10)
    assert np.isfinite(V).all()  # always right: C, D, E, then +1


@pytest.mark.parametrize("method", METHODS)
def test_an_environments_own_time_limit_is_not_warned_about(method):
    """CliffWalking with a 20-step TimeLimit and "up" for ever: the env cuts the
    episodes, not the default max_steps, so no EpisodeLimitWarning."""
    env = gym.make("CliffWalking-v1", max_episode_steps=20)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        H = METHODS[method](env, lambda s, rng: 0, 2, history=True)
    assert H.shape == (2, 48)


def test_mc_prediction_is_first_visit_by_default(walk):
    """C D C D E R, reward 1 at the end, gamma 1: first-visit averages one return
    per state per episode; every-visit counts C and D twice (the same returns
    here, so the sample mean agrees) but with alpha the two differ."""
    path = [1, 0, 1, 1, 1]
    default = mc_prediction(walk, scripted(path), 1, alpha=0.5, gamma=1.0)
    first = mc_prediction(
        walk, scripted(path), 1, first_visit=True, alpha=0.5, gamma=1.0
    )
    every = mc_prediction(
        walk, scripted(path), 1, first_visit=False, alpha=0.5, gamma=1.0
    )
    np.testing.assert_array_equal(default, first)
    np.testing.assert_allclose(first[[3, 4, 5]], [0.5, 0.5, 0.5])
    np.testing.assert_allclose(every[[3, 4, 5]], [0.75, 0.75, 0.5])


@pytest.mark.parametrize("method", METHODS)
def test_a_scalar_V0_that_is_not_a_number_is_named(method, walk):
    with pytest.raises(
        TypeError, match="^V0 must be an array of numbers, got a string"
    ):
        METHODS[method](walk, np.full((7, 2), 0.5), 1, V0="0.5")


# -- runs=: an env's TimeLimit, which episodes are cut, observations, actions ----------


def swapping(limit):
    """Two states swapping for ever from state 0 (reward 1), under a TimeLimit of
    ``limit``."""
    P = np.array([[[0.0, 1.0]], [[1.0, 0.0]]])
    mdp = rl.MDP(P, np.ones((2, 1)), 0.5)
    env = rl.envs.MDPEnv(mdp, start=0)
    return gym.wrappers.TimeLimit(env, max_episode_steps=limit)


def test_runs_keep_the_envs_own_time_limit_and_do_not_call_it_a_cut():
    # deterministic: every run makes the same 5 steps, as the env stepped by itself,
    # and a TimeLimit truncation is not the default limit's (no warning)
    pi = np.ones((2, 1))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        one = td.td0_prediction(swapping(5), pi, 2, alpha=0.5, gamma=0.5, seed=0)
        many = td.td0_prediction(
            swapping(5), pi, 2, alpha=0.5, gamma=0.5, seed=0, runs=3
        )
        np.testing.assert_array_equal(many, np.tile(one, (3, 1)))
        # the smaller of the two limits wins
        one = td.td0_prediction(swapping(50), pi, 1, alpha=0.5, gamma=0.5, max_steps=4)
        many = td.td0_prediction(
            swapping(50), pi, 1, alpha=0.5, gamma=0.5, max_steps=4, runs=3
        )
        np.testing.assert_array_equal(many, np.tile(one, (3, 1)))
        # n-step TD: the returns cut short by the limit bootstrap from V(s1)
        kw = dict(n=3, alpha=0.5, gamma=0.5, max_steps=4)
        one = td.n_step_td_prediction(swapping(50), pi, 2, **kw)
        many = td.n_step_td_prediction(swapping(50), pi, 2, **kw, runs=3)
        np.testing.assert_array_equal(many, np.tile(one, (3, 1)))
        kw = dict(lam=0.5, alpha=0.5, gamma=0.5, max_steps=4)
        one = td.td_lambda_prediction(swapping(50), pi, 2, **kw)
        many = td.td_lambda_prediction(swapping(50), pi, 2, **kw, runs=3)
        np.testing.assert_array_equal(many, np.tile(one, (3, 1)))


def test_an_episode_ending_on_its_last_allowed_step_is_not_cut():
    # 0 -> 1 -> ... -> n (terminal), one action: exactly the default limit of steps
    n = rl.loop.MAX_STEPS
    rows = np.arange(n + 1)
    P = scipy.sparse.csr_matrix((np.ones(n + 1), (rows, np.minimum(rows + 1, n))))
    R = np.ones((n + 1, 1))
    R[n] = 0.0
    mdp = rl.MDP(P, R, 1.0, terminal=rows == n)
    env = rl.envs.MDPEnv(mdp, start=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for runs in (None, 2):
            V = mc_prediction(env, np.ones((n + 1, 1)), 1, gamma=1.0, runs=runs)
            assert np.reshape(V, (-1, n + 1))[-1, 0] == n


def test_runs_refuse_cell_observations():
    env = gym.make("rlnotes/GridWorld4x3-v0")  # (row, col) observations
    with pytest.raises(TypeError, match="with state-index observations, got"):
        mc_prediction(env, np.full((11, 4), 0.25), 1, gamma=1.0, runs=2)


def test_runs_sample_policies_over_four_actions_without_bias():
    env = gym.make("rlnotes/GridWorld4x3-v0", observation="index")
    mdp = env.unwrapped.mdp
    pi = rl.uniform_policy(mdp)
    V = mc_prediction(env, pi, 100, gamma=1.0, seed=0, runs=40)
    assert V.shape == (40, mdp.n_states)
    np.testing.assert_allclose(
        V.mean(axis=0), rl.dp.policy_evaluation(mdp, pi), atol=0.1
    )


def test_runs_over_many_blocks_of_long_episodes_are_unbiased():
    # one state that ends each step with probability 0.01 (reward 1): episodes of 100
    # steps on average, so 200 runs x 60 episodes take several sampling blocks
    P = np.array([[[0.99, 0.01]], [[0.0, 1.0]]])
    mdp = rl.MDP(P, np.array([[1.0], [0.0]]), 1.0, terminal=[False, True])
    env = rl.envs.MDPEnv(mdp, start=0)
    V = mc_prediction(env, np.ones((2, 1)), 60, gamma=1.0, seed=0, runs=200)
    assert V.shape == (200, 2)
    np.testing.assert_allclose(V[:, 0].mean(), 100.0, rtol=0.03)  # V(0) = 1 / 0.01


@pytest.mark.parametrize("first_visit", [True, False])
def test_visit_returns_are_the_returns_after_each_visit_column_by_column(first_visit):
    # random episodes of 0 .. 9 steps over 4 keys, some truncated (no returns):
    # the same as counting visits and computing G_t episode by episode
    rng = np.random.default_rng(5)
    lengths, ended = rng.integers(0, 10, 12), rng.random(12) < 0.7
    keys = rng.integers(0, 4, (9, 12))
    rewards = rng.normal(size=(9, 12)) * (np.arange(9)[:, None] < lengths)
    ok = (np.arange(9)[:, None] < lengths) & ended
    expected = []
    for j in range(12):
        if not ended[j]:
            continue
        G = returns(rewards[: lengths[j], j], 0.8)
        seen = {}
        for t in range(lengths[j]):
            k = int(keys[t, j])
            if not (first_visit and k in seen):
                expected.append((j, k, G[t], seen.get(k, 0)))
            seen[k] = seen.get(k, 0) + 1
    got = rl.mc.visit_returns(keys, rewards, ok, 0.8, first_visit)
    assert list(zip(*(x.tolist() for x in got), strict=True)) == expected
    assert len(expected) >= 20  # the data are not trivial: repeats, truncations
    assert max(v for *_, v in expected) == (0 if first_visit else 3)
    assert not ended.all()
