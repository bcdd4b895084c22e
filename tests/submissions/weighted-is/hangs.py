"""Wrong: never returns (the backward loop forgets to step back)."""


def off_policy_values(episodes, pi, b, n_states, gamma, weighted):
    V = [0.0] * n_states
    for episode in episodes:
        t, G = len(episode) - 1, 0.0
        while t >= 0:
            G = episode[t][2] + gamma * G
    return V
