"""Wrong: explores with probability 1 - epsilon (the test is the wrong way round)."""

import numpy as np


class EpsilonGreedy:
    def __init__(self, k, epsilon, alpha=None, seed=None):
        self.k, self.epsilon, self.alpha = k, epsilon, alpha
        self.rng = np.random.default_rng(seed)
        self.Q = np.zeros(k)
        self.N = np.zeros(k, dtype=int)

    def act(self):
        if self.rng.random() > self.epsilon:
            return int(self.rng.integers(self.k))
        return int(np.argmax(self.Q))

    def learn(self, a, r):
        self.N[a] += 1
        step = 1 / self.N[a] if self.alpha is None else self.alpha
        self.Q[a] += step * (r - self.Q[a])
