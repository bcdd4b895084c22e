"""Wrong: the reward is left out of the backup after the first sweep."""

import numpy as np


def mrp_values(P, R, gamma):
    V = np.array(R, dtype=float)
    for _ in range(1000):
        V = gamma * P @ V
    return V
