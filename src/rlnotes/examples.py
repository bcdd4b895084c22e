"""Classic tabular models from the lecture and its sources.

Each function returns a fresh model and says which table or figure it reproduces.
Grid worlds are built with :func:`rlnotes.grid.build`: states are ``(row, col)``
cells, row 0 at the top, actions ``("up", "down", "right", "left")``.
"""

from __future__ import annotations

import numpy as np

from .grid import GridMDP, build
from .models import MDP, MRP, MarkovChain

__all__ = [
    "ASSIGNMENT_MAP",
    "GRIDWORLD_4X4_MAP",
    "GRIDWORLD_5X5_MAP",
    "LECTURE_MAZE_ARRAY",
    "LECTURE_MAZE_MAP",
    "RUSSELL_NORVIG_4X3_MAP",
    "WINDY_GRIDWORLD_MAP",
    "WINDY_GRIDWORLD_WIND",
    "assignment_grid",
    "gridworld_4x4",
    "gridworld_5x5",
    "lecture_maze",
    "random_walk",
    "russell_norvig_4x3",
    "sleep_run_icecream",
    "student_chain",
    "student_mdp",
    "student_mrp",
    "windy_gridworld",
]

# --- Markov chains and reward processes --------------------------------------------


def sleep_run_icecream() -> MarkovChain:
    """The lecture's Markov process: a day of sleeping, running and eating ice cream.

    Reproduces the lecture's transition table (IKT-441 lecture 2, "Markov Process")::

                   Sleep  Run  Ice Cream
        Sleep       0.2   0.6   0.2
        Run         0.1   0.6   0.3
        Ice Cream   0.2   0.7   0.1
    """
    P = [[0.2, 0.6, 0.2], [0.1, 0.6, 0.3], [0.2, 0.7, 0.1]]
    return MarkovChain(P, ("Sleep", "Run", "Ice Cream"))


STUDENT_STATES = ("C1", "C2", "C3", "Pass", "Pub", "FB", "Sleep")


def student_chain() -> MarkovChain:
    """David Silver's student Markov chain (RL course, lecture 2, "Example: Student
    Markov Chain"). Sleep is absorbing."""
    P = np.zeros((7, 7))
    i = {s: k for k, s in enumerate(STUDENT_STATES)}
    for s, row in {
        "C1": {"C2": 0.5, "FB": 0.5},
        "C2": {"C3": 0.8, "Sleep": 0.2},
        "C3": {"Pass": 0.6, "Pub": 0.4},
        "Pass": {"Sleep": 1.0},
        "Pub": {"C1": 0.2, "C2": 0.4, "C3": 0.4},
        "FB": {"C1": 0.1, "FB": 0.9},
        "Sleep": {"Sleep": 1.0},
    }.items():
        for s1, p in row.items():
            P[i[s], i[s1]] = p
    return MarkovChain(P, STUDENT_STATES)


def student_mrp(gamma: float = 0.9) -> MRP:
    """David Silver's student MRP (lecture 2, "Example: Student MRP").

    Rewards on leaving each state: C1, C2, C3 -2, Pass +10, Pub +1, FB -1, Sleep 0.
    Silver's slides print the values (rounded) for gamma 0, 0.9 and 1, e.g.
    gamma 0.9: C1 -5.0, C2 0.9, C3 4.1, Pass 10, Pub 1.9, FB -7.6, Sleep 0.
    """
    chain = student_chain()
    R = [-2.0, -2.0, -2.0, 10.0, 1.0, -1.0, 0.0]
    return MRP(chain.P, R, gamma, chain.states)


def student_mdp(gamma: float = 1.0) -> MDP:
    """David Silver's student MDP (lecture 2, "Example: Student MDP").

    States C1, C2, C3, FB and the terminal Sleep (Silver's "Pass" square is the
    Study action from C3, which pays +10 and ends in Sleep). Each state has two of
    the five actions, so ``allowed`` masks the others. Silver prints, for gamma 1,
    the values of the uniform random policy (C1 -1.3, C2 2.7, C3 7.4, FB -2.3),
    ``v*`` (6, 8, 10, 6) and ``q*``.
    """
    states = ("C1", "C2", "C3", "FB", "Sleep")
    actions = ("Study", "Facebook", "Quit", "Sleep", "Pub")
    s = {name: k for k, name in enumerate(states)}
    a = {name: k for k, name in enumerate(actions)}
    P = np.zeros((5, 5, 5))
    R = np.zeros((5, 5))
    allowed = np.zeros((5, 5), dtype=bool)
    table = {
        ("C1", "Study"): ({"C2": 1.0}, -2.0),
        ("C1", "Facebook"): ({"FB": 1.0}, -1.0),
        ("C2", "Study"): ({"C3": 1.0}, -2.0),
        ("C2", "Sleep"): ({"Sleep": 1.0}, 0.0),
        ("C3", "Study"): ({"Sleep": 1.0}, 10.0),
        ("C3", "Pub"): ({"C1": 0.2, "C2": 0.4, "C3": 0.4}, 1.0),
        ("FB", "Facebook"): ({"FB": 1.0}, -1.0),
        ("FB", "Quit"): ({"C1": 1.0}, 0.0),
    }
    for (state, action), (successors, reward) in table.items():
        allowed[s[state], a[action]] = True
        R[s[state], a[action]] = reward
        for nxt, p in successors.items():
            P[s[state], a[action], s[nxt]] = p
    # Sleep is terminal: one (any) action, a zero-reward self-loop.
    allowed[s["Sleep"], a["Sleep"]] = True
    P[s["Sleep"], a["Sleep"], s["Sleep"]] = 1.0
    terminal = np.array([name == "Sleep" for name in states])
    return MDP(P, R, gamma, states, actions, terminal=terminal, allowed=allowed)


