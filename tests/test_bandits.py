"""The 10-armed testbed (rlnotes.bandits) reproduces S&B Figures 2.2-2.4."""

import numpy as np
import pytest

from rlnotes import bandits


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
    return bandits.figure_2_2(runs=2000, steps=1000, seed=0)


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
    results = bandits.figure_2_3(runs=1000, steps=1000, seed=0)
    optimistic = results["optimistic, greedy"].optimal
    realistic = results["realistic, epsilon-greedy"].optimal
    # step 11: every arm has been tried once and disappointed; the best looks best
    assert optimistic[10] > realistic[10] + 0.1
    assert optimistic[10] > optimistic[9] + 0.2  # the spike of Figure 2.3
    # it explores more at first, then overtakes
    assert optimistic[11:100].mean() < realistic[11:100].mean()
    assert optimistic[400:].mean() > realistic[400:].mean() + 0.05


def test_figure_2_4_ucb():
    results = bandits.figure_2_4(runs=1000, steps=1000, seed=0)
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
        bandits.testbed(10, std=0.0)
