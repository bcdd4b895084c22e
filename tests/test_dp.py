"""Dynamic programming (rlnotes.mdp.dp) on the examples and on toy-text MDPs."""

import inspect

import gymnasium
import numpy as np
import pytest

import rlnotes as rl
from catalog import MDP_EXAMPLES
from rlnotes import dp, examples
from rlnotes.mdp import _storage

# S&B Figure 4.1, left column: v_k of the random policy after k synchronous sweeps.
FIGURE_4_1 = {
    1: [[0, -1, -1, -1], [-1, -1, -1, -1], [-1, -1, -1, -1], [-1, -1, -1, 0]],
    2: [
        [0, -1.7, -2.0, -2.0],
        [-1.7, -2.0, -2.0, -2.0],
        [-2.0, -2.0, -2.0, -1.7],
        [-2.0, -2.0, -1.7, 0],
    ],
    3: [
        [0, -2.4, -2.9, -3.0],
        [-2.4, -2.9, -3.0, -2.9],
        [-2.9, -3.0, -2.9, -2.4],
        [-3.0, -2.9, -2.4, 0],
    ],
    10: [
        [0, -6.1, -8.4, -9.0],
        [-6.1, -7.7, -8.4, -8.4],
        [-8.4, -8.4, -7.7, -6.1],
        [-9.0, -8.4, -6.1, 0],
    ],
}
FIGURE_4_1_LIMIT = [
    [0, -14, -20, -22],
    [-14, -18, -20, -20],
    [-20, -20, -18, -14],
    [-22, -20, -14, 0],
]


@pytest.mark.parametrize("k", sorted(FIGURE_4_1))
def test_figure_4_1_sweeps(k):
    mdp = examples.gridworld_4x4()
    V = dp.policy_evaluation(mdp, rl.uniform_policy(mdp), max_sweeps=k)
    # The book prints one decimal, rounding -1.75 (k=2) to -1.7: compare to 0.05.
    np.testing.assert_allclose(
        V.reshape(4, 4), FIGURE_4_1[k], rtol=0, atol=0.05 + 1e-12
    )
    if k != 2:
        np.testing.assert_array_equal(np.round(V, 1).reshape(4, 4), FIGURE_4_1[k])


def test_figure_4_1_limit():
    mdp = examples.gridworld_4x4()
    V = dp.policy_evaluation(mdp, rl.uniform_policy(mdp))
    np.testing.assert_allclose(V.reshape(4, 4), FIGURE_4_1_LIMIT, atol=1e-8)


def test_figure_4_1_greedy_policy_of_the_random_values_is_optimal():
    mdp = examples.gridworld_4x4()
    V = dp.policy_evaluation(mdp, rl.uniform_policy(mdp))
    pi = dp.policy_improvement(mdp, V)
    V_pi = mdp.mrp(pi).values()
    # Optimal: minus the number of steps to the nearest corner.
    steps = [min(r + c, 6 - r - c) for r in range(4) for c in range(4)]
    np.testing.assert_allclose(V_pi, -np.array(steps, dtype=float))
    np.testing.assert_allclose(V_pi, dp.value_iteration(mdp).V)
    # Figure 4.1's right column at k = infinity: e.g. (0, 1) goes left, (1, 2)
    # has two best moves (down, left; ties go to the lower index "down").
    a = dict(zip(mdp.states, np.argmax(pi, axis=1), strict=True))
    assert mdp.actions[a[(0, 1)]] == "left"
    assert mdp.actions[a[(3, 2)]] == "right"
    assert mdp.actions[a[(1, 2)]] == "down"


def count_sweeps(mdp, in_place, theta=1e-10):
    """Sweeps of policy evaluation (random policy) until no change >= theta."""
    mrp = mdp.mrp(rl.uniform_policy(mdp))
    V = np.zeros(mdp.n_states)
    for n, V_new in enumerate(mrp.sweeps(in_place=in_place), start=1):
        if np.max(np.abs(V_new - V)) < theta:
            return V_new, n
        V = V_new


