"""Sutton & Barto's Figures 7.2, 12.3 and 12.6 on the 19-state walk (book chapter 9).

Each averages the RMS error of the first ten episodes over 100 runs, for a grid of
step sizes and of ``n`` or ``lambda``; every setting sees the same walks
(:func:`rlnotes.learn.traces.walk_episodes`, concatenated run by run), and all settings
are updated at once by :func:`rlnotes.learn.traces.n_step_sweep`,
:func:`rlnotes.learn.traces.lambda_return_runs` or
:func:`rlnotes.learn.traces.td_lambda_runs`.
"""

from __future__ import annotations

import numpy as np

from .. import _checks
from ..learn.traces import (
    concatenate,
    lambda_return_runs,
    n_step_sweep,
    td_lambda_runs,
    walk_episodes,
)

__all__ = [
    "ALPHAS",
    "LAMBDAS",
    "TRUE_19",
    "figure_12_3",
    "figure_12_6",
    "figure_7_2_sweep",
]

TRUE_19 = np.arange(1, 20) / 10 - 1  # S&B Example 7.1: v(i) = i / 10 - 1


def _grid(method, params, alphas, runs: int, episodes: int, seed: int, **kw):
    """RMS error over the 19 states and the first episodes: (mean, standard error)
    over runs, for each parameter (rows) and step size (columns)."""
    runs = _checks.positive_int("runs", runs)
    episodes = _checks.positive_int("episodes", episodes)
    rng = np.random.default_rng(seed)
    data = concatenate([walk_episodes(runs, 19, rng) for _ in range(episodes)])
    params = np.asarray(params, dtype=float)
    alphas = np.asarray(alphas, dtype=float)
    if alphas.ndim == 1:
        alphas = np.tile(alphas, (len(params), 1))
    if alphas.ndim != 2 or alphas.shape[0] != len(params):
        raise ValueError("alphas must be one list, or one list per parameter")
    H = method(data, np.repeat(params, alphas.shape[1]), alphas.ravel(), **kw)
    with np.errstate(over="ignore", invalid="ignore"):
        error = H[..., 1:20] - TRUE_19
        rms = np.sqrt((error**2).mean(axis=-1)).mean(axis=-1)  # (settings, runs)
    rms[~np.isfinite(rms)] = np.inf  # diverged
    per_run = rms.reshape(len(params), alphas.shape[1], runs)
    with np.errstate(invalid="ignore"):
        se = (
            per_run.std(axis=2, ddof=1) / np.sqrt(runs)
            if runs > 1
            else 0 * per_run[..., 0]
        )
    return per_run.mean(axis=2), np.where(np.isfinite(se), se, np.inf)


def figure_7_2_sweep(
    ns=(1, 2, 4, 8, 16, 32, 64, 128, 256, 512),
    alphas=(0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0),
    runs: int = 100,
    episodes: int = 10,
    seed: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """S&B Figure 7.2 in one sweep: (mean, standard error) of the RMS error.

    RMS error over the 19 states and the first ``episodes`` episodes, averaged
    over ``runs``, for each ``n`` (rows) and ``alpha`` (columns); every setting sees
    the same walks (sampled from ``seed``), from ``V = 0``. Computed with
    :func:`rlnotes.learn.traces.n_step_sweep` for all (n, alpha) at once.
    """
    return _grid(n_step_sweep, ns, alphas, runs, episodes, seed)


LAMBDAS = (0.0, 0.4, 0.8, 0.9, 0.95, 0.975, 0.99, 1.0)  # S&B Figures 12.3, 12.6
ALPHAS = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0)


def figure_12_3(
    lams=LAMBDAS,
    alphas=ALPHAS,
    runs: int = 100,
    episodes: int = 10,
    seed: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """S&B Figure 12.3: the offline lambda-return algorithm on the 19-state walk.

    (mean, standard error over runs) of the RMS error over the 19 states and the
    first ``episodes`` episodes, for each lambda (rows) and alpha (columns);
    ``alphas`` is one list or one list per lambda.

    Examples
    --------
    >>> rms, se = figure_12_3(runs=10)
    >>> rms.shape, bool(rms.min() < rms[0].min())  # an intermediate lambda wins
    ((8, 10), True)
    """
    return _grid(lambda_return_runs, lams, alphas, runs, episodes, seed)


def figure_12_6(
    lams=LAMBDAS,
    alphas=ALPHAS,
    runs: int = 100,
    episodes: int = 10,
    seed: int = 0,
    traces: str = "accumulating",
) -> tuple[np.ndarray, np.ndarray]:
    """S&B Figure 12.6: online TD(lambda) on the 19-state walk (``traces`` as in
    :func:`rlnotes.learn.traces.td_lambda_runs`; the book's figure uses accumulating
    traces).

    Result and arguments as :func:`figure_12_3`, on the same walks for a seed.
    """
    return _grid(td_lambda_runs, lams, alphas, runs, episodes, seed, traces=traces)
