"""What the graders' calibration scripts share (benchmarks/grade_bandit.py,
benchmarks/grade_nstep.py, grade_windy.py, grade_policy_values.py,
grade_gridworld_env.py): loading a test submission, the normal approximation of the
probability that one seed's value falls past a threshold, and writing the result."""

from __future__ import annotations

import importlib.util
import time
from math import erfc, log, sqrt
from pathlib import Path

import numpy as np


def submitted_class(directory: Path, name: str, cls: str):
    """The class (or function) ``cls`` of the file ``directory / f"{name}.py"``."""
    spec = importlib.util.spec_from_file_location(name, directory / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, cls)


def below(values, threshold) -> float:
    """Normal approximation of P(value < threshold) from per-seed ``values``."""
    m, s = float(np.mean(values)), float(np.std(values, ddof=1))
    if s == 0:
        return float(m < threshold)
    return 0.5 * erfc((m - threshold) / (s * sqrt(2)))


def above(values, threshold) -> float:
    """Normal approximation of P(value > threshold) from per-seed ``values``."""
    m, s = float(np.mean(values)), float(np.std(values, ddof=1))
    if s == 0:
        return float(m > threshold)
    return 0.5 * erfc((threshold - m) / (s * sqrt(2)))


def above_log(values, threshold) -> float:
    """:func:`above` for positive, skewed values: from the normal approximation of
    their logarithms."""
    return above(np.log(values), log(threshold))


def write_lines(out: Path, lines: list[str], start: float) -> None:
    """Write the report ``lines`` to ``out``, with the run time since ``start``
    (a ``time.perf_counter()``)."""
    lines = [*lines, "", f"Run time: {time.perf_counter() - start:.0f} s.", ""]
    out.write_text("\n".join(lines))


def write(path: Path, title: str, blocks, start: float) -> None:
    """A calibration's markdown: ``# title``, each block (a paragraph, or a table
    as ``(header, rows)``), then the run time since ``start`` (perf_counter)."""
    lines = [f"# {title}", ""]
    for block in blocks:
        if isinstance(block, str):
            lines += [block, ""]
        else:
            header, rows = block
            lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
            lines += [*rows, ""]
    write_lines(path, lines[:-1], start)
