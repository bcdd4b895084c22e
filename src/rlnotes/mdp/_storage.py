"""Storage of a model's transitions: CSR arrays, dense views, the linear solve.

Private to the package (its names are public inside it): the models keep their
``P`` in a :class:`Storage`, and the algorithms (``rlnotes.mdp.dp``) run on its
dense array or on its :class:`CSR` arrays, whichever the model's size calls for.

- :class:`CSR`: a compressed-sparse-row matrix as plain numpy arrays, with the
  few products the package needs (scipy's compiled kernel when available).
- :class:`Storage`: the dense array ``P`` and/or its CSR arrays, the one given
  kept and the other built once on first use (the dense one only up to
  ``DENSE_LIMIT`` entries), and the products' choice, dense up to
  ``DENSE_KERNEL_LIMIT`` entries.
- :func:`graph`, :func:`reachable`, :func:`finite_states`: reachability on the
  transition graph (which values are finite with gamma = 1).
- :func:`solve`: ``(I - gamma P) V = R``, dense or sparse.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .. import _checks

#: Largest dense transition array (entries) a model keeps or builds as ``P``.
DENSE_LIMIT = 20_000_000
#: Up to this many dense entries the algorithms use dense numpy products.
DENSE_KERNEL_LIMIT = 50_000
#: Up to this many states an exact sparse evaluation uses a direct solve
#: (SuperLU); above it, warm-started BiCGSTAB.
DIRECT_SOLVE_LIMIT = 200_000


class CSR(NamedTuple):
    """A compressed-sparse-row matrix as plain numpy arrays (no scipy needed)."""

    indptr: np.ndarray
    indices: np.ndarray
    data: np.ndarray
    shape: tuple

    @classmethod
    def build(cls, indptr, indices, data, shape) -> CSR:
        index = np.int32 if max(shape[1], len(data)) < 2**31 - 1 else np.int64
        arrays = (
            np.ascontiguousarray(indptr, dtype=index),
            np.ascontiguousarray(indices, dtype=index),
            np.ascontiguousarray(data, dtype=float),
        )
        for a in arrays:
            a.flags.writeable = False
        return cls(*arrays, (int(shape[0]), int(shape[1])))

    @classmethod
    def from_dense(cls, M: np.ndarray) -> CSR:
        rows, cols = np.nonzero(M)
        indptr = np.zeros(M.shape[0] + 1, dtype=np.int64)
        np.cumsum(np.bincount(rows, minlength=M.shape[0]), out=indptr[1:])
        return cls.build(indptr, cols, M[rows, cols], M.shape)

    @classmethod
    def from_scipy(cls, name: str, value, shape) -> CSR:
        return cls.build(*_checks.sparse_rows(name, value, shape), shape)

    def rows(self) -> np.ndarray:
        """The row of each stored entry."""
        return np.repeat(np.arange(self.shape[0]), np.diff(self.indptr))

    def dense(self) -> np.ndarray:
        M = np.zeros(self.shape)
        M[self.rows(), self.indices] = self.data
        return M

    def scipy(self):
        import scipy.sparse as sp

        m = sp.csr_array((self.data, self.indices, self.indptr), shape=self.shape)
        m.has_canonical_format = True
        return m

    def diagonal(self, n_actions: int = 1) -> np.ndarray:
        """``M[r, r // n_actions]`` for every row ``r``: the self-loop probabilities."""
        rows = self.rows()
        out = np.zeros(self.shape[0])
        on = self.indices == rows // n_actions
        out[rows[on]] = self.data[on]
        return out

    def row_sums(self, weights=None) -> np.ndarray:
        w = self.data if weights is None else weights
        return np.bincount(self.rows(), weights=w, minlength=self.shape[0])

    def matvec(self, x: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """``M @ x``, summed over each row's entries in column order."""
        y = np.zeros(self.shape[0]) if out is None else out
        if out is not None:
            y.fill(0.0)
        csr_matvec()(*self.shape, self.indptr, self.indices, self.data, x, y)
        return y

    def accumulate(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """``y += M @ x`` in place (each row summed onto ``y`` in column order)."""
        csr_matvec()(*self.shape, self.indptr, self.indices, self.data, x, y)
        return y

    def select_rows(self, rows: np.ndarray) -> CSR:
        """The matrix of the given rows, in that order."""
        lo, hi = self.indptr[rows], self.indptr[rows + 1]
        counts = (hi - lo).astype(np.int64)
        indptr = np.zeros(len(rows) + 1, dtype=np.int64)
        np.cumsum(counts, out=indptr[1:])
        take = np.repeat(lo - indptr[:-1], counts) + np.arange(indptr[-1])
        return CSR.build(
            indptr, self.indices[take], self.data[take], (len(rows), self.shape[1])
        )

    def transpose(self) -> CSR:
        order = np.argsort(self.indices, kind="stable")
        indptr = np.zeros(self.shape[1] + 1, dtype=np.int64)
        np.cumsum(np.bincount(self.indices, minlength=self.shape[1]), out=indptr[1:])
        return CSR.build(indptr, self.rows()[order], self.data[order], self.shape[::-1])


_MATVEC = []


def csr_matvec():
    """scipy's compiled ``y += A @ x`` for CSR arrays, without the Python overhead
    of ``csr_array.__matmul__`` (imported on first use)."""
    if not _MATVEC:
        try:
            from scipy.sparse._sparsetools import csr_matvec as kernel
        except ImportError:  # pragma: no cover - a scipy without the private module

            def kernel(n, m, indptr, indices, data, x, y):
                import scipy.sparse as sp

                y += sp.csr_array((data, indices, indptr), shape=(n, m)) @ x

        _MATVEC.append(kernel)
    return _MATVEC[0]


class Storage:
    """The transitions of one model, ``P`` as a dense array and/or CSR arrays.

    The form given is kept (a dense array only up to ``DENSE_LIMIT`` entries,
    else it is converted to CSR at once); the other is built on first use and
    kept: :attr:`csr` from the dense array, :meth:`dense` from the CSR arrays (up
    to ``DENSE_LIMIT`` entries; above, a ``ValueError`` says what to use).
    ``shape`` is the dense shape, ``(S, S)`` or ``(S, A, S)``; ``name`` the
    attribute a user reads the scipy.sparse matrix from (``"mdp.P_sa"``).
    """

    def __init__(self, dense, csr, shape: tuple, name: str):
        self.shape, self.name = shape, name
        self._dense = self._csr = self._scipy = None
        #: What the algorithms derive from ``P`` once and keep with it (e.g. the
        #: transitions reordered for a sweep, the sampling rows), by key.
        self.cache = {}
        if dense is not None and dense.size <= DENSE_LIMIT:
            self._dense = dense
        elif csr is None:
            self._csr = CSR.from_dense(dense.reshape(-1, dense.shape[-1]))
        else:
            self._csr = csr

    @property
    def has_dense(self) -> bool:
        """Whether the dense array exists (given, or built by :meth:`dense`)."""
        return self._dense is not None

    @property
    def has_csr(self) -> bool:
        """Whether the CSR arrays exist (given, or built by :attr:`csr`)."""
        return self._csr is not None

    @property
    def dense_kernel(self) -> bool:
        """Whether the algorithms use dense products (small models)."""
        return int(np.prod(self.shape, dtype=np.int64)) <= DENSE_KERNEL_LIMIT

    @property
    def csr(self) -> CSR:
        """The CSR arrays (rows ``s`` or ``s*A + a``), built once from the dense P."""
        if self._csr is None:
            self._csr = CSR.from_dense(self._dense.reshape(-1, self.shape[-1]))
        return self._csr

    def dense(self) -> np.ndarray:
        """The read-only dense ``P``, built once from the CSR arrays."""
        if self._dense is None:
            size = int(np.prod(self.shape, dtype=np.int64))
            if size > DENSE_LIMIT:
                raise ValueError(
                    f"P would be a dense array of shape {self.shape} ({size:.3g} "
                    f"entries, {8 * size / 1e9:.3g} GB), above DENSE_LIMIT="
                    f"{DENSE_LIMIT:g}; this model is stored sparse: use "
                    f"{self.name}, the scipy.sparse CSR matrix of shape "
                    f"{self._csr.shape}"
                )
            P = self._csr.dense().reshape(self.shape)
            P.flags.writeable = False
            self._dense = P
        return self._dense

    def kept_dense(self) -> np.ndarray | None:
        """The dense ``P`` if it exists, else None (nothing is built)."""
        return self._dense

    def scipy(self):
        """The CSR arrays as one scipy.sparse ``csr_array``, built once."""
        if self._scipy is None:
            self._scipy = self.csr.scipy()
        return self._scipy

    def kernel(self):
        """What the algorithms multiply with: the dense ``P`` for small models
        (:attr:`dense_kernel`), else the CSR arrays."""
        return self.dense() if self.dense_kernel else self.csr

    def matvec(self, V: np.ndarray) -> np.ndarray:
        """``P @ V`` over the last axis: dense for small models, CSR for big ones
        (flat, one entry per row of the CSR arrays)."""
        if self.dense_kernel:
            return self.dense() @ V
        return self.csr.matvec(V)


def graph(edges: list, n: int) -> CSR:
    """The directed graph of ``(s, s')`` pairs as CSR arrays."""
    pairs = np.array(edges, dtype=np.int64).reshape(-1, 2)
    order = np.lexsort((pairs[:, 1], pairs[:, 0]))
    pairs = pairs[order]
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(pairs[:, 0], minlength=n), out=indptr[1:])
    return CSR.build(indptr, pairs[:, 1], np.ones(len(pairs)), (n, n))


def reachable(graph: CSR, seeds: np.ndarray) -> np.ndarray:
    """Mask of the states reachable from ``seeds`` along the entries of ``graph``
    (``graph[s, s'] != 0`` is an edge); breadth first, one numpy step per layer."""
    reach = np.array(seeds, dtype=bool)
    frontier = np.flatnonzero(reach)
    indptr, indices = graph.indptr, graph.indices
    while frontier.size:
        lo, hi = indptr[frontier], indptr[frontier + 1]
        counts = hi - lo
        start = np.repeat(lo - np.cumsum(counts) + counts, counts)
        nxt = indices[start + np.arange(counts.sum())]
        nxt = np.unique(nxt[~reach[nxt]])
        reach[nxt] = True
        frontier = nxt
    return reach


def finite_states(csr: CSR, R: np.ndarray, gamma: float, states) -> np.ndarray:
    """A mask of the states whose value is 0, after checking that values are finite.

    With gamma < 1 every value is finite (mask all false: solve for all). With
    gamma == 1 a value is finite when the state reaches, with probability 1, an
    absorbing state whose reward is 0 (then the return is a finite sum); the mask
    is those absorbing states. ``states`` are the labels the error names.
    """
    S = len(R)
    if gamma < 1.0:
        return np.zeros(S, dtype=bool)
    zero = (np.abs(csr.diagonal() - 1.0) <= _checks.ATOL) & (R == 0)
    reach = reachable(csr.transpose(), zero)  # backwards from the zero states
    if not reach.all():
        bad = [states[i] for i in np.flatnonzero(~reach)]
        raise ValueError(
            "with gamma=1 the values are defined only if every state reaches a "
            f"zero-reward absorbing state; {bad} never do, so their returns "
            "need not be finite and V is not unique (use gamma < 1)"
        )
    return zero


def solve(P, R: np.ndarray, gamma: float, zero: np.ndarray, V0=None):
    """``V`` with ``V[zero] = 0`` and ``(I - gamma P) V = R`` elsewhere.

    ``P`` is a dense array (small models: ``numpy.linalg.solve``) or :class:`CSR`
    arrays (SuperLU or, above ``DIRECT_SOLVE_LIMIT`` states, BiCGSTAB started
    from ``V0``).
    """
    T = ~zero
    V = np.zeros(len(R))
    if not isinstance(P, CSR):
        A = np.eye(T.sum()) - gamma * P[np.ix_(T, T)]
        V[T] = np.linalg.solve(A, R[T])
        return V
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    P = P.scipy()
    if not T.all():
        P = P[T][:, T]
    A = (sp.identity(P.shape[0], format="csr") - gamma * P).tocsc()
    if P.shape[0] <= DIRECT_SOLVE_LIMIT:
        V[T] = spla.spsolve(A, R[T])
    else:
        x0 = None if V0 is None else V0[T]
        x, info = spla.bicgstab(A, R[T], x0=x0, rtol=1e-13, atol=0.0, maxiter=10_000)
        if info != 0:
            raise ValueError(f"the iterative solve did not converge (info={info})")
        V[T] = x
    return V
