"""Wrong: bold play and its value, optimal only for p_h < 1/2 (not 0.55)."""

import numpy as np


def gambler(p_h, goal=100):
    policy = np.array([max(1, min(s, goal - s)) for s in range(goal + 1)])
    V = np.zeros(goal + 1)
    V[goal] = 1.0
    for _ in range(1000):  # evaluate bold play
        for s in range(1, goal):
            a = policy[s]
            V[s] = p_h * V[s + a] + (1 - p_h) * V[s - a]
    return V, policy
