"""Wrong: tau is not reset when the pair is tried again: it counts from the
pair's first try."""

import math
import random


class DynaQPlus:
    def __init__(self, n_states, n_actions, lr, discount, epsilon, planning_steps,
                 kappa, seed=None):  # fmt: skip
        self.n_actions, self.lr, self.discount = n_actions, lr, discount
        self.epsilon, self.n, self.kappa = epsilon, planning_steps, kappa
        self.rng = random.Random(seed)
        self.Q = [[0.0] * n_actions for _ in range(n_states)]
        self.model = {}  # (s, a) -> (r, s1, t), the last outcome
        self.last = {}  # (s, a) -> the real step at which it was last tried
        self.seen = []  # states learn was called from, in order
        self.steps = 0

    def predict(self, s):
        if self.rng.random() < self.epsilon:
            return self.rng.randrange(self.n_actions)
        best = max(self.Q[s])
        return self.rng.choice([a for a, q in enumerate(self.Q[s]) if q == best])

    def update(self, s, a, r, s1, t):
        target = r if t else r + self.discount * max(self.Q[s1])
        self.Q[s][a] += self.lr * (target - self.Q[s][a])

    def learn(self, s, a, r, s1, t):
        self.steps += 1
        self.update(s, a, r, s1, t)
        self.model[(s, a)] = (r, s1, t)
        self.last.setdefault((s, a), self.steps)
        if s not in self.seen:
            self.seen.append(s)
        for _ in range(self.n):
            ps = self.rng.choice(self.seen)
            pa = self.rng.randrange(self.n_actions)
            pr, ps1, pt = self.model.get((ps, pa), (0.0, ps, False))
            tau = self.steps - self.last.get((ps, pa), 0)
            self.update(ps, pa, pr + self.kappa * math.sqrt(tau), ps1, pt)
