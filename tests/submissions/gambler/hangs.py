"""Wrong: never returns (delta is set once, before the loop, and never reset)."""


def gambler(p_h, goal=100):
    V = [0.0] * goal + [1.0]
    delta = 1.0
    while delta > 1e-9:
        for s in range(1, goal):
            best = max(
                p_h * V[s + a] + (1 - p_h) * V[s - a]
                for a in range(1, min(s, goal - s) + 1)
            )
            delta = max(delta, abs(best - V[s]))
            V[s] = best
    return V, [1] * (goal + 1)
