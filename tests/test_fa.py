"""Function approximation (rl.fa, chapter 13): the numbers Sutton & Barto print or
plot in chapters 9-11, the tile coder's properties, and the Mountain Car dynamics
against gymnasium's."""

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl
from rlnotes import fa


@pytest.fixture(scope="module")
def walk_values():
    walk = rl.examples.random_walk_1000()
    return walk, walk.mrp(rl.uniform_policy(walk)).values()


# --- The 1000-state random walk -------------------------------------------------------


def test_walk_1000_true_values(walk_values):
    """S&B Figure 9.1's true value curve: about -0.92 at state 1, near 0 in the
    middle, +0.92 at state 1000. The exact solve agrees with iterative DP (how S&B
    computed it) to 1e-8, and the walk is antisymmetric, v(s) = -v(1001 - s)."""
    walk, v = walk_values
    assert v[1] == pytest.approx(-0.922, abs=5e-4)
    assert v[500] == pytest.approx(-0.00094, abs=5e-5)
    assert v[1000] == pytest.approx(0.922, abs=5e-4)
    np.testing.assert_allclose(v[1:1001], -v[1:1001][::-1], atol=1e-12)
    iterated = walk.mrp(rl.uniform_policy(walk)).values("iterate", theta=1e-12)
    np.testing.assert_allclose(iterated, v, atol=1e-8)
    assert v[0] == v[1001] == 0.0


def test_walk_1000_model():
    walk = rl.examples.random_walk_1000()
    np.testing.assert_allclose(walk.P.sum(axis=2), 1.0, atol=1e-12)
    assert walk.P[500, 1, 501:601].tolist() == [0.01] * 100
    assert walk.R[1, 0] == pytest.approx(-1.0) and walk.R[1000, 1] == pytest.approx(1.0)
    assert walk.R[900, 1] == pytest.approx(0.0) and walk.R[950, 1] == pytest.approx(0.5)


def test_on_policy_distribution_matches_sampled_visits(walk_values):
    """mu (S&B 9.2-9.3) against the visit shares of 20 000 sampled episodes;
    about 83 visits per episode, 1.7e6 in all: shares of ~2e-3 have a standard
    error of ~4e-5 per state, so 2.5e-4 is a loose bound."""
    walk, _ = walk_values
    mu = fa.on_policy_distribution(walk.mrp(rl.uniform_policy(walk)).P, 500)
    _, _, visits = fa.gradient_mc_aggregation(20_000, alpha=1e-3, seed=1)
    np.testing.assert_allclose(visits / visits.sum(), mu, atol=2.5e-4)
    assert mu.argmax() == 500 or mu.argmax() == 501 or mu.argmax() == 499


def test_gradient_mc_matches_ve_minimiser(walk_values):
    """Gradient MC with aggregation converges to the mu-weighted group means of
    v, the VE minimiser (S&B section 9.3). 20 000 episodes at alpha 1e-4, about
    eight visits per group and episode: each w_g averages the returns of roughly
    the last 1000 episodes, standard error <= 0.03."""
    walk, v = walk_values
    mu = fa.on_policy_distribution(walk.mrp(rl.uniform_policy(walk)).P, 500)
    X = fa.aggregation_features(np.arange(1002), 10)
    best = fa.ve_minimiser(X, v, mu)
    w, _, _ = fa.gradient_mc_aggregation(20_000, alpha=1e-4, seed=0)
    np.testing.assert_allclose(w, best, atol=0.1)


def test_walk_exact_numbers_printed_in_chapter_13(walk_values):
    """The exact (model-computed) numbers chapter 13 prints for the walk: mean
    episode length 83.2, mu(500) = 0.0137, min VE of the 10-group staircase
    2.96e-3 and VE of the TD fixed point 1.36e-2, and the bases' minimum VE."""
    walk, v = walk_values
    mrp = walk.mrp(rl.uniform_policy(walk))
    mu = fa.on_policy_distribution(mrp.P, 500)
    eta = np.linalg.solve(np.eye(1000) - mrp.P[1:1001, 1:1001].T, np.eye(1000)[499])
    assert eta.sum() == pytest.approx(83.2, abs=0.05)
    assert mu[500] == pytest.approx(0.0137, abs=5e-5)
    X = fa.aggregation_features(np.arange(1002), 10)
    w_ve = fa.ve_minimiser(X, v, mu)
    w_td = fa.td_fixed_point(X, mrp.P, mrp.R, mu)
    assert fa.value_error(X @ w_ve, v, mu) == pytest.approx(2.96e-3, rel=2e-3)
    assert fa.value_error(X @ w_td, v, mu) == pytest.approx(1.36e-2, rel=4e-3)
    np.testing.assert_allclose(w_td[[0, 4, 9]], [-0.693, -0.001, 0.731], atol=5e-4)
    s = np.arange(1002)
    bases = {
        1.74e-07: fa.polynomial_features(s, 10),
        7.78e-06: fa.fourier_features(s, 10),
        4.64e-04: fa.TileCoder([1.0], [1001.0], 5, 5).features(s[:, None] * 1.0),
    }
    for published, B in bases.items():
        B[[0, 1001]] = 0.0
        ve = fa.value_error(B @ fa.ve_minimiser(B, v, mu), v, mu)
        assert ve == pytest.approx(published, rel=5e-3)


