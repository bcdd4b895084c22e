"""Returns: the (discounted) sum of rewards from a time step on.

``rewards[k]`` is ``R_{t+k+1}``, the reward received ``k + 1`` steps after time ``t``.
"""

from __future__ import annotations

import numpy as np

from .. import _checks


def _rewards(rewards) -> np.ndarray:
    r = _checks.real_array("rewards", rewards)
    if r.ndim != 1:
        raise ValueError(f"rewards must be one-dimensional, got shape {r.shape}")
    return r


def discounted_return(rewards, gamma: float) -> float:
    """``G_t = sum_k gamma^k R_{t+k+1}`` for one sequence of rewards.

    Summed left to right with Python floats, in the same order as the lecture's
    ``G`` function, so the printed digits agree with it exactly (a numpy ``sum`` or
    a backwards recursion differs in the last digits).

    >>> discounted_return([1, 1, 1], 0.5)  # 1 + 0.5 + 0.25
    1.75
    """
    gamma = _checks.gamma_value(gamma)
    G = 0.0
    for k, r in enumerate(_rewards(rewards).tolist()):
        G += gamma**k * r
    return G


def returns(rewards, gamma: float) -> np.ndarray:
    """``G_t`` for every step ``t`` of an episode, by ``G_t = R_{t+1} + gamma G_{t+1}``.

    ``rewards`` is ``R_1 .. R_T``; the result is ``G_0 .. G_{T-1}``.

    >>> returns([1, 1, 1], 0.5)
    array([1.75, 1.5 , 1.  ])
    """
    gamma = _checks.gamma_value(gamma)
    r = _rewards(rewards)
    G = np.zeros(len(r))
    g = 0.0
    for t in range(len(r) - 1, -1, -1):
        g = r[t] + gamma * g
        G[t] = g
    return G
