"""Wrong: the wind of the column the agent enters, not the one it leaves."""

ROWS, COLS = 7, 10
WIND = [0, 0, 0, 1, 1, 1, 2, 2, 1, 0]
GOAL = (3, 7)
MOVES = [(-1, 0), (1, 0), (0, 1), (0, -1), (-1, 1), (1, 1), (1, -1), (-1, -1), (0, 0)]


def step(r, c, dr, dc, push):
    """The cell after the move (dr, dc) and an upward push of ``push`` cells."""
    if 0 <= r + dr < ROWS and 0 <= c + dc < COLS:
        r, c = r + dr, c + dc
    return max(r - push, 0), c


def windy_model(moves, stochastic):
    S = ROWS * COLS
    P = [[[0.0] * S for _ in range(moves)] for _ in range(S)]
    R = [[0.0] * moves for _ in range(S)]
    for r in range(ROWS):
        for c in range(COLS):
            s = COLS * r + c
            for a in range(moves):
                if (r, c) == GOAL:
                    P[s][a][s] = 1.0
                    continue
                _, c0 = step(r, c, *MOVES[a], 0)
                w = WIND[c0]  # the column the agent enters
                pushes = [w - 1, w, w + 1] if stochastic and w > 0 else [w]
                for push in pushes:
                    r1, c1 = step(r, c, *MOVES[a], push)
                    P[s][a][COLS * r1 + c1] += 1.0 / len(pushes)
                R[s][a] = -1.0
    return P, R
