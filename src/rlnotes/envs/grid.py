"""Grid worlds from text maps: the one builder behind every grid in the package.

A map is a block of text, one line per row, row 0 at the top::

    ...+
    .#.-
    S...

``#`` is a wall, ``.`` a free cell and ``S`` the (optional, single) start cell.
Every other character must be declared: as a terminal cell (``terminals`` maps the
character to the reward for entering it) or as a teleport cell (``teleports`` maps
it to the character of its destination and the reward of the jump). A teleport's
destination character marks a free cell and must appear exactly once.

Dynamics (:func:`build`). The actions are ``ACTIONS = ("up", "down", "right",
"left")``, Sutton & Barto's order, the same for every grid in the package;
``moves="king"`` adds the four diagonal moves (``KING_ACTIONS``, S&B Exercise
6.9) and ``moves="king+stay"`` a ninth action, ``"stay"``. From a non-terminal
cell:

1. a teleport cell sends the agent to its destination whatever the action, with the
   teleport's reward (S&B Example 3.5);
2. otherwise the agent moves in the chosen direction with probability ``1 - slip``
   and in each perpendicular direction with probability ``slip / 2`` (the slippery
   floor of Russell & Norvig's 4x3 world);
3. a move off the grid or into a wall leaves the agent in place (a diagonal move
   too: it is one move, not one per axis);
4. then the wind of the column the agent left pushes it ``wind[col]`` cells up,
   stopping at the top edge or a wall (S&B Example 6.5); with
   ``stochastic_wind`` a windy column (``wind[col] > 0``) pushes ``wind[col] - 1``,
   ``wind[col]`` or ``wind[col] + 1`` cells, each with probability 1/3, and a calm
   column does not push (S&B Exercise 6.10);
5. the reward of the move is the reward of the terminal cell entered, else
   ``off_grid_reward`` if the move was blocked, else ``step_reward``.

So a terminal's reward *replaces* the step reward on the move into it. Terminal
cells are absorbing with zero reward. The states of the MDP are the non-wall cells
``(row, col)`` in row-major order.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import InitVar, dataclass, field
from functools import cached_property
from numbers import Real
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from .. import _checks
from ..mdp import _storage
from ..mdp._storage import CSR
from ..mdp.models import MDP

__all__ = [
    "ACTIONS",
    "ACTION_SETS",
    "KING_ACTIONS",
    "MOVES",
    "GridLayout",
    "GridMDP",
    "build",
    "check_reward",
    "outcomes",
    "parse",
]

#: The actions of every grid world, in Sutton & Barto's order {up, down, right, left}.
ACTIONS = ("up", "down", "right", "left")
#: King's moves (S&B Exercise 6.9): the four, then the diagonals clockwise.
KING_ACTIONS = (*ACTIONS, "up-right", "down-right", "down-left", "up-left")
#: The action tuple of each ``moves`` option of :func:`build`.
ACTION_SETS = MappingProxyType(
    {"four": ACTIONS, "king": KING_ACTIONS, "king+stay": (*KING_ACTIONS, "stay")}
)
#: The ``(d_row, d_col)`` of each action; row 0 is the top row, so "up" is -1.
MOVES = MappingProxyType(
    {
        "up": (-1, 0),
        "down": (1, 0),
        "right": (0, 1),
        "left": (0, -1),
        "up-right": (-1, 1),
        "down-right": (1, 1),
        "down-left": (1, -1),
        "up-left": (-1, -1),
        "stay": (0, 0),
    }
)
_PERPENDICULAR = {
    "up": ("right", "left"),
    "down": ("right", "left"),
    "right": ("up", "down"),
    "left": ("up", "down"),
}

WALL, FREE, START = "#", ".", "S"

Cell = tuple[int, int]


@dataclass(frozen=True)
class GridLayout:
    """What a grid world looks like: its map and the role of each cell.

    Built by :func:`parse`; the environments draw it. ``terminals`` maps a cell to
    the reward for entering it, ``teleports`` maps a cell to ``(destination,
    reward)``, ``wind[col]`` is the upward push of column ``col``.
    """

    rows: tuple[str, ...]
    start: Cell | None
    walls: frozenset
    terminals: Mapping
    teleports: Mapping
    wind: tuple[int, ...]

    @property
    def shape(self) -> tuple[int, int]:
        """``(n_rows, n_cols)``."""
        return len(self.rows), len(self.rows[0])

    @cached_property
    def cells(self) -> tuple[Cell, ...]:
        """The non-wall cells in row-major order: the states of the MDP."""
        r, c = np.nonzero(_char_array(self.rows) != WALL)
        return tuple(zip(r.tolist(), c.tolist(), strict=True))

    def char(self, cell: Cell) -> str:
        """The map character of ``cell``."""
        r, c = cell
        return self.rows[r][c]


def _map_rows(text_map) -> tuple[str, ...]:
    if isinstance(text_map, str):
        lines = textwrap.dedent(text_map).strip("\n").split("\n")
    elif isinstance(text_map, Sequence) and all(isinstance(x, str) for x in text_map):
        lines = list(text_map)
    else:
        raise TypeError(
            "the map must be a string (one line per row) or a sequence of strings, "
            f"got {type(text_map).__name__}"
        )
    rows = tuple(line.strip() for line in lines)
    if not rows or not rows[0]:
        raise ValueError("the map is empty")
    for i, row in enumerate(rows):
        if len(row) != len(rows[0]):
            raise ValueError(
                f"the map is ragged: row {i} has {len(row)} cells but row 0 has "
                f"{len(rows[0])}"
            )
    return rows


def _char_array(rows: tuple[str, ...]) -> np.ndarray:
    """The map as an (n_rows, n_cols) array of one-character strings."""
    return np.array(rows).view("U1").reshape(len(rows), len(rows[0]))


def _reward(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}")
    return float(value)


def _symbols(name: str, mapping) -> dict:
    if mapping is None:
        return {}
    if not isinstance(mapping, Mapping):
        raise TypeError(
            f"{name} must be a mapping from map characters, got {mapping!r}"
        )
    for ch in mapping:
        if not isinstance(ch, str) or len(ch) != 1 or ch.isspace():
            raise ValueError(f"{name} keys must be single map characters, got {ch!r}")
        if ch in (WALL, FREE, START):
            raise ValueError(f"{name} cannot redefine the reserved character {ch!r}")
    return dict(mapping)


def parse(text_map, terminals=None, teleports=None, wind=None) -> GridLayout:
    """Read a map (see the module docstring) into a :class:`GridLayout`.

    Parameters
    ----------
    text_map : str or sequence of str
        One line (string) per row; leading indentation of a block string is removed.
    terminals : mapping char -> float, optional
        Terminal characters and the reward for entering them.
    teleports : mapping char -> (char, float), optional
        Teleport characters, their destination character and the jump's reward.
    wind : sequence of int, optional
        Upward push of each column (default no wind).
    """
    rows = _map_rows(text_map)
    n_rows, n_cols = len(rows), len(rows[0])
    terminals = {
        k: _reward(f"terminals[{k!r}]", v)
        for k, v in _symbols("terminals", terminals).items()
    }
    teleports = _symbols("teleports", teleports)
    both = set(terminals) & set(teleports)
    if both:
        raise ValueError(f"characters {sorted(both)} are both terminals and teleports")
    chars = _char_array(rows)
    symbols, counts = np.unique(chars, return_counts=True)
    count = dict(zip(symbols.tolist(), counts.tolist(), strict=True))

    def where(ch: str) -> list[Cell]:
        """The cells of character ``ch``, row-major."""
        r, c = np.nonzero(chars == ch)
        return list(zip(r.tolist(), c.tolist(), strict=True))

    jumps = {}
    for ch, value in teleports.items():
        if not (isinstance(value, tuple | list) and len(value) == 2):
            raise TypeError(
                f"teleports[{ch!r}] must be a pair (destination character, reward), "
                f"got {value!r}"
            )
        dest, reward = value
        if not isinstance(dest, str) or count.get(dest, 0) != 1:
            raise ValueError(
                f"the destination {dest!r} of teleport {ch!r} must be a character that "
                "appears exactly once in the map"
            )
        if dest == WALL:
            raise ValueError(f"teleport {ch!r} cannot lead into a wall")
        jumps[ch] = (where(dest)[0], _reward(f"teleports[{ch!r}] reward", reward))
    destinations = {value[0] for value in teleports.values()}

    known = {WALL, FREE, START} | set(terminals) | set(teleports) | destinations
    unknown = sorted(set(count) - known)
    if unknown:
        raise ValueError(
            f"unknown map characters {unknown}; use '#' wall, '.' free, 'S' start, or "
            "declare them in terminals or teleports"
        )
    for ch in [*terminals, *teleports]:
        if ch not in count:
            raise ValueError(f"{ch!r} is declared but does not appear in the map")
    starts = where(START)
    if len(starts) > 1:
        raise ValueError(f"the map has {len(starts)} start cells 'S'; at most one")
    if count.get(WALL, 0) == n_rows * n_cols:
        raise ValueError("the map has only walls")

    if wind is None:
        wind = (0,) * n_cols
    else:
        if isinstance(wind, str) or not isinstance(wind, Sequence | np.ndarray):
            raise TypeError(f"wind must be a sequence of integers, got {wind!r}")
        wind = tuple(_checks.nonnegative_int("wind strength", w) for w in wind)
        if len(wind) != n_cols:
            raise ValueError(
                f"wind has {len(wind)} entries but the map has {n_cols} columns"
            )

    cell_terminals = {
        cell: reward for ch, reward in terminals.items() for cell in where(ch)
    }
    cell_teleports = {cell: jumps[ch] for ch in jumps for cell in where(ch)}
    return GridLayout(
        rows=rows,
        start=starts[0] if starts else None,
        walls=frozenset(where(WALL)),
        terminals=MappingProxyType(cell_terminals),
        teleports=MappingProxyType(cell_teleports),
        wind=wind,
    )


def _slide(layout: GridLayout, cell: Cell, d_row: int, d_col: int) -> tuple[Cell, bool]:
    """One cell in direction ``(d_row, d_col)``, or stay if blocked (``True``)."""
    n_rows, n_cols = layout.shape
    r, c = cell[0] + d_row, cell[1] + d_col
    if not (0 <= r < n_rows and 0 <= c < n_cols) or (r, c) in layout.walls:
        return cell, True
    return (r, c), False


def outcomes(
    layout: GridLayout,
    cell: Cell,
    action: str,
    *,
    step_reward: float = 0.0,
    off_grid_reward: float | None = None,
    slip: float = 0.0,
    stochastic_wind: bool = False,
) -> list[tuple[float, Cell, float]]:
    """The possible results ``(probability, next cell, reward)`` of one action.

    The single loop of grid dynamics (rules 1-5 of the module docstring); a
    terminal cell is not special-cased here, :func:`build` makes it absorbing.
    Outcomes are listed per direction, then per push of the wind; two outcomes
    may share a next cell.
    """
    if off_grid_reward is None:
        off_grid_reward = step_reward
    if cell in layout.teleports:
        destination, reward = layout.teleports[cell]
        return [(1.0, destination, reward)]
    directions = [(action, 1.0 - slip)]
    if slip != 0:
        side = _PERPENDICULAR[action]
        directions += [(side[0], slip / 2), (side[1], slip / 2)]
    wind = layout.wind[cell[1]]
    pushes = [(wind, 1.0)]
    if stochastic_wind and wind > 0:
        pushes = [(wind + k, 1.0 / 3.0) for k in (-1, 0, 1)]
    result = []
    for direction, p in directions:
        if p == 0:
            continue
        moved, blocked = _slide(layout, cell, *MOVES[direction])
        for push, q in pushes:
            nxt = moved
            for _ in range(push):
                nxt, _ = _slide(layout, nxt, -1, 0)
            if nxt in layout.terminals:
                reward = layout.terminals[nxt]
            elif blocked:
                reward = off_grid_reward
            else:
                reward = step_reward
            result.append((p * q, nxt, reward))
    return result


@dataclass(frozen=True, eq=False, repr=False)
class GridMDP(MDP):
    """An :class:`~rlnotes.mdp.models.MDP` built from a grid map, with its picture.

    ``layout`` is the :class:`GridLayout` the environments render; ``reward`` is
    ``r(s, a, s') = E[R_{t+1} | s, a, s']`` (S&B eq. 3.6), shape (S, A, S), the
    reward a sampled transition pays. Its expectation is ``R``:
    ``sum_s' P[s, a, s'] r(s, a, s') = R[s, a]``. Like ``P``, ``reward`` is a dense
    view of a sparse table (``reward_sa``, the same pattern as ``P_sa``).
    """

    layout: GridLayout = None
    reward: InitVar[np.ndarray] = None
    reward_data: np.ndarray = field(init=False)
    _reward_dense: np.ndarray = field(init=False)

    def __post_init__(self, P, reward):
        super().__post_init__(P)
        if not isinstance(self.layout, GridLayout):
            raise TypeError(
                f"layout must be a GridLayout, got {type(self.layout).__name__}"
            )
        if self.states != self.layout.cells:
            raise ValueError(
                "the states of a GridMDP must be the layout's cells in order"
            )
        data, dense = check_reward_data(self, reward)
        object.__setattr__(self, "reward_data", data)
        object.__setattr__(self, "_reward_dense", dense)


def _reward_table(self) -> np.ndarray:
    """The dense (S, A, S) reward table ``r(s, a, s')`` (read-only; the one given,
    or built once from ``reward_data``)."""
    if self._reward_dense is not None:
        return self._reward_dense
    cache = self.storage.cache
    if "reward" not in cache:
        cache["reward"] = _reward_view(self, self.reward_data)
    return cache["reward"]


def _reward_sparse(self):
    """``r(s, a, s')`` as a scipy.sparse (S*A, S) table, the pattern of ``P_sa``."""
    cache = self.storage.cache
    if "reward_sa" not in cache:
        csr = self.storage.csr
        cache["reward_sa"] = csr._replace(data=self.reward_data).scipy()
    return cache["reward_sa"]


# After the dataclass is made: ``reward`` is the constructor's argument there.
GridMDP.reward = property(_reward_table)
GridMDP.reward_sa = property(_reward_sparse)


def _reward_view(mdp: MDP, data: np.ndarray) -> np.ndarray:
    """The dense (S, A, S) table of reward data aligned with ``mdp``'s CSR entries."""
    S, A = mdp.n_states, mdp.n_actions
    if S * A * S > _storage.DENSE_LIMIT:
        raise ValueError(
            f"reward would be a dense array of shape {(S, A, S)}; use "
            "reward_sa, the scipy.sparse table with the pattern of P_sa"
        )
    csr = mdp.storage.csr
    r = csr._replace(data=data).dense().reshape(S, A, S)
    r.flags.writeable = False
    return r


def check_reward_data(mdp: MDP, reward):
    """``r(s, a, s')`` at the stored entries of ``mdp.P_sa``, checked to average to
    ``R``; and the dense table when one was given (else None).

    ``reward`` is None (``r = R[s, a]``), a dense (S, A, S) array, a scipy.sparse
    (S*A, S) matrix, or the internal aligned form :func:`build` makes.
    """
    S, A = mdp.n_states, mdp.n_actions
    csr = mdp.storage.csr
    rows = csr.rows()
    dense = None
    if reward is None:
        return np.asarray(mdp.R).ravel()[rows], None
    if isinstance(reward, _Aligned):
        data = reward.data
    elif _checks.is_sparse(reward):
        r = CSR.from_scipy("reward", reward, (S * A, S)).scipy()
        data = np.asarray(r[rows, csr.indices], dtype=float).ravel()
    else:
        dense = _checks.real_array("reward", reward, (S, A, S))
        data = dense.reshape(S * A, S)[rows, csr.indices]
    expected = csr.row_sums(csr.data * data).reshape(S, A)
    bad = mdp.allowed & (
        np.abs(expected - mdp.R) > 1e-9 * max(1.0, np.abs(mdp.R).max())
    )
    if bad.any():
        s, a = np.argwhere(bad)[0]
        raise ValueError(
            f"reward does not average to R at (s={mdp.states[s]!r}, "
            f"a={mdp.actions[a]!r}): sum_s' P r = {expected[s, a]:.12g} but "
            f"R = {mdp.R[s, a]:.12g}"
        )
    data = np.array(data, dtype=float)
    data.flags.writeable = False
    return data, dense


class _Aligned(NamedTuple):
    """Reward data already aligned with the entries of ``P_sa`` (internal)."""

    data: np.ndarray


def check_reward(mdp: MDP, reward) -> np.ndarray:
    """``reward`` as a read-only (S, A, S) table ``r(s, a, s')`` that fits ``mdp``.

    Checks the shape and that its expectation under ``P`` is ``R`` wherever an
    action is allowed. ``None`` gives the table ``r(s, a, s') = R[s, a]``, exact for
    every MDP whose reward depends on ``(s, a)`` only. A dense view, for small
    models; the sampling code uses the sparse data directly.
    """
    S = mdp.n_states
    if reward is None:
        r = np.repeat(np.asarray(mdp.R)[:, :, None], S, axis=2)
        r.flags.writeable = False
        return r
    data, dense = check_reward_data(mdp, reward)
    return dense if dense is not None else _reward_view(mdp, data)


def build(
    text_map,
    *,
    step_reward: float = 0.0,
    terminals: Mapping | None = None,
    teleports: Mapping | None = None,
    off_grid_reward: float | None = None,
    slip: float = 0.0,
    wind: Sequence[int] | None = None,
    stochastic_wind: bool = False,
    moves: str = "four",
    gamma: float = 1.0,
) -> GridMDP:
    """The MDP of a grid world (see the module docstring for the rules).

    Parameters
    ----------
    text_map : str or sequence of str
        The map; see :func:`parse` for it and ``terminals``, ``teleports``, ``wind``.
    step_reward : float
        Reward of an ordinary move.
    off_grid_reward : float, optional
        Reward of a move blocked by the edge or a wall (default ``step_reward``).
    slip : float in [0, 1]
        Probability of moving perpendicular to the chosen direction (half each side);
        only with the four moves.
    stochastic_wind : bool
        A windy column's push varies by one cell either way (rule 4).
    moves : "four", "king" or "king+stay"
        The actions: :data:`ACTION_SETS`.
    gamma : float in [0, 1]

    Examples
    --------
    >>> mdp = build("S.+", terminals={"+": 1.0}, moves="king+stay")
    >>> mdp.actions[4:]
    ('up-right', 'down-right', 'down-left', 'up-left', 'stay')
    >>> float(mdp.P[0, mdp.actions.index("up-right"), 0])  # off the grid: stays
    1.0
    """
    layout = parse(text_map, terminals=terminals, teleports=teleports, wind=wind)
    step_reward = _reward("step_reward", step_reward)
    if off_grid_reward is not None:
        off_grid_reward = _reward("off_grid_reward", off_grid_reward)
    slip = _reward("slip", slip)
    if not 0.0 <= slip <= 1.0:
        raise ValueError(f"slip must be in [0, 1], got {slip}")
    if not isinstance(stochastic_wind, bool):
        raise TypeError(
            f"stochastic_wind must be True or False, got {stochastic_wind!r}"
        )
    if not isinstance(moves, str) or moves not in ACTION_SETS:
        raise ValueError(f"moves must be one of {list(ACTION_SETS)}, got {moves!r}")
    if slip != 0 and moves != "four":
        raise ValueError(
            f"slip is defined for the four moves only, not moves={moves!r}"
        )
    cells = layout.cells
    P, R, reward, terminal = _dynamics(
        layout, step_reward, off_grid_reward, slip, stochastic_wind, ACTION_SETS[moves]
    )
    return GridMDP(
        P,
        R,
        gamma,
        states=cells,
        actions=ACTION_SETS[moves],
        terminal=terminal,
        layout=layout,
        reward=_Aligned(reward),
    )


def _dynamics(
    layout: GridLayout,
    step_reward,
    off_grid_reward,
    slip,
    stochastic_wind=False,
    actions=ACTIONS,
):
    """Rules 1-5 of the module docstring for every cell and action at once.

    The vectorised twin of :func:`outcomes`, with the same arithmetic in the same
    order (``P[s, a, s'] += p`` and ``R[s, a] += p r`` per outcome), so the numbers
    are those of the loop; returns the CSR arrays of ``P``, ``R``, the reward data
    aligned with ``P``'s entries and the terminal mask. Each ``(s, a)`` has up to
    three directions times three pushes of the wind ("slots", in the loop's
    order); they are sorted by next state and equal next states merged, all as
    whole-column numpy operations.
    """
    if off_grid_reward is None:
        off_grid_reward = step_reward
    n_rows, n_cols = layout.shape
    wall = _char_array(layout.rows) == WALL
    rr, cc = np.nonzero(~wall)
    S, A = len(rr), len(actions)
    index = np.full((n_rows, n_cols), -1, dtype=np.int64)
    index[rr, cc] = np.arange(S)
    exit_reward = np.full((n_rows, n_cols), np.nan)
    for (r, c), value in layout.terminals.items():
        exit_reward[r, c] = value
    terminal = ~np.isnan(exit_reward[rr, cc])
    wind = np.asarray(layout.wind, dtype=np.int64)[cc]
    # the pushes of the wind, as in outcomes(): one, or three in a windy column
    calm = wind == 0
    offsets = (-1, 0, 1) if stochastic_wind else (0,)

    def slide(r, c, d_row, d_col):
        r1, c1 = r + d_row, c + d_col
        inside = (r1 >= 0) & (r1 < n_rows) & (c1 >= 0) & (c1 < n_cols)
        blocked = ~inside
        blocked[inside] = wall[r1[inside], c1[inside]]
        return np.where(blocked, r, r1), np.where(blocked, c, c1), blocked

    # Slot k of every (s, a): next state, p and p * r, as (k, S, A) arrays.
    weights = [p for p in (1.0 - slip, slip / 2, slip / 2) if p != 0]
    w = len(weights) * len(offsets)
    nxt = np.empty((w, S, A), dtype=np.int64)
    prob = np.zeros((w, S, A))
    paid = np.zeros((w, S, A))
    used = np.ones((w, S, A), dtype=bool)
    R = np.zeros((S, A))
    for a, action in enumerate(actions):
        directions = [action]
        if slip != 0:
            side = _PERPENDICULAR[action]
            directions = [
                d
                for d, p in (
                    (action, 1.0 - slip),
                    (side[0], slip / 2),
                    (side[1], slip / 2),
                )
                if p != 0
            ]
        for i, (direction, p) in enumerate(zip(directions, weights, strict=True)):
            moved_r, moved_c, blocked = slide(rr, cc, *MOVES[direction])
            for j, offset in enumerate(offsets):
                k = i * len(offsets) + j
                if stochastic_wind:
                    push = np.where(calm, 0, wind + offset)
                    q = np.where(calm, 1.0 if offset == -1 else 0.0, 1.0 / 3.0)
                    used[k, :, a] = ~calm | (offset == -1)
                else:
                    push, q = wind, 1.0
                r1, c1 = moved_r, moved_c
                for level in range(1, int(push.max(initial=0)) + 1):
                    r2, c2, _ = slide(r1, c1, -1, 0)
                    gust = push >= level
                    r1, c1 = np.where(gust, r2, r1), np.where(gust, c2, c1)
                exit_r = exit_reward[r1, c1]
                reward = np.where(
                    ~np.isnan(exit_r),
                    exit_r,
                    np.where(blocked, off_grid_reward, step_reward),
                )
                nxt[k, :, a] = index[r1, c1]
                prob[k, :, a] = 0.0 + p * q
                paid[k, :, a] = 0.0 + p * q * reward
                R[:, a] += p * q * reward
    # Teleports send every action to the destination; terminals are absorbing.
    for (r, c), (destination, reward) in layout.teleports.items():
        s = index[r, c]
        used[1:, s] = False
        nxt[0, s], prob[0, s], paid[0, s] = index[destination], 1.0, 1.0 * reward
        R[s] = 0.0 + 1.0 * reward
    used[1:, terminal] = False
    nxt[0, terminal] = np.flatnonzero(terminal)[:, None]
    prob[0, terminal], paid[0, terminal] = 1.0, 0.0
    R[terminal] = 0.0
    # Sort each row's slots by next state (unused last): a stable bubble network
    # of compare-swaps; then add each slot into the first of its equal run, in
    # slot order, as the loop's ``+=`` does.
    key = [np.where(u, t, S).ravel() for u, t in zip(used, nxt, strict=True)]
    prob = [x.ravel() for x in prob]
    paid = [x.ravel() for x in paid]
    for i, j in [(i, i + 1) for n in range(w - 1, 0, -1) for i in range(n)]:
        swap = key[i] > key[j]
        for x in (key, prob, paid):
            x[i], x[j] = np.where(swap, x[j], x[i]), np.where(swap, x[i], x[j])
    head = np.zeros(S * A, dtype=np.int64)
    live = [key[0] < S]
    for k in range(1, w):
        same = key[k] == key[k - 1]
        for h in range(k):
            into = same & (head == h)
            for x in (prob, paid):
                x[h] = np.where(into, x[h] + x[k], x[h])
        head = np.where(same, head, k)
        live.append(~same & (key[k] < S))
    live = np.stack(live, axis=1)
    indptr = np.zeros(S * A + 1, dtype=np.int64)
    np.cumsum(live.sum(axis=1), out=indptr[1:])
    data = np.stack(prob, axis=1)[live]
    P = CSR.build(indptr, np.stack(key, axis=1)[live], data, (S * A, S))
    reward = np.stack(paid, axis=1)[live] / data
    return P, R, reward, terminal
