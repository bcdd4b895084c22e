"""Off-policy learning (rlnotes.learn.offpolicy, rlnotes.experiments.offpolicy and
rlnotes.games.blackjack.off_policy_mc_control): the importance-sampling estimators and
S&B's Examples 5.4 and 5.5, off-policy MC control on blackjack, and n-step tree
backup / IS n-step SARSA against a line-by-line transcription of S&B's boxes."""

import numpy as np
import pytest

import rlnotes as rl
from rlnotes import blackjack as bj
from rlnotes import examples, experiments
from rlnotes import offpolicy as op

# --- Example 5.4 ------------------------------------------------------------------


def test_example_5_4_value_is_the_books():
    # S&B print -0.27726, "determined by separately generating one-hundred million
    # episodes using the target policy and averaging their returns": a sample mean
    # of returns in [-1, 1], so its standard error is at most
    # sqrt(1 - v^2) / 10^4 < 1e-4. The exact DP value must lie within 2 of those.
    v = experiments.example_5_4_value()
    se = np.sqrt(1 - v**2) / 1e4
    assert abs(v - (-0.27726)) < 2 * se
    assert round(v, 4) == -0.2772  # the digits the chapter prints
    assert v == bj.exact(bj.stick_on(20)).V[1, 1, 1]


def test_example_5_4_value_matches_sampling_the_target_policy():
    # 200 000 episodes of "stick on 20" from the state: standard error < 0.0023
    ep, s, a, reward = bj.play_random(200_000, seed=5, start=(1, 13, 2))
    assert (s[:200_000] == 111).all()
    pi = np.eye(2)[np.asarray(bj.stick_on(20)).ravel()]
    rho = op.importance_ratios(pi, np.full((200, 2), 0.5), ep, s, a, 200_000)
    # the ratios are 0 or 2^T and their mean is 1 (E_b[rho] = 1)
    assert set(np.unique(rho)) <= {0.0} | {2.0**k for k in range(1, 10)}
    assert abs(rho.mean() - 1) < 0.02
    assert abs(op.ordinary_is(rho, reward)[-1] - experiments.example_5_4_value()) < 0.02


def test_weighted_mse_below_ordinary_at_fixed_seed():
    r = experiments.figure_5_3(runs=100, episodes=10_000, seed=0)  # S&B's 100 runs
    mo, mw = r.mse("ordinary"), r.mse("weighted")
    for n in (1, 10, 100, 1000, 10_000):
        assert mw[n - 1] < mo[n - 1], n
    assert mw[:1000].mean() < mo[:1000].mean()
    assert mo[-1] < 0.01  # both go to 0, as in Figure 5.3
    assert r.value == experiments.example_5_4_value()


# --- the estimators -------------------------------------------------------------


def test_estimators_by_hand():
    rho, G = np.array([0.0, 4.0, 2.0, 0.0]), np.array([1.0, 1.0, -1.0, 1.0])
    np.testing.assert_allclose(op.ordinary_is(rho, G), [0, 2, 2 / 3, 0.5])
    np.testing.assert_allclose(op.weighted_is(rho, G), [0, 1, 1 / 3, 1 / 3])


def test_incremental_weighted_is_equals_the_ratio_of_sums():
    rng = np.random.default_rng(3)
    rho = rng.choice([0.0, 0.5, 2.0, 8.0], 500)
    G = rng.normal(size=500)
    np.testing.assert_allclose(
        op.weighted_is_incremental(rho, G), op.weighted_is(rho, G), rtol=1e-12
    )


def test_weighted_is_of_one_episode_is_its_return():
    # the bias of weighted IS: after one episode with rho > 0 it is G, whatever rho
    np.testing.assert_array_equal(op.weighted_is([7.0], [0.3]), [0.3])


