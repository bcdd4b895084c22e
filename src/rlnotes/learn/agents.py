"""Tabular agents with the lecture's API: ``learn(s, a, r, s1, t)`` and ``predict(s)``.

Every agent is a :class:`TabularAgent`: it holds the action values ``Q`` (a mapping
from state to an array of ``n_actions`` values; unseen states read as
``initial_value``), its own random generator, and the epsilon-greedy ``predict``. An
algorithm only says how ``learn`` updates ``Q``.

Conventions
-----------
- ``t`` in ``learn`` is gymnasium's ``terminated``: no bootstrap from ``s1``. A time
  limit (``truncated``) is not terminal; the run loop calls ``learn(..., t=False)``
  and then ``end_episode()``, which drops the pending next action and the traces.
- States are any hashable; numpy scalars and arrays are turned into Python scalars
  and tuples (:func:`state_key`), so ``Q[3]``, ``Q[np.int64(3)]`` and ``Q[(0, 1)]``,
  ``Q[np.array([0, 1])]`` are the same entries.
- ``epsilon`` is a number or a schedule from :mod:`rlnotes.learn.schedules`, advanced
once
  per finished episode. ``agent.epsilon`` reads the current value; assigning
  ``agent.epsilon = 0`` makes ``predict`` greedy.
- Ties in ``argmax`` are broken at random with the agent's generator (drawn only
  when the maximum repeats).

Speed: a step costs a few dictionary look-ups and Python float operations. Inputs
are checked where they enter (``learn``, ``predict``, the constructor) with cheap
type tests; ``epsilon`` is computed once per episode, not per step.
"""

from __future__ import annotations

from collections.abc import Hashable
from math import isfinite
from numbers import Real

import numpy as np

from .. import _checks
from ..envs.grid import ACTIONS
from ..mdp.returns import returns
from .control import (
    epsilon_greedy_probabilities,
    expected_sarsa_target,
    move,
    q_learning_target,
    sarsa_target,
)
from .schedules import Constant, ExponentialDecay, LinearDecay, as_schedule

__all__ = [
    "Constant",
    "DoubleQLearningAgent",
    "ExpectedSarsaAgent",
    "ExponentialDecay",
    "LinearDecay",
    "MonteCarloControlAgent",
    "QLearningAgent",
    "QTable",
    "SarsaAgent",
    "SarsaLambdaAgent",
    "ShortestPathMemoryAgent",
    "TabularAgent",
    "WatkinsQLambdaAgent",
    "state_key",
]


def state_key(s) -> Hashable:
    """A hashable key for state ``s``: numpy values become Python scalars and tuples."""
    kind = type(s)
    if kind is int or kind is str:  # the common cases first: nothing to convert
        return s
    if kind is tuple:
        for x in s:
            if type(x) is not int:
                break
        else:
            return s
    if isinstance(s, np.ndarray):
        s = s.tolist()
    elif isinstance(s, np.generic):
        return s.item()
    if isinstance(s, list | tuple):
        return tuple(state_key(x) for x in s)
    try:
        hash(s)
    except TypeError:
        raise TypeError(f"state must be hashable, got {s!r}") from None
    return s


class QTable(dict):
    """``Q[s]``: the array of action values of state ``s``, created on first access.

    Keys go through :func:`state_key`. ``peek(s)`` reads without creating the entry.
    """

    def __init__(self, n_actions: int, initial_value: float = 0.0):
        super().__init__()
        self.n_actions = n_actions
        self.initial_value = initial_value
        self._default = np.full(n_actions, initial_value)
        self._default.flags.writeable = False

    def __missing__(self, key):
        row = np.full(self.n_actions, self.initial_value)
        super().__setitem__(key, row)
        return row

    def __getitem__(self, s) -> np.ndarray:
        return super().__getitem__(state_key(s))

    def __setitem__(self, s, values) -> None:
        values = _checks.real_array("Q[s]", values, (self.n_actions,)).copy()
        super().__setitem__(state_key(s), values)

    def __contains__(self, s) -> bool:
        return super().__contains__(state_key(s))

    def peek(self, s) -> np.ndarray:
        """``Q[s]`` without adding ``s`` (a read-only default row if it is unseen)."""
        try:
            row = self.get(s)  # a stored key, or one equal to it (np.int64(3) == 3)
        except TypeError:  # unhashable, e.g. an array: state_key converts it
            row = None
        if row is None:
            row = self.get(state_key(s), self._default)
        return row

    # ``row``: ``Q[s]`` for a key that is already a :func:`state_key` (the agents'
    # hot path; creates the entry like ``Q[s]``).
    row = dict.__getitem__

    def to_array(self, states) -> np.ndarray:
        """The (len(states), n_actions) array of ``Q[s]`` for ``states`` in order."""
        return np.array([self.peek(s) for s in states], dtype=float).reshape(
            -1, self.n_actions
        )


