"""Dynamic programming on a known tabular MDP (Sutton & Barto 2018, chapter 4).

The Bellman operators are public, as the chapter defines them: ``T_pi`` (the
expected backup of a policy), ``T_star`` (the optimality backup), ``greedy``
(policy improvement) and ``evaluate`` (the exact ``V_pi``). Value iteration
iterates ``T_star``'s kernel, policy iteration alternates ``evaluate`` and
``greedy``, modified policy iteration takes one ``T_star`` and then ``k``
backups of the greedy policy's ``T_pi``.

Policy evaluation is the MRP Bellman equation of ``mdp.mrp(pi)``; value iteration
repeats the Bellman optimality backup. Both share ``MRP.sweeps``' convergence loop.
Policy evaluation sweeps are synchronous (two arrays) by default, as in S&B's
Figure 4.1; ``in_place=True`` gives the in-place variant of the book's pseudocode.

Every algorithm runs on the model's one representation: dense numpy products for
small models, and for big ones one sparse product per sweep,
``(R + gamma * (P_sa @ V)).reshape(S, A).max(1)``, with nothing per state in Python
(except the in-place, Gauss-Seidel sweeps, which are sequential by definition).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from ._storage import CSR, finite_states, reachable, solve
from .models import (
    MDP,
    action_values,
    check_policy,
    converge,
    policy_csr,
    q_from_v,
)
from .policies import greedy_from_q, greedy_mask, greedy_policy, uniform_policy

__all__ = [
    "DPResult",
    "T_pi",
    "T_star",
    "evaluate",
    "greedy",
    "modified_policy_iteration",
    "policy_evaluation",
    "q_from_v",
    "policy_improvement",
    "policy_iteration",
    "value_iteration",
]


@dataclass(frozen=True)
class DPResult:
    """Outcome of a DP control algorithm: ``V``, ``Q``, an optimal ``policy`` and
    ``iterations`` (policy evaluations, or value-iteration sweeps); read-only."""

    V: np.ndarray
    Q: np.ndarray
    policy: np.ndarray
    iterations: int


def _mdp(mdp) -> MDP:
    if not isinstance(mdp, MDP):
        raise TypeError(f"expected an MDP, got {type(mdp).__name__}")
    return mdp


def _values(mdp: MDP, V) -> np.ndarray:
    return _checks.real_array("V", V, (mdp.n_states,))


def T_pi(mdp: MDP, policy, V) -> np.ndarray:
    """The Bellman expectation operator of ``policy``, applied to ``V``.

    ``(T_pi V)(s) = sum_a pi(a|s) (R[s, a] + gamma sum_s' P[s, a, s'] V(s'))``: one
    synchronous sweep of policy evaluation (dense or sparse model alike).

    >>> import rlnotes as rl
    >>> grid = rl.examples.gridworld_4x4()
    >>> T_pi(grid, rl.uniform_policy(grid), [0.0] * 16)[:4]
    array([ 0., -1., -1., -1.])
    """
    mdp = _mdp(mdp)
    pi = check_policy(mdp, policy)
    Q = np.where(mdp.allowed, action_values(mdp, _values(mdp, V)), 0.0)
    return np.einsum("sa,sa->s", pi, Q)


def T_star(mdp: MDP, V) -> np.ndarray:
    """The Bellman optimality operator applied to ``V``: ``max_a Q(s, a)``.

    ``(T_* V)(s) = max_a (R[s, a] + gamma sum_s' P[s, a, s'] V(s'))``, over the
    actions allowed in ``s``; the kernel value iteration repeats (one synchronous
    sweep).

    >>> import rlnotes as rl
    >>> grid = rl.examples.gridworld_4x4()
    >>> V = T_star(grid, T_star(grid, [0.0] * 16))
    >>> V.reshape(4, 4)[0]
    array([ 0., -1., -2., -2.])
    """
    mdp = _mdp(mdp)
    V = np.array(_values(mdp, V))
    return np.array(next(_optimal_sweeps(mdp, V, False)))


def greedy(mdp: MDP, V) -> np.ndarray:
    """Policy improvement: the deterministic policy greedy in ``V``.

    ``pi(s) = argmax_a (R[s, a] + gamma sum_s' P[s, a, s'] V(s'))``, ties to the
    lowest action index (the same as :func:`rlnotes.greedy_policy`).

    >>> import rlnotes as rl
    >>> grid = rl.examples.gridworld_4x4()
    >>> pi = greedy(grid, evaluate(grid, rl.uniform_policy(grid)))
    >>> [grid.actions[a] for a in pi.argmax(axis=1)[1:4]]
    ['left', 'left', 'down']
    """
    return greedy_policy(_mdp(mdp), V)


def evaluate(mdp: MDP, policy) -> np.ndarray:
    """The exact value of ``policy``: the solution of ``V = T_pi V``.

    A linear solve (dense, or sparse for big models), the evaluation step of
    policy iteration. With gamma = 1 the policy must reach a terminal state.

    >>> import rlnotes as rl
    >>> grid = rl.examples.gridworld_4x4()
    >>> evaluate(grid, rl.uniform_policy(grid)).reshape(4, 4)[0].round(6)
    array([  0., -14., -20., -22.])
    """
    mdp = _mdp(mdp)
    return _evaluate(mdp, check_policy(mdp, policy))


def policy_evaluation(
    mdp: MDP,
    policy,
    theta: float = 1e-10,
    max_sweeps: int | None = None,
    in_place: bool = False,
) -> np.ndarray:
    """Iterative policy evaluation: ``V_pi`` by repeated expected backups from 0.

    Stops when no value changes by ``theta`` or more in a sweep; ``max_sweeps=k``
    instead returns the values after exactly ``k`` sweeps (S&B Figure 4.1's rows).

    >>> import rlnotes as rl
    >>> grid = rl.examples.gridworld_4x4()  # S&B Example 4.1
    >>> policy_evaluation(grid, rl.uniform_policy(grid)).reshape(4, 4).round(1)
    array([[  0., -14., -20., -22.],
           [-14., -18., -20., -20.],
           [-20., -20., -18., -14.],
           [-22., -20., -14.,   0.]])
    """
    mrp = _mdp(mdp).mrp(policy)
    return mrp.values(
        method="iterate", theta=theta, max_sweeps=max_sweeps, in_place=in_place
    )


def policy_improvement(mdp: MDP, V) -> np.ndarray:
    """The greedy policy with respect to ``V`` (ties: lowest action index)."""
    return greedy_policy(_mdp(mdp), V)


def _readonly(*arrays: np.ndarray) -> None:
    for a in arrays:
        a.flags.writeable = False


def _proper_greedy(mdp: MDP, Q: np.ndarray) -> np.ndarray:
    """A greedy policy for ``Q`` that reaches a terminal state when it can.

    With gamma < 1 any greedy policy of ``Q*`` is optimal. With gamma = 1, ties can
    hide a loop: on chapter 5's left/right MDP (``rlnotes.envs.examples.random_walk()``,
    the random walk's chain with the direction chosen) every inner state has
    ``V* = 1``, and lowest-index ties send A right and B left forever. So among
    the tied best actions we pick, state by state outwards from the terminal
    states, one that moves closer to them with positive probability (ties: lowest
    index).
    """
    pi = np.array(greedy_from_q(mdp, Q))
    if mdp.gamma < 1.0:
        return pi
    tied = greedy_mask(mdp, Q)
    done = mdp.terminal.copy()
    S, A = mdp.n_states, mdp.n_actions
    while True:
        into = mdp.storage.csr.matvec(done.astype(float)).reshape(S, A) > 0
        toward = tied & into & ~done[:, None]
        states = np.flatnonzero(toward.any(axis=1))
        if states.size == 0:
            return pi
        pi[states] = 0.0
        pi[states, np.argmax(toward[states], axis=1)] = 1.0
        done[states] = True


def _result(mdp: MDP, V: np.ndarray, iterations: int, pi=None) -> DPResult:
    Q = action_values(mdp, V)
    pi = _proper_greedy(mdp, Q) if pi is None else np.array(pi)
    _readonly(V, Q, pi)
    return DPResult(V=V, Q=Q, policy=pi, iterations=iterations)


def _evaluate(mdp: MDP, pi: np.ndarray, V0=None) -> np.ndarray:
    """Exact ``V_pi`` of a policy the algorithm made (no re-validation, no MRP).

    The same arithmetic as ``mdp.mrp(pi).values()``: the textbook einsum and
    ``numpy.linalg.solve`` for small models, a sparse solve for big ones.
    """
    R_pi = np.einsum("sa,sa->s", pi, mdp.R)
    if mdp.storage.dense_kernel:
        P_pi = np.einsum("sa,sat->st", pi, mdp.P)
    else:
        P_pi = policy_csr(mdp, pi)
    if mdp.gamma < 1.0:
        zero = np.zeros(mdp.n_states, dtype=bool)
    else:
        csr = P_pi if isinstance(P_pi, CSR) else CSR.from_dense(P_pi)
        zero = finite_states(csr, R_pi, mdp.gamma, mdp.states)
    return solve(P_pi, R_pi, mdp.gamma, zero, V0)


def _deterministic(mdp: MDP, Q: np.ndarray) -> np.ndarray:
    """The one-hot greedy policy of ``Q`` (ties: lowest index), unchecked."""
    best = greedy_mask(mdp, Q)
    pi = np.zeros(best.shape)
    pi[np.arange(mdp.n_states), np.argmax(best, axis=1)] = 1.0
    return pi


def policy_iteration(mdp: MDP, policy=None, max_iterations: int = 1000) -> DPResult:
    """Policy iteration: evaluate, improve, repeat until the policy is stable.

    Starts from ``policy`` (default: uniform random). Each evaluation is exact (the
    linear solve of ``mdp.mrp(pi)``: ``numpy.linalg.solve`` on small models, a
    sparse direct solve on big ones, and warm-started BiCGSTAB above
    ``DIRECT_SOLVE_LIMIT`` states). The policy counts as stable when no
    action improves on it by more than a rounding error in any state, which stops
    the flip-flopping between equally good actions that an exact "policy
    unchanged" test allows (S&B Exercise 4.4). ``iterations`` counts the
    evaluations and ``policy`` is the stable policy itself. With gamma = 1 every
    policy visited must reach a terminal state; evaluating one that does not
    raises ValueError.

    >>> import rlnotes as rl
    >>> best = policy_iteration(rl.examples.gridworld_4x4())
    >>> best.iterations, best.V.reshape(4, 4)[0]
    (2, array([ 0., -1., -2., -3.]))
    """
    mdp = _mdp(mdp)
    pi = uniform_policy(mdp) if policy is None else check_policy(mdp, policy)
    max_iterations = _checks.positive_int("max_iterations", max_iterations)
    V = None
    for iteration in range(1, max_iterations + 1):
        V = _evaluate(mdp, pi, V)
        Q = action_values(mdp, V)
        V_pi = np.einsum("sa,sa->s", pi, np.where(mdp.allowed, Q, 0.0))
        tolerance = 1e-9 * max(1.0, np.abs(V).max())
        if np.all(Q.max(axis=1) - V_pi <= tolerance):
            return _result(mdp, V, iteration, pi)
        pi = _deterministic(mdp, Q)
    raise ValueError(f"policy iteration did not stabilise in {max_iterations} steps")


def _check_undiscounted(mdp: MDP) -> None:
    """With gamma = 1, refuse at once a model in which some state cannot reach a
    zero-reward absorbing state under any policy (then no policy is proper and the
    values need not be finite), instead of sweeping until ``SWEEP_LIMIT``."""
    if mdp.gamma < 1.0:
        return
    S, A = mdp.n_states, mdp.n_actions
    csr = mdp.storage.csr
    loops = csr.diagonal(A).reshape(S, A)
    still = np.abs(loops - 1.0) <= _checks.ATOL
    zero = np.all(~mdp.allowed | (still & (mdp.R == 0)), axis=1)
    graph = csr.transpose()  # (S, S*A): column s*A + a -> row s'
    state_of = graph.indices // A  # s' <- s*A + a  becomes  s' <- s
    backwards = CSR.build(graph.indptr, state_of, graph.data, (S, S))
    reach = reachable(backwards, zero)
    if not reach.all():
        bad = [mdp.states[i] for i in np.flatnonzero(~reach)[:12]]
        more = ", ..." if (~reach).sum() > 12 else ""
        raise ValueError(
            "with gamma=1 value iteration needs every state to be able to reach a "
            f"zero-reward absorbing state; {bad}{more} cannot under any policy, so "
            "their values need not be finite (use gamma < 1)"
        )


def _threshold(mdp: MDP, theta, epsilon) -> float:
    """The sweep-change threshold: ``theta``, or the epsilon-optimal rule's."""
    if epsilon is None:
        return _checks.positive_real("theta", 1e-10 if theta is None else theta)
    if theta is not None:
        raise ValueError(
            "give theta (sup-norm rule) or epsilon (epsilon-optimal), not both"
        )
    epsilon = _checks.positive_real("epsilon", epsilon)
    if mdp.gamma == 1.0:
        raise ValueError("the epsilon-optimal stopping rule needs gamma < 1")
    if mdp.gamma == 0.0:
        return np.inf  # one sweep gives V* = max_a R exactly
    return epsilon * (1.0 - mdp.gamma) / (2.0 * mdp.gamma)


def _optimal_sweeps(mdp: MDP, V: np.ndarray, in_place: bool):
    """Successive Bellman optimality backups ``V_1, V_2, ...`` from ``V``.

    Synchronous sweeps are one product per sweep (dense for small models, the
    compiled CSR product into preallocated buffers for big ones). ``in_place``
    (Gauss-Seidel) updates ``V[s]`` state by state, using new values at once: a
    Python loop over the states, meant for teaching sizes (about 10 us a state).
    """
    S, A, gamma = mdp.n_states, mdp.n_actions, mdp.gamma
    masked = np.where(mdp.allowed, mdp.R, -np.inf)
    if in_place:
        V = V.copy()
        if mdp.storage.dense_kernel:
            P = mdp.P
            while True:
                for s in range(S):
                    V[s] = (masked[s] + gamma * (P[s] @ V)).max()
                yield V.copy()
        indptr, indices, data = mdp.storage.csr[:3]
        action = mdp.storage.csr.rows() % A
        while True:
            for s in range(S):
                lo, hi = indptr[s * A], indptr[s * A + A]
                PV = np.bincount(
                    action[lo:hi], weights=data[lo:hi] * V[indices[lo:hi]], minlength=A
                )
                V[s] = (masked[s] + gamma * PV).max()
            yield V.copy()
    # Rows action-major (a*S + s): the max over actions is then a max over A
    # contiguous blocks of S, 20-40x faster than ``reshape(S, A).max(axis=1)``
    # (measured at S = 1e5 with numpy 2.4), and the same numbers.
    flat = np.ascontiguousarray(masked.T).ravel()
    Q = np.empty(S * A)
    blocks = Q.reshape(A, S)
    P = _by_action(mdp)
    if mdp.storage.dense_kernel:  # Q = R + gamma (P V), as written: one product
        while True:
            np.dot(P, V, out=Q)
            Q *= gamma
            Q += flat
            V = blocks.max(axis=0)
            yield V
    # Big models: one compiled pass, (gamma P) V accumulated onto a copy of R.
    discounted = P._replace(data=gamma * P.data)
    while True:
        np.copyto(Q, flat)
        discounted.accumulate(V, Q)
        V = blocks.max(axis=0)
        yield V


def _by_action(mdp: MDP):
    """The transitions with their rows action-major (row ``a*S + s``): a dense
    (A*S, S) array for the dense kernel, else CSR arrays; kept with the model's
    storage."""
    dense = mdp.storage.dense_kernel
    key = ("by_action", dense)
    P = mdp.storage.cache.get(key)
    if P is None:
        S, A = mdp.n_states, mdp.n_actions
        if dense:
            P = np.ascontiguousarray(mdp.P.transpose(1, 0, 2)).reshape(A * S, S)
        else:
            order = (np.arange(A)[:, None] + A * np.arange(S)[None, :]).ravel()
            P = mdp.storage.csr.select_rows(order)
        mdp.storage.cache[key] = P
    return P


def value_iteration(
    mdp: MDP,
    theta: float | None = None,
    max_sweeps: int | None = None,
    *,
    epsilon: float | None = None,
    in_place: bool = False,
) -> DPResult:
    """Value iteration: ``V(s) <- max_a R[s, a] + gamma sum_s' P[s, a, s'] V(s')``.

    Sweeps from ``V = 0``; ``iterations`` counts them. Two stopping rules:

    - sup-norm (default): stop when ``max_s |V_{k+1}(s) - V_k(s)| < theta``
      (``theta=1e-10`` if neither rule is given);
    - epsilon-optimal: with ``epsilon``, stop when
      ``||V_{k+1} - V_k|| < epsilon (1 - gamma) / (2 gamma)``. Then the greedy
      policy of ``V_{k+1}`` is epsilon-optimal, ``||V_pi - V*|| < epsilon``, and
      ``||V_{k+1} - V*|| < epsilon / 2`` (Puterman 1994, Theorem 6.3.1). Needs
      gamma < 1 and synchronous sweeps.

    ``max_sweeps=k`` runs exactly ``k`` sweeps instead. ``in_place=True`` gives
    Gauss-Seidel sweeps (each state's new value is used at once; a Python loop over
    the states, for teaching sizes). With gamma = 1 every state must be able to
    reach a zero-reward absorbing state, checked up front. ``policy`` is greedy in
    ``Q``; with gamma = 1 ties are broken towards the terminal states so that the
    policy ends episodes.

    >>> import rlnotes as rl
    >>> best = value_iteration(rl.examples.gridworld_4x4())
    >>> best.iterations, best.V.reshape(4, 4)[1]
    (4, array([-1., -2., -3., -2.]))
    >>> [rl.examples.gridworld_4x4().actions[a] for a in best.policy[1:4].argmax(1)]
    ['left', 'left', 'down']
    """
    mdp = _mdp(mdp)
    threshold = _threshold(mdp, theta, epsilon)
    if epsilon is not None and in_place:
        raise ValueError(
            "the epsilon-optimal guarantee is for synchronous sweeps; use "
            "in_place=False with epsilon"
        )
    if max_sweeps is None:
        _check_undiscounted(mdp)
    V0 = np.zeros(mdp.n_states)
    V, n = converge(_optimal_sweeps(mdp, V0, in_place), V0, threshold, max_sweeps)
    return _result(mdp, V, n)


def modified_policy_iteration(
    mdp: MDP,
    k: int = 5,
    theta: float | None = None,
    max_iterations: int = 100_000,
    *,
    epsilon: float | None = None,
) -> DPResult:
    """Modified policy iteration (Puterman 1994, section 6.5).

    Each iteration takes one Bellman optimality backup ``V' = max_a Q(V)``, stops
    if ``||V' - V||`` is below the threshold (``theta``, or ``epsilon``'s rule as in
    :func:`value_iteration`, with the same guarantee), and otherwise evaluates the
    greedy policy ``pi`` of ``Q(V)`` partially: ``k`` more backups ``V <- R_pi +
    gamma P_pi V`` from ``V'``. ``k=0`` is value iteration; large ``k`` approaches
    policy iteration. ``iterations`` counts the improvement steps.

    >>> import rlnotes as rl
    >>> best = modified_policy_iteration(rl.examples.gridworld_4x4(), k=3)
    >>> best.iterations, best.V.reshape(4, 4)[2]
    (5, array([-2., -3., -2., -1.]))
    """
    mdp = _mdp(mdp)
    k = _checks.nonnegative_int("k", k)
    threshold = _threshold(mdp, theta, epsilon)
    max_iterations = _checks.positive_int("max_iterations", max_iterations)
    _check_undiscounted(mdp)
    S, A, gamma = mdp.n_states, mdp.n_actions, mdp.gamma
    V = np.zeros(S)
    for iteration in range(1, max_iterations + 1):
        Q = action_values(mdp, V)
        V_new = Q.max(axis=1)
        delta = np.max(np.abs(V_new - V))
        V = V_new
        if delta < threshold:
            return _result(mdp, V, iteration)
        a = np.argmax(greedy_mask(mdp, Q), axis=1)
        R_pi = mdp.R[np.arange(S), a]
        if mdp.storage.dense_kernel:
            P_pi = mdp.P[np.arange(S), a]
            for _ in range(k):
                V = R_pi + gamma * (P_pi @ V)
        else:
            P_pi = mdp.storage.csr.select_rows(np.arange(S) * A + a)
            buffer = np.empty(S)
            for _ in range(k):
                V = R_pi + gamma * P_pi.matvec(V, out=buffer)
    raise ValueError(
        f"modified policy iteration did not converge in {max_iterations} iterations"
    )
