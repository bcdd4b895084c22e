"""Tabular agents: textbook behaviour (S&B Examples 6.5, 6.6), the lecture's maze,
the template API (SARSA's next action, traces, schedules) and input validation."""

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl
from rlnotes import agents as A
from rlnotes import schedules as S
from rlnotes.learn.loop import rollout

SEEDS = range(5)


def train(cls, env_id, episodes, seed, lr=0.5, discount=1.0, **kwargs):
    env = gym.make(env_id)
    agent = cls(lr, discount, n_actions=4, epsilon=0.1, seed=seed, **kwargs)
    frame = rl.run_episodes(agent, env, episodes, seed=seed)
    return agent, env, frame


def greedy_states(agent, env, max_steps=100):
    """The states visited by the greedy policy from the start (start included)."""
    agent.epsilon = 0.0
    steps = list(rollout(env, agent.predict, max_steps=max_steps))
    return [steps[0].s] + [step.s1 for step in steps]


# -- Sutton & Barto Example 6.6: cliff walking -----------------------------------------
@pytest.fixture(scope="module")
def cliff():
    runs = {}
    for cls in (A.QLearningAgent, A.SarsaAgent):
        runs[cls] = [train(cls, "CliffWalking-v1", 500, seed) for seed in SEEDS]
    return runs


def test_q_learning_greedy_path_is_the_cliff_edge(cliff):
    edge = [36, 24, *range(25, 36), 47]  # up, right along row 2, down to the goal
    for agent, env, _ in cliff[A.QLearningAgent]:
        assert greedy_states(agent, env) == edge  # 13 steps


def test_sarsa_takes_the_safer_longer_path(cliff):
    for agent, env, _ in cliff[A.SarsaAgent]:
        path = greedy_states(agent, env)
        assert path[-1] == 47 and 13 < len(path) - 1 < 100
        assert min(path) < 12  # up to the top row, two rows away from the cliff


def test_sarsa_online_return_is_higher_than_q_learning(cliff):
    """S&B Example 6.6 (its unnumbered graph of online returns): about -25 for SARSA,
    about -50 for Q-learning (it falls off)."""
    last = {
        cls: np.mean([frame["return"].iloc[-100:].mean() for *_, frame in runs])
        for cls, runs in cliff.items()
    }
    assert last[A.SarsaAgent] > last[A.QLearningAgent]
    assert -30 < last[A.SarsaAgent] < -20
    assert -60 < last[A.QLearningAgent] < -40


# -- Sutton & Barto Example 6.5: windy gridworld ---------------------------------------
@pytest.fixture(scope="module")
def windy():
    runs = {}
    for cls in (A.QLearningAgent, A.SarsaAgent):
        runs[cls] = [train(cls, "rlnotes/WindyGridworld-v0", 500, s) for s in SEEDS]
    return runs


@pytest.fixture(scope="module")
def epsilon_greedy_optimum():
    """Expected episode length of the epsilon-greedy optimal policy (the book's 17)."""
    mdp = rl.examples.windy_gridworld()
    Q = rl.dp.value_iteration(mdp).Q
    best = Q == Q.max(axis=1, keepdims=True)
    pi = 0.1 / 4 + 0.9 * best / best.sum(axis=1, keepdims=True)
    V = rl.dp.policy_evaluation(mdp, pi)
    return -V[mdp.index((3, 0))]


def test_epsilon_greedy_optimum_is_about_17(epsilon_greedy_optimum):
    assert epsilon_greedy_optimum == pytest.approx(17.05, abs=0.01)


def test_q_learning_finds_the_15_step_path_in_the_wind(windy, epsilon_greedy_optimum):
    for agent, env, _ in windy[A.QLearningAgent]:
        assert len(greedy_states(agent, env)) - 1 == 15
    online = np.mean(
        [f["steps"].iloc[-100:].mean() for *_, f in windy[A.QLearningAgent]]
    )
    assert online == pytest.approx(epsilon_greedy_optimum, abs=0.5)