def _check_reward(r) -> float:
    if isinstance(r, bool) or not isinstance(r, Real):
        raise TypeError(f"reward must be a real number, got {r!r}")
    if not isfinite(r):
        raise ValueError(f"reward must be finite, got {r}")
    return float(r)


def _check_terminated(t) -> bool:
    if not isinstance(t, bool | np.bool_):
        raise TypeError(f"t (terminated) must be a bool, got {t!r}")
    return bool(t)


def _max(q: np.ndarray) -> float:
    """``max_a q[a]`` of a short row, as a Python float (faster than ``q.max()``)."""
    return max(q.tolist())


class TabularAgent:
    """Base class: ``Q``, the generator, epsilon-greedy ``predict`` and validation.

    Parameters
    ----------
    lr : float
        Step size alpha in (0, 1].
    discount : float
        Discount factor gamma in [0, 1].
    n_actions : int
        Number of actions; actions are ``0 .. n_actions - 1``.
    epsilon : float or schedule
        Exploration rate in [0, 1], or a schedule (advanced per episode).
    seed : int, optional
        Seed of the agent's own generator (exploration and tie breaking).
    initial_value : float
        ``Q`` of unseen states (optimistic values encourage exploration).
    """

    _lr_optional = False

    def __init__(
        self,
        lr: float,
        discount: float,
        *,
        n_actions: int,
        epsilon=0.1,
        seed: int | None = None,
        initial_value: float = 0.0,
    ):
        self.lr = (
            None
            if lr is None and self._lr_optional
            else _checks.unit_interval("lr", lr, open_low=True)
        )
        self.discount = _checks.unit_interval("discount", discount)
        self.n_actions = _checks.positive_int("n_actions", n_actions)
        self._finished = 0  # finished episodes: the schedule's clock
        self.epsilon = epsilon
        self.rng = np.random.default_rng(seed)
        initial_value = _checks.real_array("initial_value", initial_value, ())
        self.Q = QTable(self.n_actions, float(initial_value))
        self._pending = None  # (state, action) chosen in learn, returned by predict

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(lr={self.lr}, discount={self.discount}, "
            f"n_actions={self.n_actions}, epsilon={self.schedule!r})"
        )

    # epsilon = schedule(episode), computed when either changes (once per episode)
    @property
    def epsilon(self) -> float:
        """The exploration rate of the current episode."""
        return self._epsilon

    @epsilon.setter
    def epsilon(self, value) -> None:
        self.schedule = value

    @property
    def schedule(self):
        """The exploration schedule (:mod:`rlnotes.learn.schedules`).

        A number is a Constant schedule."""
        return self._schedule

    @schedule.setter
    def schedule(self, value) -> None:
        self._schedule = as_schedule(value)
        self._epsilon = self._schedule(self._finished)

    @property
    def episode(self) -> int:
        """The number of finished episodes: the schedule's clock."""
        return self._finished

    @episode.setter
    def episode(self, value: int) -> None:
        self._finished = _checks.nonnegative_int("episode", value)
        self._epsilon = self._schedule(self._finished)

    # -- acting ---------------------------------------------------------------------
    def _argmax(self, q: np.ndarray) -> int:
        values = q.tolist()
        best = max(values)
        if values.count(best) == 1:
            return values.index(best)
        return int(self.rng.choice(np.flatnonzero(q == best)))  # a tie: draw one

    def _choose(self, s) -> int:
        """An epsilon-greedy action in ``s`` (the only place actions are drawn)."""
        if self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.n_actions))
        return self._argmax(self.Q.peek(s))

    def _probabilities(self, q: np.ndarray) -> np.ndarray:
        """pi(.|s) of the epsilon-greedy policy, the greedy share split among ties."""
        return epsilon_greedy_probabilities(q, self._epsilon)

    def policy(self, s) -> np.ndarray:
        """``pi(.|s)``: the probability of each action under the current epsilon.

        What ``predict(s)`` draws from (except that SARSA-style agents return the
        action ``learn`` already chose for ``s``).
        """
        return self._probabilities(self.Q.peek(state_key(s)))

    def _next_action(self, s1) -> int:
        """Choose ``a'`` now (on-policy targets) and return it from ``predict(s1)``."""
        a1 = self._choose(s1)
        self._pending = (s1, a1)
        return a1

    def predict(self, s) -> int:
        """The action to take in state ``s`` (epsilon-greedy in ``Q``)."""
        s = state_key(s)
        pending, self._pending = self._pending, None
        if pending is not None and pending[0] == s:
            return pending[1]
        return self._choose(s)

    # -- learning -------------------------------------------------------------------
    def learn(self, s, a, r, s1, t) -> None:
        """Update from the transition ``(s, a, r, s1)``; ``t`` is ``terminated``."""
        # Cheap exact-type tests first; anything else goes through the full checks.
        if type(a) is not int or not 0 <= a < self.n_actions:
            a = self._check_action(a)
        if type(r) is not float or not isfinite(r):
            r = _check_reward(r)
        if t is not True and t is not False:
            t = _check_terminated(t)
        self._update(state_key(s), a, r, state_key(s1), t)
        if t:
            self.end_episode()

    def _check_action(self, a) -> int:
        if isinstance(a, bool) or not isinstance(a, int | np.integer):
            raise TypeError(
                f"action must be an integer in [0, {self.n_actions - 1}], got {a!r}"
            )
        if not 0 <= a < self.n_actions:
            raise ValueError(f"action must be in [0, {self.n_actions - 1}], got {a}")
        return int(a)

    def _update(self, s, a: int, r: float, s1, t: bool) -> None:
        raise NotImplementedError

    def _move(self, Q: QTable, s, a: int, target: float, alpha: float) -> None:
        move(Q.row(s), a, target, alpha)  # Q[s][a] += alpha (target - Q[s][a])

    def end_episode(self) -> None:
        """Close the episode: drop the pending action and traces, advance epsilon.

        ``learn`` calls it on a terminal transition; call it yourself (``run_episodes``
        does) when an episode is truncated.
        """
        self._pending = None
        self._reset()
        self.episode += 1

    def _reset(self) -> None:
        """Forget per-episode memory (traces, the episode so far)."""


