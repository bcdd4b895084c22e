"""The 10-armed testbed (rlnotes.games.bandits) and the drivers of S&B Figures 2.2-2.6
(rlnotes.experiments.bandits) reproduce the book."""

import numpy as np
import pytest

from rlnotes import bandits, experiments


def test_testbed_q_star_is_standard_normal():
    bed = bandits.testbed(2000, k=10, seed=0)
    assert bed.q_star.shape == (2000, 10) and (bed.runs, bed.k) == (2000, 10)
    n = bed.q_star.size
    assert abs(bed.q_star.mean()) < 4 / np.sqrt(n)  # 4 standard errors
    assert abs(bed.q_star.std() - 1.0) < 4 / np.sqrt(2 * n)
    np.testing.assert_array_equal(bed.optimal, bed.q_star.argmax(axis=1))
    assert not bed.q_star.flags.writeable
    np.testing.assert_array_equal(bandits.testbed(2000, seed=0).q_star, bed.q_star)


def test_rewards_are_normal_around_q_star():
    bed = bandits.testbed(500, seed=1)
    result = bandits.simulate(bed, 200, epsilon=1.0, seed=2)  # uniform random arms
    assert result.N.sum(axis=1).tolist() == [200] * 500
    # sample averages: (Q - q*) sqrt(N) is N(0, 1) when rewards are N(q*, 1)
    pulled = result.N > 0
    z = ((result.Q - bed.q_star) * np.sqrt(result.N))[pulled]
    assert abs(z.mean()) < 4 / np.sqrt(z.size)
    assert abs(z.std() - 1.0) < 4 / np.sqrt(2 * z.size)


def test_ties_are_broken_at_random():
    bed = bandits.testbed(5000, k=5, seed=3)
    first = bandits.simulate(bed, 1, epsilon=0.0, seed=4).N.sum(axis=0)
    # all estimates start equal: the first greedy pull is uniform over the arms
    expected = 5000 / 5
    assert ((first - expected) ** 2 / expected).sum() < 20  # chi-square, 4 dof


@pytest.fixture(scope="module")
def figure_2_2():
    return experiments.figure_2_2(runs=2000, steps=1000, seed=0)


def test_figure_2_2_shape(figure_2_2):
    greedy, small, large = (figure_2_2[e] for e in (0.0, 0.01, 0.1))
    last = slice(900, 1000)
    # S&B: epsilon = 0.1 finds the optimal arm about 80 % of the time by step 1000,
    # greedy about a third; average reward about 1.4 against about 1.0
    assert 0.75 < large.optimal[last].mean() < 0.85
    assert 0.28 < greedy.optimal[last].mean() < 0.40
    assert greedy.optimal[last].mean() < small.optimal[last].mean()
    assert small.optimal[last].mean() < large.optimal[last].mean()
    assert 1.30 < large.average_reward[last].mean() < 1.45
    assert 0.95 < greedy.average_reward[last].mean() < 1.10
    assert len(large.average_reward) == len(large.optimal) == 1000
    # the first pull knows nothing: one arm in ten is optimal, the reward is ~0
    for result in (greedy, small, large):
        assert abs(result.optimal[0] - 0.1) < 0.03
        assert abs(result.average_reward[0]) < 0.1


def test_figure_2_3_optimistic_initial_values():
    results = experiments.figure_2_3(runs=1000, steps=1000, seed=0)
    optimistic = results["optimistic, greedy"].optimal
    realistic = results["realistic, epsilon-greedy"].optimal
    # step 11: every arm has been tried once and disappointed; the best looks best
    assert optimistic[10] > realistic[10] + 0.1
    assert optimistic[10] > optimistic[9] + 0.2  # the spike of Figure 2.3
    # it explores more at first, then overtakes
    assert optimistic[11:100].mean() < realistic[11:100].mean()
    assert optimistic[400:].mean() > realistic[400:].mean() + 0.05


def test_figure_2_4_ucb():
    results = experiments.figure_2_4(runs=1000, steps=1000, seed=0)
    ucb = results["UCB, c = 2"].average_reward
    eps = results["epsilon-greedy, epsilon = 0.1"].average_reward
    assert ucb[100:].mean() > eps[100:].mean() + 0.05
    assert ucb[10] > eps[10] + 0.2  # the spike at step 11
    # the first k steps try each arm once: no reward better than chance
    assert abs(ucb[:10].mean()) < 0.1


