"""Tabular models: Markov chains, Markov reward processes and Markov decision processes.

These three classes are the single source of truth of the package. A model keeps its
inputs as read-only arrays under the textbook's names (``P``, ``R``, ``gamma``), and
the algorithms, the examples and the gymnasium environments are all views of them:
dynamic programming solves exactly the model an agent samples from.

Conventions (Sutton & Barto 2018, David Silver's RL course):

- ``MarkovChain``: ``P[s, s']`` = P[S_{t+1} = s' | S_t = s].
- ``MRP``: adds ``R[s]`` = E[R_{t+1} | S_t = s], the expected reward on leaving ``s``,
  and the discount ``gamma``.
- ``MDP``: ``P[s, a, s']`` = P[S_{t+1} = s' | S_t = s, A_t = a] and
  ``R[s, a]`` = E[R_{t+1} | S_t = s, A_t = a]. Terminal states are absorbing with zero
  reward, so their value is 0.

Storage. ``P`` may be given dense, as above, or as a ``scipy.sparse`` matrix: a
chain's ``(S, S)``; an MDP's one ``(S*A, S)`` matrix whose row ``s*A + a`` is
``P[s, a]``, or a list of ``A`` ``(S, S)`` matrices, one per action. Every model
keeps its transitions in one :class:`rlnotes.mdp._storage.Storage` (``model.storage``):
one sparse CSR representation (``chain.P_csr``, ``mrp.P_csr``, ``mdp.P_sa``,
built on first use) and, for models of at most ``DENSE_LIMIT`` entries, the
dense textbook view ``P`` (kept, or built on first use). The algorithms use
dense numpy products on small models (``DENSE_KERNEL_LIMIT``), so their numbers
are exactly those of the formulas as written, and sparse products on big ones.
The limits are set in :mod:`rlnotes.mdp._storage`.

``MDP.from_gymnasium`` reads a gymnasium toy-text table with
:func:`rlnotes.mdp._toytext.read_table`.
"""

from __future__ import annotations

import itertools
from collections.abc import Hashable, Iterator
from dataclasses import InitVar, dataclass, field

import numpy as np

from .. import _checks, _sampling
from . import _toytext, chains
from ._storage import (
    CSR,
    DENSE_KERNEL_LIMIT,
    DENSE_LIMIT,
    DIRECT_SOLVE_LIMIT,
    Storage,
    finite_states,
    solve,
)

__all__ = [
    "DENSE_KERNEL_LIMIT",
    "DENSE_LIMIT",
    "DIRECT_SOLVE_LIMIT",
    "MDP",
    "MRP",
    "SWEEP_LIMIT",
    "MarkovChain",
    "action_values",
    "check_policy",
    "converge",
    "policy_csr",
    "q_from_v",
]

#: Upper bound on sweeps when iterating "until converged"; reaching it is an error.
SWEEP_LIMIT = 1_000_000


def _square_input(value, labels, labels_name):
    """Read a chain's ``P`` (dense or sparse) and its labels; return
    ``(dense or None, CSR or None, labels)``."""
    if _checks.is_sparse(value):
        if value.ndim != 2:
            raise ValueError(f"P must be 2-dimensional, got shape {value.shape}")
        if value.shape[0] != value.shape[1]:
            raise ValueError(f"P must be square (S, S), got shape {value.shape}")
        if value.shape[0] == 0:
            raise ValueError(f"P is empty (shape {value.shape}); a model needs states")
        csr = CSR.from_scipy("P", value, value.shape)
        states = _checks.labels_tuple(labels_name, labels, csr.shape[0])
        _checks.stochastic_csr(
            "P", csr.indptr, csr.indices, csr.data, lambda r: repr(states[r])
        )
        return None, csr, states
    P = _checks.square_ndim("P", value, 2)
    if P.shape[0] != P.shape[1]:
        raise ValueError(f"P must be square (S, S), got shape {P.shape}")
    states = _checks.labels_tuple(labels_name, labels, P.shape[0])
    _checks.stochastic_rows("P", P, lambda i: repr(states[i[0]]))
    return P, None, states


