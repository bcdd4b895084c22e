"""Correct: numpy, the returns of an episode from a discounted cumulative sum."""

import numpy as np


def mc_values(episodes, n_states, gamma, first_visit):
    total, count = np.zeros(n_states), np.zeros(n_states)
    for episode in episodes:
        s = np.array([step[0] for step in episode], dtype=int)
        r = np.array([step[1] for step in episode], dtype=float)
        G = np.zeros(len(r))
        g = 0.0
        for t in range(len(r) - 1, -1, -1):
            g = r[t] + gamma * g
            G[t] = g
        if first_visit:
            _, first = np.unique(s, return_index=True)
            s, G = s[first], G[first]
        np.add.at(total, s, G)
        np.add.at(count, s, 1)
    return np.divide(total, count, out=np.zeros(n_states), where=count > 0)
