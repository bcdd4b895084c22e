"""Correct: the MRP of pi, (I - gamma P_pi) V = R_pi, terminal states set to 0."""

import numpy as np


def policy_values(P, R, gamma, pi):
    P_pi = np.einsum("sa,sat->st", pi, P)
    R_pi = (pi * R).sum(axis=1)
    keep = np.ones(len(R_pi), dtype=bool)
    if gamma == 1:  # terminal: absorbing with reward 0; its value is 0
        keep = ~(np.isclose(np.diag(P_pi), 1.0) & (R_pi == 0))
    V = np.zeros(len(R_pi))
    A = np.eye(keep.sum()) - gamma * P_pi[np.ix_(keep, keep)]
    V[keep] = np.linalg.solve(A, R_pi[keep])
    Q = R + gamma * P @ V
    return V, Q
