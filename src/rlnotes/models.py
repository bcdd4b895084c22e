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
"""

from __future__ import annotations

import itertools
from collections.abc import Hashable, Iterator
from dataclasses import dataclass, field

import numpy as np

from . import _checks

#: Upper bound on sweeps when iterating "until converged"; reaching it is an error.
SWEEP_LIMIT = 1_000_000


class _Labelled:
    """Look-ups between state labels and indices, shared by the three models."""

    states: tuple
    _state_index: dict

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

    def _start_distribution(self, start) -> np.ndarray:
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


def _init_labels(model, name: str, labels, n: int) -> tuple:
    labels = _checks.labels_tuple(name, labels, n)
    object.__setattr__(model, name, labels)
    return labels


def _rng(seed) -> np.random.Generator:
    """``numpy.random.default_rng`` accepts a seed, None, or a Generator."""
    return np.random.default_rng(seed)


@dataclass(frozen=True, eq=False, repr=False)
class MarkovChain(_Labelled):
    """A Markov process <S, P>: a finite set of states and a transition matrix.

    Parameters
    ----------
    P : array (S, S)
        Row-stochastic transition matrix, ``P[s, s'] = P[S_{t+1}=s' | S_t=s]``.
    states : sequence of hashable, optional
        State labels, in the order of the rows of ``P`` (default ``0 .. S-1``).
    """

    P: np.ndarray
    states: tuple = None
    _state_index: dict = field(init=False)

    def __post_init__(self):
        P = _checks.square_ndim("P", self.P, 2)
        if P.shape[0] != P.shape[1]:
            raise ValueError(f"P must be square (S, S), got shape {P.shape}")
        states = _init_labels(self, "states", self.states, P.shape[0])
        _checks.stochastic_rows("P", P, lambda i: repr(states[i[0]]))
        object.__setattr__(self, "P", P)
        object.__setattr__(self, "_state_index", {s: i for i, s in enumerate(states)})

    def __repr__(self) -> str:
        return f"MarkovChain(states={self.states!r})"

    def absorbing(self) -> np.ndarray:
        """Boolean mask of absorbing states (``P[s, s] == 1``)."""
        return np.abs(np.diag(self.P) - 1.0) <= _checks.ATOL

    def sample(
        self, start: Hashable, steps: int, seed=None, stop_at_absorbing: bool = False
    ) -> list:
        """Sample a trajectory of ``steps`` transitions from ``start``.

        Returns the list of visited state labels, ``start`` included (so at most
        ``steps + 1`` labels). With ``stop_at_absorbing`` the walk ends on entering an
        absorbing state, which is how episodes of the student chain end in Sleep.
        """
        steps = _checks.positive_int("steps", steps)
        rng = _rng(seed)
        s = self.index(start)
        absorbing = self.absorbing()
        path = [s]
        for _ in range(steps):
            if stop_at_absorbing and absorbing[s]:
                break
            s = int(rng.choice(self.n_states, p=self.P[s]))
            path.append(s)
        return [self.states[i] for i in path]

    def distribution(self, k: int, start) -> np.ndarray:
        """The distribution over states after ``k`` steps, ``mu P^k``.

        ``start`` is a state label or a probability vector over the states.
        """
        k = _checks.positive_int("k", k)
        mu = self._start_distribution(start)
        return mu @ np.linalg.matrix_power(self.P, k)

    # Structure (rlnotes.chains): classes, period, stationary distributions.

    def communication_classes(self) -> list[tuple]:
        """The communication classes as tuples of state labels (see
        :func:`rlnotes.chains.communication_classes`)."""
        from . import chains

        return [self._labels_of(c) for c in chains.communication_classes(self.P)]

    def recurrent_classes(self) -> list[tuple]:
        """The recurrent (closed) classes as tuples of state labels; the other
        states are transient."""
        from . import chains

        return [self._labels_of(c) for c in chains.recurrent_classes(self.P)]

    def _labels_of(self, indices) -> tuple:
        return tuple(self.states[i] for i in indices)

    @property
    def is_irreducible(self) -> bool:
        """True when every state reaches every other (one communication class)."""
        from . import chains

        return chains.is_irreducible(self.P)

    @property
    def period(self) -> int:
        """The period: the lcm of the periods of the recurrent classes."""
        from . import chains

        return chains.period(self.P)

    @property
    def is_aperiodic(self) -> bool:
        """True when the period is 1."""
        return self.period == 1

    def stationary_distributions(self) -> np.ndarray:
        """One stationary distribution per recurrent class, as the rows of an array.

        Row ``i`` lives on ``recurrent_classes()[i]``; every stationary
        distribution is a mixture of the rows. Computed by GTH
        (:func:`rlnotes.chains.gth_solve`), which stays accurate on nearly
        reducible chains.
        """
        from . import chains

        pi = chains.stationary_distributions(self.P)
        pi.flags.writeable = False
        return pi

    def stationary_distribution(self) -> np.ndarray:
        """The distribution ``pi`` with ``pi P = pi``, if it is unique.

        It is unique exactly when the chain has one recurrent (closed) class, and it
        is then that class's distribution (zero on the transient states). Raises
        ``ValueError`` when the chain has several closed classes, since then every
        mixture of their stationary distributions is stationary.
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


