"""Bad input fails loudly, with a message naming the problem; nothing is normalised."""

import math

import numpy as np
import pytest

import rlnotes as rl
from rlnotes.mdp import _storage
from rlnotes.mdp.policies import greedy_from_q

AB = ["A", "B"]
GOOD_P = [[0.5, 0.5], [0.0, 1.0]]


def chain():
    return rl.MarkovChain(GOOD_P, AB)


def mrp(gamma=0.9):
    return rl.MRP(GOOD_P, [1.0, 0.0], gamma, AB)


def mdp_P():
    """(2, 2, 2): in A, "stay" loops and "go" moves to B; B is absorbing."""
    P = np.zeros((2, 2, 2))
    P[0, 0, 0] = P[0, 1, 1] = 1.0
    P[1, :, 1] = 1.0
    return P


def mdp(**kwargs):
    args = dict(states=AB, actions=["stay", "go"], terminal=[False, True])
    args.update(kwargs)
    return rl.MDP(mdp_P(), [[1.0, 5.0], [0.0, 0.0]], 0.9, **args)


def restricted_mdp():
    """Like ``mdp()`` but "stay" is not available in A."""
    P = mdp_P()
    P[0, 0] = 0.0
    allowed = np.array([[False, True], [True, True]])
    return rl.MDP(
        P, [[0.0, 5.0], [0.0, 0.0]], 0.9, AB, ["stay", "go"], [False, True], allowed
    )


# --------------------------------------------------------------------------------
# Transition matrices


@pytest.mark.parametrize(
    ("P", "error", "match"),
    [
        ([[0.5, 0.5], [0.4, 0.599]], ValueError, r"P row 'B' sums to 0\.999, not 1"),
        ([[0.5, 0.499], [0.0, 1.0]], ValueError, r"P row 'A' sums to 0\.999"),
        ([[0.0, 0.0], [0.0, 1.0]], ValueError, r"P row 'A' sums to 0, not 1"),
        (
            [[1.2, -0.2], [0, 1]],
            ValueError,
            r"P row 'A' has a negative probability -0\.2",
        ),
        ([[0.5, 0.5, 0.0], [0, 1, 0]], ValueError, r"P must be square \(S, S\)"),
        ([0.5, 0.5], ValueError, r"P must be 2-dimensional, got shape \(2,\)"),
        ([[[1.0]]], ValueError, "P must be 2-dimensional"),
        (np.zeros((0, 0)), ValueError, "P is empty"),
        (
            [[math.nan, 1.0], [0, 1]],
            ValueError,
            r"P contains NaN or infinite.*P\[0, 0\]",
        ),
        ([[1.0, 0.0], [math.inf, 1]], ValueError, r"NaN or infinite.*P\[1, 0\]"),
        ([["a", "b"], ["c", "d"]], TypeError, "P must be an array of numbers"),
        ("PP", TypeError, "P must be an array of numbers, got a string"),
        ([[1.0], [0.5, 0.5]], TypeError, "P must be an array of numbers"),
        (None, TypeError, "P must be an array of numbers"),
    ],
)
def test_bad_transition_matrix(P, error, match):
    square = isinstance(P, list) and all(
        isinstance(row, list) and len(row) == len(P) for row in P
    )
    with pytest.raises(error, match=match):
        rl.MarkovChain(P, AB if square and len(P) == 2 else None)


def test_rows_are_never_normalised():
    # A row summing to 0.999 is rejected, and a valid one is kept as given.
    with pytest.raises(ValueError, match="sums to 0.999"):
        rl.MRP([[0.999, 0.0], [0.0, 1.0]], [0, 0], 0.5)
    P = [[1 / 3, 1 / 3, 1 / 3]] * 3
    np.testing.assert_array_equal(rl.MarkovChain(P).P, P)


