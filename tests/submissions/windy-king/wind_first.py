"""Wrong: the wind blows first, then the move (from the blown-to cell)."""

WIND = [0, 0, 0, 1, 1, 1, 2, 2, 1, 0]
MOVES = [(-1, 0), (1, 0), (0, 1), (0, -1), (-1, 1), (1, 1), (1, -1), (-1, -1), (0, 0)]


def windy_model(moves, stochastic):
    P = [[[0.0] * 70 for _ in range(moves)] for _ in range(70)]
    R = [[-1.0] * moves for _ in range(70)]
    for r in range(7):
        for c in range(10):
            s = 10 * r + c
            for a in range(moves):
                if (r, c) == (3, 7):
                    P[s][a][s], R[s][a] = 1.0, 0.0
                    continue
                w = WIND[c]
                pushes = [w - 1, w, w + 1] if stochastic and w > 0 else [w]
                for push in pushes:
                    r0 = max(r - push, 0)
                    dr, dc = MOVES[a]
                    r1, c1 = (
                        (r0 + dr, c + dc)
                        if 0 <= r0 + dr < 7 and 0 <= c + dc < 10
                        else (r0, c)
                    )
                    P[s][a][10 * r1 + c1] += 1 / len(pushes)
    return P, R
