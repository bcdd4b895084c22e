"""Planning and learning with a learned model (Sutton & Barto chapter 8).

Three agents with the lecture's ``learn(s, a, r, s1, t)`` / ``predict(s)`` API,
built on :class:`rlnotes.learn.agents.QLearningAgent` (its ``Q`` table, epsilon-greedy
``predict`` and one-step Q-learning update):

- :class:`DynaQAgent`: every real step is a Q-learning update, a model update and
  ``planning_steps`` Q-learning updates on transitions replayed from the model
  (S&B section 8.2, the "Tabular Dyna-Q" box);
- :class:`DynaQPlusAgent`: Dyna-Q whose planning may try every action of a seen
  state and adds the bonus ``kappa sqrt(tau)`` for a pair last tried ``tau`` steps
  ago (S&B section 8.3);
- :class:`PrioritizedSweepingAgent`: planning updates in the order of the size of
  their change, working backwards from the states whose values changed (S&B
  section 8.4, the "Prioritized sweeping" box).

The models are those of a deterministic environment, as in S&B's boxes: ``(s, a)``
maps to the last ``(r, s1, t)`` seen. Every agent counts its Q-learning updates,
real and simulated, in ``updates``.

:func:`dyna_q_runs` plays Dyna-Q and Dyna-Q+ on a deterministic grid maze for many
runs at once (one row of numpy arrays per run), for S&B's Figures 8.2, 8.4 and
8.5 (their drivers are in :mod:`rlnotes.experiments.planning`).
:func:`updates_until_optimal` measures an agent as S&B's Example 8.4
does.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from math import sqrt

import numpy as np

from .. import _checks
from ..envs.grid import GridMDP
from .agents import QLearningAgent, state_key
from .control import greedy_from, move, q_learning_target

__all__ = [
    "DynaQAgent",
    "DynaQPlusAgent",
    "PlanningRuns",
    "PrioritizedSweepingAgent",
    "dyna_q_runs",
    "greedy_path_length",
    "updates_until_optimal",
]


class DynaQAgent(QLearningAgent):
    """Tabular Dyna-Q (S&B section 8.2): Q-learning plus planning from a model.

    After each real transition: (d) the Q-learning update, (e) ``model[s, a] =
    (r, s1, t)``, (f) ``planning_steps`` times: a state seen before at random, an
    action taken there before at random, and the Q-learning update on the
    transition the model predicts. ``planning_steps=0`` is one-step Q-learning.

    >>> agent = DynaQAgent(0.5, 0.9, n_actions=2, planning_steps=3, epsilon=0.0, seed=0)
    >>> agent.learn(0, 1, 1.0, 1, True)  # one real update, three replays of it
    >>> agent.Q[0], agent.updates  # 0.5, 0.75, 0.875, 0.9375
    (array([0.    , 0.9375]), 4)
    """

    def __init__(self, lr, discount, *, planning_steps: int = 5, **kwargs):
        super().__init__(lr, discount, **kwargs)
        self.planning_steps = _checks.nonnegative_int("planning_steps", planning_steps)
        self.model: dict = {}  # (s, a) -> (r, s1, t), the last outcome seen
        self._seen: list = []  # states with a model entry, in order of first visit
        self._tried: dict = {}  # state -> actions tried there (model keys)
        self.updates = 0  # Q-learning updates so far, real and simulated
        self.steps = 0  # real transitions so far

    def _q_update(self, s, a, r, s1, t) -> None:
        QLearningAgent._update(self, s, a, r, s1, t)
        self.updates += 1

    def _remember(self, s, a, r, s1, t) -> None:
        if s not in self._tried:
            self._tried[s] = []
            self._seen.append(s)
        if (s, a) not in self.model:
            self._tried[s].append(a)
        self.model[(s, a)] = (r, s1, t)

    def _update(self, s, a, r, s1, t):
        self.steps += 1
        self._q_update(s, a, r, s1, t)
        self._remember(s, a, r, s1, t)
        self.plan(self.planning_steps)

    def _sample(self, u: float, v: float):
        """A seen state and an action tried there, both uniformly at random
        (from two uniform numbers in [0, 1))."""
        s = self._seen[int(u * len(self._seen))]
        actions = self._tried[s]
        return s, actions[int(v * len(actions))]

    def plan(self, n: int) -> None:
        """``n`` planning updates on transitions sampled from the model."""
        n = _checks.nonnegative_int("n", n)
        if not self.model:
            return
        for u, v in self.rng.random((n, 2)).tolist():
            s, a = self._sample(u, v)
            self._q_update(s, a, *self.simulated(s, a))

    def simulated(self, s, a) -> tuple[float, object, bool]:
        """The model's ``(r, s1, t)`` for the pair ``(s, a)`` (seen before)."""
        return self.model[(state_key(s), a)]


