"""Time the chapter projects' graders: the slowest call of each correct submission.

``python benchmarks/grade_projects.py [--load 4]`` (not part of ``make test``;
about a minute) writes ``benchmarks/grade_projects.md``. Every submission of
``tests/submissions/<project>/`` whose docstring starts with "Correct" is graded
in the sandbox with its project's limits, once alone and once as one of
``--load`` graders running at the same time (on a 2-core machine already shared,
that is a loaded machine). The table gives the slowest call (wall clock, as the
per-call limit counts it) and the headroom: the per-call limit over that time.
"""

from __future__ import annotations

import argparse
import ast
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from rlnotes import grade
from rlnotes.grading import functions

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "tests" / "submissions"
OUT = ROOT / "benchmarks" / "grade_projects.md"


def correct(project: str) -> list[Path]:
    """The submissions of ``project`` whose docstring starts with "Correct"."""
    files = sorted((SUBMISSIONS / project).glob("*.py"))
    return [
        f
        for f in files
        if (ast.get_docstring(ast.parse(f.read_text())) or "").startswith("Correct")
    ]


def slowest(project: str, path: Path) -> tuple[bool, float, str, float]:
    """``(passed, slowest call s, its call, whole run s)`` of one grading."""
    start = time.perf_counter()
    report = functions.grade(grade.PROJECTS[project], path)
    seconds, what = report.slowest
    return report.passed, seconds, what, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--load", type=int, default=4, help="graders at once")
    args = parser.parse_args()
    rows, load = [], os.getloadavg()[0]
    for project in grade.PROJECTS:
        limit = grade.PROJECTS[project].limits.call
        for path in correct(project):
            alone = slowest(project, path)
            with ProcessPoolExecutor(args.load) as pool:
                loaded = list(pool.map(slowest, [project] * args.load,
                                       [path] * args.load))  # fmt: skip
            worst = max(loaded, key=lambda r: r[1])
            passed = alone[0] and all(r[0] for r in loaded)
            rows.append(
                f"| {project} | {path.name} | {'yes' if passed else 'NO'} | "
                f"{alone[1]:.2f} | {worst[1]:.2f} | `{worst[2]}` | {limit:g} | "
                f"{limit / worst[1]:.0f}x | {worst[3]:.1f} |"
            )
            print(rows[-1], flush=True)
    lines = [
        "# The projects' graders: time per call",
        "",
        f"`python benchmarks/grade_projects.py --load {args.load}`: each correct "
        "submission graded alone, then as one of "
        f"{args.load} graders at once, on 2 cores with a load average of {load:.1f} "
        "before the run. Seconds of wall clock.",
        "",
        "| project | submission | passes | slowest call alone | under load | "
        "that call | call limit | headroom | whole run under load |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
    ]
    OUT.write_text("\n".join(lines))


if __name__ == "__main__":
    main()