class QLearningAgent(TabularAgent):
    """Q-learning (off-policy TD control): target ``r + gamma max_a' Q(s', a')``.

    >>> agent = QLearningAgent(0.5, 0.9, n_actions=2, epsilon=0.0, seed=0)
    >>> agent.learn(0, 1, 1.0, 1, False)  # Q(0, 1) += 0.5 (1 + 0.9 max Q(1) - 0)
    >>> agent.Q[0], agent.predict(0)
    (array([0. , 0.5]), 1)
    """

    def _update(self, s, a, r, s1, t):
        target = q_learning_target(r, self.discount, self.Q.peek(s1), t)
        self._move(self.Q, s, a, target, self.lr)


class SarsaAgent(TabularAgent):
    """SARSA (on-policy TD control): target ``r + gamma Q(s', a')``.

    ``a'`` is drawn epsilon-greedily inside ``learn`` and returned by the next
    ``predict(s1)``, so the action the target used is the action taken.

    >>> agent = SarsaAgent(0.5, 0.9, n_actions=2, epsilon=0.0, seed=0)
    >>> agent.Q[1] = [0.0, 4.0]
    >>> agent.learn(0, 1, 1.0, 1, False)  # a' = 1 drawn now: 0.5 (1 + 0.9 * 4)
    >>> agent.Q[0], agent.predict(1)  # predict(1) returns that a'
    (array([0. , 2.3]), 1)
    """

    def _update(self, s, a, r, s1, t):
        a1 = None if t else self._next_action(s1)
        target = sarsa_target(r, self.discount, self.Q.peek(s1), a1, t)
        self._move(self.Q, s, a, target, self.lr)