def random_walk(gamma: float = 1.0) -> MDP:
    """Sutton & Barto's random walk (Example 6.2, Figure 6.2's five-state chain).

    States ``"L", "A", "B", "C", "D", "E", "R"`` in this order; ``L`` and ``R``
    are the terminal ends. Actions ``"left"``, ``"right"`` move deterministically;
    entering ``R`` pays +1, every other move 0. Episodes start in ``C``. Under the
    uniform random policy the true values of A..E are 1/6, 2/6, ..., 5/6.
    """
    states = ("L", "A", "B", "C", "D", "E", "R")
    P = np.zeros((7, 2, 7))
    R = np.zeros((7, 2))
    for s in (0, 6):
        P[s, :, s] = 1.0
    for s in range(1, 6):
        P[s, 0, s - 1] = 1.0
        P[s, 1, s + 1] = 1.0
    R[5, 1] = 1.0
    terminal = np.array([True, False, False, False, False, False, True])
    return MDP(P, R, gamma, states, ("left", "right"), terminal=terminal)


# --- Grid worlds --------------------------------------------------------------------

GRIDWORLD_4X4_MAP = """
T...
....
....
...T
"""


def gridworld_4x4() -> GridMDP:
    """Sutton & Barto's 4x4 gridworld (Example 4.1, Figure 4.1).

    16 states ``(0, 0) .. (3, 3)``; the corners ``(0, 0)`` and ``(3, 3)`` are one
    terminal state in the book, two absorbing cells here (same values). Every
    transition pays -1, moves off the grid leave the state unchanged, gamma 1.
    Figure 4.1 shows iterative policy evaluation of the random policy; the limit is
    ``0 -14 -20 -22 / -14 -18 -20 -20 / -20 -20 -18 -14 / -22 -20 -14 0``.
    """
    return build(GRIDWORLD_4X4_MAP, step_reward=-1.0, terminals={"T": -1.0}, gamma=1.0)


GRIDWORLD_5X5_MAP = """
.A.B.
.....
...b.
.....
.a...
"""


def gridworld_5x5(gamma: float = 0.9) -> GridMDP:
    """Sutton & Barto's 5x5 gridworld (Example 3.5 and 3.8, Figures 3.2 and 3.5).

    From A ``(0, 1)`` every action jumps to A' ``(4, 1)`` with +10, from B
    ``(0, 3)`` to B' ``(2, 3)`` with +5 (``a``/``b`` in the map); moves off the
    grid pay -1 and leave the state unchanged, other moves pay 0; gamma 0.9.
    Figure 3.2 gives the random policy's values (3.3 8.8 4.4 5.3 1.5 in the top
    row) and Figure 3.5 the optimal ones (22.0 24.4 22.0 19.4 17.5).
    """
    return build(
        GRIDWORLD_5X5_MAP,
        teleports={"A": ("a", 10.0), "B": ("b", 5.0)},
        off_grid_reward=-1.0,
        gamma=gamma,
    )


RUSSELL_NORVIG_4X3_MAP = """
...+
.#.-
S...
"""


def russell_norvig_4x3(reward: float = -0.04, gamma: float = 1.0) -> GridMDP:
    """Russell & Norvig's 4x3 world (AIMA 3rd ed., Figures 17.1-17.3), the
    lecture's "start / end +1 / end -1" grid.

    3 rows x 4 columns, a wall at ``(1, 1)``, the +1 exit at ``(0, 3)``, the -1
    exit at ``(1, 3)``, start ``(2, 0)``. The agent moves as intended with
    probability 0.8 and at right angles with 0.1 each; bumping into a wall or the
    edge leaves it in place.

    AIMA writes ``U(s) = R(s) + gamma max_a sum_s' P(s'|s, a) U(s')`` with
    ``R(s) = reward`` in every non-terminal state and ``U = R = +-1`` in the
    exits. As a reward on transitions that is: every move pays ``reward``, and the
    move into an exit pays ``reward`` plus the exit's +1 or -1. With this the
    values are AIMA's utilities exactly (Figure 17.3, ``reward=-0.04``, gamma 1):
    ``0.812 0.868 0.918 / 0.762 . 0.660 / 0.705 0.655 0.611 0.388``. Use
    ``gamma < 1`` for ``reward >= 0``, where the undiscounted values diverge.
    """
    return build(
        RUSSELL_NORVIG_4X3_MAP,
        step_reward=reward,
        terminals={"+": reward + 1.0, "-": reward - 1.0},
        slip=0.2,
        gamma=gamma,
    )


