"""The shared control update rules (rlnotes.learn.control) and the vectorised runs that
use them (rlnotes.learn.runs.control_runs), against the scalar agents."""

import numpy as np
import pytest

import rlnotes as rl
from rlnotes import control, examples, runs


@pytest.fixture
def batch():
    rng = np.random.default_rng(7)
    q1 = rng.integers(-2, 3, size=(50, 4)).astype(float)  # integer values: ties
    r = rng.normal(size=50)
    done = rng.random(50) < 0.3
    a1 = rng.integers(4, size=50)
    return q1, r, done, a1


def test_one_transition_and_many_give_the_same_targets(batch):
    q1, r, done, a1 = batch
    many = {
        "q": control.q_learning_target(r, 0.9, q1, done),
        "sarsa": control.sarsa_target(r, 0.9, q1, a1, done),
        "expected": control.expected_sarsa_target(r, 0.9, q1, 0.2, done),
    }
    for k in range(len(r)):
        one = {
            "q": control.q_learning_target(float(r[k]), 0.9, q1[k], bool(done[k])),
            "sarsa": control.sarsa_target(
                float(r[k]), 0.9, q1[k], a1[k], bool(done[k])
            ),
            "expected": control.expected_sarsa_target(
                float(r[k]), 0.9, q1[k], 0.2, bool(done[k])
            ),
        }
        for name, value in one.items():
            assert value == pytest.approx(many[name][k], rel=1e-15, abs=1e-15)
    np.testing.assert_array_equal(many["q"][done], r[done])  # no bootstrap at the end
    np.testing.assert_array_equal(many["sarsa"][done], r[done])
    mean = q1.mean(axis=1)  # epsilon = 1: the plain mean
    np.testing.assert_allclose(
        control.expected_sarsa_target(r, 1.0, q1, 1.0, np.zeros(50, bool)), r + mean
    )


def test_epsilon_greedy_probabilities_split_the_greedy_share_among_ties(batch):
    q1 = batch[0]
    pi = control.epsilon_greedy_probabilities(q1, 0.2)
    np.testing.assert_allclose(pi.sum(axis=1), 1.0)
    best = q1 == q1.max(axis=1, keepdims=True)
    np.testing.assert_allclose(pi[~best], 0.05)
    np.testing.assert_allclose((pi * best).sum(axis=1), 0.8 + 0.05 * best.sum(axis=1))


def test_greedy_breaks_ties_uniformly_and_respects_allowed():
    rng = np.random.default_rng(0)
    q = np.tile([1.0, 3.0, 3.0, 3.0], (30_000, 1))
    counts = np.bincount(control.greedy(q, rng), minlength=4) / len(q)
    np.testing.assert_allclose(counts, [0, 1 / 3, 1 / 3, 1 / 3], atol=0.01)
    allowed = np.tile([True, True, False, True], (len(q), 1))
    a = control.greedy(q, rng, allowed)
    assert set(np.unique(a)) == {1, 3}
    a = control.epsilon_greedy(q, 1.0, rng, allowed)  # explores among allowed only
    np.testing.assert_allclose(
        np.bincount(a, minlength=4) / len(q), [1 / 3, 1 / 3, 0, 1 / 3], atol=0.01
    )


def test_move_is_the_td_step():
    Q = np.zeros((2, 3, 2))
    control.move(
        Q,
        (np.array([0, 1]), np.array([2, 0]), np.array([1, 1])),
        np.array([2.0, -4.0]),
        np.array([0.5, 0.25]),
    )
    assert Q[0, 2, 1] == 1.0 and Q[1, 0, 1] == -1.0 and np.count_nonzero(Q) == 2


def agents_q(cls, n_runs, episodes, alpha, epsilon):
    walk = examples.random_walk()
    out = np.zeros((n_runs, walk.n_states, 2))
    for i in range(n_runs):
        env = rl.envs.MDPEnv(walk, start="C")
        agent = cls(alpha, 1.0, n_actions=2, epsilon=epsilon, seed=i)
        rl.run_episodes(agent, env, episodes, seed=i)
        out[i] = agent.Q.to_array(range(walk.n_states))
    return out.sum(axis=(1, 2))  # the sum of all action values of a run


@pytest.mark.parametrize(
    "cls, method",
    [
        (rl.agents.SarsaAgent, "sarsa"),
        (rl.agents.ExpectedSarsaAgent, "expected_sarsa"),
        (rl.agents.QLearningAgent, "q_learning"),
    ],
)
def test_control_runs_learn_what_the_agents_learn(cls, method):
    n_runs, episodes, alpha, epsilon = 200, 4, 0.5, 0.5
    slow = agents_q(cls, n_runs, episodes, alpha, epsilon)
    walk = examples.random_walk()
    for together in (True, False):
        out = runs.control_runs(
            walk,
            4000,
            episodes,
            alpha,
            epsilon,
            method=method,
            start=walk.index("C"),
            seed=1,
            together=together,
        )
        fast = out.Q.sum(axis=(1, 2))
        se = np.sqrt(slow.var() / n_runs + fast.var() / 4000)
        assert abs(slow.mean() - fast.mean()) < 4 * se
        assert (out.steps > 0).all() and (out.returns == 1.0).sum() > 0


def test_control_runs_records_returns_and_keeps_the_episode_order():
    walk = examples.random_walk()
    for together in (True, False):
        out = runs.control_runs(
            walk, 50, 6, 0.5, 0.3, method="sarsa", start=3, seed=0, together=together
        )
        assert set(np.unique(out.returns)) <= {0.0, 1.0}  # +1 only on the right exit
        assert (out.steps >= 3).all()  # at least three steps from C to either end
        first_right = out.first_action == 1
        assert 0 < first_right.mean() < 1


def test_control_runs_arguments():
    walk = examples.random_walk()
    with pytest.raises(ValueError, match="method"):
        runs.control_runs(walk, 2, 2, method="td")
    with pytest.raises(ValueError, match="alpha"):
        runs.control_runs(walk, 2, 2, alpha=[0.5, 0.0], start=3)
    with pytest.raises(ValueError, match="expected_sarsa"):
        runs.control_runs(
            examples.maximization_bias(), 2, 2, method="expected_sarsa", start=2
        )
