"""Correct: plain Python lists and the random module, ties to the first arm."""

import random


class EpsilonGreedy:
    def __init__(self, k, epsilon, alpha=None, seed=None):
        self.k, self.epsilon, self.alpha = k, epsilon, alpha
        self.random = random.Random(seed)
        self.Q = [0.0] * k
        self.N = [0] * k

    def act(self):
        if self.random.random() < self.epsilon:
            return self.random.randrange(self.k)
        return self.Q.index(max(self.Q))

    def learn(self, a, r):
        self.N[a] += 1
        step = 1 / self.N[a] if self.alpha is None else self.alpha
        self.Q[a] += step * (r - self.Q[a])
