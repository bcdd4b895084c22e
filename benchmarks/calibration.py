"""What the graders' calibration scripts share (benchmarks/grade_bandit.py,
benchmarks/grade_nstep.py): loading a test submission, and the normal
approximation of the probability that one seed's value falls past a threshold."""

from __future__ import annotations

import importlib.util
from math import erfc, sqrt
from pathlib import Path

import numpy as np


def submitted_class(directory: Path, name: str, cls: str):
    """The class ``cls`` of the submission ``directory / f"{name}.py"``."""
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