class ExpectedSarsaAgent(TabularAgent):
    """Expected SARSA: ``r + gamma sum_a' pi(a'|s') Q(s', a')``, eps-greedy pi."""

    def _update(self, s, a, r, s1, t):
        q1 = self.Q.peek(s1)
        target = expected_sarsa_target(r, self.discount, q1, self._epsilon, t)
        self._move(self.Q, s, a, target, self.lr)


class DoubleQLearningAgent(TabularAgent):
    """Double Q-learning: two tables, one picks ``argmax``, the other evaluates it.

    Each step updates ``QA`` or ``QB`` with probability 1/2. ``Q`` (which ``predict``
    uses) is their mean, kept up to date entry by entry.
    """

    def __init__(self, lr, discount, **kwargs):
        super().__init__(lr, discount, **kwargs)
        self.QA = QTable(self.n_actions, self.Q.initial_value)
        self.QB = QTable(self.n_actions, self.Q.initial_value)

    def _update(self, s, a, r, s1, t):
        A, B = (self.QA, self.QB) if self.rng.random() < 0.5 else (self.QB, self.QA)
        a1 = None if t else self._argmax(A.peek(s1))  # A picks, B evaluates
        target = sarsa_target(r, self.discount, B.peek(s1), a1, t)
        self._move(A, s, a, target, self.lr)
        self.Q[s][a] = (self.QA[s][a] + self.QB[s][a]) / 2


class SarsaLambdaAgent(TabularAgent):
    """SARSA(lambda) with eligibility traces (Sutton & Barto 2018, section 12.7).

    Every step ``Q += lr * delta * E`` for all traced pairs, then ``E *= gamma lam``.
    ``trace="accumulating"`` adds 1 to ``E(s, a)``; ``"replacing"`` sets it to 1.
    """

    def __init__(self, lr, discount, *, lam: float = 0.9, trace="accumulating", **kw):
        super().__init__(lr, discount, **kw)
        self.lam = _checks.unit_interval("lam", lam)
        if trace not in ("accumulating", "replacing"):
            raise ValueError(
                f"trace must be 'accumulating' or 'replacing', got {trace!r}"
            )
        self.trace = trace
        self.E: dict = {}  # state -> array of traces, only states of this episode

    def _target(self, s1, t) -> tuple[float, bool]:
        """The bootstrap value and whether the traces decay (True) or are cut."""
        return self.Q.peek(s1)[self._next_action(s1)], True

    def _update(self, s, a, r, s1, t):
        value, keep = (0.0, False) if t else self._target(s1, t)
        delta = r + self.discount * value - self.Q.row(s)[a]
        E_s = self.E.get(s)
        if E_s is None:
            E_s = self.E[s] = np.zeros(self.n_actions)
        E_s[a] = E_s[a] + 1 if self.trace == "accumulating" else 1.0
        decay, step, Q = self.discount * self.lam, self.lr * delta, self.Q
        for state, e in self.E.items():
            q = Q.row(state)
            q += step * e
            e *= decay
        if not keep:
            self.E.clear()

    def _reset(self):
        self.E.clear()


