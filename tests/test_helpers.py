"""The chapters' glue, in rlnotes.learn.helpers, reproduces their printed numbers."""

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl
from rlnotes import experiments, helpers


def coin(s, rng):
    return int(rng.integers(2))


def test_random_agent_has_the_template_api():
    agent = helpers.RandomAgent(4, seed=0)
    actions = [agent.predict((0, 0)) for _ in range(4000)]
    counts = np.bincount(actions, minlength=4)
    assert ((counts - 1000) ** 2 / 1000).sum() < 20  # chi-square, 3 dof
    env = gym.make("rlnotes/GridWorld4x3-v0", max_episode_steps=20)
    frame = rl.run_episodes(helpers.RandomAgent(4, seed=1), env, 5, seed=7)
    assert len(frame) == 5
    with pytest.raises(ValueError):
        helpers.RandomAgent(0)


def test_discretizer_cartpole():
    d = helpers.Discretizer.cartpole()
    assert d.n_states == 10**4
    assert d(np.zeros(4)) == (5, 5, 5, 5)
    assert d([-10.0, 10.0, -0.2, 0.34]) == (0, 9, 0, 5)
    env = gym.make("CartPole-v1")
    assert d.limits[2] == env.unwrapped.theta_threshold_radians
    with pytest.raises(ValueError):
        d([0.0, 0.0])
    with pytest.raises(ValueError):
        helpers.Discretizer([1.0, -1.0])


def test_discretizer_reproduces_chapter_0():
    # chapter 0: 200 random CartPole episodes visit 240 of the 10^4 cells
    env = gym.make("CartPole-v1")
    d = helpers.Discretizer.cartpole()
    env.action_space.seed(2)
    visited = set()
    for seed in range(200):
        for step in rl.loop.rollout(
            env, lambda s: env.action_space.sample(), seed=1000 + seed
        ):
            visited.update([d(step.s), d(step.s1)])
    assert len(visited) == 240


def test_mc_estimates_reproduce_chapter_6():
    walk = gym.make("rlnotes/RandomWalk-v0")
    V, Q = helpers.mc_estimates(walk, coin, 1000, first_visit=False, gamma=1.0, seed=0)
    # the every-visit table of chapter 6 (rounded as printed)
    assert V[1:6].round(3).tolist() == [0.174, 0.341, 0.513, 0.682, 0.835]
    assert Q[1:6, 1].round(3).tolist() == [0.327, 0.505, 0.685, 0.835, 1.0]
    assert Q[1:6, 0].round(3).tolist() == [0.0, 0.174, 0.346, 0.529, 0.675]
    # every-visit V agrees with mc_prediction's (the chapter's check)
    every = rl.mc.mc_prediction(walk, coin, 1000, first_visit=False, gamma=1.0, seed=0)
    np.testing.assert_allclose(V, every, atol=1e-12)
    first, _ = helpers.mc_estimates(walk, coin, 1000, gamma=1.0, seed=0)
    np.testing.assert_allclose(
        first, rl.mc.mc_prediction(walk, coin, 1000, gamma=1.0, seed=0), atol=1e-12
    )
    mdp = walk.unwrapped.mdp
    Q_true = rl.q_from_v(mdp, mdp.mrp(rl.uniform_policy(mdp)).values())
    assert np.abs(Q - Q_true)[1:6].max() < 0.05


def test_sample_episodes():
    walk = gym.make("rlnotes/RandomWalk-v0")
    episodes = helpers.sample_episodes(walk, coin, 3, seed=9)
    assert len(episodes) == 3 and all(e[-1].terminated for e in episodes)
    again = helpers.sample_episodes(walk, coin, 3, seed=9)
    assert [[t.s for t in e] for e in episodes] == [[t.s for t in e] for e in again]
    with pytest.raises(TypeError):
        helpers.sample_episodes(walk, np.full((7, 2), 0.5), 3)


