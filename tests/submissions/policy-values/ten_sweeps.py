"""Wrong: exactly 10 sweeps of policy evaluation from V = 0, not converged."""

import numpy as np


def policy_values(P, R, gamma, pi):
    V = np.zeros(len(R))
    for _ in range(10):
        Q = R + gamma * P @ V
        V = (pi * Q).sum(axis=1)
    return V, Q
