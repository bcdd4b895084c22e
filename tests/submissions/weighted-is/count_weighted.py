"""Wrong: the weighted estimate divided by the number of episodes, not by the sum
of their ratios (so it is the ordinary one)."""


def off_policy_values(episodes, pi, b, n_states, gamma, weighted):
    total, count = [0.0] * n_states, [0] * n_states
    for episode in episodes:
        states = [step[0] for step in episode]
        G, W = 0.0, 1.0
        for t in range(len(episode) - 1, -1, -1):
            s, a, r, _ = episode[t]
            G = r + gamma * G
            W *= pi[s][a] / b[s][a]
            if s not in states[:t]:
                total[s] += W * G
                count[s] += 1
    return [total[s] / count[s] if count[s] else 0.0 for s in range(n_states)]