class DynaQPlusAgent(DynaQAgent):
    """Dyna-Q+ (S&B section 8.3): planning rewards untried and long-untried actions.

    Planning picks a seen state at random and *any* action; a pair never tried is
    modelled as a step back into the same state with reward 0 (S&B's footnote). The
    simulated reward gets the bonus ``kappa sqrt(tau)``, ``tau`` the number of real
    steps since the pair was last tried (since the start, if never).

    >>> agent = DynaQPlusAgent(1.0, 0.9, n_actions=2, planning_steps=0, kappa=0.5)
    >>> agent.learn(0, 1, 0.0, 1, False)
    >>> agent.learn(1, 0, 0.0, 0, False)
    >>> agent.simulated(0, 0)  # untried: back to 0, bonus 0.5 * sqrt(2)
    (0.7071067811865476, 0, False)
    """

    def __init__(self, lr, discount, *, kappa: float = 1e-3, **kwargs):
        super().__init__(lr, discount, **kwargs)
        self.kappa = _checks.positive_real("kappa", kappa)
        self.last_tried: dict = {}  # (s, a) -> real step at which it was last tried

    def _update(self, s, a, r, s1, t):
        self.last_tried[(s, a)] = self.steps + 1
        super()._update(s, a, r, s1, t)

    def simulated(self, s, a) -> tuple[float, object, bool]:
        """The model's ``(r + kappa sqrt(tau), s1, t)`` for the pair ``(s, a)``;
        a pair never tried stays where it is with reward 0."""
        s = state_key(s)
        r, s1, t = self.model.get((s, a), (0.0, s, False))
        tau = self.steps - self.last_tried.get((s, a), 0)
        return r + self.kappa * sqrt(tau), s1, t

    def _sample(self, u: float, v: float):
        """A seen state and any action, both uniformly at random."""
        return self._seen[int(u * len(self._seen))], int(v * self.n_actions)