def test_sarsa_episodes_settle_a_few_steps_above_15(windy, epsilon_greedy_optimum):
    # No epsilon-soft policy averages fewer steps than the optimum's 17.05; with the
    # constant alpha = 0.5 SARSA's estimates keep moving and it averages about 21.
    online = np.mean([f["steps"].iloc[-100:].mean() for *_, f in windy[A.SarsaAgent]])
    assert epsilon_greedy_optimum < online < 23
    for agent, env, _ in windy[A.SarsaAgent]:
        assert 15 <= len(greedy_states(agent, env)) - 1 < 20


# -- every agent on the lecture's maze -------------------------------------------------
MAZE_AGENTS = [
    (A.QLearningAgent, {}),
    (A.SarsaAgent, {}),
    (A.ExpectedSarsaAgent, {}),
    (A.DoubleQLearningAgent, {}),
    # Traces spread each error over many pairs: a smaller step size.
    (A.SarsaLambdaAgent, {"lr": 0.3, "lam": 0.9}),
    (A.SarsaLambdaAgent, {"lr": 0.3, "lam": 0.9, "trace": "replacing"}),
    (A.WatkinsQLambdaAgent, {"lr": 0.3, "lam": 0.9}),
    # Truncated episodes are discarded, so untried actions must not look better
    # than tried ones: start at the worst return, -0.1 / (1 - 0.95) = -2.
    (A.MonteCarloControlAgent, {"lr": None, "initial_value": -2.0}),
]


@pytest.mark.parametrize(("cls", "kwargs"), MAZE_AGENTS)
def test_every_agent_finds_the_8_step_path_through_the_maze(cls, kwargs):
    kwargs = {"lr": 0.5, **kwargs}
    for seed in range(3):
        agent, env, _ = train(
            cls, "rlnotes/Maze-5x5-v0", 200, seed, discount=0.95, **kwargs
        )
        path = greedy_states(agent, env)
        assert path[-1] == (4, 4) and len(path) - 1 == 8


def test_shortest_path_memory_agent_goes_straight_to_a_remembered_goal():
    env = gym.make("rlnotes/Assignment-v0")
    agent = A.ShortestPathMemoryAgent(seed=3)
    frame = rl.run_episodes(agent, env, 30, seed=3)
    assert agent.goals <= {(2, 2), (3, 8)}  # goals only, never the obstacles
    first = frame.index[frame["return"] > 0][0]
    goal = agent.selected_goal
    later = frame.iloc[first + 1 :]
    assert (later["steps"] == goal[0] + goal[1]).all()  # Manhattan distance from (0, 0)
    assert (later["return"] == 1).all()


def test_shortest_path_memory_agent_directions():
    agent = A.ShortestPathMemoryAgent()
    agent.learn((2, 1), A.RIGHT, 1.0, (2, 2), True)
    agent.learn((5, 5), A.UP, -1.0, (4, 5), True)  # an obstacle is not a goal
    assert agent.goals == {(2, 2)}
    moves = {(0, 2): A.DOWN, (3, 2): A.UP, (2, 0): A.RIGHT, (2, 5): A.LEFT}
    assert {s: agent.predict(s) for s in moves} == moves
    assert (A.UP, A.DOWN, A.RIGHT, A.LEFT) == tuple(
        rl.grid.ACTIONS.index(a) for a in ("up", "down", "right", "left")
    )


# -- the update rules, one transition at a time ----------------------------------------
def test_sarsa_bootstraps_from_the_action_it_takes_next():
    sarsa = A.SarsaAgent(0.5, 1.0, n_actions=2, epsilon=1.0, seed=0)
    q = A.QLearningAgent(0.5, 1.0, n_actions=2, epsilon=1.0, seed=0)
    taken = set()
    for s in range(20):
        for agent in (sarsa, q):
            agent.Q[100 + s] = [0.0, 10.0]
            agent.learn(s, 0, 1.0, 100 + s, False)
        a1 = sarsa.predict(100 + s)
        taken.add(a1)
        assert sarsa.Q[s][0] == 0.5 * (1.0 + [0.0, 10.0][a1])
        assert q.Q[s][0] == 0.5 * (1.0 + 10.0)
    assert taken == {0, 1}


def test_sarsa_pending_action_is_only_used_for_its_state():
    agent = A.SarsaAgent(0.5, 1.0, n_actions=4, epsilon=0.0, seed=0)
    agent.Q[1] = [0, 0, 5, 0]
    agent.Q[2] = [0, 7, 0, 0]
    agent.learn(0, 0, 0.0, 1, False)  # pending: action 2 in state 1
    assert agent.predict(2) == 1
    agent.Q[1] = [9, 0, 0, 0]
    assert agent.predict(1) == 0  # the pending action was dropped


