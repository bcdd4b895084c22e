"""Correct: ties to the largest optimal stake (another optimal policy), and
V(goal) = 1 (S&B's convention); entries 0 and goal are not checked."""

import numpy as np


def gambler(p_h, goal=100):
    V = np.zeros(goal + 1)
    V[goal] = 1.0
    while True:
        delta = 0.0
        for s in range(1, goal):
            stakes = np.arange(1, min(s, goal - s) + 1)
            best = (p_h * V[s + stakes] + (1 - p_h) * V[s - stakes]).max()
            delta = max(delta, abs(best - V[s]))
            V[s] = best
        if delta < 1e-11:
            break
    policy = np.zeros(goal + 1, dtype=int)
    for s in range(1, goal):
        stakes = np.arange(1, min(s, goal - s) + 1)
        q = p_h * V[s + stakes] + (1 - p_h) * V[s - stakes]
        policy[s] = stakes[np.flatnonzero(q >= q.max() - 1e-9)[-1]]
    return V, policy
