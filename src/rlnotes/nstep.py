"""S&B Figure 7.2 vectorised over runs: n-step TD on the 19-state random walk.

:func:`rlnotes.td.n_step_td_prediction` plays one environment, one episode at a
time; Figure 7.2 needs ten values of n, many step sizes and 100 runs. Here the
walks of all runs are sampled at once (:func:`walk_episodes`) and the n-step
updates are applied to all runs together (:func:`n_step_td_runs`). The online
algorithm updates the states in the order ``tau = 0, 1, ...``, each target using
``V`` after the earlier updates, so processing ``tau`` in order is exact; the tests
check it against :func:`~rlnotes.td.n_step_td_prediction` on the same episodes.
"""

from __future__ import annotations

import numpy as np

from . import _checks

__all__ = ["figure_7_2", "n_step_td_runs", "walk_episodes"]


def walk_episodes(runs: int, n_states: int = 19, seed=None) -> np.ndarray:
    """One episode of the random walk per run, as a (runs, T_max + 1) array.

    States ``0 .. n_states + 1`` as :func:`rlnotes.examples.random_walk_chain`,
    starting in the middle; each step goes left or right with probability 1/2.
    After an episode has ended its row repeats the terminal state.
    """
    runs = _checks.positive_int("runs", runs, allow_zero=False)
    n = _checks.positive_int("n_states", n_states, allow_zero=False)
    rng = np.random.default_rng(seed)
    s = np.full(runs, (n + 1) // 2)
    path = [s.copy()]
    while True:
        live = (s > 0) & (s < n + 1)
        if not live.any():
            return np.array(path).T
        s = s + np.where(live, 2 * rng.integers(2, size=runs) - 1, 0)
        path.append(s.copy())


def n_step_td_runs(
    episodes: list[np.ndarray],
    n: int,
    alpha,
    gamma: float = 1.0,
    V0: float = 0.0,
    left_reward: float = -1.0,
    right_reward: float = 1.0,
    history: bool = False,
) -> np.ndarray:
    """n-step TD (S&B 7.1) on walk episodes of many runs at once.

    ``episodes`` is a list of arrays from :func:`walk_episodes` (episode ``i`` of
    every run); the estimates ``V`` (runs, S) start at the number ``V0`` and carry
    over from one episode to the next. ``alpha`` is a number or one per run.
    Entering the left end pays ``left_reward``, the right end ``right_reward``.
    Returns the final (runs, S) estimates, or with ``history`` the
    (episodes, runs, S) estimates after each episode.
    """
    n = _checks.positive_int("n", n, allow_zero=False)
    alpha = _checks.real_array("alpha", alpha)
    if np.any(alpha <= 0) or np.any(alpha > 1):
        raise ValueError("alpha must be in (0, 1]")
    gamma = _checks.gamma_value(gamma)
    if len(episodes) == 0:
        raise ValueError("episodes is empty")
    V0 = float(_checks.real_array("V0", V0, ()))
    S = int(max(path.max() for path in episodes)) + 1
    V = np.full((episodes[0].shape[0], S), V0)
    H = []
    for path in episodes:
        runs, length = path.shape
        end = S - 1
        terminal = (path == 0) | (path == end)
        T = np.argmax(terminal, axis=1)  # steps until the end (first terminal index)
        reward = np.zeros((runs, length - 1 + n))
        reward[:, : length - 1] = np.where(
            path[:, 1:] == 0, left_reward, np.where(path[:, 1:] == end, right_reward, 0)
        ) * (np.arange(1, length)[None, :] <= T[:, None])
        powers = gamma ** np.arange(n)
        if gamma == 1.0:  # window sums from prefix sums
            D = np.concatenate([np.zeros((runs, 1)), np.cumsum(reward, axis=1)], axis=1)
        rows = np.arange(runs)
        padded = np.concatenate([path, np.repeat(path[:, -1:], n, axis=1)], axis=1)
        for tau in range(int(T.max())):
            active = tau < T
            if gamma == 1.0:
                G = D[:, tau + n] - D[:, tau]
            else:
                G = reward[:, tau : tau + n] @ powers
            boot = tau + n < T
            s_boot = padded[:, tau + n]
            G = G + np.where(boot, gamma**n * V[rows, s_boot], 0.0)
            s = path[:, tau]
            V[rows, s] += np.where(active, alpha * (G - V[rows, s]), 0.0)
        V[:, [0, end]] = 0.0
        H.append(V.copy())
    return np.array(H) if history else V


def figure_7_2(
    ns=(1, 2, 4, 8, 16, 32, 64, 128, 256, 512),
    alphas=(0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
    runs: int = 100,
    episodes: int = 10,
    seed: int = 0,
) -> np.ndarray:
    """S&B Figure 7.2: RMS error over the 19 states and the first ``episodes``
    episodes, averaged over ``runs``, for each ``n`` (rows) and ``alpha`` (columns).

    Every (n, alpha) sees the same walks (sampled once from ``seed``), from
    ``V = 0``; the true values are ``i / 10 - 1``.
    """
    rng = np.random.default_rng(seed)
    walks = [walk_episodes(runs, 19, rng) for _ in range(episodes)]
    k = len(alphas)
    tiled = [np.tile(path, (k, 1)) for path in walks]  # every alpha, the same walks
    alpha = np.repeat(np.asarray(alphas, dtype=float), runs)
    true = np.arange(1, 20) / 10 - 1
    out = np.empty((len(ns), k))
    for i, n in enumerate(ns):
        H = n_step_td_runs(tiled, n, alpha, history=True)[:, :, 1:20]
        rms = np.sqrt(((H - true) ** 2).mean(axis=2)).mean(axis=0)  # per run
        out[i] = rms.reshape(k, runs).mean(axis=1)
    return out
