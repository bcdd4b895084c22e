"""The example models (rlnotes.envs.examples) reproduce their sources' published
numbers, and the grid builder behind them (rlnotes.envs.grid) builds what its rules
say."""

import numpy as np
import pytest

import rlnotes as rl
from catalog import ALL_EXAMPLES, GRID_EXAMPLES
from rlnotes import dp, examples, grid


def as_grid(mdp, values, fill=np.nan):
    """Values of a grid MDP as a (rows, cols) array; walls get ``fill``."""
    out = np.full(mdp.layout.shape, fill)
    for cell, v in zip(mdp.states, values, strict=True):
        out[cell] = v
    return out


def transitions(mdp, state, action):
    """``{s': (p, r(s, a, s'))}`` of one state-action pair."""
    s, a = mdp.index(state), mdp.action_index(action)
    return {
        mdp.states[t]: (mdp.P[s, a, t], mdp.reward[s, a, t])
        for t in np.flatnonzero(mdp.P[s, a])
    }


# --- Markov chains and MRPs ---------------------------------------------------------


def test_sleep_run_icecream_is_the_lecture_table():
    chain = examples.sleep_run_icecream()
    assert chain.states == ("Sleep", "Run", "Ice Cream")
    np.testing.assert_array_equal(
        chain.P, [[0.2, 0.6, 0.2], [0.1, 0.6, 0.3], [0.2, 0.7, 0.1]]
    )


def test_student_chain_structure():
    chain = examples.student_chain()
    assert chain.states == ("C1", "C2", "C3", "Pass", "Pub", "FB", "Sleep")
    P = {
        (chain.states[i], chain.states[j]): chain.P[i, j]
        for i, j in np.argwhere(chain.P > 0)
    }
    assert P == {
        ("C1", "C2"): 0.5,
        ("C1", "FB"): 0.5,
        ("C2", "C3"): 0.8,
        ("C2", "Sleep"): 0.2,
        ("C3", "Pass"): 0.6,
        ("C3", "Pub"): 0.4,
        ("Pass", "Sleep"): 1.0,
        ("Pub", "C1"): 0.2,
        ("Pub", "C2"): 0.4,
        ("Pub", "C3"): 0.4,
        ("FB", "C1"): 0.1,
        ("FB", "FB"): 0.9,
        ("Sleep", "Sleep"): 1.0,
    }
    np.testing.assert_array_equal(chain.absorbing(), [0, 0, 0, 0, 0, 0, 1])


def test_student_mrp_gamma_09_values_as_printed():
    V = examples.student_mrp(0.9).values()
    np.testing.assert_array_equal(
        np.round(V, 1), [-5.0, 0.9, 4.1, 10.0, 1.9, -7.6, 0.0]
    )


def test_student_mrp_gamma_1_values_as_printed():
    V = examples.student_mrp(1.0).values()
    # Silver prints -13 and -23 for C1 and FB (rounded to integers), the rest to 0.1.
    np.testing.assert_allclose(V, [-13, 1.5, 4.3, 10, 0.8, -23, 0], atol=0.5)
    np.testing.assert_array_equal(
        np.round(V[[1, 2, 3, 4, 6]], 1), [1.5, 4.3, 10, 0.8, 0]
    )
    np.testing.assert_array_equal(np.round(V[[0, 5]], 2), [-12.54, -22.54])


def test_student_mrp_gamma_0_values_are_the_rewards():
    mrp = examples.student_mrp(0.0)
    np.testing.assert_array_equal(mrp.values(), [-2, -2, -2, 10, 1, -1, 0])


def test_student_mdp_structure():
    mdp = examples.student_mdp()
    assert mdp.states == ("C1", "C2", "C3", "FB", "Sleep")
    assert mdp.actions == ("Study", "Facebook", "Quit", "Sleep", "Pub")
    allowed = {
        s: {a for a in mdp.actions if mdp.allowed[mdp.index(s), mdp.action_index(a)]}
        for s in mdp.states
    }
    assert allowed == {
        "C1": {"Study", "Facebook"},
        "C2": {"Study", "Sleep"},
        "C3": {"Study", "Pub"},
        "FB": {"Facebook", "Quit"},
        "Sleep": {"Sleep"},
    }
    np.testing.assert_array_equal(mdp.terminal, [0, 0, 0, 0, 1])
    s, a = mdp.index("C3"), mdp.action_index("Pub")
    np.testing.assert_array_equal(mdp.P[s, a], [0.2, 0.4, 0.4, 0, 0])
    assert mdp.R[s, a] == 1.0


