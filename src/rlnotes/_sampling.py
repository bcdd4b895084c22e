"""Sampling from cumulative rows: the package's one inverse-CDF draw.

A distribution ``p`` is kept as its cumulative row ``cdf`` (``numpy.cumsum``,
divided by its last entry so that it ends at exactly 1), and a draw is the
index of the first entry above a uniform ``u`` in [0, 1): ``searchsorted(cdf, u,
side="right")``, which never picks a zero-probability entry. This is the draw of
``rng.choice(len(p), p=p)``, numbers for numbers, without choice's per-call checks.
:func:`draw` is one draw (a C bisection, for the per-step samplers);
:func:`draws` one draw per row of many rows, or many draws from one row.
"""

from __future__ import annotations

import bisect

import numpy as np

#: ``draw(cdf, u, lo=0, hi=len(cdf))``: the index of the first entry of
#: ``cdf[lo:hi]`` above ``u`` (``searchsorted(cdf, u, side="right")``), on a list
#: or an array; ``bisect.bisect_right`` itself, so a draw costs one C call.
draw = bisect.bisect_right


def cumulative(p) -> np.ndarray:
    """The cumulative rows of ``p`` (along the last axis), each ending at exactly 1.

    Rows summing to 0 (an action that is not allowed) stay 0.

    >>> cumulative([[0.25, 0.0, 0.75], [0.0, 0.0, 0.0]])
    array([[0.25, 0.25, 1.  ],
           [0.  , 0.  , 0.  ]])
    """
    cdf = np.cumsum(p, axis=-1, dtype=float)
    last = cdf[..., -1:]
    np.divide(cdf, last, out=cdf, where=last > 0)
    return cdf


def cumulative_segments(indptr, data) -> np.ndarray:
    """:func:`cumulative` of each CSR row ``data[indptr[r]:indptr[r + 1]]``.

    Summed left to right, as ``numpy.cumsum`` of the row would; empty rows stay
    empty.

    >>> cumulative_segments([0, 2, 2, 3], [0.5, 0.5, 2.0])
    array([0.5, 1. , 1. ])
    """
    indptr = np.asarray(indptr)
    counts = np.diff(indptr)
    cum = np.array(data, dtype=float)
    for j in range(1, int(counts.max(initial=0))):
        k = indptr[:-1][counts > j] + j
        cum[k] = cum[k - 1] + cum[k]
    nonempty = counts > 0
    total = np.zeros(len(counts))
    total[nonempty] = cum[indptr[1:][nonempty] - 1]
    return cum / np.repeat(total, counts)


def draws(cdf, u) -> np.ndarray:
    """Vectorised :func:`draw`: row ``i`` of a 2-D ``cdf`` with ``u[i]``, or one
    1-D ``cdf`` with every ``u``.

    >>> draws([[0.5, 1.0], [0.0, 1.0]], np.array([0.7, 0.0]))
    array([1, 1])
    >>> draws([0.5, 1.0], np.array([0.2, 0.5, 0.9]))
    array([0, 1, 1])
    """
    cdf = np.asarray(cdf)
    if cdf.ndim == 1:
        return np.searchsorted(cdf, u, side="right")
    return (cdf <= np.asarray(u)[:, None]).sum(axis=1)