def test_in_place_sweeps_converge_to_the_same_values_faster():
    mdp = examples.gridworld_4x4()
    V_sync, n_sync = count_sweeps(mdp, in_place=False)
    V_in, n_in = count_sweeps(mdp, in_place=True)
    np.testing.assert_allclose(V_in, V_sync, atol=1e-8)
    assert n_in < n_sync
    V = dp.policy_evaluation(mdp, rl.uniform_policy(mdp), in_place=True)
    np.testing.assert_allclose(V.reshape(4, 4), FIGURE_4_1_LIMIT, atol=1e-8)


@pytest.mark.parametrize("make", MDP_EXAMPLES)
def test_value_iteration_and_policy_iteration_agree(make):
    mdp = make()
    vi = dp.value_iteration(mdp)
    pi = dp.policy_iteration(mdp)
    np.testing.assert_allclose(vi.V, pi.V, atol=1e-6)
    # Both policies are optimal (they may break ties differently).
    for result in (vi, pi):
        np.testing.assert_allclose(mdp.mrp(result.policy).values(), pi.V, atol=1e-6)
    # no better than optimal: the uniform policy's exact value (a linear solve;
    # iterating to it takes thousands of sweeps on the undiscounted windy grid)
    assert np.all(vi.V >= mdp.mrp(rl.uniform_policy(mdp)).values() - 1e-9)


def test_greedy_policy_of_v_star_can_loop_when_undiscounted():
    # Random walk, gamma 1: V* = 1 in A..E, so in B..E "left" and "right" tie and
    # the lowest index (left) wins; A goes right, B left: A <-> B forever, return 0.
    # Greedy with respect to V* is optimal for gamma < 1, not in general for gamma 1.
    mdp = examples.random_walk()
    vi = dp.value_iteration(mdp)
    np.testing.assert_allclose(vi.V, [0, 1, 1, 1, 1, 1, 0])
    naive = rl.greedy_policy(mdp, vi.V)
    assert [mdp.actions[a] for a in np.argmax(naive, axis=1)[1:3]] == [
        "right",
        "left",
    ]
    with pytest.raises(ValueError, match=r"\['A', 'B', 'C', 'D', 'E'\] never do"):
        mdp.mrp(naive).values()
    # value_iteration breaks the ties towards the terminal states instead.
    assert [mdp.actions[a] for a in np.argmax(vi.policy, axis=1)[1:6]] == ["right"] * 5
    np.testing.assert_allclose(mdp.mrp(vi.policy).values(), vi.V)


def test_policy_iteration_returns_the_policy_it_evaluated():
    mdp = examples.random_walk()
    result = dp.policy_iteration(mdp)
    np.testing.assert_allclose(mdp.mrp(result.policy).values(), result.V)


def test_lecture_maze_optimal_path():
    # 8 moves to the target: 7 steps at -0.1, then +1.
    mdp = examples.lecture_maze()
    V = dp.value_iteration(mdp).V
    gamma = mdp.gamma
    expected = sum(-0.1 * gamma**k for k in range(7)) + gamma**7 * 1.0
    assert V[mdp.index((0, 0))] == pytest.approx(expected, abs=1e-9)


# --- gymnasium's toy-text MDPs --------------------------------------------------------


def independent_value_iteration(env, gamma, theta=1e-12):
    """Value iteration written directly over ``env.unwrapped.P`` (dict loops)."""
    table = env.unwrapped.P
    V = {s: 0.0 for s in table}
    while True:
        delta = 0.0
        for s in table:
            best = max(
                sum(
                    p * (r + (0.0 if done else gamma * V[s1]))
                    for p, s1, r, done in rows
                )
                for rows in table[s].values()
            )
            delta = max(delta, abs(best - V[s]))
            V[s] = best
        if delta < theta:
            return np.array([V[s] for s in sorted(table)])


