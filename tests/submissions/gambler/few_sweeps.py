"""Wrong: 5 sweeps of value iteration, far from converged at p_h = 0.55."""

import numpy as np


def gambler(p_h, goal=100):
    V = np.zeros(goal + 1)
    V[goal] = 1.0
    policy = np.ones(goal + 1, dtype=int)
    for _ in range(5):
        for s in range(1, goal):
            stakes = np.arange(1, min(s, goal - s) + 1)
            q = p_h * V[s + stakes] + (1 - p_h) * V[s - stakes]
            V[s] = q.max()
            policy[s] = stakes[np.argmax(q)]
    return V, policy