def test_importance_ratios_need_coverage():
    with pytest.raises(ValueError, match="cover"):
        op.importance_ratios([[1.0, 0.0]], [[0.0, 1.0]], [0], [0], [0], 1)
    with pytest.raises(ValueError, match="rho"):
        op.ordinary_is([-1.0], [1.0])
    with pytest.raises(ValueError, match="which"):
        experiments.figure_5_3(1, 10).mse("both")


# --- Example 5.5 ------------------------------------------------------------------


def test_infinite_variance_mdp():
    mdp = examples.infinite_variance()
    V = mdp.mrp([[1.0, 0.0], [1.0, 0.0]]).values()
    assert V[0] == pytest.approx(1.0)  # v_pi(s) = 1 (Example 5.5)
    assert mdp.R[0, 0] == pytest.approx(0.1) and mdp.R[0, 1] == 0.0


def test_example_5_5_returns_distribution():
    rho, G = experiments.example_5_5_returns(400_000, seed=2)
    # P(all left, length k) = 0.45^(k - 1) 0.05 under b; rho = 2^k there
    for k in (1, 2, 3):
        p = np.mean((G == 1) & (rho == 2.0**k))
        assert p == pytest.approx(0.45 ** (k - 1) * 0.05, abs=3e-3)
    assert np.all(rho[G == 0] == 0)
    # the weighted estimate is exactly 1 once one all-left episode has been seen
    assert op.weighted_is(rho, G)[-1] == 1.0


def test_example_5_5_block_sums_match_the_episodes():
    # blocks of one and two episodes: the exact distribution of rho G and its sums;
    # exact_lengths=1 sends every all-left episode of length >= 2 through the tail
    p = {2.0**k: 0.45 ** (k - 1) * 0.05 for k in range(1, 12)}
    pair = {4.0: 2 * p[4.0] * 10 / 11 + p[2.0] ** 2, 6.0: 2 * p[2.0] * p[4.0]}
    for exact in (1, 60):
        total, hits = experiments.example_5_5_block_sums(
            np.ones(400_000, dtype=int), seed=3, exact_lengths=exact
        )
        assert set(np.unique(hits)) == {0, 1} and np.all((total > 0) == (hits > 0))
        for value, prob in list(p.items())[:4]:
            assert np.mean(total == value) == pytest.approx(prob, abs=2e-3)
        two, _ = experiments.example_5_5_block_sums(
            np.full(400_000, 2), seed=4, exact_lengths=exact
        )
        for value, prob in pair.items():
            assert np.mean(two == value) == pytest.approx(prob, abs=2e-3)
    with pytest.raises(ValueError, match="sizes"):
        experiments.example_5_5_block_sums([1.5])
    with pytest.raises(ValueError, match="exact_lengths"):
        experiments.example_5_5_block_sums([1], exact_lengths=0)


def test_example_5_5_block_sums_of_many_episodes():
    # 10^8 episodes in one block: about 1/11 of them all-left, rho G summing to
    # the number of all-left episodes of length k times 2^k
    total, hits = experiments.example_5_5_block_sums([10**8] * 20, seed=5)
    assert np.abs(hits / 10**8 - 1 / 11).max() < 1e-4  # sd 2.9e-5
    assert np.all(total >= 2 * hits) and np.median(total) / 10**8 < 1.0


def test_figure_5_4_ordinary_is_far_from_one():
    n, o, w = experiments.figure_5_4(runs=10, episodes=100_000, seed=0)
    assert n[0] == 1 and n[-1] == 100_000 and np.all(n[:100] == np.arange(1, 101))
    assert np.all(w[:, -1] == 1.0)
    assert np.abs(o[:, -1] - 1).max() > 0.05  # after 10^5 episodes: not converged


def test_figure_5_4_weighted_settles_at_the_first_all_left_episode():
    # the chapter prints, per run, the episode from which weighted IS is exactly 1:
    # it must be the run's first episode with rho > 0, whose block is that episode
    n, o, w = experiments.figure_5_4(runs=10, episodes=1000, seed=0)
    for row, est in zip(w, o, strict=True):
        first = n[(row == 1.0).argmax()]
        assert first <= 100 and np.all(row[n >= first] == 1.0)
        assert np.all(row[n < first] == 0.0) and np.all(est[n < first] == 0.0)
        assert est[n == first][0] * first in 2.0 ** np.arange(1, 60)


