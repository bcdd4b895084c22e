"""Wrong: stake 0 among the actions, and ties go to the smallest stake: 0 ties
with the best (it keeps V(s)), so the policy never bets."""

import numpy as np


def gambler(p_h, goal=100):
    s = np.arange(goal + 1)[:, None]
    stakes = np.arange(goal // 2 + 1)[None, :]
    legal = (stakes <= np.minimum(s, goal - s)) & (s > 0) & (s < goal)
    win = np.clip(s + stakes, 0, goal)
    lose = np.clip(s - stakes, 0, goal)
    V = np.zeros(goal + 1)
    V[goal] = 1.0
    for _ in range(100_000):
        q = np.where(legal, p_h * V[win] + (1 - p_h) * V[lose], -np.inf)
        new = np.where(legal.any(axis=1), q.max(axis=1), V)
        if np.abs(new - V).max() < 1e-12:
            V = new
            break
        V = new
    q = np.where(legal, p_h * V[win] + (1 - p_h) * V[lose], -np.inf)
    policy = np.zeros(goal + 1, dtype=int)
    for state in range(1, goal):
        policy[state] = np.flatnonzero(q[state] >= q[state].max() - 1e-9)[0]
    return V, policy
