"""TD(0) prediction: move ``V(S_t)`` towards ``R_{t+1} + gamma V(S_{t+1})`` each step.

Sutton & Barto 2018, section 6.1; the lecture's
``V(S_t) <- V(S_t) + alpha (R_{t+1} + gamma V(S_{t+1}) - V(S_t))``.
"""

from __future__ import annotations

import numpy as np

from .loop import rollout
from .mc import _check, _prepare


def td0_prediction(
    env,
    policy,
    episodes: int,
    alpha: float,
    gamma: float,
    seed: int | None = None,
    V0=0.0,
    *,
    max_steps: int | None = None,
    history: bool = False,
) -> np.ndarray:
    """Estimate ``V_pi`` of a Discrete-observation ``env`` online with TD(0).

    ``policy``, ``seed``, ``V0``, ``max_steps`` and ``history`` as in
    :func:`rlnotes.mc.mc_prediction`. A terminal transition does not bootstrap (the
    state entered gets value 0); a truncated one does, from ``V(s1)``.

    Returns
    -------
    numpy.ndarray
        ``V`` of length n, or with ``history=True`` the (episodes, n) estimates after
        each episode.
    """
    episodes, gamma, alpha = _check(episodes, gamma, alpha)
    if alpha is None:
        raise TypeError("alpha must be a real number in (0, 1], got None")
    act, V = _prepare(env, policy, V0, seed)
    H = np.empty((episodes, len(V)))
    for i in range(episodes):
        for step in rollout(
            env, act, seed=seed if i == 0 else None, max_steps=max_steps
        ):
            s, s1 = int(step.s), int(step.s1)
            if step.terminated:
                V[s1] = 0.0
            V[s] += alpha * (step.r + gamma * V[s1] - V[s])
        H[i] = V
    return H if history else V