def test_greedy_path():
    maze = gym.make("rlnotes/Maze-5x5-v0")
    mdp = maze.unwrapped.mdp
    agent = rl.agents.QLearningAgent(0.5, 0.95, n_actions=4, epsilon=0.0, seed=0)
    optimum = rl.dp.value_iteration(mdp)
    for s, state in enumerate(mdp.states):
        agent.Q[state] = optimum.Q[s]
    path = helpers.greedy_path(maze, agent)
    assert path[0] == (0, 0) and path[-1] == (4, 4)
    assert len(path) - 1 == 8  # along the top and down the right: shortest
    # a Q table of zeros goes up (index 0) into the wall until the step limit
    stuck = rl.agents.QLearningAgent(0.5, 0.95, n_actions=4, epsilon=0.0)
    assert helpers.greedy_path(maze, stuck, max_steps=5) == [(0, 0)] * 6
    # a DP policy as a callable act(s) walks the same shortest path
    dp_act = lambda s: int(np.argmax(optimum.policy[mdp.index(s)]))  # noqa: E731
    assert helpers.greedy_path(maze, dp_act) == path
    with pytest.raises(TypeError, match="Q table or be a callable"):
        helpers.greedy_path(maze, object())


def test_greedy_episode_transitions():
    maze = gym.make("rlnotes/Maze-5x5-v0")
    mdp = maze.unwrapped.mdp
    optimum = rl.dp.value_iteration(mdp)
    agent = rl.agents.QLearningAgent(0.5, 0.95, n_actions=4, epsilon=0.5, seed=0)
    for s, state in enumerate(mdp.states):
        agent.Q[state] = optimum.Q[s]
    before = {s: q.copy() for s, q in agent.Q.items()}
    rng_state = agent.rng.bit_generator.state
    episode = helpers.greedy_episode(maze, agent)
    # greedy in Q although epsilon = 0.5: no exploration, and nothing learned or drawn
    assert [t.a for t in episode] == [
        int(np.argmax(optimum.Q[mdp.index(t.s)])) for t in episode
    ]
    assert len(agent.Q) == len(before)
    assert all(np.array_equal(agent.Q[s], q) for s, q in before.items())
    assert agent.rng.bit_generator.state == rng_state
    # the transitions chain, end at the goal, and their states are greedy_path's
    assert all(a.s1 == b.s for a, b in zip(episode[:-1], episode[1:], strict=True))
    assert episode[-1].terminated and not any(t.terminated for t in episode[:-1])
    assert episode[-1].s1 == (4, 4) and [t.r for t in episode] == [-0.1] * 7 + [1.0]
    path = helpers.greedy_path(maze, agent)
    assert [t.s for t in episode] + [episode[-1].s1] == path
    # ties go to the lowest index: equal Q rows act 0 (up), cut at max_steps
    stuck = rl.agents.QLearningAgent(0.5, 0.95, n_actions=4, epsilon=0.0, seed=3)
    cut = helpers.greedy_episode(maze, stuck, max_steps=3)
    assert [t.a for t in cut] == [0, 0, 0]
    assert cut[-1].truncated and not cut[-1].terminated


def test_example_6_2_reproduces_chapter_6():
    curves = experiments.example_6_2({"TD": (0.1,)}, runs=100)
    curve = curves[("TD", 0.1)]
    assert len(curve) == 101
    # chapter 6's table (100 runs, seed 0): RMS after 10 and 100 episodes, mean over
    # episodes 1-100
    assert round(curve[10], 3) == 0.128
    assert round(curve[100], 3) == 0.056
    assert round(curve[1:].mean(), 3) == 0.068
    # every method and step size sees the same episodes: the TD curve does not
    # depend on which other curves are computed with it
    both = experiments.example_6_2({"MC": (0.02,), "TD": (0.05, 0.1)}, runs=100)
    np.testing.assert_array_equal(both[("TD", 0.1)], curve)
    with pytest.raises(ValueError):
        experiments.example_6_2({"Sarsa": (0.1,)})