def test_bad_labels():
    with pytest.raises(ValueError, match="states has 3 labels but P has 2 states"):
        rl.MarkovChain(GOOD_P, ["A", "B", "C"])
    with pytest.raises(ValueError, match="states has 1 labels but P has 2 states"):
        rl.MarkovChain(GOOD_P, ["A"])
    with pytest.raises(ValueError, match="states labels must be distinct; 'A' repeats"):
        rl.MarkovChain(GOOD_P, ["A", "A"])
    with pytest.raises(TypeError, match="states must be a sequence of labels"):
        rl.MarkovChain(GOOD_P, "AB")
    with pytest.raises(TypeError, match="states must be a sequence of labels"):
        rl.MarkovChain(GOOD_P, {"A", "B"})
    with pytest.raises(TypeError, match=r"states labels must be hashable, got \['x'\]"):
        rl.MarkovChain(GOOD_P, ["A", ["x"]])
    with pytest.raises(TypeError, match="labels must be hashable"):
        rl.MarkovChain(GOOD_P, ["A", ("x", [1])])
    with pytest.raises(ValueError, match="states has 1 labels but P has 2 states"):
        rl.MRP(GOOD_P, [0, 0], 0.5, ["A"])


# --------------------------------------------------------------------------------
# Markov chain methods


@pytest.mark.parametrize("state", ["C", 0, ("A",), ["A"], None])
def test_unknown_state(state):
    with pytest.raises(ValueError, match=r"unknown state .*; the states are 'A', 'B'"):
        chain().index(state)
    with pytest.raises(ValueError, match="unknown state"):
        chain().sample(state, 3)
    if not isinstance(state, list):
        with pytest.raises(ValueError, match="unknown state"):
            chain().distribution(1, state)


def test_unknown_state_message_is_short_for_big_models():
    big = rl.MarkovChain(np.eye(30))
    with pytest.raises(ValueError, match=r"the states are 0, 1, .*, 11, \.\.\.$"):
        big.index(30)


@pytest.mark.parametrize(
    ("value", "error", "match"),
    [
        (-1, ValueError, r"must be >= 0, got -1"),
        (2.0, TypeError, "must be an integer, got 2.0"),
        (1.5, TypeError, "must be an integer"),
        (True, TypeError, "must be an integer, got True"),
        ("3", TypeError, "must be an integer"),
        (None, TypeError, "must be an integer"),
    ],
)
def test_bad_steps_and_k(value, error, match):
    with pytest.raises(error, match="^steps " + match):
        chain().sample("A", value)
    with pytest.raises(error, match="^k " + match):
        chain().distribution(value, "A")


def test_numpy_integers_are_integers():
    assert len(chain().sample("A", np.int64(3), seed=0)) == 4
    np.testing.assert_allclose(chain().distribution(np.int32(1), "A"), [0.5, 0.5])


@pytest.mark.parametrize(
    ("start", "error", "match"),
    [
        ([0.5, 0.4], ValueError, r"start sums to 0\.9, not 1"),
        ([1.5, -0.5], ValueError, r"start has a negative probability -0\.5"),
        ([1.0, 0.0, 0.0], ValueError, r"start must have shape \(2,\), got \(3,\)"),
        (np.array([[1.0, 0.0]]), ValueError, r"start must have shape \(2,\)"),
        ([math.nan, 1.0], ValueError, "start contains NaN"),
        (["A", "B"], TypeError, "start must be an array of numbers"),
    ],
)
def test_bad_start_distribution(start, error, match):
    with pytest.raises(error, match=match):
        chain().distribution(1, start)


def test_a_tuple_start_is_a_label():
    with pytest.raises(ValueError, match=r"unknown state \(0\.5, 0\.5\).*not a tuple"):
        chain().distribution(1, (0.5, 0.5))


def test_stationary_distribution_not_unique():
    with pytest.raises(ValueError, match="not unique"):
        rl.MarkovChain(np.eye(2)).stationary_distribution()


# --------------------------------------------------------------------------------
# Rewards, gamma and MRP methods


@pytest.mark.parametrize(
    ("R", "match"),
    [
        ([1.0, 0.0, 0.0], r"R must have shape \(2,\), got \(3,\)"),
        ([[1.0, 0.0]], r"R must have shape \(2,\), got \(1, 2\)"),
        (1.0, r"R must have shape \(2,\), got \(\)"),
        ([math.nan, 0.0], "R contains NaN or infinite"),
        ([0.0, -math.inf], "R contains NaN or infinite"),
    ],
)
def test_bad_mrp_rewards(R, match):
    with pytest.raises(ValueError, match=match):
        rl.MRP(GOOD_P, R, 0.9)


