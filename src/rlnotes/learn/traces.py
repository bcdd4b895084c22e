"""n-step TD, the lambda-return and TD(lambda) on the 19-state walk, over many runs.

Sutton & Barto's Figures 7.2, 12.3 and 12.6 average the RMS error of the first ten
episodes over 100 runs, for a grid of step sizes and of ``n`` or ``lambda``
(:mod:`rlnotes.experiments.traces` draws them). Every (parameter, step size, run)
is a row of one array and all rows are updated together by the TD core of
:mod:`rlnotes.learn.td` (:func:`rlnotes.learn.td.n_step_updates`,
:func:`rlnotes.learn.td.trace_updates`), whose one-setting case the prediction
functions there are. The episodes of a run are concatenated (:func:`concatenate`),
so one loop over time serves all rows however long their walks are. The offline
lambda-return algorithm (:func:`lambda_return_runs`, the forward view) is here only.

:func:`episode_traces` records SARSA(lambda)'s eligibility traces at the end of
one episode, for drawing them on a grid.
"""

from __future__ import annotations

import numpy as np

from .. import _checks
from ._episodes import Concatenated, concatenate_episodes
from .agents import state_key
from .td import n_step_updates, trace_updates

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


def concatenate(
    walks: list[np.ndarray], left_reward: float = -1.0, right_reward: float = 1.0
) -> Concatenated:
    """Concatenate the episodes of :func:`walk_episodes`, run by run.

    ``walks[i]`` is episode ``i`` of every run, a (runs, L + 1) array of states
    ``0 .. n + 1``; entering ``0`` pays ``left_reward``, entering ``n + 1``
    ``right_reward``. The result is a
    :class:`rlnotes.learn._episodes.Concatenated` (padding ``n + 2``), as the
    prediction functions of :mod:`rlnotes.learn.td` build from their episodes.
    """
    if len(walks) == 0:
        raise ValueError("walks is empty")
    runs = walks[0].shape[0]
    if any(w.ndim != 2 or w.shape[0] != runs for w in walks):
        raise ValueError("every walk must be a (runs, length) array, same runs")
    end = int(max(w.max() for w in walks))
    episodes = []
    for w in walks:
        S, S1 = w[:, :-1].T, w[:, 1:].T
        R = np.where(S1 == 0, left_reward, 0.0) + np.where(S1 == end, right_reward, 0.0)
        length = np.argmax((w == 0) | (w == end), axis=1)
        episodes.append((S, R, S1, length, np.ones(runs, dtype=bool)))
    return concatenate_episodes(episodes, end + 1)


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


def n_step_sweep(data: Concatenated, n, alpha) -> np.ndarray:
    """n-step TD (S&B 7.1, gamma 1, ``V = 0`` at first) for many settings at once.

    Setting ``g`` replays every run of ``data`` with ``n[g]`` and ``alpha[g]`` (a
    number applies to all settings), with :func:`rlnotes.learn.td.n_step_updates`,
    the code of :func:`rlnotes.learn.td.n_step_td_prediction`. Returns the
    (settings, runs, episodes, S) estimates after each episode; S counts the walk's
    states, ends included.
    """
    n = np.atleast_1d(_checks.real_array("n", n))
    if np.any(n < 1) or np.any(n != np.round(n)):
        raise ValueError("n must be a positive integer (or an array of them)")
    n, alpha = _pair("n", n, 1, np.inf, alpha)
    V, H = _start(data, len(alpha))
    n_step_updates(data, n.astype(int), alpha, 1.0, V, H)
    return H[..., : data.pad]


def td_lambda_runs(data: Concatenated, lam, alpha, traces: str = "accumulating"):
    """Online TD(lambda), the backward view (S&B 12.2), for many settings at once.

    :func:`rlnotes.learn.td.td_lambda_prediction`'s code
    (:func:`rlnotes.learn.td.trace_updates`) with gamma 1 and ``V = 0`` at first:
    each step ``delta = R + V(S') - V(S)``, the trace of ``S`` is incremented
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
    V, H = _start(data, len(alpha))
    trace_updates(data, lam, alpha, 1.0, traces == "accumulating", V, H)
    return H[..., : data.pad]


def _start(data: Concatenated, settings: int) -> tuple[np.ndarray, np.ndarray]:
    """``V = 0`` (settings, runs, pad + 2) and the history it fills, as
    :func:`rlnotes.learn.td.n_step_updates` takes them."""
    runs, episodes = data.T.shape
    return np.zeros((settings, runs, data.pad + 2)), np.zeros(
        (settings, runs, episodes, data.pad + 2)
    )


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
