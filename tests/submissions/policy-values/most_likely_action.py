"""Wrong: follows pi's most likely action in each state, not its mixture."""

import numpy as np


def policy_values(P, R, gamma, pi):
    S = len(R)
    a = pi.argmax(axis=1)  # the greedy action of pi
    P_a, R_a = P[np.arange(S), a], R[np.arange(S), a]
    keep = ~(np.isclose(np.diag(P_a), 1.0) & (R_a == 0)) if gamma == 1 else a >= 0
    V = np.zeros(S)
    V[keep] = np.linalg.solve(
        np.eye(keep.sum()) - gamma * P_a[np.ix_(keep, keep)], R_a[keep]
    )
    return V, R + gamma * P @ V