BAD_GAMMAS = [
    (1.5, ValueError, r"gamma must be in \[0, 1\], got 1\.5"),
    (-0.1, ValueError, r"gamma must be in \[0, 1\], got -0\.1"),
    (math.nan, ValueError, r"gamma must be in \[0, 1\], got nan"),
    (math.inf, ValueError, r"gamma must be in \[0, 1\]"),
    (True, TypeError, "gamma must be a real number, got bool"),
    (np.bool_(False), TypeError, "gamma must be a real number"),
    ("0.9", TypeError, "gamma must be a real number, got str"),
    (None, TypeError, "gamma must be a real number, got NoneType"),
    ([0.9], TypeError, "gamma must be a real number, got list"),
    (0.5 + 0j, TypeError, "gamma must be a real number, got complex"),
]


@pytest.mark.parametrize(("gamma", "error", "match"), BAD_GAMMAS)
def test_bad_gamma(gamma, error, match):
    with pytest.raises(error, match=match):
        rl.MRP(GOOD_P, [1.0, 0.0], gamma)
    with pytest.raises(error, match=match):
        rl.MDP(mdp_P(), np.zeros((2, 2)), gamma)
    with pytest.raises(error, match=match):
        rl.discounted_return([1.0], gamma)
    with pytest.raises(error, match=match):
        rl.returns([1.0], gamma)


@pytest.mark.parametrize("gamma", [0, 1, 0.5, np.float64(0.9), np.float32(0.5)])
def test_good_gammas_become_floats(gamma):
    assert type(rl.MRP(GOOD_P, [1.0, 0.0], gamma).gamma) is float


def test_unknown_value_method():
    with pytest.raises(
        ValueError, match="method must be 'exact' or 'iterate', got 'x'"
    ):
        mrp().values("x")
    with pytest.raises(ValueError, match="max_sweeps and in_place apply to"):
        mrp().values(max_sweeps=3)
    with pytest.raises(ValueError, match="max_sweeps and in_place apply to"):
        mrp().values("exact", in_place=True)


@pytest.mark.parametrize(
    ("theta", "error", "match"),
    [
        (0, ValueError, "theta must be > 0, got 0"),
        (-1e-3, ValueError, "theta must be > 0, got -0.001"),
        (math.nan, ValueError, "theta must be > 0, got nan"),
        ("1e-3", TypeError, "theta must be a real number"),
        (True, TypeError, "theta must be a real number"),
    ],
)
def test_bad_theta(theta, error, match):
    with pytest.raises(error, match=match):
        mrp().values("iterate", theta=theta)
    with pytest.raises(error, match=match):  # also when max_sweeps is given
        mrp().values("iterate", theta=theta, max_sweeps=2)


@pytest.mark.parametrize(
    ("max_sweeps", "error", "match"),
    [
        (-1, ValueError, "max_sweeps must be >= 0, got -1"),
        (2.0, TypeError, "max_sweeps must be an integer, got 2.0"),
        (False, TypeError, "max_sweeps must be an integer"),
    ],
)
def test_bad_max_sweeps(max_sweeps, error, match):
    with pytest.raises(error, match=match):
        mrp().values("iterate", max_sweeps=max_sweeps)