def test_frozen_lake_value_iteration_matches_an_independent_one():
    env = gymnasium.make("FrozenLake-v1")
    mdp = rl.MDP.from_gymnasium(env, 0.99)
    assert mdp.n_states == 16 and mdp.n_actions == 4
    V = dp.value_iteration(mdp).V
    np.testing.assert_allclose(V, independent_value_iteration(env, 0.99), atol=1e-6)
    holes_and_goal = [5, 7, 11, 12, 15]
    np.testing.assert_array_equal(np.flatnonzero(mdp.terminal), holes_and_goal)


def test_frozen_lake_optimal_policy_success_rate_by_rollouts():
    env = gymnasium.make("FrozenLake-v1", max_episode_steps=10_000)
    mdp = rl.MDP.from_gymnasium(env, 1.0)
    result = dp.value_iteration(mdp)
    np.testing.assert_allclose(
        result.V, independent_value_iteration(env, 1.0), atol=1e-6
    )
    p = result.V[0]
    assert p == pytest.approx(0.8235, abs=1e-4)
    action = np.argmax(result.policy, axis=1)
    n, wins = 2000, 0
    for episode in range(n):
        s, _ = env.reset(seed=episode)
        done = False
        while not done:
            s, r, terminated, truncated, _ = env.step(int(action[s]))
            done = terminated or truncated
        assert not truncated
        wins += r == 1.0
    stderr = np.sqrt(p * (1 - p) / n)
    assert abs(wins / n - p) < 3 * stderr


def test_cliff_walking_optimal_start_value():
    env = gymnasium.make("CliffWalking-v1")
    mdp = rl.MDP.from_gymnasium(env, 1.0)
    assert mdp.n_states == 48 and np.flatnonzero(mdp.terminal).tolist() == [47]
    V = dp.value_iteration(mdp).V
    assert V[36] == -13.0  # start (3, 0): up, 11 x right, down
    # The goal's own row is never used (the episode ends on entering it).
    np.testing.assert_allclose(V[:47], independent_value_iteration(env, 1.0)[:47])


def taxi_distances(env):
    """Fewest actions from each state to a successful drop-off (Bellman-Ford)."""
    table = env.unwrapped.P
    d = {s: np.inf for s in table}
    changed = True
    while changed:
        changed = False
        for s in table:
            for rows in table[s].values():
                ((_, s1, r, done),) = rows  # Taxi is deterministic
                new = 1 if (done and r == 20) else 1 + d[s1]
                if new < d[s]:
                    d[s], changed = new, True
    return d


def test_taxi_optimal_values():
    env = gymnasium.make("Taxi-v4")
    mdp = rl.MDP.from_gymnasium(env, 1.0)
    assert (mdp.n_states, mdp.n_actions) == (500, 6)
    result = dp.value_iteration(mdp)
    d = taxi_distances(env)
    # -1 per step and +20 for the drop-off: V*(s) = 20 - (d(s) - 1) = 21 - d(s).
    live = [s for s in range(500) if not mdp.terminal[s]]
    np.testing.assert_allclose(result.V[live], [21 - d[s] for s in live])
    # The greedy policy earns V*(S_0) in the real environment (it is deterministic).
    action = np.argmax(result.policy, axis=1)
    for seed in range(20):
        s, _ = env.reset(seed=seed)
        G, done, start = 0.0, False, s
        while not done:
            s, r, terminated, truncated, _ = env.step(int(action[s]))
            G += r
            done = terminated or truncated
        assert G == result.V[start]


# --- bad input ---------------------------------------------------------------------


def test_policy_evaluation_rejects_a_policy_of_the_wrong_shape():
    mdp = examples.gridworld_4x4()
    with pytest.raises(ValueError, match=r"policy must have shape \(16, 4\)"):
        dp.policy_evaluation(mdp, np.full((4, 4), 0.25))


