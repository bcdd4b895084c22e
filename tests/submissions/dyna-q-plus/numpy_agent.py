"""Correct: Dyna-Q+ on numpy arrays, the model and the last-tried steps as tables."""

import numpy as np


class DynaQPlus:
    def __init__(self, n_states, n_actions, lr, discount, epsilon, planning_steps,
                 kappa, seed=None):  # fmt: skip
        self.A, self.lr, self.gamma = n_actions, lr, discount
        self.epsilon, self.n, self.kappa = epsilon, planning_steps, kappa
        self.rng = np.random.default_rng(seed)
        self.Q = np.zeros((n_states, n_actions))
        # untried pairs: a step back to s with reward 0, tried at step 0
        self.R = np.zeros((n_states, n_actions))
        self.S1 = np.repeat(np.arange(n_states)[:, None], n_actions, axis=1)
        self.T = np.zeros((n_states, n_actions), dtype=bool)
        self.tried = np.zeros((n_states, n_actions), dtype=int)
        self.seen = np.zeros(n_states, dtype=bool)
        self.k = 0

    def predict(self, s):
        if self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.A))
        q = self.Q[s]
        return int(self.rng.choice(np.flatnonzero(q == q.max())))

    def _update(self, s, a, r, s1, t):
        target = r + (0.0 if t else self.gamma * self.Q[s1].max())
        self.Q[s, a] += self.lr * (target - self.Q[s, a])

    def learn(self, s, a, r, s1, t):
        self.k += 1
        self._update(s, a, r, s1, t)
        self.R[s, a], self.S1[s, a], self.T[s, a] = r, s1, t
        self.tried[s, a] = self.k
        self.seen[s] = True
        states = np.flatnonzero(self.seen)
        for _ in range(self.n):
            ps = int(states[self.rng.integers(len(states))])
            pa = int(self.rng.integers(self.A))
            bonus = self.kappa * np.sqrt(self.k - self.tried[ps, pa])
            self._update(ps, pa, self.R[ps, pa] + bonus, self.S1[ps, pa],
                         self.T[ps, pa])  # fmt: skip