def test_bad_value_vectors():
    with pytest.raises(ValueError, match=r"V must have shape \(2,\), got \(3,\)"):
        mrp().backup([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"V must have shape \(2,\)"):
        next(mrp().sweeps([0.0]))
    with pytest.raises(ValueError, match="V contains NaN"):
        next(mrp().sweeps([math.nan, 0.0]))


def test_gamma_1_without_termination():
    cycle = rl.MRP([[0.0, 1.0], [1.0, 0.0]], [0.0, 0.0], 1.0, ["ping", "pong"])
    with pytest.raises(ValueError, match=r"\['ping', 'pong'\] never do.*gamma < 1"):
        cycle.values()


# --------------------------------------------------------------------------------
# MDP construction


@pytest.mark.parametrize(
    ("P", "match"),
    [
        (np.ones((2, 2)), r"P must be 3-dimensional, got shape \(2, 2\)"),
        (np.ones((2, 2, 3)) / 3, r"P must have shape \(S, A, S\), got \(2, 2, 3\)"),
        (np.zeros((0, 2, 0)), "P is empty"),
    ],
)
def test_bad_mdp_P_shape(P, match):
    with pytest.raises(ValueError, match=match):
        rl.MDP(P, np.zeros(P.shape[:2]), 0.9)


def test_bad_mdp_P_rows():
    P = mdp_P()
    P[0, 1] = [0.3, 0.6]
    with pytest.raises(
        ValueError, match=r"P row \(s='A', a='go'\) sums to 0\.9, not 1"
    ):
        rl.MDP(P, np.zeros((2, 2)), 0.9, AB, ["stay", "go"])
    P[0, 1] = [1.1, -0.1]
    with pytest.raises(ValueError, match=r"row \(s='A', a='go'\) has a negative prob"):
        rl.MDP(P, np.zeros((2, 2)), 0.9, AB, ["stay", "go"])
    P[0, 1] = [math.nan, 1.0]
    with pytest.raises(ValueError, match=r"P contains NaN or infinite.*P\[0, 1, 0\]"):
        rl.MDP(P, np.zeros((2, 2)), 0.9)


def test_bad_mdp_rewards():
    with pytest.raises(ValueError, match=r"R must have shape \(2, 2\), got \(2,\)"):
        rl.MDP(mdp_P(), np.zeros(2), 0.9)
    with pytest.raises(ValueError, match="R contains NaN"):
        rl.MDP(mdp_P(), [[0, math.nan], [0, 0]], 0.9)


def test_bad_actions():
    with pytest.raises(ValueError, match="actions has 3 labels but P has 2 actions"):
        mdp(actions=["a", "b", "c"])
    with pytest.raises(
        ValueError, match="actions labels must be distinct; 'a' repeats"
    ):
        mdp(actions=["a", "a"])
    with pytest.raises(ValueError, match="states has 1 labels but P has 2 states"):
        mdp(states=["A"])
    with pytest.raises(ValueError, match="states labels must be distinct"):
        mdp(states=["A", "A"])


def test_bad_terminal():
    with pytest.raises(TypeError, match="terminal must be a boolean array, got dtype"):
        mdp(terminal=[0, 1])
    with pytest.raises(
        ValueError, match=r"terminal must have shape \(2,\), got \(3,\)"
    ):
        mdp(terminal=[False, True, False])
    with pytest.raises(ValueError, match="terminal state 'A' must be absorbing"):
        mdp(terminal=[True, True])  # A can move to B
    P = mdp_P()
    P[0, 1] = [1.0, 0.0]  # now A is absorbing, but "stay" pays 1
    with pytest.raises(ValueError, match="terminal state 'A' must be .* zero reward"):
        rl.MDP(P, [[1.0, 0.0], [0.0, 0.0]], 0.9, AB, terminal=[True, False])


def test_bad_allowed():
    P = mdp_P()  # "stay" in A has a row, so it cannot be disallowed
    allowed = np.array([[False, True], [True, True]])
    with pytest.raises(
        ValueError, match="action 'stay' is not allowed in state 'A', so its row of P"
    ):
        rl.MDP(P, np.zeros((2, 2)), 0.9, AB, ["stay", "go"], allowed=allowed)
    P[0, 0] = 0.0
    with pytest.raises(
        ValueError, match="not allowed in state 'A'.*reward must be zero"
    ):
        rl.MDP(P, [[-1.0, 0.0], [0.0, 0.0]], 0.9, AB, ["stay", "go"], allowed=allowed)
    allowed = np.array([[False, False], [True, True]])
    P[0, 1] = 0.0
    with pytest.raises(ValueError, match="state 'A' has no allowed action"):
        rl.MDP(P, np.zeros((2, 2)), 0.9, AB, allowed=allowed)
    with pytest.raises(TypeError, match="allowed must be a boolean array"):
        rl.MDP(mdp_P(), np.zeros((2, 2)), 0.9, allowed=np.ones((2, 2)))
    with pytest.raises(ValueError, match=r"allowed must have shape \(2, 2\)"):
        rl.MDP(mdp_P(), np.zeros((2, 2)), 0.9, allowed=np.ones(2, bool))


def test_unknown_state_and_action():
    with pytest.raises(ValueError, match="unknown state 'C'"):
        mdp().index("C")
    with pytest.raises(ValueError, match=r"unknown action 'jump'; the actions are"):
        mdp().action_index("jump")


def test_q_from_v_checks_its_input():
    with pytest.raises(ValueError, match=r"V must have shape \(2,\), got \(3,\)"):
        rl.q_from_v(mdp(), [0.0, 0.0, 0.0])
    with pytest.raises(TypeError, match="expected an MDP, got MRP"):
        rl.q_from_v(mrp(), [0.0, 0.0])


# --------------------------------------------------------------------------------
# Policies


@pytest.mark.parametrize(
    ("policy", "error", "match"),
    [
        ([[0.5, 0.4], [1.0, 0.0]], ValueError, r"policy row 'A' sums to 0\.9, not 1"),
        ([[0.5, 0.5], [0.0, 0.0]], ValueError, r"policy row 'B' sums to 0, not 1"),
        ([[1.5, -0.5], [1, 0]], ValueError, r"policy row 'A' has a negative prob"),
        ([[1.0, 0.0]], ValueError, r"policy must have shape \(2, 2\), got \(1, 2\)"),
        ([1.0, 0.0], ValueError, r"policy must have shape \(2, 2\)"),
        ([[math.nan, 1.0], [1, 0]], ValueError, "policy contains NaN"),
        ("uniform", TypeError, "policy must be an array of numbers"),
    ],
)
def test_bad_policy(policy, error, match):
    with pytest.raises(error, match=match):
        rl.check_policy(mdp(), policy)
    with pytest.raises(error, match=match):
        mdp().mrp(policy)


def test_policy_on_a_disallowed_action():
    bad = [[0.5, 0.5], [1.0, 0.0]]
    match = "policy gives probability 0.5 to action 'stay', which is not allowed in"
    with pytest.raises(ValueError, match=match + " state 'A'"):
        rl.check_policy(restricted_mdp(), bad)
    with pytest.raises(ValueError, match="not allowed in state 'A'"):
        rl.deterministic_policy(restricted_mdp(), ["stay", "go"])


def test_policy_functions_need_an_mdp():
    for call in (
        lambda: rl.check_policy(mrp(), [[1.0]]),
        lambda: rl.uniform_policy(mrp()),
        lambda: rl.greedy_policy(mrp(), [0.0, 0.0]),
        lambda: rl.deterministic_policy(mrp(), ["A", "B"]),
        lambda: greedy_from_q(mrp(), np.zeros((2, 2))),
    ):
        with pytest.raises(TypeError, match="expected an MDP, got MRP"):
            call()


def test_bad_deterministic_policy():
    m = mdp()
    with pytest.raises(ValueError, match="unknown action 'jump'"):
        rl.deterministic_policy(m, ["stay", "jump"])
    with pytest.raises(ValueError, match="actions has 1 entries but the MDP has 2"):
        rl.deterministic_policy(m, ["stay"])
    with pytest.raises(ValueError, match=r"no action given for states \['B'\]"):
        rl.deterministic_policy(m, {"A": "go"})
    with pytest.raises(ValueError, match="unknown state 'C'"):
        rl.deterministic_policy(m, {"A": "go", "B": "go", "C": "go"})
    with pytest.raises(TypeError, match="actions must be a sequence .* or a mapping"):
        rl.deterministic_policy(m, "go")
    with pytest.raises(TypeError, match="actions must be a sequence"):
        rl.deterministic_policy(m, None)


def test_bad_greedy_input():
    with pytest.raises(ValueError, match=r"V must have shape \(2,\)"):
        rl.greedy_policy(mdp(), [0.0])
    with pytest.raises(ValueError, match=r"Q must have shape \(2, 2\), got \(2,\)"):
        greedy_from_q(mdp(), [0.0, 0.0])
    with pytest.raises(ValueError, match="Q contains NaN or infinite values on avail"):
        greedy_from_q(mdp(), [[math.nan, 0.0], [0.0, 0.0]])
    with pytest.raises(TypeError, match="Q must be an array of numbers"):
        greedy_from_q(mdp(), [["a", "b"], ["c", "d"]])


# --------------------------------------------------------------------------------
# Returns


@pytest.mark.parametrize(
    ("rewards", "error", "match"),
    [
        (
            [[1.0, 2.0]],
            ValueError,
            r"rewards must be one-dimensional, got shape \(1, 2\)",
        ),
        (1.0, ValueError, r"rewards must be one-dimensional, got shape \(\)"),
        (
            [1.0, math.nan],
            ValueError,
            r"rewards contains NaN or infinite.*rewards\[1\]",
        ),
        ([1.0, math.inf], ValueError, "rewards contains NaN or infinite"),
        ("1, 2", TypeError, "rewards must be an array of numbers, got a string"),
        (["a"], TypeError, "rewards must be an array of numbers"),
        ([1.0, None], TypeError, r"got None at rewards\[1\]"),
    ],
)
def test_bad_rewards(rewards, error, match):
    with pytest.raises(error, match=match):
        rl.discounted_return(rewards, 0.9)
    with pytest.raises(error, match=match):
        rl.returns(rewards, 0.9)


# --------------------------------------------------------------------------------
# MDP.from_gymnasium


class FakeDiscrete:
    def __init__(self, n):
        self.n = n


class FakeEnv:
    def __init__(self, table, n_states=2, n_actions=1):
        if table is not None:
            self.P = table
        self.observation_space = FakeDiscrete(n_states)
        self.action_space = FakeDiscrete(n_actions)


def test_from_gymnasium_needs_a_table():
    with pytest.raises(TypeError, match="env.unwrapped.P must be the toy-text table"):
        rl.MDP.from_gymnasium(FakeEnv(None), 0.9)
    with pytest.raises(TypeError, match="FakeEnv has none"):
        rl.MDP.from_gymnasium(FakeEnv([[(1.0, 0, 0.0, False)]]), 0.9)

    class NoSpaces:
        P = {0: {0: [(1.0, 0, 0.0, False)]}}

    with pytest.raises(TypeError, match="Discrete observation and action spaces"):
        rl.MDP.from_gymnasium(NoSpaces(), 0.9)


def test_from_gymnasium_inconsistent_termination():
    # State 1 ends the episode when entered from 0 by action 0, not by action 1.
    table = {
        0: {0: [(1.0, 1, 1.0, True)], 1: [(1.0, 1, 0.0, False)]},
        1: {0: [(1.0, 1, 0.0, True)], 1: [(1.0, 1, 0.0, True)]},
    }
    with pytest.raises(
        ValueError,
        match=r"state 1 ends the episode on some transitions but not on "
        r"\(s=0, a=1\)",
    ):
        rl.MDP.from_gymnasium(FakeEnv(table, 2, 2), 0.9)


def test_from_gymnasium_bad_tables():
    with pytest.raises(ValueError, match=r"env.unwrapped.P has no entry P\[1\]\[0\]"):
        rl.MDP.from_gymnasium(FakeEnv({0: {0: [(1.0, 0, 0.0, False)]}}), 0.9)
    table = {0: {0: [(1.0, 5, 0.0, False)]}, 1: {0: [(1.0, 1, 0.0, False)]}}
    with pytest.raises(ValueError, match=r"P\[0\]\[0\] has \(1\.0, 5, 0\.0, False\)"):
        rl.MDP.from_gymnasium(FakeEnv(table), 0.9)
    table = {0: {0: [(0.5, 0, 0.0, False)]}, 1: {0: [(1.0, 1, 0.0, False)]}}
    with pytest.raises(ValueError, match=r"P row \(s=0, a=0\) sums to 0\.5"):
        rl.MDP.from_gymnasium(FakeEnv(table), 0.9)
    table = {0: {0: [(1.0, 0, 0.0, False)]}, 1: {0: [(1.0, 1, 0.0, False)]}}
    with pytest.raises(ValueError, match=r"gamma must be in \[0, 1\]"):
        rl.MDP.from_gymnasium(FakeEnv(table), 2.0)


# --------------------------------------------------------------------------------
# No silent coercion: strings, bools and complex numbers are refused


@pytest.mark.parametrize(
    ("P", "match"),
    [
        ([["1", "0"], ["0", "1"]], r"P must be an array of numbers, got a string '1'"),
        ([[True, False], [False, True]], r"P must be .* got a bool True at P\[0, 0\]"),
        (np.eye(2, dtype=bool), r"P must be an array of real numbers, got bools"),
        (np.eye(2) + 0j, r"P must be an array of real numbers, got complex"),
        ([[1 + 0j, 0], [0, 1]], r"got a complex number \(1\+0j\) at P\[0, 0\]"),
        (
            np.array([["1", "0"], ["0", "1"]]),
            "P must be an array of real numbers, got str",
        ),
        (np.array([[1.0, "0"], [0, 1]], dtype=object), r"a string '0' at P\[0, 1\]"),
        ([[0.5, 0.5], [np.True_, 0.0]], r"a bool np\.True_ at P\[1, 0\]"),
    ],
)
def test_numeric_input_is_never_coerced(P, match):
    with pytest.raises(TypeError, match=match):
        rl.MarkovChain(P)
    with pytest.raises(TypeError, match=match):
        rl.MRP(P, [0.0, 0.0], 0.9)


def test_rewards_values_and_policies_refuse_strings_bools_and_complex():
    with pytest.raises(TypeError, match=r"R must be .* got a string '1'"):
        rl.MRP(GOOD_P, ["1", "0"], 0.9)
    with pytest.raises(
        TypeError, match="R must be an array of real numbers, got bools"
    ):
        rl.MRP(GOOD_P, np.array([True, False]), 0.9)
    with pytest.raises(TypeError, match=r"R must be .* got a complex number"):
        rl.MDP(mdp_P(), [[1j, 0], [0, 0]], 0.9)
    with pytest.raises(TypeError, match=r"V must be .* got a bool True at V\[0\]"):
        mrp().backup([True, 0.0])
    with pytest.raises(TypeError, match=r"V must be .* got a string"):
        rl.q_from_v(mdp(), ["0", "0"])
    with pytest.raises(TypeError, match=r"policy must be .* got a string"):
        rl.check_policy(mdp(), [["1", "0"], ["1", "0"]])
    with pytest.raises(TypeError, match="rewards must be an array of real numbers"):
        rl.discounted_return(np.array([1 + 0j]), 0.9)
    with pytest.raises(TypeError, match="gamma must be a real number, got str"):
        rl.MDP(mdp_P(), np.zeros((2, 2)), "1")


# --------------------------------------------------------------------------------
# Sparse input


def sparse(P):
    import scipy.sparse as sp

    return sp.csr_array(np.asarray(P, dtype=float))


@pytest.mark.parametrize(
    ("P", "error", "match"),
    [
        ([[0.5, 0.5], [0.4, 0.599]], ValueError, r"P row 'B' sums to 0\.999, not 1"),
        ([[0.0, 0.0], [0.0, 1.0]], ValueError, r"P row 'A' sums to 0, not 1"),
        ([[1.2, -0.2], [0, 1]], ValueError, r"P row 'A' has a negative probability"),
        ([[math.nan, 1.0], [0, 1]], ValueError, r"P contains NaN .*P\[0, 0\]"),
        ([[0.5, 0.5, 0.0], [0, 1, 0]], ValueError, r"P must be square \(S, S\)"),
    ],
)
def test_bad_sparse_transition_matrix(P, error, match):
    with pytest.raises(error, match=match):
        rl.MarkovChain(sparse(P), AB if np.shape(P) == (2, 2) else None)


def test_bad_sparse_dtype():
    import scipy.sparse as sp

    with pytest.raises(TypeError, match="P must hold real numbers.*bool"):
        rl.MarkovChain(sp.csr_array(np.eye(2, dtype=bool)))
    with pytest.raises(TypeError, match="P must hold real numbers.*complex"):
        rl.MarkovChain(sp.csr_array(np.eye(2) + 0j))


def test_bad_sparse_mdp_P():
    import scipy.sparse as sp

    P = mdp_P().reshape(4, 2)  # row s*A + a
    P[1] = [0.3, 0.6]  # (s='A', a='go')
    with pytest.raises(
        ValueError, match=r"P row \(s='A', a='go'\) sums to 0\.9, not 1"
    ):
        rl.MDP(sparse(P), np.zeros((2, 2)), 0.9, AB, ["stay", "go"])
    P[1] = [1.1, -0.1]
    with pytest.raises(ValueError, match=r"row \(s='A', a='go'\) has a negative prob"):
        rl.MDP(sparse(P), np.zeros((2, 2)), 0.9, AB, ["stay", "go"])
    with pytest.raises(ValueError, match=r"a sparse P must have shape \(S\*A, S\)"):
        rl.MDP(sparse(np.ones((3, 2)) / 2), np.zeros((2, 2)), 0.9)
    with pytest.raises(ValueError, match=r"R must have shape \(2, 2\), got \(3,\)"):
        rl.MDP(sparse(mdp_P().reshape(4, 2)), np.zeros(3), 0.9)
    per_action = [sp.csr_array(np.eye(2)), sp.csr_array(np.eye(3))]
    with pytest.raises(ValueError, match="matrices of one shape"):
        rl.MDP(per_action, np.zeros((2, 2)), 0.9)
    per_action = [sp.csr_array(np.ones((2, 3)) / 3)] * 2
    with pytest.raises(ValueError, match=r"must be square \(S, S\), got \(2, 3\)"):
        rl.MDP(per_action, np.zeros((2, 2)), 0.9)
    allowed = np.array([[False, True], [True, True]])
    with pytest.raises(ValueError, match="action 'stay' is not allowed in state 'A'"):
        rl.MDP(
            sparse(mdp_P().reshape(4, 2)),
            np.zeros((2, 2)),
            0.9,
            AB,
            ["stay", "go"],
            allowed=allowed,
        )


def test_sparse_mdp_forms_are_one_model():
    import scipy.sparse as sp

    dense = mdp()
    rows = sparse(mdp_P().reshape(4, 2))
    per_action = [sp.csr_array(mdp_P()[:, a]) for a in range(2)]
    for P in (rows, per_action):
        m = rl.MDP(P, dense.R, 0.9, AB, ["stay", "go"], [False, True])
        np.testing.assert_array_equal(m.P, dense.P)
        assert (m.P_sa != dense.P_sa).nnz == 0
        assert m.P_sa.shape == (4, 2)
    # A reward r(s, a, s') is stored as its expectation R[s, a].
    r = np.zeros((2, 2, 2))
    r[0, 0, 0], r[0, 1, 1] = 1.0, 5.0
    np.testing.assert_array_equal(rl.MDP(mdp_P(), r, 0.9).R, dense.R)
    np.testing.assert_array_equal(rl.MDP(rows, sparse(r.reshape(4, 2)), 0.9).R, dense.R)


def test_dense_view_of_a_big_sparse_model_says_what_to_use(monkeypatch):
    monkeypatch.setattr(_storage, "DENSE_LIMIT", 4)
    chain = rl.MarkovChain(sparse(np.eye(3)))
    with pytest.raises(ValueError, match=r"shape \(3, 3\).*use chain\.P_csr"):
        chain.P  # noqa: B018
    np.testing.assert_array_equal(chain.absorbing(), [True] * 3)
    assert chain.sample(0, 2, seed=0) == [0, 0, 0]
    m = rl.MDP(sparse(mdp_P().reshape(4, 2)), np.zeros((2, 2)), 0.9)
    with pytest.raises(ValueError, match=r"use mdp\.P_sa"):
        m.P  # noqa: B018


# --------------------------------------------------------------------------------
# from_gymnasium: bad entries of the table are named


@pytest.mark.parametrize(
    ("outcome", "error", "match"),
    [
        (("1.0", 0, 0.0, False), TypeError, r"P\[0\]\[0\] has .*probability p must"),
        ((None, 0, 0.0, False), TypeError, r"env\.unwrapped\.P\[0\]\[0\] has \(None"),
        ((True, 0, 0.0, False), TypeError, r"P\[0\]\[0\] has .*probability p must"),
        ((1.0, 0, "r", False), TypeError, r"P\[0\]\[0\] has .*reward r must"),
        ((1.0, "0", 0.0, False), ValueError, r"P\[0\]\[0\] has \(1\.0, '0'"),
        ((1.0, 0, 0.0), ValueError, r"P\[0\]\[0\] has \(1\.0, 0, 0\.0\); expected"),
    ],
)
def test_from_gymnasium_names_a_bad_entry(outcome, error, match):
    table = {0: {0: [outcome]}, 1: {0: [(1.0, 1, 0.0, False)]}}
    with pytest.raises(error, match=match):
        rl.MDP.from_gymnasium(FakeEnv(table), 0.9)
