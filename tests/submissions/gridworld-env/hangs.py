"""Wrong: step never returns (waits for a cell that never comes)."""

import gymnasium
from gymnasium import spaces


class GridWorld4x3(gymnasium.Env):
    def __init__(self, slip=0.2, max_steps=100):
        self.action_space = spaces.Discrete(4)
        self.observation_space = spaces.Tuple((spaces.Discrete(3), spaces.Discrete(4)))
        self.cell = (2, 0)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return self.cell, {}

    def step(self, action):
        while self.cell != (5, 5):
            pass
        return self.cell, 0.0, False, False, {}
