"""The structure of a finite Markov chain: classes, periods, stationary distributions.

Plain functions on a transition matrix ``P[s, s']`` (a dense array or a
``scipy.sparse`` matrix), as in QuantEcon.py's ``markov`` module:

- the *communication classes* are the strongly connected components of the graph
  ``s -> s'`` for ``P[s, s'] > 0``; a class is *recurrent* (closed) when no edge
  leaves it, *transient* otherwise;
- the *period* of a class is the gcd of the lengths of its cycles, found from one
  breadth-first search: ``gcd(level[s] + 1 - level[s'])`` over its edges;
- each recurrent class has exactly one stationary distribution supported on it, and
  every stationary distribution of the chain is a mixture of these. They are
  computed with the Grassmann-Taksar-Heyman algorithm (:func:`gth_solve`), which
  never subtracts and so stays accurate where ``pi (P - I) = 0`` solved by least
  squares looks rank-deficient (QuantEcon's KMR chain).

Every function checks its argument first: ``P`` must be a square, finite,
non-negative real matrix whose rows sum to 1 (``gth_solve``'s ``A`` only square,
finite and real), dense or sparse; strings, bools and complex numbers are refused.
Classes are returned as sorted index arrays, ordered by their smallest state, so the
results do not depend on the graph library's labelling. ``scipy`` is imported only
when a function runs, so ``import rlnotes`` stays fast.
"""

from __future__ import annotations

import math

import numpy as np

from .. import _checks

#: The structure functions: each takes a transition matrix P and checks it
#: (the tests and tests/test_badinput_dp.py iterate over this one list).
STRUCTURE = (
    "communication_classes",
    "recurrent_classes",
    "class_periods",
    "period",
    "is_irreducible",
    "is_aperiodic",
    "stationary_distributions",
)

__all__ = [*STRUCTURE, "gth_solve"]


def _square(P, name: str = "P"):
    """``P`` as a checked square float matrix: a read-only array, or CSR if sparse.

    Sparse input must hold real numbers (bool and complex data are refused, as for
    dense input) and is canonical after the check: duplicates summed, zeros dropped.
    """
    from scipy import sparse

    if _checks.is_sparse(P):
        indptr, indices, data = _checks.sparse_rows(name, P, P.shape)
        M = sparse.csr_array((data, indices, indptr), shape=P.shape)
    else:
        M = _checks.square_ndim(name, P, 2)
    if M.shape[0] != M.shape[1] or M.shape[0] == 0:
        raise ValueError(
            f"{name} must be a non-empty square matrix, got shape {M.shape}"
        )
    return M


def _structure(P):
    """The checked transition matrix ``M``, its graph ``G`` and its classes.

    ``M`` is ``P`` checked as a transition matrix (square, non-negative, each row
    summing to 1); ``G`` is CSR with one stored 1 per edge ``P[s, s'] > 0``; ``k``
    is the number of communication classes and ``labels[s]`` the class of ``s``.
    """
    from scipy import sparse

    M = _square(P)
    if sparse.issparse(M):
        _checks.stochastic_csr("P", M.indptr, M.indices, M.data, lambda row: row)
    else:
        _checks.stochastic_rows("P", M, lambda index: index[0])
    G = sparse.csr_array(M > 0, dtype=np.int8)
    k, labels = _labels(G)
    return M, G, k, labels


def _labels(G) -> tuple[int, np.ndarray]:
    """Strongly connected components of ``G``, numbered by their smallest state."""
    from scipy.sparse.csgraph import connected_components

    k, labels = connected_components(G, directed=True, connection="strong")
    first = np.full(k, G.shape[0])
    np.minimum.at(first, labels, np.arange(G.shape[0]))
    rank = np.empty(k, dtype=int)
    rank[np.argsort(first)] = np.arange(k)
    return k, rank[labels]


def _classes(labels: np.ndarray, keep: np.ndarray) -> list[np.ndarray]:
    order = np.argsort(labels, kind="stable")
    groups = np.split(order, np.flatnonzero(np.diff(labels[order])) + 1)
    return [g for g, ok in zip(groups, keep, strict=True) if ok]


def _closed(G, k: int, labels: np.ndarray) -> np.ndarray:
    """Mask over classes: true when no edge leaves the class."""
    rows, cols = G.nonzero()
    closed = np.ones(k, dtype=bool)
    closed[labels[rows[labels[rows] != labels[cols]]]] = False
    return closed


def communication_classes(P) -> list[np.ndarray]:
    """The communication classes of ``P``: sorted arrays of state indices.

    ``s`` and ``s'`` communicate when each is reachable from the other; the classes
    partition the states. Ordered by their smallest state.
    """
    _, _, k, labels = _structure(P)
    return _classes(labels, np.ones(k, dtype=bool))


def recurrent_classes(P) -> list[np.ndarray]:
    """The recurrent (closed) communication classes: no transition leaves them.

    A finite chain has at least one; the states outside them are transient.
    """
    _, G, k, labels = _structure(P)
    return _classes(labels, _closed(G, k, labels))