def test_terminal_transitions_do_not_bootstrap():
    for cls in (A.QLearningAgent, A.SarsaAgent, A.ExpectedSarsaAgent):
        agent = cls(0.5, 1.0, n_actions=2, seed=0)
        agent.Q["end"] = [100.0, 100.0]
        agent.learn("s", 1, -1.0, "end", True)
        assert agent.Q["s"][1] == -0.5


def test_expected_sarsa_target_is_the_policy_average():
    agent = A.ExpectedSarsaAgent(1.0, 0.5, n_actions=3, epsilon=0.3, seed=0)
    agent.Q[1] = [1.0, 4.0, 4.0]  # two greedy actions share 1 - epsilon
    agent.learn(0, 2, 1.0, 1, False)
    expected = (0.1 * 1 + (0.1 + 0.35) * 4 * 2) * 0.5 + 1.0
    assert agent.Q[0][2] == pytest.approx(expected)


def test_double_q_q_is_the_mean_of_its_two_tables():
    agent = A.DoubleQLearningAgent(0.5, 0.9, n_actions=2, seed=1)
    for k in range(10):
        agent.learn(k % 3, k % 2, 1.0, (k + 1) % 3, k == 9)
    assert len(agent.QA) and len(agent.QB)
    for s in agent.Q:
        np.testing.assert_allclose(agent.Q[s], (agent.QA[s] + agent.QB[s]) / 2)
    assert not all(np.array_equal(agent.QA[s], agent.QB[s]) for s in agent.Q)


def _two_steps(cls, next_action):
    """Change of Q(s0, 0) from the last update of s0 -0-> s1 -next_action-> end.

    Greedy in s1 is action 0; epsilon = 1 and a search over seeds make the agent
    pick ``next_action`` as its next action in ``learn``.
    """
    for seed in range(100):
        agent = cls(0.5, 1.0, n_actions=2, lam=1.0, epsilon=1.0, seed=seed)
        agent.Q["s1"] = [1.0, 0.0]
        agent.learn("s0", 0, 0.0, "s1", False)
        if agent.predict("s1") == next_action:
            break
    before = agent.Q["s0"][0]
    agent.learn("s1", next_action, 2.0, "end", True)
    return agent.Q["s0"][0] - before


def test_watkins_cuts_traces_after_an_exploratory_action():
    assert _two_steps(A.WatkinsQLambdaAgent, next_action=1) == 0.0
    assert _two_steps(A.WatkinsQLambdaAgent, next_action=0) == 0.5  # 0.5 * (2 - 1)
    assert _two_steps(A.SarsaLambdaAgent, next_action=1) == 1.0  # 0.5 * (2 - 0)


def test_sarsa_lambda_traces_accumulating_and_replacing():
    for trace, expected in (("accumulating", 0.5 * (1 + 0.5)), ("replacing", 0.5)):
        agent = A.SarsaLambdaAgent(0.5, 1.0, n_actions=1, lam=0.5, trace=trace)
        agent.learn("s", 0, 0.0, "s", False)  # delta 0: only the trace grows
        agent.learn("s", 0, 1.0, "end", True)  # delta 1 with E(s, 0) = expected / lr
        assert agent.Q["s"][0] == pytest.approx(expected)
        assert agent.E == {}


def test_monte_carlo_control_sample_means_and_truncation():
    agent = A.MonteCarloControlAgent(None, 0.5, n_actions=2, seed=0)
    agent.learn("a", 0, 1.0, "b", False)
    agent.learn("b", 1, 2.0, "a", False)
    agent.learn("a", 0, 4.0, "end", True)
    # every visit: returns 1 + 0.5*2 + 0.25*4 = 3 and 4 from "a"; 2 + 0.5*4 from "b"
    assert agent.Q["a"][0] == 3.5 and agent.Q["b"][1] == 4.0
    agent.learn("a", 0, 100.0, "b", False)
    agent.end_episode()  # truncated: no return, nothing learned
    assert agent.Q["a"][0] == 3.5 and agent.N["a"][0] == 2


