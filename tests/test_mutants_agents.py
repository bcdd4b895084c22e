"""Behaviour of rlnotes.agents that the mutation run (scripts/mutate.py) found
unchecked: numpy states and actions as the environments give them, epsilon's exact
meaning (explore when u < epsilon), the fair coin of Double Q-learning, the read-only
default row, refused rewards, and the Shortest-Path Memory Agent's goals and moves."""

import numpy as np
import pytest

from rlnotes import agents as A


class Uniforms:
    """A stand-in generator: ``random()`` returns the given numbers in turn;
    ``integers(n)`` returns n - 1 (the last action), so exploration is visible."""

    def __init__(self, *u):
        self.u = list(u)

    def random(self):
        return self.u.pop(0)

    def integers(self, n):
        return n - 1


# -- states and actions as numpy values -------------------------------------------
def test_numpy_states_become_python_keys():
    """Observations from gymnasium are numpy values; Q's keys (printed in the
    notebooks) are plain ints and tuples of ints, whatever came in first."""
    agent = A.QLearningAgent(0.5, 1.0, n_actions=2)
    agent.learn((np.int64(0), np.int64(1)), 0, 1.0, np.int64(5), False)
    agent.learn(np.int64(5), 1, 1.0, (np.int64(0), 1), True)
    assert list(agent.Q) == [(0, 1), 5]
    for key in agent.Q:
        parts = key if isinstance(key, tuple) else (key,)
        assert all(type(x) is int for x in parts)
    assert type(A.state_key(np.int64(3))) is int
    assert type(A.state_key(np.str_("s"))) is str
    assert [type(x) for x in A.state_key((np.int64(0), 1))] == [int, int]
    assert [type(x) for x in A.state_key((1, np.int64(0)))] == [int, int]


@pytest.mark.parametrize("n_actions", [1, 4])
def test_numpy_integer_actions_are_accepted_at_both_ends(n_actions):
    """``env.action_space.sample()`` is a numpy integer: 0 and n - 1 are actions,
    n is not."""
    agent = A.QLearningAgent(1.0, 1.0, n_actions=n_actions)
    agent.learn(0, np.int64(0), 1.0, 1, True)
    agent.learn(0, np.int64(n_actions - 1), 2.0, 1, True)
    assert agent.Q[0][0] == (2.0 if n_actions == 1 else 1.0)
    assert agent.Q[0][n_actions - 1] == 2.0
    for bad in (n_actions, -1):
        with pytest.raises(
            ValueError, match=rf"action must be in \[0, {n_actions - 1}"
        ):
            agent.learn(0, np.int64(bad), 0.0, 1, True)


@pytest.mark.parametrize("r", [True, np.bool_(False)])
def test_a_bool_reward_is_refused(r):
    agent = A.SarsaAgent(0.5, 0.9, n_actions=2)
    with pytest.raises(TypeError, match="reward must be a real number"):
        agent.learn(0, 1, r, 1, False)
    assert len(agent.Q) == 0


@pytest.mark.parametrize("r", [np.float64(np.inf), np.float32(-np.inf)])
def test_an_infinite_numpy_reward_is_refused(r):
    agent = A.SarsaAgent(0.5, 0.9, n_actions=2)
    with pytest.raises(ValueError, match="reward must be finite"):
        agent.learn(0, 1, r, 1, False)


def test_q_rows_set_by_hand_are_checked_and_named():
    agent = A.QLearningAgent(0.5, 0.9, n_actions=3)
    with pytest.raises(ValueError, match=r"^Q\[s\] must have shape \(3,\), got \(2,\)"):
        agent.Q[0] = [1.0, 2.0]
    with pytest.raises(TypeError, match=r"^Q\[s\] must be an array of numbers"):
        agent.Q[0] = "abc"


def test_the_default_row_of_unseen_states_is_read_only():
    """``peek`` returns one shared default row for every unseen state: writing into
    it would change the value of every state not seen yet."""
    agent = A.QLearningAgent(0.5, 0.9, n_actions=2, initial_value=1.5)
    row = agent.Q.peek("unseen")
    with pytest.raises(ValueError, match="read-only"):
        row[0] = 9.0
    np.testing.assert_array_equal(agent.Q.peek("other"), [1.5, 1.5])


# -- epsilon and the coins: u ~ U[0, 1) -------------------------------------------
def test_epsilon_is_the_exact_probability_of_exploring():
    """With u uniform on [0, 1), the agent explores when u < epsilon: epsilon = 0
    never explores (not even on u = 0.0) and epsilon = 0.25 explores on u just
    below 0.25, not on 0.25."""
    agent = A.QLearningAgent(0.5, 1.0, n_actions=4, epsilon=0.0)
    agent.Q[0] = [1.0, 0.0, 0.0, 0.0]
    agent.rng = Uniforms(0.0)
    assert agent.predict(0) == 0
    agent.epsilon = 0.25
    agent.rng = Uniforms(np.nextafter(0.25, 0), 0.25)
    assert agent.predict(0) == 3  # explored: integers(4) -> 3
    assert agent.predict(0) == 0  # greedy


def test_double_q_updates_each_table_on_half_of_the_uniforms():
    """QA is updated when u < 0.5, QB when u >= 0.5: [0, 0.5) and [0.5, 1) hold
    the same number of the generator's doubles, so the coin is exactly fair."""
    for u, updated in ((0.5, "QB"), (np.nextafter(0.5, 0), "QA")):
        agent = A.DoubleQLearningAgent(1.0, 0.9, n_actions=2)
        agent.rng = Uniforms(u)
        agent.learn(0, 1, 1.0, 1, True)
        other = "QA" if updated == "QB" else "QB"
        assert getattr(agent, updated)[0][1] == 1.0
        assert getattr(agent, other)[0][1] == 0.0
        assert agent.Q[0][1] == 0.5


# -- the Shortest-Path Memory Agent -----------------------------------------------
def test_shortest_path_memory_agent_remembers_only_rewarded_ends():
    """A terminal transition with reward 0 (a hole in FrozenLake, an obstacle) is
    not a goal; a positive reward that does not end the episode is not one either."""
    agent = A.ShortestPathMemoryAgent(seed=0)
    agent.learn((0, 0), A.DOWN, 0.0, (1, 0), True)
    agent.learn((0, 0), A.RIGHT, 0.5, (0, 1), False)
    assert agent.goals == set()
    agent.learn((0, 0), A.RIGHT, 0.5, (0, 1), True)
    assert agent.goals == {(0, 1)}


def test_shortest_path_memory_agent_walks_at_random_on_four_actions():
    """Without a goal, and on the goal itself, the move is uniform over the four
    actions (and only those)."""
    agent = A.ShortestPathMemoryAgent(seed=0)
    assert {agent.predict((1, 1)) for _ in range(200)} == {0, 1, 2, 3}
    agent.learn((1, 1), A.RIGHT, 1.0, (1, 2), True)
    assert {agent.predict((1, 2)) for _ in range(200)} == {0, 1, 2, 3}


def test_shortest_path_memory_agent_one_step_away():
    """One row or one column from the goal: the step that reaches it."""
    agent = A.ShortestPathMemoryAgent()
    agent.learn((3, 3), A.DOWN, 1.0, (3, 4), True)
    moves = {(2, 4): A.DOWN, (4, 4): A.UP, (3, 3): A.RIGHT, (3, 5): A.LEFT}
    assert {s: agent.predict(s) for s in moves} == moves
    # Rows first: off by a row and a column, it moves along the rows.
    assert agent.predict((2, 3)) == A.DOWN and agent.predict((4, 5)) == A.UP
