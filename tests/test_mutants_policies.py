"""Behaviour of rlnotes.policies that the mutation run (scripts/mutate.py) found
unchecked: the scale floor of the tie tolerance, and deterministic_policy's checks
of a mapping (missing and unknown states) and of a string given as the actions."""

import numpy as np
import pytest

import rlnotes as rl
from rlnotes.policies import greedy_actions
from test_policies import corridor_mdp


def two_state_mdp():
    P = np.zeros((2, 2, 2))
    P[0, 0, 0] = P[0, 1, 1] = 1.0
    P[1, :, 1] = 1.0
    return rl.MDP(
        P, np.zeros((2, 2)), 0.9, ["a", "b"], ["x", "y"], terminal=[False, True]
    )


def test_tie_tolerance_is_1e9_at_unit_scale():
    """For |Q| <= 1 the tolerance is 1e-9 exactly (the floor 1.0 of the scale):
    1.5e-9 below the best is not a tie, 0.5e-9 below is."""
    mdp = two_state_mdp()
    Q = np.array([[1.0, 1.0 - 1.5e-9], [0.0, 0.0]])
    np.testing.assert_array_equal(greedy_actions(mdp, Q)[0], [True, False])
    Q = np.array([[1.0, 1.0 - 0.5e-9], [0.0, 0.0]])
    np.testing.assert_array_equal(greedy_actions(mdp, Q)[0], [True, True])
    Q = np.array([[0.1, 0.1 - 1.5e-9], [0.0, 0.0]])  # small values: still 1e-9
    np.testing.assert_array_equal(greedy_actions(mdp, Q)[0], [True, False])
    # Large values: relative, 1e-9 of the largest |Q|.
    Q = np.array([[1e6, 1e6 - 5e-4], [0.0, 0.0]])
    np.testing.assert_array_equal(greedy_actions(mdp, Q)[0], [True, True])
    Q = np.array([[1e6, 1e6 - 2e-3], [0.0, 0.0]])
    np.testing.assert_array_equal(greedy_actions(mdp, Q)[0], [True, False])


def test_deterministic_policy_mapping_must_cover_every_state():
    mdp = corridor_mdp()
    with pytest.raises(ValueError, match=r"no action given for states \['M'\]"):
        rl.deterministic_policy(mdp, {"L": "right", "R": "wait"})


def test_deterministic_policy_mapping_with_one_unknown_state():
    mdp = corridor_mdp()
    actions = {"L": "right", "M": "right", "R": "wait", "Q": "left"}
    with pytest.raises(ValueError, match="unknown state 'Q'"):
        rl.deterministic_policy(mdp, actions)


def test_deterministic_policy_refuses_a_string_of_the_right_length():
    mdp = two_state_mdp()
    with pytest.raises(TypeError, match="actions must be a sequence"):
        rl.deterministic_policy(mdp, "xy")
    np.testing.assert_array_equal(
        rl.deterministic_policy(mdp, ["x", "y"]), [[1, 0], [0, 1]]
    )


@pytest.mark.parametrize("best", [1.0, -0.25, 1e6])
def test_a_value_exactly_at_the_tie_tolerance_is_a_tie(best):
    """Ties are values within 1e-9 relative of the best, the boundary included:
    Q = best - tolerance (the float the check computes) is greedy too."""
    mdp = two_state_mdp()
    tolerance = 1e-9 * max(1.0, abs(best))
    Q = np.array([[best, best - tolerance], [0.0, 0.0]])
    np.testing.assert_array_equal(greedy_actions(mdp, Q)[0], [True, True])
    Q[0, 1] = np.nextafter(best - tolerance, -np.inf)  # one float further: not a tie
    np.testing.assert_array_equal(greedy_actions(mdp, Q)[0], [True, False])
