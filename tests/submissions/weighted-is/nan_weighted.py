"""Wrong: numpy's 0 / 0 left in: nan for a state whose episodes all have rho = 0
(the contract says 0)."""

import numpy as np


def off_policy_values(episodes, pi, b, n_states, gamma, weighted):
    total, weight, count = np.zeros(n_states), np.zeros(n_states), np.zeros(n_states)
    for episode in episodes:
        states = [step[0] for step in episode]
        G, W = 0.0, 1.0
        for t in range(len(episode) - 1, -1, -1):
            s, a, r, _ = episode[t]
            G = r + gamma * G
            W *= pi[s][a] / b[s][a]
            if s not in states[:t]:
                total[s] += W * G
                weight[s] += W
                count[s] += 1
    with np.errstate(invalid="ignore", divide="ignore"):
        V = total / (weight if weighted else count)
    V[count == 0] = 0.0
    return V
