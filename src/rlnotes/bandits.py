"""The k-armed bandit testbed (Sutton & Barto 2018, chapter 2), vectorised over runs.

A *testbed* is a batch of independent bandit problems: ``q_star[run, a]`` is the true
value of arm ``a`` in problem ``run``, drawn from N(0, 1) (S&B section 2.3); pulling
arm ``a`` pays a reward drawn from N(``q_star[run, a]``, 1). :func:`simulate` plays
every problem at once with one action-value method, so each step is a handful of
numpy operations on ``(runs, k)`` arrays, and returns the average reward and the
fraction of runs that chose the optimal arm at each step: the two panels of S&B's
Figures 2.2-2.4.

The action-value methods (S&B sections 2.2-2.7):

- epsilon-greedy with sample averages (``alpha=None``, step ``1 / N(a)``) or a
  constant step ``alpha``; ``epsilon`` a number or a schedule ``epsilon(t)`` of the
  step ``t = 1, 2, ...`` (GLIE: e.g. ``lambda t: 1 / t``);
- optimistic initial values ``Q1`` (Figure 2.3: ``Q1 = 5``, ``alpha = 0.1``,
  greedy);
- upper-confidence-bound selection ``argmax Q + c sqrt(ln t / N)`` (Figure 2.4,
  ``c = 2``), an untried arm first.

Ties in ``argmax`` are broken uniformly at random.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from numbers import Real

import numpy as np

from . import _checks

__all__ = [
    "BanditResult",
    "Testbed",
    "figure_2_2",
    "figure_2_3",
    "figure_2_4",
    "simulate",
    "testbed",
]


@dataclass(frozen=True)
class Testbed:
    """A batch of k-armed bandit problems: ``q_star[run, a]``, read-only."""

    q_star: np.ndarray

    @property
    def runs(self) -> int:
        return self.q_star.shape[0]

    @property
    def k(self) -> int:
        return self.q_star.shape[1]

    @property
    def optimal(self) -> np.ndarray:
        """The optimal arm ``argmax_a q_star[run, a]`` of each run."""
        return np.argmax(self.q_star, axis=1)


def testbed(
    runs: int = 2000, k: int = 10, seed=None, mean: float = 0.0, std: float = 1.0
) -> Testbed:
    """S&B's k-armed testbed (section 2.3): ``q_star ~ N(mean, std)``, (runs, k)."""
    runs = _checks.positive_int("runs", runs, allow_zero=False)
    k = _checks.positive_int("k", k, allow_zero=False)
    mean = float(_checks.real_array("mean", mean, ()))
    std = _checks.positive_real("std", std)
    q_star = np.random.default_rng(seed).normal(mean, std, size=(runs, k))
    q_star.flags.writeable = False
    return Testbed(q_star)


@dataclass(frozen=True)
class BanditResult:
    """Per-step averages over the runs of a testbed (arrays of length ``steps``).

    ``average_reward[t]`` is the mean reward at step ``t + 1``, ``optimal[t]`` the
    fraction of runs (0..1) that chose their optimal arm; ``Q`` and ``N`` are the
    final (runs, k) estimates and counts.
    """

    average_reward: np.ndarray
    optimal: np.ndarray
    Q: np.ndarray
    N: np.ndarray


def _epsilon(epsilon) -> Callable[[int], float]:
    if callable(epsilon):
        return epsilon
    value = _checks.unit_interval("epsilon", epsilon)
    return lambda t: value


