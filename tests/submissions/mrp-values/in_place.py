"""Correct: in-place (Gauss-Seidel) sweeps with numpy rows, stopped at 1e-12."""

import numpy as np


def mrp_values(P, R, gamma):
    V = np.zeros(len(R))
    change = 1.0
    while change > 1e-12:
        change = 0.0
        for s in range(len(R)):
            new = R[s] + gamma * P[s] @ V
            change = max(change, abs(new - V[s]))
            V[s] = new
    return V