def test_gradient_mc_figure_9_1_numbers(walk_values):
    """Chapter 13's Figure 9.1 run (100 000 episodes, alpha 2e-5, seed 0): VE
    2.99e-3 against the minimum 2.96e-3, largest weight gap 0.010."""
    walk, v = walk_values
    mu = fa.on_policy_distribution(walk.mrp(rl.uniform_policy(walk)).P, 500)
    X = fa.aggregation_features(np.arange(1002), 10)
    w, _, _ = fa.gradient_mc_aggregation(100_000, alpha=2e-5, seed=0)
    assert fa.value_error(X @ w, v, mu) == pytest.approx(2.99e-3, rel=2e-3)
    gap = np.abs(w - fa.ve_minimiser(X, v, mu)).max()
    assert gap == pytest.approx(0.010, abs=5e-4)


def test_td_fixed_point_and_semi_gradient_td(walk_values):
    """Semi-gradient TD(0) goes to the TD fixed point (S&B 9.12), not to the VE
    minimiser: the fixed point's end groups are less extreme than the group means."""
    walk, v = walk_values
    mrp = walk.mrp(rl.uniform_policy(walk))
    mu = fa.on_policy_distribution(mrp.P, 500)
    X = fa.aggregation_features(np.arange(1002), 10)
    w_td = fa.td_fixed_point(X, mrp.P, mrp.R, mu)
    w_ve = fa.ve_minimiser(X, v, mu)
    assert abs(w_td[0]) < abs(w_ve[0]) and abs(w_td[-1]) < abs(w_ve[-1])
    w = fa.semi_gradient_td_aggregation(5000, alpha=2e-3, seed=0)
    np.testing.assert_allclose(w, w_td, atol=0.1)


def test_n_step_sweep_is_u_shaped(walk_values):
    """Figure 9.2 (right): an intermediate n beats n = 1 and n = 512 at their best
    alpha (S&B: n = 4 lowest, near 0.3); 20 runs keep the test quick."""
    _, v = walk_values
    ns, alphas = (1, 4, 512), (0.05, 0.2, 0.4, 0.8)
    err = fa.n_step_td_sweep(ns, alphas, v, runs=20, seed=0).min(axis=1)
    assert err[1] < err[0] and err[1] < err[2]
    assert 0.2 < err[1] < 0.4


def test_n_step_sweep_chapter_13_numbers(walk_values):
    """Chapter 13's Figure 9.2 (right) sweep, S&B's 100 runs, seed 0: lowest error
    0.290 at n = 4, alpha = 0.4; n = 1 at its best 0.352."""
    _, v = walk_values
    ns = (1, 2, 4, 8, 16, 32, 64, 128, 256, 512)
    err = fa.n_step_td_sweep(ns, np.linspace(0.0, 1.0, 11), v, runs=100, seed=0)
    assert np.unravel_index(err.argmin(), err.shape) == (2, 4)
    assert err.min() == pytest.approx(0.290, abs=5e-4)
    assert err[0].min() == pytest.approx(0.352, abs=5e-4)


def test_bases_shapes_and_errors():
    s = np.arange(1002)
    assert fa.polynomial_features(s, 5).shape == (1002, 6)
    assert fa.fourier_features(s, 5)[:, 0].tolist() == [1.0] * 1002
    with pytest.raises(ValueError, match="groups must divide"):
        fa.aggregation_features(s, 7)
    with pytest.raises(TypeError, match="order"):
        fa.polynomial_features(s, 2.5)


# --- Tile coding ----------------------------------------------------------------------


def test_tile_coder_active_features():
    """Exactly one active tile per tiling: 8 active features, one in each block."""
    coder = fa.TileCoder(fa.MOUNTAIN_CAR_LOW, fa.MOUNTAIN_CAR_HIGH, tiles=8, tilings=8)
    rng = np.random.default_rng(0)
    x = rng.uniform(coder.low, coder.high, size=(1000, 2))
    idx = coder(x)
    assert idx.shape == (1000, 8)
    np.testing.assert_array_equal(
        idx // (9 * 9), np.broadcast_to(np.arange(8), idx.shape)
    )
    assert (coder.features(x).sum(axis=1) == 8).all()
    assert idx.min() >= 0 and idx.max() < coder.n_features == 648