# -- API: states, ties, epsilon and schedules ------------------------------------------
def test_states_numpy_values_are_the_same_keys():
    agent = A.QLearningAgent(0.5, 1.0, n_actions=2)
    agent.learn(np.array([0, 1]), np.int64(1), np.float32(1.0), np.array([0, 2]), False)
    assert (0, 1) in agent.Q and agent.Q[(0, 1)][1] == 0.5
    agent.learn(np.int64(3), 0, 1.0, 4, np.bool_(True))
    assert agent.Q[3][0] == 0.5 and agent.Q[np.int64(3)] is agent.Q[3]
    assert A.state_key(np.array([[1, 2], [3, 4]])) == ((1, 2), (3, 4))
    with pytest.raises(TypeError, match="state must be hashable"):
        agent.predict({"x": 1})


def test_unseen_states_read_as_initial_value_without_being_added():
    agent = A.QLearningAgent(0.5, 1.0, n_actions=3, initial_value=2.5, epsilon=0)
    agent.predict("new")
    assert "new" not in agent.Q
    np.testing.assert_array_equal(agent.Q["new"], [2.5, 2.5, 2.5])
    assert "new" in agent.Q
    np.testing.assert_array_equal(
        agent.Q.to_array(["new", "other"]), np.full((2, 3), 2.5)
    )


def test_ties_are_broken_at_random_with_the_agents_generator():
    picks = [A.QLearningAgent(0.5, 1.0, n_actions=4, epsilon=0, seed=7) for _ in "ab"]
    a, b = ([agent.predict(0) for _ in range(40)] for agent in picks)
    assert a == b and set(a) == {0, 1, 2, 3}
    agent = A.QLearningAgent(0.5, 1.0, n_actions=4, epsilon=0, seed=7)
    agent.Q[0] = [0, 1, 0, 1]
    assert {agent.predict(0) for _ in range(40)} == {1, 3}


def test_epsilon_zero_is_greedy_and_one_is_uniform():
    agent = A.QLearningAgent(0.5, 1.0, n_actions=3, epsilon=0.0, seed=0)
    agent.Q[0] = [0, 0, 1]
    assert {agent.predict(0) for _ in range(50)} == {2}
    agent.epsilon = 1.0
    counts = np.bincount([agent.predict(0) for _ in range(3000)], minlength=3)
    assert counts.min() > 900


def test_schedules_values():
    linear = A.LinearDecay(start=1.0, end=0.0, steps=100)  # the lecture's intent
    assert [linear(k) for k in (0, 50, 100, 500)] == [1.0, 0.5, 0.0, 0.0]
    exponential = A.ExponentialDecay(start=1.0, decay=0.5, end=0.1)
    assert [exponential(k) for k in (0, 1, 2, 10)] == [1.0, 0.5, 0.25, 0.1]
    assert A.Constant(0.2)(1000) == 0.2


def test_schedule_advances_per_finished_episode():
    env = gym.make("rlnotes/Maze-5x5-v0")
    schedule = A.LinearDecay(start=1.0, end=0.0, steps=10)
    agent = A.QLearningAgent(0.5, 0.95, n_actions=4, epsilon=schedule, seed=0)
    assert agent.epsilon == 1.0 and agent.schedule is schedule
    rl.run_episodes(agent, env, 4, max_steps=5, seed=0)  # truncated episodes count
    assert agent.episode == 4 and agent.epsilon == pytest.approx(0.6)
    rl.run_episodes(agent, env, 3, learn=False)  # evaluation does not advance it
    assert agent.episode == 4
    agent.epsilon = 0.0
    assert agent.epsilon == 0.0 and isinstance(agent.schedule, A.Constant)