def test_student_mdp_random_policy_values_as_printed():
    mdp = examples.student_mdp()
    V = dp.policy_evaluation(mdp, rl.uniform_policy(mdp))
    np.testing.assert_array_equal(np.round(V, 1), [-1.3, 2.7, 7.4, -2.3, 0.0])


def test_student_mdp_optimal_values_and_action_values():
    mdp = examples.student_mdp()
    result = dp.value_iteration(mdp)
    np.testing.assert_allclose(result.V, [6, 8, 10, 6, 0], atol=1e-9)
    q = {
        (s, a): result.Q[mdp.index(s), mdp.action_index(a)]
        for s in mdp.states
        for a in mdp.actions
        if mdp.allowed[mdp.index(s), mdp.action_index(a)]
    }
    expected = {
        ("C1", "Study"): 6,
        ("C1", "Facebook"): 5,
        ("C2", "Study"): 8,
        ("C2", "Sleep"): 0,
        ("C3", "Study"): 10,
        # Silver's slide prints 8.4, an arithmetic slip: 1 + .2*6 + .4*8 + .4*10 = 9.4.
        ("C3", "Pub"): 9.4,
        ("FB", "Facebook"): 5,
        ("FB", "Quit"): 6,
        ("Sleep", "Sleep"): 0,
    }
    assert q.keys() == expected.keys()
    for key, value in expected.items():
        assert q[key] == pytest.approx(value, abs=1e-9), key


def test_random_walk_structure_and_true_values():
    mdp = examples.random_walk()
    assert mdp.states == ("L", "A", "B", "C", "D", "E", "R")
    assert mdp.actions == ("left", "right")
    np.testing.assert_array_equal(mdp.terminal, [1, 0, 0, 0, 0, 0, 1])
    assert mdp.R[mdp.index("E"), 1] == 1.0 and mdp.R.sum() == 1.0
    V = dp.policy_evaluation(mdp, rl.uniform_policy(mdp))
    np.testing.assert_allclose(V, [0, 1 / 6, 2 / 6, 3 / 6, 4 / 6, 5 / 6, 0], atol=1e-9)


# --- grid worlds --------------------------------------------------------------------

FIG_4_1_LIMIT = [
    [0, -14, -20, -22],
    [-14, -18, -20, -20],
    [-20, -20, -18, -14],
    [-22, -20, -14, 0],
]


def test_gridworld_4x4_structure():
    mdp = examples.gridworld_4x4()
    assert mdp.states == tuple((r, c) for r in range(4) for c in range(4))
    assert mdp.actions == ("up", "down", "right", "left") == grid.ACTIONS
    assert mdp.gamma == 1.0
    terminal = [s for s, t in zip(mdp.states, mdp.terminal, strict=True) if t]
    assert terminal == [(0, 0), (3, 3)]
    # Every transition from a non-terminal state pays -1.
    np.testing.assert_array_equal(mdp.R[~mdp.terminal], -1.0)
    assert transitions(mdp, (0, 1), "up") == {(0, 1): (1.0, -1.0)}
    assert transitions(mdp, (0, 1), "left") == {(0, 0): (1.0, -1.0)}


def test_gridworld_4x4_random_policy_values_figure_4_1():
    mdp = examples.gridworld_4x4()
    V = dp.policy_evaluation(mdp, rl.uniform_policy(mdp))
    np.testing.assert_allclose(V.reshape(4, 4), FIG_4_1_LIMIT, atol=1e-8)