def test_tile_coder_generalises_locally():
    """Nearby states share most tiles, states a tile width apart share none in
    that dimension's direction; sharing falls with distance."""
    coder = fa.TileCoder([0.0, 0.0], [1.0, 1.0], tiles=8, tilings=8)
    x = np.array([0.5, 0.5])
    shared = [
        np.intersect1d(coder(x), coder(x + [dx, 0.0])).size
        for dx in (0.0, 0.01, 0.05, 0.1, 0.125)
    ]
    assert shared[0] == 8 and shared[1] >= 7
    assert shared == sorted(shared, reverse=True) and shared[-1] == 0


def test_tile_coder_offsets_are_asymmetric():
    coder = fa.TileCoder([0.0, 0.0], [1.0, 1.0], tiles=4, tilings=8)
    np.testing.assert_allclose(coder.offsets[1], [1 / 8, 3 / 8])
    assert len({tuple(o) for o in coder.offsets}) == 8


def test_tile_coder_bad_input():
    with pytest.raises(ValueError, match="high > low"):
        fa.TileCoder([0.0], [0.0])
    with pytest.raises(ValueError, match="same length"):
        fa.TileCoder([0.0, 0.0], [1.0])
    with pytest.raises(TypeError, match="tilings"):
        fa.TileCoder([0.0], [1.0], tilings=2.0)
    with pytest.raises(ValueError, match="last axis"):
        fa.TileCoder([0.0, 0.0], [1.0, 1.0])([0.5, 0.5, 0.5])


# --- Mountain Car ---------------------------------------------------------------------


def test_mountain_car_step_equals_gymnasium():
    """fa.mountain_car_step is gymnasium's MountainCar-v0 step, bit for bit, on
    random states (including the walls) and along a long random trajectory."""
    env = gym.make("MountainCar-v0").unwrapped
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    pos = rng.uniform(-1.2, 0.6, 2000)
    pos[:100] = -1.2
    vel = rng.uniform(-0.07, 0.07, 2000)
    act = rng.integers(3, size=2000)
    p1, v1, done = fa.mountain_car_step(pos, vel, act)
    for i in range(2000):
        env.state = np.array([pos[i], vel[i]])
        obs, reward, terminated, truncated, _ = env.step(int(act[i]))
        assert (float(env.state[0]), float(env.state[1])) == (p1[i], v1[i])
        assert terminated == bool(done[i]) and reward == -1.0 and not truncated
        np.testing.assert_array_equal(obs, np.array([p1[i], v1[i]], dtype=np.float32))
    obs, _ = env.reset(seed=3)
    p, v = np.array([env.state[0]]), np.array([env.state[1]])
    for a in rng.integers(3, size=3000):
        _, _, terminated, _, _ = env.step(int(a))
        p, v, done = fa.mountain_car_step(p, v, a)
        assert (float(env.state[0]), float(env.state[1])) == (p[0], v[0])
        assert terminated == bool(done[0])
        if terminated:
            break


def test_sarsa_mountain_car_learns():
    """Figure 10.2's shape: episodes get shorter; with alpha 0.5/8 the tenth
    episode takes far fewer steps than the first (S&B: ~1000s of steps at first,
    a few hundred by episode 10)."""
    out = fa.sarsa_mountain_car([0.5 / 8], runs=3, episodes=10, seed=0, snapshots=(1,))
    steps = out.steps[0].mean(axis=0)
    assert steps[0] > 400 and steps[-1] < steps[0] / 2
    assert out.snapshots.shape == (1, 1, 3, out.coder.n_features)
    ctg = fa.cost_to_go(out.snapshots[0, 0], out.coder, [-0.5, 0.0], [0.0, 0.01])
    assert ctg.shape == (2, 2) and (ctg >= 0).all()


@pytest.mark.timeout(300)  # 10 x 500 episodes: 87 s measured at load 14
def test_sarsa_mountain_car_chapter_13_table():
    """Chapter 13's Figure 10.2 table (10 runs of S&B's 500 episodes, seed 0): mean
    steps of episodes 1, 100 and 500 per alpha (printed rounded), and the slowest
    run's 102 859 steps."""
    out = fa.sarsa_mountain_car(
        (0.1 / 8, 0.2 / 8, 0.5 / 8), runs=10, episodes=500, seed=0
    )
    mean = out.steps.mean(axis=1)
    np.testing.assert_allclose(mean[:, 0], [3273.1, 2516.7, 1451.7], atol=0.01)
    np.testing.assert_allclose(mean[:, 99], [224.3, 169.5, 142.0], atol=0.01)
    np.testing.assert_allclose(mean[:, 499], [140.2, 121.5, 114.1], atol=0.01)
    assert out.steps.sum(axis=2).max() == 102_859