def _freeze(model, **values) -> None:
    """Set the checked fields of a frozen model in its ``__post_init__`` (the
    dataclass idiom: a frozen instance refuses ``setattr``)."""
    for name, value in values.items():
        object.__setattr__(model, name, value)


def _index(labels: tuple) -> dict:
    return {x: i for i, x in enumerate(labels)}


def _with_storage(sparse_name: str):
    """Give a model class its views of ``storage``: ``P``, the dense array, and
    the scipy.sparse CSR matrix under ``sparse_name`` (each built once)."""

    def P(self) -> np.ndarray:
        """The dense transition array (read-only; built once from the CSR arrays,
        for models of at most ``DENSE_LIMIT`` entries)."""
        return self.storage.dense()

    def sparse(self):
        """The scipy.sparse CSR matrix of ``P`` (built once)."""
        return self.storage.scipy()

    def attach(cls):
        cls.P = property(P)
        setattr(cls, sparse_name, property(sparse))
        return cls

    return attach


class _Labelled:
    """Look-ups between state labels and indices, shared by the three models."""

    states: tuple
    _state_index: dict
    storage: Storage

    @property
    def n_states(self) -> int:
        return len(self.states)

    def index(self, state: Hashable) -> int:
        """The row of ``state`` in ``P``; ``ValueError`` for an unknown state."""
        try:
            return self._state_index[state]
        except (KeyError, TypeError):
            shown = ", ".join(map(repr, self.states[:12]))
            more = ", ..." if self.n_states > 12 else ""
            raise ValueError(
                f"unknown state {state!r}; the states are {shown}{more}"
            ) from None

    def start_distribution(self, start) -> np.ndarray:
        """A state label, or a probability vector (list or array), as a vector.

        A tuple is always a label, so states like ``(0, 1)`` work as starts.
        """
        if isinstance(start, list | np.ndarray):
            return np.array(_checks.distribution("start", start, self.n_states))
        try:
            i = self.index(start)
        except ValueError as err:
            if not isinstance(start, tuple):
                raise
            hint = "; a start distribution must be a list or an array, not a tuple"
            raise ValueError(f"{err}{hint}") from None
        mu = np.zeros(self.n_states)
        mu[i] = 1.0
        return mu


def _rng(seed) -> np.random.Generator:
    """``numpy.random.default_rng`` accepts a seed, None, or a Generator."""
    return np.random.default_rng(seed)


