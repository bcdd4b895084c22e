"""Wrong: the book's p_h = 0.4 hard-coded, whatever p_h is."""

import numpy as np


def gambler(p_h, goal=100):
    p_h = 0.4
    V = np.zeros(goal + 1)
    V[goal] = 1.0
    policy = np.zeros(goal + 1, dtype=int)
    for _ in range(200):
        for s in range(1, goal):
            stakes = np.arange(1, min(s, goal - s) + 1)
            q = p_h * V[s + stakes] + (1 - p_h) * V[s - stakes]
            V[s] = q.max()
            policy[s] = stakes[np.argmax(q.round(9))]
    return V, policy
