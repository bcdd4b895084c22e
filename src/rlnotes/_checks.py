"""Input validation shared by the models, policies and algorithms.

Every public constructor and function validates at the boundary with these helpers,
so that bad input fails loudly with a message naming what is wrong, and the code
inside can trust its arrays. Nothing is silently normalised.
"""

from __future__ import annotations

from collections.abc import Sequence
from numbers import Real

import numpy as np

ATOL = 1e-8  # tolerance for "sums to one"


def real_array(name: str, value, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """A read-only float copy of ``value``; checks dtype, shape and finiteness."""
    if isinstance(value, str | bytes):
        raise TypeError(f"{name} must be an array of numbers, got a string")
    if value is None:
        raise TypeError(f"{name} must be an array of numbers, got None")
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise TypeError(f"{name} must be an array of numbers: {err}") from None
    if shape is not None and arr.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        where = [int(i) for i in np.argwhere(~np.isfinite(arr))[0]]
        at = f" (first at {name}{where})" if where else ""
        raise ValueError(f"{name} contains NaN or infinite entries{at}")
    arr.flags.writeable = False
    return arr


def square_ndim(name: str, value, ndim: int) -> np.ndarray:
    """A read-only, non-empty float array with ``ndim`` dimensions."""
    arr = real_array(name, value)
    if arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} is empty (shape {arr.shape}); a model needs states")
    return arr


def stochastic_rows(name: str, P: np.ndarray, labels, skip=None) -> None:
    """Check that every row along the last axis is a probability distribution.

    ``labels(index)`` turns the index of a row into words for the error message;
    rows where ``skip[index]`` is true are not checked (unavailable actions).
    """
    if np.any(P < 0):
        index = tuple(int(i) for i in np.argwhere(P < 0)[0])
        raise ValueError(
            f"{name} row {labels(index[:-1])} has a negative probability "
            f"{P[index]:g} (at {name}{list(index)})"
        )
    sums = P.sum(axis=-1)
    for index in np.ndindex(sums.shape):
        if skip is not None and skip[index]:
            continue
        if abs(sums[index] - 1.0) > ATOL:
            raise ValueError(
                f"{name} row {labels(index)} sums to {sums[index]:.12g}, not 1; "
                "each row must be a probability distribution"
            )


def distribution(name: str, value, n: int) -> np.ndarray:
    """``value`` as a read-only probability vector of length ``n``."""
    mu = real_array(name, value, (n,))
    if np.any(mu < 0):
        i = int(np.argmax(mu < 0))
        raise ValueError(f"{name} has a negative probability {mu[i]:g} at {name}[{i}]")
    if abs(mu.sum() - 1.0) > ATOL:
        raise ValueError(
            f"{name} sums to {mu.sum():.12g}, not 1; it must be a probability "
            "distribution"
        )
    return mu


def unit_interval(name: str, value, open_low: bool = False) -> float:
    """``value`` as a float in [0, 1], or in (0, 1] with ``open_low``."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    value = float(value)
    if not ((value > 0 if open_low else value >= 0) and value <= 1):
        interval = "(0, 1]" if open_low else "[0, 1]"
        raise ValueError(f"{name} must be in {interval}, got {value}")
    return value


def gamma_value(gamma) -> float:
    """The discount factor as a float in [0, 1]."""
    return unit_interval("gamma", gamma)


def labels_tuple(name: str, labels, n: int) -> tuple:
    """The state or action labels as a tuple of ``n`` distinct hashables."""
    if labels is None:
        return tuple(range(n))
    if isinstance(labels, np.ndarray) and labels.ndim == 1:
        labels = labels.tolist()  # numpy scalars -> Python labels
    if isinstance(labels, str | bytes) or not isinstance(labels, Sequence):
        raise TypeError(f"{name} must be a sequence of labels, got {labels!r}")
    labels = tuple(labels)
    if len(labels) != n:
        raise ValueError(f"{name} has {len(labels)} labels but P has {n} {name}")
    seen = set()
    for label in labels:
        try:
            repeated = label in seen
        except TypeError:
            raise TypeError(f"{name} labels must be hashable, got {label!r}") from None
        if repeated:
            raise ValueError(f"{name} labels must be distinct; {label!r} repeats")
        seen.add(label)
    return labels


def positive_int(name: str, value, allow_zero: bool = True) -> int:
    """``value`` as an int >= 0 (or >= 1)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    low = 0 if allow_zero else 1
    if value < low:
        raise ValueError(f"{name} must be >= {low}, got {value}")
    return int(value)


def positive_real(name: str, value) -> float:
    """``value`` as a float > 0."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    if not value > 0:
        raise ValueError(f"{name} must be > 0, got {value}")
    return float(value)
