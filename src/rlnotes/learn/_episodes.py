"""Episodes for the prediction methods: one run on a gymnasium environment, or many
runs at once sampled by numpy from the model of an :class:`~rlnotes.envs.MDPEnv`.

The one episode-collection mechanism of the package:
:func:`rlnotes.learn.mc.mc_prediction`, the TD methods of :mod:`rlnotes.learn.td` and
:func:`rlnotes.learn.helpers.sample_episodes` learn from what a *source* gives, with
each update written once for both sources:

- :class:`OneRun` steps a gymnasium environment through
:func:`rlnotes.learn.loop.rollout`
  (run 0, Python scalars);
- :class:`ModelRuns` samples ``runs`` independent runs from the env's model with
  numpy, many episodes side by side, then hands them out one episode at a time.

``transitions()`` gives one episode of every run as (T, runs) arrays with the
episodes' lengths and how they ended, for TD, which lays the episodes of a run end to
end (:func:`concatenate_episodes`, a :class:`Concatenated`); ``arrays()`` the same
for Monte Carlo; ``OneRun.steps()`` the transitions themselves. ``cut`` counts the
episodes truncated at ``max_steps`` (for :func:`rlnotes.learn.loop.warn_truncated`).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import gymnasium
import numpy as np

from .. import _checks
from .._sampling import cumulative, draws
from ..mdp.models import check_policy

#: Wrappers that do not change what an MDPEnv samples (TimeLimit sets the limit).
_NEUTRAL = ("TimeLimit", "OrderEnforcing", "PassiveEnvChecker")

#: ModelRuns samples episodes in blocks of (run, episode) rows: at most _BLOCK_ROWS
#: rows, _FIRST_ROWS in the first block (whose episode lengths are not known yet),
#: later about _BLOCK_STEPS transitions, from the mean length so far.
_BLOCK_ROWS, _FIRST_ROWS, _BLOCK_STEPS = 1 << 14, 1 << 10, 1 << 20


class OneRun:
    """One run on a gymnasium ``env``, acting with ``act(s)``.

    ``env.reset(seed=seed)`` on the first episode only, as
    :func:`rlnotes.learn.loop.rollout`.
    """

    runs = 1

    def __init__(self, env, act, seed, max_steps):
        self.env, self.act, self.seed, self.max_steps = env, act, seed, max_steps
        self.cut = 0

    def steps(self, first: bool):
        """The :class:`~rlnotes.learn.loop.Transition` of one episode, lazily."""
        from .loop import rollout

        seed = self.seed if first else None
        t = 0
        for step in rollout(self.env, self.act, seed=seed, max_steps=self.max_steps):
            t += 1
            if step.truncated and t == self.max_steps:
                self.cut += 1
            yield step

    def transitions(self, first: bool):
        """``S``, ``R``, ``S1`` (T, 1): the episode's states, rewards and successors;
        ``length`` (1,) and ``terminated`` (1,): did it end in a terminal state."""
        steps = list(self.steps(first))
        S = np.array([[int(x.s)] for x in steps])
        R = np.array([[float(x.r)] for x in steps])
        S1 = np.array([[int(x.s1)] for x in steps])
        return S, R, S1, np.array([len(steps)]), np.array([bool(steps[-1].terminated)])

    def arrays(self, first: bool):
        """``states``, ``rewards`` (T, 1), ``ok`` (T, 1): the steps with a return
        (all, if the episode terminated), ``last`` (1,): the state it ended in."""
        S, R, S1, _, terminated = self.transitions(first)
        return S, R, np.full(S.shape, terminated[0]), S1[-1]


class ModelRuns:
    """``runs`` runs of an (S, A) policy ``pi`` on the MDP behind ``env``.

    ``env.unwrapped`` must be an :class:`~rlnotes.envs.MDPEnv` with integer
    observations, under gymnasium's TimeLimit / OrderEnforcing / PassiveEnvChecker
    wrappers only (a TimeLimit caps ``max_steps``). Every step draws, for all the
    (run, episode) rows still going, the action from ``pi[s]``, ``s'`` and the
    reward from the env's own tables (start distribution, each (s, a) row's
    successors and payoffs), all from one ``numpy.random.default_rng(seed)``;
    ``env`` itself is not stepped. The policy does not depend on what is learnt, so
    the episodes of many runs and episodes are sampled together, in blocks.
    """

    def __init__(self, env, pi, runs, episodes, seed, max_steps):
        from ..envs.environments import MDPEnv

        self.runs = _checks.positive_int("runs", runs)
        base, limit = env, None
        while base is not env.unwrapped:
            name = type(base).__name__
            if name not in _NEUTRAL or not isinstance(base, gymnasium.Wrapper):
                raise TypeError(
                    f"runs= samples the model of an rlnotes MDPEnv; the wrapper {name} "
                    f"may change what the env does (only {', '.join(_NEUTRAL)} may "
                    "wrap it); leave runs=None to step the env itself"
                )
            if name == "TimeLimit":
                limit = base._max_episode_steps
            base = base.env
        if not isinstance(base, MDPEnv) or getattr(base, "observation", "index") != (
            "index"
        ):
            raise TypeError(
                "runs= needs an rlnotes MDPEnv with state-index observations, got "
                f"{type(base).__name__}; leave runs=None to step the env itself"
            )
        if callable(pi):
            raise TypeError(
                "runs= needs the policy as an (S, A) array pi[s, a]; a callable "
                "policy(s, rng) is called once per step: leave runs=None"
            )
        mdp = base.mdp
        S, A = mdp.n_states, mdp.n_actions
        self.pi_cdf = cumulative(check_policy(mdp, pi))
        self.user_max_steps, self.cut, self._queue = max_steps, 0, deque()
        self._left, self._steps, self._rows = episodes, 0, 0
        limits = [m for m in (max_steps, limit) if m is not None]
        self.max_steps = min(limits) if limits else None
        self.start_cdf = base._start_cdf
        csr = mdp.storage.csr
        counts = np.diff(csr.indptr)
        width = max(int(counts.max(initial=1)), 1)
        # successors' cumulative probabilities, one row per (s, a), padded with inf;
        # the last entry of each row is left out (bisect_right(..., lo, hi - 1))
        table = np.full((S * A, width), np.inf)
        rows = np.repeat(np.arange(S * A), counts)
        pos = np.arange(len(csr.data)) - np.repeat(csr.indptr[:-1], counts)
        cdf = np.asarray(base._cdf)
        inner = pos < np.repeat(counts, counts) - 1
        table[rows[inner], pos[inner]] = cdf[inner]
        self.table, self.indptr, self.n_states, self.n_actions = table, csr.indptr, S, A
        self.next = np.asarray(csr.indices)
        self.payoff = np.asarray(base._payoff, dtype=float)
        self.terminal = mdp.terminal
        self.rng = np.random.default_rng(seed)

    def _sample(self, n: int) -> None:
        """Sample the next ``n`` episodes of every run side by side (row
        ``k * runs + run`` is episode ``k`` of ``run``) and queue them one by one."""
        rng, M, runs = self.rng, n * self.runs, self.runs
        live = np.arange(M)
        s = draws(self.start_cdf, rng.random(M))
        steps = []  # per time step: the live rows, s, r, s1
        terminated = np.zeros(M, dtype=bool)
        while live.size:
            m = live.size
            a = draws(self.pi_cdf[s], rng.random(m))
            row = s * self.n_actions + a
            k = self.indptr[row] + draws(self.table[row], rng.random(m))
            s1 = self.next[k]
            steps.append((live, s, self.payoff[k], s1))
            end = self.terminal[s1]
            terminated[live[end]] = True
            if self.max_steps is not None and len(steps) >= self.max_steps:
                break
            live, s = live[~end], s1[~end]
        length = np.bincount(np.concatenate([x[0] for x in steps]), minlength=M)
        self._rows, self._steps = self._rows + M, self._steps + int(length.sum())
        if self.user_max_steps is not None:
            cut = ~terminated & (length == self.user_max_steps)
            self.cut += int(np.count_nonzero(cut))
        t = np.repeat(np.arange(len(steps)), [len(x[0]) for x in steps])
        rows, S, R, S1 = (np.concatenate([x[i] for x in steps]) for i in range(4))
        order = np.argsort(rows // runs, kind="stable")  # episode by episode
        bounds = np.cumsum(np.bincount(rows // runs, minlength=n))[:-1]
        length, terminated = length.reshape(n, runs), terminated.reshape(n, runs)
        for k, part in enumerate(np.split(order, bounds)):
            T, run = int(length[k].max()), rows[part] % runs
            dense = []
            for x in (S, R, S1):
                out = np.zeros((T, runs), dtype=x.dtype)
                out[t[part], run] = x[part]
                dense.append(out)
            self._queue.append((*dense, length[k], terminated[k]))

    def _next(self):
        if not self._queue:
            rows = _FIRST_ROWS
            if self._rows:
                rows = _BLOCK_STEPS * self._rows // max(self._steps, 1)
            n = min(self._left, max(1, min(rows, _BLOCK_ROWS) // self.runs))
            self._sample(n)
            self._left -= n
        return self._queue.popleft()

    def arrays(self, first: bool):
        """``states``, ``rewards``, ``ok`` (T, runs) and ``last`` (runs,), as
        :meth:`OneRun.arrays`; 0 (and not ok) after a run's episode has ended."""
        S, R, S1, length, terminated = self._next()
        alive = np.arange(len(S))[:, None] < length
        last = S1[length - 1, np.arange(self.runs)]
        return S, R, alive & terminated, last

    def transitions(self, first: bool):
        """``S``, ``R``, ``S1`` (T, runs), ``length``, ``terminated`` (runs,), as
        :meth:`OneRun.transitions`; 0 after a run's episode has ended."""
        return self._next()


