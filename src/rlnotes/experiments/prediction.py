"""Sutton & Barto's chapter 6 prediction experiment (book chapter 6).

:func:`example_6_2`: Example 6.2's comparison of TD(0) and constant-alpha MC on
the random walk (RMS error against episodes, for several step sizes).
"""

from __future__ import annotations

import gymnasium
import numpy as np

from .. import _checks
from ..learn import mc, td
from ..mdp import policies

__all__ = ["example_6_2"]


def example_6_2(
    alphas: dict | None = None,
    runs: int = 100,
    episodes: int = 100,
    V0: float = 0.5,
    seed: int = 0,
) -> dict[tuple[str, float], np.ndarray]:
    """S&B Example 6.2 (right panel): RMS error of TD(0) and constant-alpha MC.

    On the random walk (``rlnotes/RandomWalk-v0``), with the uniform random policy,
    from ``V = V0``: for each method and step size, the RMS error over A..E after
    0, 1, ..., ``episodes`` episodes, averaged over ``runs`` runs. The runs are
    played side by side from the walk's model (``runs=`` of
    :func:`rlnotes.learn.td.td0_prediction` and
    :func:`rlnotes.learn.mc.mc_prediction`), from ``default_rng(seed)``: every method
    and step size sees the same episodes. MC
    is every-visit (``first_visit=False``). ``alphas`` defaults to S&B's
    ``{"TD": (0.05, 0.1, 0.15), "MC": (0.01, 0.02, 0.03, 0.04)}``. Returns
    ``{(method, alpha): curve}``, each curve of length ``episodes + 1``.
    """
    if alphas is None:
        alphas = {"TD": (0.05, 0.1, 0.15), "MC": (0.01, 0.02, 0.03, 0.04)}
    unknown = set(alphas) - {"TD", "MC"}
    if unknown:
        raise ValueError(f"methods must be 'TD' or 'MC', got {sorted(unknown)}")
    runs = _checks.positive_int("runs", runs)
    env = gymnasium.make("rlnotes/RandomWalk-v0")
    mdp = env.unwrapped.mdp
    pi = policies.uniform_policy(mdp)
    true = mdp.mrp(pi).values()[1:6]
    start = np.full((runs, 1, mdp.n_states), V0)
    kw = dict(gamma=1.0, seed=seed, V0=V0, history=True, runs=runs)

    def history(method, alpha):  # (runs, episodes, S)
        if method == "TD":
            return td.td0_prediction(env, pi, episodes, alpha=alpha, **kw)
        return mc.mc_prediction(env, pi, episodes, alpha=alpha, first_visit=False, **kw)

    def rms(H):  # (runs, episodes + 1): RMS error over A..E
        return np.sqrt(((H[..., 1:6] - true) ** 2).mean(axis=-1))

    return {
        (method, a): rms(np.concatenate([start, history(method, a)], axis=1)).mean(
            axis=0
        )
        for method, values in alphas.items()
        for a in values
    }
