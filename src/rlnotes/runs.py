"""Q-learning and Double Q-learning on a tabular MDP, vectorised over many runs.

Sutton & Barto's Figure 6.5 averages 10 000 runs of 300 episodes; played one
episode at a time through gymnasium (:class:`rlnotes.envs.MDPEnv`,
:class:`rlnotes.wrappers.RewardNoise`, :class:`rlnotes.wrappers.AllowedActions`
and the agents of :mod:`rlnotes.agents`) that is millions of Python calls. Here
each run is a row: every step, all live runs choose epsilon-greedily among the
allowed actions (ties at random), sample ``s'`` from ``P`` and a reward
``R[s, a] + std[s, a] N(0, 1)``, and update their own tables, in the order the
agents do. The tests compare the two on the same MDP.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _checks
from ._sampling import cumulative, draws
from .models import MDP

__all__ = ["ControlRuns", "figure_6_5", "q_learning_runs"]


@dataclass(frozen=True)
class ControlRuns:
    """What :func:`q_learning_runs` returns.

    ``first_action[i, k]`` is the action run ``i`` took at the start of episode
    ``k``; ``steps[i, k]`` that episode's length; ``Q`` the final (runs, S, A)
    tables (for Double Q-learning the mean of the two).
    """

    first_action: np.ndarray
    steps: np.ndarray
    Q: np.ndarray


def _choose(q: np.ndarray, allowed: np.ndarray, rng) -> np.ndarray:
    """One maximising allowed action per row of ``q``, ties broken at random."""
    q = np.where(allowed, q, -np.inf)
    best = q == q.max(axis=1, keepdims=True)
    return np.argmax(np.where(best, rng.random(q.shape), -1.0), axis=1)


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
    """Run tabular Q-learning (or Double Q-learning) ``runs`` times at once.

    Each run starts from ``Q = 0`` and plays ``episodes`` episodes from state
    index ``start``, acting epsilon-greedily among ``mdp.allowed`` actions (in the
    mean of both tables for Double Q-learning), with the targets
    ``R + gamma max_a Q(S', a)`` (S&B 6.5) or ``R + gamma Q_B(S', argmax_a
    Q_A(S', a))`` with A and B swapped at random (S&B 6.7); maxima over allowed
    actions, no bootstrap after a terminal state. Rewards are ``R[s, a]`` plus
    Gaussian noise of standard deviation ``reward_std`` (a number or an (S, A)
    array, as :class:`rlnotes.wrappers.RewardNoise`). Episodes are cut after
    ``max_steps`` steps.
    """
    if not isinstance(mdp, MDP):
        raise TypeError(f"mdp must be an rlnotes MDP, got {type(mdp).__name__}")
    runs = _checks.positive_int("runs", runs, allow_zero=False)
    episodes = _checks.positive_int("episodes", episodes, allow_zero=False)
    max_steps = _checks.positive_int("max_steps", max_steps, allow_zero=False)
    alpha = _checks.unit_interval("alpha", alpha, open_low=True)
    epsilon = _checks.unit_interval("epsilon", epsilon)
    S, A = mdp.n_states, mdp.n_actions
    start = _checks.positive_int("start", start)
    if start >= S or mdp.terminal[start]:
        raise ValueError(f"start must be a non-terminal state index, got {start}")
    std = np.broadcast_to(_checks.real_array("reward_std", reward_std), (S, A))
    if np.any(std < 0):
        raise ValueError("reward_std must be >= 0")
    cdf = cumulative(mdp.P)  # the dense view: models of at most DENSE_LIMIT entries
    allowed, R, gamma, terminal = (
        mdp.allowed,
        np.asarray(mdp.R),
        mdp.gamma,
        mdp.terminal,
    )
    n_allowed = allowed.sum(axis=1)
    order = np.argsort(~allowed, axis=1, kind="stable")  # allowed actions first
    rng = np.random.default_rng(seed)
    tables = [np.zeros((runs, S, A)) for _ in range(2 if double else 1)]
    first = np.zeros((runs, episodes), dtype=int)
    steps = np.zeros((runs, episodes), dtype=int)
    every = np.arange(runs)
    for k in range(episodes):
        s = np.full(runs, start)
        live = every
        for t in range(max_steps):
            i, si = live, s[live]
            q = tables[0][i, si] if not double else tables[0][i, si] + tables[1][i, si]
            ok = allowed[si]
            greedy = _choose(q, ok, rng)
            explore = rng.random(len(i)) < epsilon
            draw = (rng.random(len(i)) * n_allowed[si]).astype(int)
            a = np.where(explore, order[si, draw], greedy)  # uniform among allowed
            if t == 0:
                first[i, k] = a
            u = rng.random(len(i))
            s1 = draws(cdf[si, a], u)
            r = R[si, a] + std[si, a] * rng.standard_normal(len(i))
            done = terminal[s1]
            ok1 = allowed[s1]
            if double:
                coin = rng.random(len(i)) < 0.5
                qa, qb = tables[0][i, s1], tables[1][i, s1]
                pick = np.where(coin[:, None], qa, qb)  # the table updated chooses
                other = np.where(coin[:, None], qb, qa)  # ... the other evaluates
                best = _choose(pick, ok1, rng)
                boot = other[np.arange(len(i)), best]
                target = r + np.where(done, 0.0, gamma * boot)
                for table, mine in ((tables[0], coin), (tables[1], ~coin)):
                    j = i[mine]
                    table[j, si[mine], a[mine]] += alpha * (
                        target[mine] - table[j, si[mine], a[mine]]
                    )
            else:
                Q = tables[0]
                boot = np.where(ok1, Q[i, s1], -np.inf).max(axis=1)
                target = r + np.where(done, 0.0, gamma * boot)
                Q[i, si, a] += alpha * (target - Q[i, si, a])
            steps[i, k] += 1
            s[i] = s1
            live = i[~done]
            if live.size == 0:
                break
    Q = tables[0] if not double else (tables[0] + tables[1]) / 2
    return ControlRuns(first, steps, Q)


def figure_6_5(
    runs: int = 10_000,
    episodes: int = 300,
    alpha: float = 0.1,
    epsilon: float = 0.1,
    n_b_actions: int = 10,
    seed: int = 0,
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """S&B Figure 6.5: % left actions from A, Q-learning against Double Q-learning.

    On :func:`rlnotes.examples.maximization_bias` with B's rewards N(-0.1, 1),
    gamma 1. Returns, per method, the percentage of runs that went left from A in
    each episode and its standard error over the runs.

    Examples
    --------
    >>> out = figure_6_5(runs=500, episodes=20)
    >>> left, se = out["Q-learning"]
    >>> left.shape, bool(left[5:].mean() > out["Double Q-learning"][0][5:].mean())
    ((20,), True)
    """
    from .examples import maximization_bias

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