def _converge(sweeps: Iterator[np.ndarray], V, theta, max_sweeps):
    """Run ``sweeps`` until the largest change is below ``theta``.

    With ``max_sweeps=k`` run exactly ``k`` sweeps instead (``theta`` is not
    tested), e.g. to show the first iterates. The one loop behind every "repeat the
    backup until it stops changing" in the package (MRP values, policy evaluation,
    value iteration). Returns ``(V, n)``, ``n`` the number of sweeps.
    """
    theta = _checks.positive_real("theta", theta)
    if max_sweeps is not None:
        k = _checks.positive_int("max_sweeps", max_sweeps)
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


@dataclass(frozen=True, eq=False, repr=False)
class MRP(_Labelled):
    """A Markov reward process <S, P, R, gamma>.

    Parameters
    ----------
    P : array (S, S)
        Row-stochastic transition matrix.
    R : array (S,)
        ``R[s] = E[R_{t+1} | S_t = s]``, the expected reward on leaving ``s``.
    gamma : float in [0, 1]
        Discount factor.
    states : sequence of hashable, optional
        State labels in the order of the rows of ``P``.
    """

    P: np.ndarray
    R: np.ndarray
    gamma: float
    states: tuple = None
    _state_index: dict = field(init=False)

    def __post_init__(self):
        chain = MarkovChain(self.P, self.states)
        R = _checks.real_array("R", self.R, (chain.n_states,))
        object.__setattr__(self, "P", chain.P)
        object.__setattr__(self, "R", R)
        object.__setattr__(self, "gamma", _checks.gamma_value(self.gamma))
        object.__setattr__(self, "states", chain.states)
        object.__setattr__(self, "_state_index", chain._state_index)

    def __repr__(self) -> str:
        return f"MRP(states={self.states!r}, gamma={self.gamma})"

    @property
    def chain(self) -> MarkovChain:
        """The Markov chain underneath, without rewards (e.g. to ``sample`` it)."""
        return MarkovChain(self.P, self.states)

    def backup(self, V) -> np.ndarray:
        """One Bellman backup, ``R + gamma P V``."""
        V = _checks.real_array("V", V, (self.n_states,))
        return self.R + self.gamma * (self.P @ V)

    def sweeps(self, V=None, in_place: bool = False) -> Iterator[np.ndarray]:
        """Successive estimates ``V_1, V_2, ...`` of repeated Bellman backups.

        Starts from ``V`` (zeros by default). Synchronous sweeps compute each
        ``V_{k+1}`` from a frozen copy of ``V_k`` (two arrays); ``in_place`` sweeps
        the states in order and uses new values as soon as they are computed.
        The generator is infinite; each yielded array is a new copy.
        """
        if V is None:
            V = np.zeros(self.n_states)
        else:
            V = np.array(_checks.real_array("V", V, (self.n_states,)))
        while True:
            if in_place:
                for s in range(self.n_states):
                    V[s] = self.R[s] + self.gamma * (self.P[s] @ V)
            else:
                V = self.backup(V)
            yield V.copy()

    def _finite_states(self) -> np.ndarray:
        """Check that values are finite; return a mask of states whose value is 0.

        With gamma < 1 every value is finite (mask all false: solve for all). With
        gamma == 1 a value is finite when the state reaches, with probability 1, an
        absorbing state whose reward is 0 (then the return is a finite sum). We
        check this on the transition graph; the mask is those absorbing states.
        """
        if self.gamma < 1.0:
            return np.zeros(self.n_states, dtype=bool)
        zero = self.chain.absorbing() & (self.R == 0)
        reach = _reachable(self.P.T > 0, zero)  # backwards from the zero states
        if not reach.all():
            bad = [self.states[i] for i in np.flatnonzero(~reach)]
            raise ValueError(
                "with gamma=1 the values are defined only if every state reaches a "
                f"zero-reward absorbing state; {bad} never do, so their returns "
                "need not be finite and V is not unique (use gamma < 1)"
            )
        return zero

    def values(
        self,
        method: str = "exact",
        *,
        theta: float = 1e-10,
        max_sweeps: int | None = None,
        in_place: bool = False,
    ) -> np.ndarray:
        """The state-value function ``V`` solving ``V = R + gamma P V``.

        ``method="exact"`` solves the linear system ``(I - gamma P) V = R``.
        ``method="iterate"`` repeats the backup from ``V = 0`` until the largest
        change is below ``theta``, or for exactly ``max_sweeps`` sweeps if given.
        """
        if method not in ("exact", "iterate"):
            raise ValueError(f"method must be 'exact' or 'iterate', got {method!r}")
        if method == "exact":
            if max_sweeps is not None or in_place:
                raise ValueError("max_sweeps and in_place apply to method='iterate'")
            zero = self._finite_states()
            T = ~zero
            V = np.zeros(self.n_states)
            A = np.eye(T.sum()) - self.gamma * self.P[np.ix_(T, T)]
            V[T] = np.linalg.solve(A, self.R[T])
            return V
        if max_sweeps is None:
            self._finite_states()
        V0 = np.zeros(self.n_states)
        V, _ = _converge(self.sweeps(V0, in_place), V0, theta, max_sweeps)
        return V


