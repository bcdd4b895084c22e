"""Wrong: every-visit averages each episode's mean return per state, then the
episodes (a mean of means, not the mean of all returns)."""


def mc_values(episodes, n_states, gamma, first_visit):
    per_episode = [[] for _ in range(n_states)]
    for episode in episodes:
        states = [s for s, _, _ in episode]
        total, count = [0.0] * n_states, [0] * n_states
        G = 0.0
        for t in range(len(episode) - 1, -1, -1):
            s, r, _ = episode[t]
            G = r + gamma * G
            if not first_visit or s not in states[:t]:
                total[s] += G
                count[s] += 1
        for s in range(n_states):
            if count[s]:
                per_episode[s].append(total[s] / count[s])
    return [sum(m) / len(m) if m else 0.0 for m in per_episode]
