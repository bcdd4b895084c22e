"""Wrong: explores only among the arms that are not greedy: with epsilon 1 the
greedy arm is never drawn (S&B draw from all arms)."""

import numpy as np


class EpsilonGreedy:
    def __init__(self, k, epsilon, alpha=None, seed=None):
        self.k, self.epsilon, self.alpha = k, epsilon, alpha
        self.rng = np.random.default_rng(seed)
        self.Q = np.zeros(k)
        self.N = np.zeros(k)

    def act(self):
        greedy = int(np.argmax(self.Q))
        if self.rng.random() < self.epsilon:
            others = [a for a in range(self.k) if a != greedy]
            return int(self.rng.choice(others))
        return greedy

    def learn(self, a, r):
        self.N[a] += 1
        if self.alpha is None:
            self.Q[a] += (r - self.Q[a]) / self.N[a]
        else:
            self.Q[a] += self.alpha * (r - self.Q[a])
