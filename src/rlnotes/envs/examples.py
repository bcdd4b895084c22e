"""Classic tabular models from the lecture and its sources.

Each function returns a fresh model and says which table or figure it reproduces.
Grid worlds are built with :func:`rlnotes.envs.grid.build`: states are ``(row, col)``
cells, row 0 at the top, actions ``("up", "down", "right", "left")``.
"""

from __future__ import annotations

import numpy as np

from .. import _checks
from ..mdp.models import MDP, MRP, MarkovChain
from .grid import GridMDP, build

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
    reward = _checks.finite_real("reward", reward)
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


def windy_gridworld(
    gamma: float = 1.0, *, moves: str = "four", stochastic: bool = False
) -> GridMDP:
    """Sutton & Barto's windy gridworld (Example 6.5, Exercises 6.9 and 6.10).

    7 rows x 10 columns, start ``(3, 0)``, goal ``(3, 7)``; the wind of the column
    the agent leaves pushes it up ``(0, 0, 0, 1, 1, 1, 2, 2, 1, 0)`` cells (never
    off the grid). Every step pays -1 until the goal; gamma 1 (undiscounted). The
    shortest path takes 15 steps, so ``V*(start) = -15``.

    ``moves="king"`` gives king's moves (the diagonals too, Exercise 6.9),
    ``"king+stay"`` a ninth action that stays, still blown by the wind (see
    :data:`rlnotes.envs.grid.ACTION_SETS`); ``stochastic=True`` makes the push of a
    windy column vary by one cell up or down, each a third of the time (Exercise
    6.10). The rules are :func:`rlnotes.envs.grid.build`'s.

    Examples
    --------
    >>> from rlnotes.mdp import dp
    >>> def shortest(mdp):  # reward -1 per step: minus V* is the expected length
    ...     return -float(dp.policy_iteration(mdp).V[mdp.index((3, 0))])
    >>> shortest(windy_gridworld()), shortest(windy_gridworld(moves="king"))
    (15.0, 7.0)
    >>> round(shortest(windy_gridworld(moves="king", stochastic=True)), 4)
    11.8198
    """
    return build(
        WINDY_GRIDWORLD_MAP,
        step_reward=-1.0,
        terminals={"G": -1.0},
        wind=WINDY_GRIDWORLD_WIND,
        stochastic_wind=stochastic,
        moves=moves,
        gamma=gamma,
    )


# --- Classic dynamic-programming examples (Sutton & Barto chapter 4) ----------------

__all__ += ["car_rental", "gamblers_problem"]