FIG_3_2 = [
    [3.3, 8.8, 4.4, 5.3, 1.5],
    [1.5, 3.0, 2.3, 1.9, 0.5],
    [0.1, 0.7, 0.7, 0.4, -0.4],
    [-1.0, -0.4, -0.4, -0.6, -1.2],
    [-1.9, -1.3, -1.2, -1.4, -2.0],
]
FIG_3_5 = [
    [22.0, 24.4, 22.0, 19.4, 17.5],
    [19.8, 22.0, 19.8, 17.8, 16.0],
    [17.8, 19.8, 17.8, 16.0, 14.4],
    [16.0, 17.8, 16.0, 14.4, 13.0],
    [14.4, 16.0, 14.4, 13.0, 11.7],
]


def test_gridworld_5x5_structure():
    mdp = examples.gridworld_5x5()
    assert len(mdp.states) == 25 and not mdp.terminal.any() and mdp.gamma == 0.9
    for action in grid.ACTIONS:
        assert transitions(mdp, (0, 1), action) == {(4, 1): (1.0, 10.0)}
        assert transitions(mdp, (0, 3), action) == {(2, 3): (1.0, 5.0)}
    assert transitions(mdp, (4, 4), "down") == {(4, 4): (1.0, -1.0)}
    assert transitions(mdp, (4, 4), "up") == {(3, 4): (1.0, 0.0)}


def test_gridworld_5x5_random_policy_figure_3_2():
    mdp = examples.gridworld_5x5()
    V = mdp.mrp(rl.uniform_policy(mdp)).values()
    np.testing.assert_array_equal(np.round(V, 1).reshape(5, 5), FIG_3_2)


def test_gridworld_5x5_optimal_values_figure_3_5():
    V = dp.value_iteration(examples.gridworld_5x5()).V
    np.testing.assert_array_equal(np.round(V, 1).reshape(5, 5), FIG_3_5)


FIG_17_3 = [
    [0.812, 0.868, 0.918, 0.0],
    [0.762, np.nan, 0.660, 0.0],
    [0.705, 0.655, 0.611, 0.388],
]


def policy_of(mdp, pi):
    """``{cell: action}`` of a deterministic policy, non-terminal cells only."""
    return {
        s: mdp.actions[a]
        for s, a, t in zip(mdp.states, np.argmax(pi, axis=1), mdp.terminal, strict=True)
        if not t
    }


def test_russell_norvig_4x3_structure():
    mdp = examples.russell_norvig_4x3()
    assert mdp.layout.shape == (3, 4)
    assert mdp.layout.walls == {(1, 1)}
    assert mdp.layout.start == (2, 0)
    assert dict(mdp.layout.terminals) == {
        (0, 3): pytest.approx(0.96),
        (1, 3): pytest.approx(-1.04),
    }
    assert len(mdp.states) == 11 and (1, 1) not in mdp.states
    assert mdp.states[:4] == ((0, 0), (0, 1), (0, 2), (0, 3))
    # 0.8 intended, 0.1 each side; bumping into the wall (1, 1) stays.
    assert transitions(mdp, (1, 2), "up") == {
        (0, 2): (pytest.approx(0.8), pytest.approx(-0.04)),
        (1, 2): (pytest.approx(0.1), pytest.approx(-0.04)),
        (1, 3): (pytest.approx(0.1), pytest.approx(-1.04)),
    }
    assert transitions(mdp, (0, 2), "right") == {
        (0, 3): (pytest.approx(0.8), pytest.approx(0.96)),
        (0, 2): (pytest.approx(0.1), pytest.approx(-0.04)),
        (1, 2): (pytest.approx(0.1), pytest.approx(-0.04)),
    }


def test_russell_norvig_4x3_utilities_figure_17_3():
    mdp = examples.russell_norvig_4x3()
    V = dp.value_iteration(mdp).V
    np.testing.assert_array_equal(np.round(as_grid(mdp, V), 3), FIG_17_3)