class PrioritizedSweepingAgent(DynaQAgent):
    """Prioritized sweeping for a deterministic environment (S&B section 8.4).

    A real transition updates the model and puts ``(s, a)`` into a priority queue
    if ``P = |r + gamma max_a' Q(s1, a') - Q(s, a)| > theta``. Then up to
    ``planning_steps`` times: pop the pair of largest ``P``, update it from the
    model, and push every predecessor ``(s_, a_)`` of its state (pairs the model
    predicts to lead there) whose own ``P`` exceeds ``theta``. A pair is in the
    queue at most once, with its largest priority. As in S&B's box, a real step
    does no update of its own: the queue decides what is updated.

    >>> agent = PrioritizedSweepingAgent(
    ...     1.0, 0.9, n_actions=2, planning_steps=5, epsilon=0.0, seed=0
    ... )
    >>> agent.learn(0, 1, 0.0, 1, False)  # P = 0: nothing queued
    >>> agent.learn(1, 0, 1.0, 2, True)  # Q(1, 0) = 1, then its predecessor (0, 1)
    >>> agent.Q[1][0], agent.Q[0][1], agent.updates
    (np.float64(1.0), np.float64(0.9), 2)
    """

    def __init__(self, lr, discount, *, theta: float = 1e-4, **kwargs):
        super().__init__(lr, discount, **kwargs)
        self.theta = _checks.positive_real("theta", theta)
        # s1 -> {(s, a): None} for the pairs the model sends to s1 (a dict as an
        # ordered set: the order of first visit, so runs are reproducible)
        self.predecessors: dict = {}
        self._queue: list = []  # heap of (-priority, tie, s, a)
        self._priority: dict = {}  # (s, a) -> priority of its live queue entry
        self._tie = itertools.count()

    def _error(self, s, a) -> float:
        r, s1, t = self.model[(s, a)]
        target = r if t else r + self.discount * max(self.Q.peek(s1).tolist())
        return abs(target - self.Q.peek(s)[a])

    def _push(self, s, a) -> None:
        p = self._error(s, a)
        if p > self.theta and p > self._priority.get((s, a), 0.0):
            self._priority[(s, a)] = p
            heapq.heappush(self._queue, (-p, next(self._tie), s, a))

    def _remember(self, s, a, r, s1, t) -> None:
        old = self.model.get((s, a))
        if old is not None and old[1] != s1:
            del self.predecessors[old[1]][(s, a)]
        super()._remember(s, a, r, s1, t)
        self.predecessors.setdefault(s1, {})[(s, a)] = None

    def __len__(self) -> int:
        """The number of pairs waiting in the queue."""
        return len(self._priority)

    def _update(self, s, a, r, s1, t):
        self.steps += 1
        self._remember(s, a, r, s1, t)
        self._push(s, a)
        self.plan(self.planning_steps)

    def plan(self, n: int) -> None:
        """Up to ``n`` updates in priority order (fewer if the queue empties)."""
        n = _checks.nonnegative_int("n", n)
        done = 0
        while done < n and self._queue:
            minus_p, _, s, a = heapq.heappop(self._queue)
            if self._priority.get((s, a)) != -minus_p:
                continue  # a stale entry: the pair was pushed again, higher
            del self._priority[(s, a)]
            self._q_update(s, a, *self.model[(s, a)])
            done += 1
            for s_, a_ in list(self.predecessors.get(s, ())):
                self._push(s_, a_)


# --- Measuring agents (S&B Example 8.4) -----------------------------------------


def greedy_path_length(Q, mdp: GridMDP, start=None, limit: int | None = None) -> int:
    """Steps the greedy policy of ``Q`` takes from ``start`` to a terminal cell.

    ``Q`` maps a cell to its action values (an agent's ``Q``) or is an (S, A)
    array. Deterministic moves; ties go to the first action. Returns ``limit + 1``
    (default limit: the number of states) if no terminal cell is reached, e.g.
    when all values are still equal.

    >>> import rlnotes as rl
    >>> maze = rl.examples.dyna_maze()
    >>> greedy_path_length(rl.dp.value_iteration(maze).Q, maze)
    14
    """
    if not isinstance(mdp, GridMDP):
        raise TypeError(f"mdp must be a GridMDP, got {type(mdp).__name__}")
    nxt, _, terminal = _deterministic(mdp)
    start = mdp.layout.start if start is None else state_key(start)
    s = mdp.index(start)
    limit = mdp.n_states if limit is None else _checks.nonnegative_int("limit", limit)
    if isinstance(Q, np.ndarray):
        Q = _checks.real_array("Q", Q, (mdp.n_states, mdp.n_actions))
        row = Q.__getitem__
    else:
        row = lambda i: np.asarray(Q.peek(mdp.states[i]))  # noqa: E731
    for steps in range(1, limit + 1):
        s = nxt[s, int(np.argmax(row(s)))]
        if terminal[s]:
            return steps
    return limit + 1


def updates_until_optimal(
    agent, mdp: GridMDP, *, max_episodes: int = 1000, slack: float = 1.0
) -> int:
    """Q-learning updates ``agent`` makes until its greedy path is optimal.

    The agent plays episodes of ``mdp`` from its start cell (deterministic moves,
    the agent's own generator); after each episode the greedy path of its ``Q``
    (:func:`greedy_path_length`) is compared with the shortest path from value
    iteration. Returns ``agent.updates`` when the greedy path is at most ``slack``
    times the shortest (S&B Example 8.4; their larger mazes use a slack of 1.2).
    """
    if not hasattr(agent, "updates"):
        raise TypeError(f"agent must count its updates, got {type(agent).__name__}")
    from ..mdp.dp import value_iteration

    best = greedy_path_length(value_iteration(mdp).Q, mdp)
    nxt, rew, terminal = _deterministic(mdp)
    start = mdp.index(mdp.layout.start)
    max_episodes = _checks.positive_int("max_episodes", max_episodes)
    states = mdp.states
    for _ in range(max_episodes):
        s = start
        while not terminal[s]:
            a = agent.predict(states[s])
            s1 = int(nxt[s, a])
            agent.learn(states[s], a, float(rew[s, a]), states[s1], bool(terminal[s1]))
            s = s1
        if greedy_path_length(agent.Q, mdp) <= slack * best:
            return agent.updates
    raise RuntimeError(f"no optimal greedy path after {max_episodes} episodes")


