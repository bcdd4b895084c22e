"""Calibrate the bandit project's behaviour criterion: false fails and passes.

``python benchmarks/grade_bandit.py [--seeds 200]`` (not part of ``make test``;
several minutes) writes ``benchmarks/grade_bandit.md``. In this process, without
the sandbox (:class:`rlnotes.grading.functions.LocalObjects`, the same
:func:`rlnotes.grading.bandit.track`), for each agent of tests/submissions/bandit
named below and each grader seed: the share of the new best arm over the last
steps, for alpha 0.1 (*tracking*, graded) and for sample averages (reported,
and the difference, to show why neither is graded). Besides the counts of seeds
beyond the threshold, a normal approximation of the per-seed values gives the
tail probability (the shares are means over 10 runs x 250 steps).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from calibration import below, submitted_class

from rlnotes.grading import bandit
from rlnotes.grading.functions import LocalObjects

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "tests" / "submissions" / "bandit"
OUT = ROOT / "benchmarks" / "grade_bandit.md"
#: agent -> is it correct? The wrong ones must fail tracking too: sample
#: averages in place of alpha 0.1, and exploring with probability 1 - epsilon.
AGENTS = {
    "pure_python": True,
    "numpy_agent": True,
    "ignores_alpha": False,
    "inverted": False,
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=200)
    args = parser.parse_args()
    start = time.perf_counter()
    rows = []
    for name, correct in AGENTS.items():
        cls = submitted_class(SUBMISSIONS, name, "EpsilonGreedy")
        c, d = [], []
        for seed in range(args.seeds):
            share = bandit.track(LocalObjects(cls), seed=seed)
            c.append(share["constant"])
            d.append(share["constant"] - share["sample"])
        c, d = np.array(c), np.array(d)
        rows_of = (("tracking (graded)", c, bandit.TRACKING),
                   ("sample averages' share", c - d, None),
                   ("difference", d, None))  # fmt: skip
        for criterion, x, threshold in rows_of:
            if threshold is None:
                rows.append(f"| {name} | {criterion} | {x.mean():.3f} ± "
                            f"{x.std(ddof=1):.3f} (min {x.min():.3f}, max "
                            f"{x.max():.3f}) | - | - | - |")  # fmt: skip
                print(rows[-1], flush=True)
                continue
            fails = int((x < threshold).sum())
            p_fail = below(x, threshold)
            verdict = f"fails {fails} of {args.seeds}" if correct else (
                f"passes {args.seeds - fails} of {args.seeds}")  # fmt: skip
            p = p_fail if correct else 1 - p_fail
            rows.append(
                f"| {name} ({'correct' if correct else 'wrong'}) | {criterion} | "
                f"{x.mean():.3f} ± {x.std(ddof=1):.3f} (min {x.min():.3f}, max "
                f"{x.max():.3f}) | {threshold:g} | {verdict} | {p:.1e} |"
            )
            print(rows[-1], flush=True)
    lines = [
        "# The bandit project: calibration of its behaviour criteria",
        "",
        f"`python benchmarks/grade_bandit.py --seeds {args.seeds}`: each agent on "
        f"{args.seeds} grader seeds of `track` ({bandit.RUNS} runs, {bandit.K} arms, "
        f"{bandit.STEPS} steps, the change after {bandit.CHANGE}, the last "
        f"{bandit.LAST} steps measured). The last column: the probability that a "
        "correct agent fails, or a wrong one passes, by a normal approximation of "
        "the per-seed values (mean ± sd).",
        "",
        "| agent | criterion | per seed: mean ± sd | threshold | seeds | "
        "P(wrong verdict) |",
        "|---|---|---|---|---|---|",
        *rows,
        "",
        f"Run time: {time.perf_counter() - start:.0f} s.",
        "",
    ]
    OUT.write_text("\n".join(lines))


if __name__ == "__main__":
    main()
