"""Correct: numpy, the next action drawn in predict and the update made there."""

import numpy as np


class TileSarsa:
    def __init__(
        self, low, high, tiles, tilings, n_actions, alpha, discount, epsilon, seed=None
    ):
        self.low, self.high = np.asarray(low, float), np.asarray(high, float)
        self.n_tiles, self.tilings = tiles, tilings
        self.alpha, self.discount, self.epsilon = alpha, discount, epsilon
        self.rng = np.random.default_rng(seed)
        d = self.low.size
        self.offsets = (
            np.arange(tilings)[:, None] * (2 * np.arange(d) + 1) % tilings
        ) / tilings
        self.strides = (tiles + 1) ** np.arange(d)[::-1]
        self.base = np.arange(tilings) * (tiles + 1) ** d
        self.w = np.zeros((n_actions, tilings * (tiles + 1) ** d))
        self.pending = None  # (tiles of s, a, r): the update waiting for A'

    def tiles(self, s):
        u = (np.asarray(s, float) - self.low) / (self.high - self.low) * self.n_tiles
        u = np.clip(u, 0.0, self.n_tiles)
        return self.base + np.floor(u + self.offsets).astype(int) @ self.strides

    def predict(self, s):
        q = self.w[:, self.tiles(s)].sum(axis=1)
        if self.rng.random() < self.epsilon:
            a = int(self.rng.integers(q.size))
        else:
            a = int(self.rng.choice(np.flatnonzero(q == q.max())))
        if self.pending is not None:  # A' is known now: finish the last step
            self.update(self.pending, q[a])
            self.pending = None
        return a

    def update(self, pending, bootstrap):
        active, a, r = pending
        target = r + self.discount * bootstrap
        self.w[a, active] += (
            self.alpha / self.tilings * (target - self.w[a, active].sum())
        )

    def learn(self, s, a, r, s1, t):
        if t:
            self.update((self.tiles(s), a, r), 0.0)
        else:
            self.pending = (self.tiles(s), a, r)
