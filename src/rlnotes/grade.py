"""The autograder: ``python -m rlnotes.grade my_agent.py`` (chapter 8's assignment)
and ``python -m rlnotes.grade PROJECT file.py`` for the other chapters' projects.

Chapter 8's project (:mod:`rlnotes.grading.assignment`): the student's file runs
in a sandboxed child process (:mod:`rlnotes.grading.sandbox`), the update rules
are checked with scripted transitions (:mod:`rlnotes.grading.rules`) and the
behaviour on three grids (:mod:`rlnotes.grading.behaviour`). ``python -m
rlnotes.grade --help`` prints the contract and every criterion. The projects of
:data:`PROJECTS` (:mod:`rlnotes.grading.functions`: the student writes one
function) have their own contract: ``python -m rlnotes.grade PROJECT --help``.
"""

from __future__ import annotations

import argparse
import sys

from .grading import (
    bandit,
    dyna_q_plus,
    functions,
    gambler,
    gridworld_env,
    mc_visits,
    mountain_car,
    mrp_values,
    nstep_sarsa,
    policy_values,
    weighted_is,
    windy_king,
)
from .grading.assignment import AGENTS, NEED, SEEDS, grade
from .grading.behaviour import SAFE_EDGE
from .grading.report import Criterion, Report
from .grading.rules import CASES, SETTINGS, TOLERANCE
from .grading.sandbox import Limits

__all__ = ["PROJECTS", "Criterion", "Report", "grade", "main"]

#: The graded projects besides chapter 8's: ``python -m rlnotes.grade NAME file.py``.
PROJECTS = {
    p.name: p
    for p in [
        mrp_values.PROJECT,
        policy_values.PROJECT,
        gridworld_env.PROJECT,
        gambler.PROJECT,
        mc_visits.PROJECT,
        windy_king.PROJECT,
        nstep_sarsa.PROJECT,
        bandit.PROJECT,
        weighted_is.PROJECT,
        dyna_q_plus.PROJECT,
        mountain_car.PROJECT,
    ]
}

CONTRACT = f"""\
the contract:
  Your file defines SarsaAgent and QLearningAgent (one base class for both is
  fine) with __init__(self, lr, discount), learn(self, s, a, r, s1, t) and
  predict(self, s). Keep experiments under `if __name__ == "__main__":`.
  - The constructor gets lr and discount, and the keywords n_actions=4, epsilon
    and seed for every parameter of those names; a **kwargs constructor gets all
    three. Use seed for your own generator (np.random.default_rng(seed)).
  - States are (row, col) tuples of ints; actions 0 up, 1 down, 2 right, 3 left.
    t is True on a terminal transition only; after a time limit learn gets
    t=False and end_episode() is called, if you define it.
  - The agent has an attribute `epsilon` (the grader sets it: 1 explores
    uniformly, 0 is greedy) and an attribute `Q` with Q[s][a] the estimate of
    Q(s, a), readable for every state, also one not seen yet: a numpy array
    Q[row, col, a], a collections.defaultdict of arrays or rlnotes' QTable.

criteria, per agent (a FAIL says what failed and why):
  API           the three methods with those parameters; the constructor runs
  contract      `epsilon` and Q[s][a] exist
  terminal rule {CASES} fresh agents, epsilon 1, (lr, discount) in turn from
                {", ".join(map(str, SETTINGS))};
                after learn(s, a, r, s1, True) Q(s, a) must have moved by
                lr*(r - Q(s, a)) within {TOLERANCE:g}, also when Q(s1, .) != 0
  target rule   after learn(s, a, r, s1, False) and the next predict(s1) = a1:
                Q-learning's target r + discount*max_b Q(s1, b), SARSA's
                r + discount*Q(s1, a1): the action predict returned (drawn once)
  exploration   with epsilon 1 some actions are not greedy; with 0 all are
  assignment    train 200 episodes (at most 200 steps, lr, discount, epsilon
                0.1) from random starts (0, 0), (0, 5), (5, 0); then a greedy
                walk (epsilon 0, no learning) from each start must reach a goal
                with a discounted return within the tolerance of V*(start)
  second map    the same on the grid mirrored, a wall on the straight path,
                starts (0, 9), (0, 4), (5, 9)
  cliff         4 x 7 cliff walking (step -1, cliff -100 ends the episode), 200
                episodes, lr 0.5, gamma 1, epsilon 0.1: SARSA's greedy path must
                reach the goal with at most {SAFE_EDGE} cells on the edge (the safe
                path), Q-learning's must be the shortest, along the edge
  The last three pass if at least {NEED} of the {len(SEEDS)} seeds pass; chosen so
  that a correct agent fails with probability < 0.1 % and the wrong agents of
  tests/submissions pass with < 0.1 % (benchmarks/grade_calibration.md).

the sandbox:
  Your file runs in a child process, in an empty temporary directory with a
  clean environment, with limits on CPU time, memory ({Limits.memory} MB), output
  ({Limits.output} kB) and wall-clock time (--time-limit, --call-limit). It only answers
  the grader's questions; the environments stay with the grader, and what the
  file prints is not shown. When the grader runs as root (CI), the child runs
  as user nobody and can write only its own directory; otherwise it runs as
  you, with your rights. Exit code 0 if every criterion passes, else 1.
"""


