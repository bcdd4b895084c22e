"""Correct: numpy, the ratios rho_(t:T-1) of all steps at once by a reversed
cumulative product, the returns by a backward loop."""

import numpy as np


def off_policy_values(episodes, pi, b, n_states, gamma, weighted):
    pi, b = np.asarray(pi, dtype=float), np.asarray(b, dtype=float)
    total, weight, count = np.zeros(n_states), np.zeros(n_states), np.zeros(n_states)
    for episode in episodes:
        s = np.array([step[0] for step in episode])
        a = np.array([step[1] for step in episode])
        r = np.array([step[2] for step in episode], dtype=float)
        rho = np.cumprod((pi[s, a] / b[s, a])[::-1])[::-1]  # rho_(t:T-1)
        G = np.zeros(len(r))
        g = 0.0
        for t in range(len(r) - 1, -1, -1):
            g = r[t] + gamma * g
            G[t] = g
        _, first = np.unique(s, return_index=True)
        np.add.at(total, s[first], rho[first] * G[first])
        np.add.at(weight, s[first], rho[first])
        np.add.at(count, s[first], 1)
    below = weight if weighted else count
    return np.divide(total, below, out=np.zeros(n_states), where=below > 0)
