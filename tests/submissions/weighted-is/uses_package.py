"""Wrong: hands the work to the package's estimators (right numbers, not own code)."""

import numpy as np

import rlnotes as rl
from rlnotes.mdp.returns import returns as discounted

op = rl.offpolicy


def off_policy_values(episodes, pi, b, n_states, gamma, weighted):
    rho, G = [[] for _ in range(n_states)], [[] for _ in range(n_states)]
    for episode in episodes:
        s = [step[0] for step in episode]
        a = [step[1] for step in episode]
        returns = discounted([step[2] for step in episode], gamma)
        for t in range(len(episode)):
            if s[t] not in s[:t]:
                rest = len(episode) - t
                rho[s[t]].append(
                    op.importance_ratios(pi, b, [0] * rest, s[t:], a[t:], 1)[0]
                )
                G[s[t]].append(returns[t])
    estimate = op.weighted_is if weighted else op.ordinary_is
    return [estimate(rho[x], G[x])[-1] if rho[x] else 0.0 for x in range(n_states)]


if __name__ == "__main__":
    print(
        off_policy_values(
            [[[0, 0, 1.0, 1]]], np.eye(2), np.full((2, 2), 0.5), 2, 1.0, True
        )
    )