def test_linear_sarsa_agent_api():
    coder = fa.TileCoder([0.0], [1.0], tiles=4, tilings=2)
    agent = fa.LinearSarsaAgent(coder, 2, lr=0.5, discount=1.0, seed=0)
    agent.learn([0.1], 0, -1.0, [0.2], False)
    a1 = agent._next
    assert agent.predict([0.2]) == a1
    assert agent.q([0.1])[0] == pytest.approx(-1.0)
    with pytest.raises(TypeError, match="TileCoder"):
        fa.LinearSarsaAgent("tiles", 2, 0.1, 1.0)
    with pytest.raises(ValueError, match="lr"):
        fa.LinearSarsaAgent(coder, 2, 0.0, 1.0)


# --- Baird's counterexample -----------------------------------------------------------


def test_baird_model_and_features():
    mdp = rl.examples.baird()
    assert mdp.gamma == 0.99
    np.testing.assert_allclose(mdp.P[:, 0, :6], 1 / 6)
    np.testing.assert_allclose(mdp.P[:, 1, 6], 1.0)
    X = fa.baird_features()
    assert np.linalg.matrix_rank(X) == 7  # 8 weights, 7 states: v = 0 is representable
    assert (X @ np.array(fa.BAIRD_W0))[[0, 6]].tolist() == [3.0, 12.0]


def test_baird_semi_gradient_td_diverges():
    """S&B Figure 11.2 (left): off-policy semi-gradient TD, alpha 0.01, gamma 0.99,
    w0 = (1, ..., 1, 10, 1): after 1000 steps the weights are in the hundreds (the
    figure: w8 near 250-300, w1..w6 near 100) and still growing."""
    W = fa.baird_td(1000, seed=0)
    norm = np.linalg.norm(W, axis=1)
    assert norm[1000] > 20 * norm[0]
    assert norm[1000] > norm[500] > norm[100]
    assert 150 < W[1000, 7] < 400 and (W[1000, :6] > 50).all()
    assert np.linalg.norm(fa.baird_td(3000, seed=0)[-1]) > 10 * norm[1000]


def test_baird_chapter_13_norms():
    """The norms chapter 13 prints at steps (sweeps) 0, 250, 500, 1000."""
    td = np.linalg.norm(fa.baird_td(1000, seed=0)[[0, 250, 500, 1000]], axis=1)
    dp = np.linalg.norm(fa.baird_dp(1000)[[0, 250, 500, 1000]], axis=1)
    np.testing.assert_allclose(td, [10.3, 40.5, 97.6, 338.5], atol=0.05)
    np.testing.assert_allclose(dp, [10.3, 37.9, 101.2, 436.9], atol=0.05)


def test_baird_expected_update_eigenvalues():
    """Chapter 13: the off-policy A = X^T (X - gamma 1 x(7)^T) / 7 of semi-gradient
    DP has two eigenvalues with negative real part (-0.239, -0.022), one zero and
    five equal to 0.571; it is the matrix fa.baird_dp iterates with. On-policy
    (all weight on state 7) A = (1 - gamma) x7 x7^T: eigenvalues 0.05 and 0."""
    X = fa.baird_features()
    A = X.T @ (X - 0.99 * np.outer(np.ones(7), X[6])) / 7
    re = np.sort(np.linalg.eigvals(A).real)
    np.testing.assert_allclose(re, [-0.239, -0.022, 0, *[0.571] * 5], atol=5e-4)
    w0 = np.array(fa.BAIRD_W0)
    np.testing.assert_allclose(fa.baird_dp(1, 0.01)[1], w0 - 0.01 * A @ w0, atol=1e-12)
    A_on = np.outer(X[6], X[6] - 0.99 * X[6])
    assert np.sort(np.linalg.eigvals(A_on).real)[-1] == pytest.approx(0.05)


def test_baird_semi_gradient_dp_diverges():
    """Figure 11.2 (right), expected updates: deterministic, the norm grows every
    sweep and without bound (x10^4 by sweep 5000)."""
    W = fa.baird_dp(5000)
    norm = np.linalg.norm(W, axis=1)
    assert (np.diff(norm) > 0).all()
    assert norm[-1] > 1e4 * norm[0]
    np.testing.assert_allclose(W[-1, :6], W[-1, 0])  # the six upper weights agree
