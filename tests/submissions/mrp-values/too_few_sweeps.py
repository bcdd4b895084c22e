"""Wrong: stops after 20 sweeps, far from converged when gamma is near 1."""

import numpy as np


def mrp_values(P, R, gamma):
    V = np.zeros(len(R))
    for _ in range(20):
        V = R + gamma * P @ V
    return V
