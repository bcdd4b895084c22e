"""Wrong: never returns (walks the episode with a while loop that never advances)."""


def mc_values(episodes, n_states, gamma, first_visit):
    V = [0.0] * n_states
    for episode in episodes:
        t = len(episode) - 1
        while t >= 0:
            V[episode[t][0]] += episode[t][1]
    return V
