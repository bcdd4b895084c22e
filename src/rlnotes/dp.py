"""Dynamic programming on a known tabular MDP (Sutton & Barto 2018, chapter 4).

Policy evaluation is the MRP Bellman equation of ``mdp.mrp(pi)``; value iteration
repeats the Bellman optimality backup. Both share ``MRP.sweeps``' convergence loop.
Sweeps are synchronous (two arrays) by default, as in S&B's Figure 4.1; pass
``in_place=True`` for the in-place variant the book's pseudocode uses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _checks
from .models import MDP, _converge, q_from_v
from .policies import check_policy, greedy_from_q, greedy_policy, uniform_policy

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
    """Outcome of a DP control algorithm: ``V``, ``Q``, a greedy ``policy``, and
    ``iterations`` (policy-improvement steps, or value-iteration sweeps)."""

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


def _result(mdp: MDP, V: np.ndarray, iterations: int) -> DPResult:
    Q = q_from_v(mdp, V)
    return DPResult(V=V, Q=Q, policy=greedy_from_q(mdp, Q), iterations=iterations)


def policy_iteration(mdp: MDP, policy=None, max_iterations: int = 1000) -> DPResult:
    """Policy iteration: evaluate, improve, repeat until the policy is stable.

    Starts from ``policy`` (default: uniform random). Each evaluation is exact (the
    linear solve of ``mdp.mrp(pi)``). The policy counts as stable when no action
    improves on it by more than a rounding error in any state, which stops the
    flip-flopping between equally good actions that an exact "policy unchanged"
    test allows (S&B Exercise 4.4). ``iterations`` counts the evaluations.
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
            return _result(mdp, V, iteration)
        pi = greedy_from_q(mdp, Q)
    raise ValueError(f"policy iteration did not stabilise in {max_iterations} steps")


def value_iteration(
    mdp: MDP, theta: float = 1e-10, max_sweeps: int | None = None
) -> DPResult:
    """Value iteration: ``V(s) <- max_a R[s, a] + gamma sum_s' P[s, a, s'] V(s')``.

    Synchronous sweeps from ``V = 0`` until the largest change is below ``theta``;
    ``iterations`` counts the sweeps.
    """
    mdp = _mdp(mdp)

    def sweeps(V):
        while True:
            V = q_from_v(mdp, V).max(axis=1)
            yield V

    V0 = np.zeros(mdp.n_states)
    V, n = _converge(sweeps(V0), V0, theta, max_sweeps)
    return _result(mdp, V, n)
