"""MarkovChain, MRP and MDP: behaviour on small models built inline."""

import dataclasses
import itertools
import math
import sys

import gymnasium as gym
import numpy as np
import pytest
import scipy.sparse as sp

import rlnotes as rl
from rlnotes import models
from rlnotes.mdp import _storage

# The lecture's Sleep / Run / Ice Cream chain (Out[22]).
SRI_STATES = ["Sleep", "Run", "Ice Cream"]
SRI_P = [[0.2, 0.6, 0.2], [0.1, 0.6, 0.3], [0.2, 0.7, 0.1]]

# David Silver's student MRP (Lecture 2).
STUDENT_STATES = ["C1", "C2", "C3", "Pass", "Pub", "FB", "Sleep"]
STUDENT_P = [
    [0.0, 0.5, 0.0, 0.0, 0.0, 0.5, 0.0],
    [0.0, 0.0, 0.8, 0.0, 0.0, 0.0, 0.2],
    [0.0, 0.0, 0.0, 0.6, 0.4, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    [0.2, 0.4, 0.4, 0.0, 0.0, 0.0, 0.0],
    [0.1, 0.0, 0.0, 0.0, 0.0, 0.9, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
]
STUDENT_R = [-2.0, -2.0, -2.0, 10.0, 1.0, -1.0, 0.0]


def sri_chain():
    return rl.MarkovChain(SRI_P, SRI_STATES)


def student_mrp(gamma):
    return rl.MRP(STUDENT_P, STUDENT_R, gamma, STUDENT_STATES)


def two_state_mdp(gamma=0.9):
    """A: "stay" (reward 1) or "go" to the terminal B (reward 5)."""
    P = np.zeros((2, 2, 2))
    P[0, 0, 0] = 1.0  # A, stay
    P[0, 1, 1] = 1.0  # A, go
    P[1, :, 1] = 1.0  # B absorbing
    R = [[1.0, 5.0], [0.0, 0.0]]
    return rl.MDP(
        P, R, gamma, states=["A", "B"], actions=["stay", "go"], terminal=[False, True]
    )


def assert_read_only(arr):
    assert isinstance(arr, np.ndarray)
    with pytest.raises(ValueError, match="read-only"):
        arr[(0,) * arr.ndim] = arr[(0,) * arr.ndim]


# --------------------------------------------------------------------------------
# MarkovChain


def test_chain_keeps_its_inputs_read_only():
    P = np.array(SRI_P)
    chain = rl.MarkovChain(P, SRI_STATES)
    np.testing.assert_array_equal(chain.P, SRI_P)
    assert chain.states == tuple(SRI_STATES)
    assert chain.n_states == 3
    assert_read_only(chain.P)
    P[0, 0] = 0.5  # the model keeps its own copy
    assert chain.P[0, 0] == 0.2
    with pytest.raises(dataclasses.FrozenInstanceError):
        chain.P = P


def test_chain_default_labels_and_index():
    chain = rl.MarkovChain(SRI_P)
    assert chain.states == (0, 1, 2)
    assert sri_chain().index("Ice Cream") == 2


def test_chain_accepts_numpy_labels():
    chain = rl.MarkovChain(SRI_P, np.array(SRI_STATES))
    assert chain.states == tuple(SRI_STATES)
    assert type(chain.states[0]) is str


def test_absorbing_mask():
    chain = rl.MarkovChain(STUDENT_P, STUDENT_STATES)
    np.testing.assert_array_equal(chain.absorbing(), [0, 0, 0, 0, 0, 0, 1])


def test_sample_includes_start_and_has_steps_plus_one_labels():
    path = sri_chain().sample("Run", 25, seed=1)
    assert len(path) == 26
    assert path[0] == "Run"
    assert set(path) <= set(SRI_STATES)
    assert sri_chain().sample("Sleep", 0, seed=1) == ["Sleep"]


def test_sample_follows_only_possible_transitions():
    chain = rl.MarkovChain(STUDENT_P, STUDENT_STATES)
    path = chain.sample("C1", 200, seed=3)
    P = np.array(STUDENT_P)
    for s, s1 in zip(path, path[1:], strict=False):
        assert P[chain.index(s), chain.index(s1)] > 0


def test_sample_is_reproducible_with_a_seed():
    chain = sri_chain()
    assert chain.sample("Sleep", 50, seed=7) == chain.sample("Sleep", 50, seed=7)
    assert chain.sample("Sleep", 50, seed=7) != chain.sample("Sleep", 50, seed=8)
    rng_a, rng_b = np.random.default_rng(5), np.random.default_rng(5)
    assert chain.sample("Sleep", 50, seed=rng_a) == chain.sample(
        "Sleep", 50, seed=rng_b
    )


def test_sampled_transition_frequencies_match_P():
    chain = sri_chain()
    path = [chain.index(s) for s in chain.sample("Sleep", 20000, seed=2024)]
    counts = np.zeros((3, 3))
    for s, s1 in zip(path, path[1:], strict=False):
        counts[s, s1] += 1
    n = counts.sum(axis=1, keepdims=True)
    P = np.array(SRI_P)
    standard_error = np.sqrt(P * (1 - P) / n)
    assert np.all(np.abs(counts / n - P) <= 4 * standard_error)


def test_sample_stops_at_absorbing_state_only_when_asked():
    chain = rl.MarkovChain(STUDENT_P, STUDENT_STATES)
    path = chain.sample("C2", 500, seed=0, stop_at_absorbing=True)
    assert path[-1] == "Sleep"
    assert "Sleep" not in path[:-1]
    assert len(path) < 501
    full = chain.sample("C2", 500, seed=0)
    assert len(full) == 501
    assert full[: len(path)] == path  # same random stream until the stop
    assert set(full[len(path) :]) == {"Sleep"}
    assert chain.sample("Sleep", 10, stop_at_absorbing=True) == ["Sleep"]


def test_distribution_from_a_state():
    chain = sri_chain()
    P = np.array(SRI_P)
    np.testing.assert_array_equal(chain.distribution(0, "Run"), [0, 1, 0])
    np.testing.assert_allclose(chain.distribution(1, "Run"), P[1])
    np.testing.assert_allclose(chain.distribution(3, "Run"), (P @ P @ P)[1])


def test_distribution_from_a_distribution():
    chain = sri_chain()
    mu = [0.5, 0.25, 0.25]
    np.testing.assert_allclose(chain.distribution(2, mu), mu @ np.array(SRI_P) @ SRI_P)
    np.testing.assert_allclose(chain.distribution(0, np.array(mu)), mu)


def test_tuple_labels_are_labels_not_distributions():
    # (0, 1) read as a distribution would be "all mass on the second state".
    chain = rl.MarkovChain([[0.9, 0.1], [0.0, 1.0]], states=[(0, 1), (1, 0)])
    np.testing.assert_array_equal(chain.distribution(0, (0, 1)), [1.0, 0.0])
    np.testing.assert_allclose(chain.distribution(1, (0, 1)), [0.9, 0.1])
    np.testing.assert_array_equal(chain.distribution(0, [0, 1]), [0.0, 1.0])
    assert chain.sample((0, 1), 0) == [(0, 1)]
    assert chain.index((1, 0)) == 1


def test_stationary_distribution_of_the_lecture_chain():
    chain = sri_chain()
    pi = chain.stationary_distribution()
    np.testing.assert_allclose(pi @ chain.P, pi, atol=1e-12)
    assert pi.sum() == pytest.approx(1.0, abs=1e-12)
    assert np.all(pi > 0)
    for start in SRI_STATES:
        np.testing.assert_allclose(chain.distribution(200, start), pi, atol=1e-12)


def test_stationary_distribution_special_cases():
    one = rl.MarkovChain([[1.0]])
    np.testing.assert_array_equal(one.stationary_distribution(), [1.0])
    periodic = rl.MarkovChain([[0.0, 1.0], [1.0, 0.0]])  # unique, but no limit
    np.testing.assert_allclose(periodic.stationary_distribution(), [0.5, 0.5])
    transient = rl.MarkovChain([[0.5, 0.5], [0.0, 1.0]])
    np.testing.assert_allclose(transient.stationary_distribution(), [0.0, 1.0])
    student = rl.MarkovChain(STUDENT_P, STUDENT_STATES)
    np.testing.assert_allclose(student.stationary_distribution(), np.eye(7)[6])


def test_stationary_distribution_not_unique_raises():
    chain = rl.MarkovChain([[1.0, 0.0, 0.0], [0.5, 0.0, 0.5], [0.0, 0.0, 1.0]])
    with pytest.raises(ValueError, match="not unique.*more than one closed class"):
        chain.stationary_distribution()


def test_one_state_chain():
    chain = rl.MarkovChain([[1.0]], ["only"])
    assert chain.sample("only", 3, seed=0) == ["only"] * 4
    np.testing.assert_array_equal(chain.distribution(5, "only"), [1.0])


# --------------------------------------------------------------------------------
# MRP


def test_mrp_keeps_its_inputs_read_only():
    mrp = student_mrp(0.9)
    assert mrp.states == tuple(STUDENT_STATES)
    assert mrp.gamma == 0.9 and type(mrp.gamma) is float
    np.testing.assert_array_equal(mrp.R, STUDENT_R)
    assert_read_only(mrp.P)
    assert_read_only(mrp.R)
    with pytest.raises(dataclasses.FrozenInstanceError):
        mrp.gamma = 0.5
    assert isinstance(mrp.chain, rl.MarkovChain)
    np.testing.assert_array_equal(mrp.chain.P, mrp.P)


def test_student_mrp_values_match_silver():
    V = student_mrp(0.9).values()
    np.testing.assert_array_equal(V.round(1), [-5.0, 0.9, 4.1, 10.0, 1.9, -7.6, 0.0])
    mrp = student_mrp(0.9)
    np.testing.assert_allclose(V, mrp.R + mrp.gamma * mrp.P @ V, atol=1e-12)


def test_student_mrp_values_with_gamma_1():
    V = student_mrp(1).values()
    np.testing.assert_array_equal(V.round(1), [-12.5, 1.5, 4.3, 10.0, 0.8, -22.5, 0])
    np.testing.assert_allclose(V, student_mrp(1).backup(V), atol=1e-12)


def test_gamma_zero_values_are_the_rewards():
    np.testing.assert_allclose(student_mrp(0).values(), STUDENT_R)


@pytest.mark.parametrize("gamma", [0.5, 0.9, 1.0])
@pytest.mark.parametrize("in_place", [False, True])
def test_iterate_equals_exact(gamma, in_place):
    mrp = student_mrp(gamma)
    V = mrp.values(method="iterate", theta=1e-12, in_place=in_place)
    np.testing.assert_allclose(V, mrp.values(), rtol=0, atol=1e-8)


@pytest.mark.parametrize("k", [0, 1, 2, 3, 60])
def test_max_sweeps_gives_exactly_k_synchronous_backups(k):
    mrp = student_mrp(0.9)
    P, R = np.array(STUDENT_P), np.array(STUDENT_R)
    V = np.zeros(7)
    for _ in range(k):
        V = R + 0.9 * (P @ V)
    # A huge theta would stop after one sweep: max_sweeps overrides it.
    got = mrp.values(method="iterate", max_sweeps=k, theta=1e6)
    np.testing.assert_array_equal(got, V)


@pytest.mark.parametrize("k", [1, 2, 5])
def test_max_sweeps_in_place_gives_exactly_k_gauss_seidel_sweeps(k):
    mrp = student_mrp(0.9)
    P, R = np.array(STUDENT_P), np.array(STUDENT_R)
    V = np.zeros(7)
    for _ in range(k):
        for s in range(7):
            V[s] = R[s] + 0.9 * (P[s] @ V)
    got = mrp.values(method="iterate", max_sweeps=k, in_place=True)
    np.testing.assert_array_equal(got, V)
    assert not np.array_equal(got, mrp.values(method="iterate", max_sweeps=k))


def test_max_sweeps_allows_gamma_1_without_termination():
    mrp = rl.MRP([[0.0, 1.0], [1.0, 0.0]], [1.0, 1.0], 1.0)
    np.testing.assert_array_equal(mrp.values(method="iterate", max_sweeps=3), [3, 3])


def test_sweeps_yields_successive_copies():
    mrp = student_mrp(0.9)
    sweeps = mrp.sweeps()
    V1 = next(sweeps)
    np.testing.assert_array_equal(V1, STUDENT_R)
    V1_copy = V1.copy()
    V1[:] = 1000.0  # must not leak into the next iterate
    V2 = next(sweeps)
    np.testing.assert_array_equal(V2, mrp.backup(V1_copy))
    assert V2 is not V1
    V3 = next(sweeps)
    assert not np.shares_memory(V2, V3)


@pytest.mark.parametrize("in_place", [False, True])
def test_sweeps_starts_from_V_without_changing_it(in_place):
    mrp = student_mrp(0.9)
    V0 = np.arange(7.0)
    V1 = next(mrp.sweeps(V0, in_place=in_place))
    np.testing.assert_array_equal(V0, np.arange(7.0))
    if not in_place:
        np.testing.assert_array_equal(V1, mrp.R + 0.9 * (mrp.P @ V0))


def test_backup_is_the_bellman_equation():
    mrp = student_mrp(0.9)
    V = np.linspace(-1, 1, 7)
    np.testing.assert_allclose(mrp.backup(V), np.array(STUDENT_R) + 0.9 * (mrp.P @ V))


def test_gamma_1_non_terminating_raises_naming_the_states():
    # A reaches the zero-reward absorbing Z; B and C cycle forever.
    P = [[0.5, 0.5, 0.0, 0.0], [0, 0, 1, 0], [0, 1, 0, 0], [0, 0, 0, 1]]
    P[0] = [0.0, 0.0, 0.0, 1.0]
    mrp = rl.MRP(P, [1.0, 1.0, 1.0, 0.0], 1.0, ["A", "B", "C", "Z"])
    for method in ("exact", "iterate"):
        with pytest.raises(ValueError, match=r"gamma=1.*\['B', 'C'\] never do"):
            mrp.values(method=method)
    np.testing.assert_allclose(rl.MRP(P, [1, 1, 1, 0], 0.5).values(), [1, 2, 2, 0])


def test_gamma_1_absorbing_state_with_reward_raises():
    mrp = rl.MRP([[0.0, 1.0], [0.0, 1.0]], [1.0, 2.0], 1.0, ["go", "stuck"])
    with pytest.raises(ValueError, match=r"\['go', 'stuck'\] never do"):
        mrp.values()


def test_one_state_mrp():
    np.testing.assert_array_equal(rl.MRP([[1.0]], [0.0], 1.0).values(), [0.0])
    np.testing.assert_allclose(rl.MRP([[1.0]], [1.0], 0.5).values(), [2.0])
    V = rl.MRP([[1.0]], [1.0], 0.5).values(method="iterate", theta=1e-12)
    np.testing.assert_allclose(V, [2.0], atol=1e-10)


# --------------------------------------------------------------------------------
# MDP


def test_mdp_keeps_its_inputs_read_only():
    mdp = two_state_mdp()
    assert mdp.states == ("A", "B")
    assert mdp.actions == ("stay", "go")
    assert mdp.gamma == 0.9
    assert (mdp.n_states, mdp.n_actions) == (2, 2)
    np.testing.assert_array_equal(mdp.terminal, [False, True])
    np.testing.assert_array_equal(mdp.allowed, np.ones((2, 2), bool))
    for arr in (mdp.P, mdp.R, mdp.terminal, mdp.allowed):
        assert_read_only(arr)
    with pytest.raises(dataclasses.FrozenInstanceError):
        mdp.R = np.zeros((2, 2))


def test_mdp_defaults():
    P = np.zeros((2, 3, 2))
    P[:, :, 0] = 1.0
    mdp = rl.MDP(P, np.zeros((2, 3)), 1.0)
    assert mdp.states == (0, 1) and mdp.actions == (0, 1, 2)
    np.testing.assert_array_equal(mdp.terminal, [False, False])
    assert mdp.allowed.all() and mdp.allowed.dtype == bool


def test_mdp_index_and_action_index():
    mdp = two_state_mdp()
    assert mdp.index("B") == 1
    assert mdp.action_index("go") == 1


def test_mrp_of_a_policy():
    mdp = two_state_mdp()
    pi = [[0.25, 0.75], [0.5, 0.5]]
    mrp = mdp.mrp(pi)
    assert isinstance(mrp, rl.MRP)
    assert mrp.states == mdp.states and mrp.gamma == mdp.gamma
    np.testing.assert_allclose(mrp.P, [[0.25, 0.75], [0.0, 1.0]])
    np.testing.assert_allclose(mrp.R, [0.25 * 1 + 0.75 * 5, 0.0])
    # Always "stay": V(A) = 1 / (1 - 0.9) = 10; always "go": V(A) = 5.
    stay = mdp.mrp(rl.deterministic_policy(mdp, ["stay", "stay"]))
    np.testing.assert_allclose(stay.values(), [10.0, 0.0])
    go = mdp.mrp(rl.deterministic_policy(mdp, {"A": "go", "B": "go"}))
    np.testing.assert_allclose(go.values(), [5.0, 0.0])


def test_q_from_v():
    mdp = two_state_mdp()
    Q = rl.q_from_v(mdp, [10.0, 0.0])
    np.testing.assert_allclose(Q, [[1 + 0.9 * 10, 5.0], [0.0, 0.0]])


def test_mdp_with_unavailable_actions():
    P = np.zeros((2, 2, 2))
    P[0, 0, 1] = 1.0
    P[1, 1, 1] = 1.0
    allowed = np.array([[True, False], [False, True]])
    mdp = rl.MDP(
        P, [[-1.0, 0.0], [0.0, 0.0]], 1.0, allowed=allowed, terminal=[False, True]
    )
    assert_read_only(mdp.allowed)
    Q = rl.q_from_v(mdp, [0.0, 0.0])
    np.testing.assert_array_equal(Q, [[-1.0, -np.inf], [-np.inf, 0.0]])
    np.testing.assert_array_equal(rl.uniform_policy(mdp), allowed.astype(float))


# --------------------------------------------------------------------------------
# MDP.from_gymnasium


def assert_table_matches(mdp, env):
    """Non-terminal rows equal the table; terminal rows are zero-reward loops."""
    table = env.unwrapped.P
    S, A = mdp.n_states, mdp.n_actions
    assert mdp.P.shape == (S, A, S) and mdp.R.shape == (S, A)
    np.testing.assert_allclose(mdp.P.sum(axis=2), 1.0, atol=1e-12)
    for s in range(S):
        for a in range(A):
            if mdp.terminal[s]:
                assert mdp.P[s, a, s] == 1.0 and mdp.R[s, a] == 0.0
                continue
            P_sa = np.zeros(S)
            for p, s1, _, _ in table[s][a]:
                P_sa[s1] += p
            np.testing.assert_allclose(mdp.P[s, a], P_sa)
            expected = sum(p * r for p, _, r, _ in table[s][a])
            assert mdp.R[s, a] == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("slippery", [True, False])
def test_from_gymnasium_frozen_lake(slippery):
    env = gym.make("FrozenLake-v1", is_slippery=slippery)
    mdp = rl.MDP.from_gymnasium(env, 0.95)
    assert (mdp.n_states, mdp.n_actions) == (16, 4)
    assert mdp.gamma == 0.95
    np.testing.assert_array_equal(np.flatnonzero(mdp.terminal), [5, 7, 11, 12, 15])
    assert_table_matches(mdp, env)
    assert mdp.R.max() == pytest.approx(1 / 3 if slippery else 1.0)  # the goal


def test_from_gymnasium_cliff_walking():
    env = gym.make("CliffWalking-v1")
    mdp = rl.MDP.from_gymnasium(env, 1.0)
    assert (mdp.n_states, mdp.n_actions) == (48, 4)
    np.testing.assert_array_equal(np.flatnonzero(mdp.terminal), [47])
    assert_table_matches(mdp, env)
    assert mdp.R.min() == -100.0  # stepping off the cliff
    # With gamma=1 every policy that reaches the goal has finite values.
    V = mdp.mrp(rl.uniform_policy(mdp)).values()
    assert np.all(np.isfinite(V)) and V[47] == 0.0


def test_from_gymnasium_taxi():
    env = gym.make("Taxi-v4")
    mdp = rl.MDP.from_gymnasium(env, 0.9)
    assert (mdp.n_states, mdp.n_actions) == (500, 6)
    decode = env.unwrapped.decode
    delivered = [s for s in range(500) if list(decode(s))[2] == list(decode(s))[3]]
    assert len(delivered) == 100
    np.testing.assert_array_equal(np.flatnonzero(mdp.terminal), delivered)
    assert_table_matches(mdp, env)
    assert mdp.R.max() == 20.0 and mdp.R.min() == -10.0


class FakeDiscrete:
    def __init__(self, n):
        self.n = n


class FakeEnv:
    """A minimal toy-text style env: just a table and two Discrete spaces."""

    def __init__(self, table, n_states, n_actions, start=None):
        self.P = table
        self.observation_space = FakeDiscrete(n_states)
        self.action_space = FakeDiscrete(n_actions)
        if start is not None:
            self.initial_state_distrib = np.array(start, dtype=float)


def test_from_gymnasium_states_after_the_end_are_terminal():
    # 0 -> 1 ends the episode; 2 is entered only from 1 (after the end), like
    # Taxi's passenger-at-destination states; 3 is entered from nowhere, like
    # CliffWalking's cliff cells, and stays non-terminal.
    table = {
        0: {0: [(1.0, 1, 1.0, True)]},
        1: {0: [(1.0, 2, 0.0, False)]},
        2: {0: [(1.0, 1, 0.0, False)]},
        3: {0: [(1.0, 0, -1.0, False)]},
    }
    mdp = rl.MDP.from_gymnasium(FakeEnv(table, 4, 1, start=[1, 0, 0, 0]), 0.9)
    np.testing.assert_array_equal(mdp.terminal, [False, True, True, False])
    np.testing.assert_array_equal(mdp.P[:, 0], np.eye(4)[[1, 1, 2, 0]])
    np.testing.assert_array_equal(mdp.R[:, 0], [1.0, 0.0, 0.0, -1.0])


# -- sparse storage and kernels, size limits, solvers, messages, from_gymnasium --------


def random_mrp_P(n, seed, density=0.3):
    """A seeded random row-stochastic (n, n) matrix with some zero entries."""
    rng = np.random.default_rng(seed)
    P = rng.random((n, n)) * (rng.random((n, n)) < density)
    P[np.arange(n), rng.integers(n, size=n)] += 0.5  # every row has an entry
    return P / P.sum(axis=1, keepdims=True)


def random_mdp(S, A, seed, terminal_last=True):
    """A seeded random dense MDP (the last state terminal) and its sparse twin."""
    rng = np.random.default_rng(seed)
    P = rng.random((S, A, S)) * (rng.random((S, A, S)) < 0.4)
    P[np.arange(S)[:, None], np.arange(A)[None, :], rng.integers(S, size=(S, A))] += 1
    R = rng.normal(size=(S, A))
    terminal = np.zeros(S, dtype=bool)
    if terminal_last:
        P[-1] = 0.0
        P[-1, :, -1] = 1.0
        R[-1] = 0.0
        terminal[-1] = True
    P /= P.sum(axis=2, keepdims=True)
    dense = rl.MDP(P, R, 0.9, terminal=terminal)
    twin = rl.MDP(sp.csr_array(P.reshape(S * A, S)), R, 0.9, terminal=terminal)
    return dense, twin


@pytest.fixture
def sparse_kernels(monkeypatch):
    """Make every model 'big': sparse products, and no dense view above 4 entries."""
    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
    monkeypatch.setattr(_storage, "DENSE_LIMIT", 4)


# --------------------------------------------------------------------------------
# Markov chains: sparse input is the same chain


def test_sparse_chain_samples_and_views_as_the_dense_one():
    P = np.array(STUDENT_P)
    dense = rl.MarkovChain(P, STUDENT_STATES)
    sparse = rl.MarkovChain(sp.csr_array(P), STUDENT_STATES)
    # The sparse draw is over the row's support: the same path for the same seed.
    for stop in (False, True):
        assert sparse.sample("C1", 60, seed=4, stop_at_absorbing=stop) == dense.sample(
            "C1", 60, seed=4, stop_at_absorbing=stop
        )
    assert not sparse.storage.has_dense  # sampling did not build the dense view
    np.testing.assert_array_equal(sparse.absorbing(), dense.absorbing())
    np.testing.assert_array_equal(sparse.P, P)
    assert_read_only(sparse.P)
    assert (sparse.P_csr != dense.P_csr).nnz == 0
    assert dense.P_csr.shape == (7, 7)
    np.testing.assert_array_equal(dense.P_csr.toarray(), P)
    for chain in (dense, sparse):
        for a in (chain.P_csr.data, chain.P_csr.indices, chain.P_csr.indptr):
            assert_read_only(a)


def test_sparse_chain_with_one_state_and_refused_shapes():
    chain = rl.MarkovChain(sp.csr_array([[1.0]]), ["only"])
    assert chain.sample("only", 2) == ["only"] * 3
    with pytest.raises(ValueError, match=r"P must be 2-dimensional, got shape \(2,\)"):
        rl.MarkovChain(sp.coo_array(np.array([0.5, 0.5])))
    with pytest.raises(ValueError, match=r"P is empty \(shape \(0, 0\)\)"):
        rl.MarkovChain(sp.csr_array((0, 0)))


def test_sparse_chain_absorbing_states_and_distribution():
    P = np.array([[0.5, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    chain = rl.MarkovChain(sp.csr_array(P), ["a", "b", "c"])
    np.testing.assert_array_equal(chain.absorbing(), [False, True, True])
    np.testing.assert_allclose(chain.distribution(2, "a"), [0.25, 0.75, 0.0])


def test_stationary_distributions_are_read_only():
    pi = rl.MarkovChain(SRI_P).stationary_distributions()
    assert pi.shape == (1, 3)
    assert_read_only(pi)
    assert_read_only(rl.MarkovChain(SRI_P).stationary_distribution())


@pytest.mark.parametrize("n", [12, 13])
def test_unknown_state_message_lists_at_most_12_states(n):
    chain = rl.MarkovChain(np.eye(n), [f"s{i}" for i in range(n)])
    with pytest.raises(ValueError) as err:
        chain.index("nowhere")
    shown = ", ".join(repr(f"s{i}") for i in range(12))
    tail = ", ..." if n > 12 else ""
    assert str(err.value) == f"unknown state 'nowhere'; the states are {shown}{tail}"


def test_unknown_start_hints_at_distributions_only_for_tuples():
    chain = rl.MarkovChain([[1.0, 0.0], [0.0, 1.0]], ["x", "y"])
    with pytest.raises(ValueError, match="must be a list or an array, not a tuple$"):
        chain.distribution(1, (0.5, 0.5))
    with pytest.raises(ValueError, match="unknown state 'z'") as err:
        chain.distribution(1, "z")
    assert "tuple" not in str(err.value)


# --------------------------------------------------------------------------------
# MRPs: the sparse kernels, the solvers, the convergence loop


def test_gamma_becomes_a_float_in_every_model():
    P = np.zeros((1, 1, 1))
    P[0, 0, 0] = 1.0
    for model in (
        rl.MRP([[1.0]], [0.0], 1),
        rl.MDP(P, [[0.0]], 1),
        rl.MRP([[1.0]], [0.0], np.float32(0.5)),
    ):
        assert type(model.gamma) is float


def test_a_sparse_mrp_solves_iterates_and_backs_up_as_the_dense_one(sparse_kernels):
    P, R = np.array(STUDENT_P), np.array(STUDENT_R)
    dense = rl.MRP(P, R, 0.9, STUDENT_STATES)  # 49 entries: stored sparse too
    sparse = rl.MRP(sp.csr_array(P), R, 0.9, STUDENT_STATES)
    expected = np.linalg.solve(np.eye(7) - 0.9 * P, R)
    V0 = np.linspace(-1.0, 1.0, 7)
    for mrp in (dense, sparse):
        assert not mrp.storage.dense_kernel
        np.testing.assert_allclose(mrp.values(), expected, atol=1e-12)
        got = mrp.values(method="iterate", theta=1e-12)
        np.testing.assert_allclose(got, expected, atol=1e-9)
        got = mrp.values(method="iterate", theta=1e-12, in_place=True)
        np.testing.assert_allclose(got, expected, atol=1e-9)
        np.testing.assert_allclose(mrp.backup(V0), R + 0.9 * P @ V0, atol=1e-14)
        # Exactly k sweeps, synchronous and Gauss-Seidel.
        V_sync, V_gs = V0.copy(), V0.copy()
        for _ in range(3):
            V_sync = R + 0.9 * P @ V_sync
            for s in range(7):
                V_gs[s] = R[s] + 0.9 * P[s] @ V_gs
        sync = list(itertools.islice(mrp.sweeps(V0), 3))[-1]
        gs = list(itertools.islice(mrp.sweeps(V0, in_place=True), 3))[-1]
        np.testing.assert_allclose(sync, V_sync, atol=1e-14)
        np.testing.assert_allclose(gs, V_gs, atol=1e-14)
        assert not mrp.storage.has_dense  # no dense array was built
        chain = mrp.chain
        assert chain.sample("C1", 30, seed=2) == rl.MarkovChain(
            P, STUDENT_STATES
        ).sample("C1", 30, seed=2)
        with pytest.raises(ValueError, match=r"use mrp\.P_csr"):
            mrp.P  # noqa: B018


def test_sparse_values_with_gamma_1_are_zero_on_the_absorbing_state(sparse_kernels):
    mrp = rl.MRP(sp.csr_array(np.array(STUDENT_P)), STUDENT_R, 1.0)
    P, R = np.array(STUDENT_P), np.array(STUDENT_R)
    V = np.zeros(7)
    V[:6] = np.linalg.solve(np.eye(6) - P[:6, :6], R[:6])
    np.testing.assert_allclose(mrp.values(), V, atol=1e-10)
    assert mrp.values()[6] == 0.0


def test_a_transient_zero_reward_state_with_gamma_1_keeps_its_value():
    # A earns nothing itself but leads to B, which earns 1 before the end Z.
    P = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]]
    mrp = rl.MRP(P, [0.0, 1.0, 0.0], 1.0, ["A", "B", "Z"])
    np.testing.assert_array_equal(mrp.values(), [1.0, 1.0, 0.0])


def test_exact_values_of_a_small_model_are_numpys_solve_bit_for_bit():
    P = random_mrp_P(40, seed=3)
    R = np.random.default_rng(4).normal(size=40)
    mrp = rl.MRP(P, R, 0.95)
    assert mrp.storage.dense_kernel
    np.testing.assert_array_equal(
        mrp.values(), np.linalg.solve(np.eye(40) - 0.95 * P, R)
    )


def test_exact_is_the_default_and_more_accurate_than_iterating():
    mrp = rl.MRP(random_mrp_P(20, seed=5), np.linspace(1, 2, 20), 0.99)
    exact = np.linalg.solve(np.eye(20) - 0.99 * mrp.P, mrp.R)
    np.testing.assert_allclose(mrp.values(), exact, rtol=0, atol=1e-12)
    iterated = mrp.values(method="iterate")  # default theta 1e-10
    assert 1e-12 < np.max(np.abs(iterated - exact)) < 1e-7


def test_exact_refuses_either_iterate_option():
    mrp = rl.MRP(SRI_P, [1.0, 2.0, 3.0], 0.5)
    for kwargs in ({"max_sweeps": 3}, {"in_place": True}):
        with pytest.raises(ValueError, match="apply to method='iterate'"):
            mrp.values(**kwargs)


def test_theta_is_a_strict_bound_on_the_last_change():
    # One state, R = 1, gamma = 1/2: V_k = 1, 1.5, 1.75, ...; changes 1, 0.5, 0.25.
    mrp = rl.MRP([[1.0]], [1.0], 0.5)
    np.testing.assert_array_equal(mrp.values(method="iterate", theta=0.5), [1.75])
    np.testing.assert_array_equal(mrp.values(method="iterate", theta=0.6), [1.5])


def test_iterations_count_the_sweeps():
    # value_iteration reports _converge's count: stop at the first change < theta.
    P = np.ones((1, 1, 1))
    mdp = rl.MDP(P, [[1.0]], 0.5)
    assert rl.dp.value_iteration(mdp, theta=0.5).iterations == 3
    assert rl.dp.value_iteration(mdp, max_sweeps=2).iterations == 2


def test_sweep_limit_can_be_lowered(monkeypatch):
    monkeypatch.setattr(models, "SWEEP_LIMIT", 5)
    mrp = rl.MRP([[1.0]], [1.0], 0.999)
    with pytest.raises(ValueError, match=r"in 5 sweeps"):
        mrp.values(method="iterate", theta=1e-12)
    # Converging on the last allowed sweep is not an error.
    one = rl.MRP([[1.0]], [1.0], 0.5)
    np.testing.assert_array_equal(one.values(method="iterate", theta=0.1), [1.9375])


def test_big_sparse_systems_use_bicgstab(monkeypatch):
    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
    monkeypatch.setattr(_storage, "DIRECT_SOLVE_LIMIT", 0)
    P = random_mrp_P(60, seed=7)
    R = np.random.default_rng(8).uniform(0.001, 0.01, size=60)  # |R| < 1
    mrp = rl.MRP(sp.csr_array(P), R, 0.95)
    np.testing.assert_allclose(
        mrp.values(), np.linalg.solve(np.eye(60) - 0.95 * P, R), rtol=1e-10, atol=0
    )
    # gamma = 1 with an absorbing state: solved on the other states.
    P[-1] = 0.0
    P[-1, -1] = 1.0
    R[-1] = 0.0
    mrp = rl.MRP(sp.csr_array(P), R, 1.0)
    V = np.zeros(60)
    V[:-1] = np.linalg.solve(np.eye(59) - P[:-1, :-1], R[:-1])
    np.testing.assert_allclose(mrp.values(), V, rtol=1e-9, atol=0)


def _spy_spsolve(monkeypatch):
    import scipy.sparse.linalg as spla

    calls = []
    real = spla.spsolve

    def spy(*args, **kwargs):
        calls.append(args[0].shape)
        return real(*args, **kwargs)

    monkeypatch.setattr(spla, "spsolve", spy)
    return calls


def test_direct_solve_up_to_the_limit_included(monkeypatch):
    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
    monkeypatch.setattr(_storage, "DIRECT_SOLVE_LIMIT", 3)
    calls = _spy_spsolve(monkeypatch)
    np.testing.assert_allclose(
        rl.MRP(SRI_P, [1.0, 1.0, 1.0], 0.5).values(), [2.0] * 3, atol=1e-12
    )
    assert calls == [(3, 3)]
    monkeypatch.setattr(_storage, "DIRECT_SOLVE_LIMIT", 2)
    rl.MRP(SRI_P, [1.0, 1.0, 1.0], 0.5).values()
    assert calls == [(3, 3)]  # BiCGSTAB above the limit


def test_the_direct_solve_limit_is_200000_states(monkeypatch):
    calls = _spy_spsolve(monkeypatch)
    for n, direct in ((200_000, True), (200_001, False)):
        mrp = rl.MRP(sp.identity(n, format="csr"), np.ones(n), 0.5)
        V = mrp.values()
        assert V.shape == (n,) and np.allclose(V, 2.0, rtol=1e-12)
        assert bool(calls) is direct
        calls.clear()


def test_a_bicgstab_that_fails_raises(monkeypatch):
    import scipy.sparse.linalg as spla

    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
    monkeypatch.setattr(_storage, "DIRECT_SOLVE_LIMIT", 0)
    monkeypatch.setattr(spla, "bicgstab", lambda A, b, **kw: (np.zeros_like(b), 7))
    with pytest.raises(ValueError, match=r"did not converge \(info=7\)"):
        rl.MRP(SRI_P, [1.0, 1.0, 1.0], 0.5).values()


# --------------------------------------------------------------------------------
# Storage limits


def test_dense_limit_is_inclusive(monkeypatch):
    monkeypatch.setattr(_storage, "DENSE_LIMIT", 9)
    kept = rl.MarkovChain(SRI_P)  # 9 entries: kept dense, no CSR copy
    assert kept.storage.has_dense and not kept.storage.has_csr
    built = rl.MarkovChain(sp.csr_array(np.array(SRI_P)))
    np.testing.assert_array_equal(built.P, SRI_P)  # 9 entries: the view exists
    assert_read_only(built.P)
    monkeypatch.setattr(_storage, "DENSE_LIMIT", 8)
    with pytest.raises(ValueError, match=r"P would be a dense array of shape \(3, 3\)"):
        rl.MarkovChain(sp.csr_array(np.array(SRI_P))).P  # noqa: B018


def test_dense_input_above_the_limit_is_stored_sparse(monkeypatch):
    dense, _ = random_mdp(5, 3, seed=1)  # built before the limit is lowered
    reference = dense.P_sa.copy()
    monkeypatch.setattr(_storage, "DENSE_LIMIT", 4)
    chain = rl.MarkovChain(np.array(STUDENT_P), STUDENT_STATES)
    assert not chain.storage.has_dense
    np.testing.assert_array_equal(chain.P_csr.toarray(), STUDENT_P)
    np.testing.assert_array_equal(chain.absorbing(), np.eye(7)[6])
    mdp = rl.MDP(np.asarray(reference.toarray()).reshape(5, 3, 5), dense.R, 0.9)
    assert not mdp.storage.has_dense
    assert mdp.P_sa.shape == (15, 5)
    assert (mdp.P_sa != reference).nnz == 0
    with pytest.raises(ValueError, match=r"use mdp\.P_sa"):
        mdp.P  # noqa: B018


def test_dense_kernel_limit_is_inclusive_and_50000(monkeypatch):
    def one_state(n_actions):
        return rl.MDP(
            sp.csr_array(np.ones((n_actions, 1))), np.zeros((1, n_actions)), 0.5
        )

    assert one_state(50_000).storage.dense_kernel
    assert not one_state(50_001).storage.dense_kernel
    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 3)
    assert one_state(3).storage.dense_kernel and not one_state(4).storage.dense_kernel


def test_small_dense_models_use_dense_products_only():
    # q_from_v, backups, sweeps and the policy MRP never build the CSR arrays.
    dense, _ = random_mdp(6, 3, seed=2)
    mdp = rl.MDP(dense.P, dense.R, 0.9, terminal=dense.terminal)
    Q = rl.q_from_v(mdp, np.arange(6.0))
    np.testing.assert_array_equal(Q, mdp.R + 0.9 * (mdp.P @ np.arange(6.0)))
    mrp = mdp.mrp(rl.uniform_policy(mdp))
    assert mrp.storage.has_dense
    mrp.backup(np.ones(6))
    for in_place in (False, True):
        next(mrp.sweeps(in_place=in_place))
    assert not mdp.storage.has_csr and not mrp.storage.has_csr
    chain = rl.MRP(SRI_P, [0.0, 1.0, 2.0], 0.5).chain
    assert chain.storage.has_dense


def test_csr_index_dtype_is_int32_while_it_fits():
    build = _storage.CSR.build
    empty = (np.zeros(2, dtype=np.int64), np.zeros(0, np.int64), np.zeros(0))
    assert build(*empty, (1, 2**31 - 2)).indices.dtype == np.int32
    assert build(*empty, (1, 2**31 - 1)).indices.dtype == np.int64
    assert build(*empty, (1, 2**31 + 5)).indptr.dtype == np.int64
    m = build([0, 1, 2], [1, 0], [0.5, 2.0], (2, 3))
    assert m.shape == (2, 3) and type(m.shape[0]) is int
    np.testing.assert_array_equal(m.dense(), [[0, 0.5, 0], [2.0, 0, 0]])


# --------------------------------------------------------------------------------
# MDPs: sparse kernels and policies


def test_sparse_mdp_policies_and_q_agree_with_the_dense_model(monkeypatch):
    dense_ref, _ = random_mdp(7, 3, seed=11)
    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
    monkeypatch.setattr(_storage, "DENSE_LIMIT", 4)
    sparse_ref = rl.MDP(dense_ref.P_sa, dense_ref.R, 0.9, terminal=dense_ref.terminal)
    V = np.linspace(-2.0, 3.0, 7)
    # Computed with the dense formulas on the reference model.
    P, R = dense_ref.P, dense_ref.R
    Q = R + 0.9 * (P @ V)
    rng = np.random.default_rng(12)
    stochastic = rng.random((7, 3))
    stochastic /= stochastic.sum(axis=1, keepdims=True)
    deterministic = np.eye(3)[[2, 0, 1, 1, 0, 2, 0]]
    for pi in (stochastic, deterministic):
        P_pi = np.einsum("sa,sat->st", pi, P)
        R_pi = np.einsum("sa,sa->s", pi, R)
        mrp = sparse_ref.mrp(pi)
        np.testing.assert_allclose(mrp.P_csr.toarray(), P_pi, atol=1e-15)
        np.testing.assert_allclose(mrp.R, R_pi, atol=1e-15)
        np.testing.assert_allclose(
            mrp.values(), np.linalg.solve(np.eye(7) - 0.9 * P_pi, R_pi), atol=1e-10
        )
    np.testing.assert_allclose(rl.q_from_v(sparse_ref, V), Q, atol=1e-14)
    assert not sparse_ref.storage.has_dense
    with pytest.raises(ValueError, match=r"use mdp\.P_sa"):
        sparse_ref.P  # noqa: B018


def test_sparse_value_iteration_agrees_with_dense(monkeypatch):
    dense, sparse = random_mdp(8, 3, seed=21)
    expected = rl.dp.value_iteration(dense, theta=1e-12)
    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
    got = rl.dp.value_iteration(sparse, theta=1e-12)
    np.testing.assert_allclose(got.V, expected.V, atol=1e-10)
    np.testing.assert_array_equal(got.policy, expected.policy)
    got = rl.dp.policy_iteration(sparse)
    np.testing.assert_allclose(got.V, expected.V, atol=1e-9)


def test_an_empty_last_row_is_kept_in_the_sparse_form(monkeypatch):
    # The last state's last action is unavailable: its row of P_sa is empty.
    P = np.zeros((2, 2, 2))
    P[0, 0, 1] = P[0, 1, 0] = 1.0
    P[1, 0, 1] = 1.0
    allowed = np.array([[True, True], [True, False]])
    r = np.zeros((2, 2, 2))
    r[0, 0, 1], r[0, 1, 0] = 2.0, -1.0
    mdp = rl.MDP(P, r, 0.5, allowed=allowed, terminal=[False, True])
    np.testing.assert_array_equal(mdp.R, [[2.0, -1.0], [0.0, 0.0]])
    assert_read_only(mdp.R)
    assert mdp.P_sa.shape == (4, 2)
    np.testing.assert_array_equal(mdp.P_sa.toarray(), P.reshape(4, 2))
    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
    Q = rl.q_from_v(mdp, [1.0, 0.0])
    np.testing.assert_array_equal(Q, [[2.0, -0.5], [0.0, -np.inf]])
    sparse = rl.MDP(
        sp.csr_array(P.reshape(4, 2)),
        sp.csr_array(r.reshape(4, 2)),
        0.5,
        allowed=allowed,
        terminal=[False, True],
    )
    np.testing.assert_array_equal(sparse.R, mdp.R)
    assert_read_only(sparse.R)


def test_one_state_sparse_mdps():
    for P in (sp.csr_array(np.ones((2, 1))), [sp.csr_array([[1.0]])] * 2):
        mdp = rl.MDP(P, np.zeros((1, 2)), 0.5)
        assert (mdp.n_states, mdp.n_actions) == (1, 2)
        np.testing.assert_array_equal(mdp.P, np.ones((1, 2, 1)))


def test_refused_sparse_mdp_inputs_name_the_problem():
    with pytest.raises(ValueError, match=r"a sparse P must have shape \(S\*A, S\)"):
        rl.MDP(sp.csr_array((0, 0)), np.zeros((0, 0)), 0.5)
    with pytest.raises(ValueError, match=r"a sparse P must have shape \(S\*A, S\)"):
        rl.MDP(sp.coo_array(np.ones(2)), np.zeros((1, 2)), 0.5)
    with pytest.raises(ValueError, match=r"must be square \(S, S\), got \(0, 0\)"):
        rl.MDP([sp.csr_array((0, 0))], np.zeros((0, 1)), 0.5)
    with pytest.raises(TypeError, match="P must hold real numbers"):
        rl.MDP(sp.csr_array(np.ones((2, 1), dtype=bool)), np.zeros((1, 2)), 0.5)
    with pytest.raises(ValueError, match=r"R must have shape \(2, 1\), got \(3, 1\)"):
        rl.MDP(sp.csr_array(np.ones((2, 1))), sp.csr_array(np.ones((3, 1))), 0.5)


def test_disallowed_actions_and_terminal_states_are_checked():
    P = np.zeros((2, 2, 2))
    P[0, 0, 1] = 1.0
    P[1, 0, 1] = 1.0
    allowed = np.array([[True, False], [True, False]])
    # A disallowed action with a reward of exactly 1 but no transitions.
    with pytest.raises(ValueError, match="action 1 is not allowed in state 0"):
        rl.MDP(P, [[0.0, 1.0], [0.0, 0.0]], 0.5, allowed=allowed)
    # A disallowed action with transitions but no reward.
    Q = P.copy()
    Q[1, 1, 0] = 1.0
    with pytest.raises(ValueError, match="action 1 is not allowed in state 1"):
        rl.MDP(Q, np.zeros((2, 2)), 0.5, allowed=allowed)
    # A terminal state that leaves itself with zero reward is not absorbing.
    Q = P.copy()
    Q[1, 0] = [1.0, 0.0]
    with pytest.raises(ValueError, match="terminal state 1 must be absorbing"):
        rl.MDP(Q, np.zeros((2, 2)), 0.5, allowed=allowed, terminal=[False, True])
    mdp = rl.MDP(P, np.zeros((2, 2)), 0.5, allowed=allowed, terminal=[False, True])
    np.testing.assert_array_equal(mdp.terminal, [False, True])


def test_csr_matvec_fallback_without_scipys_private_module(monkeypatch):
    monkeypatch.setattr(_storage, "_MATVEC", [])
    monkeypatch.setitem(sys.modules, "scipy.sparse._sparsetools", None)
    m = _storage.CSR.from_dense(np.array([[0.0, 2.0], [1.0, 3.0], [0.0, 0.0]]))
    np.testing.assert_array_equal(m.matvec(np.array([1.0, 10.0])), [20.0, 31.0, 0.0])
    y = np.full(3, 5.0)
    np.testing.assert_array_equal(m.matvec(np.array([1.0, 10.0]), out=y), [20, 31, 0])
    np.testing.assert_array_equal(m.accumulate(np.array([1.0, 0.0]), y), [20, 32, 0])


# --------------------------------------------------------------------------------
# MDP.from_gymnasium: which states are terminal, and the checks of the table


def test_from_gymnasium_liveness_decides_terminal_states():
    # 0 (start) -> 2 (-1) -> 1 (+1, ends the episode); 1's row goes back to 2 but is
    # never used. 3 is never entered; it steps into 1 without ending, which is not
    # an inconsistency since no episode reaches 3. The zero-probability outcomes
    # (into 1 without ending, into 3 ending) neither count as edges nor as ends.
    table = {
        0: {0: [(1.0, 2, -1.0, False), (0.0, 1, 0.0, False), (0.0, 3, 0.0, True)]},
        1: {0: [(1.0, 2, 0.0, False)]},
        2: {0: [(1.0, 1, 1.0, True)]},
        3: {0: [(1.0, 1, 5.0, False)]},
    }
    for start in ([1.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.5, 0.0]):
        mdp = rl.MDP.from_gymnasium(FakeEnv(table, 4, 1, start=start), 0.9)
        np.testing.assert_array_equal(mdp.terminal, [False, True, False, False])
        np.testing.assert_array_equal(mdp.P[:, 0], np.eye(4)[[2, 1, 1, 1]])
        np.testing.assert_array_equal(mdp.R[:, 0], [-1.0, 0.0, 1.0, 5.0])


def test_from_gymnasium_start_distribution_must_fit():
    table = {0: {0: [(1.0, 1, 0.0, True)]}, 1: {0: [(1.0, 1, 0.0, True)]}}
    with pytest.raises(
        ValueError,
        match=r"^env\.unwrapped\.initial_state_distrib must have shape \(2,\), got \(3",
    ):
        rl.MDP.from_gymnasium(FakeEnv(table, 2, 1, start=[1.0, 0.0, 0.0]), 0.9)


@pytest.mark.parametrize(
    ("outcome", "error", "match"),
    [
        ("abcd", ValueError, r"has 'abcd'; expected tuples \(p, s', r, terminated\)"),
        ((math.inf, 0, 0.0, False), TypeError, "probability p must be a finite"),
        ((1.0, 0, -math.inf, False), TypeError, "reward r must be a finite"),
        ((1.0, True, 0.0, False), ValueError, r"with 0 <= s' < 2"),
        ((1.0, 2, 0.0, False), ValueError, r"with 0 <= s' < 2"),
        ((1.0, -1, 0.0, False), ValueError, r"with 0 <= s' < 2"),
    ],
)
def test_from_gymnasium_refuses_bad_outcomes(outcome, error, match):
    table = {0: {0: [outcome]}, 1: {0: [(1.0, 1, 0.0, False)]}}
    with pytest.raises(error, match=match):
        rl.MDP.from_gymnasium(FakeEnv(table, 2, 1), 0.9)


def test_csr_transpose_and_row_selection_of_a_rectangular_matrix():
    # dp transposes the (S*A, S) matrix of an MDP: not only square ones.
    M = np.array([[0.0, 2.0, 0.0], [1.0, 0.0, 3.0], [0.0, 0.0, 0.0], [4.0, 5.0, 0.0]])
    m = _storage.CSR.from_dense(M)
    t = m.transpose()
    assert t.shape == (3, 4)
    np.testing.assert_array_equal(t.dense(), M.T)
    picked = m.select_rows(np.array([3, 1, 1, 2, 0]))
    assert picked.shape == (5, 3)
    np.testing.assert_array_equal(picked.dense(), M[[3, 1, 1, 2, 0]])
    np.testing.assert_array_equal(m.diagonal(), [0.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(m.diagonal(2), [0.0, 1.0, 0.0, 5.0])
    np.testing.assert_array_equal(m.row_sums(), [2.0, 4.0, 0.0, 9.0])


def test_from_gymnasium_without_a_start_distribution_starts_anywhere_alive():
    # No initial_state_distrib: every state that does not end an episode is a
    # possible start, so 2 stays non-terminal, and 3 (now a start) stepping into
    # the end state 1 without ending is an inconsistency.
    table = {
        0: {0: [(1.0, 2, -1.0, False)]},
        1: {0: [(1.0, 2, 0.0, False)]},
        2: {0: [(1.0, 1, 1.0, True)]},
    }
    mdp = rl.MDP.from_gymnasium(FakeEnv(table, 3, 1), 0.9)
    np.testing.assert_array_equal(mdp.terminal, [False, True, False])
    table[3] = {0: [(1.0, 1, 5.0, False)]}
    with pytest.raises(ValueError, match=r"state 1 ends the episode .* \(s=3, a=0\)"):
        rl.MDP.from_gymnasium(FakeEnv(table, 4, 1), 0.9)


def test_several_closed_classes_are_listed_in_the_message():
    chain = rl.MarkovChain(np.eye(3)[[0, 0, 2]], ["A", "B", "C"])
    with pytest.raises(ValueError, match=r"states \(\('A',\); \('C',\)\); "):
        chain.stationary_distribution()


def test_bad_value_vectors_are_named_V():
    mrp = rl.MRP(SRI_P, [1.0, 2.0, 3.0], 0.5)
    with pytest.raises(ValueError, match=r"^V must have shape \(3,\), got \(2,\)"):
        mrp.backup([1.0, 2.0])
    with pytest.raises(ValueError, match=r"^V must have shape \(3,\), got \(2,\)"):
        next(mrp.sweeps([1.0, 2.0]))


def test_per_action_sparse_matrices_with_three_actions():
    P = np.zeros((2, 3, 2))
    P[:, 0, 0] = P[:, 1, 1] = 1.0
    P[:, 2] = [0.25, 0.75]
    mdp = rl.MDP([sp.csr_array(P[:, a]) for a in range(3)], np.zeros((2, 3)), 0.5)
    np.testing.assert_array_equal(mdp.P, P)
    with pytest.raises(TypeError, match="^P must hold real numbers"):
        rl.MDP([sp.csr_array(np.eye(2, dtype=bool))] * 2, np.zeros((2, 2)), 0.5)


def test_mrp_states_are_looked_up_by_label():
    mrp = rl.MRP(STUDENT_P, STUDENT_R, 0.9, STUDENT_STATES)
    assert mrp.index("Pub") == 4
    with pytest.raises(ValueError, match="unknown state 'Bar'"):
        mrp.index("Bar")
