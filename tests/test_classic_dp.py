"""Sutton & Barto's classic DP examples (Examples 4.2 and 4.3) reproduce the book."""

import numpy as np
import pytest

import rlnotes as rl
from rlnotes import examples

# --- the gambler's problem (Example 4.3, Figure 4.3) --------------------------------


def bold_play_values(p, goal):
    """Win probability of bold play (stake min(s, goal - s)), by a linear solve."""
    S = goal + 1
    A, b = np.eye(S), np.zeros(S)
    for s in range(1, goal):
        stake = min(s, goal - s)
        A[s, s + stake] -= p
        A[s, s - stake] -= 1 - p
    b[goal] = 1.0  # V(goal) = 1 stands for the +1 paid on reaching it
    V = np.linalg.solve(A, b)
    V[goal] = 0.0  # a terminal state's value
    return V


@pytest.fixture(scope="module")
def gambler():
    mdp = examples.gamblers_problem()
    return mdp, rl.dp.value_iteration(mdp)


def test_gambler_model():
    mdp = examples.gamblers_problem(0.4, goal=10)
    assert mdp.states == tuple(range(11))
    assert mdp.actions == (1, 2, 3, 4, 5)
    assert mdp.terminal.tolist() == [True] + [False] * 9 + [True]
    # stakes 1 .. min(s, goal - s)
    assert mdp.allowed[3].tolist() == [True, True, True, False, False]
    assert mdp.allowed[7].tolist() == [True, True, True, False, False]
    assert mdp.allowed[5].all()
    s, a = 7, mdp.action_index(3)
    assert mdp.P[s, a, 10] == pytest.approx(0.4)
    assert mdp.P[s, a, 4] == pytest.approx(0.6)
    assert mdp.R[s, a] == pytest.approx(0.4)  # +1 on reaching the goal
    assert mdp.R[s, mdp.action_index(2)] == 0.0
    assert mdp.gamma == 1.0


def test_gambler_values_are_bold_play(gambler):
    mdp, result = gambler
    # S&B: V*(s) is the probability of winning; p = 0.4 < 1/2, bold play is optimal
    assert result.V[[25, 50, 75]] == pytest.approx([0.4**2, 0.4, 0.4 + 0.6 * 0.4])
    assert result.V[[25, 50, 75]] == pytest.approx([0.16, 0.4, 0.64])
    np.testing.assert_allclose(result.V, bold_play_values(0.4, 100), atol=1e-9)
    exact = rl.dp.policy_iteration(mdp)
    np.testing.assert_allclose(exact.V, result.V, atol=1e-9)


def figure_4_3_stake(s, goal=100):
    """S&B Figure 4.3's final policy: the smallest of the optimal stakes."""
    r = s % 25
    if r == 0:
        return min(s, goal - s)
    return r if r <= 12 else 25 - r


def test_gambler_policy_of_figure_4_3(gambler):
    mdp, result = gambler
    stakes = np.array(mdp.actions)
    # ties (1e-9) to the lowest index, i.e. the smallest stake, as S&B's figure
    smallest = stakes[rl.policies.greedy_from_q(mdp, result.Q).argmax(axis=1)]
    assert smallest[1:100].tolist() == [figure_4_3_stake(s) for s in range(1, 100)]
    assert smallest[[25, 50, 75]].tolist() == [25, 50, 25]
    # value_iteration's own policy breaks gamma = 1 ties towards the terminal
    # states, which here is bold play; it is optimal too
    bold = stakes[result.policy.argmax(axis=1)]
    assert bold[1:100].tolist() == [min(s, 100 - s) for s in range(1, 100)]


def test_gambler_p_above_half_plays_timid():
    mdp = examples.gamblers_problem(0.55, goal=20)
    result = rl.dp.value_iteration(mdp)
    stakes = np.array(mdp.actions)[rl.policies.greedy_from_q(mdp, result.Q).argmax(1)]
    assert (stakes[1:20] == 1).all()  # with p > 1/2, the smallest stake is optimal


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"p_heads": 0.0}, ValueError),
        ({"p_heads": 1.0}, ValueError),
        ({"p_heads": "0.4"}, TypeError),
        ({"goal": 1}, ValueError),
        ({"goal": 10.0}, TypeError),
    ],
)
def test_gambler_bad_arguments(kwargs, error):
    with pytest.raises(error):
        examples.gamblers_problem(**kwargs)


# --- Jack's car rental (Example 4.2, Figure 4.2) ------------------------------------


@pytest.fixture(scope="module")
def rental():
    return examples.car_rental()


