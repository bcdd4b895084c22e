"""TD(0) prediction: move ``V(S_t)`` towards ``R_{t+1} + gamma V(S_{t+1})`` each step.

Sutton & Barto 2018, section 6.1; the lecture's
``V(S_t) <- V(S_t) + alpha (R_{t+1} + gamma V(S_{t+1}) - V(S_t))``.
"""

from __future__ import annotations

import numpy as np

from .loop import MAX_STEPS, check_max_steps, rollout, warn_truncated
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
    max_steps: int | None = MAX_STEPS,
    history: bool = False,
) -> np.ndarray:
    """Estimate ``V_pi`` of a Discrete-observation ``env`` online with TD(0).

    ``policy``, ``seed``, ``V0``, ``max_steps`` (default
    :data:`rlnotes.loop.MAX_STEPS`, with a warning when it cuts episodes) and
    ``history`` as in :func:`rlnotes.mc.mc_prediction`. A terminal transition
    does not bootstrap (the state entered gets value 0); a truncated one does,
    from ``V(s1)``.

    Returns
    -------
    numpy.ndarray
        ``V`` of length n, or with ``history=True`` the (episodes, n) estimates after
        each episode.
    """
    episodes, gamma, alpha = _check(episodes, gamma, alpha)
    if alpha is None:
        raise TypeError("alpha must be a real number in (0, 1], got None")
    max_steps = check_max_steps(max_steps)
    act, V0 = _prepare(env, policy, V0, seed)
    V = V0.tolist()  # Python floats: the same arithmetic, less overhead per step
    H = np.empty((episodes, len(V)))
    cut = 0
    for i in range(episodes):
        steps = 0
        # the last step's ``truncated`` is read after the loop
        for s, _, r, s1, terminated, truncated in rollout(  # noqa: B007
            env, act, seed=seed if i == 0 else None, max_steps=max_steps
        ):
            s, s1 = int(s), int(s1)
            if terminated:
                V[s1] = 0.0
            V[s] += alpha * (r + gamma * V[s1] - V[s])
            steps += 1
        cut += truncated and steps == max_steps
        H[i] = V
    warn_truncated("td0_prediction", cut, episodes, max_steps)
    return H if history else np.array(V)
