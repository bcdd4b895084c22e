"""Wrong: V(goal) stays 0, so nothing is ever worth anything (the +1 is lost)."""

import numpy as np


def gambler(p_h, goal=100):
    V = np.zeros(goal + 1)
    policy = np.ones(goal + 1, dtype=int)
    for _ in range(100):
        for s in range(1, goal):
            stakes = np.arange(1, min(s, goal - s) + 1)
            q = p_h * V[s + stakes] + (1 - p_h) * V[s - stakes]
            V[s] = q.max()
            policy[s] = stakes[np.argmax(q)]
    return V, policy