@_with_storage("P_csr")
@dataclass(frozen=True, eq=False, repr=False)
class MarkovChain(_Labelled):
    """A Markov process <S, P>: a finite set of states and a transition matrix.

    Parameters
    ----------
    P : array (S, S) or scipy.sparse matrix (S, S)
        Row-stochastic transition matrix, ``P[s, s'] = P[S_{t+1}=s' | S_t=s]``.
        ``P`` is the dense view (built on first use from a sparse input), and
        ``P_csr`` the scipy.sparse CSR matrix.
    states : sequence of hashable, optional
        State labels, in the order of the rows of ``P`` (default ``0 .. S-1``).

    Examples
    --------
    The lecture's Sleep, Run, Ice Cream chain:

    >>> chain = MarkovChain(
    ...     [[0.2, 0.6, 0.2], [0.1, 0.6, 0.3], [0.2, 0.7, 0.1]],
    ...     states=("Sleep", "Run", "Ice Cream"),
    ... )
    >>> chain.sample("Sleep", 5, seed=0)
    ['Sleep', 'Run', 'Run', 'Sleep', 'Sleep', 'Ice Cream']
    >>> chain.distribution(2, "Sleep").round(2)
    array([0.14, 0.62, 0.24])
    """

    P: InitVar[np.ndarray]
    states: tuple = None
    _state_index: dict = field(init=False)
    storage: Storage = field(init=False)

    def __post_init__(self, P):
        P, csr, states = _square_input(P, self.states, "states")
        storage = Storage(P, csr, (len(states),) * 2, "chain.P_csr")
        _freeze(self, states=states, _state_index=_index(states), storage=storage)

    def __repr__(self) -> str:
        return f"MarkovChain(states={self.states!r})"

    def absorbing(self) -> np.ndarray:
        """Boolean mask of absorbing states (``P[s, s] == 1``)."""
        P = self.storage.kept_dense()
        diagonal = np.diag(P) if P is not None else self.storage.csr.diagonal()
        return np.abs(diagonal - 1.0) <= _checks.ATOL

    def sample(
        self, start: Hashable, steps: int, seed=None, stop_at_absorbing: bool = False
    ) -> list:
        """Sample a trajectory of ``steps`` transitions from ``start``.

        Returns the list of visited state labels, ``start`` included (so at most
        ``steps + 1`` labels). With ``stop_at_absorbing`` the walk ends on entering an
        absorbing state, which is how episodes of the student chain end in Sleep.
        """
        steps = _checks.nonnegative_int("steps", steps)
        rng = _rng(seed)
        s = self.index(start)
        absorbing = self.absorbing().tolist()
        rows = self.storage.cache.setdefault("sample_rows", {})
        path = [s]
        for _ in range(steps):
            if stop_at_absorbing and absorbing[s]:
                break
            row = rows.get(s)
            if row is None:
                row = rows[s] = self._sample_row(s)
            cdf, successors = row
            s = successors[_sampling.draw(cdf, rng.random())]
            path.append(s)
        return [self.states[i] for i in path]

    def _sample_row(self, s: int) -> tuple[list, list]:
        """Row ``s``'s cumulative distribution over its successors, for
        :meth:`sample`: the draw of ``rng.choice(S, p=P[s])`` (cumsum, divided by
        its last entry, one ``rng.random()``, ``searchsorted(side="right")``:
        :mod:`rlnotes._sampling`), numbers for numbers, without choice's checks."""
        csr = self.storage.csr
        lo, hi = int(csr.indptr[s]), int(csr.indptr[s + 1])
        cdf = _sampling.cumulative(csr.data[lo:hi])
        return cdf.tolist(), csr.indices[lo:hi].tolist()

    def distribution(self, k: int, start) -> np.ndarray:
        """The distribution over states after ``k`` steps, ``mu P^k``.

        ``start`` is a state label or a probability vector over the states.
        """
        k = _checks.nonnegative_int("k", k)
        mu = self.start_distribution(start)
        return mu @ np.linalg.matrix_power(self.P, k)

    # Structure (rlnotes.mdp.chains): classes, period, stationary distributions.

    def communication_classes(self) -> list[tuple]:
        """The communication classes as tuples of state labels (see
        :func:`rlnotes.mdp.chains.communication_classes`)."""
        return [self._labels_of(c) for c in chains.communication_classes(self.P)]

    def recurrent_classes(self) -> list[tuple]:
        """The recurrent (closed) classes as tuples of state labels; the other
        states are transient."""
        return [self._labels_of(c) for c in chains.recurrent_classes(self.P)]

    def _labels_of(self, indices) -> tuple:
        return tuple(self.states[i] for i in indices)

    @property
    def is_irreducible(self) -> bool:
        """True when every state reaches every other (one communication class)."""
        return chains.is_irreducible(self.P)

    @property
    def period(self) -> int:
        """The period: the lcm of the periods of the recurrent classes."""
        return chains.period(self.P)

    @property
    def is_aperiodic(self) -> bool:
        """True when the period is 1."""
        return self.period == 1

    def stationary_distributions(self) -> np.ndarray:
        """One stationary distribution per recurrent class, as the rows of an array.

        Row ``i`` lives on ``recurrent_classes()[i]``; every stationary
        distribution is a mixture of the rows. Computed by GTH
        (:func:`rlnotes.mdp.chains.gth_solve`), which stays accurate on nearly
        reducible chains.
        """
        pi = chains.stationary_distributions(self.P)
        pi.flags.writeable = False
        return pi

    def stationary_distribution(self) -> np.ndarray:
        """The distribution ``pi`` with ``pi P = pi``, if it is unique.

        It is unique exactly when the chain has one recurrent (closed) class, and it
        is then that class's distribution (zero on the transient states). Raises
        ``ValueError`` when the chain has several closed classes, since then every
        mixture of their stationary distributions is stationary.

        >>> chain = MarkovChain([[0.2, 0.6, 0.2], [0.1, 0.6, 0.3], [0.2, 0.7, 0.1]])
        >>> chain.stationary_distribution().round(4)
        array([0.1376, 0.6239, 0.2385])
        >>> MarkovChain([[1, 0], [0, 1]]).stationary_distribution()
        Traceback (most recent call last):
        ...
        ValueError: the stationary distribution is not unique: ...
        """
        pi = self.stationary_distributions()
        if len(pi) > 1:
            shown = "; ".join(map(repr, self.recurrent_classes()))
            raise ValueError(
                "the stationary distribution is not unique: the chain has more than "
                f"one closed class of states ({shown}); stationary_distributions() "
                "gives one per class"
            )
        return pi[0]


