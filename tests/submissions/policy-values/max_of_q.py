"""Wrong: V(s) = max_a Q(s, a) over pi's actions, not the average under pi."""

import numpy as np


def policy_values(P, R, gamma, pi):
    V = np.zeros(len(R))
    for _ in range(100_000):
        Q = R + gamma * P @ V
        new = np.where(pi > 0, Q, -np.inf).max(axis=1)
        change = np.abs(new - V).max()
        V = new
        if change < 1e-12:
            break
    return V, R + gamma * P @ V
