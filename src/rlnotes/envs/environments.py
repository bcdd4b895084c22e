"""Gymnasium environments that sample from the package's MDPs.

The dynamics of every environment here *are* an :class:`~rlnotes.mdp.models.MDP`:
``step`` draws ``s' ~ P[s, a, .]`` with ``self.np_random`` and pays
``r(s, a, s')``, so dynamic programming solves exactly the model an agent learns
from. :class:`MDPEnv` wraps any MDP; :class:`GridWorldEnv` adds pictures and
``(row, col)`` observations for grids built by :mod:`rlnotes.envs.grid`. Importing
:mod:`rlnotes` registers the environments below with gymnasium by string entry
point (or let gymnasium import it: ``gymnasium.make("rlnotes:rlnotes/Maze-5x5-v0")``).

Common behaviour
----------------
- **Rewards.** An MDP stores the expected reward ``R[s, a]``; a sampled
  transition needs the reward of that transition. ``MDPEnv`` pays
  ``r(s, a, s') = E[R_{t+1} | s, a, s']`` (Sutton & Barto eq. 3.6) from the
  ``reward`` table: a grid MDP carries its own (``GridMDP.reward``), any other MDP
  uses ``r(s, a, s') = R[s, a]``, exact when the reward depends on ``(s, a)`` only
  (the student MDP, the random walk). A table passed in is checked to average to
  ``R``.
- **Episode end.** ``terminated`` is true on entering a terminal state.
  ``MDPEnv`` itself never truncates; every registered id below has a step limit
  (gymnasium's ``TimeLimit``, ``max_episode_steps`` in :data:`ENV_IDS`, well above
  the episodes the book runs), so that no episode runs for ever. Pass
  ``max_episode_steps=`` to ``gymnasium.make`` to change it. Calling ``step``
  after the episode ended, or before ``reset``, raises ``RuntimeError``: call
  ``reset`` (the MDP's terminal states are absorbing, but continuing an ended
  episode is almost always a bug).
- **Actions** are the indices of ``mdp.actions`` (for grids ``0 up, 1 down,
  2 right, 3 left``). A non-integer action raises ``TypeError``, one out of range
  or not allowed in the current state ``ValueError``.
- **Information.** ``reset`` and ``step`` return ``{"prob": p}``, the probability
  of the state drawn (as in gymnasium's toy-text environments).

Registered environments
-----------------------

``rlnotes/Maze-5x5-v0``: the lecture's maze
(:func:`rlnotes.envs.examples.lecture_maze`).
    *Description*: a 5x5 maze, the agent starts top left and must reach the target
    bottom right, going round the walls (the array the lecture prints).
    *Actions*: ``Discrete(4)``: 0 up, 1 down, 2 right, 3 left; deterministic,
    moves into a wall or off the grid stay.
    *Observations*: ``Tuple((Discrete(5), Discrete(5)))``, the agent's
    ``(row, col)``; ``observation="index"`` gives ``Discrete(17)``, the MDP state
    index.
    *Rewards*: -0.1 per step, +1 on entering the target.
    *Start*: ``(0, 0)``. *Episode end*: the target is entered (termination) or
    200 steps (truncation, the lecture's ``MAX_STEPS``).
    *Rendering*: ``"ansi"`` prints gym-maze's state array as the lecture does
    (0 free, 1 wall, 2 player, 3 target); ``"rgb_array"`` draws the grid.

``rlnotes/Assignment-v0``: the assignment's example environment
(:func:`rlnotes.envs.examples.assignment_grid`).
    *Description*: a 10x10 grid with two goals and three obstacles, in the
    lecture's ``(x, y)`` converted to ``(row, col) = (y, x)``.
    *Actions*: ``Discrete(4)`` as above. *Observations*: ``(row, col)`` in
    ``Tuple((Discrete(10), Discrete(10)))`` (or ``observation="index"``).
    *Rewards*: +1 on a goal, -1 on an obstacle, 0 otherwise.
    *Start*: ``(0, 0)``. *Episode end*: a goal or an obstacle is entered, or 200
    steps (truncation).

``rlnotes/WindyGridworld-v0``: Sutton & Barto's Example 6.5
(:func:`rlnotes.envs.examples.windy_gridworld`).
    *Description*: 7x10 grid; the wind of the column the agent leaves pushes it up
    ``(0, 0, 0, 1, 1, 1, 2, 2, 1, 0)`` cells.
    *Actions*: ``Discrete(4)`` as above. *Observations*: ``(row, col)`` in
    ``Tuple((Discrete(7), Discrete(10)))`` (or ``observation="index"``).
    *Rewards*: -1 per step. *Start*: ``(3, 0)``. *Episode end*: the goal
    ``(3, 7)`` is entered, or 10 000 steps (truncation; the first episodes of an
    epsilon-greedy learner from ``Q = 0`` take a few hundred to a few thousand).

``rlnotes/RandomWalk-v0``: Sutton & Barto's Example 6.2
(:func:`rlnotes.envs.examples.random_walk`).
    *Description*: the chain ``L A B C D E R`` with terminal ends.
    *Actions*: ``Discrete(2)``: 0 left, 1 right (deterministic).
    *Observations*: ``Discrete(7)``, the state index: 0 is ``L``, 1..5 are A..E,
    6 is ``R``. *Rewards*: +1 on entering ``R``, else 0. *Start*: ``C`` (index 3).
    *Episode end*: either end is entered, or 1 000 steps (truncation; a random
    episode takes 9 steps on average, and one of more than 1 000 steps has
    probability below 1e-60).

``rlnotes/GridWorld4x3-v0``: Russell & Norvig's 4x3 world
(:func:`rlnotes.envs.examples.russell_norvig_4x3`).
    *Description*: 3x4 grid, wall at ``(1, 1)``, exits +1 at ``(0, 3)`` and -1 at
    ``(1, 3)``; the agent moves as intended with probability 0.8, at right angles
    with 0.1 each.
    *Actions*: ``Discrete(4)`` as above. *Observations*: ``(row, col)`` in
    ``Tuple((Discrete(3), Discrete(4)))`` (or ``observation="index"``).
    *Rewards*: ``reward`` (default -0.04) per move, plus +1 or -1 on the move into
    an exit. *Start*: ``(2, 0)``. *Episode end*: an exit is entered, or 1 000
    steps (truncation; slipping ends even a policy that pushes into a wall).
    *Arguments*: ``reward=-0.04``.

Arguments common to the grid ids: ``render_mode`` (``None``, ``"ansi"``,
``"rgb_array"``), ``observation`` (``"cell"`` or ``"index"``).

Version history: v0, first version (the step limits of WindyGridworld, RandomWalk
and GridWorld4x3 were added later; they do not change any episode that ends before
them).
"""