# -- bad input -------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"lr": 0.0}, ValueError, r"lr must be in \(0, 1\]"),
        ({"lr": 1.5}, ValueError, r"lr must be in \(0, 1\]"),
        ({"lr": "0.5"}, TypeError, "lr must be a real number"),
        ({"lr": None}, TypeError, "lr must be a real number"),
        ({"discount": -0.1}, ValueError, r"discount must be in \[0, 1\]"),
        ({"discount": 1.01}, ValueError, r"discount must be in \[0, 1\]"),
        ({"epsilon": 1.5}, ValueError, r"epsilon must be in \[0, 1\]"),
        ({"epsilon": -0.1}, ValueError, r"epsilon must be in \[0, 1\]"),
        ({"epsilon": "x"}, TypeError, "epsilon must be a real number"),
        (
            {"epsilon": lambda k: 0.1},
            TypeError,
            "schedule from rlnotes.learn.schedules",
        ),
        ({"n_actions": 0}, ValueError, "n_actions must be >= 1"),
        ({"n_actions": 2.5}, TypeError, "n_actions must be an integer"),
        ({"n_actions": True}, TypeError, "n_actions must be an integer"),
        ({"initial_value": np.nan}, ValueError, "initial_value contains NaN"),
    ],
)
def test_constructor_validation(kwargs, error, match):
    args = {"lr": 0.5, "discount": 0.9, "n_actions": 4, **kwargs}
    with pytest.raises(error, match=match):
        A.QLearningAgent(args.pop("lr"), args.pop("discount"), **args)


def test_n_actions_is_required():
    with pytest.raises(TypeError, match="n_actions"):
        A.SarsaAgent(0.5, 0.9)


def test_lambda_and_trace_validation():
    for lam in (-0.1, 1.1):
        with pytest.raises(ValueError, match=r"lam must be in \[0, 1\]"):
            A.SarsaLambdaAgent(0.5, 0.9, n_actions=2, lam=lam)
    with pytest.raises(ValueError, match="trace must be 'accumulating' or 'replacing'"):
        A.WatkinsQLambdaAgent(0.5, 0.9, n_actions=2, trace="dutch")
    assert A.MonteCarloControlAgent(None, 0.9, n_actions=2).lr is None


@pytest.mark.parametrize(
    ("a", "r", "t", "error", "match"),
    [
        (4, 0.0, False, ValueError, r"action must be in \[0, 3\], got 4"),
        (-1, 0.0, False, ValueError, r"action must be in \[0, 3\], got -1"),
        (1.0, 0.0, False, TypeError, "action must be an integer"),
        (True, 0.0, False, TypeError, "action must be an integer"),
        ("up", 0.0, False, TypeError, "action must be an integer"),
        (1, float("nan"), False, ValueError, "reward must be finite, got nan"),
        (1, "1", False, TypeError, "reward must be a real number"),
        (1, 0.0, 1, TypeError, r"t \(terminated\) must be a bool"),
        (1, 0.0, None, TypeError, r"t \(terminated\) must be a bool"),
    ],
)
def test_learn_validation(a, r, t, error, match):
    agent = A.SarsaAgent(0.5, 0.9, n_actions=4)
    with pytest.raises(error, match=match):
        agent.learn(0, a, r, 1, t)
    assert len(agent.Q) == 0


def test_schedule_validation():
    with pytest.raises(ValueError, match="steps must be >= 1"):
        A.LinearDecay(start=1.0, end=0.1, steps=0)
    with pytest.raises(ValueError, match=r"start must be in \[0, 1\]"):
        A.LinearDecay(start=2.0, end=0.1, steps=10)
    with pytest.raises(ValueError, match=r"decay must be in \(0, 1\]"):
        A.ExponentialDecay(start=1.0, decay=0.0)
    with pytest.raises(TypeError, match="end must be a real number"):
        A.ExponentialDecay(start=1.0, decay=0.5, end=None)


def test_policy_is_the_epsilon_greedy_distribution_predict_draws_from():
    agent = rl.agents.QLearningAgent(0.5, 0.9, n_actions=4, epsilon=0.2, seed=1)
    agent.Q[(0, 0)][:] = [0.0, 1.0, 1.0, -1.0]  # two greedy actions tie
    pi = agent.policy((0, 0))
    np.testing.assert_allclose(pi, [0.05, 0.45, 0.45, 0.05])
    counts = np.bincount([agent.predict((0, 0)) for _ in range(20000)], minlength=4)
    assert np.all(np.abs(counts / 20000 - pi) < 4 * np.sqrt(pi * (1 - pi) / 20000))
    agent.epsilon = 0.0
    np.testing.assert_allclose(agent.policy((0, 0)), [0.0, 0.5, 0.5, 0.0])
    np.testing.assert_allclose(agent.policy("unseen"), [0.25] * 4)