@dataclass(frozen=True, eq=False, repr=False)
class MDP(_Labelled):
    """A Markov decision process <S, A, P, R, gamma>.

    Parameters
    ----------
    P : array (S, A, S)
        ``P[s, a, s']``, each ``P[s, a]`` a distribution over next states.
    R : array (S, A)
        ``R[s, a] = E[R_{t+1} | S_t = s, A_t = a]``.
    gamma : float in [0, 1]
    states, actions : sequences of hashable labels, optional
    terminal : boolean array (S,), optional
        Terminal states; they must be absorbing with zero reward, so their value is 0.
    allowed : boolean array (S, A), optional
        Actions available in each state (default: all). Rows of unavailable actions
        must be all zero in ``P`` and ``R``. Silver's student MDP needs this: in each
        state only two of its five actions exist.
    """

    P: np.ndarray
    R: np.ndarray
    gamma: float
    states: tuple = None
    actions: tuple = None
    terminal: np.ndarray = None
    allowed: np.ndarray = None
    _state_index: dict = field(init=False)
    _action_index: dict = field(init=False)

    def __post_init__(self):
        P = _checks.square_ndim("P", self.P, 3)
        S, A, S2 = P.shape
        if S != S2:
            raise ValueError(f"P must have shape (S, A, S), got {P.shape}")
        R = _checks.real_array("R", self.R, (S, A))
        states = _init_labels(self, "states", self.states, S)
        actions = _init_labels(self, "actions", self.actions, A)
        allowed = self._mask("allowed", self.allowed, (S, A), default=True)
        terminal = self._mask("terminal", self.terminal, (S,), default=False)

        def row(i):
            return f"(s={states[i[0]]!r}, a={actions[i[1]]!r})"

        _checks.stochastic_rows("P", P, row, skip=~allowed)
        for s, a in np.argwhere(~allowed):
            if np.any(P[s, a] != 0) or R[s, a] != 0:
                raise ValueError(
                    f"action {actions[a]!r} is not allowed in state {states[s]!r}, "
                    "so its row of P and its reward must be zero"
                )
        for s in np.flatnonzero(~allowed.any(axis=1)):
            raise ValueError(f"state {states[s]!r} has no allowed action")
        for s in np.flatnonzero(terminal):
            a = allowed[s]
            if np.any(np.abs(P[s, a, s] - 1.0) > _checks.ATOL) or np.any(R[s, a] != 0):
                raise ValueError(
                    f"terminal state {states[s]!r} must be absorbing with zero reward "
                    "(P[s, a, s] = 1 and R[s, a] = 0 for every action)"
                )
        object.__setattr__(self, "P", P)
        object.__setattr__(self, "R", R)
        object.__setattr__(self, "gamma", _checks.gamma_value(self.gamma))
        object.__setattr__(self, "_state_index", {s: i for i, s in enumerate(states)})
        object.__setattr__(self, "_action_index", {a: i for i, a in enumerate(actions)})

    def _mask(self, name, value, shape, default):
        if value is None:
            mask = np.full(shape, default)
        else:
            mask = np.array(value)
            if mask.dtype != bool:
                raise TypeError(
                    f"{name} must be a boolean array, got dtype {mask.dtype}"
                )
            if mask.shape != shape:
                raise ValueError(f"{name} must have shape {shape}, got {mask.shape}")
            mask = mask.copy()
        mask.flags.writeable = False
        object.__setattr__(self, name, mask)
        return mask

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
        from .policies import check_policy

        pi = check_policy(self, policy)
        P_pi = np.einsum("sa,sat->st", pi, self.P)
        R_pi = np.einsum("sa,sa->s", pi, self.R)
        return MRP(P_pi, R_pi, self.gamma, self.states)

    @classmethod
    def from_gymnasium(cls, env, gamma: float) -> MDP:
        """The MDP of a gymnasium toy-text env, read from ``env.unwrapped.P``.

        Works for any env whose table is ``P[s][a] = [(p, s', r, terminated), ...]``
        (FrozenLake, CliffWalking, Taxi). A state entered with ``terminated=True``
        becomes terminal here: the episode ends there, so its own rows of the table
        are never used, and we replace them by a zero-reward self-loop. So do the
        states that can be occupied only after an episode has ended, never from the
        start states (``initial_state_distrib``): Taxi's passenger-at-destination
        states.
        """
        base = getattr(env, "unwrapped", env)
        table = getattr(base, "P", None)
        if not isinstance(table, dict):
            raise TypeError(
                "env.unwrapped.P must be the toy-text table P[s][a] = "
                f"[(p, s', r, terminated), ...]; {type(base).__name__} has none"
            )
        try:
            S, A = int(env.observation_space.n), int(env.action_space.n)
        except AttributeError:
            raise TypeError(
                "the env needs Discrete observation and action spaces"
            ) from None
        P = np.zeros((S, A, S))
        R = np.zeros((S, A))
        ends = np.zeros(S, dtype=bool)  # entered with terminated=True
        edges = np.zeros((S, S), dtype=bool)  # s -> s' with probability > 0
        steps = np.zeros((S, S), dtype=bool)  # ... and the episode goes on
        for s in range(S):
            for a in range(A):
                for p, s1, r, done in _outcomes(table, s, a, S):
                    P[s, a, s1] += p
                    R[s, a] += p * r
                    if p > 0:
                        edges[s, s1] = True
                        steps[s, s1] |= not done
                        ends[s1] |= bool(done)
        start = getattr(base, "initial_state_distrib", None)
        start = ~ends if start is None else _checks.real_array("start", start, (S,)) > 0
        live = _reachable(steps & ~ends[:, None], start)
        for s in np.flatnonzero(live & ~ends):
            for a in range(A):
                for p, s1, _, done in table[s][a]:
                    if p > 0 and ends[s1] and not done:
                        raise ValueError(
                            f"state {s1} ends the episode on some transitions but not "
                            f"on (s={s}, a={a}); a terminal state cannot model that"
                        )
        terminal = ends | (_reachable(edges, ends) & ~live)
        for s in np.flatnonzero(terminal):
            P[s] = 0.0
            P[s, :, s] = 1.0
            R[s] = 0.0
        return cls(P, R, gamma, terminal=terminal)


