"""Calibrate the weighted-is project's behaviour criterion: false fails and passes.

``python benchmarks/grade_weighted_is.py [--seeds 200]`` (not part of ``make
test``; a few minutes) writes ``benchmarks/grade_weighted_is.md``. In this
process, without the sandbox (the same :func:`rlnotes.grading.weighted_is.mse`),
for each submission of tests/submissions/weighted-is named below and each grader
seed: the mean squared errors of the weighted and the ordinary estimate of
Example 5.4's state from RUNS batches of EPISODES episodes. *lower error* passes
when ``log(MSE_weighted / MSE_ordinary) < 0``; besides the counts of seeds on the
wrong side, a normal approximation of the per-seed log ratios gives the tail
probability. The rule criteria are exact (the same answer on every machine, no
seed): tests/test_grade_projects.py asserts their verdicts.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from calibration import above, submitted_class, write

from rlnotes.grading import weighted_is

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "tests" / "submissions" / "weighted-is"
OUT = ROOT / "benchmarks" / "grade_weighted_is.md"
#: submission -> is it correct? lower error is aimed at a weighted estimate that
#: is not one (count_weighted: the ordinary estimate under both names); the
#: others fail the rule criteria and are measured to show what the error says.
SUBMITTED = {
    "pure_python": True,
    "numpy_ratios": True,
    "count_weighted": False,
    "without_first": None,
    "ignores_gamma": None,
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=200)
    args = parser.parse_args()
    start = time.perf_counter()
    rows = []
    for name, correct in SUBMITTED.items():
        function = submitted_class(SUBMISSIONS, name, "off_policy_values")

        def f(*call, what, function=function):
            return function(*call)

        m_o, m_w = np.array([weighted_is.mse(f, seed) for seed in range(args.seeds)]).T
        x = np.log(m_w / m_o)
        misses = int((x >= 0).sum())
        # P(log ratio >= 0); equal errors on every seed (sd 0) miss for certain
        p_miss = above(x, 0.0) if x.std() > 0 else float(misses > 0)
        if correct is None:
            verdict, p = f"passes {args.seeds - misses} of {args.seeds}", "-"
        elif correct:
            verdict, p = f"fails {misses} of {args.seeds}", f"{p_miss:.1e}"
        else:
            verdict = f"passes {args.seeds - misses} of {args.seeds}"
            p = f"{1 - p_miss:.1e}"
        kind = {True: "correct", False: "wrong", None: "wrong, fails the rules"}
        kind = kind[correct]
        rows.append(
            f"| {name} ({kind}) | {m_w.mean():.3f} | {m_o.mean():.3f} | "
            f"{x.mean():+.3f} ± {x.std(ddof=1):.3f} (max {x.max():+.3f}) | "
            f"{verdict} | {p} |"
        )
        print(rows[-1], flush=True)
    lines = [
        "# The weighted-is project: calibration of its behaviour criterion",
        "",
        f"`python benchmarks/grade_weighted_is.py --seeds {args.seeds}`: each "
        f"submission on {args.seeds} grader seeds of `mse` ({weighted_is.RUNS} "
        f"batches of {weighted_is.EPISODES} episodes from Example 5.4's state). "
        "*lower error* passes when the weighted estimate's mean squared error is "
        "below the ordinary one's, log ratio < 0. The last column: the probability "
        "that a correct submission fails, or the wrong one passes, by a normal "
        "approximation of the per-seed log ratios (mean ± sd); for count_weighted "
        "the two errors are equal on every seed (the ratio is exactly 1), so it "
        "fails with certainty.",
        "",
        "| submission | mean MSE weighted | mean MSE ordinary | log ratio per seed | "
        "seeds | P(wrong verdict) |",
        "|---|---|---|---|---|---|",
        *rows,
    ]
    write(OUT, lines, start)


if __name__ == "__main__":
    main()
