"""TD control (Q-learning, Double Q-learning, SARSA, Expected SARSA) over many runs.

Sutton & Barto's Figure 6.5 averages 10 000 runs of 300 episodes; played one
episode at a time through gymnasium (:class:`rlnotes.envs.MDPEnv`,
:class:`rlnotes.learn.wrappers.RewardNoise`,
:class:`rlnotes.learn.wrappers.AllowedActions` and the agents of
:mod:`rlnotes.learn.agents`) that is millions of Python calls. Here
each run is a row: every step, all live runs choose epsilon-greedily among the
allowed actions (ties at random), sample ``s'`` from ``P`` and a reward
``R[s, a] + std[s, a] N(0, 1)``, and update their own tables, in the order the
agents do. The tests compare the two on the same MDP.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks
from .._sampling import cumulative, draws
from ..mdp.models import MDP
from .control import (
    epsilon_greedy,
    expected_sarsa_target,
    greedy,
    move,
    q_learning_target,
    sarsa_target,
)

__all__ = ["METHODS", "ControlRuns", "control_runs", "q_learning_runs"]


@dataclass(frozen=True)
class ControlRuns:
    """What :func:`control_runs` (and :func:`q_learning_runs`) return.

    ``first_action[i, k]`` is the action run ``i`` took at the start of episode
    ``k``; ``steps[i, k]`` that episode's length; ``Q`` the final (runs, S, A)
    tables (for Double Q-learning the mean of the two); ``returns[i, k]`` the sum
    of the episode's rewards (undiscounted).
    """

    first_action: np.ndarray
    steps: np.ndarray
    Q: np.ndarray
    returns: np.ndarray


#: The methods of :func:`control_runs`, with the target each uses
#: (:mod:`rlnotes.learn.control`).
METHODS = ("q_learning", "double_q_learning", "sarsa", "expected_sarsa")


def control_runs(
    mdp: MDP,
    runs: int,
    episodes: int,
    alpha=0.1,
    epsilon: float = 0.1,
    *,
    method: str = "q_learning",
    start: int = 0,
    reward_std=0.0,
    seed: int | None = None,
    max_steps: int = 1000,
    together: bool = True,
) -> ControlRuns:
    """Run a tabular TD control method ``runs`` times at once.

    ``method`` is one of :data:`METHODS`: Q-learning (S&B 6.8), Double Q-learning
    (S&B 6.10: tables A and B swapped at random, A picks, B evaluates), SARSA (S&B
    6.7: ``A'`` drawn epsilon-greedily in ``S'`` and taken next) or Expected SARSA
    (S&B 6.9; it needs every action allowed), with the targets of
    :mod:`rlnotes.learn.control`, the ones the agents of :mod:`rlnotes.learn.agents`
    use.

    Each run starts from ``Q = 0`` and plays ``episodes`` episodes from state
    index ``start``, acting epsilon-greedily among ``mdp.allowed`` actions (in
    the mean of both tables for Double Q-learning), ties at random; maxima over
    allowed actions, no bootstrap after a terminal state. ``alpha`` is a number
    or one per run. Rewards are ``R[s, a]`` plus Gaussian noise of standard
    deviation ``reward_std`` (a number or an (S, A) array, as
    :class:`rlnotes.learn.wrappers.RewardNoise`). Episodes are cut after ``max_steps``
    steps. With ``together`` all runs play episode ``k`` at once (the runs that
    have ended it wait); otherwise each run starts its next episode as soon as
    one ends, which makes fewer loop steps when episode lengths vary.

    >>> import gymnasium as gym
    >>> import rlnotes as rl
    >>> cliff = rl.MDP.from_gymnasium(gym.make("CliffWalking-v1"), gamma=1.0)
    >>> out = control_runs(cliff, 5, 50, 0.5, method="sarsa", start=36, seed=0)
    >>> out.returns.shape, bool(out.returns[:, -10:].mean() > -60)
    ((5, 50), True)
    """
    if not isinstance(mdp, MDP):
        raise TypeError(f"mdp must be an rlnotes MDP, got {type(mdp).__name__}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    runs = _checks.positive_int("runs", runs)
    episodes = _checks.positive_int("episodes", episodes)
    max_steps = _checks.positive_int("max_steps", max_steps)
    alpha = np.broadcast_to(_checks.real_array("alpha", alpha), (runs,))
    if not ((alpha > 0) & (alpha <= 1)).all():
        raise ValueError("alpha must lie in (0, 1] (a number or one per run)")
    epsilon = _checks.unit_interval("epsilon", epsilon)
    S, A = mdp.n_states, mdp.n_actions
    start = _checks.nonnegative_int("start", start)
    if start >= S or mdp.terminal[start]:
        raise ValueError(f"start must be a non-terminal state index, got {start}")
    std = np.broadcast_to(_checks.real_array("reward_std", reward_std), (S, A))
    if np.any(std < 0):
        raise ValueError("reward_std must be >= 0")
    allowed, R, gamma, terminal = (
        mdp.allowed,
        np.asarray(mdp.R),
        mdp.gamma,
        mdp.terminal,
    )
    if method == "expected_sarsa" and not allowed.all():  # pi over allowed actions
        raise ValueError("method 'expected_sarsa' needs every action allowed")
    cdf = cumulative(mdp.P)  # the dense view: models of at most DENSE_LIMIT entries
    double, on_policy = method == "double_q_learning", method == "sarsa"
    mask = None if allowed.all() else allowed  # skip the masks if all are allowed
    rng = np.random.default_rng(seed)
    tables = [np.zeros((runs, S, A)) for _ in range(2 if double else 1)]
    first = np.zeros((runs, episodes), dtype=int)
    steps = np.zeros((runs, episodes), dtype=int)
    total = np.zeros((runs, episodes))
    every = np.arange(runs)
    pending = np.zeros(runs, dtype=int)  # SARSA: the next action, drawn in learning
    episode = np.zeros(runs, dtype=int)  # each run's current episode
    length = np.zeros(runs, dtype=int)  # ... its steps so far
    gain = np.zeros(runs)  # ... and their rewards
    s = np.full(runs, start)
    live = every
    while live.size:
        i, si = live, s[live]
        fresh = (length[i] == 0).nonzero()[0]
        if on_policy:  # A was drawn with the last update, except at the start
            a = pending[i]
            if fresh.size:
                j, sj = i[fresh], si[fresh]
                ok = None if mask is None else mask[sj]
                a[fresh] = epsilon_greedy(tables[0][j, sj], epsilon, rng, ok)
        else:
            q = tables[0][i, si] if not double else tables[0][i, si] + tables[1][i, si]
            a = epsilon_greedy(q, epsilon, rng, None if mask is None else mask[si])
        if fresh.size:
            first[i[fresh], episode[i[fresh]]] = a[fresh]
        u = rng.random(len(i))
        s1 = draws(cdf[si, a], u)
        r = R[si, a] + std[si, a] * rng.standard_normal(len(i))
        done = terminal[s1]
        ok1 = None if mask is None else mask[s1]
        lr = alpha[i]
        if double:
            coin = rng.random(len(i)) < 0.5
            qa, qb = tables[0][i, s1], tables[1][i, s1]
            pick = np.where(coin[:, None], qa, qb)  # the table updated chooses
            other = np.where(coin[:, None], qb, qa)  # ... the other evaluates
            target = sarsa_target(r, gamma, other, greedy(pick, rng, ok1), done)
            for table, mine in ((tables[0], coin), (tables[1], ~coin)):
                move(table, (i[mine], si[mine], a[mine]), target[mine], lr[mine])
        else:
            Q = tables[0]
            q1 = Q[i, s1]
            if method == "q_learning":
                q1 = q1 if mask is None else np.where(ok1, q1, -np.inf)
                target = q_learning_target(r, gamma, q1, done)
            elif method == "expected_sarsa":
                target = expected_sarsa_target(r, gamma, q1, epsilon, done)
            else:
                pending[i] = a1 = epsilon_greedy(q1, epsilon, rng, ok1)
                target = sarsa_target(r, gamma, q1, a1, done)
            move(Q, (i, si, a), target, lr)
        gain[i] += r
        length[i] += 1
        end = done | (length[i] >= max_steps)
        s[i] = np.where(end, start, s1)
        e = i[end]
        if e.size:
            k = episode[e]
            steps[e, k], total[e, k] = length[e], gain[e]
            episode[e] = k + 1
            length[e], gain[e] = 0, 0.0
        if together:  # the others wait until every run has ended this episode
            live = i[~end]
            if live.size == 0:
                live = every if episode[0] < episodes else every[:0]
        elif e.size:  # a run that ended an episode starts its next one at once
            live = i[episode[i] < episodes]
    Q = tables[0] if not double else (tables[0] + tables[1]) / 2
    return ControlRuns(first, steps, Q, total)


def q_learning_runs(
    mdp: MDP,
    runs: int,
    episodes: int,
    alpha: float = 0.1,
    epsilon: float = 0.1,
    *,
    double: bool = False,
    start: int = 0,
    reward_std=0.0,
    seed: int | None = None,
    max_steps: int = 1000,
) -> ControlRuns:
    """Tabular Q-learning (or Double Q-learning) ``runs`` times at once:
    :func:`control_runs` with ``method="q_learning"`` (``"double_q_learning"``).
    """
    return control_runs(
        mdp,
        runs,
        episodes,
        alpha,
        epsilon,
        method="double_q_learning" if double else "q_learning",
        start=start,
        reward_std=reward_std,
        seed=seed,
        max_steps=max_steps,
    )
