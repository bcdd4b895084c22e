"""Property tests of the core: identities that hold on every small model (hypothesis).

Each property is checked on random small models: MDPs with 1-30 states and 1-5
actions, transitions dense or sparse (one to three successors, or one), stored as a
dense (S, A, S) array, a scipy.sparse (S*A, S) matrix or a list of A sparse (S, S)
matrices, solved with the dense or the sparse products (``DENSE_KERNEL_LIMIT``),
some actions unavailable, some states terminal, gamma in [0, 0.99]; Markov chains
built with several closed classes, periodic ones among them, and transient states.
The hypothesis profile of ``tests/conftest.py`` fixes the seeds and the number of
examples, so every run draws the same models.

Each property is a plain function (``solvers_agree``, ``contraction_holds``, ...) of
the implementation under test, the package's by default, called by its ``@given``
test; the last section runs each of them on a deliberately wrong implementation and
checks that hypothesis finds a counterexample, so none of these tests passes
whatever the package does.
"""

from __future__ import annotations

import contextlib
import importlib
import math
import sys
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import Phase, example, given, settings
from hypothesis import strategies as st
from scipy import sparse, stats
from scipy.optimize import linprog

import rlnotes as rl
from rlnotes import dp, envs
from rlnotes.mdp import _storage

# --- strategies: random small MDPs and Markov chains -------------------------------

# gamma in [0, 0.99], with 0.9 and 0.99 drawn often: long horizons are where the
# solvers need the most sweeps and rounding is amplified most.
GAMMAS = st.one_of(st.floats(0.0, 0.99), st.sampled_from([0.9, 0.99]))
SEEDS = st.integers(0, 2**32 - 1)