# -- the fast path keeps the textbook code's random stream -----------------------------
# Computed with the code before the per-step fast path (rlnotes 0.1.0 as of issue 8):
# total steps of 20 maze episodes (exactly: a change in how the agents draw random
# numbers changes them, and the learning results the notebooks print) and the sum of
# the learned Q table (to rtol 1e-12: its last bits depend on the CPU, e.g. on
# whether numpy's AVX-512 or AVX2 kernels do the sums; a change in an update rule
# moves it by far more).
REFERENCE_RUNS = [
    (A.QLearningAgent, {}, 760, -14.590013015550225),
    (A.SarsaAgent, {}, 890, -22.35904249685101),
    (A.ExpectedSarsaAgent, {}, 835, -21.757236325939935),
    (A.DoubleQLearningAgent, {}, 1206, -26.938081125095163),
    (A.SarsaLambdaAgent, {"lam": 0.9}, 448, -33.10613374818014),
    (A.SarsaLambdaAgent, {"lam": 0.9, "trace": "replacing"}, 760, -47.941373786524366),
    (A.WatkinsQLambdaAgent, {"lam": 0.9}, 532, -21.961470676774425),
    (A.MonteCarloControlAgent, {"initial_value": -2.0}, 3733, -118.91368933483075),
]


@pytest.mark.parametrize(("cls", "kwargs", "steps", "q_sum"), REFERENCE_RUNS)
def test_learning_results_are_those_of_the_reference_implementation(
    cls, kwargs, steps, q_sum
):
    env = gym.make("rlnotes/Maze-5x5-v0")
    agent = cls(0.5, 0.95, n_actions=4, epsilon=0.2, seed=3, **kwargs)
    frame = rl.run_episodes(agent, env, 20, seed=3)
    Q = agent.Q.to_array(env.unwrapped.mdp.states)
    assert int(frame["steps"].sum()) == steps
    np.testing.assert_allclose(float(Q.sum()), q_sum, rtol=1e-12)


def test_greedy_choice_draws_a_random_number_only_for_a_tie():
    agent = A.QLearningAgent(0.5, 1.0, n_actions=4, epsilon=0.0, seed=0)
    agent.Q[0] = [0.0, 2.0, 1.0, 2.0 - 1e-12]
    state = agent.rng.bit_generator.state
    assert agent._argmax(agent.Q[0]) == 1
    assert agent.rng.bit_generator.state == state  # a unique maximum: no draw
    agent.Q[0] = [0.0, 2.0, 1.0, 2.0]
    assert {agent._argmax(agent.Q[0]) for _ in range(30)} == {1, 3}
    assert agent.rng.bit_generator.state != state


def test_epsilon_follows_the_schedule_the_episode_and_assignments():
    schedule = A.LinearDecay(start=1.0, end=0.0, steps=10)
    agent = A.SarsaAgent(0.5, 1.0, n_actions=2, epsilon=schedule, seed=0)
    assert agent.epsilon == 1.0
    agent.end_episode()
    assert agent.episode == 1 and agent.epsilon == pytest.approx(0.9)
    agent.episode = 5  # restarting or moving the schedule's clock
    assert agent.epsilon == pytest.approx(0.5)
    agent.schedule = A.ExponentialDecay(start=0.8, decay=0.5)
    assert agent.epsilon == pytest.approx(0.8 * 0.5**5)
    agent.epsilon = 0.0
    assert agent.epsilon == 0.0 and {agent.predict(0) for _ in range(20)} <= {0, 1}
    with pytest.raises(ValueError, match="episode must be >= 0"):
        agent.episode = -1
    with pytest.raises(TypeError, match="schedule from rlnotes.learn.schedules"):
        agent.schedule = lambda k: 0.1


def test_q_table_rows_are_the_live_arrays_the_agents_update():
    agent = A.QLearningAgent(1.0, 1.0, n_actions=2, seed=0)
    row = agent.Q[7]
    agent.learn(7, 1, 3.0, 8, True)
    assert row[1] == 3.0 and agent.Q[np.int64(7)] is row
    agent.learn((0, 1), 0, 1.0, (0, 2), True)
    agent.learn((np.int64(0), 1), 0, 1.0, (0, 2), True)  # the same key
    assert list(agent.Q) == [7, (0, 1)] and agent.Q[(0, 1)][0] == 1.0


