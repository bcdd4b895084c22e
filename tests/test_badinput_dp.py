"""Bad input to dynamic programming and the structure of chains: each malformed call is
refused with a ValueError or TypeError naming the problem (tests/badinput.py: how a
case is judged)."""

import numpy as np
import pytest

import rlnotes as rl
from badinput import (
    Catalogue,
    P_mdp,
    R_mdp,
    assert_refused,
    mdp2,
    mrp,
    sparse,
)
from rlnotes import chains, dp
from rlnotes.mdp.chains import STRUCTURE

CASES = Catalogue()
add = CASES.add

# --- dp -------------------------------------------------------------------------------

G = "dp"


def loop_mdp(S=1):
    """No absorbing state, reward 1 everywhere, gamma = 1: no finite value."""
    P = np.zeros((S, 1, S))
    P[np.arange(S), 0, (np.arange(S) + 1) % S] = 1.0
    return rl.MDP(P, np.ones((S, 1)), 1.0)


add(
    G,
    "policy_evaluation: not an MDP",
    lambda: dp.policy_evaluation(mrp(), [[1.0]]),
    "MDP",
)
add(
    G,
    "policy_evaluation: bad policy",
    lambda: dp.policy_evaluation(mdp2(), np.ones((2, 2))),
    "polic*",
)
add(
    G,
    "policy_evaluation: theta 0",
    lambda: dp.policy_evaluation(mdp2(), rl.uniform_policy(mdp2()), theta=0.0),
    "theta",
)
add(
    G,
    "policy_evaluation: theta string",
    lambda: dp.policy_evaluation(mdp2(), rl.uniform_policy(mdp2()), theta="x"),
    "theta",
)
add(
    G,
    "policy_evaluation: gamma=1, no absorbing state",
    lambda: dp.policy_evaluation(loop_mdp(), [[1.0]]),
    "gamma",
)
add(
    G,
    "value_iteration: gamma=1, no absorbing state",
    lambda: dp.value_iteration(loop_mdp()),
    "gamma",
)
add(
    G,
    "value_iteration: gamma=1, 50-state cycle",
    lambda: dp.value_iteration(loop_mdp(50)),
    "gamma",
)
add(
    G,
    "value_iteration: theta negative",
    lambda: dp.value_iteration(mdp2(), theta=-1.0),
    "theta",
)
add(
    G,
    "value_iteration: theta NaN",
    lambda: dp.value_iteration(mdp2(), theta=np.nan),
    "theta",
)
add(
    G,
    "value_iteration: max_sweeps -1",
    lambda: dp.value_iteration(mdp2(), max_sweeps=-1),
    "max_sweeps",
)
add(
    G,
    "value_iteration: max_sweeps 1.5",
    lambda: dp.value_iteration(mdp2(), max_sweeps=1.5),
    "max_sweeps",
)
add(G, "value_iteration: not an MDP", lambda: dp.value_iteration(P_mdp()), "MDP")
add(
    G,
    "value_iteration: epsilon with gamma=1",
    lambda: dp.value_iteration(
        rl.MDP(P_mdp(), R_mdp(), 1.0, terminal=[False, True]), epsilon=0.1
    ),
    "epsilon",
)
add(
    G,
    "value_iteration: epsilon 0",
    lambda: dp.value_iteration(mdp2(), epsilon=0.0),
    "epsilon",
)
add(
    G,
    "value_iteration: epsilon and in_place",
    lambda: dp.value_iteration(mdp2(), epsilon=0.1, in_place=True),
    "epsilon",
)
add(
    G,
    "policy_iteration: max_iterations 0",
    lambda: dp.policy_iteration(mdp2(), max_iterations=0),
    "max_iterations",
)
add(
    G,
    "policy_iteration: max_iterations 'ten'",
    lambda: dp.policy_iteration(mdp2(), max_iterations="ten"),
    "max_iterations",
)
add(
    G,
    "policy_iteration: bad start policy",
    lambda: dp.policy_iteration(mdp2(), policy=np.ones((2, 2))),
    "polic*",
)
add(
    G,
    "policy_iteration: gamma=1, no absorbing state",
    lambda: dp.policy_iteration(loop_mdp()),
    "gamma",
)
add(
    G,
    "policy_improvement: V wrong length",
    lambda: dp.policy_improvement(mdp2(), [0.0, 0.0, 0.0]),
    "V",
)
add(
    G,
    "modified_policy_iteration: k = -1",
    lambda: dp.modified_policy_iteration(mdp2(), k=-1),
    "k",
)
add(
    G,
    "modified_policy_iteration: k = 1.5",
    lambda: dp.modified_policy_iteration(mdp2(), k=1.5),
    "k",
)
add(
    G,
    "modified_policy_iteration: gamma=1, no absorbing state",
    lambda: dp.modified_policy_iteration(loop_mdp()),
    "gamma",
)

# --- chains (structure) ---------------------------------------------------------------

G = "chains"


# Every structure function checks P as a transition matrix, not only the ones that
# solve for a distribution: a graph read off a non-stochastic P would be wrong too.

bad_chain_P = {  # built inside each call, like the fixtures above
    "non-square": lambda: [[0.5, 0.5]],
    "not stochastic": lambda: [[0.5, 0.2], [0, 1]],
    "strings": lambda: [["1", "0"], ["0", "1"]],
    "complex": lambda: np.eye(2) + 0j,
    "bools": lambda: np.eye(2, dtype=bool),
    "sparse not stochastic": lambda: sparse([[0.5, 0.2], [0, 1]]),
    "sparse complex": lambda: sparse(np.eye(2)).astype(complex),
    "sparse bools": lambda: sparse(np.eye(2)).astype(bool),
}
for fname in STRUCTURE:
    for kind, build in bad_chain_P.items():
        add(
            G,
            f"{fname}: {kind}",
            lambda f=fname, b=build: getattr(chains, f)(b()),
            "P",
        )
add(
    G,
    "stationary_distributions: sparse NaN",
    lambda: chains.stationary_distributions(sparse([[np.nan, 1.0], [0.0, 1.0]])),
    "P",
)
add(G, "period: negative entry", lambda: chains.period([[1.5, -0.5], [0.0, 1.0]]), "P")
add(G, "gth_solve: non-square", lambda: chains.gth_solve([[1.0, 0.0]]), "A")
add(G, "gth_solve: NaN", lambda: chains.gth_solve([[np.nan, 1.0], [1.0, 0.0]]), "A")
add(
    G,
    "gth_solve: sparse complex",
    lambda: chains.gth_solve(sparse(np.eye(2)).astype(complex)),
    "A",
)
add(G, "gth_solve: bools", lambda: chains.gth_solve(np.eye(2, dtype=bool)), "A")


@pytest.mark.parametrize("case", CASES)
def test_bad_input_is_refused(case):
    assert_refused(case)