# --- Many runs at once (S&B Figures 8.2, 8.4, 8.5) --------------------------------


def _deterministic(mdp: GridMDP) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``next[s, a]``, ``reward[s, a]`` and the terminal mask of a deterministic MDP."""
    P = mdp.P_sa
    if not np.allclose(P.max(axis=1).toarray(), 1.0):
        raise ValueError("the maze must be deterministic (every P[s, a, .] one 1)")
    nxt = np.asarray(P.argmax(axis=1)).reshape(mdp.n_states, mdp.n_actions)
    return nxt, np.asarray(mdp.R, dtype=float), np.asarray(mdp.terminal)


@dataclass(frozen=True)
class PlanningRuns:
    """What :func:`dyna_q_runs` returns.

    ``steps[i, k]``: the length of episode ``k`` of run ``i`` (episodes mode, else
    an empty array); ``rewards[i, t]``: the reward of real step ``t`` (steps mode,
    else empty); ``Q``: the final (runs, S, A) tables over ``states``.
    """

    steps: np.ndarray
    rewards: np.ndarray
    Q: np.ndarray
    states: tuple

    def path_lengths(self, mdp: GridMDP) -> np.ndarray:
        """Each run's greedy path length in ``mdp`` (:func:`greedy_path_length`)."""
        rows = [self.states.index(c) for c in mdp.states]
        return np.array([greedy_path_length(q[rows], mdp) for q in self.Q])


def _mazes(maze) -> tuple[GridMDP, ...]:
    if isinstance(maze, GridMDP):
        maze = (maze,)
    mazes = tuple(maze) if isinstance(maze, Sequence) else ()
    if not mazes or not all(isinstance(m, GridMDP) for m in mazes):
        raise TypeError("maze must be a GridMDP or a sequence of GridMDPs")
    first = mazes[0]
    for m in mazes[1:]:
        if m.layout.shape != first.layout.shape or m.layout.start != first.layout.start:
            raise ValueError("changing mazes must have the same shape and start")
        if m.gamma != first.gamma:
            raise ValueError("changing mazes must have the same gamma")
    if first.layout.start is None:
        raise ValueError("the maze needs a start cell 'S'")
    return mazes


def _tables(mazes, cells: tuple) -> list[tuple[np.ndarray, ...]]:
    """Each maze's dynamics over the union of cells. A cell that is a wall in a
    maze keeps the moves of the maze before (an agent caught in a new wall walks
    out); before any maze has it, it is a self-loop (never visited)."""
    index = {c: i for i, c in enumerate(cells)}
    S, A = len(cells), mazes[0].n_actions
    nxt = np.repeat(np.arange(S)[:, None], A, axis=1)
    rew, term = np.zeros((S, A)), np.zeros(S, dtype=bool)
    out = []
    for m in mazes:
        n, r, t = _deterministic(m)
        own = np.array([index[c] for c in m.states])
        nxt, rew, term = nxt.copy(), rew.copy(), term.copy()
        nxt[own], rew[own], term[own] = own[n], r, t
        out.append((nxt, rew, term))
    return out