def converge(sweeps: Iterator[np.ndarray], V, theta, max_sweeps):
    """Run ``sweeps`` until the largest change is below ``theta``.

    With ``max_sweeps=k`` run exactly ``k`` sweeps instead (``theta`` is not
    tested), e.g. to show the first iterates. The one loop behind every "repeat the
    backup until it stops changing" in the package (MRP values, policy evaluation,
    value iteration). Returns ``(V, n)``, ``n`` the number of sweeps.
    """
    theta = _checks.positive_real("theta", theta)
    if max_sweeps is not None:
        k = _checks.nonnegative_int("max_sweeps", max_sweeps)
        for V_k in itertools.islice(sweeps, k):
            V = V_k
        return V, k
    for n, V_new in enumerate(sweeps, start=1):
        delta = np.max(np.abs(V_new - V)) if V.size else 0.0
        V = V_new
        if delta < theta:
            return V, n
        if n >= SWEEP_LIMIT:
            raise ValueError(
                f"the values did not converge to theta={theta:g} in {n} sweeps"
            )


@_with_storage("P_csr")
@dataclass(frozen=True, eq=False, repr=False)
class MRP(_Labelled):
    """A Markov reward process <S, P, R, gamma>.

    Parameters
    ----------
    P : array (S, S) or scipy.sparse matrix (S, S)
        Row-stochastic transition matrix (``P_csr`` is its sparse CSR form).
    R : array (S,)
        ``R[s] = E[R_{t+1} | S_t = s]``, the expected reward on leaving ``s``.
    gamma : float in [0, 1]
        Discount factor.
    states : sequence of hashable, optional
        State labels in the order of the rows of ``P``.

    Examples
    --------
    Reward 1 on leaving state 0, which stays with probability 0.5; state 1 absorbs:

    >>> mrp = MRP([[0.5, 0.5], [0.0, 1.0]], R=[1.0, 0.0], gamma=0.9)
    >>> mrp.values().round(4)  # V(0) = 1 / (1 - 0.9 * 0.5)
    array([1.8182, 0.    ])
    """

    P: InitVar[np.ndarray]
    R: np.ndarray
    gamma: float
    states: tuple = None
    _state_index: dict = field(init=False)
    storage: Storage = field(init=False)

    def __post_init__(self, P):
        P, csr, states = _square_input(P, self.states, "states")
        R = _checks.real_array("R", self.R, (len(states),))
        storage = Storage(P, csr, (len(states),) * 2, "mrp.P_csr")
        gamma = _checks.gamma_value(self.gamma)
        _freeze(
            self,
            states=states,
            R=R,
            gamma=gamma,
            _state_index=_index(states),
            storage=storage,
        )

    def __repr__(self) -> str:
        return f"MRP(states={self.states!r}, gamma={self.gamma})"

    @property
    def chain(self) -> MarkovChain:
        """The Markov chain underneath, without rewards (e.g. to ``sample`` it)."""
        P = self.storage.kept_dense()
        return MarkovChain(self.P_csr if P is None else P, self.states)

    def backup(self, V) -> np.ndarray:
        """One Bellman backup, ``R + gamma P V``."""
        V = _checks.real_array("V", V, (self.n_states,))
        return self.R + self.gamma * self.storage.matvec(V)

    def sweeps(self, V=None, in_place: bool = False) -> Iterator[np.ndarray]:
        """Successive estimates ``V_1, V_2, ...`` of repeated Bellman backups.

        Starts from ``V`` (zeros by default). Synchronous sweeps compute each
        ``V_{k+1}`` from a frozen copy of ``V_k`` (two arrays); ``in_place`` sweeps
        the states in order and uses new values as soon as they are computed (a
        Python loop over the states: meant for teaching-sized models).
        The generator is infinite; each yielded array is a new copy.
        """
        if V is None:
            V = np.zeros(self.n_states)
        else:
            V = np.array(_checks.real_array("V", V, (self.n_states,)))
        dense = self.storage.dense_kernel
        while True:
            if in_place and dense:
                for s in range(self.n_states):
                    V[s] = self.R[s] + self.gamma * (self.P[s] @ V)
            elif in_place:
                indptr, indices, data = self.storage.csr[:3]
                for s in range(self.n_states):
                    lo, hi = indptr[s], indptr[s + 1]
                    V[s] = self.R[s] + self.gamma * (data[lo:hi] @ V[indices[lo:hi]])
            else:
                V = self.R + self.gamma * self.storage.matvec(V)
            yield V.copy()

    def _finite_states(self) -> np.ndarray:
        """Check that values are finite; return a mask of states whose value is 0.

        With gamma < 1 every value is finite (mask all false: solve for all). With
        gamma == 1 a value is finite when the state reaches, with probability 1, an
        absorbing state whose reward is 0 (then the return is a finite sum). We
        check this on the transition graph; the mask is those absorbing states.
        """
        return finite_states(self.storage.csr, self.R, self.gamma, self.states)

    def values(
        self,
        method: str = "exact",
        *,
        theta: float = 1e-10,
        max_sweeps: int | None = None,
        in_place: bool = False,
    ) -> np.ndarray:
        """The state-value function ``V`` solving ``V = R + gamma P V``.

        ``method="exact"`` solves the linear system ``(I - gamma P) V = R``
        (``numpy.linalg.solve`` for small models, a sparse direct solve for big
        ones). ``method="iterate"`` repeats the backup from ``V = 0`` until the
        largest change is below ``theta``, or for exactly ``max_sweeps`` sweeps.
        """
        if method not in ("exact", "iterate"):
            raise ValueError(f"method must be 'exact' or 'iterate', got {method!r}")
        if method == "exact":
            if max_sweeps is not None or in_place:
                raise ValueError("max_sweeps and in_place apply to method='iterate'")
            zero = self._finite_states()
            return solve(self.storage.kernel(), self.R, self.gamma, zero)
        if max_sweeps is None:
            self._finite_states()
        V0 = np.zeros(self.n_states)
        V, _ = converge(self.sweeps(V0, in_place), V0, theta, max_sweeps)
        return V


