"""Graded projects whose submission is one function: the runner they share.

A :class:`Project` names the function the student writes, the parameters the
grader calls it with and its criteria: ``criteria(f)`` yields one
:class:`Outcome` per criterion, where ``f(*args, what=...)`` calls the
submission's function in the :class:`~rlnotes.grading.sandbox.Sandbox`. Only
numbers, lists and numpy arrays cross the pipe, both ways; the hidden cases and
the expected answers stay in the grader. :func:`grade` prints each criterion as
it completes (:class:`~rlnotes.grading.report.Report`).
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

__all__ = ["BadResult", "Function", "Outcome", "Project", "grade", "vector"]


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
    if isinstance(value, np.ndarray):
        return {"array": value.tolist()}
    if isinstance(value, np.generic):
        return value.item()
    return value


def _decode(value, what: str):
    if isinstance(value, dict):
        if "array" in value:
            return np.array(value["array"])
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
    contract: str = ""  # for --help and the chapter
    #: packages the file must not use (the project asks for the computation itself)
    forbidden: tuple[str, ...] = ("rlnotes",)
    #: 20 s per call: 10x the slowest correct submission's slowest call on a
    #: loaded machine (benchmarks/grade_projects.md)
    limits: Limits = Limits(total=60.0, call=20.0)


def vector(x, digits: int = 4, shown: int = 6) -> str:
    """``[0.1234, -2.0000, ...]``: a short form of a vector for a message."""
    x = np.asarray(x, dtype=float).ravel()
    items = [f"{v:.{digits}f}" for v in x[:shown]]
    more = f", ... ({len(x)} entries)" if len(x) > shown else ""
    return "[" + ", ".join(items) + more + "]"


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


def _run(project: Project, box: Sandbox, report: Report) -> None:
    signature = ", ".join([*project.params, *(f"{k}=..." for k in project.keywords)])
    call = f"{project.function}({signature})"
    try:
        api = box.call(
            "function",
            project.function,
            list(project.params),
            list(project.keywords),
            what=f"inspecting {project.function}",
        )
        if api.get("missing"):
            found = ", ".join(api["functions"]) or "none"
            report.add("", "API", False, f"function {project.function} not found "
                       f"(functions in the file: {found})")  # fmt: skip
            return
        if api["problems"]:
            report.add("", "API", False, "; ".join(api["problems"]))
            return
        report.add("", "API", True, f"{call} is defined")
        for outcome in project.criteria(Function(box, project.function)):
            report.add("", outcome.name, outcome.passed, outcome.detail, outcome.notes)
        if project.forbidden:
            used = box.call("modules", list(project.forbidden), what="listing imports")
            names = ", ".join(project.forbidden)
            report.add("", "own code", not used, f"the file uses {', '.join(used)}: "
                       "this project asks for the computation itself" if used else
                       f"the file does not import {names}")  # fmt: skip
    except (Stopped, SubmissionError, BadResult) as err:
        report.add("", "runs", False, str(err))