def test_aima_convention_is_needed_for_figure_17_3():
    # Paying only +-1 on the move into an exit (not reward +- 1) misses AIMA's numbers.
    mdp = grid.build(
        examples.RUSSELL_NORVIG_4X3_MAP,
        step_reward=-0.04,
        terminals={"+": 1.0, "-": -1.0},
        slip=0.2,
    )
    V = dp.value_iteration(mdp).V
    assert round(V[mdp.index((2, 0))], 3) == 0.745 != 0.705


def test_russell_norvig_4x3_optimal_policy_figure_17_2a():
    mdp = examples.russell_norvig_4x3()
    assert policy_of(mdp, dp.value_iteration(mdp).policy) == {
        (0, 0): "right",
        (0, 1): "right",
        (0, 2): "right",
        (1, 0): "up",
        (1, 2): "up",
        (2, 0): "up",
        (2, 1): "left",
        (2, 2): "left",
        (2, 3): "left",
    }


def test_russell_norvig_4x3_policies_figure_17_2b():
    # Quotes from AIMA 3rd ed. section 17.1 (Figure 17.2(b)'s regimes). Of its four
    # boundaries we reproduce -0.0850 and -0.0221 (next test); we compute -1.6497 and
    # -0.4526 where the 3rd edition prints -1.6284 and -0.4278, so the tests below
    # stay well inside each regime.
    # AIMA's text: "life is so painful that the agent heads straight for the nearest
    # exit, even if the exit is worth -1" (R(s) < -1.6284).
    pi = policy_of(
        m := examples.russell_norvig_4x3(-2.0), dp.policy_iteration(m).policy
    )
    assert pi[(1, 2)] == "right" and pi[(2, 3)] == "up"
    # "-0.4278 < R(s) < -0.0850 ... the agent takes the shortcut from (3,1)",
    # AIMA's (x, y) for our (2, 2), and risks the -1 exit from (2, 3).
    pi = policy_of(
        m := examples.russell_norvig_4x3(-0.2), dp.policy_iteration(m).policy
    )
    assert pi[(2, 2)] == "up" and pi[(2, 3)] == "left"
    # "-0.0221 < R(s) < 0 ... In (4,1) and (3,2), the agent heads directly away from
    # the -1 state", AIMA's (x, y) for our (2, 3) and (1, 2).
    pi = policy_of(
        m := examples.russell_norvig_4x3(-0.01), dp.policy_iteration(m).policy
    )
    assert pi[(2, 3)] == "down" and pi[(1, 2)] == "left"


@pytest.mark.parametrize(("boundary", "cell"), [(-0.0850, (2, 1)), (-0.0221, (2, 3))])
def test_russell_norvig_4x3_regime_boundaries_match_aima(boundary, cell):
    def action(reward):
        mdp = examples.russell_norvig_4x3(reward)
        return policy_of(mdp, dp.policy_iteration(mdp).policy)[cell]

    assert action(boundary - 0.0005) != action(boundary + 0.0005)


def test_lecture_maze_is_the_printed_array():
    mdp = examples.lecture_maze()
    layout = mdp.layout
    assert layout.shape == (5, 5)
    assert layout.start == (0, 0)
    assert dict(layout.terminals) == {(4, 4): 1.0}
    walls = np.argwhere(np.array(examples.LECTURE_MAZE_ARRAY) == 1)
    assert layout.walls == {tuple(int(i) for i in w) for w in walls}
    assert examples.LECTURE_MAZE_ARRAY[0] == (2, 0, 0, 0, 0)
    assert examples.LECTURE_MAZE_ARRAY[4] == (0, 0, 0, 1, 3)
    assert mdp.gamma == 0.95 and len(mdp.states) == 25 - 8


def test_lecture_maze_rewards():
    mdp = examples.lecture_maze()
    assert transitions(mdp, (3, 4), "down") == {(4, 4): (1.0, 1.0)}
    assert transitions(mdp, (0, 0), "right") == {(0, 1): (1.0, -0.1)}
    assert transitions(mdp, (0, 1), "down") == {(0, 1): (1.0, -0.1)}  # wall
    np.testing.assert_array_equal(mdp.terminal, [s == (4, 4) for s in mdp.states])


