"""Chapter 12's figures: Dyna-Q and Dyna-Q+ on S&B's mazes (Figures 8.2, 8.4, 8.5).

Each driver runs all its curves in one call of
:func:`rlnotes.learn.planning.dyna_q_runs` (one row per run, the planning steps and
the exploration bonus given per row).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .. import _checks
from ..envs.examples import blocking_maze, dyna_maze, shortcut_maze
from ..learn.planning import PlanningRuns, dyna_q_runs

__all__ = ["figure_8_2", "figure_8_4", "figure_8_5"]


def figure_8_2(
    runs: int = 30,
    episodes: int = 50,
    planning_steps: Sequence[int] = (0, 5, 50),
    seed: int = 0,
) -> dict[int, np.ndarray]:
    """S&B Figure 8.2: steps per episode of Dyna-Q on the Dyna maze.

    Alpha 0.1, epsilon 0.1, gamma 0.95, ``Q = 0``, ties at random, as S&B. Returns,
    per number of planning steps, the (runs, episodes) episode lengths.

    >>> out = figure_8_2(runs=2, episodes=3, planning_steps=(0, 50))
    >>> sorted(out), out[50].shape
    ([0, 50], (2, 3))
    """
    ns = [_checks.nonnegative_int("planning_steps", n) for n in planning_steps]
    runs = _checks.positive_int("runs", runs)
    out = dyna_q_runs(
        dyna_maze(),
        runs * len(ns),
        planning_steps=np.repeat(ns, runs),
        episodes=episodes,
        alpha=0.1,
        epsilon=0.1,
        seed=seed,
    )
    return {n: out.steps[k * runs : (k + 1) * runs] for k, n in enumerate(ns)}


def _dyna_q_and_plus(mazes, runs, steps, change, planning_steps, kappa, alpha, seed):
    """Dyna-Q (the first ``runs`` rows) and Dyna-Q+ (the others) in one loop."""
    runs = _checks.positive_int("runs", runs)
    n = _checks.nonnegative_int("planning_steps", planning_steps)
    kappa = _checks.positive_real("kappa", kappa)
    out = dyna_q_runs(
        mazes,
        2 * runs,
        planning_steps=np.full(2 * runs, n),
        kappa=np.repeat([0.0, kappa], runs),
        steps=steps,
        change_at=(change,),
        alpha=alpha,
        epsilon=0.1,
        seed=seed,
    )

    def part(rows: slice) -> PlanningRuns:
        return PlanningRuns(out.steps[rows], out.rewards[rows], out.Q[rows], out.states)

    return {"Dyna-Q": part(slice(0, runs)), "Dyna-Q+": part(slice(runs, None))}


def figure_8_4(
    runs: int = 20,
    steps: int = 3000,
    change: int = 1000,
    planning_steps: int = 10,
    kappa: float = 1e-4,
    alpha: float = 1.0,
    seed: int = 0,
) -> dict[str, PlanningRuns]:
    """S&B Figure 8.4: cumulative reward on the blocking maze, Dyna-Q and Dyna-Q+.

    The maze changes after ``change`` steps. S&B do not give the parameters; the
    defaults are those of Zhang's reproduction of the book's figures (alpha 1, a
    deterministic maze). Returns per method its
    :class:`~rlnotes.learn.planning.PlanningRuns` (``rewards`` per step;
    ``rewards.cumsum(axis=1)`` is the figure's curve).
    """
    mazes = (blocking_maze(), blocking_maze(changed=True))
    return _dyna_q_and_plus(
        mazes, runs, steps, change, planning_steps, kappa, alpha, seed
    )


def figure_8_5(
    runs: int = 5,
    steps: int = 6000,
    change: int = 3000,
    planning_steps: int = 50,
    kappa: float = 1e-3,
    alpha: float = 1.0,
    seed: int = 0,
) -> dict[str, PlanningRuns]:
    """S&B Figure 8.5: cumulative reward on the shortcut maze, Dyna-Q and Dyna-Q+.

    The shortcut opens after ``change`` steps. Defaults as :func:`figure_8_4`
    (Zhang's), with a larger ``kappa`` so that the bonus pays for the detour of
    exploring. Returns per method its :class:`~rlnotes.learn.planning.PlanningRuns`.
    """
    mazes = (shortcut_maze(), shortcut_maze(changed=True))
    return _dyna_q_and_plus(
        mazes, runs, steps, change, planning_steps, kappa, alpha, seed
    )
