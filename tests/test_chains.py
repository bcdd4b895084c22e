"""rlnotes.mdp.chains and the MarkovChain structure methods.

The reference cases are QuantEcon.py's own Markov-chain tests
(quantecon/markov/tests/test_core.py and test_gth_solve.py): the same matrices and the
same expected classes, periods and stationary distributions, written here afresh.
"""

import itertools
import math

import numpy as np
import pytest
from scipy import sparse

import rlnotes as rl
from rlnotes import chains

#: The structure functions that take a transition matrix P.
STRUCTURE = [getattr(chains, name) for name in chains.STRUCTURE]


def kmr_sequential(N, p, epsilon):
    """QuantEcon's KMR chain (Kandori-Mailath-Rob, sequential moves).

    State n = number of the N players playing action 1; one player revises per step,
    best-responding to the others (action 1 is the best response when more than a
    share p of the others play it) except with probability epsilon, when it picks an
    action at random. Irreducible for epsilon > 0, but nearly reducible: a second
    eigenvalue close to 1, the test of a stationary solver's accuracy.
    """
    P = np.zeros((N + 1, N + 1))
    P[0, 0], P[0, 1] = 1 - epsilon / 2, epsilon / 2
    for n in range(1, N):
        down = (n - 1) / (N - 1)
        up = n / (N - 1)
        P[n, n - 1] = (n / N) * (
            epsilon / 2 + (1 - epsilon) * ((down < p) + (down == p) / 2)
        )
        P[n, n + 1] = ((N - n) / N) * (
            epsilon / 2 + (1 - epsilon) * ((up > p) + (up == p) / 2)
        )
        P[n, n] = 1 - P[n, n - 1] - P[n, n + 1]
    P[N, N - 1], P[N, N] = epsilon / 2, 1 - epsilon / 2
    return P


# Two recurrent classes {0, 1} (period 2) and {3, 4, 5} (period 3); 2 is transient.
Q = np.zeros((6, 6))
Q[0, 1] = Q[1, 0] = 1.0
Q[2, [0, 3]] = 0.5
Q[3, 4] = Q[4, 5] = Q[5, 3] = 1.0

# QuantEcon's test_markovchain_pmatrices cases: (P, stationary distributions,
# communication classes, recurrent classes, irreducible, period).
CASES = {
    "two-state": (
        [[0.4, 0.6], [0.2, 0.8]],
        [[0.25, 0.75]],
        [[0, 1]],
        [[0, 1]],
        True,
        1,
    ),
    "flip": ([[0, 1], [1, 0]], [[0.5, 0.5]], [[0, 1]], [[0, 1]], True, 2),
    "identity": (np.eye(2), [[1, 0], [0, 1]], [[0], [1]], [[0], [1]], False, 1),
    "transient-last": ([[1, 0], [1, 0]], [[1, 0]], [[0], [1]], [[0]], False, 1),
    "two-periodic-classes": (
        Q,
        [[1 / 2, 1 / 2, 0, 0, 0, 0], [0, 0, 0, 1 / 3, 1 / 3, 1 / 3]],
        [[0, 1], [2], [3, 4, 5]],
        [[0, 1], [3, 4, 5]],
        False,
        6,
    ),
}


def as_lists(classes):
    return [list(map(int, c)) for c in classes]


@pytest.mark.parametrize("fmt", ["dense", "csr"])
@pytest.mark.parametrize("name", CASES)
def test_quantecon_cases(name, fmt):
    P, dists, comm, rec, irreducible, d = CASES[name]
    M = sparse.csr_matrix(np.array(P, dtype=float)) if fmt == "csr" else P
    assert as_lists(chains.communication_classes(M)) == comm
    assert as_lists(chains.recurrent_classes(M)) == rec
    assert chains.is_irreducible(M) is irreducible
    assert chains.period(M) == d
    assert chains.is_aperiodic(M) is (d == 1)
    np.testing.assert_allclose(chains.stationary_distributions(M), dists, atol=1e-15)