def _outcomes(table, s: int, a: int, S: int) -> list:
    """The checked list ``table[s][a]`` of a toy-text env."""
    try:
        outcomes = list(table[s][a])
    except (KeyError, IndexError, TypeError):
        raise ValueError(f"env.unwrapped.P has no entry P[{s}][{a}]") from None
    for outcome in outcomes:
        if len(outcome) != 4 or not 0 <= outcome[1] < S:
            raise ValueError(
                f"env.unwrapped.P[{s}][{a}] has {outcome!r}; expected tuples "
                f"(p, s', r, terminated) with 0 <= s' < {S}"
            )
    return outcomes


def _reachable(edges: np.ndarray, seeds: np.ndarray) -> np.ndarray:
    """Mask of the states reachable from ``seeds`` along ``edges[s, s']``."""
    reach = np.array(seeds, dtype=bool)
    while True:
        new = reach | edges[reach].any(axis=0)
        if (new == reach).all():
            return reach
        reach = new


def q_from_v(mdp: MDP, V) -> np.ndarray:
    """Action values from state values: ``Q[s, a] = R[s, a] + gamma sum P V``.

    Unavailable actions get ``-inf``, so ``max`` and ``argmax`` never pick them.
    """
    if not isinstance(mdp, MDP):
        raise TypeError(f"expected an MDP, got {type(mdp).__name__}")
    V = _checks.real_array("V", V, (mdp.n_states,))
    Q = mdp.R + mdp.gamma * (mdp.P @ V)
    return np.where(mdp.allowed, Q, -np.inf)