def test_glie_schedules():
    bed = bandits.testbed(1000, seed=0)
    last = slice(900, 1000)
    constant = bandits.simulate(bed, 1000, epsilon=0.1, seed=1).optimal[last].mean()
    # epsilon_t = min(1, 50 / t) explores early and is greedy in the limit
    glie = bandits.simulate(bed, 1000, epsilon=lambda t: min(1.0, 50 / t), seed=1)
    assert glie.optimal[last].mean() > constant + 0.04
    # epsilon_t = 1 / t is GLIE too, but explores about ln(1000) = 7 times per run
    fast = bandits.simulate(bed, 1000, epsilon=lambda t: 1 / t, seed=1)
    assert fast.optimal[last].mean() < constant - 0.1


def test_constant_step_and_determinism():
    bed = bandits.testbed(50, seed=5)
    a = bandits.simulate(bed, 30, epsilon=0.1, alpha=0.5, Q1=1.0, seed=6)
    b = bandits.simulate(bed, 30, epsilon=0.1, alpha=0.5, Q1=1.0, seed=6)
    np.testing.assert_array_equal(a.average_reward, b.average_reward)
    np.testing.assert_array_equal(a.Q, b.Q)
    # an arm never pulled keeps Q1
    assert (a.Q[a.N == 0] == 1.0).all()


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"epsilon": 1.5}, ValueError),
        ({"epsilon": lambda t: 2.0}, ValueError),
        ({"alpha": 0.0}, ValueError),
        ({"c": -1.0}, ValueError),
        ({"steps": 0}, ValueError),
        ({"Q1": "high"}, TypeError),
    ],
)
def test_bad_arguments(kwargs, error):
    bed = bandits.testbed(3, seed=0)
    with pytest.raises(error):
        bandits.simulate(bed, **{"steps": 5, **kwargs})


def test_bad_testbed():
    with pytest.raises(TypeError, match="Testbed"):
        bandits.simulate(np.zeros((3, 10)))
    with pytest.raises(ValueError):
        bandits.testbed(0)
    with pytest.raises(ValueError):
        bandits.testbed(10, std=-1.0)


def test_testbed_std_zero_starts_every_arm_equal():
    bed = bandits.testbed(4, k=3, seed=0, mean=2.0, std=0.0)
    assert bed.q_star.tolist() == [[2.0] * 3] * 4


