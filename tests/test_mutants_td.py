"""Behaviour of rlnotes.td that the mutation run (scripts/mutate.py) found unchecked:
the defaults of n-step TD and TD(lambda), their messages naming the bad argument,
and their episode-limit warnings (td0's are in test_prediction / test_mutants_mc)."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl
from rlnotes import td

#: The three online methods with the arguments that make them comparable.
METHODS = {
    "td0_prediction": lambda env, pi, episodes, **kw: td.td0_prediction(
        env, pi, episodes, 0.1, 0.9, **kw
    ),
    "n_step_td_prediction": lambda env, pi, episodes, **kw: td.n_step_td_prediction(
        env, pi, 2, episodes, 0.1, 0.9, **kw
    ),
    "td_lambda_prediction": lambda env, pi, episodes, **kw: td.td_lambda_prediction(
        env, pi, 0.5, episodes, 0.1, 0.9, **kw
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
        td.n_step_td_prediction(walk5, pi, 0, 1, 0.1, 1.0)
    with pytest.raises(TypeError, match=r"^n must be an integer, got 2\.0$"):
        td.n_step_td_prediction(walk5, pi, 2.0, 1, 0.1, 1.0)


def test_lam_and_traces_messages_name_them(walk5):
    pi = np.full((7, 2), 0.5)
    with pytest.raises(ValueError, match=r"^lam must be in \[0, 1\], got 1\.5$"):
        td.td_lambda_prediction(walk5, pi, 1.5, 1, 0.1, 1.0)
    with pytest.raises(ValueError, match="^traces must be 'accumulating' or"):
        td.td_lambda_prediction(walk5, pi, 0.5, 1, 0.1, 1.0, traces="dutch")


@pytest.mark.parametrize("name", METHODS)
def test_alpha_none_is_refused_by_every_td_method(name, walk5):
    call = {
        "td0_prediction": lambda: td.td0_prediction(walk5, None, 1, None, 1.0),
        "n_step_td_prediction": lambda: td.n_step_td_prediction(
            walk5, None, 2, 1, None, 1.0
        ),
        "td_lambda_prediction": lambda: td.td_lambda_prediction(
            walk5, None, 0.5, 1, None, 1.0
        ),
    }[name]
    with pytest.raises(TypeError, match=r"^alpha must be a real number in \(0, 1\]"):
        call()