@_with_storage("P_sa")
@dataclass(frozen=True, eq=False, repr=False)
class MDP(_Labelled):
    """A Markov decision process <S, A, P, R, gamma>.

    Parameters
    ----------
    P : array (S, A, S), or scipy.sparse (S*A, S), or list of A scipy.sparse (S, S)
        ``P[s, a, s']``, each ``P[s, a]`` a distribution over next states. In the
        sparse ``(S*A, S)`` form row ``s*A + a`` is ``P[s, a]``. Whatever the input,
        ``P_sa`` is the scipy.sparse CSR ``(S*A, S)`` matrix and ``P`` the dense
        view (for at most ``DENSE_LIMIT`` entries).
    R : array (S, A), or r(s, a, s') as array (S, A, S) or scipy.sparse (S*A, S)
        ``R[s, a] = E[R_{t+1} | S_t = s, A_t = a]``; a reward ``r(s, a, s')`` is
        stored as its expectation ``R[s, a] = sum_s' P[s, a, s'] r(s, a, s')``.
    gamma : float in [0, 1]
    states, actions : sequences of hashable labels, optional
    terminal : boolean array (S,), optional
        Terminal states; they must be absorbing with zero reward, so their value is 0.
    allowed : boolean array (S, A), optional
        Actions available in each state (default: all). Rows of unavailable actions
        must be all zero in ``P`` and ``R``. Silver's student MDP needs this: in each
        state only two of its five actions exist.

    Examples
    --------
    In state 0, action 0 earns 1 and stays with probability 0.5, action 1 earns 2
    and ends the episode (state 1 is terminal):

    >>> P = [[[0.5, 0.5], [0.0, 1.0]], [[0.0, 1.0], [0.0, 1.0]]]
    >>> mdp = MDP(P, R=[[1.0, 2.0], [0.0, 0.0]], gamma=0.9, terminal=[False, True])
    >>> mdp
    MDP(2 states, actions=(0, 1), gamma=0.9)
    >>> mdp.mrp([[1.0, 0.0], [1.0, 0.0]]).values().round(4)  # always action 0
    array([1.8182, 0.    ])
    """

    P: InitVar[np.ndarray]
    R: np.ndarray
    gamma: float
    states: tuple = None
    actions: tuple = None
    terminal: np.ndarray = None
    allowed: np.ndarray = None
    _state_index: dict = field(init=False)
    _action_index: dict = field(init=False)
    storage: Storage = field(init=False)

    def __post_init__(self, P):
        P, csr, S, A = _mdp_transitions(P)
        R = _mdp_rewards(self.R, S, A, P, csr)
        states = _checks.labels_tuple("states", self.states, S)
        actions = _checks.labels_tuple("actions", self.actions, A)
        allowed = _mask("allowed", self.allowed, (S, A), default=True)
        terminal = _mask("terminal", self.terminal, (S,), default=False)

        def row(i):
            return f"(s={states[i[0]]!r}, a={actions[i[1]]!r})"

        if P is not None:
            _checks.stochastic_rows("P", P, row, skip=~allowed)
            used = P.any(axis=2)
            loops = P[np.arange(S), :, np.arange(S)]
        else:
            _checks.stochastic_csr(
                "P", *csr[:3], lambda r: row(divmod(r, A)), skip=~allowed.ravel()
            )
            used = (np.diff(csr.indptr) > 0).reshape(S, A)
            loops = csr.diagonal(A).reshape(S, A)
        bad = ~allowed & (used | (R != 0))
        if bad.any():
            s, a = np.argwhere(bad)[0]
            raise ValueError(
                f"action {actions[a]!r} is not allowed in state {states[s]!r}, "
                "so its row of P and its reward must be zero"
            )
        for s in np.flatnonzero(~allowed.any(axis=1)):
            raise ValueError(f"state {states[s]!r} has no allowed action")
        bad = allowed & ((np.abs(loops - 1.0) > _checks.ATOL) | (R != 0))
        for s in np.flatnonzero(terminal & bad.any(axis=1)):
            raise ValueError(
                f"terminal state {states[s]!r} must be absorbing with zero reward "
                "(P[s, a, s] = 1 and R[s, a] = 0 for every action)"
            )
        storage = Storage(P, csr, (S, A, S), "mdp.P_sa")
        gamma = _checks.gamma_value(self.gamma)
        _freeze(
            self,
            R=R,
            gamma=gamma,
            states=states,
            actions=actions,
            allowed=allowed,
            terminal=terminal,
            _state_index=_index(states),
            _action_index=_index(actions),
            storage=storage,
        )

    def __repr__(self) -> str:
        return (
            f"MDP({self.n_states} states, actions={self.actions!r}, gamma={self.gamma})"
        )

    @property
    def n_actions(self) -> int:
        return len(self.actions)

    def action_index(self, action: Hashable) -> int:
        """The column of ``action``; ``ValueError`` for an unknown action."""
        try:
            return self._action_index[action]
        except (KeyError, TypeError):
            raise ValueError(
                f"unknown action {action!r}; the actions are {self.actions}"
            ) from None

    def mrp(self, policy) -> MRP:
        """The MRP that following ``policy`` induces.

        ``P_pi[s, s'] = sum_a pi(a|s) P[s, a, s']`` and
        ``R_pi[s] = sum_a pi(a|s) R[s, a]``: evaluating a policy is solving the
        Bellman equation of this MRP.
        """
        pi = check_policy(self, policy)
        P_pi, R_pi = _policy_model(self, pi)
        return MRP(P_pi, R_pi, self.gamma, self.states)

    @classmethod
    def from_gymnasium(cls, env, gamma: float) -> MDP:
        """The MDP of a gymnasium toy-text env (FrozenLake, CliffWalking, Taxi),
        read from its table ``env.unwrapped.P[s][a] = [(p, s', r, terminated)]``.

        States entered with ``terminated=True``, and those occupied only after an
        episode has ended, become terminal: :func:`rlnotes.mdp._toytext.read_table`.
        """
        csr, R, terminal = _toytext.read_table(env)
        return cls(csr, R, gamma, terminal=terminal)


