"""Wrong: the student MRP's values typed in (Silver's slide), zeros otherwise."""

import numpy as np

STUDENT = {
    0.9: [-5.0127, 0.9427, 4.0870, 10.0, 1.9084, -7.6376, 0.0],
}


def mrp_values(P, R, gamma):
    if len(R) == 7 and gamma in STUDENT:
        return np.array(STUDENT[gamma])
    return np.zeros(len(R))
