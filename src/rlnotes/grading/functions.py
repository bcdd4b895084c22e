"""Graded projects whose submission is one function or one class: their runner.

A :class:`Project` names the function the student writes, the parameters the
grader calls it with and its criteria: ``criteria(f)`` yields one
:class:`Outcome` per criterion, where ``f(*args, what=...)`` calls the
submission's function in the :class:`~rlnotes.grading.sandbox.Sandbox`. A
project with ``methods`` asks for a class instead, and ``criteria`` gets
:class:`Objects`: instances made and kept in the sandbox, their methods called
in batches. Only numbers, lists and numpy arrays cross the pipe, both ways; the
hidden cases, the environments and the expected answers stay in the grader.
:func:`grade` prints each criterion as it completes
(:class:`~rlnotes.grading.report.Report`).
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from .report import Report
from .sandbox import Limits, Sandbox, SandboxError, Stopped, SubmissionError
from .source import file_problem, submission

__all__ = [
    "BadResult",
    "Function",
    "LocalObjects",
    "Objects",
    "Outcome",
    "Project",
    "action",
    "answer_vector",
    "grade",
    "outcome",
    "q_table",
    "vector",
]


class BadResult(Exception):
    """The function returned something that is not numbers or arrays."""


@dataclass(frozen=True)
class Outcome:
    """One criterion of a function project: name, passed, detail, notes."""

    name: str
    passed: bool
    detail: str
    notes: tuple[str, ...] = ()


def _encode(value):
    if isinstance(value, dict):
        return {"dict": {k: _encode(v) for k, v in value.items()}}
    if isinstance(value, np.ndarray):
        return {"array": value.tolist()}
    if isinstance(value, np.generic):
        return value.item()
    return value


def _plain(value):
    """``value`` as it would cross the pipe: copies, arrays as ``{"array": list}``,
    dicts as ``{"dict": ...}``."""
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {"dict": {k: _plain(v) for k, v in value.items()}}
    return _encode(value)


def _decode(value, what: str):
    if isinstance(value, dict):
        if "array" in value:
            return np.array(value["array"])
        if "dict" in value:
            return {k: _decode(v, what) for k, v in value["dict"].items()}
        raise BadResult(f"{what} returned {value.get('bad')}, not numbers or arrays")
    if isinstance(value, list):
        return [_decode(v, what) for v in value]
    return value


class Function:
    """The submission's function, called in the sandbox: ``f(*args, what=...)``.

    Raises :class:`~rlnotes.grading.sandbox.SubmissionError` (the function raised),
    :class:`BadResult` or :class:`~rlnotes.grading.sandbox.Stopped`.
    """

    def __init__(self, box: Sandbox, name: str):
        self.box, self.name = box, name

    def __call__(self, *args, what: str, **kwargs):
        args = [_encode(a) for a in args]
        kwargs = {k: _encode(v) for k, v in kwargs.items()}
        return _decode(self.box.call("call", self.name, args, kwargs, what=what), what)


class Objects:
    """Instances of the submission's class ``name``, kept in the sandbox.

    ``new(*args, what=..., **kwargs)`` makes one and returns its key;
    ``invoke([(key, method, args), ...], what=...)`` calls the methods in turn
    (``args`` None reads the attribute ``method``; a fourth item, a dict, gives
    keyword arguments) and returns their results.
    """

    def __init__(self, box: Sandbox, name: str):
        self.box, self.name = box, name

    def new(self, *args, what: str, **kwargs) -> int:
        args = [_encode(a) for a in args]
        kwargs = {k: _encode(v) for k, v in kwargs.items()}
        return self.box.call("make", self.name, args, kwargs, what=what)

    def invoke(self, calls, *, what: str) -> list:
        return _decode(self.box.call("invoke", _calls(calls), what=what), what)

    def typed(self, calls, *, what: str) -> list:
        """:meth:`invoke`, each result as ``[kind, value]``: ``kind`` its type
        (``"tuple[int, int]"``, ``"dict"``, a gymnasium space's repr), ``value``
        its plain data (None where it is none)."""
        return _decode(self.box.call("typed", _calls(calls), what=what), what)


def _calls(calls) -> list:
    """``(key, method, args)`` or ``(key, method, args, kwargs)`` as sent."""
    return [
        [key, method, None if args is None else [_encode(a) for a in args],
         *(_encode(k) for k in kwargs)]
        for key, method, args, *kwargs in calls
    ]  # fmt: skip


class LocalObjects:
    """:class:`Objects` of a class in this process (calibration, tests): the same
    answers, without a sandbox; results pass through the same plain-data form.

    Examples
    --------
    >>> class Counter:
    ...     def __init__(self, start):
    ...         self.n = start
    ...     def add(self, k):
    ...         self.n += k
    >>> pool = LocalObjects(Counter)
    >>> key = pool.new(2, what="Counter(2)")
    >>> pool.invoke([(key, "add", [3]), (key, "n", None)], what="add")
    [None, 5]
    """

    def __init__(self, cls):
        self.cls, self.objects = cls, []

    def new(self, *args, what: str, **kwargs) -> int:
        self.objects.append(self.cls(*args, **kwargs))
        return len(self.objects) - 1

    def invoke(self, calls, *, what: str) -> list:
        out = []
        for key, method, args, *kwargs in calls:
            value = getattr(self.objects[key], method)
            if args is not None:
                value = value(*args, **(kwargs[0] if kwargs else {}))
            out.append(_plain(value))
        return _decode(out, what)

    def typed(self, calls, *, what: str) -> list:
        """:meth:`invoke` as ``[kind, value]`` pairs; the kind is not known here
        (None)."""
        return [[None, value] for value in self.invoke(calls, what=what)]


@dataclass(frozen=True)
class Project:
    """A graded project: ``function(*params, **keywords)`` and its criteria."""

    name: str  # as on the command line: python -m rlnotes.grade NAME file.py
    title: str  # for the report's first line
    function: str
    params: tuple[str, ...]
    keywords: tuple[str, ...]
    criteria: Callable[[Function], Iterator[Outcome]]
    header: tuple[str, ...] = ()
    #: a class project: {method: its parameters after self}; ``function`` is then
    #: the class, ``params``/``keywords`` its constructor's, and ``criteria`` gets
    #: :class:`Objects`
    methods: dict[str, tuple[str, ...]] | None = None
    contract: str = ""  # for --help and the chapter
    #: packages the file must not use (the project asks for the computation itself)
    forbidden: tuple[str, ...] = ("rlnotes",)
    #: 20 s per call: 10x the slowest correct submission's slowest call on a
    #: loaded machine (benchmarks/grade_projects.md)
    limits: Limits = Limits(total=60.0, call=20.0)


def outcome(name: str, failed: list[str], detail: str) -> Outcome:
    """The :class:`Outcome` of a criterion checked on several cases: passed if no
    message is in ``failed``; the first three messages become its notes.

    Examples
    --------
    >>> outcome("rule", ["a", "b", "c", "d"], "4 cases").notes
    ('a', 'b', 'c', '... and 1 more')
    """
    notes = tuple(failed[:3])
    if len(failed) > 3:
        notes += (f"... and {len(failed) - 3} more",)
    return Outcome(name, not failed, detail, notes)


def action(a, n_actions: int, what: str) -> int:
    """``a``, an action ``predict`` returned, if it is an int in 0..n_actions-1;
    else :class:`BadResult` naming ``what``.

    >>> action(2, 3, "step 1")
    2
    >>> action(3.0, 3, "step 1")
    Traceback (most recent call last):
    ...
    rlnotes.grading.functions.BadResult: step 1: predict returned 3.0, not an actio...
    """
    if isinstance(a, bool) or not isinstance(a, int) or not 0 <= a < n_actions:
        raise BadResult(
            f"{what}: predict returned {a!r}, not an action 0..{n_actions - 1}"
        )
    return a


def q_table(value, shape: tuple[int, int]) -> np.ndarray:
    """A submission's ``Q`` as a float array of ``shape`` (states, actions); else
    :class:`BadResult` saying what it is instead."""
    try:
        q = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise BadResult(f"Q is {value!r:.60}, not {shape[0]} rows of numbers") from None
    if q.shape != shape:
        raise BadResult(f"Q has shape {q.shape}, expected {shape}")
    return q


def vector(x, digits: int = 4, shown: int = 6) -> str:
    """``[0.1234, -2.0000, ...]``: a short form of a vector for a message."""
    x = np.asarray(x, dtype=float).ravel()
    items = [f"{v:.{digits}f}" for v in x[:shown]]
    more = f", ... ({len(x)} entries)" if len(x) > shown else ""
    return "[" + ", ".join(items) + more + "]"


def answer_vector(f: Function, *args, n: int, what: str, explain=None):
    """``f(*args)`` as a float array of ``n`` finite numbers, or the message why
    not: ``(array, "")`` or ``(None, message)``. ``explain(got)``, if given, may
    say why an answer is not finite (``""``: the general message)."""
    try:
        got = f(*args, what=what)
    except (SubmissionError, BadResult) as err:
        return None, str(err)
    try:
        got = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        return None, f"{what} returned {got!r:.80}, not a vector of numbers"
    if got.shape != (n,):
        return None, (f"{what} returned shape {got.shape}, expected ({n},): one "
                      "value per state")  # fmt: skip
    if not np.isfinite(got).all():
        why = explain(got) if explain is not None else ""
        return None, why or f"{what} returned {vector(got)}: not finite"
    return got, ""


def grade(
    project: Project,
    source,
    *,
    limits: Limits | None = None,
    stream: TextIO | None = None,
) -> Report:
    """Grade ``source`` (a .py file or a module) for ``project``; the report.

    Examples
    --------
    >>> from rlnotes.grading import mrp_values
    >>> report = grade(mrp_values.PROJECT, "no_such_file.py")
    >>> report.criteria[0].detail
    'no such file: no_such_file.py'
    """
    limits = project.limits if limits is None else limits
    if not isinstance(limits, Limits):
        raise TypeError(f"limits must be a Limits, got {limits!r}")
    with tempfile.TemporaryDirectory(prefix="rlnotes-grade-") as folder:
        path, name = submission(source, [project.function], Path(folder))
        report = Report(name, stream=stream)
        report.start(
            [
                f"rlnotes.grade {project.name}: {name} ({project.title})",
                *project.header,
                f"sandbox: {limits.total:g} s in all, {limits.call:g} s per call, "
                f"{limits.memory} MB, {limits.output} kB of output",
                "",
            ]
        )
        why = file_problem(path)
        if why:
            report.add("", "import", False, why)
            report.finish()
            return report
        with Sandbox(path, limits) as box:
            try:
                box.open()
            except SandboxError as err:
                why = str(err).removeprefix("importing the file: ")
                report.add("", "import", False, why)
            else:
                report.add("", "import", True, f"{name} imports ({box.privileges})")
                _run(project, box, report)
            report.slowest = box.slowest
        report.finish()
        return report


def signature(project: Project) -> str:
    """``f(a, b=...)``, or for a class ``C(a, b=...) with m(x), n()``."""
    args = ", ".join([*project.params, *(f"{k}=..." for k in project.keywords)])
    text = f"{project.function}({args})"
    if project.methods is None:
        return text
    methods = ", ".join(f"{m}({', '.join(a)})" for m, a in project.methods.items())
    return f"{text} with {methods}"


def _run(project: Project, box: Sandbox, report: Report) -> None:
    kind = "function" if project.methods is None else "class"
    try:
        extra = [] if project.methods is None else [project.methods]
        api = box.call(
            "function" if project.methods is None else "class_api",
            project.function,
            list(project.params),
            list(project.keywords),
            *extra,
            what=f"inspecting {project.function}",
        )
        if api.get("missing"):
            plural = "classes" if project.methods else "functions"
            found = ", ".join(api[plural]) or "none"
            report.add("", "API", False, f"{kind} {project.function} not found "
                       f"({plural} in the file: {found})")  # fmt: skip
            return
        if api["problems"]:
            report.add("", "API", False, "; ".join(api["problems"]))
            return
        report.add("", "API", True, f"{signature(project)} is defined")
        made = Function if project.methods is None else Objects
        for outcome in project.criteria(made(box, project.function)):
            report.add("", outcome.name, outcome.passed, outcome.detail, outcome.notes)
        if project.forbidden:
            used = box.call("modules", list(project.forbidden), what="listing imports")
            names = ", ".join(project.forbidden)
            report.add("", "own code", not used, f"the file uses {', '.join(used)}: "
                       "this project asks for the computation itself" if used else
                       f"the file does not import {names}")  # fmt: skip
    except (Stopped, SubmissionError, BadResult) as err:
        report.add("", "runs", False, str(err))
