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

The learner's ``V`` is (runs, S). ``episode()`` yields, for each time step, flat
indices into ``V.ravel()``: ``(s, r, s1, ended)`` with ``ended`` the entries of the
states entered at termination (``None`` if none), scalars for one run and arrays
over the runs still in their episode (a prefix of the runs, shrinking as they end).
``arrays()`` gives the whole episode of every run as (T, runs) arrays, for Monte
Carlo; ``OneRun.steps()`` the transitions themselves. ``cut`` counts the episodes
truncated at ``max_steps`` (for :func:`rlnotes.learn.loop.warn_truncated`).
"""

from __future__ import annotations

from collections import deque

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

    def episode(self, first: bool):
        """Yield ``(s, r, s1, ended)`` for each step (indices into ``V.ravel()``)."""
        for s, _, r, s1, terminated, _ in self.steps(first):
            s1 = int(s1)
            yield int(s), r, s1, s1 if terminated else None

    def arrays(self, first: bool):
        """``states``, ``rewards`` (T, 1), ``ok`` (T, 1): the steps with a return
        (all, if the episode terminated), ``last`` (1,): the state it ended in."""
        steps = list(self.steps(first))
        states = np.array([[int(x.s)] for x in steps])
        rewards = np.array([[x.r] for x in steps])
        ok = np.full(states.shape, steps[-1].terminated)
        return states, rewards, ok, np.array([int(steps[-1].s1)])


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

    def episode(self, first: bool):
        """Yield ``(s, r, s1, ended)`` for each step, arrays over the live runs."""
        S, R, S1, length, terminated = self._next()
        order = np.argsort(-length, kind="stable")  # the live runs are a prefix
        offset = order * self.n_states
        S, R, S1 = S[:, order] + offset, R[:, order], S1[:, order] + offset
        length, terminated = length[order], terminated[order]
        count = (length[None, :] > np.arange(len(S) + 1)[:, None]).sum(axis=1)
        for t in range(len(S)):
            c, c1 = count[t], count[t + 1]
            ended = None
            if c1 < c and terminated[c1:c].any():
                ended = S1[t, c1:c][terminated[c1:c]]
            yield S[t, :c], R[t, :c], S1[t, :c], ended
