"""Chapter 8's graded project: SARSA and Q-learning in the lecture's template.

The contract (also in ``python -m rlnotes.grade --help`` and chapter 8):

- The file defines ``SarsaAgent`` and ``QLearningAgent`` with
  ``__init__(self, lr, discount)``, ``learn(self, s, a, r, s1, t)`` and
  ``predict(self, s)``. The grader passes ``n_actions=4``, ``epsilon`` and
  ``seed`` as keywords to every constructor parameter of those names, and all
  three to a constructor with ``**kwargs``.
- States are ``(row, col)`` tuples of ints, actions 0 up, 1 down, 2 right, 3 left;
  ``t`` is True on a terminal transition (not after a time limit; then
  ``end_episode()`` is called if the agent has it).
- The agent has an attribute ``epsilon`` that the grader sets (1: explore
  uniformly, 0: greedy) and an attribute ``Q`` with ``Q[s][a]`` its estimate of
  Q(s, a), readable for every state (a numpy array ``Q[row, col, a]``, a
  ``defaultdict`` of arrays or :class:`rlnotes.learn.agents.QTable`).

Criteria per agent: *API*, *contract*, the rule checks of
:mod:`rlnotes.grading.rules` (*terminal rule*, *target rule*, *exploration*)
and the behaviour checks of :mod:`rlnotes.grading.behaviour` (*assignment*,
*second map*, *cliff*), each passed by at least ``need`` of the ``seeds``.
The submission runs in a :class:`~rlnotes.grading.sandbox.Sandbox`.
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TextIO

from .. import _checks
from .behaviour import IllegalAction, assignment_tasks, run
from .report import Report
from .rules import CASES, check
from .sandbox import Limits, Sandbox, SandboxError, Stopped, SubmissionError
from .source import file_problem, submission

__all__ = ["AGENTS", "KINDS", "NEED", "SEEDS", "grade"]

#: The template's classes and the rule each is graded by.
KINDS = {"SarsaAgent": "sarsa", "QLearningAgent": "q"}
AGENTS = tuple(KINDS)
#: Seeds of the behaviour checks, and how many of them a criterion needs.
SEEDS = tuple(range(12))
NEED = 5
N_ACTIONS = 4


def _span(seeds: Sequence[int]) -> str:
    if len(seeds) > 2 and list(seeds) == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}..{seeds[-1]}"
    return ", ".join(map(str, seeds))


class _Agents:
    """The sandbox's agents of one class: construction, rule handles, a pool."""

    def __init__(self, box: Sandbox, name: str, injected: Sequence[str], epsilon: bool):
        self.box, self.name, self.injected, self.epsilon = box, name, injected, epsilon
        self.jobs: dict[int, str] = {}

    def make(self, lr, discount, epsilon, seed) -> int:
        values = {"n_actions": N_ACTIONS, "epsilon": epsilon, "seed": seed}
        kwargs = {k: values[k] for k in self.injected}
        what = f"{self.name}({lr:g}, {discount:g}, {_kw(kwargs)})"
        info = self.box.call("new", self.name, lr, discount, kwargs, what=what)
        if self.epsilon:
            self.box.call(
                "set_epsilon", info["id"], epsilon, what=f"agent.epsilon = {epsilon:g}"
            )
        return info["id"]

    # rlnotes.grading.rules handles
    def handle(self, lr, discount, seed):
        return _Handle(self, self.make(lr, discount, 1.0, seed))

    # rlnotes.grading.behaviour pool
    def new(self, task, seed) -> int:
        key = self.make(task.lr, task.discount, task.epsilon, seed)
        self.jobs[key] = f"{task.name}, seed {seed}"
        return key

    def steps(self, calls) -> list:
        try:
            return self.box.call("steps", list(calls), what=_what(calls))
        except SubmissionError as err:  # name the task and seed of the agent
            text = re.sub(
                r"\[agent (\d+)\] ",
                lambda m: f"({self.jobs.get(int(m.group(1)), 'agent')}) ",
                str(err),
            )
            raise SubmissionError(text) from None

    def greedy(self, keys) -> None:
        if self.epsilon:
            self.box.call("set_epsilons", list(keys), 0.0, what="agent.epsilon = 0")


def _kw(kwargs) -> str:
    return ", ".join(f"{k}={v!r}" for k, v in kwargs.items())


def _what(calls) -> str:
    """For a message: a step of training or a greedy walk (the child names the call)."""
    learning = any(learns for _, learns, _ in calls)
    return "a training step" if learning else "a greedy walk"


