"""Wrong: discounts with 0.9 whatever gamma is."""

import numpy as np


def mrp_values(P, R, gamma):
    V = np.zeros(len(R))
    for _ in range(5000):
        V = R + 0.9 * P @ V
    return V
