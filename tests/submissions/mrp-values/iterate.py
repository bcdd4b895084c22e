"""Correct but slow: Bellman sweeps in plain Python until the change is tiny."""


def mrp_values(P, R, gamma):
    n = len(R)
    V = [0.0] * n
    while True:
        new = [R[s] + gamma * sum(P[s][t] * V[t] for t in range(n)) for s in range(n)]
        change = max(abs(a - b) for a, b in zip(new, V, strict=True))
        V = new
        if change < 1e-10:
            return V