def test_assignment_grid():
    mdp = examples.assignment_grid()
    layout = mdp.layout
    assert layout.shape == (10, 10) and layout.start == (0, 0) and not layout.walls
    assert dict(layout.terminals) == {
        (1, 1): -1.0,
        (8, 8): -1.0,
        (9, 9): -1.0,
        (2, 2): 1.0,
        (3, 8): 1.0,  # the lecture's goal (x, y) = (8, 3)
    }
    assert transitions(mdp, (3, 7), "right") == {(3, 8): (1.0, 1.0)}
    assert transitions(mdp, (0, 1), "down") == {(1, 1): (1.0, -1.0)}
    assert transitions(mdp, (0, 9), "right") == {(0, 9): (1.0, 0.0)}
    assert mdp.terminal.sum() == 5


def test_windy_gridworld():
    mdp = examples.windy_gridworld()
    assert mdp.layout.shape == (7, 10) and mdp.layout.start == (3, 0)
    assert mdp.layout.wind == (0, 0, 0, 1, 1, 1, 2, 2, 1, 0)
    assert dict(mdp.layout.terminals) == {(3, 7): -1.0}
    # The wind of the column left: from column 6 (wind 2) moving right.
    assert transitions(mdp, (3, 6), "right") == {(1, 7): (1.0, -1.0)}
    assert transitions(mdp, (3, 2), "right") == {(3, 3): (1.0, -1.0)}
    assert transitions(mdp, (0, 5), "right") == {(0, 6): (1.0, -1.0)}  # top edge
    assert transitions(mdp, (6, 7), "up") == {(3, 7): (1.0, -1.0)}  # 1 + 2 into G
    assert transitions(mdp, (5, 7), "up") == {(2, 7): (1.0, -1.0)}  # blown past G
    V = dp.value_iteration(mdp).V
    assert V[mdp.index((3, 0))] == -15.0


def test_windy_gridworld_with_kings_moves():
    # S&B Exercise 6.9: the diagonals too; a move off the grid is one blocked move
    mdp = examples.windy_gridworld(moves="king")
    assert mdp.actions == grid.KING_ACTIONS and len(mdp.actions) == 8
    assert transitions(mdp, (3, 6), "up-right") == {(0, 7): (1.0, -1.0)}
    assert transitions(mdp, (6, 0), "down-right") == {(6, 0): (1.0, -1.0)}
    # from column 8 (wind 1) up-left: the move to (0, 7), then the top edge
    assert transitions(mdp, (1, 8), "up-left") == {(0, 7): (1.0, -1.0)}
    assert transitions(mdp, (4, 6), "down-left") == {(3, 5): (1.0, -1.0)}  # wind 2
    V = dp.policy_iteration(mdp).V
    assert V[mdp.index((3, 0))] == -7.0  # S&B's answer: 7 steps
    with_stay = examples.windy_gridworld(moves="king+stay")
    assert with_stay.actions[-1] == "stay"
    assert transitions(with_stay, (3, 6), "stay") == {(1, 6): (1.0, -1.0)}  # blown
    assert transitions(with_stay, (3, 0), "stay") == {(3, 0): (1.0, -1.0)}
    assert dp.policy_iteration(with_stay).V[mdp.index((3, 0))] == -7.0