def test_policy_evaluation_rejects_a_policy_that_is_not_a_distribution():
    mdp = examples.gridworld_4x4()
    with pytest.raises(ValueError, match=r"policy row \(0, 0\) sums to 2"):
        dp.policy_evaluation(mdp, np.full((16, 4), 0.5))
    negative = np.tile([1.5, -0.5, 0, 0], (16, 1))
    with pytest.raises(ValueError, match="negative probability"):
        dp.policy_evaluation(mdp, negative)


def test_policy_evaluation_rejects_a_disallowed_action():
    mdp = examples.student_mdp()
    pi = np.zeros((5, 5))
    pi[:, 0] = 1.0  # Study everywhere, but FB has only Facebook and Quit
    with pytest.raises(ValueError, match="'Study', which is not allowed in state 'FB'"):
        dp.policy_evaluation(mdp, pi)


@pytest.mark.parametrize("theta", [0, -1e-3])
def test_theta_must_be_positive(theta):
    mdp = examples.gridworld_4x4()
    with pytest.raises(ValueError, match="theta must be > 0"):
        dp.policy_evaluation(mdp, rl.uniform_policy(mdp), theta=theta)
    with pytest.raises(ValueError, match="theta must be > 0"):
        dp.value_iteration(mdp, theta=theta)


@pytest.mark.parametrize(
    "call",
    [
        lambda m: dp.policy_evaluation(m, np.ones((3, 3)) / 3),
        dp.value_iteration,
        dp.policy_iteration,
        lambda m: dp.policy_improvement(m, np.zeros(3)),
    ],
)
def test_dp_functions_need_an_mdp(call):
    with pytest.raises(TypeError, match="expected an MDP, got MRP"):
        call(examples.student_mrp())


# --- sparse models: the same answers as dense ones -------------------------------


def sparse_twin(mdp):
    """The same MDP given as one scipy.sparse (S*A, S) matrix."""
    import scipy.sparse as sp

    S, A = mdp.n_states, mdp.n_actions
    P = sp.csr_array(np.asarray(mdp.P).reshape(S * A, S))
    return rl.MDP(
        P, mdp.R, mdp.gamma, mdp.states, mdp.actions, mdp.terminal, mdp.allowed
    )


def gym_models():
    return [
        rl.MDP.from_gymnasium(gymnasium.make("FrozenLake-v1"), 0.99),
        rl.MDP.from_gymnasium(gymnasium.make("CliffWalking-v1"), 1.0),
        rl.MDP.from_gymnasium(gymnasium.make("Taxi-v4"), 0.9),
    ]


def assert_same_result(a, b, exact=True):
    check = np.testing.assert_array_equal if exact else np.testing.assert_allclose
    check(a.V, b.V)
    check(a.Q, b.Q)
    np.testing.assert_array_equal(a.policy, b.policy)


@pytest.mark.parametrize("make", [*MDP_EXAMPLES, gym_models])
def test_sparse_and_dense_input_give_identical_results(make):
    models = make() if make is gym_models else [make()]
    for mdp in models:
        twin = sparse_twin(mdp)
        np.testing.assert_array_equal(twin.P, mdp.P)
        for solve in (dp.value_iteration, dp.policy_iteration):
            assert_same_result(solve(mdp), solve(twin))


@pytest.mark.parametrize("make", [*MDP_EXAMPLES, gym_models])
def test_sparse_kernels_agree_with_dense_ones(make, monkeypatch):
    # Force the CSR products and the sparse solve on these small models.
    models = make() if make is gym_models else [make()]
    dense = [(dp.value_iteration(m), dp.policy_iteration(m)) for m in models]
    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
    for mdp, (vi, pi) in zip(models, dense, strict=True):
        twin = sparse_twin(mdp)
        assert not twin.storage.dense_kernel
        for solve, expected in ((dp.value_iteration, vi), (dp.policy_iteration, pi)):
            got = solve(twin)
            np.testing.assert_allclose(got.V, expected.V, rtol=0, atol=1e-9)
            finite = np.isfinite(expected.Q)
            np.testing.assert_array_equal(np.isfinite(got.Q), finite)
            np.testing.assert_allclose(got.Q[finite], expected.Q[finite], atol=1e-9)
            np.testing.assert_array_equal(got.policy, expected.policy)


