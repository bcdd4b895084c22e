"""MarkovChain, MRP and MDP: behaviour on small models built inline."""

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl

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