def test_windy_gridworld_with_stochastic_wind():
    # S&B Exercise 6.10: a windy column pushes its wind +-1, a third each
    mdp = examples.windy_gridworld(moves="king", stochastic=True)
    third = 1 / 3
    assert transitions(mdp, (3, 6), "right") == {
        (0, 7): (third, -1.0),
        (1, 7): (third, -1.0),
        (2, 7): (third, -1.0),
    }
    assert transitions(mdp, (3, 1), "right") == {(3, 2): (1.0, -1.0)}  # calm
    # wind 1 at the top edge: pushes 1 and 2 both stop at row 0
    top = transitions(mdp, (1, 3), "right")
    assert top == {(0, 4): (2 * third, -1.0), (1, 4): (third, -1.0)}
    # into the goal with one of the three pushes (goal (3, 7) from (4, 8), wind 1)
    assert transitions(mdp, (4, 8), "left") == {
        (4, 7): (third, -1.0),
        (3, 7): (third, -1.0),
        (2, 7): (third, -1.0),
    }
    np.testing.assert_allclose(mdp.P.sum(axis=2), 1.0)
    start = mdp.index((3, 0))
    V = dp.policy_iteration(mdp).V
    np.testing.assert_allclose(-V[start], 11.8198079561, atol=1e-9)
    np.testing.assert_allclose(dp.value_iteration(mdp).V[start], V[start], atol=1e-6)
    four = examples.windy_gridworld(stochastic=True)
    np.testing.assert_allclose(
        -dp.policy_iteration(four).V[start], 20.6282578875, atol=1e-9
    )


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (dict(moves="queen"), ValueError, "moves must be one of"),
        (dict(moves=8), ValueError, "moves must be one of"),
        (dict(stochastic_wind=1), TypeError, "stochastic_wind must be True or False"),
        (dict(moves="king", slip=0.1), ValueError, "slip is defined for the four"),
    ],
)
def test_build_refuses_bad_moves_and_wind_options(kwargs, error, match):
    with pytest.raises(error, match=match):
        grid.build("S.+", terminals={"+": 1.0}, **kwargs)


@pytest.mark.parametrize("make", ALL_EXAMPLES)
def test_each_call_returns_a_fresh_model(make):
    assert make() is not make()


@pytest.mark.parametrize("make", GRID_EXAMPLES)
def test_grid_examples_are_row_major_grid_mdps(make):
    mdp = make()
    assert isinstance(mdp, grid.GridMDP) and isinstance(mdp, rl.MDP)
    assert mdp.states == tuple(sorted(mdp.states)) == mdp.layout.cells
    assert mdp.actions == grid.ACTIONS
    np.testing.assert_array_equal(
        mdp.terminal, [s in mdp.layout.terminals for s in mdp.states]
    )
    np.testing.assert_allclose(np.einsum("sat,sat->sa", mdp.P, mdp.reward), mdp.R)


# --- the grid builder ---------------------------------------------------------------


def test_parse_reads_the_map():
    layout = grid.parse(
        """
        S.#
        .G.
        """,
        terminals={"G": 2.0},
    )
    assert layout.rows == ("S.#", ".G.")
    assert layout.shape == (2, 3)
    assert layout.start == (0, 0)
    assert layout.walls == {(0, 2)}
    assert dict(layout.terminals) == {(1, 1): 2.0}
    assert layout.cells == ((0, 0), (0, 1), (1, 0), (1, 1), (1, 2))
    assert layout.char((1, 1)) == "G"
    assert grid.parse(["S.", ".."]).rows == ("S.", "..")


def test_slip_probabilities():
    mdp = grid.build("...\n...\n...", slip=0.5)
    s = {t: (p, r) for t, (p, r) in transitions(mdp, (1, 1), "up").items()}
    assert s == {(0, 1): (0.5, 0.0), (1, 2): (0.25, 0.0), (1, 0): (0.25, 0.0)}
    corner = transitions(mdp, (0, 0), "up")  # up and left bump, right moves
    assert corner == {(0, 0): (0.75, 0.0), (0, 1): (0.25, 0.0)}


def test_off_grid_reward_applies_to_walls_and_edges():
    mdp = grid.build(".#", step_reward=-1.0, off_grid_reward=-5.0)
    assert transitions(mdp, (0, 0), "right") == {(0, 0): (1.0, -5.0)}
    assert transitions(mdp, (0, 0), "up") == {(0, 0): (1.0, -5.0)}


def test_conditional_reward_when_outcomes_share_a_next_state():
    # From (0, 0) with wind 1 in column 0, "down" with slip 0.5: down then blown back
    # to (0, 0) (prob 0.5, a move, -1), left bumps and stays (0.25, -5), right moves
    # to (0, 1) (0.25, -1). r(s, a, s') is the conditional mean E[R | s, a, s'].
    mdp = grid.build(
        "..\n..", step_reward=-1.0, off_grid_reward=-5.0, slip=0.5, wind=[1, 0]
    )
    out = transitions(mdp, (0, 0), "down")
    assert out.keys() == {(0, 0), (0, 1)}
    assert out[(0, 0)] == (0.75, pytest.approx((0.5 * -1 + 0.25 * -5) / 0.75))
    assert out[(0, 1)] == (0.25, -1.0)
    assert mdp.R[0, 1] == pytest.approx(0.5 * -1 + 0.25 * -5 + 0.25 * -1)


