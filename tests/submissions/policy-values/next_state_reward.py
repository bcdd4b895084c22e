"""Wrong: the reward of the next state, R[s', a], in place of R[s, a]."""

import numpy as np


def policy_values(P, R, gamma, pi):
    V = np.zeros(len(R))
    while True:
        Q = np.einsum("sat,ta->sa", P, R) + gamma * P @ V
        new = (pi * Q).sum(axis=1)
        change = np.abs(new - V).max()
        V = new
        if change < 1e-12:
            return V, Q
