"""Calibrate the nstep-sarsa project's behaviour criterion: false fails and passes.

``python benchmarks/grade_nstep.py [--seeds 200]`` (not part of ``make test``;
a few minutes) writes ``benchmarks/grade_nstep.md``. In this process, without
the sandbox (:class:`rlnotes.grading.functions.LocalObjects`, the same
:func:`rlnotes.grading.nstep_sarsa.corridor_speed`), for each agent of
tests/submissions/nstep-sarsa named below and each grader seed: the mean length
of episodes 2..EPISODES over the runs, graded against ``SPEED`` (at most). Besides
the counts of seeds beyond the threshold, a normal approximation of the per-seed
values gives the tail probability (each value is a mean over 20 runs x 5
episodes).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from calibration import above, submitted_class

from rlnotes.grading import nstep_sarsa
from rlnotes.grading.functions import LocalObjects

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "tests" / "submissions" / "nstep-sarsa"
OUT = ROOT / "benchmarks" / "grade_nstep.md"
#: agent -> is it correct? The behaviour criterion is aimed at one-step SARSA
#: (n ignored); the others are measured to show what speed says about them.
AGENTS = {
    "pure_python": True,
    "numpy_agent": True,
    "one_step": False,
    "no_flush": False,
    "off_by_one": None,
    "gamma_once": None,
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=200)
    args = parser.parse_args()
    start = time.perf_counter()
    rows, threshold = [], nstep_sarsa.SPEED
    for name, correct in AGENTS.items():
        cls = submitted_class(SUBMISSIONS, name, "NStepSarsa")
        x = np.array([nstep_sarsa.corridor_speed(LocalObjects(cls), seed=seed)
                      for seed in range(args.seeds)])  # fmt: skip
        fails = int((x > threshold).sum())
        p_fail = above(x, threshold)
        if correct is None:
            kind, verdict, p = (
                "wrong, not aimed at",
                f"passes {args.seeds - fails}",
                "-",
            )
        elif correct:
            kind, verdict, p = "correct", f"fails {fails}", f"{p_fail:.1e}"
        else:
            kind, verdict, p = (
                "wrong",
                f"passes {args.seeds - fails}",
                f"{1 - p_fail:.1e}",
            )
        rows.append(
            f"| {name} ({kind}) | {x.mean():.1f} ± {x.std(ddof=1):.1f} (min "
            f"{x.min():.1f}, max {x.max():.1f}) | {threshold:g} | {verdict} of "
            f"{args.seeds} | {p} |"
        )
        print(rows[-1], flush=True)
    ns = nstep_sarsa
    lines = [
        "# The nstep-sarsa project: calibration of its behaviour criterion",
        "",
        f"`python benchmarks/grade_nstep.py --seeds {args.seeds}`: each agent on "
        f"{args.seeds} grader seeds of `corridor_speed` ({ns.RUNS} runs of n = "
        f"{ns.SPEED_N}, lr {ns.SPEED_LR:g}, discount {ns.SPEED_DISCOUNT:g}, epsilon "
        f"{ns.SPEED_EPSILON:g}, on a corridor of {ns.LENGTH} cells; the mean length "
        f"of episodes 2-{ns.EPISODES}, at most {threshold:g} passes). The last "
        "column: the probability that a correct agent fails, or a wrong one passes, "
        "by a normal approximation of the per-seed values (mean ± sd).",
        "",
        "| agent | per seed: mean ± sd | threshold | seeds | P(wrong verdict) |",
        "|---|---|---|---|---|",
        *rows,
        "",
        f"Run time: {time.perf_counter() - start:.0f} s.",
        "",
    ]
    OUT.write_text("\n".join(lines))


if __name__ == "__main__":
    main()
