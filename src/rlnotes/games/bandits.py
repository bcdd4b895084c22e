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
  ``c = 2``), an untried arm first;
- the gradient bandit algorithm (section 2.8, Figure 2.5): soft-max action
  probabilities over preferences ``H``, updated by stochastic gradient ascent
  with or without the average reward as a baseline.

Ties in ``argmax`` are broken uniformly at random. ``walk`` makes a testbed
nonstationary: every ``q_star`` takes an independent Gaussian random walk
(Exercise 2.5). S&B's figures of chapter 2 are drawn by
:mod:`rlnotes.experiments.bandits`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from numbers import Real

import numpy as np

from .. import _checks
from .._sampling import draws

__all__ = [
    "BanditResult",
    "Testbed",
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
    """S&B's k-armed testbed (section 2.3): ``q_star ~ N(mean, std)``, (runs, k).

    ``std = 0`` makes every arm equal to ``mean``, the start of S&B's
    nonstationary Exercise 2.5 (with ``simulate(..., walk=0.01)``).

    Examples
    --------
    >>> bed = testbed(3, k=4, seed=0, mean=4.0)
    >>> bed.q_star.shape, bool(bed.q_star.mean() > 3)
    ((3, 4), True)
    >>> testbed(2, k=3, std=0.0).q_star.tolist()
    [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    """
    runs = _checks.positive_int("runs", runs)
    k = _checks.positive_int("k", k)
    mean = float(_checks.real_array("mean", mean, ()))
    if isinstance(std, bool) or not isinstance(std, Real):
        raise TypeError(f"std must be a real number, got {type(std).__name__}")
    if not std >= 0:
        raise ValueError(f"std must be >= 0, got {std}")
    q_star = np.random.default_rng(seed).normal(mean, std, size=(runs, k))
    q_star.flags.writeable = False
    return Testbed(q_star)


@dataclass(frozen=True)
class BanditResult:
    """Per-step averages over the runs of a testbed (arrays of length ``steps``).

    ``average_reward[t]`` is the mean reward at step ``t + 1``, ``optimal[t]`` the
    fraction of runs (0..1) that chose their optimal arm; ``Q`` and ``N`` are the
    final (runs, k) estimates and counts (for the gradient method ``Q`` holds the
    preferences ``H``). ``run_reward[run]`` is the mean reward of one run over
    all steps: the runs are independent problems, so its spread gives standard
    errors (:class:`rlnotes.experiments.bandits.ParameterStudy`).
    """

    average_reward: np.ndarray
    optimal: np.ndarray
    Q: np.ndarray
    N: np.ndarray
    run_reward: np.ndarray


def _epsilon(epsilon) -> Callable[[int], float]:
    if callable(epsilon):
        return epsilon
    value = _checks.unit_interval("epsilon", epsilon)
    return lambda t: value


def _flag(name: str, value) -> bool:
    if not isinstance(value, bool | np.bool_):
        raise TypeError(f"{name} must be True or False, got {value!r}")
    return bool(value)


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
    gradient: bool = False,
    baseline: bool = True,
    walk: float | None = None,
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
        constant step ``Q += alpha (R - Q)``. With ``gradient`` the step size of
        the preferences, any number > 0 (Figure 2.6 goes up to 2).
    Q1
        Initial estimate of every arm (S&B Figure 2.3 uses 5, optimistic); with
        ``gradient`` the initial preference ``H_1(a)``.
    c
        If given, upper-confidence-bound selection ``argmax Q + c sqrt(ln t / N)``
        instead of epsilon-greedy (an arm with ``N = 0`` counts as maximising).
    gradient
        The gradient bandit algorithm (S&B section 2.8) instead of action values:
        ``A_t`` drawn from ``pi_t = softmax(H_t)``, then
        ``H(a) += alpha (R_t - baseline) (1[a = A_t] - pi_t(a))`` for every arm.
        Needs ``alpha``; ``epsilon`` and ``c`` must be left unset.
    baseline
        With ``gradient``: the baseline is the average of the rewards up through
        and including step ``t`` (S&B 2018, p. 37); ``False``: the baseline 0.
    walk
        If given, the standard deviation of a Gaussian increment added to every
        ``q_star`` before each step (S&B Exercise 2.5 uses 0.01); the optimal arm
        is then the best one at that step. The testbed itself is not changed.
    seed
        Seeds the generator of the actions and rewards, and of the walk, a stream
        of its own: two methods run with one seed see the same walk (the testbed
        has its own seed).

    Returns
    -------
    BanditResult

    Examples
    --------
    >>> bed = testbed(200, seed=0, mean=4.0)
    >>> r = simulate(bed, 100, gradient=True, alpha=0.1, seed=1)
    >>> bool(r.optimal[-20:].mean() > r.optimal[:5].mean() + 0.2)
    True
    >>> bool(abs(r.Q.sum(axis=1)).max() < 1e-9)  # the preferences keep their sum
    True
    """
    if not isinstance(bed, Testbed):
        raise TypeError(f"bed must be a Testbed (see testbed()), got {bed!r}")
    steps = _checks.positive_int("steps", steps)
    gradient = _flag("gradient", gradient)
    baseline = _flag("baseline", baseline)
    if gradient:
        if alpha is None:
            raise ValueError("gradient=True needs a step size alpha > 0")
        alpha = _checks.positive_real("alpha", alpha)
        if c is not None or callable(epsilon) or epsilon != 0:
            raise ValueError(
                "gradient=True selects actions by soft-max: leave epsilon and c unset"
            )
    elif alpha is not None:
        alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    eps = _epsilon(epsilon)
    Q1 = float(_checks.real_array("Q1", Q1, ()))
    if c is not None:
        c = _checks.positive_real("c", c)
    if walk is not None:
        walk = _checks.positive_real("walk", walk)
    rng = np.random.default_rng(seed)
    if walk is not None:  # its own stream: methods with one seed see one walk
        walk_rng = np.random.default_rng(rng.integers(2**63))
    runs, k = bed.runs, bed.k
    cols = np.arange(runs)
    q_star = np.array(bed.q_star.T, order="C")  # (k, runs), see _random_argmax
    Q = np.full((k, runs), Q1)
    N = np.zeros((k, runs))
    q_flat, Q_flat, N_flat = q_star.ravel(), Q.ravel(), N.ravel()  # views
    optimal_arm = bed.optimal
    R_bar = np.zeros(runs)  # the gradient method's baseline
    increment = np.empty((k, runs))  # the walk's
    run_total = np.zeros(runs)
    average_reward, optimal = np.empty(steps), np.empty(steps)
    for t in range(1, steps + 1):
        if walk is not None:
            walk_rng.standard_normal(out=increment)
            increment *= walk
            q_star += increment
            optimal_arm = np.argmax(q_star, axis=0)
        if gradient:
            z = Q - Q.max(axis=0)  # soft-max over the preferences H = Q:
            np.exp(z, out=z)  # pi = z / total
            total = z.sum(axis=0)
            u = rng.random(runs) * total  # inverse CDF: the first arm whose
            A = draws(np.cumsum(z, axis=0).T, u)  # cumsum > u
            np.minimum(A, k - 1, out=A)
        elif c is not None:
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
        if gradient:
            if baseline:
                R_bar += (R - R_bar) / t  # the average of R_1 .. R_t
            g = alpha * (R - R_bar)
            Q -= (g / total) * z  # every arm: H(a) -= alpha (R - baseline) pi(a)
            Q_flat[at] += g  # and the chosen one: + alpha (R - baseline)
        else:
            step = (1.0 / N_flat[at]) if alpha is None else alpha
            Q_flat[at] += step * (R - Q_flat[at])
        run_total += R
        average_reward[t - 1] = R.mean()
        optimal[t - 1] = np.count_nonzero(A == optimal_arm) / runs
    Q, N = Q.T.copy(), N.T.copy()
    return BanditResult(average_reward, optimal, Q, N, run_total / steps)