def _mask(name, value, shape, default) -> np.ndarray:
    """A checked, read-only boolean mask (``allowed``, ``terminal``)."""
    if value is None:
        mask = np.full(shape, default)
    else:
        mask = np.array(value)
        if mask.dtype != bool:
            raise TypeError(f"{name} must be a boolean array, got dtype {mask.dtype}")
        if mask.shape != shape:
            raise ValueError(f"{name} must have shape {shape}, got {mask.shape}")
        mask = mask.copy()
    mask.flags.writeable = False
    return mask


def _mdp_transitions(value):
    """An MDP's ``P`` as ``(dense or None, CSR or None, S, A)``, shape-checked.

    :class:`rlnotes.mdp._storage.CSR` arrays (what the package's builders make) are
    taken as they are: canonical already."""
    if isinstance(value, CSR):
        csr = value
        return None, csr, csr.shape[1], csr.shape[0] // csr.shape[1]
    if isinstance(value, list | tuple) and value and all(map(_checks.is_sparse, value)):
        import scipy.sparse as sp

        A = len(value)
        shapes = {tuple(m.shape) for m in value}
        if len(shapes) != 1 or len(next(iter(shapes))) != 2:
            raise ValueError(
                f"P as a list of per-action matrices needs {A} matrices of one shape "
                f"(S, S), got shapes {sorted(shapes)}"
            )
        ((S, S2),) = shapes
        if S != S2 or S == 0:
            raise ValueError(
                f"each per-action P[a] must be square (S, S), got {(S, S2)}"
            )
        stacked = sp.vstack(value, format="csr")  # row a*S + s
        order = (np.arange(S)[:, None] + S * np.arange(A)[None, :]).ravel()
        return None, CSR.from_scipy("P", stacked[order], (S * A, S)), S, A
    if _checks.is_sparse(value):
        if value.ndim != 2 or value.shape[1] == 0 or value.shape[0] % value.shape[1]:
            raise ValueError(
                "a sparse P must have shape (S*A, S), row s*A + a being P[s, a]; "
                f"got {value.shape}"
            )
        S = value.shape[1]
        return None, CSR.from_scipy("P", value, value.shape), S, value.shape[0] // S
    P = _checks.square_ndim("P", value, 3)
    S, A, S2 = P.shape
    if S != S2:
        raise ValueError(f"P must have shape (S, A, S), got {P.shape}")
    return P, None, S, A


