"""Calibrate the gridworld-env project's slip criterion: false fails and passes.

``python benchmarks/grade_gridworld_env.py [--seeds 200]`` (not part of ``make
test``; a few minutes) writes ``benchmarks/grade_gridworld_env.md``. The slip
criterion samples :data:`~rlnotes.grading.gridworld_env.SAMPLES` steps from
each of two cells and tests each outcome's share against
:func:`~rlnotes.grading.gridworld_env.slip_bounds`. Two measures: the exact
binomial probability that a correct environment's share falls outside the
bounds, and that a wrong one's falls inside, for each outcome; and, in this
process without the sandbox (:class:`rlnotes.grading.functions.LocalObjects`,
the same :func:`~rlnotes.grading.gridworld_env.slip_check`), the verdict of
each submission of tests/submissions/gridworld-env named below (a file, or one
mistake of its mistakes.json) on ``--seeds`` grader seeds.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np
from calibration import submitted_class, write
from scipy.stats import binom

from rlnotes.grading import gridworld_env as ge
from rlnotes.grading.functions import LocalObjects

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "tests" / "submissions" / "gridworld-env"
OUT = ROOT / "benchmarks" / "grade_gridworld_env.md"
#: submission -> is it correct?
SUBMITTED = {"table": True, "transition_table": True, "double_slip": False,
             "aimed_reward": False}  # fmt: skip


def submission(name: str, folder: Path):
    """The class of a submission: its file, or its entry in mistakes.json (one
    mistake in a correct file) written to ``folder``."""
    if not (SUBMISSIONS / f"{name}.py").exists():
        spec = json.loads((SUBMISSIONS / "mistakes.json").read_text())
        text = (SUBMISSIONS / spec["base"]).read_text()
        for old, new in spec["mistakes"][f"{name}.py"]["replace"]:
            text = text.replace(old, new)
        (folder / f"{name}.py").write_text(text)
        return submitted_class(folder, name, "GridWorld4x3")
    return submitted_class(SUBMISSIONS, name, "GridWorld4x3")


def _counts(p_graded: float, n: int) -> tuple[float, float]:
    low, high = ge.slip_bounds(p_graded, n)
    return np.ceil(low * n), np.floor(high * n)  # the counts that pass


def outside(p_true: float, p_graded: float, n: int = ge.SAMPLES) -> float:
    """P(the share of an outcome of probability ``p_true`` falls outside the
    bounds of ``p_graded``), exact binomial."""
    low, high = _counts(p_graded, n)
    return float(binom.cdf(low - 1, n, p_true) + binom.sf(high, n, p_true))


def inside(p_true: float, p_graded: float, n: int = ge.SAMPLES) -> float:
    """P(the share falls inside the bounds of ``p_graded``), exact binomial."""
    low, high = _counts(p_graded, n)
    return float(binom.pmf(np.arange(low, high + 1), n, p_true).sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=200)
    args = parser.parse_args()
    start = time.perf_counter()
    p, side = 1 - ge.SLIP, ge.SLIP / 2
    correct_fail = 1 - ((1 - outside(p, p)) * (1 - outside(side, side)) ** 2) ** 2
    double_pass = inside(1 - 2 * ge.SLIP, p)  # the intended share alone
    exact = [
        f"| intended move, p = {p:g} | {outside(p, p):.1e} |",
        f"| each side, p = {side:g} | {outside(side, side):.1e} |",
        f"| any of the 6 outcomes (a correct environment fails) | {correct_fail:.1e} |",
        f"| slip to each side with {ge.SLIP:g} (intended {1 - 2 * ge.SLIP:g}): its "
        f"intended share inside the bounds (a wrong one passes) | {double_pass:.1e} |",
    ]
    rows = []
    for name, correct in SUBMITTED.items():
        with tempfile.TemporaryDirectory(prefix="grade-gridworld-") as folder:
            cls = submission(name, Path(folder))
        fails = sum(bool(ge.slip_check(LocalObjects(cls), seed)[0])
                    for seed in range(args.seeds))  # fmt: skip
        verdict = f"fails {fails}" if correct else f"passes {args.seeds - fails}"
        kind = "correct" if correct else "wrong"
        rows.append(f"| {name} ({kind}) | {verdict} of {args.seeds} |")
        print(rows[-1], flush=True)
    intro = (
        f"`python benchmarks/grade_gridworld_env.py --seeds {args.seeds}`. The slip "
        f"criterion: {ge.SAMPLES} steps (slip {ge.SLIP:g}) from each of "
        f"{len(ge.SLIP_PAIRS)} cells, every step one the model allows, and the "
        f"share of each outcome within {ge.WIDTH:g} standard deviations of its "
        "probability. Exact binomial probabilities of a wrong verdict:"
    )
    graded = (
        f"The submissions, graded by the same check on {args.seeds} grader seeds "
        "(in this process, without the sandbox; aimed_reward fails on its rewards, "
        "not on a share):"
    )
    blocks = [intro, (("outcome", "P(share outside the bounds)"), exact), graded,
              (("submission", "seeds"), rows)]  # fmt: skip
    title = "The gridworld-env project: calibration of its slip criterion"
    write(OUT, title, blocks, start)


if __name__ == "__main__":
    main()
