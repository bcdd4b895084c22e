"""Correct: S&B's pseudocode in plain Python (in-place sweeps, theta 1e-9);
the policy rounds Q to 5 decimals before the argmax, as many solutions do."""


def gambler(p_h, goal=100):
    V = [0.0] * (goal + 1)
    V[goal] = 1.0
    while True:
        delta = 0.0
        for s in range(1, goal):
            best = max(
                p_h * V[s + a] + (1 - p_h) * V[s - a]
                for a in range(1, min(s, goal - s) + 1)
            )
            delta = max(delta, abs(best - V[s]))
            V[s] = best
        if delta < 1e-9:
            break
    policy = [0] * (goal + 1)
    for s in range(1, goal):
        q = [
            round(p_h * V[s + a] + (1 - p_h) * V[s - a], 5)
            for a in range(1, min(s, goal - s) + 1)
        ]
        policy[s] = 1 + q.index(max(q))
    return V[:goal] + [0.0], policy
