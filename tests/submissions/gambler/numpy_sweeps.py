"""Correct: synchronous value iteration with numpy, ties to the smallest stake."""

import numpy as np


def gambler(p_h, goal=100):
    V = np.zeros(goal + 1)
    V[goal] = 1.0  # reaching the goal is worth 1 (the +1 reward)
    s = np.arange(1, goal)
    stakes = np.arange(1, goal // 2 + 1)
    allowed = stakes[None, :] <= np.minimum(s, goal - s)[:, None]
    win = np.minimum(s[:, None] + stakes[None, :], goal)
    lose = np.maximum(s[:, None] - stakes[None, :], 0)
    while True:
        Q = np.where(allowed, p_h * V[win] + (1 - p_h) * V[lose], -np.inf)
        new = Q.max(axis=1)
        change = np.abs(new - V[1:goal]).max()
        V[1:goal] = new
        if change < 1e-12:
            break
    best = Q >= Q.max(axis=1, keepdims=True) - 1e-9
    policy = np.zeros(goal + 1, dtype=int)
    policy[1:goal] = stakes[best.argmax(axis=1)]
    V[goal] = 0.0
    return V, policy
