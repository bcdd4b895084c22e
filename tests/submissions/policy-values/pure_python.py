"""Correct, in plain Python: Gaussian elimination on the Bellman equations."""


def solve(A, b):
    """x with A x = b, by Gaussian elimination with partial pivoting."""
    n = len(b)
    M = [list(row) + [b_i] for row, b_i in zip(A, b, strict=True)]
    for col in range(n):
        pivot = max(range(col, n), key=lambda r: abs(M[r][col]))
        M[col], M[pivot] = M[pivot], M[col]
        for r in range(col + 1, n):
            factor = M[r][col] / M[col][col]
            for c in range(col, n + 1):
                M[r][c] -= factor * M[col][c]
    x = [0.0] * n
    for r in reversed(range(n)):
        x[r] = (M[r][n] - sum(M[r][c] * x[c] for c in range(r + 1, n))) / M[r][r]
    return x


def policy_values(P, R, gamma, pi):
    S, A = len(R), len(R[0])
    P_pi = [
        [sum(pi[s][a] * P[s][a][t] for a in range(A)) for t in range(S)]
        for s in range(S)
    ]
    R_pi = [sum(pi[s][a] * R[s][a] for a in range(A)) for s in range(S)]
    # with gamma = 1 the terminal states (absorbing, reward 0) have value 0
    live = [
        s for s in range(S) if gamma < 1 or abs(P_pi[s][s] - 1) > 1e-12 or R_pi[s] != 0
    ]
    matrix = [[(s == t) - gamma * P_pi[s][t] for t in live] for s in live]
    V = [0.0] * S
    for s, v in zip(live, solve(matrix, [R_pi[s] for s in live]), strict=True):
        V[s] = v
    Q = [
        [R[s][a] + gamma * sum(P[s][a][t] * V[t] for t in range(S)) for a in range(A)]
        for s in range(S)
    ]
    return V, Q