def test_figure_5_4_published_numbers():
    # the chapter's Figure 5.4 cell: S&B's ten runs of 10^8 episodes, seed 0
    n, o, w = experiments.figure_5_4(runs=10, episodes=10**8, seed=0)
    assert n[-1] == 10**8
    assert (round(o[:, -1].min(), 3), round(o[:, -1].max(), 3)) == (0.851, 1.034)
    settled = n[(w == 1.0).argmax(axis=1)].tolist()
    assert settled == [3, 28, 11, 3, 4, 5, 12, 9, 29, 13]


# --- off-policy MC control on blackjack -------------------------------------------


def test_blackjack_mc_control_finds_most_of_pi_star():
    out = bj.off_policy_mc_control(200_000, seed=0, batch=10_000, checkpoints=[20_000])
    optimum = bj.exact()
    Q, pi, C = out[200_000]
    assert (C > 0).all()  # the random behaviour tries every pair
    agree20 = (out[20_000][1] == optimum.pi).sum()
    agree = (pi == optimum.pi).sum()
    assert agree >= 180 and agree > agree20
    # the learned policy loses little against pi_* (mean over the 200 states)
    assert (optimum.V - bj.exact(pi).V).mean() < 0.02


def test_blackjack_mc_control_published_comparison():
    # the chapter's run (seed 0): off-policy control loses less value than
    # on-policy (epsilon = 0.1) at every checkpoint, 0.0069 against 0.0131 at the end
    marks = [5_000, 10_000, 20_000, 50_000, 100_000, 200_000, 500_000]
    optimum = bj.exact()
    off = bj.off_policy_mc_control(500_000, seed=0, batch=10_000, checkpoints=marks)
    on = bj.mc_control(500_000, seed=0, epsilon=0.1, batch=10_000, checkpoints=marks)
    lost_off = [(optimum.V - bj.exact(off[n][1]).V).mean() for n in marks]
    lost_on = [(optimum.V - bj.exact(on[n][1]).V).mean() for n in marks]
    assert all(a < b for a, b in zip(lost_off, lost_on, strict=True))
    assert (round(lost_off[-1], 4), round(lost_on[-1], 4)) == (0.0069, 0.0131)
    # the learnt policy's mistakes: 12 states, two of them soft 12s
    wrong = np.argwhere(off[500_000][1] != optimum.pi)
    assert len(wrong) == 12
    assert {(1, 0, 2), (1, 0, 3)} <= {tuple(x) for x in wrong.tolist()}


def test_blackjack_mc_control_weights_by_hand():
    # one batch of 4 episodes: recompute C from the definition
    out = bj.off_policy_mc_control(4, seed=1, batch=4)
    rng = np.random.default_rng(1)
    ep, s, a, reward = bj.play_random(4, rng)
    pi = np.asarray(bj.stick_on(20)).ravel()
    C = np.zeros(400)
    for e in range(4):
        steps = [(si, ai) for ei, si, ai in zip(ep, s, a, strict=True) if ei == e]
        W = 1.0
        for si, ai in reversed(steps):
            C[2 * si + ai] += W
            if ai != pi[si]:
                break
            W *= 2.0
    np.testing.assert_array_equal(out[4][2].ravel(), C)


def test_play_random_validates_start():
    with pytest.raises(ValueError, match="start"):
        bj.play_random(1, start=(1, 25, 2))
    with pytest.raises(TypeError, match="start"):
        bj.play_random(1, start="soft 13")


def test_play_random_acts_at_random():
    ep, s, a, reward = bj.play_random(20_000, seed=0)
    assert abs(a.mean() - 0.5) < 0.02


# --- n-step tree backup and IS n-step SARSA ----------------------------------------


