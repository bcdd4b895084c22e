"""Policies of a tabular MDP as (S, A) arrays of probabilities ``pi[s, a] = pi(a|s)``.

A deterministic policy is the special case of one-hot rows. Every function here returns
a read-only array; ``check_policy`` (defined with the models, :mod:`rlnotes.mdp.models`)
is the validation every consumer goes through.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from .models import MDP, check_policy, q_from_v

__all__ = [
    "check_policy",
    "deterministic_policy",
    "greedy_actions",
    "greedy_from_q",
    "greedy_mask",
    "greedy_policy",
    "uniform_policy",
]


def _mdp(mdp) -> MDP:
    if not isinstance(mdp, MDP):
        raise TypeError(f"expected an MDP, got {type(mdp).__name__}")
    return mdp


def _readonly(pi: np.ndarray) -> np.ndarray:
    pi.flags.writeable = False
    return pi


def uniform_policy(mdp: MDP) -> np.ndarray:
    """The equiprobable random policy over the actions allowed in each state."""
    allowed = _mdp(mdp).allowed.astype(float)
    return _readonly(allowed / allowed.sum(axis=1, keepdims=True))


def greedy_actions(mdp: MDP, Q) -> np.ndarray:
    """Boolean (S, A) mask of the maximising actions of ``Q`` in each state.

    Values within a rounding error (1e-9 relative) of the best count as ties, so
    actions that are exactly as good on paper tie however the floats came out.
    Entries of unavailable actions are ignored (``q_from_v`` makes them -inf).
    """
    _mdp(mdp)
    shape = (mdp.n_states, mdp.n_actions)
    try:
        Q = np.array(Q, dtype=float)
    except (TypeError, ValueError) as err:
        raise TypeError(f"Q must be an array of numbers: {err}") from None
    if Q.shape != shape:
        raise ValueError(f"Q must have shape {shape}, got {Q.shape}")
    if not np.isfinite(Q[mdp.allowed]).all():
        raise ValueError("Q contains NaN or infinite values on available actions")
    return greedy_mask(mdp, Q)


def greedy_mask(mdp: MDP, Q: np.ndarray) -> np.ndarray:
    """:func:`greedy_actions` without the checks, for a ``Q`` an algorithm made."""
    Q = np.where(mdp.allowed, Q, -np.inf)
    best = Q.max(axis=1, keepdims=True)
    tolerance = 1e-9 * max(1.0, np.abs(best).max())
    return Q >= best - tolerance


def greedy_from_q(mdp: MDP, Q) -> np.ndarray:
    """The deterministic policy picking ``argmax_a Q[s, a]`` (ties, as in
    :func:`greedy_actions`, go to the lowest index)."""
    best = greedy_actions(mdp, Q)
    pi = np.zeros(best.shape)
    pi[np.arange(mdp.n_states), np.argmax(best, axis=1)] = 1.0
    return _readonly(pi)


def greedy_policy(mdp: MDP, V) -> np.ndarray:
    """The policy that is greedy with respect to ``V`` (one-step look-ahead).

    ``pi(s) = argmax_a R[s, a] + gamma sum_s' P[s, a, s'] V[s']``; ties go to the
    lowest action index, so the result is deterministic.

    >>> import rlnotes as rl
    >>> grid = rl.examples.gridworld_4x4()
    >>> pi = greedy_policy(grid, rl.dp.policy_evaluation(grid, uniform_policy(grid)))
    >>> [grid.actions[a] for a in pi.argmax(axis=1)[:4]]
    ['up', 'left', 'left', 'down']
    """
    return greedy_from_q(mdp, q_from_v(mdp, V))


def deterministic_policy(mdp: MDP, actions) -> np.ndarray:
    """The one-hot policy taking ``actions[s]`` in each state.

    ``actions`` is a sequence of action labels in state order, or a mapping from
    state label to action label covering every state.
    """
    _mdp(mdp)
    if isinstance(actions, Mapping):
        missing = [s for s in mdp.states if s not in actions]
        if missing:
            raise ValueError(f"no action given for states {missing}")
        for s in actions:
            mdp.index(s)  # raises for an unknown state
        actions = [actions[s] for s in mdp.states]
    elif isinstance(actions, str) or not isinstance(actions, Sequence | np.ndarray):
        raise TypeError("actions must be a sequence (one per state) or a mapping")
    if len(actions) != mdp.n_states:
        raise ValueError(
            f"actions has {len(actions)} entries but the MDP has {mdp.n_states} states"
        )
    pi = np.zeros((mdp.n_states, mdp.n_actions))
    for s, a in enumerate(actions):
        pi[s, mdp.action_index(a)] = 1.0
    return _readonly(check_policy(mdp, pi).copy())
