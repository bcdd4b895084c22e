"""Correct: one backward pass per episode, in plain Python; the ratio grows by
pi/b of each step, A_t's own factor included before S_t's return is counted."""


def off_policy_values(episodes, pi, b, n_states, gamma, weighted):
    total = [0.0] * n_states  # sum of rho G over the first visits
    weight = [0.0] * n_states  # sum of rho
    count = [0] * n_states  # number of first visits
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
    below = weight if weighted else count
    return [total[s] / below[s] if below[s] > 0 else 0.0 for s in range(n_states)]
