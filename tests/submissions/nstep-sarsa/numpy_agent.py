"""Correct: numpy, the next action drawn in predict and the update made there."""

import numpy as np


class NStepSarsa:
    def __init__(self, n, n_states, n_actions, lr, discount, epsilon, seed=None):
        self.n, self.lr, self.discount, self.epsilon = n, lr, discount, epsilon
        self.rng = np.random.default_rng(seed)
        self.Q = np.zeros((n_states, n_actions))
        self.S, self.A, self.R = [], [], []  # the pairs not updated yet, rewards

    def predict(self, s):
        if self.rng.random() < self.epsilon:
            a = int(self.rng.integers(self.Q.shape[1]))
        else:
            best = np.flatnonzero(self.Q[s] == self.Q[s].max())
            a = int(self.rng.choice(best))
        if len(self.R) == self.n:  # A_(tau+n) is known now: update S_tau, A_tau
            self.update(self.Q[s, a])
        return a

    def update(self, bootstrap):
        k = len(self.R)
        G = np.dot(self.discount ** np.arange(k), self.R) + self.discount**k * bootstrap
        s, a = self.S.pop(0), self.A.pop(0)
        self.R.pop(0)
        self.Q[s, a] += self.lr * (G - self.Q[s, a])

    def learn(self, s, a, r, s1, t):
        self.S.append(s)
        self.A.append(a)
        self.R.append(r)
        while t and self.R:
            self.update(0.0)