def _episodes(st, row):
    """Row ``row`` of Streams as a list of episodes of (s, a, r, s1) steps."""
    out, cur = [], []
    for t in range(st.length[row]):
        cur.append((st.s[row, t], st.a[row, t], st.r[row, t], st.s1[row, t]))
        if st.done[row, t]:
            out.append(cur)
            cur = []
    return out


def _unpacked(st, row):
    """Each episode of row ``row`` as S&B index it: ``T``, ``S_0..S_T``,
    ``A_0..A_{T-1}`` and ``R_1..R_T`` (``R[0]`` unused)."""
    for episode in _episodes(st, row):
        S = [x[0] for x in episode] + [episode[-1][3]]
        A = [x[1] for x in episode]
        yield len(episode), S, A, [None] + [x[2] for x in episode]


def _greedy(Q, s):
    best = Q[s] == Q[s].max()
    return best / best.sum()


def _reference_tree_backup(mdp, st, row, target, n, alpha):
    """S&B's n-step tree backup box, line by line, for one run."""
    Q = np.zeros((mdp.n_states, mdp.n_actions))
    gamma = mdp.gamma

    def pi(s):
        return _greedy(Q, s) if isinstance(target, str) else target[s]

    for T, S, A, R in _unpacked(st, row):
        for t in range(T + n - 1):
            tau = t - n + 1
            if tau < 0:
                continue
            if t + 1 >= T:
                G = R[T]
            else:
                G = R[t + 1] + gamma * pi(S[t + 1]) @ Q[S[t + 1]]
            for k in range(min(t, T - 1), tau, -1):
                p = pi(S[k])
                rest = p @ Q[S[k]] - p[A[k]] * Q[S[k], A[k]]
                G = R[k] + gamma * rest + gamma * p[A[k]] * G
            Q[S[tau], A[tau]] += alpha * (G - Q[S[tau], A[tau]])
            if tau == T - 1:
                break
    return Q


def _reference_sarsa(mdp, st, row, target, b, n, alpha):
    """S&B's off-policy n-step SARSA box, line by line, for one run."""
    Q = np.zeros((mdp.n_states, mdp.n_actions))
    gamma = mdp.gamma

    def pi(s):
        return _greedy(Q, s) if isinstance(target, str) else target[s]

    for T, S, A, R in _unpacked(st, row):
        for tau in range(T):
            rho = 1.0
            for i in range(tau + 1, min(tau + n, T - 1) + 1):
                rho *= pi(S[i])[A[i]] / b[S[i], A[i]]
            G = sum(
                gamma ** (i - tau - 1) * R[i]
                for i in range(tau + 1, min(tau + n, T) + 1)
            )
            if tau + n < T:
                G += gamma**n * Q[S[tau + n], A[tau + n]]
            Q[S[tau], A[tau]] += alpha * rho * (G - Q[S[tau], A[tau]])
    return Q


@pytest.fixture(scope="module")
def walk():
    mdp = examples.random_walk(gamma=0.9)
    b = rl.uniform_policy(mdp)
    st = op.behaviour_streams(mdp, b, runs=3, episodes=15, start=3, seed=4)
    return mdp, b, st


@pytest.mark.parametrize("n", [1, 2, 3, 5])
@pytest.mark.parametrize("kind", ["fixed", "greedy"])
def test_tree_backup_is_the_books_algorithm(walk, n, kind):
    mdp, b, st = walk
    target = np.tile([0.3, 0.7], (mdp.n_states, 1)) if kind == "fixed" else "greedy"
    Q = op.tree_backup(mdp, st, target, n, 0.3)
    for row in range(3):
        ref = _reference_tree_backup(mdp, st, row, target, n, 0.3)
        np.testing.assert_allclose(Q[row], ref, atol=1e-12)


