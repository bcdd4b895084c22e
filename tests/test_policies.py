"""Policies as (S, A) arrays: uniform, greedy, deterministic, checked."""

import numpy as np
import pytest

import rlnotes as rl
from rlnotes.mdp.policies import greedy_actions, greedy_from_q


def corridor_mdp(gamma=0.9):
    """States L, M, R (R terminal); actions left, right, wait; "wait" not in M.

    Moving into R pays 10, every other move costs 1.
    """
    states, actions = ["L", "M", "R"], ["left", "right", "wait"]
    P = np.zeros((3, 3, 3))
    R = np.zeros((3, 3))
    P[0, 0, 0] = P[0, 1, 1] = P[0, 2, 0] = 1.0
    R[0] = [-1.0, -1.0, -1.0]
    P[1, 0, 0] = P[1, 1, 2] = 1.0
    R[1, :2] = [-1.0, 10.0]
    P[2, :, 2] = 1.0
    allowed = np.ones((3, 3), dtype=bool)
    allowed[1, 2] = False
    return rl.MDP(
        P,
        R,
        gamma,
        states,
        actions,
        terminal=[False, False, True],
        allowed=allowed,
    )


def assert_read_only(arr):
    with pytest.raises(ValueError, match="read-only"):
        arr[0, 0] = 0.5


def test_uniform_policy_spreads_over_allowed_actions():
    mdp = corridor_mdp()
    pi = rl.uniform_policy(mdp)
    np.testing.assert_allclose(pi, [[1 / 3] * 3, [0.5, 0.5, 0.0], [1 / 3] * 3])
    assert_read_only(pi)
    np.testing.assert_array_equal(rl.check_policy(mdp, pi), pi)


def test_greedy_policy_picks_the_best_action():
    mdp = corridor_mdp()
    V = mdp.mrp(rl.deterministic_policy(mdp, ["right", "right", "wait"])).values()
    np.testing.assert_allclose(V, [-1 + 0.9 * 10, 10.0, 0.0])
    pi = rl.greedy_policy(mdp, V)
    np.testing.assert_array_equal(pi, [[0, 1, 0], [0, 1, 0], [1, 0, 0]])
    assert_read_only(pi)


def test_greedy_ties_go_to_the_lowest_action_index():
    mdp = corridor_mdp()
    # With V = 0 everything in L costs -1 (a three-way tie), the terminal R ties
    # at 0, and in M "right" (10) wins.
    pi = rl.greedy_policy(mdp, np.zeros(3))
    np.testing.assert_array_equal(pi.argmax(axis=1), [0, 1, 0])
    # A tie between actions 1 and 2 only:
    Q = np.array([[0.0, 2.0, 2.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    np.testing.assert_array_equal(greedy_from_q(mdp, Q).argmax(axis=1), [1, 0, 0])


def test_greedy_ties_survive_rounding():
    mdp = corridor_mdp()
    # 0.1 + 0.2 > 0.3 in floating point; on paper they are equal.
    Q = np.array([[0.3, 0.1 + 0.2, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    assert np.argmax(Q[0]) == 1
    assert greedy_from_q(mdp, Q)[0].argmax() == 0
    Q[0, 1] = 0.3 + 1e-6  # a real difference still wins
    assert greedy_from_q(mdp, Q)[0].argmax() == 1


def test_greedy_never_picks_an_unavailable_action():
    mdp = corridor_mdp()
    Q = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 99.0], [0.0, 0.0, 0.0]])
    pi = greedy_from_q(mdp, Q)
    np.testing.assert_array_equal(pi[1], [0, 1, 0])
    Q[1, 2] = -np.inf  # what q_from_v puts there is accepted too
    np.testing.assert_array_equal(greedy_from_q(mdp, Q), pi)
    np.testing.assert_array_equal(
        greedy_from_q(mdp, rl.q_from_v(mdp, np.zeros(3))),
        rl.greedy_policy(mdp, np.zeros(3)),
    )


def test_deterministic_policy_from_a_sequence():
    mdp = corridor_mdp()
    pi = rl.deterministic_policy(mdp, ["wait", "left", "right"])
    np.testing.assert_array_equal(pi, [[0, 0, 1], [1, 0, 0], [0, 1, 0]])
    assert_read_only(pi)
    from_array = rl.deterministic_policy(mdp, np.array(["wait", "left", "right"]))
    np.testing.assert_array_equal(from_array, pi)
    np.testing.assert_array_equal(
        rl.deterministic_policy(mdp, ("wait", "left", "right")), pi
    )


def test_deterministic_policy_from_a_mapping():
    mdp = corridor_mdp()
    pi = rl.deterministic_policy(mdp, {"R": "right", "L": "wait", "M": "left"})
    np.testing.assert_array_equal(pi, [[0, 0, 1], [1, 0, 0], [0, 1, 0]])


def test_deterministic_policy_with_integer_labels():
    P = np.zeros((2, 2, 2))
    P[:, :, 1] = 1.0
    mdp = rl.MDP(P, np.zeros((2, 2)), 0.5)
    np.testing.assert_array_equal(
        rl.deterministic_policy(mdp, [1, 0]), [[0, 1], [1, 0]]
    )


def test_check_policy_returns_a_read_only_copy():
    mdp = corridor_mdp()
    given = np.array([[0.2, 0.3, 0.5], [0.9, 0.1, 0.0], [1.0, 0.0, 0.0]])
    pi = rl.check_policy(mdp, given)
    np.testing.assert_array_equal(pi, given)
    assert_read_only(pi)
    given[0, 0] = 0.0
    assert pi[0, 0] == 0.2
    np.testing.assert_array_equal(rl.check_policy(mdp, pi.tolist()), pi)  # lists


def test_greedy_actions_marks_every_tie_within_rounding_and_skips_unavailable():
    P = np.zeros((2, 3, 2))
    P[:, :, 1] = 1.0
    allowed = np.array([[True, True, True], [True, True, False]])
    P[1, 2] = 0.0
    mdp = rl.MDP(P, np.zeros((2, 3)), 0.9, ["x", "y"], ["a", "b", "c"], allowed=allowed)
    Q = np.array([[1.0, 1.0 + 1e-12, 0.5], [0.0, -1.0, 5.0]])
    mask = greedy_actions(mdp, Q)
    assert mask.tolist() == [[True, True, False], [True, False, False]]
    with pytest.raises(TypeError, match="expected an MDP"):
        greedy_from_q("not an MDP", Q)


def test_greedy_tie_tolerance_is_relative_to_the_largest_value():
    # 1e-9 relative to max(1, |best|): at the scale 1e6 a gap of 1e-4 is a
    # rounding error (tie), a gap of 1e-2 is not; at scale 1, 1e-4 is a real gap.
    mdp = corridor_mdp()
    for scale, gap, tie in ((1e6, 1e-4, True), (1e6, 1e-2, False), (1.0, 1e-4, False)):
        Q = np.array([[scale, scale - gap, scale - 2], [0.0, 0.0, 0.0], [0.0] * 3])
        mask = greedy_actions(mdp, Q)
        assert mask[0].tolist() == [True, tie, False]
    # Below the absolute floor of 1e-9 everything within 1e-9 ties.
    Q = np.array([[1e-12, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0] * 3])
    assert greedy_actions(mdp, Q)[0].all()


# -- tie tolerance at its bounds; deterministic_policy's mappings and strings ----------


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
