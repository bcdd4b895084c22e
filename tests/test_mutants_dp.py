"""Behaviour of rlnotes.dp that the mutation run (scripts/mutate.py) found unchecked."""

import inspect

import numpy as np
import pytest

import rlnotes as rl
from rlnotes import dp, examples


@pytest.mark.parametrize(
    "solve",
    [dp.value_iteration, dp.policy_iteration, dp.modified_policy_iteration],
    ids=lambda f: f.__name__,
)
def test_results_are_read_only(solve):
    """A DPResult is frozen and so are its arrays: a caller cannot change V*, Q*
    or the policy that another cell or a cached result shares."""
    result = solve(examples.gridworld_5x5(0.9))
    for name in ("V", "Q", "policy"):
        array = getattr(result, name)
        assert not array.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            array[...] = np.zeros_like(array)


def _two_exits(r0: float, r1: float) -> rl.MDP:
    """One decision state whose two actions both end the episode, paying r0 or r1."""
    P = np.zeros((2, 2, 2))
    P[:, :, 1] = 1.0
    return rl.MDP(P, [[r0, r1], [0.0, 0.0]], 1.0, terminal=[False, True])


def test_policy_iteration_improves_on_any_gain_above_its_rounding_tolerance():
    """The stability test allows 1e-9 * max(1, max|V|) for rounding, and no more:
    a gain of 1.5e-9 at values below 1 is an improvement, one of exactly 1e-9 is
    not (the tolerance is inclusive)."""
    start = np.array([[1.0, 0.0], [1.0, 0.0]])  # always action 0
    better = dp.policy_iteration(_two_exits(0.0, 1.5e-9), start)
    assert better.policy[0].tolist() == [0.0, 1.0] and better.iterations == 2
    tied = dp.policy_iteration(_two_exits(0.0, 1e-9), start)
    assert tied.policy[0].tolist() == [1.0, 0.0] and tied.iterations == 1


def test_policy_iteration_tolerance_grows_with_the_values():
    """At values around 10 a gain of 5e-9 is within rounding (tolerance 1e-8), so
    the starting policy is already stable."""
    start = np.array([[1.0, 0.0], [1.0, 0.0]])
    result = dp.policy_iteration(_two_exits(10.0, 10.0 + 5e-9), start)
    assert result.policy[0].tolist() == [1.0, 0.0] and result.iterations == 1


def test_policy_iteration_max_iterations_is_checked_and_named():
    mdp = examples.gridworld_4x4()
    with pytest.raises(ValueError, match=r"^max_iterations must be >= 1"):
        dp.policy_iteration(mdp, max_iterations=0)
    assert (
        inspect.signature(dp.policy_iteration).parameters["max_iterations"].default
        == 1000
    )
    with pytest.raises(ValueError, match="did not stabilise in 1 steps"):
        dp.policy_iteration(mdp, max_iterations=1)  # uniform start is not stable


def test_gamma_1_a_zero_reward_state_that_moves_on_is_not_an_end():
    """With gamma = 1 only a state that stays put with reward 0 ends the sum: a
    zero-reward state that moves on (here into a paying cycle) is no end."""
    P = np.zeros((2, 1, 2))
    P[0, 0, 1] = P[1, 0, 0] = 1.0  # 0 -> 1 -> 0 -> ...
    cycle = rl.MDP(P, [[0.0], [1.0]], 1.0, ["free", "paid"])
    with pytest.raises(ValueError, match="zero-reward absorbing state"):
        dp.value_iteration(cycle)


@pytest.mark.parametrize("in_place", [False, True], ids=["synchronous", "in-place"])
def test_value_iteration_sparse_kernel_gives_the_dense_result(monkeypatch, in_place):
    """Big models sweep with the CSR kernel: forced onto a small stochastic model
    (AIMA's 4x3 world, slips), it gives the dense kernel's V*, sweeps and policy."""
    mdp = examples.russell_norvig_4x3()
    dense = dp.value_iteration(mdp, in_place=in_place)
    monkeypatch.setattr(rl.models, "DENSE_KERNEL_LIMIT", 0)
    mdp = examples.russell_norvig_4x3()
    assert not mdp._dense_kernel
    sparse = dp.value_iteration(mdp, in_place=in_place)
    np.testing.assert_allclose(sparse.V, dense.V, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(sparse.policy, dense.policy)
    assert sparse.iterations == dense.iterations


def _paying_cycle(n: int) -> rl.MDP:
    P = np.zeros((n, 1, n))
    P[np.arange(n), 0, (np.arange(n) + 1) % n] = 1.0
    return rl.MDP(P, np.ones((n, 1)), 1.0, [f"s{i}" for i in range(n)])


def test_gamma_1_refusal_lists_at_most_twelve_states():
    """The message names the states that cannot end: all of them up to 12, then
    the first 12 and ', ...'."""
    twelve = [f"s{i}" for i in range(12)]
    with pytest.raises(ValueError) as caught:
        dp.value_iteration(_paying_cycle(12))
    assert f"{twelve} cannot" in str(caught.value)
    with pytest.raises(ValueError) as caught:
        dp.value_iteration(_paying_cycle(13))
    assert f"{twelve}, ... cannot" in str(caught.value)


def test_modified_policy_iteration_arguments_and_iteration_count():
    """Defaults k=5 and max_iterations=100000; bad values are refused by name; on a
    gamma = 0 model the first backup is V* = max_a R and the second confirms it
    (change 0), so the count is exactly 2 and max_iterations=2 is enough."""
    params = inspect.signature(dp.modified_policy_iteration).parameters
    assert params["k"].default == 5 and params["max_iterations"].default == 100_000
    mdp = examples.gridworld_5x5(0.0)
    with pytest.raises(ValueError, match=r"^k must be >= 0"):
        dp.modified_policy_iteration(mdp, k=-1)
    with pytest.raises(ValueError, match=r"^max_iterations must be >= 1"):
        dp.modified_policy_iteration(mdp, max_iterations=0)
    assert dp.modified_policy_iteration(mdp, max_iterations=2).iterations == 2
    with pytest.raises(ValueError, match="did not converge in 1 iterations"):
        dp.modified_policy_iteration(mdp, max_iterations=1)


def test_modified_policy_iteration_stops_only_below_theta():
    """The stopping rule is a strict ||V' - V|| < theta: a first change exactly
    equal to theta does not stop it."""
    mdp = examples.gridworld_5x5(0.0)
    first_change = float(np.abs(mdp.R).max(axis=1).max())
    assert dp.modified_policy_iteration(mdp, theta=first_change).iterations == 2