class _Handle:
    def __init__(self, agents: _Agents, key: int):
        self.agents, self.key = agents, key

    def learn(self, s, a, r, s1, t):
        self.agents.box.call(
            "learn",
            self.key,
            s,
            a,
            r,
            s1,
            t,
            what=f"learn({s}, {a}, {r:.3f}, {s1}, {t})",
        )

    def predict(self, s):
        a = self.agents.box.call("predict", self.key, s, what=f"predict({s})")
        if isinstance(a, dict):
            raise IllegalAction(f"predict({s}) returned {a['illegal']}, not an integer")
        if not 0 <= a < N_ACTIONS:
            raise IllegalAction(f"predict({s}) returned {a}, not an action 0..3")
        return a

    def q(self, s):
        values = self.agents.box.call("q", self.key, s, N_ACTIONS, what=f"Q[{s}]")
        if isinstance(values, dict):
            raise IllegalAction(f"Q[{s}][a] is {values['bad']}, not a number")
        return values

    def set_epsilon(self, value):
        self.agents.box.call(
            "set_epsilon", self.key, value, what=f"agent.epsilon = {value:g}"
        )


def grade(
    source,
    *,
    agents: Sequence[str] = AGENTS,
    seeds: Sequence[int] = SEEDS,
    need: int = NEED,
    lr: float = 0.1,
    discount: float = 0.95,
    tolerance: float = 0.1,
    cases: int = CASES,
    limits: Limits | None = None,
    tasks: Sequence[str] | None = None,
    stream: TextIO | None = None,
) -> Report:
    """Grade the agents of a submission; see the module docstring for the contract.

    Parameters
    ----------
    source : str, Path or module
        The student's ``.py`` file, or a module (in a notebook ``__main__``: the
        cells that define the classes are graded as one file).
    agents : sequence of str
        Class names to grade, from ``SarsaAgent`` and ``QLearningAgent``.
    seeds, need : sequence of int, int
        A behaviour criterion passes if at least ``need`` of the ``seeds`` pass.
    lr, discount : float
        Step size and discount of the two grid tasks (the cliff: 0.5 and 1).
    tolerance : float
        How far below ``V*(start)`` a greedy walk's discounted return may be.
    cases : int
        Rule-check cases per agent (:mod:`rlnotes.grading.rules`).
    limits : Limits, optional
        The sandbox's time, memory and output limits (default ``Limits()``).
    tasks : sequence of str, optional
        Behaviour tasks to run (default all: ``"assignment"``, ``"second map"``,
        ``"cliff"``; ``()`` checks the rules only, for quick feedback).
    stream : file, optional
        Print each criterion there as it completes (``python -m rlnotes.grade``:
        standard output).

    Examples
    --------
    >>> import rlnotes.grading.assignment as project
    >>> report = project.grade("no_such_file.py")
    >>> report.criteria[0].detail
    'no such file: no_such_file.py'
    """
    limits = Limits() if limits is None else limits
    if not isinstance(limits, Limits):
        raise TypeError(f"limits must be a Limits, got {limits!r}")
    seeds = [int(s) for s in seeds]
    if not seeds:
        raise ValueError("seeds must not be empty")
    _checks.positive_int("need", need)
    if need > len(seeds):
        raise ValueError(
            f"need ({need}) must be at most the number of seeds ({len(seeds)})"
        )
    _checks.positive_int("cases", cases)
    if not tolerance >= 0:
        raise ValueError(f"tolerance must be >= 0, got {tolerance!r}")
    if isinstance(agents, str):
        raise TypeError("agents must be a sequence of class names, not a str")
    names = ("assignment", "second map", "cliff")
    if tasks is not None and (isinstance(tasks, str) or set(tasks) - set(names)):
        raise ValueError(
            f"tasks must be a sequence of names from {names}, got {tasks!r}"
        )
    unknown = [a for a in agents if a not in KINDS]
    if unknown:
        raise ValueError(f"agents must be among {list(KINDS)}, got {unknown}")
    lr = _checks.unit_interval("lr", lr, open_low=True)
    discount = _checks.unit_interval("discount", discount)
    with tempfile.TemporaryDirectory(prefix="rlnotes-grade-") as folder:
        path, name = submission(source, agents, Path(folder))
        report = Report(name, stream=stream)
        report.start(
            [
                f"rlnotes.grade: {name} (chapter 8: SARSA and Q-learning)",
                f"rule checks: {cases} cases per agent; behaviour: seeds {_span(seeds)}"
                f", need {need}; lr={lr:g}, discount={discount:g}, tolerance "
                f"{tolerance:g}",
                f"sandbox: {limits.total:g} s per agent, {limits.call:g} s per call, "
                f"{limits.memory} MB, {limits.output} kB of output",
                "",
            ]
        )
        why = file_problem(path)
        if why:
            report.add("", "import", False, why)
            report.finish()
            return report
        options = dict(seeds=seeds, need=need, lr=lr, discount=discount,
                       tolerance=tolerance, cases=cases, tasks=tasks)  # fmt: skip
        for i, agent in enumerate(agents):
            with Sandbox(path, limits) as box:
                try:
                    classes = box.open()
                except SandboxError as err:
                    report.add(
                        "",
                        "import",
                        False,
                        str(err).removeprefix("importing the file: "),
                    )
                    break
                if i == 0:
                    report.add("", "import", True, f"{name} imports ({box.privileges})")
                _grade_agent(report, box, agent, classes, options)
        report.finish()
        return report


