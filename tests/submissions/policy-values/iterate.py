"""Correct: iterative policy evaluation, sweeps until the change is below 1e-10."""

import numpy as np


def policy_values(P, R, gamma, pi):
    V = np.zeros(len(R))
    while True:
        Q = R + gamma * P @ V
        new = (pi * Q).sum(axis=1)
        change = np.abs(new - V).max()
        V = new
        if change < 1e-10:
            return V, R + gamma * P @ V
