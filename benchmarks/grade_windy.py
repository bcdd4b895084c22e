"""Calibrate the windy-king project: its exact criteria and its SARSA criterion.

``python benchmarks/grade_windy.py [--seeds 200]`` (not part of ``make test``;
about ten minutes) writes ``benchmarks/grade_windy.md``. In this process, without
the sandbox, each submission of tests/submissions/windy-king is graded by
:func:`rlnotes.grading.windy_king.criteria`: the model criteria and *optimal
length* are exact (deterministic: a verdict has probability 0 or 1). For the
SARSA criterion, the only random one, each distinct king's-move model is trained
on ``--seeds`` grader seeds of ``SEEDS`` runs each (run seeds ``SEEDS * k ..
SEEDS * k + SEEDS - 1``; the grader's own are ``k = 0``): the criterion fails if
the largest of the runs' mean lengths exceeds ``MAX_LENGTH``. Besides the counts,
a normal approximation of the log of the per-run values gives the tail
probability (the lengths are skewed; the log is close to normal).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from calibration import above_log, submitted_class, write_lines

from rlnotes.grading import windy_king as W

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "tests" / "submissions" / "windy-king"
OUT = ROOT / "benchmarks" / "grade_windy.md"
#: Submissions that run (the hanging one is the sandbox's business).
SKIP = ("hangs.py",)


def _function(path: Path):
    """The submission's windy_model, called as the grader calls the sandbox's."""
    windy_model = submitted_class(path.parent, path.stem, "windy_model")

    def f(*args, what):
        return [np.asarray(x, dtype=float) for x in windy_model(*args)]

    return f


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=200)
    args = parser.parse_args()
    start = time.perf_counter()
    verdicts, models = [], {}
    for path in sorted(SUBMISSIONS.glob("*.py")):
        if path.name in SKIP:
            continue
        f = _function(path)
        outcomes = list(W.criteria(f))
        failed = [o.name for o in outcomes if not o.passed and o.name != "SARSA"]
        verdicts.append(f"| {path.stem} | {', '.join(failed) or 'none'} |")
        got = f(8, False, what="")
        if any(o.name == "SARSA" and "not measured" in o.detail for o in outcomes):
            continue
        key = np.asarray(got[0]).tobytes()
        models.setdefault(key, (W.as_mdp(8, False, *got), []))[1].append(path.stem)
    rows = []
    for mdp, names in models.values():
        x = np.array(W.sarsa_lengths(mdp, seeds=W.SEEDS * args.seeds))
        grader = x.reshape(args.seeds, W.SEEDS).max(axis=1)
        fails = int((grader > W.MAX_LENGTH).sum())
        p_run = above_log(x, W.MAX_LENGTH)
        p_fail = 1 - (1 - p_run) ** W.SEEDS
        correct = "loops" in names
        rows.append(
            f"| {'the correct model' if correct else 'wrong'}: {', '.join(names)} | "
            f"{x.mean():.1f} ± {x.std(ddof=1):.1f} (max {x.max():.1f}) | "
            f"{W.MAX_LENGTH:g} | fails {fails} of {args.seeds} | {p_fail:.1e} |"
        )
        print(rows[-1], flush=True)
    lines = [
        "# The windy-king project: calibration",
        "",
        f"`python benchmarks/grade_windy.py --seeds {args.seeds}`.",
        "",
        "Exact criteria (deterministic: each verdict has probability 1). The "
        "criteria each submission fails, besides SARSA (here in this process: "
        "`own code`, the sandbox's check of the imports, is not run, and "
        "uses_package fails only that one in the sandbox):",
        "",
        "| submission | fails |",
        "|---|---|",
        *verdicts,
        "",
        f"SARSA (alpha {W.ALPHA:g}, epsilon {W.EPSILON:g}, gamma 1) on each distinct "
        f"`windy_model(8, False)`: {args.seeds} grader seeds of {W.SEEDS} runs of "
        f"{W.EPISODES} episodes; a run's value is the mean length of its last "
        f"{W.LAST} episodes, and a grader seed fails if its largest run exceeds "
        f"{W.MAX_LENGTH:g}. The last column: P(the criterion fails), from a normal "
        "approximation of the log of the per-run values. The wrong models are "
        "learnable tasks too; this criterion is not aimed at them (the exact "
        "criteria fail them with certainty).",
        "",
        "| model | per run: mean ± sd | threshold | grader seeds | P(fail) |",
        "|---|---|---|---|---|",
        *rows,
    ]
    write_lines(OUT, lines, start)


if __name__ == "__main__":
    main()
