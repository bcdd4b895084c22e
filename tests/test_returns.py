"""Returns: the lecture's G cells, reproduced digit for digit."""

import random

import numpy as np
import pytest

import rlnotes as rl


def lecture_G(t, gamma, r_fn):
    """The lecture's own ``G`` (In [23]), copied verbatim as the reference."""
    v = 0
    for step in range(t):
        v += gamma**step * r_fn()
    return v


def seeded_rewards(n=100, seed=42):
    rng = random.Random()
    rng.seed(seed)
    return [rng.random() for _ in range(n)]


LECTURE_CELLS = [
    # (steps, gamma, printed output of the lecture)
    (100, 0.99, 63.396765872677015),
    (100000, 0.99, 99.99999999999925),
    (100000, 0.25, 1.3333333333333333),
]


@pytest.mark.parametrize(("steps", "gamma", "expected"), LECTURE_CELLS)
def test_constant_rewards_reproduce_the_lecture_exactly(steps, gamma, expected):
    assert rl.discounted_return([1] * steps, gamma) == expected
    assert lecture_G(t=steps, gamma=gamma, r_fn=lambda: 1) == expected


def test_random_rewards_reproduce_the_lecture_exactly():
    assert rl.discounted_return(seeded_rewards(), 0.99) == 29.809815542048387
    rng = random.Random()
    rng.seed(42)
    G = lecture_G(t=100, gamma=0.99, r_fn=lambda: rng.random())
    assert G == 29.809815542048387


@pytest.mark.parametrize("gamma", [0.0, 0.3, 0.9, 1.0])
def test_discounted_return_agrees_with_the_lecture_function(gamma):
    rewards = seeded_rewards(57, seed=7)
    it = iter(rewards)
    assert rl.discounted_return(rewards, gamma) == lecture_G(
        57, gamma, lambda: next(it)
    )


def test_discounted_return_accepts_arrays_and_returns_a_float():
    G = rl.discounted_return(np.array([1, 2, 3]), 0.5)
    assert G == 1 + 0.5 * 2 + 0.25 * 3
    assert type(G) is float


def test_discounted_return_edge_cases():
    assert rl.discounted_return([], 0.9) == 0.0
    assert type(rl.discounted_return([], 0.9)) is float
    assert rl.discounted_return([5.0, 7.0, 9.0], 0.0) == 5.0  # gamma^0 = 1
    assert rl.discounted_return([5.0, 7.0, 9.0], 1.0) == 21.0
    assert rl.discounted_return((-2.0,), 0.99) == -2.0


def test_returns_gives_G_t_for_every_step():
    G = rl.returns([1.0, 2.0, 3.0], 0.5)
    np.testing.assert_array_equal(G, [2.75, 3.5, 3.0])
    assert G.dtype == float


def test_returns_satisfies_the_recursion_and_matches_discounted_return():
    rewards = np.array(seeded_rewards(40, seed=3))
    gamma = 0.9
    G = rl.returns(rewards, gamma)
    assert G.shape == (40,)
    assert G[-1] == rewards[-1]
    np.testing.assert_allclose(G[:-1], rewards[:-1] + gamma * G[1:], rtol=0, atol=0)
    for t in range(40):
        assert G[t] == pytest.approx(rl.discounted_return(rewards[t:], gamma), 1e-12)


def test_returns_of_an_empty_episode_is_empty():
    G = rl.returns([], 0.9)
    assert G.shape == (0,)


def test_returns_does_not_modify_its_input():
    rewards = np.array([1.0, 2.0])
    rl.returns(rewards, 1.0)
    np.testing.assert_array_equal(rewards, [1.0, 2.0])