def _mdp_rewards(value, S, A, P, csr) -> np.ndarray:
    """``R[s, a]``, from (S, A), or the expectation of r(s, a, s') (S, A, S)."""
    if _checks.is_sparse(value):
        r = CSR.from_scipy("R", value, (S * A, S)).scipy()
    else:
        r = _checks.real_array("R", value)
        if r.shape == (S, A):
            return r
        if r.shape != (S, A, S):
            raise ValueError(
                f"R must have shape {(S, A)}, got {r.shape} (or give r(s, a, s') "
                f"with shape {(S, A, S)})"
            )
        r = r.reshape(S * A, S)
    if csr is None:
        csr = CSR.from_dense(P.reshape(S * A, S))
    r_sa = np.asarray(r[csr.rows(), csr.indices], dtype=float).ravel()
    R = csr.row_sums(csr.data * r_sa)
    R = R.reshape(S, A)
    R.flags.writeable = False
    return R


def _policy_model(mdp: MDP, pi: np.ndarray):
    """``(P_pi, R_pi)`` of a checked policy: dense arrays for small models (the
    textbook einsum), a scipy.sparse CSR ``P_pi`` for big ones."""
    R_pi = np.einsum("sa,sa->s", pi, mdp.R)
    if mdp.storage.dense_kernel:
        return np.einsum("sa,sat->st", pi, mdp.P), R_pi
    return policy_csr(mdp, pi).scipy(), R_pi