@pytest.mark.parametrize(
    ("text_map", "kwargs", "error", "match"),
    [
        ("..\n...", {}, ValueError, "ragged"),
        ("", {}, ValueError, "empty"),
        ("S?", {}, ValueError, r"unknown map characters \['\?'\]"),
        ("SS", {}, ValueError, "2 start cells"),
        ("##", {}, ValueError, "only walls"),
        (
            "S.",
            {"terminals": {"G": 1.0}},
            ValueError,
            "'G' is declared but does not appear",
        ),
        ("SG", {"terminals": {"GG": 1.0}}, ValueError, "single map characters"),
        ("S.", {"terminals": {".": 1.0}}, ValueError, "reserved character '.'"),
        ("SG", {"terminals": {"G": "one"}}, TypeError, "must be a real number"),
        ("SG", {"terminals": {"G": float("inf")}}, ValueError, "must be finite"),
        ("SG", {"terminals": ["G"]}, TypeError, "terminals must be a mapping"),
        ("SAa", {"teleports": {"A": ("b", 1.0)}}, ValueError, "exactly once"),
        ("SAaa", {"teleports": {"A": ("a", 1.0)}}, ValueError, "exactly once"),
        ("SAa", {"teleports": {"A": "a"}}, TypeError, "must be a pair"),
        ("S.", {"wind": [0]}, ValueError, "wind has 1 entries but the map has 2"),
        ("S.", {"wind": [0, -1]}, ValueError, "wind strength must be >= 0"),
        ("S.", {"wind": [0, 1.5]}, TypeError, "wind strength must be an integer"),
        ("S.", {"slip": 1.5}, ValueError, r"slip must be in \[0, 1\]"),
        ("S.", {"slip": -0.1}, ValueError, r"slip must be in \[0, 1\]"),
        ("S.", {"step_reward": None}, TypeError, "step_reward must be a real number"),
        ("S.", {"gamma": 2.0}, ValueError, r"gamma must be in \[0, 1\]"),
    ],
)
def test_build_rejects_bad_input(text_map, kwargs, error, match):
    with pytest.raises(error, match=match):
        grid.build(text_map, **kwargs)


def test_build_rejects_a_map_that_is_not_text():
    with pytest.raises(TypeError, match="the map must be a string"):
        grid.build(42)


def test_grid_mdp_checks_its_reward_table():
    mdp = examples.gridworld_4x4()
    bad = np.array(mdp.reward)
    bad[1, 0, 1] = 7.0
    with pytest.raises(
        ValueError, match=r"reward does not average to R at \(s=\(0, 1\), a='up'\)"
    ):
        grid.GridMDP(
            mdp.P,
            mdp.R,
            1.0,
            states=mdp.states,
            actions=mdp.actions,
            terminal=mdp.terminal,
            layout=mdp.layout,
            reward=bad,
        )
    with pytest.raises(TypeError, match="layout must be a GridLayout"):
        grid.GridMDP(mdp.P, mdp.R, 1.0, states=mdp.states, reward=mdp.reward)