def dyna_q_runs(
    maze,
    runs: int,
    *,
    planning_steps,
    episodes: int | None = None,
    steps: int | None = None,
    change_at: Sequence[int] = (),
    alpha: float = 0.1,
    epsilon: float = 0.1,
    kappa=0.0,
    seed: int | None = None,
    max_steps: int = 100_000,
) -> PlanningRuns:
    """Dyna-Q (``kappa=0``) or Dyna-Q+ (``kappa > 0``) on a maze, ``runs`` at once.

    The updates of :class:`DynaQAgent` / :class:`DynaQPlusAgent` on a
    deterministic grid maze, one row of arrays per run: every step each live run
    acts epsilon-greedily (ties at random), makes the Q-learning update, stores
    the transition, then makes ``planning_steps`` updates on model transitions
    drawn as the agents draw them. ``Q`` starts at 0; an episode starts in the
    maze's ``S`` and ends on entering a terminal cell (or after ``max_steps``).

    Give ``episodes`` (each run plays that many: S&B Figure 8.2) or ``steps`` (each
    run makes that many real steps, episodes restarting at ``S``: Figures 8.4,
    8.5). ``maze`` may be a sequence of mazes of one shape, the environment
    switching to the next one at each real step in ``change_at``. ``planning_steps``
    and ``kappa`` are one value for every run or one per run, so that the curves of
    one figure (Dyna-Q beside Dyna-Q+, n = 0, 5, 50) share one loop.

    While a Dyna-Q run has seen no nonzero reward its ``Q`` is exactly 0 and a
    planning update cannot change it; those updates are skipped. In episodes mode
    with one maze the runs are independent of the clock, so the runs that have
    seen a reward wait until all have: then all plan in the same loop steps, which
    makes the loop shorter. Both change only which random numbers a run draws,
    not the distribution of what it does.

    >>> import rlnotes as rl
    >>> out = dyna_q_runs(rl.examples.dyna_maze(), 4, planning_steps=50,
    ...                   episodes=5, seed=0)
    >>> out.steps.shape, bool((out.steps[:, -1] < 30).all())
    ((4, 5), True)
    """
    mazes = _mazes(maze)
    runs = _checks.positive_int("runs", runs)
    n = _per_run("planning_steps", planning_steps, runs, _checks.nonnegative_int)
    kappa = _per_run("kappa", kappa, runs, _checks.nonnegative_real)
    return _run_rows(
        mazes,
        n,
        kappa,
        episodes=episodes,
        steps=steps,
        change_at=change_at,
        alpha=alpha,
        epsilon=epsilon,
        seed=seed,
        max_steps=max_steps,
    )


def _per_run(name: str, value, runs: int, check) -> np.ndarray:
    """``value`` (one for all runs, or a sequence of one per run) as an array."""
    if isinstance(value, Sequence | np.ndarray) and not isinstance(value, str):
        values = list(value)
        if len(values) != runs:
            raise ValueError(
                f"{name} must be one value or one per run ({runs}), got {len(values)}"
            )
        return np.array([check(name, v) for v in values])
    return np.full(runs, check(name, value))


