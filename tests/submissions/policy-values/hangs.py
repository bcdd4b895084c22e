"""Wrong: never returns (sweeps whose stopping rule is never met)."""

import numpy as np


def policy_values(P, R, gamma, pi):
    V, change = np.zeros(len(R)), 1.0
    while change > 0:
        V = V + 1.0
    return V, R