@pytest.mark.parametrize("name", CASES)
def test_quantecon_cases_through_markov_chain(name):
    P, dists, comm, rec, irreducible, d = CASES[name]
    labels = [f"s{i}" for i in range(len(P))]
    chain = rl.MarkovChain(P, labels)
    assert chain.communication_classes() == [tuple(labels[i] for i in c) for c in comm]
    assert chain.recurrent_classes() == [tuple(labels[i] for i in c) for c in rec]
    assert chain.is_irreducible is irreducible
    assert chain.period == d
    assert chain.is_aperiodic is (d == 1)
    pi = chain.stationary_distributions()
    np.testing.assert_allclose(pi, dists, atol=1e-15)
    assert not pi.flags.writeable
    if len(dists) == 1:
        np.testing.assert_allclose(chain.stationary_distribution(), dists[0])
    else:
        with pytest.raises(ValueError, match="not unique.*more than one closed class"):
            chain.stationary_distribution()


def test_class_periods_give_zero_for_a_class_without_cycles():
    assert chains.class_periods(Q) == [2, 0, 3]
    # A self-loop is a cycle of length 1.
    assert chains.class_periods([[0.5, 0.5], [0.0, 1.0]]) == [1, 1]
    assert chains.class_periods([[0.0, 1.0], [0.0, 1.0]]) == [0, 1]


