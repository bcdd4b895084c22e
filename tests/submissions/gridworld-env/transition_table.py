"""Correct, in gymnasium's toy-text style: a table P[s][a] = [(p, s1, r, done)]
built once, step a lookup and one draw from the seeded generator; info holds a
string too."""

import gymnasium
from gymnasium import spaces

MAP = ("...+", ".#.-", "S...")
DELTAS = {0: (-1, 0), 1: (1, 0), 2: (0, 1), 3: (0, -1)}
RIGHT_ANGLES = {0: (3, 2), 1: (2, 3), 2: (0, 1), 3: (1, 0)}


class GridWorld4x3(gymnasium.Env):
    def __init__(self, slip=0.2, max_steps=100):
        self.max_steps = max_steps
        self.action_space = spaces.Discrete(4)
        self.observation_space = spaces.Tuple((spaces.Discrete(3), spaces.Discrete(4)))
        self.P = {}
        for r, row in enumerate(MAP):
            for c, mark in enumerate(row):
                if mark in "#+-":
                    continue
                for a in range(4):
                    outcomes = [(1 - slip, a)] + [
                        (slip / 2, b) for b in RIGHT_ANGLES[a]
                    ]
                    self.P[(r, c), a] = [
                        self._outcome((r, c), b, p) for p, b in outcomes if p > 0
                    ]
        self.state, self.steps, self.over = None, 0, True

    @staticmethod
    def _outcome(cell, b, p):
        r, c = cell[0] + DELTAS[b][0], cell[1] + DELTAS[b][1]
        if not (0 <= r < 3 and 0 <= c < 4) or MAP[r][c] == "#":
            r, c = cell
        mark = MAP[r][c]
        bonus = {"+": 1.0, "-": -1.0}.get(mark, 0.0)
        return p, (r, c), -0.04 + bonus, mark in "+-"

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = options or {}
        self.state = tuple(int(x) for x in options.get("start", (2, 0)))
        self.steps, self.over = 0, False
        return self.state, {"prob": 1.0}

    def step(self, action):
        if self.over:
            raise RuntimeError("the episode is over; reset() first")
        table = self.P[self.state, int(action)]
        i = self.np_random.choice(len(table), p=[p for p, *_ in table])
        p, self.state, reward, terminated = table[i]
        self.steps += 1
        truncated = self.steps >= self.max_steps and not terminated
        self.over = terminated or truncated
        info = {"prob": p, "action": ("up", "down", "right", "left")[int(action)]}
        return self.state, reward, terminated, truncated, info
