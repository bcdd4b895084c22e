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


def not_a_number(x) -> str | None:
    """What is wrong with one entry ``x`` of a numeric input, or None if nothing."""
    if isinstance(x, str | bytes | np.str_ | np.bytes_):
        return f"a string {x!r}"
    if isinstance(x, bool | np.bool_):
        return f"a bool {x!r}"
    if isinstance(x, complex | np.complexfloating):
        return f"a complex number {x!r}"
    if x is None:
        return "None"
    return None


def _first_bad_entry(value, index=()):
    """``(index, problem)`` of the first string, bool or complex in nested lists."""
    if isinstance(value, list | tuple):
        for i, item in enumerate(value):
            found = _first_bad_entry(item, (*index, i))
            if found is not None:
                return found
        return None
    problem = not_a_number(value)
    return None if problem is None else (index, problem)


def real_array(name: str, value, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """A read-only float copy of ``value``; checks dtype, shape and finiteness.

    Strings (numeric ones too), bools and complex numbers are refused with a
    ``TypeError`` naming ``name``: ``"1"`` is not a probability and ``True`` is not
    a reward, so nothing is converted behind the caller's back.
    """
    if isinstance(value, str | bytes):
        raise TypeError(f"{name} must be an array of numbers, got a string")
    if value is None:
        raise TypeError(f"{name} must be an array of numbers, got None")
    if is_sparse(value):
        raise TypeError(
            f"{name} must be a dense array here, got a scipy.sparse "
            f"{type(value).__name__}"
        )
    if isinstance(value, list | tuple):
        found = _first_bad_entry(value)
        if found is not None:
            index, problem = found
            raise TypeError(
                f"{name} must be an array of numbers, got {problem} at "
                f"{name}{list(index)}"
            )
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError) as err:
        raise TypeError(f"{name} must be an array of numbers: {err}") from None
    kind = raw.dtype.kind
    if kind in "USbc":
        what = {"U": "strings", "S": "strings", "b": "bools", "c": "complex numbers"}
        raise TypeError(
            f"{name} must be an array of real numbers, got {what[kind]} "
            f"(dtype {raw.dtype})"
        )
    if kind == "O":
        for i, x in enumerate(raw.flat):
            problem = not_a_number(x)
            if problem is not None:
                where = [int(k) for k in np.unravel_index(i, raw.shape)]
                raise TypeError(
                    f"{name} must be an array of numbers, got {problem} at "
                    f"{name}{where}"
                )
    try:
        arr = np.array(raw, dtype=float)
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
    Vectorised: one pass over ``P``, and the message names the first bad row.
    """
    if np.any(P < 0):
        index = tuple(int(i) for i in np.argwhere(P < 0)[0])
        raise ValueError(
            f"{name} row {labels(index[:-1])} has a negative probability "
            f"{P[index]:g} (at {name}{list(index)})"
        )
    _row_sums(name, P.sum(axis=-1), labels, skip)


def _row_sums(name: str, sums: np.ndarray, labels, skip=None) -> None:
    bad = np.abs(sums - 1.0) > ATOL
    if skip is not None:
        bad &= ~np.asarray(skip)
    if bad.any():
        index = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{name} row {labels(index)} sums to {sums[index]:.12g}, not 1; "
            "each row must be a probability distribution"
        )


def is_sparse(value) -> bool:
    """Whether ``value`` is a scipy.sparse matrix or array (scipy is not imported)."""
    return type(value).__module__.startswith("scipy.sparse")


def sparse_rows(name: str, value, shape: tuple[int, int]):
    """A scipy.sparse input as CSR arrays ``(indptr, indices, data)``, checked.

    Canonical form: float64 data, sorted column indices, duplicates summed and
    explicit zeros dropped. Checks the shape, refuses bool and complex data and
    names the first NaN or infinite entry.
    """
    import scipy.sparse as sp

    if value.ndim != 2:
        raise ValueError(f"{name} must be 2-dimensional, got shape {value.shape}")
    if tuple(value.shape) != tuple(shape):
        raise ValueError(f"{name} must have shape {shape}, got {value.shape}")
    kind = value.dtype.kind
    if kind not in "iuf":
        raise TypeError(
            f"{name} must hold real numbers, got a sparse matrix of dtype {value.dtype}"
        )
    m = sp.csr_array(value, dtype=float, copy=True)
    m.sum_duplicates()
    if not np.all(np.isfinite(m.data)):
        k = int(np.flatnonzero(~np.isfinite(m.data))[0])
        row = int(np.searchsorted(m.indptr, k, side="right") - 1)
        raise ValueError(
            f"{name} contains NaN or infinite entries (first at {name}"
            f"[{row}, {int(m.indices[k])}])"
        )
    m.eliminate_zeros()
    return m.indptr.astype(np.int64), m.indices.astype(np.int64), m.data


def stochastic_csr(name: str, indptr, indices, data, labels, skip=None) -> None:
    """:func:`stochastic_rows` for CSR arrays: ``labels(row)`` names a row."""
    if np.any(data < 0):
        k = int(np.flatnonzero(data < 0)[0])
        row = int(np.searchsorted(indptr, k, side="right") - 1)
        raise ValueError(
            f"{name} row {labels(row)} has a negative probability {data[k]:g} "
            f"(at row {row}, column {int(indices[k])})"
        )
    n_rows = len(indptr) - 1
    rows = np.repeat(np.arange(n_rows), np.diff(indptr))
    sums = np.bincount(rows, weights=data, minlength=n_rows)
    _row_sums(name, sums, lambda i: labels(i[0]), skip)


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


def _integer(name: str, value, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    if value < low:
        raise ValueError(f"{name} must be >= {low}, got {value}")
    return int(value)


def positive_int(name: str, value) -> int:
    """``value`` as an int >= 1 (bools refused): a count of episodes, runs, ...

    >>> positive_int("runs", 3)
    3
    """
    return _integer(name, value, 1)


def nonnegative_int(name: str, value) -> int:
    """``value`` as an int >= 0 (bools refused): an index, a seed, a step count.

    >>> nonnegative_int("start", 0)
    0
    """
    return _integer(name, value, 0)


def finite_real(name: str, value) -> float:
    """``value`` as a finite float (a reward, say); bools and strings refused."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value}")
    return float(value)


def nonnegative_real(name: str, value) -> float:
    """``value`` as a finite float >= 0 (bools and strings refused).

    >>> nonnegative_real("kappa", 0)
    0.0
    """
    value = finite_real(name, value)
    if value < 0:
        raise ValueError(f"{name} must be >= 0, got {value}")
    return value


def positive_real(name: str, value) -> float:
    """``value`` as a float > 0."""
    if isinstance(value, bool) or not isinstance(value, Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    if not value > 0:
        raise ValueError(f"{name} must be > 0, got {value}")
    return float(value)