def _run_rows(
    mazes,
    n_row,
    kappa_row,
    *,
    episodes,
    steps,
    change_at,
    alpha,
    epsilon,
    seed,
    max_steps,
) -> PlanningRuns:
    """:func:`dyna_q_runs` with its own ``planning_steps`` and ``kappa`` per row
    (so that the curves of one figure share the loop). The tables are flat
    arrays indexed ``(run * S + s) * A + a``: one index per update."""
    if (episodes is None) == (steps is None):
        raise ValueError("give exactly one of episodes and steps")
    if episodes is not None:
        episodes = _checks.positive_int("episodes", episodes)
    else:
        steps = _checks.positive_int("steps", steps)
    change_at = [_checks.nonnegative_int("change_at", c) for c in change_at]
    if len(change_at) != len(mazes) - 1 or change_at != sorted(change_at):
        raise ValueError(
            f"change_at must be {len(mazes) - 1} increasing steps, one per change "
            f"of maze, got {change_at}"
        )
    alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    epsilon = _checks.unit_interval("epsilon", epsilon)
    max_steps = _checks.positive_int("max_steps", max_steps)
    gamma = mazes[0].gamma
    runs = len(n_row)
    order = np.argsort(-n_row, kind="stable")  # most planning first: see below
    n_row, kappa_row = n_row[order], kappa_row[order]
    back = np.argsort(order)
    plus_row = kappa_row > 0

    cells = tuple(sorted(set().union(*(m.states for m in mazes))))
    tables = _tables(mazes, cells)
    S, A = len(cells), mazes[0].n_actions
    start = cells.index(mazes[0].layout.start)
    rng = np.random.default_rng(seed)
    Q = np.zeros(runs * S * A)
    Q2 = Q.reshape(runs * S, A)  # a view: row run * S + s
    base = np.arange(runs) * S  # the first row of each run
    model_next = np.tile(np.repeat(np.arange(S), A), runs)  # untried: stay
    model_reward = np.zeros(runs * S * A)
    tried = np.zeros((runs * S, A), dtype=bool)
    last = np.zeros(runs * S * A)  # real step at which (s, a) was last tried
    seen = np.zeros(runs * S, dtype=bool)
    seen_list = np.zeros(runs * S, dtype=np.int64)  # seen states of each run
    n_seen = np.zeros(runs, dtype=np.int64)
    rewarded = plus_row.copy()  # plan once a reward is seen (Dyna-Q+: always)
    lengths = np.zeros((runs, episodes or 0), dtype=np.int64)
    rewards = np.zeros((runs, steps or 0))
    s = np.full(runs, start)
    episode = np.zeros(runs, dtype=np.int64)
    length = np.zeros(runs, dtype=np.int64)
    live = np.arange(runs)
    t, phase = 0, 0
    nxt, rew, term = tables[0]
    all_rewarded = bool(rewarded.all())
    while live.size:
        if phase < len(change_at) and t == change_at[phase]:
            phase += 1
            nxt, rew, term = tables[phase]
        i, si, m = live, s[live], live.size
        row = base[i] + si
        u = rng.random((m, A + 1))  # tie breaking, and the last column: explore?
        a = greedy_from(Q2[row], u[:, :A])
        explore = u[:, A] < epsilon  # then u / epsilon is uniform on [0, 1)
        if explore.any():
            a[explore] = (u[explore, A] * (A / epsilon)).astype(np.int64)
        s1, r = nxt[si, a], rew[si, a]
        done = term[s1]
        f = row * A + a
        move(Q, f, q_learning_target(r, gamma, Q2[base[i] + s1], done), alpha)
        model_next[f], model_reward[f], last[f] = s1, r, t + 1
        tried[row, a] = True
        new = ~seen[row]
        if new.any():
            seen[row[new]] = True
            seen_list[base[i[new]] + n_seen[i[new]]] = si[new]
            n_seen[i[new]] += 1
        if not all_rewarded:
            rewarded[i] |= r != 0
            all_rewarded = bool(rewarded.all())
        p = i[rewarded[i]]  # sorted by planning steps, most first
        n = int(n_row[p[0]]) if p.size else 0
        if n:
            # The model does not change while planning: draw every pair first.
            mp, bp = p.size, base[p]
            pick = (rng.random((n, mp)) * n_seen[p]).astype(np.int64)
            prow = bp + seen_list[bp + pick]  # (n, mp) rows of the states drawn
            coin = np.where(tried[prow], rng.random((n, mp, A)), -1.0)
            ap = np.where(plus_row[p], rng.integers(A, size=(n, mp)), coin.argmax(2))
            fp = prow * A + ap
            reward = model_reward[fp]
            if plus_row[p].any():
                reward += kappa_row[p] * np.sqrt(t + 1 - last[fp])
            nrow = bp + model_next[fp]
            width = np.searchsorted(-n_row[p], -np.arange(n), side="left")
            for j in range(n):
                k = width[j]  # the rows that make a j-th update
                target = q_learning_target(reward[j, :k], gamma, Q2[nrow[j, :k]], False)
                move(Q, fp[j, :k], target, alpha)
        if steps is not None:
            rewards[i, t] = r
        length[i] += 1
        end = done | (length[i] >= max_steps)
        t += 1
        if end.any():
            e = i[end]
            if episodes is not None:
                lengths[e, episode[e]] = length[e]
            episode[e] += 1
            length[e] = 0
            s1[end] = start
        s[i] = s1
        if episodes is not None:
            if end.any() or not all_rewarded:
                live = todo = np.flatnonzero(episode < episodes)
                if not change_at and not rewarded[todo].all():
                    live = todo[~rewarded[todo]]  # the others wait: see docstring
        elif t >= steps:
            live = live[:0]
    Q = Q.reshape(runs, S, A)
    return PlanningRuns(lengths[back], rewards[back], Q[back], cells)
