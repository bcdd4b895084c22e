"""n-step TD and TD(lambda) prediction (rlnotes.learn.td) on S&B's random walks, and the
defaults, messages and episode-limit warnings of the three TD methods."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl
from rlnotes import examples, td
from rlnotes.learn._episodes import concatenate_episodes


@pytest.fixture(scope="module")
def walk19():
    mdp = examples.random_walk_chain()
    return mdp, rl.envs.MDPEnv(mdp, start=10), rl.uniform_policy(mdp)


def test_random_walk_19_true_values(walk19):
    mdp, _, pi = walk19
    assert mdp.n_states == 21 and mdp.terminal[[0, 20]].all()
    V = mdp.mrp(pi).values()
    i = np.arange(1, 20)
    np.testing.assert_allclose(V[1:20], i / 10 - 1, atol=1e-12)  # S&B Example 7.1
    assert V[0] == V[20] == 0.0
    assert mdp.R[1, 0] == -1.0 and mdp.R[19, 1] == 1.0
    assert np.count_nonzero(mdp.R) == 2


def test_random_walk_chain_generalises_example_6_2():
    five = examples.random_walk_chain(5, left_reward=0.0)
    original = examples.random_walk()
    np.testing.assert_array_equal(five.P, original.P)
    np.testing.assert_array_equal(five.R, original.R)
    np.testing.assert_array_equal(five.terminal, original.terminal)


def test_n_step_by_hand(walk5, scripted):
    # C D E R from V = 0.5: with n = 2, C's target is 0 + 0 + V(E) = 0.5 and the
    # returns of D and E reach the end: 1
    V = td.n_step_td_prediction(
        walk5, scripted([1, 1, 1]), 1, n=2, alpha=0.1, gamma=1.0, V0=0.5
    )
    assert V[[3, 4, 5]] == pytest.approx([0.5, 0.55, 0.55])
    assert V[6] == 0.0  # the terminal state entered
    # with n = 3 or more every return is the Monte Carlo return 1
    V = td.n_step_td_prediction(
        walk5, scripted([1, 1, 1]), 1, n=3, alpha=0.1, gamma=1.0, V0=0.5
    )
    assert V[[3, 4, 5]] == pytest.approx([0.55, 0.55, 0.55])


def test_n_step_truncated_bootstraps(walk5, scripted):
    # C D E, truncated after 2 steps in E: both returns bootstrap from V(E) = 0.5
    V = td.n_step_td_prediction(
        walk5, scripted([1, 1]), 1, n=4, alpha=0.5, gamma=0.9, V0=0.5, max_steps=2
    )
    assert V[[3, 4, 5]] == pytest.approx([0.5 + 0.5 * (0.81 * 0.5 - 0.5), 0.475, 0.5])


@pytest.mark.parametrize("seed", [0, 7])
def test_one_step_and_lambda_zero_are_td0(walk19, seed):
    _, env, pi = walk19
    kw = dict(alpha=0.1, gamma=1.0, seed=seed, history=True)
    td0 = td.td0_prediction(env, pi, 30, **kw)
    one = td.n_step_td_prediction(env, pi, 30, n=1, **kw)
    lam0 = td.td_lambda_prediction(env, pi, 30, lam=0.0, **kw)
    np.testing.assert_array_equal(one, td0)  # same random numbers, same floats
    np.testing.assert_array_equal(lam0, td0)
    rep = td.td_lambda_prediction(env, pi, 30, lam=0.0, traces="replacing", **kw)
    np.testing.assert_array_equal(rep, td0)


def rms_first_10(env, pi, true, n, alpha, runs):
    errors = [
        td.n_step_td_prediction(
            env, pi, 10, n=n, alpha=alpha, gamma=1.0, seed=k, history=True
        )
        for k in range(runs)
    ]
    H = np.array(errors)[:, :, 1:20]
    return np.sqrt(((H - true) ** 2).mean(axis=2)).mean()


def test_figure_7_2_intermediate_n_is_best(walk19):
    mdp, env, pi = walk19
    true = mdp.mrp(pi).values()[1:20]
    rms = {n: rms_first_10(env, pi, true, n, 0.4, runs=10) for n in (1, 4, 512)}
    # S&B Figure 7.2 at alpha = 0.4: n = 4 about 0.27, n = 1 about 0.42, and
    # n = 512 (Monte Carlo) far worse
    assert rms[4] < rms[1] - 0.05
    assert rms[4] < rms[512] - 0.2
    assert 0.2 < rms[4] < 0.35


def test_td_lambda_by_hand(walk5, scripted):
    # C D E R from V = 0.5: only the last step has delta = 1 - 0.5; the traces
    # are then (gamma lambda)^2, gamma lambda, 1 for C, D, E
    V = td.td_lambda_prediction(
        walk5, scripted([1, 1, 1]), 1, lam=0.5, alpha=0.1, gamma=1.0, V0=0.5
    )
    assert V[[3, 4, 5]] == pytest.approx([0.5125, 0.525, 0.55])
    V = td.td_lambda_prediction(
        walk5, scripted([1, 1, 1]), 1, lam=1.0, alpha=0.1, gamma=1.0, V0=0.5
    )
    assert V[[3, 4, 5]] == pytest.approx([0.55, 0.55, 0.55])  # = constant-alpha MC


def test_accumulating_and_replacing_traces(walk5, scripted):
    # C D C D E R: C and D are visited twice before the only nonzero delta
    path = [1, 0, 1, 1, 1]
    acc = td.td_lambda_prediction(
        walk5, scripted(path), 1, lam=1.0, alpha=0.1, gamma=1.0, V0=0.5
    )
    rep = td.td_lambda_prediction(
        walk5,
        scripted(path),
        1,
        lam=1.0,
        alpha=0.1,
        gamma=1.0,
        traces="replacing",
        V0=0.5,
    )
    assert acc[[3, 4, 5]] == pytest.approx([0.6, 0.6, 0.55])  # traces 2, 2, 1
    assert rep[[3, 4, 5]] == pytest.approx([0.55, 0.55, 0.55])  # traces 1, 1, 1


def test_td_lambda_converges(walk5):
    mdp = walk5.unwrapped.mdp
    pi = rl.uniform_policy(mdp)
    true = mdp.mrp(pi).values()
    for traces in ("accumulating", "replacing"):
        V = td.td_lambda_prediction(
            walk5,
            pi,
            300,
            lam=0.8,
            alpha=0.02,
            gamma=1.0,
            traces=traces,
            seed=1,
            V0=0.5,
        )
        assert np.sqrt(((V - true)[1:6] ** 2).mean()) < 0.06


@pytest.mark.parametrize(
    "call, error",
    [
        (
            lambda e, p: td.n_step_td_prediction(e, p, 1, n=0, alpha=0.1, gamma=1.0),
            ValueError,
        ),
        (
            lambda e, p: td.n_step_td_prediction(e, p, 1, n=2.0, alpha=0.1, gamma=1.0),
            TypeError,
        ),
        (
            lambda e, p: td.n_step_td_prediction(e, p, 1, n=2, alpha=None, gamma=1.0),
            TypeError,
        ),
        (
            lambda e, p: td.td_lambda_prediction(
                e, p, 1, lam=1.5, alpha=0.1, gamma=1.0
            ),
            ValueError,
        ),
        (
            lambda e, p: td.td_lambda_prediction(
                e, p, 1, lam=0.5, alpha=0.0, gamma=1.0
            ),
            ValueError,
        ),
        (
            lambda e, p: td.td_lambda_prediction(
                e, p, 1, lam=0.5, alpha=0.1, gamma=1.0, traces="x"
            ),
            ValueError,
        ),
    ],
)
def test_bad_arguments(walk5, call, error):
    pi = rl.uniform_policy(walk5.unwrapped.mdp)
    with pytest.raises(error):
        call(walk5, pi)


# --- Figure 7.2, vectorised (rlnotes.experiments.traces) ---------------------


def test_figure_7_2_intermediate_n_wins_at_scale():
    from rlnotes import experiments

    alphas = (0.2, 0.4, 0.8)
    rms, _ = experiments.figure_7_2_sweep(
        ns=(1, 4, 512), alphas=alphas, runs=40, seed=0
    )
    assert rms.shape == (3, 3)
    one, four, mc = rms
    assert four[1] < one[1] - 0.05 and four[1] < mc[1] - 0.2  # alpha = 0.4
    assert 0.2 < four.min() < 0.35
    assert (mc > 0.6).all()  # n = 512 is Monte Carlo: large errors at these alphas


# -- defaults, messages and the episode-limit warning of the three TD methods ----------

#: The three online methods with the arguments that make them comparable.
METHODS = {
    "td0_prediction": lambda env, pi, episodes, **kw: td.td0_prediction(
        env, pi, episodes, alpha=0.1, gamma=0.9, **kw
    ),
    "n_step_td_prediction": lambda env, pi, episodes, **kw: td.n_step_td_prediction(
        env, pi, episodes, n=2, alpha=0.1, gamma=0.9, **kw
    ),
    "td_lambda_prediction": lambda env, pi, episodes, **kw: td.td_lambda_prediction(
        env, pi, episodes, lam=0.5, alpha=0.1, gamma=0.9, **kw
    ),
}


@pytest.fixture(scope="module")
def forever():
    """Two states swapping for ever: no episode terminates."""
    P = np.array([[[0.0, 1.0]], [[1.0, 0.0]]])
    return rl.envs.MDPEnv(rl.MDP(P, np.full((2, 1), -1.0), 0.9))


@pytest.mark.parametrize("name", METHODS)
def test_the_default_limit_warns_naming_the_method_and_the_count(name, forever):
    with pytest.warns(
        rl.loop.EpisodeLimitWarning,
        match=rf"^{name}: 2 of 2 episodes did not terminate within max_steps=10000 ",
    ):
        V = METHODS[name](forever, np.ones((2, 1)), 2, seed=0)
    assert np.all(V < -1)  # it learned from the 20 000 steps it made


@pytest.mark.parametrize("name", METHODS)
def test_terminating_episodes_and_an_envs_own_limit_are_not_warned_about(name, walk5):
    cliff = gym.make("CliffWalking-v1", max_episode_steps=20)  # "up" for ever
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        METHODS[name](cliff, lambda s, rng: 0, 2)
        METHODS[name](walk5, np.full((7, 2), 0.5), 5, seed=0)


@pytest.mark.parametrize("name", METHODS)
def test_defaults_V0_zero_and_no_history(name, walk5, scripted):
    """C D E R: A, B and the left terminal are never visited and keep V0 = 0."""
    V = METHODS[name](walk5, scripted([1, 1, 1]), 1)
    assert V.shape == (7,)
    np.testing.assert_array_equal(V[[0, 1, 2, 6]], 0.0)
    assert V[5] == pytest.approx(0.1)  # E's step into +1 moved it by alpha * 1


def test_n_must_be_a_positive_integer_and_the_message_says_n(walk5):
    pi = np.full((7, 2), 0.5)
    with pytest.raises(ValueError, match=r"^n must be >= 1, got 0$"):
        td.n_step_td_prediction(walk5, pi, 1, n=0, alpha=0.1, gamma=1.0)
    with pytest.raises(TypeError, match=r"^n must be an integer, got 2\.0$"):
        td.n_step_td_prediction(walk5, pi, 1, n=2.0, alpha=0.1, gamma=1.0)


def test_lam_and_traces_messages_name_them(walk5):
    pi = np.full((7, 2), 0.5)
    with pytest.raises(ValueError, match=r"^lam must be in \[0, 1\], got 1\.5$"):
        td.td_lambda_prediction(walk5, pi, 1, lam=1.5, alpha=0.1, gamma=1.0)
    with pytest.raises(ValueError, match="^traces must be 'accumulating' or"):
        td.td_lambda_prediction(
            walk5, pi, 1, lam=0.5, alpha=0.1, gamma=1.0, traces="dutch"
        )


@pytest.mark.parametrize("name", METHODS)
def test_alpha_none_is_refused_by_every_td_method(name, walk5):
    call = {
        "td0_prediction": lambda: td.td0_prediction(
            walk5, None, 1, alpha=None, gamma=1.0
        ),
        "n_step_td_prediction": lambda: td.n_step_td_prediction(
            walk5, None, 1, n=2, alpha=None, gamma=1.0
        ),
        "td_lambda_prediction": lambda: td.td_lambda_prediction(
            walk5, None, 1, lam=0.5, alpha=None, gamma=1.0
        ),
    }[name]
    with pytest.raises(TypeError, match=r"^alpha must be a real number in \(0, 1\]"):
        call()


@pytest.mark.parametrize(
    "method",
    [
        lambda env, **kw: td.n_step_td_prediction(env, n=1, **kw),
        lambda env, **kw: td.td_lambda_prediction(env, lam=0.0, **kw),
    ],
    ids=["n_step_td_prediction(n=1)", "td_lambda_prediction(lam=0)"],
)
def test_n1_and_lambda0_are_td0_seeded_on_the_first_episode_only(method):
    # fresh 4x3 worlds (moves go astray with probability 0.2): an unseeded reset
    # would draw the env's outcomes from the OS, and the two would differ
    kw = dict(policy=np.full((11, 4), 0.25), episodes=30, alpha=0.1, gamma=0.9, seed=4)
    H = method(
        gym.make("rlnotes/GridWorld4x3-v0", observation="index"), **kw, history=True
    )
    H0 = td.td0_prediction(
        gym.make("rlnotes/GridWorld4x3-v0", observation="index"), **kw, history=True
    )
    mdp = gym.make("rlnotes/GridWorld4x3-v0").unwrapped.mdp
    assert np.all(H0[-1, ~mdp.terminal] != 0)  # every other state learnt something
    np.testing.assert_allclose(H, H0, rtol=0, atol=1e-12)


# -- one TD core: the book's algorithm, many settings at once, chunks -----------------


def n_step_by_the_book(episodes, n, alpha, gamma, V):
    """S&B's n-step TD (section 7.1) written out: at time t the update of
    tau = t - n + 1; after a truncation at T the returns that reach it bootstrap from
    V(S_T) as it was when the episode ended; a terminal state's value is 0."""
    V = V.copy()
    for states, rewards, terminated in episodes:  # states S_0 .. S_T
        T, end_value = len(rewards), None
        for tau in range(T):
            t = tau + n - 1  # when the update is due
            if terminated and t >= T - 1 and end_value is None:
                V[states[T]] = end_value = 0.0  # entered at time T - 1
            if t >= T and end_value is None:
                end_value = V[states[T]]  # V_{T-1}(S_T), before the late updates
            m = min(n, T - tau)
            G = sum(gamma**j * rewards[tau + j] for j in range(m))
            if tau + n < T:
                G += gamma**n * V[states[tau + n]]
            elif not terminated:
                G += gamma**m * (V[states[T]] if end_value is None else end_value)
            V[states[tau]] += alpha * (G - V[states[tau]])
    return V


