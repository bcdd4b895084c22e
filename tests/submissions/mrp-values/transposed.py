"""Wrong: P's rows and columns swapped (the sum runs over the wrong index)."""

import numpy as np


def mrp_values(P, R, gamma):
    V = np.zeros(len(R))
    for _ in range(5000):
        V = R + gamma * P.T @ V
    return V
