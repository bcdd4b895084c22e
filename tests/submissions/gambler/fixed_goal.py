"""Wrong: the goal is always 100 (the parameter is ignored)."""

import numpy as np


def gambler(p_h, goal=100):
    goal = 100
    V = np.zeros(goal + 1)
    V[goal] = 1.0
    for _ in range(100):
        for s in range(1, goal):
            stakes = np.arange(1, min(s, goal - s) + 1)
            V[s] = (p_h * V[s + stakes] + (1 - p_h) * V[s - stakes]).max()
    return V, np.ones(goal + 1, dtype=int)
