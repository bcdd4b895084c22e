"""Wrong: gamma = 1 makes I - P_pi singular, so it takes the pseudo-inverse."""

import numpy as np


def policy_values(P, R, gamma, pi):
    P_pi = np.einsum("sa,sat->st", pi, P)
    R_pi = (pi * R).sum(axis=1)
    V = np.linalg.pinv(np.eye(len(R_pi)) - gamma * P_pi) @ R_pi
    return V, R + gamma * P @ V