def _grade_agent(report: Report, box: Sandbox, name: str, classes, o) -> None:
    kind = KINDS[name]
    add = lambda *args, **kw: report.add(name, *args, **kw)  # noqa: E731
    try:
        api = box.call("api", name, what=f"inspecting {name}")
        if api.get("missing"):
            add("API", False, f"class {name} not found (classes in the file: "
                f"{', '.join(api['classes']) or 'none'})")  # fmt: skip
            return
        if api["problems"]:
            add("API", False, "; ".join(api["problems"]))
            return
        injected = api["injected"]
        values = {"n_actions": N_ACTIONS, "epsilon": 0.1, "seed": 0}
        kwargs = {k: values[k] for k in injected}
        try:
            what = f"{name}({o['lr']:g}, {o['discount']:g}, {_kw(kwargs)})"
            info = box.call("new", name, o["lr"], o["discount"], kwargs, what=what)
        except SubmissionError as err:
            add(
                "API",
                False,
                f"{err} (the grader passes n_actions, epsilon and "
                "seed only to parameters of those names, or all three to **kwargs)",
            )
            return
        shown = ", ".join(injected) if injected else "nothing injected"
        add("API", True, f"__init__(lr, discount) [+ {shown}], learn(s, a, r, s1, t), "
            "predict(s)")  # fmt: skip
        problems = []
        if not info["epsilon"]:
            like = info["like"]
            problems.append(
                "no `epsilon` attribute: evaluation cannot switch exploration off"
                + (
                    f" (found {', '.join('`' + n + '`' for n in like)}: rename it to "
                    "`epsilon`)"
                    if like
                    else ""
                )  # fmt: skip
            )
        if not info["Q"]:
            problems.append("no `Q` attribute: the rule checks read Q(s, a) as Q[s][a]")
        else:
            try:
                _Handle(_Agents(box, name, injected, False), info["id"]).q((0, 0))
            except (SubmissionError, IllegalAction) as err:
                problems.append(
                    f"Q[s][a] cannot be read for s = (0, 0): {err} (Q[s] must exist "
                    "for every state: a numpy array Q[row, col, a] or a defaultdict)"
                )
        if problems:
            add("contract", False, "; ".join(problems))
            add("rules", False, "not run: the contract is not met")
            return
        add("contract", True, "`epsilon` can be set, Q[s][a] reads numbers")
        agents = _Agents(box, name, injected, True)
        for finding in check(agents.handle, kind, cases=o["cases"]):
            add(finding.name, finding.passed, finding.detail)
        tasks = assignment_tasks(kind, o["lr"], o["discount"], o["tolerance"])
        if o["tasks"] is not None:
            tasks = [task for task in tasks if task.name in o["tasks"]]
        jobs = [(task, seed) for task in tasks for seed in o["seeds"]]
        walks = run(agents, jobs)
    except Stopped as err:
        add("runs", False, str(err))
        return
    except (SubmissionError, IllegalAction) as err:
        add("runs", False, str(err))
        return
    by_task = {task.name: [] for task in tasks}
    for (task, seed), walk in zip(jobs, walks, strict=True):
        why = "; ".join(filter(None, (task.judge(task, w) for w in walk)))
        by_task[task.name].append((seed, why))
    for task in tasks:
        rows = by_task[task.name]
        failed = [(seed, why) for seed, why in rows if why]
        passed = len(rows) - len(failed)
        add(
            task.name,
            passed >= o["need"],
            f"{passed} of {len(rows)} seeds pass on {task.describe} (need {o['need']})",
            notes=[f"seed {seed}: {why}" for seed, why in failed],
            failed_seeds=[seed for seed, _ in failed],
        )