def test_car_rental_model(rental):
    mdp = rental
    assert mdp.n_states == 21 * 21 and mdp.actions == tuple(range(-5, 6))
    assert mdp.gamma == 0.9
    sums = mdp.P.sum(axis=2)
    np.testing.assert_allclose(sums[mdp.allowed], 1.0, atol=1e-12)  # tails folded
    # only cars that are there can be moved
    s = mdp.index((2, 1))
    assert [a for a, ok in zip(mdp.actions, mdp.allowed[s], strict=True) if ok] == [
        -1,
        0,
        1,
        2,
    ]
    # expected reward: $10 per rented car minus $2 per car moved; with no cars
    # anywhere nothing can be rented
    assert mdp.R[mdp.index((0, 0)), mdp.action_index(0)] == 0.0
    # with 20 cars at each location the requests are almost never refused
    full = mdp.R[mdp.index((20, 20)), mdp.action_index(0)]
    assert full == pytest.approx(10 * (3 + 4), abs=1e-6)
    assert mdp.R[mdp.index((20, 20)), mdp.action_index(2)] == pytest.approx(
        full - 4, abs=1e-6
    )


def test_car_rental_one_location_is_poisson():
    """With no requests at all (means near 0), returns alone move the cars."""
    from math import exp, factorial

    mdp = examples.car_rental(max_cars=5, max_move=1, requests=(1e-12, 1e-12))
    s, a = mdp.index((1, 0)), mdp.action_index(0)
    P = mdp.P[s, a].reshape(6, 6)  # (cars at 1, cars at 2) in the evening
    first = P.sum(axis=1)  # 1 car + Poisson(3) returns, folded at 5
    pmf = [exp(-3) * 3**k / factorial(k) for k in range(4)]
    np.testing.assert_allclose(first[1:5], pmf, atol=1e-9)
    assert first[5] == pytest.approx(1 - sum(pmf), abs=1e-9)
    assert first[0] == pytest.approx(0.0, abs=1e-9)


@pytest.fixture(scope="module")
def rental_policies(rental):
    """pi_0 (move nothing), pi_1, ... as S&B Figure 4.2, by exact evaluation."""
    mdp = rental
    pi = np.zeros((mdp.n_states, mdp.n_actions))
    pi[:, mdp.action_index(0)] = 1.0
    policies = [pi]
    while True:
        V = mdp.mrp(policies[-1]).values()
        improved = rl.greedy_policy(mdp, V)
        if np.array_equal(improved, policies[-1]):
            return policies, V
        policies.append(improved)


def moves(mdp, pi):
    """The policy as a (21, 21) table of cars moved, row = cars at the first."""
    return np.array(mdp.actions)[pi.argmax(axis=1)].reshape(21, 21)


def test_car_rental_policy_iteration_figure_4_2(rental, rental_policies):
    mdp = rental
    policies, V = rental_policies
    # Figure 4.2 shows pi_0 .. pi_4, and pi_4 is optimal: 4 improvement steps
    assert len(policies) == 5
    result = rl.dp.policy_iteration(mdp, policies[0])
    assert result.iterations == 5
    np.testing.assert_array_equal(result.policy, policies[-1])
    table = moves(mdp, policies[-1])
    # pi_4's regions: move 5 from a full first location to an empty second one,
    # nothing along the diagonal, -1 .. -4 back when the second is full
    assert table[20, 0] == 5 and table[0, 20] == -4
    assert table.max() == 5 and table.min() == -4
    assert (np.diag(table)[:16] == 0).all()
    assert table[10, 0] == 4 and table[0, 10] == -2
    # pi_1 moves cars both ways already, and never more than 5
    first = moves(mdp, policies[1])
    assert first[20, 0] == 5 and first.min() < 0
    # S&B's value surface spans about 420 .. 612; this exact model (folded tails)
    # has the same minimum but peaks higher (637). Why is not known: the book does
    # not say how its computation cut off the Poisson sums or when returned cars
    # count (chapter 5 says the same)
    assert V.min() == pytest.approx(421.4, abs=0.1)
    assert V.max() == pytest.approx(637.0, abs=0.1)
    assert V.argmin() == mdp.index((0, 0)) and V.argmax() == mdp.index((20, 20))


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"max_cars": 0}, ValueError),
        ({"max_move": -1}, ValueError),
        ({"requests": (3.0, 0.0)}, ValueError),
        ({"returns": (3.0,)}, ValueError),
        ({"max_cars": 2.5}, TypeError),
    ],
)
def test_car_rental_bad_arguments(kwargs, error):
    with pytest.raises(error):
        examples.car_rental(**kwargs)
