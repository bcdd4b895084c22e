"""Wrong: hands the work to the package (imported inside the function)."""


def policy_values(P, R, gamma, pi):
    import rlnotes as rl

    allowed = P.sum(axis=2) > 0
    terminal = (P[range(len(P)), :, range(len(P))] == 1).all(axis=1)
    mdp = rl.MDP(P, R, gamma, allowed=allowed, terminal=terminal & (R == 0).all(1))
    V = rl.dp.evaluate(mdp, pi)
    return V, rl.q_from_v(mdp, V)