def _random_argmax(values: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """``argmax`` over axis 0 of a (k, runs) array, ties broken uniformly at random.

    The arrays are (k, runs), arms first, so that every reduction runs over k
    contiguous rows of ``runs`` numbers; only the columns with ties draw a number.
    """
    best = values == values.max(axis=0)
    A = np.argmax(best, axis=0)
    count = best.sum(axis=0)
    tied = np.flatnonzero(count > 1)
    if tied.size:
        pick = (rng.random(tied.size) * count[tied]).astype(int)  # which of the ties
        rank = np.cumsum(best[:, tied], axis=0)
        A[tied] = np.argmax(rank > pick, axis=0)
    return A


def simulate(
    bed: Testbed,
    steps: int = 1000,
    *,
    epsilon=0.0,
    alpha: float | None = None,
    Q1: float = 0.0,
    c: float | None = None,
    seed=None,
) -> BanditResult:
    """Play every problem of ``bed`` for ``steps`` steps with one method.

    Parameters
    ----------
    bed
        The testbed (:func:`testbed`).
    steps
        Number of steps (pulls) per run.
    epsilon
        Exploration rate in [0, 1], or a callable ``epsilon(t)`` of the step
        ``t = 1 .. steps`` (a GLIE schedule such as ``lambda t: 1 / t``).
    alpha
        ``None``: sample averages, ``Q += (R - Q) / N(a)``; a number in (0, 1]:
        constant step ``Q += alpha (R - Q)``.
    Q1
        Initial estimate of every arm (S&B Figure 2.3 uses 5, optimistic).
    c
        If given, upper-confidence-bound selection ``argmax Q + c sqrt(ln t / N)``
        instead of epsilon-greedy (an arm with ``N = 0`` counts as maximising).
    seed
        Seeds the generator of the actions and rewards (the testbed has its own).

    Returns
    -------
    BanditResult
    """
    if not isinstance(bed, Testbed):
        raise TypeError(f"bed must be a Testbed (see testbed()), got {bed!r}")
    steps = _checks.positive_int("steps", steps, allow_zero=False)
    eps = _epsilon(epsilon)
    if alpha is not None:
        alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    Q1 = float(_checks.real_array("Q1", Q1, ()))
    if c is not None:
        c = _checks.positive_real("c", c)
    rng = np.random.default_rng(seed)
    runs, k = bed.runs, bed.k
    cols = np.arange(runs)
    q_star = np.ascontiguousarray(bed.q_star.T)  # (k, runs), see _random_argmax
    Q = np.full((k, runs), Q1)
    N = np.zeros((k, runs))
    q_flat, Q_flat, N_flat = q_star.ravel(), Q.ravel(), N.ravel()  # views
    optimal_arm = bed.optimal
    average_reward, optimal = np.empty(steps), np.empty(steps)
    for t in range(1, steps + 1):
        if c is not None:
            with np.errstate(divide="ignore", invalid="ignore"):
                ucb = np.where(N > 0, Q + c * np.sqrt(np.log(t) / N), np.inf)
            A = _random_argmax(ucb, rng)
        else:
            e = eps(t)
            if isinstance(e, bool) or not isinstance(e, Real) or not 0 <= e <= 1:
                raise ValueError(f"epsilon({t}) must be in [0, 1], got {e!r}")
            A = _random_argmax(Q, rng)
            if e > 0:
                explore = np.flatnonzero(rng.random(runs) < e)
                A[explore] = rng.integers(k, size=explore.size)
        at = A * runs + cols  # flat index of (A[run], run) in the (k, runs) arrays
        R = q_flat[at] + rng.standard_normal(runs)
        N_flat[at] += 1
        step = (1.0 / N_flat[at]) if alpha is None else alpha
        Q_flat[at] += step * (R - Q_flat[at])
        average_reward[t - 1] = R.mean()
        optimal[t - 1] = np.count_nonzero(A == optimal_arm) / runs
    Q, N = Q.T.copy(), N.T.copy()
    return BanditResult(average_reward, optimal, Q, N)


def figure_2_2(
    runs: int = 2000, steps: int = 1000, seed: int = 0, epsilons=(0.0, 0.01, 0.1)
) -> dict[float, BanditResult]:
    """S&B Figure 2.2: epsilon-greedy sample-average methods on one testbed.

    ``{epsilon: result}``; every method sees the same ``q_star`` (seeded by
    ``seed``) and its own stream of actions and rewards (``seed + 1``).
    """
    bed = testbed(runs, seed=seed)
    return {e: simulate(bed, steps, epsilon=e, seed=seed + 1) for e in epsilons}


def figure_2_3(
    runs: int = 2000, steps: int = 1000, seed: int = 0
) -> dict[str, BanditResult]:
    """S&B Figure 2.3: optimistic greedy (``Q1 = 5``, ``epsilon = 0``) against
    realistic epsilon-greedy (``Q1 = 0``, ``epsilon = 0.1``), both ``alpha = 0.1``."""
    bed = testbed(runs, seed=seed)
    return {
        "optimistic, greedy": simulate(
            bed, steps, epsilon=0.0, alpha=0.1, Q1=5.0, seed=seed + 1
        ),
        "realistic, epsilon-greedy": simulate(
            bed, steps, epsilon=0.1, alpha=0.1, Q1=0.0, seed=seed + 1
        ),
    }


def figure_2_4(
    runs: int = 2000, steps: int = 1000, seed: int = 0
) -> dict[str, BanditResult]:
    """S&B Figure 2.4: UCB with ``c = 2`` against epsilon-greedy with
    ``epsilon = 0.1``, both with sample averages."""
    bed = testbed(runs, seed=seed)
    return {
        "UCB, c = 2": simulate(bed, steps, c=2.0, seed=seed + 1),
        "epsilon-greedy, epsilon = 0.1": simulate(
            bed, steps, epsilon=0.1, seed=seed + 1
        ),
    }
