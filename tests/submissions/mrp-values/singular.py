"""Wrong for gamma = 1: solves (I - gamma P) V = R with the singular matrix."""

import numpy as np


def mrp_values(P, R, gamma):
    return np.linalg.solve(np.eye(len(R)) - gamma * P, R)