class WatkinsQLambdaAgent(SarsaLambdaAgent):
    """Watkins's Q(lambda): Q-learning targets, traces cut after exploratory actions.

    ``a'`` is drawn in ``learn`` (and taken by the next ``predict``); when it is not
    greedy in ``s'`` the earlier pairs no longer follow the greedy policy being
    learned, so all traces are set to zero.
    """

    def _target(self, s1, t):
        q1 = self.Q.peek(s1)
        a1 = self._next_action(s1)
        best = _max(q1)
        return best, bool(q1[a1] == best)


class MonteCarloControlAgent(TabularAgent):
    """Every-visit on-policy Monte Carlo control with an epsilon-greedy policy.

    The episode is stored and, at its terminal transition, every visited ``(s, a)``
    moves towards its return ``G_t`` (computed by :func:`rlnotes.mdp.returns`):
    ``lr=None`` gives sample means (step ``1 / N(s, a)``), a number a constant step.
    A truncated episode has no returns and is discarded by ``end_episode()``; so
    with a time limit, a greedy loop through untried actions (``Q = 0``) is never
    corrected. An ``initial_value`` below every return (pessimistic) avoids it.
    """

    _lr_optional = True

    def __init__(self, lr, discount, **kwargs):
        super().__init__(lr, discount, **kwargs)
        self.N = QTable(self.n_actions)  # visit counts for sample means
        self._episode: list[tuple] = []

    def _update(self, s, a, r, s1, t):
        self._episode.append((s, a, r))
        if not t:
            return
        G = returns([r for _, _, r in self._episode], self.discount)
        for (s, a, _), g in zip(self._episode, G, strict=True):
            self.N[s][a] += 1
            alpha = self.lr if self.lr is not None else 1.0 / self.N[s][a]
            self._move(self.Q, s, a, g, alpha)

    def _reset(self):
        self._episode = []


# Action indices of the rlnotes grid worlds (rlnotes.envs.grid.ACTIONS).
UP, DOWN, RIGHT, LEFT = (ACTIONS.index(a) for a in ("up", "down", "right", "left"))


class ShortestPathMemoryAgent:
    """The lecture's "Shortest-Path Memory Agent", with its bugs fixed.

    It walks at random until an episode ends on a goal (a terminal transition with a
    positive reward), remembers where, and from then on walks straight to one
    remembered goal (chosen at random once): first along the rows, then along the
    columns. States are ``(row, col)``; actions up, down, right, left = 0, 1, 2, 3.

    Fixed from the lecture's ``MyAgent``: (1) its states are ``(x, y)`` and it maps
    ``dx > 0`` (goal to the right) to ``id_left`` and ``dy > 0`` (goal below, since
    ``UP = (0, -1)``) to ``id_up``, so it walks away from the goal on both axes; (2) it
    stores every terminal state, so obstacles (reward -1) become "goals". Its
    environment also lets the agent walk off the grid (``CAN_RIGHT = x < width``
    should be ``x < width - 1``). This agent does no path search: a wall between it
    and the goal stops it (the episode then runs into the time limit).

    ``lr`` and ``discount`` are unused; they keep the template's signature.
    """

    def __init__(self, lr=None, discount=None, *, seed: int | None = None):
        self.rng = np.random.default_rng(seed)
        self.goals: set[tuple[int, int]] = set()
        self.selected_goal: tuple[int, int] | None = None

    def learn(self, s, a, r, s1, t) -> None:
        """Remember ``s1`` if the episode ended there with a positive reward."""
        if t and r > 0:
            self.goals.add(state_key(s1))

    def predict(self, s) -> int:
        """A step towards the selected goal, or a random action if none is known."""
        s = state_key(s)
        if not self.goals:
            return int(self.rng.integers(4))
        if self.selected_goal is None:
            goals = sorted(self.goals)
            self.selected_goal = goals[int(self.rng.integers(len(goals)))]
        drow = self.selected_goal[0] - s[0]
        dcol = self.selected_goal[1] - s[1]
        if drow:
            return DOWN if drow > 0 else UP
        if dcol:
            return RIGHT if dcol > 0 else LEFT
        return int(self.rng.integers(4))

    def end_episode(self) -> None:
        """Nothing to forget: the goals are the agent's memory across episodes."""