# -- a generator of given uniforms, to see epsilon and the coins -----------------------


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


# -- schedules: the closed unit interval, bools, defaults, stored types ----------------


@pytest.mark.parametrize("value", [0.0, 1.0, 0.5, np.float64(0.25), 1])
def test_probabilities_take_the_closed_unit_interval(value):
    assert S.Constant(value)(0) == float(value)
    assert isinstance(S.Constant(value).value, float)
    linear = S.LinearDecay(start=value, end=value, steps=1)
    assert linear(0) == float(value)


@pytest.mark.parametrize("value", [-1e-12, 1.0 + 1e-12, 1.5, 2.0, -1.0])
def test_probabilities_outside_the_unit_interval_are_refused(value):
    # Anchored: each message starts with the argument's own name.
    with pytest.raises(ValueError, match=r"^epsilon must be in \[0, 1\]"):
        S.Constant(value)
    with pytest.raises(ValueError, match=r"^start must be in \[0, 1\]"):
        S.LinearDecay(start=value, end=0.5, steps=3)
    with pytest.raises(ValueError, match=r"^end must be in \[0, 1\]"):
        S.LinearDecay(start=0.5, end=value, steps=3)
    with pytest.raises(ValueError, match=r"^start must be in \[0, 1\]"):
        S.ExponentialDecay(start=value, decay=0.5)
    with pytest.raises(ValueError, match=r"^end must be in \[0, 1\]"):
        S.ExponentialDecay(start=0.5, decay=0.5, end=value)
    with pytest.raises(ValueError, match=r"^decay must be in \[0, 1\]"):
        S.ExponentialDecay(start=0.5, decay=value + 1.0 if value > 0 else value)


def test_steps_message_names_steps():
    with pytest.raises(ValueError, match=r"^steps must be >= 1"):
        S.LinearDecay(start=0.5, end=0.1, steps=0)


def test_fields_are_stored_converted():
    """The checked values are what the schedule keeps: floats (and an int steps),
    whatever numeric type was given."""
    c = S.Constant(1)
    assert type(c.value) is float
    linear = S.LinearDecay(start=1, end=0, steps=np.int64(4))
    assert (type(linear.start), type(linear.end), type(linear.steps)) == (
        float,
        float,
        int,
    )
    exp = S.ExponentialDecay(start=1, decay=np.float32(0.5), end=0)
    assert (type(exp.start), type(exp.end), type(exp.decay)) == (float, float, float)


@pytest.mark.parametrize("value", [True, False, np.True_])
def test_bools_are_not_probabilities(value):
    with pytest.raises(TypeError, match="epsilon must be a real number"):
        S.Constant(value)


def test_exponential_decay_defaults_to_end_zero_and_allows_decay_one():
    assert S.ExponentialDecay(start=1.0, decay=0.5)(10) == 0.5**10
    assert S.ExponentialDecay(start=0.3, decay=1.0)(1000) == 0.3
    with pytest.raises(ValueError, match=r"decay must be in \[0, 1\]"):
        S.ExponentialDecay(start=1.0, decay=1.5)


def test_linear_decay_between_and_after_its_steps():
    linear = S.LinearDecay(start=0.9, end=0.1, steps=4)
    assert [linear(k) for k in range(6)] == pytest.approx(
        [0.9, 0.7, 0.5, 0.3, 0.1, 0.1]
    )
    rising = S.LinearDecay(start=0.0, end=1.0, steps=2)
    assert [rising(k) for k in (0, 1, 2, 3)] == [0.0, 0.5, 1.0, 1.0]


def test_as_schedule_returns_schedules_as_they_are_and_wraps_numbers():
    for schedule in (
        S.Constant(0.2),
        S.LinearDecay(1.0, 0.0, 10),
        S.ExponentialDecay(1.0, 0.9),
    ):
        assert S.as_schedule(schedule) is schedule
    wrapped = S.as_schedule(0.3)
    assert isinstance(wrapped, S.Constant) and wrapped(7) == 0.3
    with pytest.raises(TypeError, match="schedule from rlnotes.learn.schedules"):
        S.as_schedule(lambda k: 0.1)
    with pytest.raises(TypeError, match="epsilon must be a real number"):
        S.as_schedule("0.1")
