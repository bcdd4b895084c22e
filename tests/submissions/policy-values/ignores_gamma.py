"""Wrong: always discounts with 0.9, whatever gamma it is given."""

import numpy as np


def policy_values(P, R, gamma, pi):
    gamma = 0.9
    P_pi = np.einsum("sa,sat->st", pi, P)
    V = np.linalg.solve(np.eye(len(R)) - gamma * P_pi, (pi * R).sum(axis=1))
    return V, R + gamma * P @ V
