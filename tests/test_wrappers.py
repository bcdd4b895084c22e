"""Reward noise, allowed actions and S&B Example 6.7 (rlnotes.learn.wrappers)."""

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl
from rlnotes import examples, wrappers

L, B, A, R = range(4)


@pytest.fixture(scope="module")
def mdp():
    return examples.maximization_bias()


def noise_table(mdp):
    std = np.zeros((mdp.n_states, mdp.n_actions))
    std[B] = 1.0  # S&B: the rewards from B are N(-0.1, 1)
    return std


def test_maximization_bias_model(mdp):
    assert mdp.states == ("L", "B", "A", "R") and mdp.n_actions == 10
    assert mdp.allowed[A].tolist() == [True, True] + [False] * 8
    assert mdp.allowed[B].all()
    assert mdp.P[A, 0, B] == 1.0 and mdp.P[A, 1, R] == 1.0
    assert (mdp.P[B, :, L] == 1.0).all() and (mdp.R[B] == -0.1).all()
    optimum = rl.dp.value_iteration(mdp)
    # right is optimal: V*(A) = 0 > Q*(A, left) = -0.1
    assert optimum.V[A] == pytest.approx(0.0)
    assert optimum.Q[A, 0] == pytest.approx(-0.1)
    assert examples.maximization_bias(3).n_actions == 3
    assert examples.maximization_bias(1).allowed[B].tolist() == [True, False]


def b_rewards(env, n, seed):
    rewards = []
    for i in range(n):
        env.reset(seed=seed if i == 0 else None)
        env.step(0)  # A -> B, reward 0 (no noise there)
        rewards.append(env.step(i % 10)[1])
    return np.array(rewards)


def test_reward_noise_per_state_action(mdp):
    env = wrappers.RewardNoise(rl.envs.MDPEnv(mdp, start="A"), noise_table(mdp), seed=1)
    env.reset(seed=0)
    assert env.step(0)[1] == 0.0  # std 0 in A: the reward is exact
    r = b_rewards(env, 4000, seed=2)
    assert abs(r.mean() + 0.1) < 4 / np.sqrt(len(r))
    assert abs(r.std() - 1.0) < 4 / np.sqrt(2 * len(r))
    # a seeded reset fixes the noise stream
    np.testing.assert_array_equal(b_rewards(env, 20, 5), b_rewards(env, 20, 5))


def test_reward_noise_scalar():
    env = wrappers.RewardNoise(gym.make("rlnotes/RandomWalk-v0"), 0.5)
    env.reset(seed=0)
    rewards = [env.step(1)[1] for _ in range(2)]  # C -> D -> E, expected reward 0
    assert all(r != 0.0 for r in rewards)
    with pytest.raises(RuntimeError):
        wrappers.RewardNoise(gym.make("rlnotes/RandomWalk-v0"), 0.5).step(0)
    with pytest.raises(ValueError):
        wrappers.RewardNoise(gym.make("rlnotes/RandomWalk-v0"), -1.0)
    with pytest.raises(ValueError):
        wrappers.RewardNoise(gym.make("rlnotes/RandomWalk-v0"), np.zeros((2, 2)))
    with pytest.raises(TypeError):
        wrappers.RewardNoise(gym.make("CartPole-v1"), np.zeros((2, 2)))


def test_allowed_actions_explores_only_allowed(mdp):
    agent = rl.agents.QLearningAgent(0.1, 1.0, n_actions=10, epsilon=1.0, seed=0)
    masked = wrappers.AllowedActions(agent, mdp.allowed)
    choices = np.array([masked.predict(A) for _ in range(4000)])
    assert set(choices.tolist()) == {0, 1}
    assert abs((choices == 0).mean() - 0.5) < 0.05
    agent.epsilon = 0.0
    agent.Q[A] = [0.0, 1.0] + [5.0] * 8  # disallowed actions never win
    assert {masked.predict(A) for _ in range(50)} == {1}
    with pytest.raises(ValueError):
        wrappers.AllowedActions(agent, np.ones((4, 3), dtype=bool))
    with pytest.raises(TypeError):
        wrappers.AllowedActions(agent, np.ones((4, 10)))
    with pytest.raises(TypeError):
        wrappers.AllowedActions(object(), mdp.allowed)


def left_share(mdp, agent_class, runs, episodes):
    """Fraction of runs going left from A in each episode (Figure 6.5)."""
    left = np.zeros(episodes)
    for k in range(runs):
        env = wrappers.RewardNoise(
            rl.envs.MDPEnv(mdp, start="A"), noise_table(mdp), seed=k
        )
        agent = agent_class(0.1, 1.0, n_actions=10, epsilon=0.1, seed=k)
        frame = rl.run_episodes(
            wrappers.AllowedActions(agent, mdp.allowed), env, episodes, seed=k
        )
        left += (frame["steps"] == 2).to_numpy()  # left: A -> B -> L
    return left / runs


def test_figure_6_5_double_q_learning_is_less_biased(mdp):
    q = left_share(mdp, rl.agents.QLearningAgent, runs=60, episodes=60)
    double = left_share(mdp, rl.agents.DoubleQLearningAgent, runs=60, episodes=60)
    # S&B Figure 6.5: Q-learning goes left far more often at first; Double
    # Q-learning stays much nearer the 5 % of an epsilon-greedy optimal policy
    assert q[10:60].mean() > double[10:60].mean() + 0.3
    assert q[10:60].mean() > 0.5
    assert double[40:60].mean() < 0.25