#: The lecture's maze as printed by ``env.reset()`` of ``Maze-5x5-NormalMaze-v0``
#: (gym-maze's state array: 0 free, 1 wall, 2 player, 3 target).
LECTURE_MAZE_ARRAY = (
    (2, 0, 0, 0, 0),
    (0, 1, 1, 1, 0),
    (0, 1, 0, 1, 0),
    (0, 1, 0, 1, 0),
    (0, 0, 0, 1, 3),
)
LECTURE_MAZE_MAP = "\n".join(
    "".join(".#SG"[code] for code in row) for row in LECTURE_MAZE_ARRAY
)


def lecture_maze(gamma: float = 0.95) -> GridMDP:
    """The lecture's 5x5 maze ("Gridworld (Maze) environment", gym-maze's
    ``Maze-5x5-NormalMaze-v0`` with ``random.seed(42)``).

    The map is the array the lecture prints (``2`` the player at ``(0, 0)``,
    ``3`` the target at ``(4, 4)``, ``1`` walls)::

        [[2 0 0 0 0]
         [0 1 1 1 0]
         [0 1 0 1 0]
         [0 1 0 1 0]
         [0 0 0 1 3]]

    Reward -0.1 per step and +1 on entering the target ("-0.1 for non terminal
    steps, +1 for terminal steps"), which ends the episode. Deterministic moves; a
    move into a wall or off the grid stays. ``gamma=0.95`` as in the lecture's
    Q-learning code.
    """
    return build(LECTURE_MAZE_MAP, step_reward=-0.1, terminals={"G": 1.0}, gamma=gamma)


def _assignment_map() -> str:
    rows = [["."] * 10 for _ in range(10)]
    rows[0][0] = "S"
    for x, y in [
        (1, 1),
        (9, 9),
        (8, 8),
    ]:  # the lecture's (x, y); our (row, col) = (y, x)
        rows[y][x] = "X"
    for x, y in [(2, 2), (8, 3)]:
        rows[y][x] = "G"
    return "\n".join("".join(row) for row in rows)


ASSIGNMENT_MAP = _assignment_map()


def assignment_grid(gamma: float = 0.95) -> GridMDP:
    """The example environment of the lecture's assignment ("Example
    Implementation", ``Environment(10, 10, obstacles, goals)``).

    A 10x10 grid, obstacles at (1, 1), (8, 8), (9, 9), goals at (2, 2) and
    (8, 3), in the lecture's ``(x, y)`` coordinates with ``UP = (0, -1)``; here
    ``(row, col) = (y, x)``, so the goal (8, 3) is the cell ``(3, 8)``. Entering a
    goal pays +1, an obstacle -1, and both end the episode; other moves pay 0.
    Moves off the grid stay.

    Differences from the lecture's code, on purpose: its obstacle list has a typo,
    ``[(1, 1), (9, 9, (8, 8))]``, which we read as ``[(1, 1), (9, 9), (8, 8)]``;
    its edge test ``x < width`` lets the agent step to ``x = 10``, off the grid,
    which we block; its ``reset`` is not in the text, so we start at ``(0, 0)``
    and treat both goals as terminal (the original picks a ``self.goal``). The
    actions are ours (up, down, right, left), the original ids are up 0, down 1,
    left 2, right 3. The lecture leaves gamma to the student; 0.95 as in its maze.
    """
    return build(ASSIGNMENT_MAP, terminals={"G": 1.0, "X": -1.0}, gamma=gamma)


WINDY_GRIDWORLD_MAP = """
..........
..........
..........
S......G..
..........
..........
..........
"""
WINDY_GRIDWORLD_WIND = (0, 0, 0, 1, 1, 1, 2, 2, 1, 0)


def windy_gridworld(gamma: float = 1.0) -> GridMDP:
    """Sutton & Barto's windy gridworld (Example 6.5, Figure 6.3 inset).

    7 rows x 10 columns, start ``(3, 0)``, goal ``(3, 7)``; the wind of the column
    the agent leaves pushes it up ``(0, 0, 0, 1, 1, 1, 2, 2, 1, 0)`` cells (never
    off the grid). Every step pays -1 until the goal; gamma 1 (undiscounted). The
    shortest path takes 15 steps, so ``V*(start) = -15``.
    """
    return build(
        WINDY_GRIDWORLD_MAP,
        step_reward=-1.0,
        terminals={"G": -1.0},
        wind=WINDY_GRIDWORLD_WIND,
        gamma=gamma,
    )
