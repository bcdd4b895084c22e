"""The grader's report: one PASS/FAIL line per criterion, printed as it completes."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TextIO

__all__ = ["Criterion", "Report"]


@dataclass(frozen=True)
class Criterion:
    """One line of the report: who, what, PASS or FAIL, and why.

    ``failed_seeds``: for a per-seed criterion, the seeds that did not meet it
    (it may still pass, if enough others did).
    """

    agent: str  # "" for the file itself
    name: str
    passed: bool
    detail: str
    notes: tuple[str, ...] = ()
    failed_seeds: tuple[int, ...] = ()


@dataclass
class Report:
    """All criteria of one graded file; ``passed`` if all of them passed.

    With ``stream`` set, :meth:`add` prints each criterion's lines at once (and
    flushes), so a long run shows its progress; :meth:`text` is the whole report.
    """

    name: str
    header: list[str] = field(default_factory=list)
    criteria: list[Criterion] = field(default_factory=list)
    stream: TextIO | None = None
    #: (seconds, what) of the submission's slowest answer, wall clock
    slowest: tuple[float, str] = (0.0, "")

    @property
    def passed(self) -> bool:
        return bool(self.criteria) and all(c.passed for c in self.criteria)

    def start(self, header: list[str]) -> None:
        self.header = list(header)
        self._emit(self.header)

    def add(self, agent, name, passed, detail, notes=(), failed_seeds=()) -> bool:
        previous = self.criteria[-1].agent if self.criteria else None
        c = Criterion(
            agent, name, bool(passed), detail, tuple(notes), tuple(failed_seeds)
        )
        self.criteria.append(c)
        self._emit(self._lines(c, previous))
        return c.passed

    def finish(self) -> None:
        self._emit([self._result()])

    def _emit(self, lines) -> None:
        if self.stream is not None:
            for line in lines:
                print(line, file=self.stream)
            self.stream.flush()

    @staticmethod
    def _lines(c: Criterion, previous) -> list[str]:
        lines = []
        if c.agent != previous and c.agent:
            lines.append(c.agent)
        indent = "  " if c.agent else ""
        verdict = "PASS" if c.passed else "FAIL"
        lines.append(f"{indent}{verdict}  {c.name:<15} {c.detail}")
        lines.extend(f"{indent}        {note}" for note in c.notes)
        return lines

    def _result(self) -> str:
        failed = sum(not c.passed for c in self.criteria)
        total = len(self.criteria)
        if self.passed:
            return f"RESULT: PASS (all {total} criteria)"
        return f"RESULT: FAIL ({failed} of {total} criteria failed)"

    def text(self) -> str:
        """The report as printed by ``python -m rlnotes.grade``."""
        lines = list(self.header)
        previous = None
        for c in self.criteria:
            lines.extend(self._lines(c, previous))
            previous = c.agent
        lines.append(self._result())
        return "\n".join(lines)
