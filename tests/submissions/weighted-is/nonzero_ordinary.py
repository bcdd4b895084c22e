"""Wrong: ordinary IS that counts only the episodes with rho > 0."""


def off_policy_values(episodes, pi, b, n_states, gamma, weighted):
    total, weight, count = [0.0] * n_states, [0.0] * n_states, [0] * n_states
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
                count[s] += W > 0
    below = weight if weighted else count
    return [total[s] / below[s] if below[s] > 0 else 0.0 for s in range(n_states)]