from __future__ import annotations

import functools
from collections.abc import Hashable
from numbers import Integral

import gymnasium
import numpy as np
from gymnasium import spaces

from .._registration import ENV_IDS, register_envs
from .._sampling import cumulative, cumulative_segments, draw
from ..mdp.models import MDP
from . import examples
from .grid import GridLayout, GridMDP, check_reward, check_reward_data

__all__ = [
    "ENV_IDS",
    "AssignmentEnv",
    "GridWorld4x3Env",
    "GridWorldEnv",
    "MDPEnv",
    "MazeEnv",
    "RandomWalkEnv",
    "WindyGridworldEnv",
    "register_envs",
]


class MDPEnv(gymnasium.Env):
    """A gymnasium environment that samples episodes from an MDP.

    Parameters
    ----------
    mdp : MDP
        The model; observations and actions are its state and action indices.
    start : state label or array (S,), optional
        Start state, or a distribution over states (default: uniform over the
        non-terminal states). It may not put probability on terminal states.
    reward : array (S, A, S), optional
        ``r(s, a, s')`` paid on a sampled transition; must average to ``mdp.R``.
        Default: ``mdp.reward`` for a :class:`~rlnotes.envs.grid.GridMDP`, otherwise
        ``R[s, a]`` whatever ``s'``.
    render_mode : None or "ansi"
        ``"ansi"`` renders the current state's label.
    """

    metadata = {"render_modes": ["ansi"], "render_fps": 4}

    def __init__(self, mdp: MDP, start=None, reward=None, render_mode=None):
        if not isinstance(mdp, MDP):
            raise TypeError(f"expected an MDP, got {type(mdp).__name__}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be None or one of {self.metadata['render_modes']}, "
                f"got {render_mode!r}"
            )
        self.mdp = mdp
        self.render_mode = render_mode
        if reward is None and isinstance(mdp, GridMDP):
            self._reward_data = mdp.reward_data
        else:
            self._reward_data, _ = check_reward_data(mdp, reward)
        self._reward = reward
        if start is None:
            mu = (~mdp.terminal).astype(float)
            if mu.sum() == 0:
                raise ValueError("every state of the MDP is terminal; nowhere to start")
            mu /= mu.sum()
        else:
            mu = mdp.start_distribution(start)
            if np.any(mu[mdp.terminal] > 0):
                bad = [mdp.states[s] for s in np.flatnonzero(mdp.terminal & (mu > 0))]
                raise ValueError(
                    f"the start distribution puts probability on terminal {bad}"
                )
        self.start = mu
        self.start.flags.writeable = False
        # Cumulative distributions, normalised so the last entry is exactly 1.
        self._start_cdf = cumulative(mu)
        # Per-step lookups as Python lists (bisect, list indexing): no numpy call
        # per step for what a table lookup answers.
        self._start_rows = self._start_cdf.tolist()
        self._terminal = mdp.terminal.tolist()
        self._allowed = mdp.allowed.tolist()
        self._n_actions = mdp.n_actions
        self._start_prob = self.start.tolist()
        # Sampling tables, from the CSR rows of P_sa: the cumulative distribution
        # of each row (s, a) over its stored entries, as Python lists for bisect.
        csr = mdp.storage.csr
        self._indptr = csr.indptr.tolist()
        self._next = csr.indices.tolist()
        self._prob = csr.data.tolist()
        self._cdf = cumulative_segments(csr.indptr, csr.data).tolist()
        self._payoff = np.asarray(self._reward_data).tolist()
        self.observation_space = spaces.Discrete(mdp.n_states)
        self.action_space = spaces.Discrete(mdp.n_actions)
        self.s: int | None = None
        self.lastaction: int | None = None
        self._done = False

    # -- the state as an observation; GridWorldEnv overrides these two ----------
    def _observation(self, s: int):
        return int(s)

    def _draw(self, u: float, cdf: list) -> int:
        return draw(cdf, u)  # searchsorted(cdf, u, side="right")

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode: draw ``S_0`` from the start distribution."""
        super().reset(seed=seed)
        self.s = self._draw(self.np_random.random(), self._start_rows)
        self.lastaction = None
        self._done = False
        return self._observation(self.s), {"prob": self._start_prob[self.s]}

    def _action(self, action) -> int:
        if type(action) is int and 0 <= action < self._n_actions:  # the usual case
            if self._allowed[self.s][action]:
                return action
        elif isinstance(action, bool | np.bool_) or not isinstance(action, Integral):
            raise TypeError(
                f"the action must be an integer index into {self.mdp.actions}, "
                f"got {action!r}"
            )
        a = int(action)
        if not 0 <= a < self.mdp.n_actions:
            raise ValueError(
                f"action {a} is out of range; the actions are "
                f"0..{self.mdp.n_actions - 1} {self.mdp.actions}"
            )
        if not self.mdp.allowed[self.s, a]:
            raise ValueError(
                f"action {a} ({self.mdp.actions[a]!r}) is not allowed in state "
                f"{self.mdp.states[self.s]!r}"
            )
        return a

    def step(self, action):
        """One transition: ``(obs, reward, terminated, truncated, info)``."""
        if self.s is None:
            raise RuntimeError("call reset() before step()")
        if self._done:
            raise RuntimeError("the episode has ended; call reset() before step()")
        a = self._action(action)
        row = self.s * self.mdp.n_actions + a
        lo, hi = self._indptr[row], self._indptr[row + 1]
        k = draw(self._cdf, self.np_random.random(), lo, hi - 1)
        s1 = self._next[k]
        self.s, self.lastaction = s1, a
        self._done = self._terminal[s1]
        info = {"prob": self._prob[k]}
        return self._observation(s1), self._payoff[k], self._done, False, info

    @property
    def reward(self) -> np.ndarray:
        """The (S, A, S) table ``r(s, a, s')`` the environment pays (dense view)."""
        if self._reward is None and isinstance(self.mdp, GridMDP):
            return self.mdp.reward
        return check_reward(self.mdp, self._reward)

    @property
    def state(self) -> Hashable:
        """The label of the current state (``None`` before ``reset``)."""
        return None if self.s is None else self.mdp.states[self.s]

    def render(self):
        """The current state as text (``"ansi"``); ``None`` without a render mode."""
        if self.render_mode is None:
            gymnasium.logger.warn(
                "render() called without a render_mode; pass render_mode='ansi'"
            )
            return None
        text = f"state {self.state!r}"
        if self.lastaction is not None:
            text += f" (after {self.mdp.actions[self.lastaction]!r})"
        return text + "\n"


# --- grid worlds ------------------------------------------------------------------

_COLOURS = {
    "free": (255, 255, 255),
    "wall": (64, 64, 64),
    "start": (200, 220, 255),
    "positive": (120, 200, 120),
    "negative": (230, 110, 110),
    "zero": (180, 180, 180),
    "teleport": (250, 220, 110),
    "line": (160, 160, 160),
    "agent": (40, 80, 200),
}
CELL_PIXELS = 32


class GridWorldEnv(MDPEnv):
    """An :class:`MDPEnv` of a grid world built by :mod:`rlnotes.envs.grid`.

    Parameters
    ----------
    mdp : GridMDP
    start : cell or distribution, optional
        Default: the map's ``S`` cell, else uniform over the non-terminal cells.
    observation : "cell" or "index"
        ``"cell"``: the agent's ``(row, col)``, a tuple of ints in
        ``Tuple((Discrete(rows), Discrete(cols)))``; ``"index"``: the state index.
    render_mode : None, "ansi" or "rgb_array"
        ``"ansi"``: the map with the agent as ``@``; ``"rgb_array"``: an image,
        ``CELL_PIXELS`` pixels per cell, drawn with numpy.
    """

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}

    def __init__(
        self, mdp: GridMDP, start=None, observation: str = "cell", render_mode=None
    ):
        if not isinstance(mdp, GridMDP):
            raise TypeError(
                f"GridWorldEnv needs a GridMDP (from rlnotes.envs.grid.build), got "
                f"{type(mdp).__name__}"
            )
        if observation not in ("cell", "index"):
            raise ValueError(
                f"observation must be 'cell' or 'index', got {observation!r}"
            )
        if start is None and mdp.layout.start is not None:
            start = mdp.layout.start
        super().__init__(mdp, start=start, render_mode=render_mode)
        self.layout: GridLayout = mdp.layout
        self.observation = observation
        if observation == "cell":
            n_rows, n_cols = self.layout.shape
            self.observation_space = spaces.Tuple(
                (spaces.Discrete(n_rows), spaces.Discrete(n_cols))
            )

    def _observation(self, s: int):
        if self.observation == "index":
            return int(s)
        return self._cells[s]

    @functools.cached_property
    def _cells(self) -> list[tuple[int, int]]:
        """The observation of each state: its ``(row, col)`` as Python ints."""
        return [(int(r), int(c)) for r, c in self.mdp.states]

    def render(self):
        """``"ansi"``: the map as text; ``"rgb_array"``: an (H, W, 3) uint8 image."""
        if self.render_mode == "rgb_array":
            return self._render_rgb()
        if self.render_mode == "ansi":
            return self._render_text()
        return super().render()

    def _render_text(self) -> str:
        rows = [list(row) for row in self.layout.rows]
        if self.layout.start is not None:
            r, c = self.layout.start
            rows[r][c] = "."
        if self.s is not None:
            r, c = self.mdp.states[self.s]
            rows[r][c] = "@"
        text = "\n".join("".join(row) for row in rows) + "\n"
        if self.lastaction is not None:
            text = f"({self.mdp.actions[self.lastaction]})\n" + text
        return text

    def _render_rgb(self) -> np.ndarray:
        n_rows, n_cols = self.layout.shape
        k = CELL_PIXELS
        image = np.empty((n_rows * k, n_cols * k, 3), dtype=np.uint8)
        for r in range(n_rows):
            for c in range(n_cols):
                image[r * k : (r + 1) * k, c * k : (c + 1) * k] = self._colour((r, c))
        image[::k, :] = _COLOURS["line"]
        image[:, ::k] = _COLOURS["line"]
        image[-1, :] = _COLOURS["line"]
        image[:, -1] = _COLOURS["line"]
        if self.s is not None:
            r, c = self.mdp.states[self.s]
            y, x = np.mgrid[0:k, 0:k]
            disc = (y - k / 2 + 0.5) ** 2 + (x - k / 2 + 0.5) ** 2 <= (k / 3) ** 2
            image[r * k : (r + 1) * k, c * k : (c + 1) * k][disc] = _COLOURS["agent"]
        return image

    def _colour(self, cell) -> tuple[int, int, int]:
        layout = self.layout
        if cell in layout.walls:
            return _COLOURS["wall"]
        if cell in layout.terminals:
            reward = layout.terminals[cell]
            return _COLOURS[
                "positive" if reward > 0 else "negative" if reward < 0 else "zero"
            ]
        if cell in layout.teleports:
            return _COLOURS["teleport"]
        if cell == layout.start:
            return _COLOURS["start"]
        return _COLOURS["free"]