@pytest.mark.parametrize("seed", range(5))
def test_gradient_first_two_updates_by_hand(seed):
    # one run: the rewards are average_reward, the actions the counts' increments
    bed = bandits.testbed(1, k=4, seed=seed, mean=4.0)
    alpha, k = 0.3, 4
    one = bandits.simulate(bed, 1, gradient=True, alpha=alpha, baseline=False, seed=9)
    (A1,) = np.flatnonzero(one.N[0])
    R1 = one.average_reward[0]
    H = -alpha * R1 / k * np.ones(k)  # H_2(a) = 0 + alpha R_1 (1[a = A_1] - 1/k)
    H[A1] += alpha * R1
    np.testing.assert_allclose(one.Q[0], H, rtol=1e-12)
    # with the baseline: R_bar_1 = R_1, so the first step changes nothing; at the
    # second pi is still uniform and the baseline (R_1 + R_2) / 2
    first = bandits.simulate(bed, 1, gradient=True, alpha=alpha, seed=9)
    np.testing.assert_array_equal(first.Q, 0.0)
    two = bandits.simulate(bed, 2, gradient=True, alpha=alpha, seed=9)
    R2 = two.average_reward[1]
    A2 = np.argmax(two.N[0] - first.N[0])
    g = alpha * (R2 - (R1 + R2) / 2)
    H = -g / k * np.ones(k)
    H[A2] += g
    assert two.average_reward[0] == R1  # the same draws
    np.testing.assert_allclose(two.Q[0], H, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("baseline", [True, False])
def test_gradient_matches_the_update_step_by_step(baseline):
    # S&B (2.12) in plain Python, fed the actions and rewards simulate drew
    # (a run of n steps repeats the draws of a run of n - 1): from step 2 on pi_t
    # is not uniform, so the -alpha (R - baseline) pi_t(a) term is checked too
    bed = bandits.testbed(1, k=4, seed=3, mean=4.0)
    alpha, steps = 0.5, 8
    kw = {"gradient": True, "alpha": alpha, "baseline": baseline, "seed": 9}
    H, R_bar, N = np.zeros(4), 0.0, np.zeros(4)
    for t in range(1, steps + 1):
        r = bandits.simulate(bed, t, **kw)
        A, R = int(np.argmax(r.N[0] - N)), r.average_reward[t - 1]
        N = r.N[0]
        pi = np.exp(H) / np.exp(H).sum()
        R_bar = R_bar + (R - R_bar) / t if baseline else 0.0
        H = H + alpha * (R - R_bar) * (np.eye(4)[A] - pi)
        np.testing.assert_allclose(r.Q[0], H, rtol=1e-12, atol=1e-12)
    assert np.ptp(H) > 0.1  # the preferences moved apart


def test_gradient_samples_actions_from_the_soft_max():
    # after one step without baseline the preferences differ; the second action
    # of each run must be drawn with probability softmax(H_2)
    bed = bandits.testbed(20_000, k=3, seed=1, mean=1.0)
    kw = {"gradient": True, "alpha": 1.0, "baseline": False, "seed": 2}
    one = bandits.simulate(bed, 1, **kw)
    two = bandits.simulate(bed, 2, **kw)
    pi = np.exp(one.Q) / np.exp(one.Q).sum(axis=1, keepdims=True)
    second = (two.N - one.N).argmax(axis=1)
    counts = np.bincount(second, minlength=3)
    expected = pi.sum(axis=0)
    assert abs(pi[:, 0] - 1 / 3).mean() > 0.05  # far from uniform
    # a sum of independent Bernoullis: z-score of each arm's count
    z = (counts - expected) / np.sqrt((pi * (1 - pi)).sum(axis=0))
    assert np.abs(z).max() < 4


def test_gradient_with_baseline_ignores_a_shift_of_every_reward():
    # R - R_bar is unchanged when every q*(a) moves by 4: the same actions
    # (S&B section 2.8: the baseline adapts to the new level immediately)
    zero = bandits.testbed(300, seed=3, mean=0.0)
    four = bandits.testbed(300, seed=3, mean=4.0)
    kw = {"steps": 200, "gradient": True, "alpha": 0.1, "seed": 4}
    a, b = bandits.simulate(zero, **kw), bandits.simulate(four, **kw)
    np.testing.assert_array_equal(a.N, b.N)
    np.testing.assert_allclose(b.average_reward - a.average_reward, 4.0, atol=1e-9)
    # without it the shift matters: every reward above 0 pushes its arm up
    c = bandits.simulate(zero, baseline=False, **kw)
    d = bandits.simulate(four, baseline=False, **kw)
    assert abs(c.optimal[100:].mean() - d.optimal[100:].mean()) > 0.1


def test_figure_2_5_gradient_bandit():
    results = experiments.figure_2_5(runs=2000, steps=1000, seed=0)
    final = {name: r.optimal[-100:].mean() for name, r in results.items()}
    # the standard error of a step's % optimal is at most sqrt(0.25 / 2000) = 1.1
    # points (the mean of 100 correlated steps is no noisier), so these margins
    # are over 4 standard errors:
    # S&B: with baseline, alpha = 0.1, above 80 % optimal by step 1000
    assert 0.80 < final["alpha = 0.1, with baseline"] < 0.92
    # S&B: "performance is significantly degraded when the baseline is omitted"
    for alpha in ("0.1", "0.4"):
        with_, without = (
            final[f"alpha = {alpha}, {b} baseline"] for b in ("with", "without")
        )
        assert with_ > without + 0.2
    # the larger step learns faster at first, the smaller ends higher
    early = results["alpha = 0.4, with baseline"].optimal[:100].mean()
    assert early > results["alpha = 0.1, with baseline"].optimal[:100].mean() + 0.1
    assert final["alpha = 0.1, with baseline"] > final["alpha = 0.4, with baseline"]


@pytest.fixture(scope="module")
def figure_2_6():
    return experiments.figure_2_6(runs=2000, steps=1000, seed=0)


def test_figure_2_6_grids(figure_2_6):
    grids = {name: s.values.tolist() for name, s in figure_2_6.items()}
    assert grids["epsilon-greedy"] == [2.0**p for p in range(-7, -1)]
    assert grids["gradient bandit"] == [2.0**p for p in range(-5, 2)]
    assert grids["UCB"] == [2.0**p for p in range(-4, 3)]
    assert list(grids)[3].startswith("greedy with optimistic")
    assert list(grids.values())[3] == [0.25, 0.5, 1.0, 2.0, 4.0]
    for s in figure_2_6.values():
        assert s.run_reward.shape == (s.values.size, 2000) and s.steps == 1000


def test_figure_2_6_inverted_u(figure_2_6):
    # S&B: every method does best at an intermediate value of its parameter.
    # Each end lies below the peak by more than 4 standard errors of the
    # difference, run by run on the common testbed
    for name, s in figure_2_6.items():
        peak = int(s.average_reward.argmax())
        assert 0 < peak < s.values.size - 1, name
        for end in (0, -1):
            d = s.run_reward[peak] - s.run_reward[end]
            assert d.mean() > 4 * d.std(ddof=1) / np.sqrt(d.size), (name, end)


def test_figure_2_6_ucb_performs_best(figure_2_6):
    # S&B: "on this problem, UCB seems to perform best". Compared run by run on
    # the common testbed, UCB's best point beats every other method's best by
    # more than 4 standard errors of the paired difference (0.03 = 8 SE against
    # the optimistic method)
    best = {n: s.run_reward[s.average_reward.argmax()] for n, s in figure_2_6.items()}
    ucb = best.pop("UCB")
    for name, other in best.items():
        d = ucb - other
        assert d.mean() > 4 * d.std(ddof=1) / np.sqrt(d.size), name
    # UCB's peak is at c = 1/2 .. 1, and c = 2 of Figure 2.4 is past it
    s = figure_2_6["UCB"]
    assert s.values[s.average_reward.argmax()] in (0.5, 1.0)
    at_2 = s.average_reward[s.values.tolist().index(2.0)]
    assert at_2 < s.average_reward.max() - 0.05


def test_exercise_2_5_sample_averages_fall_behind():
    results = experiments.exercise_2_5(runs=500, steps=10_000, seed=0)
    averages, constant = results["sample averages"], results["constant alpha = 0.1"]
    last = slice(-1000, None)
    assert constant.optimal[last].mean() > averages.optimal[last].mean() + 0.2
    assert constant.average_reward[last].mean() > averages.average_reward[last].mean()
    # run by run over all 10 000 steps: the gap is many standard errors
    d = constant.run_reward - averages.run_reward
    assert d.mean() > 6 * d.std(ddof=1) / np.sqrt(d.size)


def test_walk_leaves_the_testbed_alone_and_is_seeded():
    bed = bandits.testbed(20, seed=0, std=0.0)
    a = bandits.simulate(bed, 50, epsilon=0.1, walk=0.5, seed=1)
    b = bandits.simulate(bed, 50, epsilon=0.1, walk=0.5, seed=1)
    assert (bed.q_star == 0).all()
    np.testing.assert_array_equal(a.average_reward, b.average_reward)
    # the values spread apart: after 50 steps of sd 0.5 the best arm earns more
    # than chance; a stationary all-zero testbed has mean reward 0
    late = a.run_reward.mean()
    flat = bandits.simulate(bed, 50, epsilon=0.1, seed=1).run_reward.mean()
    assert abs(flat) < 4 / np.sqrt(20 * 50) and late > 0.5


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"gradient": True}, ValueError),  # needs alpha
        ({"gradient": True, "alpha": 0.0}, ValueError),
        ({"gradient": True, "alpha": 0.1, "c": 1.0}, ValueError),
        ({"gradient": True, "alpha": 0.1, "epsilon": 0.1}, ValueError),
        ({"gradient": 1, "alpha": 0.1}, TypeError),
        ({"gradient": True, "alpha": 0.1, "baseline": "yes"}, TypeError),
        ({"alpha": 2.0}, ValueError),  # a value step size stays in (0, 1]
        ({"walk": 0.0}, ValueError),
        ({"walk": "0.1"}, TypeError),
    ],
)
def test_bad_gradient_and_walk_arguments(kwargs, error):
    bed = bandits.testbed(3, seed=0)
    with pytest.raises(error):
        bandits.simulate(bed, 5, **kwargs)