def _chapter(project: functions.Project) -> int:
    """The chapter of a project, from its title ``chapter N: ...``."""
    return int(project.title.split(":")[0].removeprefix("chapter "))


SANDBOX = f"""\
the sandbox:
  Your file runs in a child process, in an empty temporary directory with a
  clean environment, with limits on CPU time, memory ({Limits.memory} MB), output
  ({Limits.output} kB) and wall-clock time (--time-limit, --call-limit). The grader
  keeps the hidden cases and the expected answers; only numbers, lists and arrays
  pass between it and your code. What the file prints is not shown. As root
  (CI) the child runs as user nobody. Exit code 0 if every criterion passes.
"""

PROJECT_LIST = (
    "the projects, by chapter: python -m rlnotes.grade PROJECT FILE\n"
    + "".join(
        f"  {name:<14}{p.title}\n{'':16}{functions.signature(p)}\n"
        for name, p in sorted(PROJECTS.items(), key=lambda kv: _chapter(kv[1]))
    )
    + "  (FILE alone)  chapter 8: SARSA and Q-learning, the assignment\n"
    + "  python -m rlnotes.grade PROJECT --help prints a project's contract."
)


def project_main(project: functions.Project, argv: list[str]) -> int:
    """``python -m rlnotes.grade PROJECT FILE [options]``: the report; 0 or 1."""
    parser = argparse.ArgumentParser(
        prog=f"python -m rlnotes.grade {project.name}",
        description=f"Grade the project {project.name} ({project.title}).",
        epilog=project.contract + "\n" + SANDBOX,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("file", help=f"your .py file with {project.function}")
    parser.add_argument(
        "--time-limit",
        type=float,
        default=project.limits.total,
        help=f"seconds for the whole run (default {project.limits.total:g})",
    )
    parser.add_argument(
        "--call-limit",
        type=float,
        default=project.limits.call,
        help=f"seconds for any one call (default {project.limits.call:g})",
    )
    args = parser.parse_args(argv)
    try:
        limits = Limits(total=args.time_limit, call=args.call_limit)
    except ValueError as err:
        parser.error(str(err))
    report = functions.grade(project, args.file, limits=limits, stream=sys.stdout)
    return 0 if report.passed else 1


def main(argv: list[str] | None = None) -> int:
    """``python -m rlnotes.grade FILE [options]``: print the report, return 0 or 1.

    ``python -m rlnotes.grade PROJECT FILE`` grades a project of :data:`PROJECTS`.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] in PROJECTS:
        return project_main(PROJECTS[argv[0]], argv[1:])
    parser = argparse.ArgumentParser(
        prog="python -m rlnotes.grade",
        usage="python -m rlnotes.grade [PROJECT] FILE [options]",
        description="Grade chapter 8's SARSA and Q-learning agents (FILE alone), or "
        "another chapter's project.\n\n" + PROJECT_LIST,
        epilog=CONTRACT,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("file", help="your .py file with the agent classes")
    parser.add_argument(
        "--agent",
        action="append",
        dest="agents",
        metavar="CLASS",
        choices=AGENTS,
        help="grade only this class (repeatable; default: both)",
    )
    parser.add_argument(
        "--seeds",
        type=int,
        nargs="+",
        default=list(SEEDS),
        help=f"behaviour seeds (default 0..{len(SEEDS) - 1})",
    )
    parser.add_argument(
        "--need",
        type=int,
        default=NEED,
        help=f"seeds a behaviour criterion needs (default {NEED})",
    )
    parser.add_argument(
        "--lr",
        type=float,
        default=0.1,
        help="step size of the two grid tasks (default 0.1)",
    )
    parser.add_argument(
        "--discount",
        type=float,
        default=0.95,
        help="discount of the two grid tasks (default 0.95)",
    )
    parser.add_argument(
        "--tolerance",
        type=float,
        default=0.1,
        help="allowed shortfall from V*(start) (default 0.1)",
    )
    parser.add_argument(
        "--rules-only",
        action="store_true",
        help="check the API, the contract and the rules only (quick feedback)",
    )
    parser.add_argument(
        "--time-limit",
        type=float,
        default=Limits.total,
        help=f"seconds per agent class (default {Limits.total:g})",
    )
    parser.add_argument(
        "--call-limit",
        type=float,
        default=Limits.call,
        help=f"seconds for any one call (default {Limits.call:g})",
    )
    args = parser.parse_args(argv)
    try:
        limits = Limits(total=args.time_limit, call=args.call_limit)
        report = grade(
            args.file,
            agents=args.agents or AGENTS,
            seeds=args.seeds,
            need=args.need,
            lr=args.lr,
            discount=args.discount,
            tolerance=args.tolerance,
            limits=limits,
            tasks=() if args.rules_only else None,
            stream=sys.stdout,
        )
    except (TypeError, ValueError) as err:
        parser.error(str(err))
    return 0 if report.passed else 1


if __name__ == "__main__":
    sys.exit(main())
