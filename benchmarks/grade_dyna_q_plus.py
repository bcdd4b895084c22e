"""Calibrate the dyna-q-plus project's behaviour criterion: false fails and passes.

``python benchmarks/grade_dyna_q_plus.py [--runs 1000] [--seeds 100]`` (not part
of ``make test``; about ten minutes) writes ``benchmarks/grade_dyna_q_plus.md``.
*shortcut* passes when at least NEED of RUNS runs take the shortcut (more goals
in the last WINDOW steps than the old path allows). So its error rates follow
from one run's probability ``p`` of taking it: P(a correct agent fails) = P(Bin(RUNS,
p_plus) < NEED), P(Dyna-Q passes) = P(Bin(RUNS, p_q) >= NEED).

1. ``p`` from many runs of the package's vectorised Dyna-Q+ and Dyna-Q
   (:func:`rlnotes.learn.planning.dyna_q_runs`, the updates of
   ``DynaQPlusAgent`` / ``DynaQAgent``, kappa 0) with the grader's settings; the
   tails with the point estimate and with the one-sided 95 % Clopper-Pearson
   bound of ``p``.
2. The submissions of tests/submissions/dyna-q-plus named below through the
   grader's own :func:`rlnotes.grading.dyna_q_plus.shortcut`, in this process
   (:class:`rlnotes.grading.functions.LocalObjects`), on grader seeds: how many
   seeds pass, and the per-run share.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from calibration import submitted_class, write
from scipy import stats

from rlnotes.envs.examples import shortcut_maze
from rlnotes.grading import dyna_q_plus as d
from rlnotes.grading.functions import LocalObjects
from rlnotes.learn.planning import dyna_q_runs

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "tests" / "submissions" / "dyna-q-plus"
OUT = ROOT / "benchmarks" / "grade_dyna_q_plus.md"
#: submission -> is it correct? plain Dyna-Q is what shortcut is aimed at.
SUBMITTED = {"pure_python": True, "numpy_agent": True, "plain_dyna_q": False}


def package_share(kappa: float, runs: int, batch: int = 200) -> np.ndarray:
    """Per run: did it take the shortcut? ``runs`` runs of ``dyna_q_runs``."""
    mazes = (shortcut_maze(), shortcut_maze(changed=True))
    took = []
    for b in range(0, runs, batch):
        out = dyna_q_runs(
            mazes,
            min(batch, runs - b),
            planning_steps=d.PLANNING,
            steps=d.STEPS,
            change_at=(d.CHANGE,),
            alpha=d.LR,
            epsilon=d.EPSILON,
            kappa=kappa,
            seed=1000 + b,
        )
        took.append(out.rewards[:, -d.WINDOW :].sum(axis=1) > d.MOST)
    return np.concatenate(took)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--seeds", type=int, default=100)
    args = parser.parse_args()
    start = time.perf_counter()
    rows = []
    for name, kappa, correct in (("Dyna-Q+", d.KAPPA, True), ("Dyna-Q", 0.0, False)):
        took = package_share(kappa, args.runs)
        k, n = int(took.sum()), took.size
        if correct:  # the tail of missing: bound the miss probability from above
            p, bound = k / n, stats.beta.ppf(0.05, k, n - k + 1)
            tails = [stats.binom.cdf(d.NEED - 1, d.RUNS, q) for q in (p, bound)]
        else:
            p, bound = k / n, stats.beta.ppf(0.95, k + 1, n - k)
            tails = [stats.binom.sf(d.NEED - 1, d.RUNS, q) for q in (p, bound)]
        rows.append(
            f"| {name} (dyna_q_runs, kappa {kappa:g}) | {k} of {n} runs "
            f"({p:.3f}; 95 % bound {bound:.3f}) | "
            f"{'fails' if correct else 'passes'} | {tails[0]:.1e} | "
            f"{tails[1]:.1e} |"
        )
        print(rows[-1], flush=True)
    sub_rows = []
    for name, correct in SUBMITTED.items():
        cls = submitted_class(SUBMISSIONS, name, "DynaQPlus")
        per_seed = [
            d.shortcut(LocalObjects(cls), seed=s)["goals"] for s in range(args.seeds)
        ]
        took = np.array(per_seed) > d.MOST
        passed = int((took.sum(axis=1) >= d.NEED).sum())
        verdict = f"fails {args.seeds - passed}" if correct else f"passes {passed}"
        sub_rows.append(
            f"| {name} ({'correct' if correct else 'wrong'}) | "
            f"{int(took.sum())} of {took.size} runs ({took.mean():.3f}) "
            f"| {verdict} of {args.seeds} seeds |"
        )
        print(sub_rows[-1], flush=True)
    lines = [
        "# The dyna-q-plus project: calibration of its behaviour criterion",
        "",
        f"`python benchmarks/grade_dyna_q_plus.py --runs {args.runs} --seeds "
        f"{args.seeds}`. *shortcut*: {d.RUNS} runs on the shortcut maze, {d.STEPS} "
        f"steps, the shortcut opens after {d.CHANGE}; lr {d.LR:g}, discount "
        f"{d.DISCOUNT:g}, epsilon {d.EPSILON:g}, {d.PLANNING} planning steps, kappa "
        f"{d.KAPPA:g}. A run takes the shortcut with more than {d.MOST} goals in the "
        f"last {d.WINDOW} steps; the criterion needs {d.NEED} of {d.RUNS}.",
        "",
        "One run's probability, and the criterion's error rates from it (binomial "
        "tails; the last column with the one-sided 95 % Clopper-Pearson bound of "
        "the probability, the side that makes the error larger):",
        "",
        "| agent | took the shortcut | criterion | P(wrong verdict) | with the bound |",
        "|---|---|---|---|---|",
        *rows,
        "",
        "The submissions through the grader's own `shortcut` (LocalObjects, the "
        "same episodes as in the sandbox), per grader seed:",
        "",
        "| submission | took the shortcut | seeds |",
        "|---|---|---|",
        *sub_rows,
    ]
    write(OUT, lines, start)


if __name__ == "__main__":
    main()
