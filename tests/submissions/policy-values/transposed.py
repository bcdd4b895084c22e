"""Wrong: reads P as P[s', a, s] (the next state first)."""

import numpy as np


def policy_values(P, R, gamma, pi):
    P = P.transpose(2, 1, 0)
    P_pi = np.einsum("sa,sat->st", pi, P)
    V = np.linalg.solve(np.eye(len(R)) - gamma * P_pi, (pi * R).sum(axis=1))
    return V, R + gamma * P @ V
