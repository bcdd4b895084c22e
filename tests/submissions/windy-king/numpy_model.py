"""Correct: numpy, every cell at once per action and push."""

import numpy as np

WIND = np.array([0, 0, 0, 1, 1, 1, 2, 2, 1, 0])
MOVES = [(-1, 0), (1, 0), (0, 1), (0, -1), (-1, 1), (1, 1), (1, -1), (-1, -1), (0, 0)]


def windy_model(moves, stochastic):
    rows, cols = np.divmod(np.arange(70), 10)
    P, R = np.zeros((70, moves, 70)), np.full((70, moves), -1.0)
    w = WIND[cols]
    offsets = (-1, 0, 1) if stochastic else (0,)
    for a, (dr, dc) in enumerate(MOVES[:moves]):
        r1, c1 = rows + dr, cols + dc
        inside = (r1 >= 0) & (r1 < 7) & (c1 >= 0) & (c1 < 10)
        r1, c1 = np.where(inside, r1, rows), np.where(inside, c1, cols)
        for k in offsets:
            push = np.where(w > 0, w + k, 0)
            p = np.where(w > 0, 1 / len(offsets), 1.0 if k == offsets[0] else 0.0)
            np.add.at(P[:, a], (np.arange(70), 10 * np.maximum(r1 - push, 0) + c1), p)
    P[37], R[37] = 0.0, 0.0
    P[37, :, 37] = 1.0
    return P, R
