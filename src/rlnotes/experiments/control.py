"""Sutton & Barto's TD control figures (book chapters 7 and 9): Figures 6.3 and 7.4.

Each function runs the experiment of one figure with the package's algorithms and
returns the numbers the figure plots; the chapters draw them.

- :func:`figure_6_3`: SARSA, Expected SARSA and Q-learning on cliff walking over
  step sizes, interim and asymptotic performance (chapter 7), with
  :func:`rlnotes.learn.runs.control_runs`.
- :func:`figure_7_4`: which action values one episode changes under one-step and
  n-step SARSA (chapter 9), with :func:`rlnotes.learn.offpolicy.n_step_sarsa`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..envs.examples import maximization_bias
from ..envs.grid import GridMDP, build
from ..learn.offpolicy import Streams, behaviour_streams, n_step_sarsa
from ..learn.runs import control_runs, q_learning_runs
from ..mdp.models import MDP

__all__ = [
    "FIGURE_6_3_METHODS",
    "FIGURE_7_4_MAP",
    "NStepEpisode",
    "cliff_walking",
    "figure_6_3",
    "figure_7_4",
    "figure_6_5",
]

#: The methods of Figure 6.3: label -> ``method`` of :func:`control_runs`.
FIGURE_6_3_METHODS = {
    "SARSA": "sarsa",
    "Expected SARSA": "expected_sarsa",
    "Q-learning": "q_learning",
}


def cliff_walking() -> tuple[MDP, int]:
    """Gymnasium's ``CliffWalking-v1`` as an MDP (gamma 1) and its start state index.

    S&B's Example 6.6: 4 x 12 cells, every step -1, a step into the cliff -100 and
    back to the start (the episode goes on), the goal terminal.
    """
    import gymnasium as gym

    env = gym.make("CliffWalking-v1")
    return MDP.from_gymnasium(env, gamma=1.0), int(env.unwrapped.start_state_index)


def figure_6_3(
    alphas: Sequence[float] = tuple(np.arange(1, 11) / 10),
    interim_runs: int = 200,
    asymptotic_runs: int = 10,
    interim_episodes: int = 100,
    asymptotic_episodes: int = 1000,
    epsilon: float = 0.1,
    seed: int = 0,
) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """S&B Figure 6.3: mean return per episode on cliff walking against alpha.

    For each method of :data:`FIGURE_6_3_METHODS` and step size: ``"interim"``, the
    mean sum of rewards per episode over the first ``interim_episodes`` episodes,
    averaged over ``interim_runs`` runs; ``"asymptotic"``, the same over
    ``asymptotic_episodes`` episodes and ``asymptotic_runs`` runs. Epsilon-greedy
    with ``epsilon``, ``Q = 0``, gamma 1, ties at random, episodes never cut (as
    S&B and Zhang's reproduction). S&B use 50 000 interim runs and 100 000
    episodes for the asymptote; Zhang's code 10 runs of 1000 episodes for both.
    Returns ``{(phase, method): (mean over alphas, standard error over the runs)}``.

    >>> out = figure_6_3(alphas=(0.5,), interim_runs=4, asymptotic_runs=2,
    ...                  interim_episodes=5, asymptotic_episodes=10)
    >>> sorted(out)[:2], out["interim", "SARSA"][0].shape
    ([('asymptotic', 'Expected SARSA'), ('asymptotic', 'Q-learning')], (1,))
    """
    alphas = np.array(
        [_checks.unit_interval("alpha", a, open_low=True) for a in alphas]
    )
    phases = {
        "interim": (
            _checks.positive_int("interim_runs", interim_runs),
            _checks.positive_int("interim_episodes", interim_episodes),
        ),
        "asymptotic": (
            _checks.positive_int("asymptotic_runs", asymptotic_runs),
            _checks.positive_int("asymptotic_episodes", asymptotic_episodes),
        ),
    }
    cliff, start = cliff_walking()
    seeds = np.random.SeedSequence(seed).spawn(len(phases) * len(FIGURE_6_3_METHODS))
    out = {}
    for (phase, (runs, episodes)), block in zip(
        phases.items(), (seeds[:3], seeds[3:]), strict=True
    ):
        for (name, method), ss in zip(FIGURE_6_3_METHODS.items(), block, strict=True):
            result = control_runs(
                cliff,
                runs * alphas.size,
                episodes,
                np.repeat(alphas, runs),
                epsilon,
                method=method,
                start=start,
                seed=ss,
                max_steps=10**7,
                together=False,
            )
            per_run = result.returns.mean(axis=1).reshape(alphas.size, runs)
            se = (
                per_run.std(axis=1, ddof=1) / np.sqrt(runs)
                if runs > 1
                else np.zeros(alphas.size)
            )
            out[phase, name] = (per_run.mean(axis=1), se)
    return out


#: The grid of Figure 7.4: an open field with the goal ``G`` and the start ``S``.
FIGURE_7_4_MAP = """
..........
..........
.......G..
..........
..........
..........
S.........
"""


@dataclass(frozen=True)
class NStepEpisode:
    """What :func:`figure_7_4` returns.

    ``mdp``: the grid; ``path``: the cells the episode visits, start to goal;
    ``actions[t]``: the action taken in ``path[t]``; ``Q[n]``: the (S, A) action
    values after the episode under ``n``-step SARSA from ``Q = 0``; ``updated[n]``:
    the ``(state index, action)`` pairs that episode changed, in the order of
    their last visit.
    """

    mdp: GridMDP
    path: tuple
    actions: tuple
    Q: dict
    updated: dict


def figure_7_4(
    ns: Sequence[int] = (1, 10),
    alpha: float = 0.5,
    explore: float = 0.6,
    seed: int = 1,
) -> NStepEpisode:
    """S&B Figure 7.4: the action values one episode strengthens, by n-step SARSA.

    One episode on :data:`FIGURE_7_4_MAP` (every step 0, entering ``G`` +1, gamma
    0.9), walked by a behaviour that takes a shortest-path move with probability
    ``1 - explore`` and a uniformly random one otherwise. From ``Q = 0``, on-policy
    :func:`rlnotes.learn.offpolicy.n_step_sarsa` (target = behaviour, so every ratio is
    1) learns from that episode once per ``n``: only pairs at most ``n`` steps
    before the goal see the reward.

    >>> out = figure_7_4(ns=(1, 10))
    >>> len(out.updated[1]), len(out.updated[10]) <= 10
    (1, True)
    """
    ns = tuple(_checks.positive_int("n", n) for n in ns)
    alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    explore = _checks.unit_interval("explore", explore)
    from ..mdp.dp import value_iteration

    mdp = build(FIGURE_7_4_MAP, terminals={"G": 1.0}, gamma=0.9)
    q_star = value_iteration(mdp).Q
    best = np.isclose(q_star, q_star.max(axis=1, keepdims=True)) & mdp.allowed
    b = explore / mdp.n_actions + (1 - explore) * best / best.sum(axis=1, keepdims=True)
    start = mdp.index(mdp.layout.start)
    streams = behaviour_streams(mdp, b, 1, 1, start, seed=seed)
    L = int(streams.length[0])
    one = Streams(*(x[:, :L] for x in streams.astuple()[:5]), streams.length)
    s, a = one.s[0].tolist(), one.a[0].tolist()
    path = tuple(mdp.states[i] for i in [*s, int(one.s1[0, -1])])
    Q, updated = {}, {}
    for n in ns:
        Q[n] = n_step_sarsa(mdp, one, b, b, n, alpha)[0]
        changed = {(int(i), int(j)) for i, j in zip(*np.nonzero(Q[n]), strict=True)}
        last = dict.fromkeys(reversed(list(zip(s, a, strict=True))))  # last visits
        updated[n] = tuple(reversed([p for p in last if p in changed]))
    return NStepEpisode(mdp, path, tuple(a), Q, updated)


def figure_6_5(
    runs: int = 10_000,
    episodes: int = 300,
    alpha: float = 0.1,
    epsilon: float = 0.1,
    n_b_actions: int = 10,
    seed: int = 0,
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """S&B Figure 6.5: % left actions from A, Q-learning against Double Q-learning.

    On :func:`rlnotes.envs.examples.maximization_bias` with B's rewards N(-0.1, 1),
    gamma 1. Returns, per method, the percentage of runs that went left from A in
    each episode and its standard error over the runs.

    Examples
    --------
    >>> out = figure_6_5(runs=500, episodes=20)
    >>> left, se = out["Q-learning"]
    >>> left.shape, bool(left[5:].mean() > out["Double Q-learning"][0][5:].mean())
    ((20,), True)
    """
    mdp = maximization_bias(n_b_actions)
    A = mdp.index("A")
    std = np.zeros((mdp.n_states, mdp.n_actions))
    std[mdp.index("B")] = 1.0
    out = {}
    for name, double in (("Q-learning", False), ("Double Q-learning", True)):
        result = q_learning_runs(
            mdp,
            runs,
            episodes,
            alpha,
            epsilon,
            double=double,
            start=A,
            reward_std=std,
            seed=seed,
        )
        left = 100.0 * (result.first_action == 0)
        se = left.std(axis=0, ddof=1) / np.sqrt(runs) if runs > 1 else 0 * left[0]
        out[name] = (left.mean(axis=0), se)
    return out
