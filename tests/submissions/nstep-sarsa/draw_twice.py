"""Wrong: predict draws a new action, not the one the update bootstrapped from."""

import random


class NStepSarsa:
    def __init__(self, n, n_states, n_actions, lr, discount, epsilon, seed=None):
        self.n, self.n_actions = n, n_actions
        self.lr, self.discount, self.epsilon = lr, discount, epsilon
        self.random = random.Random(seed)
        self.Q = [[0.0] * n_actions for _ in range(n_states)]
        self.steps = []  # (s, a, r) of the pairs not updated yet
        self.next = None  # (s1, a1): the action drawn for the next predict

    def choose(self, s):
        if self.random.random() < self.epsilon:
            return self.random.randrange(self.n_actions)
        best = max(self.Q[s])
        return self.random.choice([a for a, q in enumerate(self.Q[s]) if q == best])

    def predict(self, s):
        return self.choose(s)

    def update(self, tail):
        # Q(S_tau, A_tau) towards the discounted rewards of the buffer, plus tail
        s, a, _ = self.steps[0]
        G = sum(self.discount**i * r for i, (_, _, r) in enumerate(self.steps))
        G += self.discount ** len(self.steps) * tail
        self.Q[s][a] += self.lr * (G - self.Q[s][a])
        self.steps.pop(0)

    def learn(self, s, a, r, s1, t):
        self.steps.append((s, a, r))
        if t:  # the episode ended: flush, no bootstrap
            while self.steps:
                self.update(0.0)
            self.next = None
            return
        a1 = self.choose(s1)
        self.next = (s1, a1)
        if len(self.steps) == self.n:
            self.update(self.Q[s1][a1])

    def end_episode(self):
        self.steps, self.next = [], None
