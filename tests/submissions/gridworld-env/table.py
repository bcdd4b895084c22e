"""Correct: a gymnasium.Env with the moves as a lookup, seeded by reset."""

import gymnasium
from gymnasium import spaces

ROWS, COLS, WALL, START = 3, 4, (1, 1), (2, 0)
EXITS = {(0, 3): 1.0, (1, 3): -1.0}
MOVES = ((-1, 0), (1, 0), (0, 1), (0, -1))  # up, down, right, left
SIDES = ((2, 3), (2, 3), (0, 1), (0, 1))  # the two moves at right angles


class GridWorld4x3(gymnasium.Env):
    """Russell & Norvig's 4x3 world: slippery moves, -0.04 a step, exits +-1."""

    def __init__(self, slip=0.2, max_steps=100):
        self.slip, self.max_steps = slip, max_steps
        self.action_space = spaces.Discrete(4)
        self.observation_space = spaces.Tuple(
            (spaces.Discrete(ROWS), spaces.Discrete(COLS))
        )
        self.cell, self.t, self.done = None, 0, True

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        start = (options or {}).get("start", START)
        self.cell, self.t, self.done = (int(start[0]), int(start[1])), 0, False
        return self.cell, {}

    def _move(self, cell, a):
        r, c = cell[0] + MOVES[a][0], cell[1] + MOVES[a][1]
        if not (0 <= r < ROWS and 0 <= c < COLS) or (r, c) == WALL:
            return cell
        return (r, c)

    def step(self, action):
        if self.done:
            raise RuntimeError("the episode has ended: call reset()")
        u = self.np_random.random()
        a = action
        if u < self.slip:
            a = SIDES[action][0] if u < self.slip / 2 else SIDES[action][1]
        self.cell = self._move(self.cell, a)
        self.t += 1
        reward = -0.04 + EXITS.get(self.cell, 0.0)
        terminated = self.cell in EXITS
        truncated = not terminated and self.t >= self.max_steps
        self.done = terminated or truncated
        return self.cell, reward, terminated, truncated, {}