def test_a_100x100_grid_is_built_and_solved_without_dense_arrays():
    n = 100
    rows = ["." * n] * (n - 1) + ["." * (n - 1) + "G"]
    mdp = rl.grid.build(rows, step_reward=-1.0, terminals={"G": 0.0}, gamma=0.9)
    assert mdp.P_sa.shape == (n * n * 4, n * n)
    result = dp.value_iteration(mdp, theta=1e-6)
    # Deterministic moves, -1 a step but 0 into the goal: with d the Manhattan
    # distance to the goal, V*(r, c) = -(1 + 0.9 + ... + 0.9^(d-2)).
    r, c = np.divmod(np.arange(n * n), n)
    d = (n - 1 - r) + (n - 1 - c)
    expected = np.where(d > 0, -(1 - 0.9 ** (d - 1.0)) / 0.1, 0.0)
    np.testing.assert_allclose(result.V, expected, atol=1e-4)
    with pytest.raises(ValueError, match="use mdp.P_sa"):
        mdp.P  # noqa: B018  (4e8 entries: only the sparse form exists)
    assert not mdp.storage.has_dense and "reward" not in mdp.storage.cache


# --- modified policy iteration, Gauss-Seidel, the epsilon rule --------------------


@pytest.mark.parametrize("make", MDP_EXAMPLES)
def test_other_solvers_agree_with_exact_policy_iteration(make):
    mdp = make()
    exact = dp.policy_iteration(mdp)
    for k in (0, 1, 5, 50):
        mpi = dp.modified_policy_iteration(mdp, k, theta=1e-11)
        np.testing.assert_allclose(mpi.V, exact.V, atol=1e-8)
    gs = dp.value_iteration(mdp, theta=1e-11, in_place=True)
    np.testing.assert_allclose(gs.V, exact.V, atol=1e-8)
    assert gs.iterations <= dp.value_iteration(mdp, theta=1e-11).iterations
    for result in (mpi, gs):
        np.testing.assert_allclose(mdp.mrp(result.policy).values(), exact.V, atol=1e-8)


def test_modified_policy_iteration_needs_fewer_improvements_with_larger_k():
    mdp = examples.gridworld_5x5()
    counts = [dp.modified_policy_iteration(mdp, k).iterations for k in (0, 2, 20)]
    assert counts[0] == dp.value_iteration(mdp).iterations
    assert counts[0] > counts[1] > counts[2]


def test_gauss_seidel_sweeps_are_sequential():
    # One in-place sweep of the random walk, from V = 0, moving right: E reaches
    # R (+1), and no earlier state sees it within the same sweep; A..D stay 0.
    mdp = examples.random_walk(gamma=0.9)
    V = dp.value_iteration(mdp, max_sweeps=1, in_place=True).V
    np.testing.assert_array_equal(V, [0, 0, 0, 0, 0, 1, 0])
    V = dp.value_iteration(mdp, max_sweeps=2, in_place=True).V
    np.testing.assert_allclose(V, [0, 0, 0, 0, 0.9, 1, 0])


GUARANTEE_MODELS = [
    lambda: examples.gridworld_5x5(0.9),
    lambda: examples.russell_norvig_4x3(gamma=0.95),
    lambda: examples.student_mdp(0.7),
    lambda: rl.MDP.from_gymnasium(gymnasium.make("FrozenLake-v1"), 0.95),
    lambda: rl.MDP.from_gymnasium(gymnasium.make("Taxi-v4"), 0.8),
]