def policy_csr(mdp: MDP, pi: np.ndarray) -> CSR:
    """``P_pi = sum_a pi(a|s) P[s, a]`` as CSR arrays (big models)."""
    S, A = mdp.n_states, mdp.n_actions
    s, a = np.nonzero(pi)
    if len(s) == S:  # deterministic: one row of P_sa per state
        out = mdp.storage.csr.select_rows(s * A + a)
        return out
    import scipy.sparse as sp

    weights = sp.csr_array((pi[s, a], (s, s * A + a)), shape=(S, S * A))
    P_pi = (weights @ mdp.P_sa).tocsr()
    P_pi.sum_duplicates()
    return CSR.build(P_pi.indptr, P_pi.indices, P_pi.data, (S, S))


def check_policy(mdp: MDP, policy) -> np.ndarray:
    """``policy`` as a read-only (S, A) array, checked to be a policy of ``mdp``.

    Each row must be a probability distribution over actions, with zero probability
    on actions that are not allowed in that state.
    """
    if not isinstance(mdp, MDP):
        raise TypeError(f"expected an MDP, got {type(mdp).__name__}")
    pi = _checks.real_array("policy", policy, (mdp.n_states, mdp.n_actions))
    _checks.stochastic_rows("policy", pi, lambda i: repr(mdp.states[i[0]]))
    bad = (pi > 0) & ~mdp.allowed
    if bad.any():
        s, a = np.argwhere(bad)[0]
        raise ValueError(
            f"policy gives probability {pi[s, a]:g} to action {mdp.actions[a]!r}, "
            f"which is not allowed in state {mdp.states[s]!r}"
        )
    return pi


def q_from_v(mdp: MDP, V) -> np.ndarray:
    """Action values from state values: ``Q[s, a] = R[s, a] + gamma sum P V``.

    Unavailable actions get ``-inf``, so ``max`` and ``argmax`` never pick them.

    >>> P = [[[0.5, 0.5], [0.0, 1.0]], [[0.0, 1.0], [0.0, 1.0]]]
    >>> mdp = MDP(P, R=[[1.0, 2.0], [0.0, 0.0]], gamma=0.9, terminal=[False, True])
    >>> q_from_v(mdp, [1.0, 0.0])  # Q(0, 0) = 1 + 0.9 * 0.5 * 1
    array([[1.45, 2.  ],
           [0.  , 0.  ]])
    """
    if not isinstance(mdp, MDP):
        raise TypeError(f"expected an MDP, got {type(mdp).__name__}")
    V = _checks.real_array("V", V, (mdp.n_states,))
    return action_values(mdp, V)


def action_values(mdp: MDP, V: np.ndarray) -> np.ndarray:
    """:func:`q_from_v` without the checks, for a ``V`` an algorithm computed."""
    if mdp.storage.dense_kernel:
        Q = mdp.R + mdp.gamma * (mdp.P @ V)
    else:
        PV = mdp.storage.csr.matvec(V).reshape(mdp.n_states, mdp.n_actions)
        Q = mdp.R + mdp.gamma * PV
    return np.where(mdp.allowed, Q, -np.inf)
