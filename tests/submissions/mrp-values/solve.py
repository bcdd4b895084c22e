"""Correct: the linear solve (I - gamma P) V = R, absorbing zero states set to 0."""

import numpy as np


def mrp_values(P, R, gamma):
    P, R = np.asarray(P, dtype=float), np.asarray(R, dtype=float)
    n = len(R)
    if gamma < 1:
        return np.linalg.solve(np.eye(n) - gamma * P, R)
    zero = (np.isclose(np.diag(P), 1.0)) & (R == 0)
    keep = ~zero
    V = np.zeros(n)
    V[keep] = np.linalg.solve(np.eye(keep.sum()) - P[np.ix_(keep, keep)], R[keep])
    return V