@pytest.mark.parametrize("make", GUARANTEE_MODELS)
@pytest.mark.parametrize("epsilon", [1.0, 0.1, 1e-3])
def test_epsilon_rule_gives_an_epsilon_optimal_policy(make, epsilon):
    mdp = make()
    V_star = dp.policy_iteration(mdp).V
    for result in (
        dp.value_iteration(mdp, epsilon=epsilon),
        dp.modified_policy_iteration(mdp, 3, epsilon=epsilon),
    ):
        V_pi = mdp.mrp(result.policy).values()  # exact value of the greedy policy
        assert np.all(V_star - V_pi < epsilon)
        assert np.max(np.abs(result.V - V_star)) < epsilon / 2
    # The rule's threshold is epsilon (1 - gamma) / (2 gamma): it stops no later
    # than theta equal to it and no earlier than a smaller theta.
    g = mdp.gamma
    n = dp.value_iteration(mdp, epsilon=epsilon).iterations
    assert n == dp.value_iteration(mdp, theta=epsilon * (1 - g) / (2 * g)).iterations


def test_epsilon_rule_input():
    mdp = examples.gridworld_5x5()
    with pytest.raises(ValueError, match="theta .* or epsilon .*, not both"):
        dp.value_iteration(mdp, theta=1e-3, epsilon=0.1)
    with pytest.raises(ValueError, match="epsilon must be > 0"):
        dp.value_iteration(mdp, epsilon=0.0)
    with pytest.raises(ValueError, match="needs gamma < 1"):
        dp.value_iteration(examples.random_walk(), epsilon=0.1)
    with pytest.raises(ValueError, match="synchronous sweeps"):
        dp.value_iteration(mdp, epsilon=0.1, in_place=True)
    # gamma = 0: one sweep is exact, V* = max_a R.
    result = dp.value_iteration(examples.gridworld_5x5(0.0), epsilon=0.1)
    assert result.iterations == 1


def test_value_iteration_with_gamma_1_refuses_at_once_without_an_end(monkeypatch):
    # Two states that swap forever and pay 1: no zero-reward absorbing state.
    P = np.zeros((2, 1, 2))
    P[0, 0, 1] = P[1, 0, 0] = 1.0
    cycle = rl.MDP(P, [[1.0], [1.0]], 1.0, ["ping", "pong"])
    for solve in (dp.value_iteration, lambda m: dp.modified_policy_iteration(m, 2)):
        with pytest.raises(ValueError, match=r"gamma=1.*\['ping', 'pong'\] cannot"):
            solve(cycle)
    # A fixed number of sweeps is always defined.
    np.testing.assert_array_equal(dp.value_iteration(cycle, max_sweeps=3).V, [3, 3])
    # One state that can choose to leave for the end is fine.
    P = np.zeros((2, 2, 2))
    P[0, 0, 0] = P[0, 1, 1] = P[1, :, 1] = 1.0
    ok = rl.MDP(P, [[1.0, 0.0], [0.0, 0.0]], 1.0, terminal=[False, True])
    monkeypatch.setattr(rl.models, "SWEEP_LIMIT", 100)
    with pytest.raises(ValueError, match="did not converge"):
        dp.value_iteration(ok)  # ... but staying pays +1 forever: V diverges
    ok_cost = rl.MDP(P, [[-1.0, 0.0], [0.0, 0.0]], 1.0, terminal=[False, True])
    np.testing.assert_array_equal(dp.value_iteration(ok_cost).V, [0.0, 0.0])


# --- behaviour only a notebook used to check (issue 10's surviving mutants) -------


def chain_mdp(n):
    """n states in a row, "stay" (0) or "right" (1); the last state is terminal
    and entering it pays 1. From the uniform policy, policy iteration needs
    ``policy_iteration(...).iterations`` evaluations."""
    P = np.zeros((n, 2, n))
    R = np.zeros((n, 2))
    for s in range(n - 1):
        P[s, 0, s] = 1.0
        P[s, 1, s + 1] = 1.0
    P[n - 1, :, n - 1] = 1.0
    R[n - 2, 1] = 1.0
    return rl.MDP(P, R, 0.9, terminal=np.arange(n) == n - 1)


