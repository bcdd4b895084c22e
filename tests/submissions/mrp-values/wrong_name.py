"""Wrong: the function has another name."""

import numpy as np


def mrp_value(P, R, gamma):
    return np.linalg.solve(np.eye(len(R)) - gamma * P, R)
