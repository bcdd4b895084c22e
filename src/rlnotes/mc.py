"""Monte Carlo prediction: ``V(s)`` as the average of the returns that follow ``s``.

The lecture's empirical mean ``V(s) = sum_t 1[S_t = s] G_t / sum_t 1[S_t = s]``,
computed incrementally after each episode, or with a constant step ``alpha``
(constant-alpha MC, Sutton & Barto 2018, eq. 6.1).
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Callable

import numpy as np

from . import _checks
from .loop import MAX_STEPS, check_max_steps, rollout, warn_truncated
from .returns import returns


def _prepare(env, policy, V0, seed) -> tuple[Callable, np.ndarray]:
    """The action function ``act(s)`` and the initial ``V`` for a Discrete ``env``.

    ``policy`` is a callable ``policy(state, rng) -> action`` or an (S, A) array of
    probabilities; ``rng = numpy.random.default_rng(seed)``.
    """
    obs, act_space = env.observation_space, env.action_space
    if not hasattr(obs, "n") or not hasattr(act_space, "n"):
        raise TypeError(
            "prediction needs Discrete observation and action spaces, got "
            f"{obs} and {act_space}"
        )
    n_states, n_actions = int(obs.n), int(act_space.n)
    rng = np.random.default_rng(seed)
    if callable(policy):

        def act(s):
            return policy(s, rng)

    else:
        pi = _checks.real_array("policy", policy, (n_states, n_actions))
        _checks.stochastic_rows("policy", pi, lambda i: f"state {i[0]}")
        cumulative = np.cumsum(pi, axis=1)
        cumulative /= cumulative[:, -1:]
        rows = cumulative.tolist()  # bisect on lists: searchsorted(side="right")

        def act(s):
            return bisect_right(rows[s], rng.random())

    if np.ndim(V0) == 0:
        V = np.full(n_states, float(_checks.real_array("V0", V0)))
    else:
        V = _checks.real_array("V0", V0, (n_states,)).copy()
    return act, V


def _check(episodes, gamma, alpha) -> tuple[int, float, float | None]:
    episodes = _checks.positive_int("episodes", episodes, allow_zero=False)
    gamma = _checks.gamma_value(gamma)
    alpha = (
        None if alpha is None else _checks.unit_interval("alpha", alpha, open_low=True)
    )
    return episodes, gamma, alpha


def mc_prediction(
    env,
    policy,
    episodes: int,
    gamma: float,
    first_visit: bool = True,
    seed: int | None = None,
    *,
    alpha: float | None = None,
    V0=0.0,
    max_steps: int | None = MAX_STEPS,
    history: bool = False,
) -> np.ndarray:
    """Estimate ``V_pi`` of a Discrete-observation ``env`` from sampled episodes.

    Parameters
    ----------
    env
        A gymnasium environment with Discrete observations (states ``0 .. n-1``).
    policy
        A callable ``policy(state, rng) -> action`` or an (S, A) array ``pi[s, a]``.
    episodes, gamma
        Number of episodes and the discount factor.
    first_visit
        Average the return after the first visit of ``s`` in each episode only
        (default), or after every visit.
    seed
        Seeds the policy's generator and ``env.reset`` of the first episode.
    alpha
        ``None``: sample means (step ``1 / N(s)``); a number: constant-alpha MC.
    V0
        Initial estimate, a number or an array of length n.
    max_steps
        Truncate episodes after this many steps (default
        :data:`rlnotes.loop.MAX_STEPS`; ``None``: no limit). A truncated episode has
        no returns and is not used; an :class:`~rlnotes.loop.EpisodeLimitWarning`
        says when the default limit cut episodes.
    history
        Return the (episodes, n) array of the estimates after each episode.

    Returns
    -------
    numpy.ndarray
        ``V`` of length n (or the history; its last row is ``V``). States entered
        at termination get value 0; unvisited states keep ``V0``.
    """
    episodes, gamma, alpha = _check(episodes, gamma, alpha)
    max_steps = check_max_steps(max_steps)
    act, V = _prepare(env, policy, V0, seed)
    N = np.zeros(len(V), dtype=int)
    H = np.empty((episodes, len(V)))
    cut = 0
    for i in range(episodes):
        episode = list(
            rollout(env, act, seed=seed if i == 0 else None, max_steps=max_steps)
        )
        *_, s1, terminated, truncated = episode[-1]
        cut += truncated and len(episode) == max_steps
        if terminated:
            V[s1] = 0.0
            G = returns([r for _, _, r, *_ in episode], gamma)
            seen = set()
            for (s, *_), g in zip(episode, G, strict=True):
                s = int(s)
                if first_visit and s in seen:
                    continue
                seen.add(s)
                N[s] += 1
                V[s] += (alpha if alpha is not None else 1.0 / N[s]) * (g - V[s])
        H[i] = V
    warn_truncated("mc_prediction", cut, episodes, max_steps)
    return H if history else V
