"""Dynamic programming on a known tabular MDP (Sutton & Barto 2018, chapter 4).

Policy evaluation is the MRP Bellman equation of ``mdp.mrp(pi)``; value iteration
repeats the Bellman optimality backup. Both share ``MRP.sweeps``' convergence loop.
Policy evaluation sweeps are synchronous (two arrays) by default, as in S&B's
Figure 4.1; ``in_place=True`` gives the in-place variant of the book's pseudocode.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _checks
from .models import MDP, _converge, q_from_v
from .policies import (
    check_policy,
    greedy_actions,
    greedy_from_q,
    greedy_policy,
    uniform_policy,
)

__all__ = [
    "DPResult",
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
    hide a loop: on S&B's random walk every inner state has ``V* = 1``, and
    lowest-index ties send A right and B left forever. So among the tied best
    actions we pick, state by state outwards from the terminal states, one that
    moves closer to them with positive probability (ties: lowest index).
    """
    pi = np.array(greedy_from_q(mdp, Q))
    if mdp.gamma < 1.0:
        return pi
    tied = greedy_actions(mdp, Q)
    done = mdp.terminal.copy()
    while True:
        toward = tied & (mdp.P[:, :, done].sum(axis=2) > 0) & ~done[:, None]
        states = np.flatnonzero(toward.any(axis=1))
        if states.size == 0:
            return pi
        pi[states] = 0.0
        pi[states, np.argmax(toward[states], axis=1)] = 1.0
        done[states] = True


def _result(mdp: MDP, V: np.ndarray, iterations: int, pi=None) -> DPResult:
    Q = q_from_v(mdp, V)
    pi = _proper_greedy(mdp, Q) if pi is None else np.array(pi)
    _readonly(V, Q, pi)
    return DPResult(V=V, Q=Q, policy=pi, iterations=iterations)


def policy_iteration(mdp: MDP, policy=None, max_iterations: int = 1000) -> DPResult:
    """Policy iteration: evaluate, improve, repeat until the policy is stable.

    Starts from ``policy`` (default: uniform random). Each evaluation is exact (the
    linear solve of ``mdp.mrp(pi)``). The policy counts as stable when no action
    improves on it by more than a rounding error in any state, which stops the
    flip-flopping between equally good actions that an exact "policy unchanged"
    test allows (S&B Exercise 4.4). ``iterations`` counts the evaluations and
    ``policy`` is the stable policy itself. With gamma = 1 every policy visited
    must reach a terminal state; evaluating one that does not raises ValueError.
    """
    mdp = _mdp(mdp)
    pi = uniform_policy(mdp) if policy is None else check_policy(mdp, policy)
    max_iterations = _checks.positive_int("max_iterations", max_iterations, False)
    for iteration in range(1, max_iterations + 1):
        V = mdp.mrp(pi).values()
        Q = q_from_v(mdp, V)
        V_pi = np.einsum("sa,sa->s", pi, np.where(mdp.allowed, Q, 0.0))
        tolerance = 1e-9 * max(1.0, np.abs(V).max())
        if np.all(Q.max(axis=1) - V_pi <= tolerance):
            return _result(mdp, V, iteration, pi)
        pi = greedy_from_q(mdp, Q)
    raise ValueError(f"policy iteration did not stabilise in {max_iterations} steps")


def value_iteration(
    mdp: MDP, theta: float = 1e-10, max_sweeps: int | None = None
) -> DPResult:
    """Value iteration: ``V(s) <- max_a R[s, a] + gamma sum_s' P[s, a, s'] V(s')``.

    Synchronous sweeps from ``V = 0`` until the largest change is below ``theta``;
    ``iterations`` counts the sweeps. ``policy`` is greedy in ``Q``; with gamma = 1
    ties are broken towards the terminal states so that the policy ends episodes.
    """
    mdp = _mdp(mdp)

    def sweeps(V):
        while True:
            V = q_from_v(mdp, V).max(axis=1)
            yield V

    V0 = np.zeros(mdp.n_states)
    V, n = _converge(sweeps(V0), V0, theta, max_sweeps)
    return _result(mdp, V, n)
