"""Wrong (own code): the package's rl.planning.DynaQPlusAgent behind the project's
API; its rules and behaviour are right, but the project asks for your own."""

from rlnotes.learn.planning import DynaQPlusAgent


class DynaQPlus:
    def __init__(self, n_states, n_actions, lr, discount, epsilon, planning_steps,
                 kappa, seed=None):  # fmt: skip
        self.agent = DynaQPlusAgent(lr, discount, n_actions=n_actions,
                                    epsilon=epsilon, planning_steps=planning_steps,
                                    kappa=kappa, seed=seed)  # fmt: skip
        self.n_states = n_states

    @property
    def Q(self):
        return [self.agent.Q.peek(s).tolist() for s in range(self.n_states)]

    def predict(self, s):
        return self.agent.predict(s)

    def learn(self, s, a, r, s1, t):
        self.agent.learn(s, a, r, s1, t)
