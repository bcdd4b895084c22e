"""Behaviour of rlnotes.mc (and td, which shares its set-up) that the mutation run
(scripts/mutate.py) found unchecked: both spaces must be Discrete, array policies
never draw an action out of range, and only the default limit's cuts are warned
about (not an environment's own time limit)."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

from rlnotes.mc import mc_prediction
from rlnotes.td import td0_prediction

METHODS = {
    "mc": lambda env, pi, n, **kw: mc_prediction(env, pi, n, 1.0, **kw),
    "td": lambda env, pi, n, **kw: td0_prediction(env, pi, n, 0.1, 1.0, **kw),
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
    method, monkeypatch, walk5
):
    """A policy row may sum to 1 - 5e-9 (within the check's tolerance); the
    cumulative row is normalised, so a draw near 1 still picks the last action."""
    pi = np.full((7, 2), 0.5)
    pi[:, 1] -= 5e-9  # "right" drawn for u >= 0.5
    monkeypatch.setattr(np.random, "default_rng", lambda seed=None: AlmostOne())
    V = METHODS[method](walk5, pi, 1, V0=0.0, seed=0, max_steps=10)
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


def test_mc_prediction_is_first_visit_by_default(walk5, scripted):
    """C D C D E R, reward 1 at the end, gamma 1: first-visit averages one return
    per state per episode; every-visit counts C and D twice (the same returns
    here, so the sample mean agrees) but with alpha the two differ."""
    path = [1, 0, 1, 1, 1]
    default = mc_prediction(walk5, scripted(path), 1, 1.0, alpha=0.5)
    first = mc_prediction(walk5, scripted(path), 1, 1.0, True, alpha=0.5)
    every = mc_prediction(walk5, scripted(path), 1, 1.0, False, alpha=0.5)
    np.testing.assert_array_equal(default, first)
    np.testing.assert_allclose(first[[3, 4, 5]], [0.5, 0.5, 0.5])
    np.testing.assert_allclose(every[[3, 4, 5]], [0.75, 0.75, 0.5])


@pytest.mark.parametrize("method", METHODS)
def test_a_scalar_V0_that_is_not_a_number_is_named(method, walk5):
    with pytest.raises(
        TypeError, match="^V0 must be an array of numbers, got a string"
    ):
        METHODS[method](walk5, np.full((7, 2), 0.5), 1, V0="0.5")
