"""n-step TD, the lambda-return and TD(lambda) on the 19-state walk, over many runs.

Sutton & Barto's Figures 7.2, 12.3 and 12.6 average the RMS error of the first ten
episodes over 100 runs, for a grid of step sizes and of ``n`` or ``lambda``
(:mod:`rlnotes.experiments.traces` draws them). The scalar functions of
:mod:`rlnotes.learn.td` play one episode at a time; here every (parameter, step size,
run) is a row of one array and all rows are updated together. The episodes of a
run are concatenated (:func:`concatenate`), so one loop over time serves all rows
however long their walks are; the updates are those of the online algorithms in
the same order, and the tests check them against
:func:`rlnotes.learn.td.n_step_td_prediction` and
:func:`rlnotes.learn.td.td_lambda_prediction` on the same walks.

:func:`episode_traces` records SARSA(lambda)'s eligibility traces at the end of
one episode, for drawing them on a grid.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from .agents import state_key

__all__ = [
    "Concatenated",
    "concatenate",
    "episode_traces",
    "lambda_return_runs",
    "n_step_sweep",
    "walk_episodes",
    "td_lambda_runs",
]


def walk_episodes(runs: int, n_states: int = 19, seed=None) -> np.ndarray:
    """One episode of the random walk per run, as a (runs, T_max + 1) array.

    States ``0 .. n_states + 1`` as :func:`rlnotes.envs.examples.random_walk_chain`,
    starting in the middle; each step goes left or right with probability 1/2.
    After an episode has ended its row repeats the terminal state.
    """
    runs = _checks.positive_int("runs", runs)
    n = _checks.positive_int("n_states", n_states)
    rng = np.random.default_rng(seed)
    s = np.full(runs, (n + 1) // 2)
    path = [s.copy()]
    while True:
        live = (s > 0) & (s < n + 1)
        if not live.any():
            return np.array(path).T
        s = s + np.where(live, 2 * rng.integers(2, size=runs) - 1, 0)
        path.append(s.copy())


@dataclass(frozen=True)
class Concatenated:
    """The transitions of each run's episodes, one after the other.

    ``s``, ``s1``, ``r`` are (runs, K) arrays, K the longest run's total number of
    steps; ``episode`` the episode each step belongs to and ``t`` its time in that
    episode, ``T`` (runs, episodes) the episode lengths. Steps after a run's last
    episode are padding: ``s = s1 = pad`` (a state index past the walk's states)
    and ``r = 0``, so an update there changes nothing that is read.
    """

    s: np.ndarray
    s1: np.ndarray
    r: np.ndarray
    episode: np.ndarray
    t: np.ndarray
    T: np.ndarray
    pad: int

    @property
    def last(self) -> np.ndarray:
        """True at the last step of each episode (where a snapshot is taken)."""
        nxt = np.concatenate([self.episode[:, 1:], np.full((len(self.s), 1), -1)], 1)
        return (self.episode != nxt) & (self.episode >= 0)


def concatenate(
    walks: list[np.ndarray], left_reward: float = -1.0, right_reward: float = 1.0
) -> Concatenated:
    """Concatenate the episodes of :func:`walk_episodes`, run by run.

    ``walks[i]`` is episode ``i`` of every run, a (runs, L + 1) array of states
    ``0 .. n + 1``; entering ``0`` pays ``left_reward``, entering ``n + 1``
    ``right_reward``.
    """
    if len(walks) == 0:
        raise ValueError("walks is empty")
    runs = walks[0].shape[0]
    if any(w.ndim != 2 or w.shape[0] != runs for w in walks):
        raise ValueError("every walk must be a (runs, length) array, same runs")
    end = int(max(w.max() for w in walks))
    pad = end + 1
    T = np.array([np.argmax((w == 0) | (w == end), axis=1) for w in walks]).T
    K = int(T.sum(axis=1).max())
    s = np.full((runs, K), pad)
    s1 = np.full((runs, K), pad)
    episode = np.full((runs, K), -1)
    t = np.zeros((runs, K), dtype=int)
    for i in range(runs):
        pieces = [w[i, : T[i, e] + 1] for e, w in enumerate(walks)]
        k = int(T[i].sum())
        s[i, :k] = np.concatenate([p[:-1] for p in pieces])
        s1[i, :k] = np.concatenate([p[1:] for p in pieces])
        episode[i, :k] = np.repeat(np.arange(len(walks)), T[i])
        t[i, :k] = np.concatenate([np.arange(n) for n in T[i]])
    r = np.where(s1 == 0, left_reward, 0.0) + np.where(s1 == end, right_reward, 0.0)
    return Concatenated(s, s1, r, episode, t, T, pad)


def _params(name: str, values, low: float, high: float) -> np.ndarray:
    """A number or a 1-D array of numbers in [low, high], as a float array."""
    values = np.atleast_1d(_checks.real_array(name, values)).astype(float)
    if values.ndim != 1:
        raise ValueError(f"{name} must be a number or a 1-D array")
    if np.any(values < low) or np.any(values > high):
        raise ValueError(f"{name} must be in [{low}, {high}]")
    return values


def _pair(name: str, values, low, high, alpha) -> tuple[np.ndarray, np.ndarray]:
    values = _params(name, values, low, high)
    alpha = _params("alpha", alpha, 0.0, 1.0)
    try:
        values, alpha = np.broadcast_arrays(values, alpha)
    except ValueError:
        raise ValueError(f"{name} and alpha must have the same length") from None
    return values.copy(), alpha.copy()


class _Recorder:
    """The estimates after each episode: ``H[g, run, episode]`` (g: a setting)."""

    def __init__(self, data: Concatenated, settings: int):
        runs, episodes = data.T.shape
        self.H = np.zeros((settings, runs, episodes, data.pad + 1))
        self.last = data.last.T  # (K, runs)
        self.episode = data.episode.T

    def __call__(self, V: np.ndarray, k: int) -> None:
        done = np.flatnonzero(self.last[k])
        if done.size:
            self.H[:, done, self.episode[k, done]] = V[:, done]

    def result(self, pad: int) -> np.ndarray:
        return self.H[..., :pad]


def n_step_sweep(data: Concatenated, n, alpha) -> np.ndarray:
    """n-step TD (S&B 7.1, gamma 1, ``V = 0`` at first) for many settings at once.

    Setting ``g`` replays every run of ``data`` with ``n[g]`` and ``alpha[g]`` (a
    number applies to all settings). Returns the (settings, runs, episodes, S)
    estimates after each episode; S counts the walk's states, ends included.
    """
    n = np.atleast_1d(_checks.real_array("n", n))
    if np.any(n < 1) or np.any(n != np.round(n)):
        raise ValueError("n must be a positive integer (or an array of them)")
    n, alpha = _pair("n", n, 1, np.inf, alpha)
    n = n.astype(int)[:, None]
    alpha = alpha[:, None]
    G_count, (runs, K) = len(alpha), data.s.shape
    S = data.pad + 1
    V = np.zeros((G_count, runs, S))
    flat = V.reshape(G_count, runs * S)
    offset = np.arange(runs) * S
    record = _Recorder(data, G_count)
    T_step = np.take_along_axis(data.T, np.maximum(data.episode, 0), axis=1).T
    t_step, e_step = data.t.T, data.episode.T
    csum = np.concatenate([np.zeros((runs, 1)), np.cumsum(data.r, 1)], axis=1).T
    s_step = data.s.T
    run = np.arange(runs)[None, :]
    row = np.arange(G_count)[:, None]
    for k in range(K):
        live = e_step[k] >= 0
        left = T_step[k] - t_step[k]  # steps to the episode's end
        ahead = np.minimum(n, left)  # rewards in the return
        G = csum[np.minimum(k + ahead, K), run] - csum[k]
        boot = live & (n < left)
        s_boot = s_step[np.minimum(k + n, K - 1), run]
        G += np.where(boot, flat[row, offset + s_boot], 0.0)
        i = offset + s_step[k]
        flat[:, i] += np.where(live, alpha * (G - flat[:, i]), 0.0)
        record(V, k)
    return record.result(data.pad)


def td_lambda_runs(data: Concatenated, lam, alpha, traces: str = "accumulating"):
    """Online TD(lambda), the backward view (S&B 12.2), for many settings at once.

    As :func:`rlnotes.learn.td.td_lambda_prediction` with gamma 1 and ``V = 0`` at
    first: each step ``delta = R + V(S') - V(S)``, the trace of ``S`` is incremented
    (``"accumulating"``) or set to 1 (``"replacing"``), ``V += alpha delta E``, and
    ``E *= lam``; traces start at 0 in each episode. Settings ``lam[g]``,
    ``alpha[g]`` and the result as in :func:`n_step_sweep`. A step size too large
    for ``lam`` makes the estimates diverge (to inf or nan), as in S&B's figure.
    """
    if traces not in ("accumulating", "replacing"):
        raise ValueError(
            f"traces must be 'accumulating' or 'replacing', got {traces!r}"
        )
    lam, alpha = _pair("lam", lam, 0.0, 1.0, alpha)
    G_count, (runs, K) = len(alpha), data.s.shape
    S = data.pad + 1
    V = np.zeros((runs, S, G_count))  # settings last: the gathers copy whole rows
    E = np.zeros((runs, S, G_count))
    record = _Recorder(data, G_count)
    run = np.arange(runs)
    s_step, s1_step, r_step = data.s.T, data.s1.T, data.r.T
    keep = ~data.last.T  # after an episode's last step its traces go to 0
    accumulate = traces == "accumulating"
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(K):
            s, s1 = s_step[k], s1_step[k]
            delta = r_step[k][:, None] + V[run, s1] - V[run, s]  # (runs, settings)
            E[run, s] = E[run, s] + 1.0 if accumulate else 1.0
            V += (alpha * delta)[:, None, :] * E
            E *= (keep[k][:, None] * lam)[:, None, :]
            record(V.transpose(2, 0, 1), k)
    return record.result(data.pad)


def lambda_return_runs(data: Concatenated, lam, alpha) -> np.ndarray:
    """The offline lambda-return algorithm (S&B 12.1, gamma 1), many settings at once.

    At the end of each episode, for ``t = 0 .. T - 1`` in order, ``V(S_t) += alpha
    (G_t^lambda - V(S_t))``. The targets ``G_t^lambda`` use the ``V`` of the
    episode's start, computed as ``V(S_t) + sum_{k >= t} lambda^(k - t) delta_k``
    with that fixed ``V``: the lambda-return's error is a discounted sum of TD
    errors. Settings and result as in :func:`td_lambda_runs`.
    """
    lam, alpha = _pair("lam", lam, 0.0, 1.0, alpha)
    G_count, (runs, K) = len(alpha), data.s.shape
    S = data.pad + 1
    episodes = data.T.shape[1]
    V = np.zeros((G_count, runs, S))
    H = np.zeros((G_count, runs, episodes, S))
    run = np.arange(runs)[:, None]
    start = np.concatenate([np.zeros((runs, 1), int), np.cumsum(data.T, 1)], 1)
    g = np.arange(G_count)[:, None, None]
    lam3 = lam[:, None]
    alpha2 = alpha[:, None]
    with np.errstate(over="ignore", invalid="ignore"):
        for e in range(episodes):
            width = int(data.T[:, e].max())
            cols = np.minimum(start[:, e][:, None] + np.arange(width), K - 1)
            inside = np.arange(width)[None, :] < data.T[:, e][:, None]
            s = np.where(inside, data.s[run, cols], data.pad)  # (runs, width)
            s1 = np.where(inside, data.s1[run, cols], data.pad)
            r = np.where(inside, data.r[run, cols], 0.0)
            delta = r + V[g, run, s1] - V[g, run, s]  # (settings, runs, width)
            target = V[g, run, s].copy()
            acc = np.zeros((G_count, runs))
            for t in range(width - 1, -1, -1):  # the errors G^lambda_t - V(S_t)
                acc = delta[:, :, t] + lam3 * acc
                target[:, :, t] += acc
            runs1 = run[:, 0]
            for t in range(width):  # then the updates in order, as S&B's algorithm
                st = s[:, t]
                V[:, runs1, st] += alpha2 * (target[:, :, t] - V[:, runs1, st])
            H[:, :, e] = V
    return H[..., : data.pad]


def episode_traces(agent, env, seed: int | None = None, max_steps: int = 10_000):
    """Run one episode of a SARSA(lambda)-style agent; return its traces at the end.

    The traces ``E(s, a)`` are those the last update used (the last pair marked,
    not yet decayed), as a dict state -> array over actions: the credit each
    visited pair got for the final reward. The agent learns as usual and clears
    its traces itself. Also returns the number of steps.
    """
    for name in ("E", "trace", "learn", "predict"):
        if not hasattr(agent, name):
            raise TypeError(f"agent must be a SarsaLambdaAgent; it has no {name!r}")
    max_steps = _checks.positive_int("max_steps", max_steps)
    s, _ = env.reset(seed=seed)
    for step in range(1, max_steps + 1):
        a = agent.predict(s)
        s1, r, terminated, truncated, _ = env.step(a)
        if terminated or truncated or step == max_steps:
            E = {k: e.copy() for k, e in agent.E.items()}
            row = E.setdefault(state_key(s), np.zeros(agent.n_actions))
            row[a] = row[a] + 1.0 if agent.trace == "accumulating" else 1.0
            agent.learn(s, a, float(r), s1, bool(terminated))
            if not terminated:
                agent.end_episode()
            return E, step
        agent.learn(s, a, float(r), s1, False)
        s = s1
    raise AssertionError("unreachable")
