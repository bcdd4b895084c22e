"""Correct: pure Python, the tile coder and the agent in one class."""

import math
import random


class TileSarsa:
    def __init__(
        self, low, high, tiles, tilings, n_actions, alpha, discount, epsilon, seed=None
    ):
        self.low, self.high = list(low), list(high)
        self.n_tiles, self.tilings, self.n_actions = tiles, tilings, n_actions
        self.alpha, self.discount, self.epsilon = alpha, discount, epsilon
        self.random = random.Random(seed)
        d = len(self.low)
        self.width = [
            (h - lo) / tiles for lo, h in zip(self.low, self.high, strict=True)
        ]
        self.block = (tiles + 1) ** d
        self.w = [[0.0] * (tilings * self.block) for _ in range(n_actions)]
        self.next = None  # the action drawn for the next predict

    def tiles(self, s):
        active = []
        for i in range(self.tilings):
            index = 0
            for k, x in enumerate(s):
                u = (x - self.low[k]) / self.width[k]
                u = min(max(u, 0.0), float(self.n_tiles))
                offset = (i * (2 * k + 1)) % self.tilings / self.tilings
                index = index * (self.n_tiles + 1) + math.floor(u + offset)
            active.append(i * self.block + index)
        return active

    def q(self, s):
        active = self.tiles(s)
        return [sum(row[i] for i in active) for row in self.w]

    def choose(self, s):
        if self.random.random() < self.epsilon:
            return self.random.randrange(self.n_actions)
        q = self.q(s)
        best = max(q)
        return self.random.choice([a for a, v in enumerate(q) if v == best])

    def predict(self, s):
        if self.next is not None:
            a, self.next = self.next, None
            return a
        return self.choose(s)

    def learn(self, s, a, r, s1, t):
        target = r
        if not t:
            self.next = self.choose(s1)
            target += self.discount * self.q(s1)[self.next]
        active = self.tiles(s)
        row = self.w[a]
        step = self.alpha / self.tilings * (target - sum(row[i] for i in active))
        for i in active:
            row[i] += step