@dataclass(frozen=True)
class Concatenated:
    """The transitions of each run's episodes, one after the other.

    ``s``, ``s1``, ``r`` are (runs, K) arrays, K the longest run's total number of
    steps; ``episode`` the episode each step belongs to and ``t`` its time in that
    episode, ``T`` (runs, episodes) the episode lengths and ``terminated`` whether
    each ended in a terminal state (``None``: all did). Steps after a run's last
    episode are padding: ``s = s1 = pad`` (a state index past the states) and
    ``r = 0``, so an update there changes nothing that is read.
    """

    s: np.ndarray
    s1: np.ndarray
    r: np.ndarray
    episode: np.ndarray
    t: np.ndarray
    T: np.ndarray
    pad: int
    terminated: np.ndarray | None = None

    @property
    def last(self) -> np.ndarray:
        """True at the last step of each episode (where a snapshot is taken)."""
        nxt = np.concatenate([self.episode[:, 1:], np.full((len(self.s), 1), -1)], 1)
        return (self.episode != nxt) & (self.episode >= 0)


def concatenate_episodes(episodes, pad: int) -> Concatenated:
    """Lay the episodes of each run end to end.

    ``episodes[i]`` is episode ``i`` of every run, ``(S, R, S1, length,
    terminated)`` as :meth:`OneRun.transitions`; ``pad`` a state index past the
    states, for the padding.

    >>> S, S1 = np.array([[1, 2], [2, 0]]), np.array([[2, 3], [3, 0]])
    >>> one = (S, S1 * 0.0, S1, np.array([2, 1]), [True, True])  # an episode per run
    >>> data = concatenate_episodes([one, one], pad=4)
    >>> data.s.tolist(), data.T.tolist()
    ([[1, 2, 1, 2], [2, 2, 4, 4]], [[2, 2], [1, 1]])
    """
    runs = len(episodes[0][3])
    T = np.stack([np.asarray(e[3]) for e in episodes], axis=1)  # (runs, episodes)
    start = np.cumsum(T, axis=1) - T
    K = int(T.sum(axis=1).max())
    s, s1 = np.full((runs, K), pad), np.full((runs, K), pad)
    r, t = np.zeros((runs, K)), np.zeros((runs, K), dtype=int)
    episode = np.full((runs, K), -1)
    for i, (S, R, S1, length, _) in enumerate(episodes):
        step, run = np.nonzero(np.arange(len(S))[:, None] < length)
        col = start[run, i] + step
        s[run, col], s1[run, col], r[run, col] = (
            S[step, run],
            S1[step, run],
            R[step, run],
        )
        episode[run, col], t[run, col] = i, step
    terminated = np.stack([np.asarray(e[4], dtype=bool) for e in episodes], axis=1)
    return Concatenated(s, s1, r, episode, t, T, pad, terminated)
