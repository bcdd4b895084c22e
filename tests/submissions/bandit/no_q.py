"""Wrong: the estimates are called values, and there is no attribute Q."""

import numpy as np


class EpsilonGreedy:
    def __init__(self, k, epsilon, alpha=None, seed=None):
        self.k, self.epsilon, self.alpha = k, epsilon, alpha
        self.rng = np.random.default_rng(seed)
        self.values = np.zeros(k)
        self.N = np.zeros(k, dtype=int)

    def act(self):
        if self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.k))
        return int(np.argmax(self.values))

    def learn(self, a, r):
        self.N[a] += 1
        step = 1 / self.N[a] if self.alpha is None else self.alpha
        self.values[a] += step * (r - self.values[a])