def gamblers_problem(p_heads: float = 0.4, goal: int = 100) -> MDP:
    """Sutton & Barto's gambler's problem (Example 4.3, Figure 4.3).

    States are the capital ``0 .. goal``; ``0`` and ``goal`` are terminal. The
    actions are the stakes ``1 .. goal // 2`` and in state ``s`` the stakes
    ``1 .. min(s, goal - s)`` are allowed (the ``allowed`` mask). A stake ``a``
    wins ``a`` with probability ``p_heads`` and loses it otherwise; reaching the
    goal pays +1, every other transition 0, gamma 1. So ``V*(s)`` is the largest
    probability of reaching the goal from ``s``. S&B include the stake 0, which
    never changes the state; it is left out here so that every policy ends its
    episodes and policy evaluation is defined with gamma 1. A terminal state allows
    only the stake 1, as a zero-reward self-loop.

    For ``p_heads < 1/2`` bold play (stake ``min(s, goal - s)``) is optimal; with
    the defaults ``V*(25) = 0.16``, ``V*(50) = 0.4`` and ``V*(75) = 0.64``.
    """
    if isinstance(p_heads, bool) or not isinstance(p_heads, int | float):
        raise TypeError(f"p_heads must be a real number, got {p_heads!r}")
    if not 0.0 < p_heads < 1.0:
        raise ValueError(f"p_heads must be in (0, 1), got {p_heads}")
    if isinstance(goal, bool) or not isinstance(goal, int | np.integer):
        raise TypeError(f"goal must be an integer, got {goal!r}")
    if goal < 2:
        raise ValueError(f"goal must be >= 2, got {goal}")
    goal = int(goal)
    S, stakes = goal + 1, np.arange(1, goal // 2 + 1)
    s = np.arange(S)[:, None]
    allowed = stakes[None, :] <= np.minimum(s, goal - s)
    terminal = (np.arange(S) == 0) | (np.arange(S) == goal)
    allowed[terminal, 0] = True
    P = np.zeros((S, len(stakes), S))
    si, ai = np.nonzero(allowed & ~terminal[:, None])
    win, lose = si + stakes[ai], si - stakes[ai]
    P[si, ai, win] += p_heads
    P[si, ai, lose] += 1.0 - p_heads
    P[terminal, 0, np.flatnonzero(terminal)] = 1.0
    R = np.zeros((S, len(stakes)))
    R[si, ai] = p_heads * (win == goal)
    return MDP(
        P,
        R,
        1.0,
        tuple(range(S)),
        tuple(int(a) for a in stakes),
        terminal=terminal,
        allowed=allowed,
    )


def _poisson_pmf(lam: float, n: int) -> np.ndarray:
    """``P[X = k]`` for ``k = 0 .. n`` of a Poisson(``lam``) variable."""
    ratios = np.concatenate([[1.0], lam / np.arange(1, n + 1)])
    return np.exp(-lam) * np.cumprod(ratios)


def _folded(lam: float, n: int) -> np.ndarray:
    """``F[m, k] = P[min(X, m) = k]``, ``m, k = 0 .. n``: Poisson tails folded at m."""
    pmf = _poisson_pmf(lam, n)
    m, k = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    tail = 1.0 - np.concatenate([[0.0], np.cumsum(pmf)[:-1]])  # P[X >= m]
    return np.where(k < m, pmf[k], 0.0) + np.where(k == m, tail[m], 0.0)


def car_rental(
    max_cars: int = 20,
    max_move: int = 5,
    rental_credit: float = 10.0,
    move_cost: float = 2.0,
    requests: tuple[float, float] = (3.0, 4.0),
    returns: tuple[float, float] = (3.0, 2.0),
    gamma: float = 0.9,
) -> MDP:
    """Jack's car rental (Sutton & Barto Example 4.2, Figure 4.2).

    A state is ``(n1, n2)``, the cars at the two locations at the end of a day
    (``0 .. max_cars`` each, 441 states with the book's numbers). An action is the
    net number of cars moved overnight from the first location to the second,
    ``-max_move .. max_move``, at ``move_cost`` per car; it may move only cars that
    are there. Cars moved to a full location leave the system. Next day the
    requests at each location are Poisson (means ``requests``), each car rented pays
    ``rental_credit``, and the cars returned are Poisson (means ``returns``), usable
    the day after; a location holds at most ``max_cars``. gamma 0.9.

    The Poisson tails are folded onto the boundary: a request for more cars than are
    there rents them all, and returns beyond ``max_cars`` are sent away, so every
    row of ``P`` sums to 1 exactly and ``R`` is the exact expected reward (no
    truncation of the distributions). ``P`` is built as outer products of the two
    locations' transition matrices.
    """
    from .. import _checks

    max_cars = _checks.positive_int("max_cars", max_cars)
    max_move = _checks.nonnegative_int("max_move", max_move)
    rental_credit = float(_checks.real_array("rental_credit", rental_credit, ()))
    move_cost = float(_checks.real_array("move_cost", move_cost, ()))
    lams = _checks.real_array("requests", requests, (2,))
    rets = _checks.real_array("returns", returns, (2,))
    if np.any(lams <= 0) or np.any(rets <= 0):
        raise ValueError(
            f"the Poisson means must be > 0, got requests={tuple(lams)}, "
            f"returns={tuple(rets)}"
        )
    n = max_cars + 1
    cars = np.arange(n)
    moves = np.arange(-max_move, max_move + 1)
    below = cars[None, :] <= cars[:, None]  # [m, j]: j <= m
    T, rented = [], []  # per location: morning cars m -> evening cars, E[rented]
    for lam_request, lam_return in zip(lams, rets, strict=True):
        rent = _folded(lam_request, max_cars)  # rent[m, k] = P[k of m cars rented]
        gap = np.clip(cars[:, None] - cars[None, :], 0, max_cars)  # m - j
        left = np.where(below, np.take_along_axis(rent, gap, axis=1), 0.0)
        # back[j, e] = P[min(j + Y, max_cars) = e] = P[min(Y, room) = e - j]
        room = (max_cars - cars)[:, None]  # free places when j cars are left
        gained = np.clip(cars[None, :] - cars[:, None], 0, max_cars)  # e - j
        back = np.where(below.T, _folded(lam_return, max_cars)[room, gained], 0.0)
        T.append(left @ back)
        rented.append(rent @ cars)
    n1, n2 = (g.ravel() for g in np.meshgrid(cars, cars, indexing="ij"))
    m1 = np.minimum(n1[:, None] - moves[None, :], max_cars)  # (S, A)
    m2 = np.minimum(n2[:, None] + moves[None, :], max_cars)
    allowed = (m1 >= 0) & (m2 >= 0)
    m1, m2 = np.where(allowed, m1, 0), np.where(allowed, m2, 0)
    P = np.einsum("sai,saj->saij", T[0][m1], T[1][m2]).reshape(n * n, len(moves), -1)
    P *= allowed[:, :, None]
    R = rental_credit * (rented[0][m1] + rented[1][m2]) - move_cost * np.abs(moves)
    R = np.where(allowed, R, 0.0)
    states = tuple(zip(n1.tolist(), n2.tolist(), strict=True))
    return MDP(P, R, gamma, states, tuple(moves.tolist()), allowed=allowed)


# --- Longer random walks (Sutton & Barto chapters 7 and 12) -------------------------

__all__ += ["random_walk_chain"]


def random_walk_chain(
    n_states: int = 19,
    left_reward: float = -1.0,
    right_reward: float = 1.0,
    gamma: float = 1.0,
) -> MDP:
    """Sutton & Barto's 19-state random walk (Example 7.1, Figures 7.2 and 12.3).

    States ``0 .. n_states + 1``: ``0`` and ``n_states + 1`` are the terminal
    ends, ``1 .. n_states`` the chain; episodes start in the middle,
    ``(n_states + 1) // 2`` (pass it as ``start`` to :class:`rlnotes.envs.MDPEnv`).
    Actions ``"left"`` and ``"right"`` move deterministically; entering the left
    end pays ``left_reward``, the right end ``right_reward``, all else 0. Under the
    uniform random policy with the defaults the true values are
    ``v(i) = i / 10 - 1``: -0.9, -0.8, ..., 0.9. With ``n_states=5, left_reward=0``
    it is the walk of Example 6.2 (:func:`random_walk`).
    """
    from .. import _checks

    n = _checks.positive_int("n_states", n_states)
    left = float(_checks.real_array("left_reward", left_reward, ()))
    right = float(_checks.real_array("right_reward", right_reward, ()))
    S = n + 2
    inner = np.arange(1, n + 1)
    P = np.zeros((S, 2, S))
    P[[0, S - 1], :, [0, S - 1]] = 1.0
    P[inner, 0, inner - 1] = 1.0
    P[inner, 1, inner + 1] = 1.0
    R = np.zeros((S, 2))
    R[1, 0] += left
    R[n, 1] += right
    terminal = np.zeros(S, dtype=bool)
    terminal[[0, S - 1]] = True
    return MDP(P, R, gamma, tuple(range(S)), ("left", "right"), terminal=terminal)


# --- Maximisation bias (Sutton & Barto Example 6.7) ----------------------------------

__all__ += ["maximization_bias"]


def maximization_bias(n_b_actions: int = 10, mean: float = -0.1) -> MDP:
    """Sutton & Barto's maximisation-bias MDP (Example 6.7, Figure 6.5).

    States ``"L", "B", "A", "R"`` in this order; ``L`` and ``R`` are terminal and
    episodes start in ``A``. In ``A`` two actions are allowed, ``0`` (left, to
    ``B``) and ``1`` (right, to ``R``), both with reward 0. In ``B`` all of the
    ``n_b_actions`` actions ``0 .. n_b_actions - 1`` lead to ``L`` with expected
    reward ``mean``; S&B draw that reward from N(-0.1, 1), which
    :class:`rlnotes.learn.wrappers.RewardNoise` adds to a sampled episode. Going right
    is optimal (``V*(A) = 0``) but with noisy estimates ``max_a Q(B, a)`` is biased
    upwards, so Q-learning goes left more often at first. gamma 1.
    """
    from .. import _checks

    n = _checks.positive_int("n_b_actions", n_b_actions)
    mean = float(_checks.real_array("mean", mean, ()))
    L, B, A, R_ = range(4)
    k = max(n, 2)
    P = np.zeros((4, k, 4))
    R = np.zeros((4, k))
    allowed = np.zeros((4, k), dtype=bool)
    allowed[[L, R_], 0] = True
    P[[L, R_], 0, [L, R_]] = 1.0
    allowed[A, :2] = True
    P[A, 0, B] = P[A, 1, R_] = 1.0
    allowed[B, :n] = True
    P[B, :n, L] = 1.0
    R[B, :n] = mean
    terminal = np.array([True, False, False, True])
    return MDP(
        P,
        R,
        1.0,
        ("L", "B", "A", "R"),
        tuple(range(k)),
        terminal=terminal,
        allowed=allowed,
    )


# --- Planning mazes (Sutton & Barto chapter 8) ---------------------------------------

__all__ += [
    "BLOCKING_MAZE_MAPS",
    "DYNA_MAZE_MAP",
    "SHORTCUT_MAZE_MAPS",
    "blocking_maze",
    "dyna_maze",
    "shortcut_maze",
]

DYNA_MAZE_MAP = """
.......#G
..#....#.
S.#....#.
..#......
.....#...
.........
"""


def dyna_maze(gamma: float = 0.95) -> GridMDP:
    """Sutton & Barto's Dyna maze (Example 8.1, Figures 8.2 and 8.3).

    6 rows x 9 columns with seven wall cells, start ``S`` at ``(2, 0)``, goal ``G``
    at ``(0, 8)``. Deterministic moves; a move into a wall or off the grid stays.
    Every move pays 0 except the move into the goal, which pays +1 and ends the
    episode; gamma 0.95. The shortest path takes 14 steps, so
    ``V*(S) = 0.95 ** 13``.

    >>> import rlnotes as rl
    >>> maze = rl.examples.dyna_maze()
    >>> V = rl.dp.value_iteration(maze).V
    >>> round(float(V[maze.index((2, 0))]), 4), round(0.95**13, 4)
    (0.5133, 0.5133)
    """
    return build(DYNA_MAZE_MAP, terminals={"G": 1.0}, gamma=gamma)


#: The blocking maze before and after the change (S&B Figure 8.4): the gap in the
#: wall moves from the right end to the left end.
BLOCKING_MAZE_MAPS = (
    """
    ........G
    .........
    .........
    ########.
    .........
    ...S.....
    """,
    """
    ........G
    .........
    .........
    .########
    .........
    ...S.....
    """,
)

#: The shortcut maze before and after the change (S&B Figure 8.5): a second gap
#: opens at the right end of the wall.
SHORTCUT_MAZE_MAPS = (
    BLOCKING_MAZE_MAPS[1],
    """
    ........G
    .........
    .........
    .#######.
    .........
    ...S.....
    """,
)


def _changing_maze(maps, changed, gamma) -> GridMDP:
    if not isinstance(changed, bool | np.bool_):
        raise TypeError(f"changed must be a bool, got {changed!r}")
    return build(maps[int(changed)], terminals={"G": 1.0}, gamma=gamma)


def blocking_maze(changed: bool = False, gamma: float = 0.95) -> GridMDP:
    """Sutton & Barto's blocking maze (Example 8.2, Figure 8.4).

    6 x 9, start ``(5, 3)``, goal ``(0, 8)``, +1 for entering the goal and 0
    otherwise, gamma 0.95 (as the Dyna maze). A wall across row 3 leaves a gap at
    its right end; ``changed=True`` gives the maze after the change (S&B: after
    1000 steps), whose gap is at the left end, so the old shortest path is blocked
    and a longer one opens. Shortest paths: 10 steps before, 16 after.

    >>> import rlnotes as rl
    >>> [rl.examples.blocking_maze(c).layout.char((3, 8)) for c in (False, True)]
    ['.', '#']
    """
    return _changing_maze(BLOCKING_MAZE_MAPS, changed, gamma)


def shortcut_maze(changed: bool = False, gamma: float = 0.95) -> GridMDP:
    """Sutton & Barto's shortcut maze (Example 8.3, Figure 8.5).

    As :func:`blocking_maze`, but the wall's only gap is first at the left end
    (shortest path 16 steps); ``changed=True`` (S&B: after 3000 steps) opens a
    second gap at the right end, a shortcut of 10 steps. Nothing on the old path
    changes, so an agent that does not explore keeps the long way.

    >>> import rlnotes as rl
    >>> [rl.examples.shortcut_maze(c).layout.char((3, 8)) for c in (False, True)]
    ['#', '.']
    """
    return _changing_maze(SHORTCUT_MAZE_MAPS, changed, gamma)


# --- Off-policy learning (Sutton & Barto chapter 5.5) --------------------------------

__all__ += ["infinite_variance"]


def infinite_variance() -> MDP:
    """Sutton & Barto's one-state MDP of Example 5.5 (Figure 5.4).

    States ``"s"`` and the terminal ``"end"``; actions ``"left"`` and ``"right"``.
    ``right`` ends the episode with reward 0; ``left`` returns to ``s`` with
    probability 0.9 (reward 0) and ends with probability 0.1 (reward +1), stored as
    the expected reward 0.1. gamma 1. The target policy "always left" has
    ``v_pi(s) = 1``; under the uniform behaviour policy the importance-sampling
    ratio of an episode has infinite variance.

    >>> mdp = infinite_variance()
    >>> round(float(mdp.mrp([[1.0, 0.0], [1.0, 0.0]]).values()[0]), 9)
    1.0
    """
    P = np.zeros((2, 2, 2))
    r = np.zeros((2, 2, 2))
    P[0, 0] = (0.9, 0.1)
    r[0, 0, 1] = 1.0
    P[0, 1, 1] = 1.0
    P[1, :, 1] = 1.0
    terminal = np.array([False, True])
    return MDP(P, r, 1.0, ("s", "end"), ("left", "right"), terminal=terminal)


# --- Function approximation (Sutton & Barto chapters 9 and 11) ----------------------

__all__ += ["baird", "random_walk_1000"]


def random_walk_1000(n_states: int = 1000, jump: int = 100, gamma: float = 1.0) -> MDP:
    """Sutton & Barto's 1000-state random walk (Example 9.1, Figures 9.1 and 9.2).

    States ``0 .. n_states + 1``: ``0`` and ``n_states + 1`` are the terminal ends,
    ``1 .. n_states`` the walk; episodes start in the middle, ``n_states // 2``
    (state 500, pass it as ``start`` to :class:`rlnotes.envs.MDPEnv`). Action
    ``"left"`` jumps to one of the ``jump`` states to the left, ``"right"`` to one of
    the ``jump`` to the right, uniformly; a jump past an end lands in that end, which
    pays -1 (left) or +1 (right), all else 0. The uniform random policy is S&B's
    walk; its exact values are ``mdp.mrp(rl.uniform_policy(mdp)).values()``.

    >>> walk = random_walk_1000()
    >>> walk.n_states, float(walk.P[1, 0, 0]), float(walk.R[950, 1])
    (1002, 1.0, 0.5)
    """
    n = _checks.positive_int("n_states", n_states)
    k = _checks.positive_int("jump", jump)
    gamma = _checks.gamma_value(gamma)
    S = n + 2
    inner = np.arange(1, n + 1)
    steps = np.arange(1, k + 1)
    P = np.zeros((S, 2, S))
    P[[0, S - 1], :, [0, S - 1]] = 1.0
    rows = np.repeat(inner, k)
    left = np.maximum(inner[:, None] - steps[None, :], 0).ravel()
    right = np.minimum(inner[:, None] + steps[None, :], S - 1).ravel()
    np.add.at(P, (rows, 0, left), 1.0)  # counts, then one division: exact sums
    np.add.at(P, (rows, 1, right), 1.0)
    P[inner] /= k
    R = np.zeros((S, 2))
    R[:, 0] = -P[:, 0, 0]
    R[:, 1] = P[:, 1, S - 1]
    R[[0, S - 1]] = 0.0
    terminal = np.zeros(S, dtype=bool)
    terminal[[0, S - 1]] = True
    return MDP(P, R, gamma, tuple(range(S)), ("left", "right"), terminal=terminal)


def baird(gamma: float = 0.99) -> MDP:
    """Baird's counterexample (Sutton & Barto Example 11.1, Figure 11.2).

    Seven states ``1 .. 7``, no terminal state, all rewards 0. Action ``"dashed"``
    goes to one of the six upper states ``1 .. 6`` uniformly, ``"solid"`` to the
    lower state ``7``. S&B's behaviour policy takes dashed with probability 6/7, the
    target policy always solid; so ``v_pi = 0``. The linear features are
    :func:`rlnotes.learn.fa.baird_features`.

    >>> mdp = baird()
    >>> (mdp.P[0, 0] * 6).tolist(), mdp.P[3, 1].tolist()
    ([1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    """
    gamma = _checks.gamma_value(gamma)
    P = np.zeros((7, 2, 7))
    P[:, 0, :6] = 1.0 / 6.0
    P[:, 1, 6] = 1.0
    return MDP(P, np.zeros((7, 2)), gamma, tuple(range(1, 8)), ("dashed", "solid"))