BUILD_CASES = [
    (examples.GRIDWORLD_4X4_MAP, dict(step_reward=-1.0, terminals={"T": -1.0})),
    (
        examples.GRIDWORLD_5X5_MAP,
        dict(teleports={"A": ("a", 10.0), "B": ("b", 5.0)}, off_grid_reward=-1.0),
    ),
    (
        examples.RUSSELL_NORVIG_4X3_MAP,
        dict(step_reward=-0.04, terminals={"+": 0.96, "-": -1.04}, slip=0.2),
    ),
    (examples.LECTURE_MAZE_MAP, dict(step_reward=-0.1, terminals={"G": 1.0})),
    (examples.ASSIGNMENT_MAP, dict(terminals={"G": 1.0, "X": -1.0})),
    (
        examples.WINDY_GRIDWORLD_MAP,
        dict(
            step_reward=-1.0, terminals={"G": -1.0}, wind=examples.WINDY_GRIDWORLD_WIND
        ),
    ),
    (
        "S.#.\n....\n.+.-",
        dict(
            terminals={"+": 1.0, "-": -1.0},
            slip=0.5,
            wind=(0, 1, 2, 1),
            off_grid_reward=-2.0,
            step_reward=-0.5,
        ),
    ),
    ("S..\n.#.\n..+", dict(terminals={"+": 1.0}, slip=1.0, step_reward=-0.3)),
    (
        examples.WINDY_GRIDWORLD_MAP,
        dict(
            step_reward=-1.0,
            terminals={"G": -1.0},
            wind=examples.WINDY_GRIDWORLD_WIND,
            moves="king+stay",
            stochastic_wind=True,
        ),
    ),
    # slip and a stochastic wind together: 3 x 3 outcomes, some merged
    (
        "S..\n#..\n.-+",
        dict(
            slip=0.4,
            wind=(1, 2, 1),
            stochastic_wind=True,
            terminals={"+": 1.0, "-": -1.0},
        ),
    ),
    (
        "S#.\n.#.\n..+",
        dict(terminals={"+": 1.0}, moves="king", off_grid_reward=-2.0, wind=(0, 1, 0)),
    ),
]


@pytest.mark.parametrize(("text_map", "kwargs"), BUILD_CASES)
def test_vectorised_build_equals_the_outcomes_loop(text_map, kwargs):
    # outcomes() is the grid dynamics one cell at a time (rules 1-5); build()
    # computes every cell at once, and must give exactly the same numbers.
    mdp = grid.build(text_map, **kwargs)
    layout = grid.parse(
        text_map,
        terminals=kwargs.get("terminals"),
        teleports=kwargs.get("teleports"),
        wind=kwargs.get("wind"),
    )
    names = ("step_reward", "off_grid_reward", "slip", "stochastic_wind")
    rules = {k: kwargs[k] for k in names if k in kwargs}
    S, A = mdp.n_states, mdp.n_actions
    P, R, total = np.zeros((S, A, S)), np.zeros((S, A)), np.zeros((S, A, S))
    index = {cell: i for i, cell in enumerate(mdp.states)}
    for s, cell in enumerate(mdp.states):
        if mdp.terminal[s]:
            P[s, :, s] = 1.0
            continue
        for a, action in enumerate(mdp.actions):
            for p, nxt, r in grid.outcomes(layout, cell, action, **rules):
                P[s, a, index[nxt]] += p
                R[s, a] += p * r
                total[s, a, index[nxt]] += p * r
    np.testing.assert_array_equal(mdp.P, P)
    np.testing.assert_array_equal(mdp.R, R)
    reward = np.divide(total, P, out=np.zeros_like(P), where=P > 0)
    np.testing.assert_array_equal(mdp.reward, reward)


def test_env_samples_a_big_grid_from_its_sparse_rows():
    n = 60
    mdp = grid.build(
        ["S" + "." * (n - 1)] + ["." * n] * (n - 2) + ["." * (n - 1) + "G"],
        step_reward=-1.0,
        terminals={"G": 0.0},
        slip=0.2,
    )
    env = rl.envs.GridWorldEnv(mdp, observation="index")
    s, _ = env.reset(seed=0)
    counts = {}
    for _ in range(3000):
        env.s = mdp.index((5, 5))
        s1, r, *_, info = env.step(2)  # right: 0.8 right, 0.1 up, 0.1 down
        counts[mdp.states[s1]] = counts.get(mdp.states[s1], 0) + 1
        assert r == -1.0 and info["prob"] in (0.8, 0.1)
    assert set(counts) == {(5, 6), (4, 5), (6, 5)}
    assert abs(counts[(5, 6)] / 3000 - 0.8) < 0.03
