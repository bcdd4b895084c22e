"""Sutton & Barto's chapter 2 figures on the k-armed testbed (book chapter 10).

One function per figure or exercise, each a few calls of
:func:`rlnotes.games.bandits.testbed` and :func:`rlnotes.games.bandits.simulate`: every
method of a figure plays the same testbed (seeded by ``seed``) with its own stream of
actions and rewards (``seed + 1``). :class:`ParameterStudy` holds one curve of
Figure 2.6.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..games.bandits import BanditResult, simulate, testbed

__all__ = [
    "ParameterStudy",
    "exercise_2_5",
    "figure_2_2",
    "figure_2_3",
    "figure_2_4",
    "figure_2_5",
    "figure_2_6",
]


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


def figure_2_5(
    runs: int = 2000, steps: int = 1000, seed: int = 0, alphas=(0.1, 0.4)
) -> dict[str, BanditResult]:
    """S&B Figure 2.5: the gradient bandit algorithm with and without a baseline,
    on a testbed whose true values have mean +4, ``q_star ~ N(4, 1)``.

    ``{"alpha = 0.1, with baseline": result, ...}``, with baseline first; every
    method sees the same testbed (``seed``) and its own stream (``seed + 1``).
    """
    bed = testbed(runs, seed=seed, mean=4.0)
    return {
        f"alpha = {alpha:g}, {name}": simulate(
            bed, steps, gradient=True, alpha=alpha, baseline=use, seed=seed + 1
        )
        for name, use in (("with baseline", True), ("without baseline", False))
        for alpha in alphas
    }


@dataclass(frozen=True)
class ParameterStudy:
    """One curve of S&B's Figure 2.6: ``run_reward[i, run]`` is the mean reward of
    one run over its ``steps`` steps with the parameter at ``values[i]``.

    Every value plays the same testbed, so two points (of one curve or of two)
    can be compared run by run.
    """

    parameter: str
    values: np.ndarray
    run_reward: np.ndarray
    steps: int

    @property
    def average_reward(self) -> np.ndarray:
        """The mean reward over all steps and runs at each value: the curve."""
        return self.run_reward.mean(axis=1)

    @property
    def standard_error(self) -> np.ndarray:
        """The standard error of each point of :attr:`average_reward`."""
        runs = self.run_reward.shape[1]
        return self.run_reward.std(axis=1, ddof=1) / np.sqrt(runs)


def figure_2_6(
    runs: int = 2000, steps: int = 1000, seed: int = 0
) -> dict[str, ParameterStudy]:
    """S&B Figure 2.6: a parameter study of the four methods of chapter 2.

    The mean reward over the first ``steps`` steps, on one testbed (``seed``),
    for epsilon-greedy with sample averages (epsilon = 1/128 .. 1/4), the
    gradient bandit with baseline (alpha = 1/32 .. 2), UCB with sample averages
    (c = 1/16 .. 4) and greedy with optimistic initial values and alpha = 0.1
    (Q1 = 1/4 .. 4), each parameter over powers of 2 as in S&B's figure.
    """
    bed = testbed(runs, seed=seed)
    grids = {
        "epsilon-greedy": ("epsilon", range(-7, -1), lambda x: {"epsilon": x}),
        "gradient bandit": (
            "alpha",
            range(-5, 2),
            lambda x: {"gradient": True, "alpha": x},
        ),
        "UCB": ("c", range(-4, 3), lambda x: {"c": x}),
        "greedy with optimistic initialization, alpha = 0.1": (
            "Q1",
            range(-2, 3),
            lambda x: {"alpha": 0.1, "Q1": x},
        ),
    }
    study = {}
    for method, (parameter, powers, kwargs) in grids.items():
        values = 2.0 ** np.array(powers)
        results = [simulate(bed, steps, seed=seed + 1, **kwargs(x)) for x in values]
        run_reward = np.array([r.run_reward for r in results])
        study[method] = ParameterStudy(parameter, values, run_reward, steps)
    return study


def exercise_2_5(
    runs: int = 2000,
    steps: int = 10_000,
    seed: int = 0,
    walk: float = 0.01,
    epsilon: float = 0.1,
) -> dict[str, BanditResult]:
    """S&B Exercise 2.5: a nonstationary testbed, sample averages against a
    constant step size ``alpha = 0.1``, both epsilon-greedy.

    Every ``q_star`` starts at 0 and takes an independent random walk, a
    N(0, ``walk``) increment per step; both methods see the same walks
    (``seed + 1``), so they differ only in their step size.
    """
    bed = testbed(runs, seed=seed, std=0.0)
    return {
        name: simulate(
            bed, steps, epsilon=epsilon, alpha=alpha, walk=walk, seed=seed + 1
        )
        for name, alpha in (("sample averages", None), ("constant alpha = 0.1", 0.1))
    }