def fewer(n: int):
    """Settings for an expensive property: ``n`` examples under the default profile
    (100), and the same share of any other profile's (``--hypothesis-profile``)."""
    return settings(max_examples=max(1, n * settings.default.max_examples // 100))


@dataclass(frozen=True)
class Case:
    """A random MDP and what it was built from, as dense arrays (the references)."""

    mdp: rl.MDP
    P: np.ndarray  # (S, A, S)
    R: np.ndarray  # (S, A)
    allowed: np.ndarray  # (S, A)
    kernel: str  # "dense" or "sparse": which products the algorithms use
    kinds: dict  # how it was drawn, for the report of a failing example

    def __repr__(self) -> str:
        S, A = self.R.shape
        kinds = ", ".join(f"{k}={v!r}" for k, v in self.kinds.items())
        return f"Case(S={S}, A={A}, gamma={self.gamma!r}, {kinds})"

    @property
    def gamma(self) -> float:
        return self.mdp.gamma

    @property
    def scale(self) -> float:
        """``max(1, max |R| / (1 - gamma))``, a bound on any policy's ``max |V|``."""
        return max(1.0, np.abs(self.R).max() / (1.0 - self.gamma))

    @contextlib.contextmanager
    def products(self):
        """A context in which the algorithms use this case's products: the sparse
        ones for ``kernel="sparse"`` (every model here is below the limit)."""
        with pytest.MonkeyPatch.context() as patch:
            if self.kernel == "sparse":
                patch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
            yield


def _pick(rng, options):
    return options[rng.integers(len(options))]


def build_mdp(S: int, A: int, gamma: float, seed: int, terminal=True) -> Case:
    """A random MDP with S states and A actions (a :class:`Case`).

    The seed's numpy generator draws everything but the sizes and gamma: the kind of
    support of the rows of P (all states, one to three, or one: deterministic), the
    rewards (normal or small integers, at a scale of 1e-3, 1 or 1e3), whether some
    actions are unavailable, whether some actions copy others (exact ties in Q), up
    to two terminal states, the storage of P and the products used.
    """
    rng = np.random.default_rng(seed)
    kinds = {
        "support": _pick(rng, ["dense", "sparse", "deterministic"]),
        "rewards": _pick(rng, ["normal", "integer"]),
        "reward_scale": _pick(rng, [1.0, 1e-3, 1e3]),
        "restricted": bool(rng.integers(2)),  # some actions unavailable
        "ties": bool(rng.integers(2)),  # some actions copies of others
        "terminal": int(rng.integers(0, min(2, S - 1) + 1)) if terminal else 0,
        "storage": _pick(rng, ["dense", "sa", "per-action"]),
        "kernel": _pick(rng, ["dense", "sparse"]),
        "seed": seed,
    }

    allowed = np.ones((S, A), dtype=bool)
    if kinds["restricted"]:
        allowed = rng.random((S, A)) < 0.6
        allowed[np.arange(S), rng.integers(0, A, S)] = True
    P = np.zeros((S, A, S))
    support = kinds["support"]
    for s, a in np.argwhere(allowed):
        k = {"dense": S, "sparse": min(S, 3), "deterministic": 1}[support]
        k = int(rng.integers(1, k + 1)) if support == "sparse" else k
        successors = rng.choice(S, size=k, replace=False)
        P[s, a, successors] = rng.dirichlet(np.ones(k))
    if kinds["rewards"] == "normal":
        R = kinds["reward_scale"] * rng.standard_normal((S, A))
    else:
        R = kinds["reward_scale"] * rng.integers(-2, 3, (S, A)).astype(float)
    if kinds["ties"] and A > 1:
        for s in range(S):
            a, b = rng.choice(A, size=2, replace=False)
            if allowed[s, a]:
                P[s, b], R[s, b], allowed[s, b] = P[s, a], R[s, a], True
    R = np.where(allowed, R, 0.0)
    terminal_mask = np.zeros(S, dtype=bool)
    terminal_mask[rng.choice(S, size=kinds["terminal"], replace=False)] = True
    for s in np.flatnonzero(terminal_mask):
        P[s] = 0.0
        P[s, allowed[s], s] = 1.0
        R[s] = 0.0

    if kinds["storage"] == "dense":
        given_P = P
    elif kinds["storage"] == "sa":
        given_P = sparse.csr_array(P.reshape(S * A, S))
    else:
        given_P = [sparse.csr_array(P[:, a, :]) for a in range(A)]
    mdp = rl.MDP(given_P, R, gamma, terminal=terminal_mask, allowed=allowed)
    return Case(mdp, P, R, allowed, kinds["kernel"], kinds)


def mdps(max_states=30, max_actions=5, terminal=True):
    """Random MDPs: hypothesis draws the sizes, gamma and a seed (so a failure shrinks
    to the fewest states and actions), :func:`build_mdp` the rest."""
    return st.builds(
        build_mdp,
        st.integers(1, max_states),
        st.integers(1, max_actions),
        GAMMAS,
        SEEDS,
        st.just(terminal),
    )


def random_policy(rng, allowed: np.ndarray, deterministic: bool) -> np.ndarray:
    """A random policy over the allowed actions: one-hot rows, or Dirichlet rows."""
    S, A = allowed.shape
    if deterministic:
        pi = np.zeros((S, A))
        for s in range(S):
            pi[s, rng.choice(np.flatnonzero(allowed[s]))] = 1.0
        return pi
    pi = rng.dirichlet(np.ones(A), size=S) * allowed
    return pi / pi.sum(axis=1, keepdims=True)


@dataclass(frozen=True)
class Chain:
    """A random Markov chain and its structure, known by construction."""

    P: np.ndarray  # dense (S, S), the reference
    given: object  # what the chain was built from: P, or a scipy.sparse matrix
    closed: list  # the closed classes, each a sorted list of states
    transient: int  # how many states are in no closed class
    period: int  # lcm of the closed classes' periods
    kinds: list  # the kind of each closed class, for the report

    def __repr__(self) -> str:
        return (
            f"Chain(S={len(self.P)}, closed={self.closed}, kinds={self.kinds}, "
            f"transient={self.transient}, period={self.period}, "
            f"storage={type(self.given).__name__})"
        )


@st.composite
def chains(draw, max_states=30):
    """A Markov chain with 1-4 closed classes and some transient states.

    Hypothesis draws the number of closed classes, of transient states and a seed;
    the seed's generator draws the rest. Each closed class (1-7 states) is either
    *cyclic* (its states split into d groups, each state moving to a random
    distribution over the whole next group: period d, aperiodic for d = 1) or a
    *ring* (a random cycle through its states: period its length), or a ring with a
    self-loop and random chords (period 1). Each transient state moves to a state of
    a closed class, and maybe to other states too. The states are then shuffled, so
    the classes are not contiguous blocks, and P is stored dense or sparse.
    """
    n_classes = draw(st.integers(1, 4))
    seed = draw(SEEDS)
    rng = np.random.default_rng(seed)
    sizes = rng.integers(1, 8, n_classes).tolist()
    kinds = [_pick(rng, ["cyclic", "ring", "ring+loop"]) for _ in sizes]
    periods = [int(rng.integers(1, m + 1)) for m in sizes]  # for the cyclic ones
    kinds = [
        f"cyclic/{d}" if k == "cyclic" else k
        for k, d in zip(kinds, periods, strict=True)
    ]
    n_transient = draw(st.integers(0, max_states - sum(sizes)))
    storage = _pick(rng, ["dense", "csr", "csc", "coo"])

    S = sum(sizes) + n_transient
    P = np.zeros((S, S))
    closed, chain_period, start = [], 1, 0
    for m, kind, d in zip(sizes, kinds, periods, strict=True):
        members = np.arange(start, start + m)
        start += m
        if kind.startswith("cyclic"):
            groups = np.array_split(rng.permutation(members), d)
            for i, g in enumerate(groups):
                nxt = groups[(i + 1) % d]
                P[np.ix_(g, nxt)] = rng.dirichlet(np.ones(len(nxt)), size=len(g))
            p = d
        else:
            order = rng.permutation(members)
            P[order, np.roll(order, -1)] = 1.0
            p = m
            if kind == "ring+loop":
                P[order[0], order[0]] += 1.0
                chords = rng.integers(0, m + 1)
                P[rng.choice(members, chords), rng.choice(members, chords)] += 1.0
                P[members] /= P[members].sum(axis=1, keepdims=True)
                p = 1
        closed.append(members)
        chain_period = math.lcm(chain_period, p)
    recurrent = np.arange(sum(sizes))
    for t in range(sum(sizes), S):
        P[t, rng.choice(recurrent)] += 1.0
        extra = rng.integers(0, 4)
        P[t, rng.choice(S, extra)] += rng.random(extra)
        P[t] /= P[t].sum()
    # Shuffle: state i becomes perm[i].
    perm = rng.permutation(S)
    Q = np.zeros_like(P)
    Q[np.ix_(perm, perm)] = P
    closed = sorted(sorted(perm[c].tolist()) for c in closed)
    given_P = Q if storage == "dense" else getattr(sparse, f"{storage}_array")(Q)
    return Chain(Q, given_P, closed, n_transient, chain_period, kinds)


# --- value iteration = policy iteration = modified PI = linear programming ---------


def lp_values(case: Case) -> np.ndarray:
    """``V*`` as the linear program ``min sum_s V(s)`` subject to
    ``V(s) >= R[s, a] + gamma sum_s' P[s, a, s'] V(s')`` for every allowed (s, a),
    solved by HiGHS' dual simplex from the case's dense arrays."""
    S = case.R.shape[0]
    s, a = np.nonzero(case.allowed)
    A_ub = case.gamma * case.P[s, a]
    A_ub[np.arange(len(s)), s] -= 1.0
    res = linprog(
        np.ones(S),
        A_ub=A_ub,
        b_ub=-case.R[s, a],
        bounds=(None, None),
        method="highs-ds",
        options={
            "primal_feasibility_tolerance": 1e-10,
            "dual_feasibility_tolerance": 1e-10,
        },
    )
    assert res.status == 0, res.message
    return res.x


def exact_values(case: Case, pi: np.ndarray) -> np.ndarray:
    """``V_pi`` by one dense solve of ``(I - gamma P_pi) V = R_pi`` (the reference)."""
    P_pi = np.einsum("sa,sat->st", pi, case.P)
    R_pi = np.einsum("sa,sa->s", pi, case.R)
    return np.linalg.solve(np.eye(len(R_pi)) - case.gamma * P_pi, R_pi)


# Tolerance: 1e-8 * case.scale, with case.scale = max(1, max|R| / (1 - gamma)) the
# bound on |V| of any policy: 1e-8 relative to the values, and 1 / (1 - gamma) is
# also the factor by which a residual of the Bellman equation becomes an error in
# V. Each solver is asked for at least ten times better:
# - value iteration and modified PI stop by the epsilon-optimal rule with epsilon =
#   1e-9 * scale: then ||V - V*|| < epsilon / 2 and the greedy policy's value is
#   within epsilon of V* (Puterman 1994, Theorem 6.3.1);
# - policy iteration ends with a linear solve of (I - gamma P_pi) V = R_pi, whose
#   condition number is at most (1 + gamma) / (1 - gamma) <= 199: rounding error
#   below 199 * 2.2e-16 * scale, about 4e-14 * scale;
# - the LP: HiGHS' dual simplex with its feasibility tolerances at 1e-10.
# Measured over 1000 random cases, the largest errors were 0.05 of the tolerance
# (VI, MPI: the epsilon / 2 of their rule), 0.01 (LP) and 4e-7 (PI). Value iteration
# with gamma off by a factor 1 + 1e-6 already fails (by 2e-5 on a 30-state case).
AGREE = 1e-8


def solvers_agree(case: Case, k: int = 5, value_iteration=dp.value_iteration):
    """VI, PI, modified PI (``k`` partial-evaluation sweeps) and the LP give the same
    ``V*``; each policy returned is optimal (its exact value is ``V*``), and ``V*``
    is a fixed point of ``T*``."""
    epsilon = 1e-9 * case.scale
    atol = AGREE * case.scale
    V_lp = lp_values(case)
    with case.products():
        vi = value_iteration(case.mdp, epsilon=epsilon)
        pi = dp.policy_iteration(case.mdp)
        mpi = dp.modified_policy_iteration(case.mdp, k=k, epsilon=epsilon)
    for name, result in [("VI", vi), ("PI", pi), ("MPI", mpi)]:
        np.testing.assert_allclose(result.V, V_lp, rtol=0, atol=atol, err_msg=name)
        V_policy = exact_values(case, result.policy)
        np.testing.assert_allclose(V_policy, V_lp, rtol=0, atol=atol, err_msg=name)
    Q = np.where(case.allowed, case.R + case.gamma * case.P @ V_lp, -np.inf)
    np.testing.assert_allclose(Q.max(axis=1), V_lp, rtol=0, atol=atol)


@given(mdps(), st.sampled_from([5, 0, 1, 50]))
@example(build_mdp(30, 5, 0.99, seed=0), 5)  # the largest models at the largest gamma
@example(build_mdp(30, 5, 0.99, seed=1), 5)
@fewer(60)
def test_value_iteration_policy_iteration_mpi_and_lp_agree(case, k):
    solvers_agree(case, k)


# --- the Bellman optimality operator is a gamma-contraction ------------------------


def bellman_optimality(case: Case, V: np.ndarray) -> np.ndarray:
    """``T* V = max_a R + gamma P V`` from the package's public ``q_from_v`` (there is
    no public ``T*`` yet; issue 18 adds one)."""
    with case.products():
        return rl.q_from_v(case.mdp, V).max(axis=1)


@st.composite
def value_pairs(draw):
    """A case and two value functions: independent, one a small change of the other
    in one state, or one the other shifted by a constant (where ``T*`` shrinks the
    distance by exactly gamma)."""
    case = draw(mdps())
    rng = np.random.default_rng(draw(SEEDS))
    S = case.R.shape[0]
    size = draw(st.sampled_from([1e-3, 1.0, 1e3]))
    U = size * rng.standard_normal(S)
    kind = draw(st.sampled_from(["independent", "one state", "shift"]))
    if kind == "independent":
        V = size * rng.standard_normal(S)
    elif kind == "one state":
        V = U.copy()
        V[rng.integers(S)] += size * rng.standard_normal()
    else:
        V = U + size * rng.standard_normal()
    return case, U, V


def contraction_holds(case: Case, U, V, operator=bellman_optimality) -> None:
    """``||T U - T V||_inf <= gamma ||U - V||_inf``, up to rounding: 1e-13 of the
    numbers that enter the products (a few hundred ulps; a 30-term product rounds by
    a few tens)."""
    distance = np.abs(U - V).max()
    after = np.abs(operator(case, U) - operator(case, V)).max()
    rounding = 1e-13 * (np.abs(case.R).max() + np.abs(U).max() + np.abs(V).max())
    assert after <= case.gamma * distance + rounding, (after, case.gamma * distance)


@given(value_pairs())
def test_bellman_optimality_operator_is_a_gamma_contraction(pair):
    contraction_holds(*pair)


# --- policy improvement never lowers a value ----------------------------------------


def improvement_holds(case: Case, pi: np.ndarray, improve=dp.policy_improvement):
    """The improved policy ``pi'`` is greedy for ``Q_pi`` (it takes a best action in
    every state) and ``V_pi' >= V_pi`` in every state.

    Greedy means up to the package's tie tolerance, 1e-9 * max(1, max |Q|): an
    action that close to the best counts as a best one. So the one-step gain is
    ``>= -ties``, and the guarantee on the values is ``>= -ties / (1 - gamma)``
    (the policy improvement theorem, losing at most ``ties`` per step), plus the
    rounding of the two solves.
    """
    with case.products():
        V_pi = case.mdp.mrp(pi).values()
        better = improve(case.mdp, V_pi)
        V_better = case.mdp.mrp(better).values()
        Q = rl.q_from_v(case.mdp, V_pi)
    ties = 1e-9 * max(1.0, np.abs(Q[case.allowed]).max())
    rounding = 1e-12 * case.scale
    chosen = (better * np.where(case.allowed, Q, 0.0)).sum(axis=1)
    np.testing.assert_array_less(Q.max(axis=1) - ties - rounding, chosen)
    slack = ties / (1.0 - case.gamma) + rounding
    np.testing.assert_array_less(V_pi - slack, V_better)


@given(mdps(), SEEDS, st.booleans())
def test_policy_improvement_never_lowers_a_value(case, seed, deterministic):
    pi = random_policy(np.random.default_rng(seed), case.allowed, deterministic)
    improvement_holds(case, pi)


# --- stationary distributions of Markov chains --------------------------------------


def stationary_holds(chain: Chain, stationary=None) -> None:
    """One stationary distribution per closed class: ``pi P = pi``, ``pi >= 0``,
    supported on its class and summing to 1 there; ``stationary_distribution()``
    returns it when it is unique and refuses otherwise."""
    mc = rl.MarkovChain(chain.given)
    pis = mc.stationary_distributions() if stationary is None else stationary(mc)
    assert len(pis) == len(chain.closed)
    for pi, members in zip(pis, chain.closed, strict=True):
        outside = np.setdiff1d(np.arange(len(pi)), members)
        assert np.all(pi >= 0)
        assert np.all(pi[outside] == 0)
        assert pi[members].sum() == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(pi @ chain.P, pi, rtol=0, atol=1e-12)
    if len(chain.closed) == 1:
        np.testing.assert_array_equal(mc.stationary_distribution(), pis[0])
    else:
        with pytest.raises(ValueError, match="not unique"):
            mc.stationary_distribution()


@given(chains())
def test_stationary_distributions_are_invariant_on_every_recurrent_class(chain):
    stationary_holds(chain)


@given(chains())
def test_chain_structure_is_the_one_built(chain):
    """The recurrent classes and the period are those of the construction."""
    mc = rl.MarkovChain(chain.given)
    found = sorted(sorted(map(int, c)) for c in mc.recurrent_classes())
    assert found == chain.closed
    assert mc.period == chain.period
    assert mc.is_irreducible == (len(chain.closed) == 1 and chain.transient == 0)


# --- discounted returns ------------------------------------------------------------

REWARD_LISTS = st.lists(st.floats(-1e6, 1e6), max_size=60)
RETURN_GAMMAS = st.one_of(st.just(0.0), st.just(1.0), st.floats(0.0, 1.0))


def returns_hold(rewards, gamma, returns=rl.returns) -> None:
    """``G_t = R_{t+1} + gamma G_{t+1}`` with ``G_T = 0``, and each ``G_t`` is the
    forward sum ``discounted_return(rewards[t:])`` (a second implementation); with
    gamma = 0 each return is its first reward, with gamma = 1 the plain sum."""
    G = returns(rewards, gamma)
    r = np.array(rewards, dtype=float)
    assert G.shape == r.shape
    if not len(r):
        return
    # Rounding: a sum of at most 60 terms, each within a few ulps.
    atol = 1e-13 * (np.abs(r).sum() + 1.0)
    following = np.append(G[1:], 0.0)
    np.testing.assert_allclose(G, r + gamma * following, rtol=0, atol=atol)
    forward = [rl.discounted_return(rewards[t:], gamma) for t in range(len(r))]
    np.testing.assert_allclose(G, forward, rtol=0, atol=atol)
    if gamma == 0.0:
        np.testing.assert_array_equal(G, r)
    if gamma == 1.0:
        assert G[0] == pytest.approx(math.fsum(rewards), rel=0, abs=atol)


@given(REWARD_LISTS, RETURN_GAMMAS)
def test_returns_satisfy_the_recursion(rewards, gamma):
    returns_hold(rewards, gamma)


# --- the environment samples what P says ---------------------------------------------

DRAWS = 5000  # transitions sampled from the (s, a) of an example
P_MIN = 1e-4  # chi-square p-value below which the sample contradicts P


def pooled(observed: np.ndarray, expected: np.ndarray):
    """Merge the cells of smallest expected count until every cell expects >= 5
    (the usual validity condition of the chi-square test)."""
    order = np.argsort(expected, kind="stable")
    obs, exp = list(observed[order]), list(expected[order])
    while len(exp) > 1 and exp[0] < 5:
        exp[1] += exp[0]
        obs[1] += obs[0]
        del exp[0], obs[0]
        i = np.argsort(exp, kind="stable")
        obs, exp = [obs[j] for j in i], [exp[j] for j in i]
    return np.array(obs), np.array(exp)


def sampling_holds(case: Case, s: int, a: int, seed: int, make_env=envs.MDPEnv):
    """The environment started in ``s`` (``reset(seed=seed)`` once, then ``reset()``
    before each draw) and stepped with ``a`` samples next states from
    ``P[s, a, .]``: none outside its support, and the counts of ``DRAWS`` steps pass
    a chi-square test (p > P_MIN) against ``DRAWS * P[s, a]``; it pays ``R[s, a]``."""
    env = make_env(case.mdp, start=s)
    env.reset(seed=seed)
    counts = np.zeros(case.R.shape[0])
    for _ in range(DRAWS):
        state, _ = env.reset()
        assert state == s
        s1, reward, *_ = env.step(a)
        counts[s1] += 1
        assert reward == case.R[s, a]
    p = case.P[s, a]
    assert np.all(counts[p == 0] == 0)
    observed, expected = pooled(counts[p > 0], DRAWS * p[p > 0])
    if len(expected) > 1:
        expected *= observed.sum() / expected.sum()  # equal totals, as required
        result = stats.chisquare(observed, expected)
        assert result.pvalue > P_MIN, result


@st.composite
def state_actions(draw, terminal=False):
    """A case without terminal states (an episode cannot start in one), one of its
    states, one of the actions allowed there, and an environment seed."""
    case = draw(mdps(terminal=terminal))
    s = draw(st.integers(0, case.R.shape[0] - 1))
    actions = np.flatnonzero(case.allowed[s])
    a = int(actions[draw(st.integers(0, len(actions) - 1))])
    return case, s, a, draw(SEEDS)


@given(state_actions())
@fewer(20)
def test_environment_samples_what_p_says(drawn):
    sampling_holds(*drawn)


# --- the profile: the same examples whatever ran before ----------------------------


def test_examples_do_not_depend_on_the_modules_imported(tmp_path, monkeypatch):
    """A local module with float literals, imported between two runs of the same
    test, leaves its examples as they were (hypothesis would draw some of them from
    those literals; tests/conftest.py keeps its pool of local constants empty)."""
    drawn = []

    @given(st.floats(0.0, 1e6))
    def draw(x):
        drawn.append(x)

    draw()
    before = drawn.copy()
    drawn.clear()
    literals = "LITERALS = [123456.789, 250000.5, 98765.4321, 777.125, 31415.9265]\n"
    (tmp_path / "rlnotes_literals.py").write_text(literals)
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        importlib.import_module("rlnotes_literals")
        draw()
    finally:
        sys.modules.pop("rlnotes_literals", None)
    assert drawn == before


# --- the properties catch wrong implementations -----------------------------------
# Each property above, run on a deliberately wrong implementation, must fail: then
# hypothesis reports the falsifying example. Generation only (no shrinking), so each
# stops at the first counterexample.


def falsified(check, *strategies, examples=100) -> list[str]:
    """Run ``check`` as a hypothesis test; return the notes hypothesis attached to
    the failure (the example and its ``@reproduce_failure`` blob), or fail if it
    found none."""
    test = settings(max_examples=examples, phases=[Phase.generate])(
        given(*strategies)(check)
    )
    with pytest.raises(AssertionError) as failure:
        test()
    notes = getattr(failure.value, "__notes__", [])
    # "Falsifying example" after shrinking; "Failing test case" without it.
    reported = ("Falsifying example", "Failing test case")
    assert any(n.startswith(reported) for n in notes), notes
    return notes


def test_agreement_fails_on_value_iteration_with_a_wrong_gamma():
    def wrong(mdp, epsilon):
        off = rl.MDP(
            mdp.P,
            mdp.R,
            min(0.99, mdp.gamma * 1.001),
            allowed=mdp.allowed,
            terminal=mdp.terminal,
        )
        return dp.value_iteration(off, epsilon=epsilon)

    falsified(
        lambda case: solvers_agree(case, value_iteration=wrong), mdps(), examples=20
    )


def test_contraction_fails_on_a_non_contracting_operator():
    def summed(case, V):  # sum over actions instead of max: Lipschitz A * gamma
        return np.where(case.allowed, case.R + case.gamma * case.P @ V, 0).sum(axis=1)

    falsified(lambda pair: contraction_holds(*pair, operator=summed), value_pairs())


def test_improvement_fails_on_an_anti_greedy_policy():
    def worst(mdp, V):
        return rl.policies.greedy_from_q(mdp, -rl.q_from_v(mdp, V))

    def check(case, seed):
        pi = random_policy(np.random.default_rng(seed), case.allowed, False)
        improvement_holds(case, pi, improve=worst)

    falsified(check, mdps(), SEEDS)


def test_stationary_fails_on_an_unnormalised_distribution():
    def unnormalised(mc):  # scaled by the largest entry instead of the sum
        pis = mc.stationary_distributions()
        return pis / pis.max(axis=1, keepdims=True)

    falsified(lambda chain: stationary_holds(chain, unnormalised), chains())


def test_returns_fail_with_gamma_squared():
    def squared(rewards, gamma):
        return rl.returns(rewards, gamma**2)

    falsified(lambda r, g: returns_hold(r, g, squared), REWARD_LISTS, RETURN_GAMMAS)


def test_sampling_fails_on_an_environment_with_the_wrong_p():
    def squared(mdp, start):  # P(s'|s, a) squared and renormalised: same support
        P = np.asarray(mdp.P) ** 2
        total = P.sum(axis=2, keepdims=True)
        P = np.divide(P, total, out=np.zeros_like(P), where=total > 0)
        return envs.MDPEnv(rl.MDP(P, mdp.R, mdp.gamma, allowed=mdp.allowed), start)

    def check(drawn):
        sampling_holds(*drawn, make_env=squared)

    falsified(check, state_actions(), examples=20)