class MazeEnv(GridWorldEnv):
    """The lecture's 5x5 maze (``rlnotes/Maze-5x5-v0``); see the module docstring.

    ``"ansi"`` renders gym-maze's state array, as the lecture prints it.
    """

    def __init__(self, observation: str = "cell", render_mode=None):
        super().__init__(
            examples.lecture_maze(), observation=observation, render_mode=render_mode
        )

    def state_array(self) -> np.ndarray:
        """gym-maze's state array: 0 free, 1 wall, 2 player, 3 target."""
        array = np.zeros(self.layout.shape, dtype=int)
        for cell in self.layout.walls:
            array[cell] = 1
        for cell in self.layout.terminals:
            array[cell] = 3
        if self.s is not None:
            array[self.mdp.states[self.s]] = 2
        return array

    def _render_text(self) -> str:
        return str(self.state_array()) + "\n"


class AssignmentEnv(GridWorldEnv):
    """The assignment's 10x10 example (``rlnotes/Assignment-v0``)."""

    def __init__(self, observation: str = "cell", render_mode=None):
        super().__init__(
            examples.assignment_grid(), observation=observation, render_mode=render_mode
        )


class WindyGridworldEnv(GridWorldEnv):
    """Sutton & Barto's windy gridworld (``rlnotes/WindyGridworld-v0``)."""

    def __init__(self, observation: str = "cell", render_mode=None):
        super().__init__(
            examples.windy_gridworld(), observation=observation, render_mode=render_mode
        )


class GridWorld4x3Env(GridWorldEnv):
    """Russell & Norvig's 4x3 world (``rlnotes/GridWorld4x3-v0``)."""

    def __init__(
        self, reward: float = -0.04, observation: str = "cell", render_mode=None
    ):
        super().__init__(
            examples.russell_norvig_4x3(reward=reward),
            observation=observation,
            render_mode=render_mode,
        )


class RandomWalkEnv(MDPEnv):
    """Sutton & Barto's five-state random walk (``rlnotes/RandomWalk-v0``)."""

    def __init__(self, render_mode=None):
        super().__init__(examples.random_walk(), start="C", render_mode=render_mode)


# The registered ids and their registration live in ._registration, so that
# ``import rlnotes`` registers them without importing this module.
register_envs()
