"""Behaviour of the episode sources behind the prediction methods (rlnotes._episodes,
td._Episodes) that the mutation run (scripts/mutate.py) found unchecked: an env's own
TimeLimit under ``runs=``, which episodes count as cut, the cell-observation refusal,
policies over more than two actions, and that only the first episode is seeded."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
import scipy.sparse

import rlnotes as rl
from rlnotes import td
from rlnotes.mc import mc_prediction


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
        one = td.td0_prediction(swapping(5), pi, 2, 0.5, 0.5, seed=0)
        many = td.td0_prediction(swapping(5), pi, 2, 0.5, 0.5, seed=0, runs=3)
        np.testing.assert_array_equal(many, np.tile(one, (3, 1)))
        # the smaller of the two limits wins
        one = td.td0_prediction(swapping(50), pi, 1, 0.5, 0.5, max_steps=4)
        many = td.td0_prediction(swapping(50), pi, 1, 0.5, 0.5, max_steps=4, runs=3)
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
            V = mc_prediction(env, np.ones((n + 1, 1)), 1, 1.0, runs=runs)
            assert np.reshape(V, (-1, n + 1))[-1, 0] == n


def test_runs_refuse_cell_observations():
    env = gym.make("rlnotes/GridWorld4x3-v0")  # (row, col) observations
    with pytest.raises(TypeError, match="with state-index observations, got"):
        mc_prediction(env, np.full((11, 4), 0.25), 1, 1.0, runs=2)


def test_runs_sample_policies_over_four_actions_without_bias():
    env = gym.make("rlnotes/GridWorld4x3-v0", observation="index")
    mdp = env.unwrapped.mdp
    pi = rl.uniform_policy(mdp)
    V = mc_prediction(env, pi, 100, 1.0, seed=0, runs=40)
    assert V.shape == (40, mdp.n_states)
    np.testing.assert_allclose(
        V.mean(axis=0), rl.dp.policy_evaluation(mdp, pi), atol=0.1
    )


@pytest.mark.parametrize(
    "method",
    [
        lambda env, **kw: td.n_step_td_prediction(env, **kw, n=1),
        lambda env, **kw: td.td_lambda_prediction(env, **kw, lam=0.0),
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


def test_runs_over_many_blocks_of_long_episodes_are_unbiased():
    # one state that ends each step with probability 0.01 (reward 1): episodes of 100
    # steps on average, so 200 runs x 60 episodes take several sampling blocks
    P = np.array([[[0.99, 0.01]], [[0.0, 1.0]]])
    mdp = rl.MDP(P, np.array([[1.0], [0.0]]), 1.0, terminal=[False, True])
    env = rl.envs.MDPEnv(mdp, start=0)
    V = mc_prediction(env, np.ones((2, 1)), 60, 1.0, seed=0, runs=200)
    assert V.shape == (200, 2)
    np.testing.assert_allclose(V[:, 0].mean(), 100.0, rtol=0.03)  # V(0) = 1 / 0.01