def recorded_episodes(env, pi, episodes, seed, max_steps):
    """The episodes one run of ``env`` makes (the TD functions' own source)."""
    from rlnotes.learn.mc import prediction_run

    run = prediction_run(env, pi, episodes, 0.1, 1.0, seed, 0.0, max_steps, None)
    out = []
    for i in range(episodes):
        S, R, S1, _, terminated = run.source.transitions(i == 0)
        out.append(
            ([*S[:, 0].tolist(), int(S1[-1, 0])], R[:, 0].tolist(), terminated[0])
        )
    return out


@pytest.mark.parametrize("n", [1, 2, 3, 5, 12])
def test_n_step_td_is_the_books_algorithm(n):
    # swapping between two states (every episode truncated, the state at the cut
    # revisited within the last n steps) and a walk cut at 6 steps (some terminate)
    P = np.array([[[0.0, 1.0]], [[1.0, 0.0]]])
    swap = rl.envs.MDPEnv(rl.MDP(P, np.array([[1.0], [0.3]]), 0.5), start=0)
    walk = gym.make("rlnotes/RandomWalk-v0")
    rng = np.random.default_rng(n)
    for env, pi, limit in ((swap, np.ones((2, 1)), 7), (walk, np.full((7, 2), 0.5), 6)):
        V0 = rng.normal(size=env.observation_space.n)
        kw = dict(n=n, alpha=0.4, gamma=0.8, seed=2, V0=V0, max_steps=limit)
        V = td.n_step_td_prediction(env, pi, 9, **kw)
        episodes = recorded_episodes(env, pi, 9, 2, limit)
        expected = n_step_by_the_book(episodes, n, 0.4, 0.8, V0)
        np.testing.assert_allclose(V, expected, rtol=0, atol=1e-12)