def test_the_chain_period_is_the_lcm_over_recurrent_classes_only():
    # A transient 2-cycle {0, 1} feeding an aperiodic absorbing state 2.
    P = [[0.0, 0.9, 0.1], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    assert chains.class_periods(P) == [2, 1]
    assert chains.period(P) == 1


def test_quantecon_labelled_reducible_and_periodic_chains():
    labels = ["a", "b", "c"]
    reducible = rl.MarkovChain([[1, 0, 0], [1, 0, 0], [0, 0, 1]], labels)
    assert reducible.communication_classes() == [("a",), ("b",), ("c",)]
    assert reducible.recurrent_classes() == [("a",), ("c",)]
    assert reducible.period == 1
    periodic = rl.MarkovChain([[0, 1, 0], [0, 0, 1], [1, 0, 0]], labels)
    assert periodic.communication_classes() == [("a", "b", "c")]
    assert periodic.recurrent_classes() == [("a", "b", "c")]
    assert periodic.period == 3
    assert not periodic.is_aperiodic
    np.testing.assert_allclose(periodic.stationary_distribution(), [1 / 3] * 3)


def test_quantecon_stationary_distributions_with_labels():
    chain = rl.MarkovChain([[0.4, 0.6, 0], [0.2, 0.8, 0], [0, 0, 1]], ["a", "b", "c"])
    np.testing.assert_allclose(
        chain.stationary_distributions(), [[0.25, 0.75, 0], [0, 0, 1]], atol=1e-15
    )


# --------------------------------------------------------------------------------
# KMR: irreducible but nearly reducible


@pytest.mark.parametrize(("N", "epsilon"), [(27, 1e-2), (3, 1e-14)])
def test_gth_on_kmr(N, epsilon):
    P = kmr_sequential(N, 1 / 3, epsilon)
    x = chains.gth_solve(P)
    assert x.sum() == pytest.approx(1.0, abs=1e-15)
    assert np.all(x >= -1e-15)
    np.testing.assert_allclose(x @ P, x, atol=1e-15)


def test_kmr_stationary_distribution_is_unique():
    # Issue 8: the old lstsq-rank test raised "not unique" here (smallest singular
    # value 6.8e-16), though the chain is irreducible.
    chain = rl.MarkovChain(kmr_sequential(27, 1 / 3, 1e-2))
    assert chain.is_irreducible
    assert chain.is_aperiodic
    pi = chain.stationary_distribution()
    assert pi.shape == (28,)
    assert pi.sum() == pytest.approx(1.0, abs=1e-14)
    assert np.all(pi > 0)
    np.testing.assert_allclose(pi @ chain.P, pi, atol=1e-15)
    np.testing.assert_array_equal(chain.stationary_distributions(), [pi])
    # Mass concentrates on "everyone plays action 1" (state N), the stochastically
    # stable state for p < 1/2.
    assert np.argmax(pi) == 27


def test_kmr_detailed_balance():
    # A birth-death chain is reversible: pi[n] P[n, n+1] = pi[n+1] P[n+1, n]. Since
    # the entries span many orders of magnitude, check it with relative accuracy.
    P = kmr_sequential(27, 1 / 3, 1e-2)
    pi = chains.gth_solve(P)
    n = np.arange(27)
    np.testing.assert_allclose(pi[n] * P[n, n + 1], pi[n + 1] * P[n + 1, n], rtol=1e-12)


# --------------------------------------------------------------------------------
# gth_solve (QuantEcon's test_gth_solve cases)


def test_gth_known_solutions():
    np.testing.assert_allclose(
        chains.gth_solve([[0.4, 0.6], [0.2, 0.8]]), [0.25, 0.75], atol=1e-15
    )
    # Reducible: the distribution of the class containing state 0.
    np.testing.assert_array_equal(chains.gth_solve(np.eye(2)), [1.0, 0.0])
    # A generator matrix (continuous time): x A = 0.
    np.testing.assert_allclose(
        chains.gth_solve([[-3, 3], [4, -4]]), [4 / 7, 3 / 7], atol=1e-15
    )
    np.testing.assert_array_equal(chains.gth_solve([[1]]), [1.0])


def test_gth_memory_order_and_integer_input():
    for order in "CF":
        P = np.array([[0.5, 0.5], [0.0, 1.0]], order=order)
        np.testing.assert_array_equal(chains.gth_solve(P), [0.0, 1.0])
    A = np.array([[0, 1], [0, 1]])
    np.testing.assert_array_equal(chains.gth_solve(A), [0.0, 1.0])
    np.testing.assert_array_equal(A, [[0, 1], [0, 1]])  # input untouched


def test_gth_does_not_modify_its_input():
    P = kmr_sequential(5, 1 / 3, 0.1)
    before = P.copy()
    chains.gth_solve(P)
    np.testing.assert_array_equal(P, before)


def test_gth_accepts_sparse():
    P = kmr_sequential(10, 1 / 3, 0.05)
    np.testing.assert_array_equal(
        chains.gth_solve(sparse.csr_matrix(P)), chains.gth_solve(P)
    )


def test_gth_rejects_bad_shapes():
    with pytest.raises(ValueError, match="2-dimensional"):
        chains.gth_solve(np.array([0.4, 0.6]))
    with pytest.raises(ValueError, match="square"):
        chains.gth_solve(np.array([[0.4, 0.6]]))
    with pytest.raises(ValueError, match="square"):
        chains.gth_solve(sparse.csr_matrix(np.array([[0.4, 0.6]])))


def test_gth_matches_a_dense_solve_on_random_chains():
    rng = np.random.default_rng(0)
    for n in (1, 2, 5, 12):
        P = rng.random((n, n)) + 0.01
        P /= P.sum(axis=1, keepdims=True)
        A = np.vstack([P.T - np.eye(n), np.ones(n)])
        expected = np.linalg.lstsq(A, np.r_[np.zeros(n), 1.0], rcond=None)[0]
        np.testing.assert_allclose(chains.gth_solve(P), expected, atol=1e-12)


# --------------------------------------------------------------------------------
# Against brute force on random sparse chains


def reach(P):
    """Reflexive-transitive closure of the graph of P (R[i, j]: j reachable)."""
    n = len(P)
    R = np.eye(n, dtype=bool) | (np.asarray(P) > 0)
    for _ in range(n):
        R = R | ((R.astype(int) @ R.astype(int)) > 0)
    return R


def brute_classes(P):
    R = reach(P)
    C = R & R.T
    classes = sorted({tuple(np.flatnonzero(C[i])) for i in range(len(P))})
    closed = [
        c
        for c in classes
        if not R[list(c)][:, [j for j in range(len(P)) if j not in c]].any()
    ]
    return [list(c) for c in classes], [list(c) for c in closed]


def brute_periods(P, classes):
    """Per class, the gcd of the lengths n <= 2|S|^2 of closed walks through its first
    state."""
    A = (np.asarray(P) > 0).astype(int)
    M, g = np.eye(len(P), dtype=int), [0] * len(classes)
    for n in range(1, 2 * len(P) ** 2 + 1):
        M = ((M @ A) > 0).astype(int)
        for k, c in enumerate(classes):
            if M[c[0], c[0]]:
                g[k] = math.gcd(g[k], n)
    return g


def random_chain(rng, n):
    P = np.zeros((n, n))
    for s in range(n):
        k = rng.integers(1, min(n, 2) + 1)
        P[s, rng.choice(n, size=k, replace=False)] = rng.random(k) + 0.1
    return P / P.sum(axis=1, keepdims=True)


def test_classes_and_periods_match_brute_force():
    rng = np.random.default_rng(1)
    seen_periods = set()
    for n, _ in itertools.product(range(1, 8), range(15)):
        P = random_chain(rng, n)
        comm, rec = brute_classes(P)
        assert as_lists(chains.communication_classes(P)) == comm
        assert as_lists(chains.recurrent_classes(P)) == rec
        periods = brute_periods(P, comm)
        assert chains.class_periods(P) == periods
        d = math.lcm(*(p for c, p in zip(comm, periods, strict=True) if c in rec))
        assert chains.period(P) == d
        seen_periods.update(periods)
        pi = chains.stationary_distributions(P)
        assert len(pi) == len(rec)
        np.testing.assert_allclose(pi @ P, pi, atol=1e-12)
        np.testing.assert_allclose(pi.sum(axis=1), 1.0)
        for row, c in zip(pi, rec, strict=True):
            assert set(np.flatnonzero(row)) == set(c)  # positive on its class only
    assert {0, 1, 2, 3} <= seen_periods  # the random cases exercise periodic classes


# --------------------------------------------------------------------------------
# The book's chains


def test_sleep_run_icecream_structure():
    chain = rl.examples.sleep_run_icecream()
    assert chain.communication_classes() == [("Sleep", "Run", "Ice Cream")]
    assert chain.recurrent_classes() == [("Sleep", "Run", "Ice Cream")]
    assert chain.is_irreducible and chain.is_aperiodic and chain.period == 1
    pi = chain.stationary_distribution()
    np.testing.assert_allclose(pi @ chain.P, pi, atol=1e-15)
    np.testing.assert_allclose(chain.distribution(200, "Run"), pi, atol=1e-14)


def test_student_chain_structure():
    chain = rl.examples.student_chain()
    assert chain.communication_classes() == [
        ("C1", "C2", "C3", "Pub", "FB"),
        ("Pass",),
        ("Sleep",),
    ]
    assert chain.recurrent_classes() == [("Sleep",)]
    assert not chain.is_irreducible
    assert chain.period == 1
    assert chains.class_periods(chain.P) == [1, 0, 1]
    np.testing.assert_array_equal(chain.stationary_distribution(), np.eye(7)[6])


# --------------------------------------------------------------------------------
# Bad input


@pytest.mark.parametrize("fn", STRUCTURE, ids=lambda f: f.__name__)
def test_bad_matrices_are_refused(fn):
    with pytest.raises(ValueError, match="negative"):
        fn([[1.2, -0.2], [0.0, 1.0]])
    with pytest.raises(ValueError, match="negative"):
        fn(sparse.csr_matrix(np.array([[1.2, -0.2], [0.0, 1.0]])))
    with pytest.raises(ValueError, match="square"):
        fn([[0.5, 0.5]])
    with pytest.raises(ValueError, match="2-dimensional"):
        fn([0.5, 0.5])
    with pytest.raises(ValueError, match="NaN"):
        fn([[np.nan, 1.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match="NaN"):
        fn(sparse.csr_matrix(np.array([[np.nan, 1.0], [0.0, 1.0]])))
    with pytest.raises(TypeError, match="numbers"):
        fn("P")


def test_stationary_distributions_needs_stochastic_rows():
    with pytest.raises(ValueError, match=r"P row 1 sums to 0\.9, not 1"):
        chains.stationary_distributions([[1.0, 0.0], [0.5, 0.4]])
    with pytest.raises(ValueError, match=r"P row 0 sums to 1\.1, not 1"):
        chains.stationary_distributions(sparse.csr_matrix([[0.6, 0.5], [0.5, 0.5]]))


# -- P checked as a transition matrix; sparse input; GTH on a reducible matrix ---------


@pytest.mark.parametrize("f", STRUCTURE, ids=lambda f: f.__name__)
def test_structure_checks_p_as_a_transition_matrix(f):
    """The structure of a non-stochastic or non-real P is not computed: each
    function names P and the bad row or the dtype."""
    with pytest.raises(ValueError, match=r"^P row 0 sums to 0\.7, not 1"):
        f([[0.5, 0.2], [0.0, 1.0]])
    with pytest.raises(ValueError, match=r"^P row 1 sums to 2, not 1"):
        f(sparse.csr_array(np.array([[0.0, 1.0], [1.0, 1.0]])))
    with pytest.raises(ValueError, match=r"^P row 1 has a negative probability -0\.5"):
        f(sparse.csr_array(np.array([[1.0, 0.0], [1.5, -0.5]])))
    with pytest.raises(TypeError, match=r"^P must hold real numbers.*complex128"):
        f(sparse.csr_array(np.eye(2)).astype(complex))
    with pytest.raises(TypeError, match=r"^P must hold real numbers.*bool"):
        f(sparse.csr_array(np.eye(2)).astype(bool))
    with pytest.raises(
        TypeError, match="^P must be an array of real numbers, got complex"
    ):
        f(np.eye(2) + 0j)
    with pytest.raises(ValueError, match=r"^P must be a non-empty square matrix"):
        f([[0.5, 0.5]])
    with pytest.raises(ValueError, match=r"^P must be a non-empty square matrix"):
        f(sparse.csr_array((0, 0)))


# Two closed classes {0, 1} (period 2) and {3} (a self-loop); 2 is transient.
REDUCIBLE = np.array(
    [
        [0.0, 1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
        [0.25, 0.0, 0.25, 0.5],
        [0.0, 0.0, 0.0, 1.0],
    ]
)


@pytest.mark.parametrize("f", STRUCTURE, ids=lambda f: f.__name__)
def test_sparse_input_gives_the_dense_result(f):
    """The same chain stored sparse, with a duplicate entry and explicit zeros."""
    # (row, column, value); Q[2, 3] = 0.5 stored as 0.25 twice.
    entries = [(0, 1, 1.0), (1, 0, 1.0), (2, 0, 0.25), (2, 2, 0.25), (2, 3, 0.25)]
    entries += [(2, 3, 0.25), (3, 3, 1.0), (0, 2, 0.0), (1, 3, 0.0)]
    rows, cols, data = zip(*entries, strict=True)
    S = sparse.coo_array((data, (rows, cols)), shape=REDUCIBLE.shape)
    dense, sparse_result = f(REDUCIBLE), f(S)
    if isinstance(dense, list) and dense and isinstance(dense[0], np.ndarray):
        assert as_lists(sparse_result) == as_lists(dense)
    else:
        np.testing.assert_array_equal(sparse_result, dense)


def test_two_closed_classes_and_a_transient_state():
    assert as_lists(chains.communication_classes(REDUCIBLE)) == [[0, 1], [2], [3]]
    assert as_lists(chains.recurrent_classes(REDUCIBLE)) == [[0, 1], [3]]
    assert chains.class_periods(REDUCIBLE) == [2, 1, 1]
    assert chains.period(REDUCIBLE) == 2
    np.testing.assert_array_equal(
        chains.stationary_distributions(REDUCIBLE), [[0.5, 0.5, 0, 0], [0, 0, 0, 1]]
    )


def test_gth_on_a_reducible_matrix_solves_the_first_closed_class():
    """Elimination stops at the first state from which nothing leaves {0..k}."""
    np.testing.assert_array_equal(chains.gth_solve(np.eye(3)), [1.0, 0.0, 0.0])
    A = [[0.5, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    np.testing.assert_array_equal(chains.gth_solve(A), [0.0, 1.0, 0.0])


def test_gth_names_its_argument_a():
    with pytest.raises(ValueError, match=r"^A must be a non-empty square matrix"):
        chains.gth_solve([[0.4, 0.6]])
    with pytest.raises(TypeError, match=r"^A must hold real numbers.*complex128"):
        chains.gth_solve(sparse.csr_array(np.eye(2)).astype(complex))
    with pytest.raises(TypeError, match=r"^A must be an array of real numbers.*bool"):
        chains.gth_solve(np.eye(2, dtype=bool))


def test_periodic_chains_are_not_aperiodic():
    assert rl.examples.sleep_run_icecream().is_aperiodic
    assert not rl.MarkovChain([[0.0, 1.0], [1.0, 0.0]]).is_aperiodic
    cycle3 = rl.MarkovChain([[0, 1, 0], [0, 0, 1], [1, 0, 0]])
    assert cycle3.period == 3 and not cycle3.is_aperiodic