def test_policy_iteration_max_iterations_is_inclusive():
    mdp = chain_mdp(6)
    needed = dp.policy_iteration(mdp).iterations
    assert needed >= 2
    assert dp.policy_iteration(mdp, max_iterations=needed).iterations == needed
    with pytest.raises(ValueError, match=f"did not stabilise in {needed - 1} steps"):
        dp.policy_iteration(mdp, max_iterations=needed - 1)


def test_proper_greedy_keeps_lowest_index_ties_when_discounted():
    # Every reward is 0, so every action ties with Q* = 0. With gamma < 1 the
    # greedy policy keeps the lowest index ("stay"); with gamma = 1 it is steered
    # towards the terminal state ("right").
    P = np.zeros((3, 2, 3))
    for s in range(2):
        P[s, 0, s] = 1.0
        P[s, 1, s + 1] = 1.0
    P[2, :, 2] = 1.0
    terminal = np.array([False, False, True])
    for gamma, action in ((0.9, 0), (1.0, 1)):
        mdp = rl.MDP(P, np.zeros((3, 2)), gamma, terminal=terminal)
        policy = dp.value_iteration(mdp).policy
        np.testing.assert_array_equal(policy[:2].argmax(axis=1), [action, action])


# -- read-only results, PI's tolerance, gamma = 1 refusals, MPI's arguments ------------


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
    monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
    mdp = examples.russell_norvig_4x3()
    assert not mdp.storage.dense_kernel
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


# --- the public Bellman operators ----------------------------------------------------


@pytest.mark.parametrize("make", MDP_EXAMPLES)
@pytest.mark.parametrize("kernel", ["dense", "sparse"])
def test_bellman_operators_are_what_the_algorithms_compose(make, kernel, monkeypatch):
    mdp = make()
    if kernel == "sparse":
        monkeypatch.setattr(_storage, "DENSE_KERNEL_LIMIT", 0)
        mdp = sparse_twin(mdp)
        assert not mdp.storage.dense_kernel
    rng = np.random.default_rng(0)
    V = rng.normal(size=mdp.n_states)
    Q = rl.q_from_v(mdp, V)
    np.testing.assert_allclose(dp.T_star(mdp, V), Q.max(axis=1), rtol=1e-12)
    pi = rl.uniform_policy(mdp)
    np.testing.assert_allclose(dp.T_pi(mdp, pi, V), mdp.mrp(pi).backup(V), rtol=1e-12)
    np.testing.assert_array_equal(dp.greedy(mdp, V), rl.greedy_policy(mdp, V))
    # value iteration's V* is a fixed point of T_*, its policy greedy in V*
    best = dp.value_iteration(mdp)
    scale = max(1.0, np.abs(best.V).max())
    np.testing.assert_allclose(
        dp.T_star(mdp, best.V), best.V, rtol=0, atol=1e-8 * scale
    )
    # evaluate gives the fixed point of T_pi (the value of the optimal policy: V*)
    V_pi = dp.evaluate(mdp, best.policy)
    np.testing.assert_allclose(V_pi, best.V, rtol=0, atol=1e-8 * scale)
    np.testing.assert_allclose(
        dp.T_pi(mdp, best.policy, V_pi), V_pi, rtol=0, atol=1e-8 * scale
    )


def test_bellman_operators_refuse_bad_input():
    grid = rl.examples.gridworld_4x4()
    with pytest.raises(TypeError, match="expected an MDP"):
        dp.T_star(rl.examples.student_mrp(), np.zeros(5))
    with pytest.raises(ValueError, match="V"):
        dp.T_star(grid, np.zeros(3))
    with pytest.raises(ValueError, match="V"):
        dp.T_pi(grid, rl.uniform_policy(grid), [np.nan] * 16)
    with pytest.raises(ValueError):
        dp.evaluate(grid, np.ones((16, 3)))
    # T_star does not write into the caller's array
    V = np.zeros(16)
    dp.T_star(grid, V)
    np.testing.assert_array_equal(V, 0.0)
