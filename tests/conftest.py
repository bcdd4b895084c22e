"""Fixtures shared by the unit-test files (pytest finds them here; no imports)."""

import gymnasium as gym
import pytest


def _scripted(actions):
    """A policy playing ``actions`` in order, whatever the state."""
    it = iter(actions)
    return lambda s, rng: next(it)


@pytest.fixture
def scripted():
    """``scripted(actions)``: a policy ``pi(s, rng)`` that plays ``actions`` in order,
    for episodes worked out by hand."""
    return _scripted


@pytest.fixture
def walk5():
    """S&B's five-state random walk (Example 6.2) as a gymnasium environment."""
    return gym.make("rlnotes/RandomWalk-v0")