def random_episodes(runs, episodes, S, seed):
    """Episodes of random states, rewards and lengths, some truncated."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(episodes):
        length = rng.integers(1, 9, size=runs)
        L = int(length.max())
        S_, S1 = rng.integers(S, size=(L, runs)), rng.integers(S, size=(L, runs))
        out.append((S_, rng.normal(size=(L, runs)), S1, length, rng.random(runs) < 0.6))
    return concatenate_episodes(out, S)


def test_many_settings_at_once_are_the_one_setting_runs_float_for_float():
    data = random_episodes(runs=3, episodes=5, S=4, seed=0)
    V0 = np.random.default_rng(1).normal(size=(3, 6))
    V0[:, 4:] = 0.0  # the padding's 0 and the spare column
    settings = [(1, 0.3), (3, 0.5), (3, 0.2), (8, 0.4)]
    for core, params in (
        (lambda *a: td.n_step_updates(*a[:2], np.array(a[2]), *a[3:]), None),
        (lambda d, p, al, g, V, H: td.trace_updates(d, p, al, g, True, V, H), 1),
        (lambda d, p, al, g, V, H: td.trace_updates(d, p, al, g, False, V, H), 1),
    ):
        par = np.array([p for p, _ in settings], dtype=float if params else int)
        if params:
            par = par / 8  # lambdas
        alpha = np.array([a for _, a in settings])
        V = np.tile(V0, (4, 1, 1))
        H = np.zeros((4, 3, 5, 6))
        core(data, par, alpha, 0.9, V, H)
        for g in range(4):
            V1, H1 = V0[None].copy(), np.zeros((1, 3, 5, 6))
            core(data, par[g : g + 1], alpha[g : g + 1], 0.9, V1, H1)
            np.testing.assert_array_equal(V[g], V1[0])
            np.testing.assert_array_equal(H[g], H1[0])


@pytest.mark.parametrize("name", ["td0", "n3", "lam"])
def test_chunks_of_episodes_change_nothing(name, walk5, monkeypatch):
    pi = np.full((7, 2), 0.5)
    kw = dict(alpha=0.2, gamma=0.9, seed=4, V0=0.5, history=True, max_steps=5)
    call = {
        "td0": lambda **k: td.td0_prediction(walk5, pi, 20, **kw, **k),
        "n3": lambda **k: td.n_step_td_prediction(walk5, pi, 20, n=3, **kw, **k),
        "lam": lambda **k: td.td_lambda_prediction(walk5, pi, 20, lam=0.6, **kw, **k),
    }[name]
    whole = [call(), call(runs=4)]
    monkeypatch.setattr(td, "_CHUNK", 5)  # a few episodes at a time
    for one, again in zip(whole, [call(), call(runs=4)], strict=True):
        np.testing.assert_array_equal(one, again)