def class_periods(P) -> list[int]:
    """The period of each communication class, in :func:`communication_classes` order.

    The period of a class is the gcd of the lengths of the cycles through its
    states. A class without any cycle (one transient state with no self-loop) has
    period 0, the gcd of the empty set.
    """
    _, G, k, labels = _structure(P)
    return _periods(G, k, labels)


def _periods(G, k: int, labels: np.ndarray) -> list[int]:
    """:func:`class_periods` from the graph and classes of :func:`_structure`."""
    from scipy import sparse
    from scipy.sparse.csgraph import breadth_first_order

    n = G.shape[0]
    rows, cols = G.nonzero()
    inside = labels[rows] == labels[cols]
    rows, cols = rows[inside], cols[inside]
    # One search for all classes: a root (node n) with an edge to the first state of
    # each class. Inside-class edges never lead to another class, so each class is
    # searched from its own first state; the common offset of 1 cancels below.
    first = np.array([c[0] for c in _classes(labels, np.ones(k, dtype=bool))])
    H = sparse.csr_array(
        (
            np.ones(rows.size + k, dtype=np.int8),
            (np.r_[rows, np.full(k, n)], np.r_[cols, first]),
        ),
        shape=(n + 1, n + 1),
    )
    order, parent = breadth_first_order(H, n, directed=True)
    level = np.zeros(n + 1, dtype=np.int64)
    for s in order[1:]:
        level[s] = level[parent[s]] + 1
    lag = np.abs(level[rows] + 1 - level[cols])
    periods = [0] * k
    for c, d in zip(labels[rows].tolist(), lag.tolist(), strict=True):
        periods[c] = math.gcd(periods[c], d)
    return periods


def period(P) -> int:
    """The period of the chain: the least common multiple of the periods of its
    recurrent classes (QuantEcon's convention), so that of an irreducible chain is
    its class's period, and 1 means aperiodic."""
    _, G, k, labels = _structure(P)
    closed = _closed(G, k, labels)
    periods = _periods(G, k, labels)
    return math.lcm(*(p for p, c in zip(periods, closed, strict=True) if c))


def is_irreducible(P) -> bool:
    """True when every state reaches every other: one communication class."""
    return _structure(P)[2] == 1


def is_aperiodic(P) -> bool:
    """True when the period (:func:`period`) is 1."""
    return period(P) == 1


def gth_solve(A) -> np.ndarray:
    """The stationary distribution ``x`` (``x A = x``, ``sum(x) = 1``) by GTH.

    The Grassmann-Taksar-Heyman algorithm (1985) is Gaussian elimination on
    ``I - A`` in which every pivot is the *sum of the off-diagonal entries* of its
    row, never ``1 - A[k, k]``: no subtraction, so no cancellation, and full
    relative accuracy even when some probabilities are tiny. The diagonal of ``A``
    is never read, so ``A`` may also be a generator matrix (rows summing to 0,
    ``x A = 0``). If ``A`` is reducible the result is the stationary distribution
    of the recurrent class that contains the state with the lowest index among
    those the elimination reaches first; use :func:`stationary_distributions` for
    all of them.
    """
    from scipy import sparse

    M = _square(A, "A")
    M = np.array(M.toarray() if sparse.issparse(M) else M, dtype=float)
    n = m = M.shape[0]
    # Elimination: censor the chain to states k+1..m-1 one state at a time. The
    # column below the pivot becomes the probability of entering k from each later
    # state, divided by the rate of leaving k towards them.
    for k in range(n - 1):
        leave = M[k, k + 1 : m].sum()
        if leave <= 0.0:
            # Nothing leaves {0..k} any more: a closed class lies in it; solve that.
            m = k + 1
            break
        M[k + 1 : m, k] /= leave
        M[k + 1 : m, k + 1 : m] += np.outer(M[k + 1 : m, k], M[k, k + 1 : m])
    # Back substitution from the last remaining state.
    x = np.zeros(n)
    x[m - 1] = 1.0
    for k in range(m - 2, -1, -1):
        x[k] = x[k + 1 : m] @ M[k + 1 : m, k]
    return x / x.sum()


def stationary_distributions(P) -> np.ndarray:
    """All extreme stationary distributions of ``P``: one row per recurrent class.

    Row ``i`` is supported on the ``i``-th class of :func:`recurrent_classes` and
    is zero elsewhere; every stationary distribution of the chain is a mixture of
    the rows. The chain's distribution is unique exactly when there is one row.
    """
    M, G, k, labels = _structure(P)
    n = M.shape[0]
    classes = _classes(labels, _closed(G, k, labels))
    pi = np.zeros((len(classes), n))
    for i, c in enumerate(classes):
        pi[i, c] = gth_solve(M[np.ix_(c, c)])  # a dense array or CSR block
    return pi