@pytest.mark.parametrize("n", [1, 2, 4])
@pytest.mark.parametrize("kind", ["fixed", "greedy"])
def test_n_step_sarsa_is_the_books_algorithm(walk, n, kind):
    mdp, b, st = walk
    target = np.tile([0.3, 0.7], (mdp.n_states, 1)) if kind == "fixed" else "greedy"
    Q = op.n_step_sarsa(mdp, st, target, b, n, 0.1)
    for row in range(3):
        ref = _reference_sarsa(mdp, st, row, target, b, n, 0.1)
        np.testing.assert_allclose(Q[row], ref, atol=1e-12)


def test_one_step_tree_backup_is_expected_sarsa(walk):
    mdp, b, st = walk
    pi = np.tile([0.2, 0.8], (mdp.n_states, 1))
    Q = np.zeros((mdp.n_states, mdp.n_actions))
    for s, a, r, s1 in (x for ep in _episodes(st, 0) for x in ep):
        target = r + mdp.gamma * (0.0 if mdp.terminal[s1] else pi[s1] @ Q[s1])
        Q[s, a] += 0.5 * (target - Q[s, a])
    np.testing.assert_allclose(op.tree_backup(mdp, st, pi, 1, 0.5)[0], Q, atol=1e-12)


def test_tree_backup_learns_q_pi_off_policy():
    mdp = examples.random_walk()
    pi = np.tile([0.1, 0.9], (mdp.n_states, 1))
    q = rl.q_from_v(mdp, mdp.mrp(pi).values())
    st = op.behaviour_streams(mdp, rl.uniform_policy(mdp), 20, 400, start=3, seed=0)
    Q = op.tree_backup(mdp, st, pi, 3, 0.1)
    # deterministic moves and rewards: a target's only noise is which actions b took,
    # and it vanishes as Q -> q_pi (Theorem 11.6), so constant-alpha tree backup
    # converges to q_pi itself (here to within 1e-6 in 400 episodes)
    np.testing.assert_allclose(
        Q[:, 1:6], np.broadcast_to(q[1:6], (20, 5, 2)), atol=1e-3
    )


def test_off_policy_study_tree_backup_beats_importance_sampling():
    mdp = examples.random_walk()
    pi = np.tile([0.1, 0.9], (mdp.n_states, 1))
    out = experiments.off_policy_study(
        mdp, pi, rl.uniform_policy(mdp), 3, ns=(4,), alphas=(0.4,), runs=50
    )
    assert out["tree backup", 4][0] < out["IS n-step SARSA", 4][0]


def test_off_policy_study_published_claims():
    # the chapter's tree-backup figure (seed 0): tree backup is best at alpha = 1
    # for every n and beats IS there; at alpha = 0.1 IS with n = 4 is lowest of all
    mdp = examples.random_walk()
    pi = np.tile([0.1, 0.9], (mdp.n_states, 1))
    alphas = (0.1, 0.2, 0.4, 0.6, 0.8, 1.0)
    out = experiments.off_policy_study(
        mdp, pi, rl.uniform_policy(mdp), 3, ns=(1, 2, 4), alphas=alphas, seed=0
    )
    for n in (1, 2, 4):
        tb, is_ = out["tree backup", n], out["IS n-step SARSA", n]
        assert tb.argmin() == len(alphas) - 1 and tb.min() < is_.min()
    assert min(out, key=lambda key: out[key][0]) == ("IS n-step SARSA", 4)
    best_is = [alphas[out["IS n-step SARSA", n].argmin()] for n in (1, 2, 4)]
    assert best_is == [0.6, 0.4, 0.2]


def test_bad_inputs_name_the_argument(walk):
    mdp, b, st = walk
    with pytest.raises(ValueError, match="target"):
        op.tree_backup(mdp, st, "soft", 1, 0.1)
    with pytest.raises(ValueError, match="alpha"):
        op.tree_backup(mdp, st, b, 1, 1.5)
    with pytest.raises(TypeError, match="streams"):
        op.n_step_sarsa(mdp, None, b, b, 1, 0.1)
    with pytest.raises(ValueError, match="start"):
        op.behaviour_streams(mdp, b, 1, 1, start=0)
