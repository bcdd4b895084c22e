"""Batch updating (Sutton & Barto 2018, section 6.3, Example 6.4, Figure 6.2).

A fixed batch of episodes is presented again and again; the increments of every
transition are summed over the whole batch and applied once per sweep, until the
estimate stops changing. Batch TD(0) then converges to the *certainty-equivalence*
estimate: the exact values of the maximum-likelihood MRP of the batch (estimated
``P(s'|s)`` and ``R(s)`` from counts). Batch Monte Carlo converges to the sample
means of the returns observed after each state. We have the model, so both limits
are also computed exactly (:func:`certainty_equivalence`, :func:`sample_means`).

Episodes are sequences of transitions with attributes ``s``, ``r``, ``s1`` and
``terminated`` (the :class:`rlnotes.learn.loop.Transition` of
:func:`rlnotes.learn.loop.rollout`), states ``0 .. n_states - 1``. A terminal transition
does not bootstrap.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .. import _checks
from ..mdp.models import MRP, SWEEP_LIMIT
from .mc import visit_returns

__all__ = [
    "batch_mc",
    "batch_td0",
    "certainty_equivalence",
    "random_walk_batches",
    "sample_means",
]


def _transitions(episodes, n_states: int):
    """Flat arrays ``s, r, s1, terminated`` and the episode boundaries."""
    if isinstance(episodes, str) or not isinstance(episodes, Sequence):
        raise TypeError("episodes must be a sequence of episodes (lists of steps)")
    if len(episodes) == 0:
        raise ValueError("episodes is empty; a batch needs at least one episode")
    n_states = _checks.positive_int("n_states", n_states)
    s, r, s1, done, lengths = [], [], [], [], []
    for k, episode in enumerate(episodes):
        if len(episode) == 0:
            raise ValueError(f"episode {k} has no transitions")
        for step in episode:
            try:
                s.append(int(step.s))
                s1.append(int(step.s1))
                r.append(float(step.r))
                done.append(bool(step.terminated))
            except AttributeError:
                raise TypeError(
                    f"episode {k} holds {step!r}; expected transitions with "
                    "s, r, s1 and terminated (rlnotes.learn.loop.Transition)"
                ) from None
        lengths.append(len(episode))
    s, s1 = np.array(s), np.array(s1)
    bad = (s < 0) | (s >= n_states) | (s1 < 0) | (s1 >= n_states)
    if bad.any():
        raise ValueError(f"states must be in 0 .. {n_states - 1}")
    return s, np.array(r), s1, np.array(done), np.array(lengths), n_states


def _initial(V0, n_states: int) -> np.ndarray:
    if np.ndim(V0) == 0:
        return np.full(n_states, float(_checks.real_array("V0", V0)))
    return _checks.real_array("V0", V0, (n_states,)).copy()


def _setup(episodes, n_states, alpha, gamma, V0):
    """What batch TD(0) and batch MC both start from: the checked batch and
    parameters, and ``V0`` with the terminal states entered set to 0."""
    s, r, s1, done, lengths, n = _transitions(episodes, n_states)
    alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    gamma = _checks.gamma_value(gamma)
    V = _initial(V0, n)
    V[s1[done]] = 0.0
    return (s, r, s1, done, lengths, n), alpha, gamma, V


def _iterate(increment, V, theta, alpha) -> np.ndarray:
    """Apply ``V += increment(V)`` until the largest increment is below theta."""
    theta = _checks.positive_real("theta", theta)
    for _ in range(SWEEP_LIMIT):
        dV = increment(V)
        V += dV
        change = np.abs(dV).max()
        if not np.isfinite(change) or change > 1e12:
            raise ValueError(
                f"batch updating diverged with alpha={alpha:g}; alpha times the "
                "number of visits of a state must stay below 1"
            )
        if change < theta:
            return V
    raise ValueError(f"batch updating did not converge in {SWEEP_LIMIT} sweeps")


def _mc_targets(s, r, done, lengths, gamma, first_visit):
    """The return after each usable visit (:func:`rlnotes.learn.mc.visit_returns`, one
    episode a column); truncated episodes have no returns."""
    start = np.cumsum(lengths) - lengths
    column = np.repeat(np.arange(len(lengths)), lengths)
    t = np.arange(len(s)) - start[column]
    shape = (int(lengths.max()), len(lengths))
    keys, rewards, ok = np.zeros(shape, int), np.zeros(shape), np.zeros(shape, bool)
    keys[t, column], rewards[t, column] = s, r
    ok[t, column] = done[start + lengths - 1][column]
    _, states, G, _ = visit_returns(keys, rewards, ok, gamma, first_visit)
    return states, G


def batch_td0(
    episodes,
    n_states: int,
    alpha: float = 0.001,
    gamma: float = 1.0,
    V0=0.0,
    theta: float = 1e-10,
) -> np.ndarray:
    """Batch TD(0): ``V += alpha sum_t [R_{t+1} + gamma V(S_{t+1}) - V(S_t)]``.

    The sums run over every transition of the batch with ``V`` held fixed, one
    update per sweep, until the largest change is below ``theta``. The limit is
    :func:`certainty_equivalence`. S&B use ``alpha = 0.001``; the sweeps converge
    when ``alpha`` times the visits of every state is below 1.
    """
    (s, r, s1, done, _, n), alpha, gamma, V = _setup(
        episodes, n_states, alpha, gamma, V0
    )
    live = (~done).astype(float)

    def increment(V):
        delta = r + gamma * V[s1] * live - V[s]
        return alpha * np.bincount(s, delta, minlength=n)

    return _iterate(increment, V, theta, alpha)


def batch_mc(
    episodes,
    n_states: int,
    alpha: float = 0.001,
    gamma: float = 1.0,
    V0=0.0,
    theta: float = 1e-10,
    first_visit: bool = False,
) -> np.ndarray:
    """Batch constant-alpha Monte Carlo: ``V += alpha sum_t [G_t - V(S_t)]``.

    Every visit by default (``first_visit=True``: the first visit in each episode);
    truncated episodes have no returns and are left out. The limit is
    :func:`sample_means`.
    """
    (s, r, _, done, lengths, n), alpha, gamma, V = _setup(
        episodes, n_states, alpha, gamma, V0
    )
    states, G = _mc_targets(s, r, done, lengths, gamma, first_visit)

    def increment(V):
        return alpha * np.bincount(states, G - V[states], minlength=n)

    return _iterate(increment, V, theta, alpha)


def _counts(s, r, s1, done, lengths, n, gamma, first_visit=False):
    """The sufficient statistics of a batch, which add up over episodes."""
    counts = np.zeros((n, n))
    np.add.at(counts, (s, s1), 1.0)
    states, G = _mc_targets(s, r, done, lengths, gamma, first_visit)
    seen = np.zeros(n, dtype=bool)
    seen[s] = seen[s1] = True
    ended = np.zeros(n, dtype=bool)
    ended[s1[done]] = True
    return {
        "counts": counts,  # N(s, s')
        "rewards": np.bincount(s, r, minlength=n),  # sum of rewards leaving s
        "visits": np.bincount(states, minlength=n).astype(float),  # returns of s
        "returns": np.bincount(states, G, minlength=n),  # their sum
        "seen": seen,
        "ended": ended,
    }


def _means(stats, V0) -> np.ndarray:
    V = np.array(V0, dtype=float)
    with_return = stats["visits"] > 0
    V[with_return] = stats["returns"][with_return] / stats["visits"][with_return]
    V[stats["ended"]] = 0.0
    return V


def _ce(stats, gamma, V0) -> np.ndarray:
    counts, ended = stats["counts"], stats["ended"]
    n = len(ended)
    left = counts.sum(axis=1)
    source = left > 0
    if np.any(source & ended):
        state = int(np.flatnonzero(source & ended)[0])
        raise ValueError(
            f"state {state} ends some episodes and is left in others; "
            "a batch must treat terminal states the same in every episode"
        )
    P = np.zeros((n, n))
    P[source] = counts[source] / left[source, None]
    P[~source, ~source] = 1.0
    R = np.zeros(n)
    R[source] = stats["rewards"][source] / left[source]
    V = MRP(P, R, gamma).values()
    unseen = ~stats["seen"]
    V[unseen] = np.asarray(V0, dtype=float)[unseen]
    return V


def sample_means(
    episodes, n_states: int, gamma: float = 1.0, V0=0.0, first_visit: bool = False
) -> np.ndarray:
    """The mean return observed after each state (batch MC's limit), exactly.

    States without a return keep ``V0``; terminal states entered get 0.
    """
    *arrays, n = _transitions(episodes, n_states)
    gamma = _checks.gamma_value(gamma)
    return _means(_counts(*arrays, n, gamma, first_visit), _initial(V0, n))


def certainty_equivalence(
    episodes, n_states: int, gamma: float = 1.0, V0=0.0
) -> np.ndarray:
    """The values of the batch's maximum-likelihood MRP (batch TD(0)'s limit).

    ``P(s'|s) = N(s, s') / N(s)`` and ``R(s)`` the mean reward on leaving ``s``,
    from the counts of the batch; states entered at termination, and states never
    left, are absorbing with reward 0. Solved exactly by :meth:`rlnotes.MRP.values`.
    States never visited keep ``V0``.
    """
    *arrays, n = _transitions(episodes, n_states)
    gamma = _checks.gamma_value(gamma)
    return _ce(_counts(*arrays, n, gamma), gamma, _initial(V0, n))


def random_walk_batches(
    runs: int = 100, episodes: int = 100, seed: int = 0
) -> dict[str, np.ndarray]:
    """S&B Figure 6.2: RMS error of batch TD(0) and batch MC on the random walk.

    For each run, episodes of the uniform random policy on Example 6.2's walk
    (:func:`rlnotes.envs.examples.random_walk`, from C) are added to the batch one at a
    time, and after each the two batch estimates are computed at their limits,
    exactly, from ``V0 = 0.5``. The ``runs`` walks are simulated side by side by
    numpy from one generator ``default_rng(seed)`` and the batch statistics kept
    as count arrays: after each episode the certainty-equivalence values (batch
    TD(0)'s limit) come from one stacked 5 x 5 solve, the every-visit sample means
    (batch MC's limit) from a division. Returns ``{"TD": rms, "MC": rms}`` (RMS
    error over A..E averaged over runs, one per episode), ``"V_TD"``, ``"V_MC"``
    (runs, 7) after the last episode, and ``"walks"``: for each run, its episodes
    as state sequences (0 = L, 6 = R), so that the numbers can be checked against
    :func:`certainty_equivalence` and :func:`sample_means`.
    """
    runs = _checks.positive_int("runs", runs)
    episodes = _checks.positive_int("episodes", episodes)
    rng = np.random.default_rng(seed)
    true = np.arange(1, 6) / 6
    counts = np.zeros((runs, 7, 7))  # N(s, s') over the batch
    visits, wins = np.zeros((runs, 7)), np.zeros((runs, 7))  # returns of each state
    error = {"TD": np.zeros(episodes), "MC": np.zeros(episodes)}
    walks: list[list[list[int]]] = [[] for _ in range(runs)]
    eye, rows = np.eye(5), np.arange(runs)
    for i in range(episodes):
        s = np.full(runs, 3)
        path = [s.copy()]
        while True:
            live = (s > 0) & (s < 6)
            if not live.any():
                break
            s1 = np.where(live, s + 2 * rng.integers(0, 2, runs) - 1, s)
            np.add.at(counts, (rows[live], s[live], s1[live]), 1.0)
            s = s1
            path.append(s.copy())
        path = np.array(path)  # (steps + 1, runs); ends repeat after absorption
        won = (s == 6).astype(float)
        for k in range(runs):
            seq = path[:, k]
            end = int(np.argmax((seq == 0) | (seq == 6)))
            walks[k].append(seq[: end + 1].tolist())
            visits[k] += np.bincount(seq[:end], minlength=7)
            wins[k] += won[k] * np.bincount(seq[:end], minlength=7)
        seen = visits[:, 1:6] > 0
        V_mc = np.where(seen, wins[:, 1:6] / np.maximum(visits[:, 1:6], 1), 0.5)
        left = counts[:, 1:6].sum(axis=2)  # every visit of an inner state leaves it
        P = counts[:, 1:6, 1:6] / np.maximum(left, 1)[:, :, None]
        R = counts[:, 1:6, 6] / np.maximum(left, 1)  # +1 for entering R
        V_td = np.linalg.solve(eye - P, R[:, :, None])[:, :, 0]
        V_td = np.where(seen, V_td, 0.5)
        for name, V in (("TD", V_td), ("MC", V_mc)):
            error[name][i] = np.sqrt(((V - true) ** 2).mean(axis=1)).mean()
    pad = np.zeros((runs, 1))
    return {
        **error,
        "V_TD": np.hstack([pad, V_td, pad]),
        "V_MC": np.hstack([pad, V_mc, pad]),
        "walks": walks,
    }
