"""Wrong: every visit gets the return of the whole episode (G from its start)."""


def mc_values(episodes, n_states, gamma, first_visit):
    total = [0.0] * n_states
    count = [0] * n_states
    for episode in episodes:
        states = [s for s, _, _ in episode]
        G = 0.0
        for t in range(len(episode) - 1, -1, -1):
            G = episode[t][1] + gamma * G
        for t in range(len(episode) - 1, -1, -1):
            s, r, _ = episode[t]
            if not first_visit or s not in states[:t]:
                total[s] += G
                count[s] += 1
    return [total[s] / count[s] if count[s] else 0.0 for s in range(n_states)]
