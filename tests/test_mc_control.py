"""Blackjack (rlnotes.blackjack): exact DP, the simulator against gymnasium, MC ES."""

import gymnasium
import numpy as np
import pytest

from rlnotes import blackjack as bj


def book_figure_5_2():
    """pi_* as S&B draw it in Figure 5.2 (rows: sums 12..21, columns: A, 2..10)."""
    pi = np.full(bj.SHAPE, bj.STICK)
    pi[0, :5, :] = bj.HIT  # no usable ace, 12..16: hit against A and 7..10
    pi[0, :5, 1:6] = bj.STICK
    pi[0, 0, 1:3] = bj.HIT  # 12 hits against 2 and 3 as well
    pi[1, :6, :] = bj.HIT  # usable ace: hit up to 17
    pi[1, 6, [0, 8, 9]] = bj.HIT  # 18 hits against A, 9, 10
    return pi


def test_exact_optimum_is_the_books_figure_5_2():
    np.testing.assert_array_equal(bj.exact().pi, book_figure_5_2())


def test_exact_values_satisfy_bellman_and_bounds():
    ex = bj.exact()
    np.testing.assert_allclose(ex.V, ex.Q.max(axis=-1))
    assert np.all(np.abs(ex.Q) <= 1)
    # sticking on 21 never loses: it wins unless the dealer also reaches 21
    assert np.all(ex.Q[:, 9, :, bj.STICK] > 0.6)
    # hitting a hard 21 always busts
    np.testing.assert_allclose(ex.Q[0, 9, :, bj.HIT], -1.0)


def test_policy_values_stick_on_20():
    pi = bj.stick_on(20)
    ex = bj.exact(pi)
    np.testing.assert_allclose(
        ex.V, np.take_along_axis(ex.Q, pi[..., None], axis=-1)[..., 0]
    )
    assert np.all(ex.V <= bj.exact().V + 1e-12)
    # the naturals dealt into (21, usable ace) raise what MC averages there
    assert np.all(ex.V_visits[1, 9] > ex.V[1, 9])
    np.testing.assert_array_equal(ex.V_visits[0], ex.V[0])


def test_mc_prediction_converges_to_the_visit_values():
    pi = bj.stick_on(20)
    V = bj.mc_prediction(pi, 200_000, seed=1, checkpoints=(1000,))
    assert set(V) == {1000, 200_000}
    err = V[200_000] - bj.exact(pi).V_visits
    assert np.sqrt(np.mean(err**2)) < 0.05
    assert np.sqrt(np.nanmean((V[1000] - bj.exact(pi).V_visits) ** 2)) > 0.1


def test_mc_es_finds_the_optimum_where_it_matters():
    out = bj.mc_es(400_000, seed=0, batch=5000)
    Q, pi, N = out[400_000]
    ex = bj.exact()
    gap = np.abs(ex.Q[..., bj.HIT] - ex.Q[..., bj.STICK])
    assert np.all(pi[gap > 0.05] == ex.pi[gap > 0.05])
    assert N.sum() >= 400_000 and N.min() > 0
    assert np.abs(Q - ex.Q).max() < 0.2


def test_mc_es_batch_one_is_per_episode_improvement():
    # determinism and at least one visit per episode do not depend on the count:
    # 1000 episodes, one at a time (batch=1 costs ~1 ms per episode)
    a = bj.mc_es(1000, seed=4, batch=1)[1000]
    b = bj.mc_es(1000, seed=4, batch=1)[1000]
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    assert a[2].sum() >= 1000


def test_simulator_matches_gymnasium_from_the_deal():
    """Reward frequencies of stick-on-20 from the deal: gymnasium vs the simulator."""
    pi = bj.stick_on(20)
    env = gymnasium.make("Blackjack-v1", sab=True).unwrapped
    env.reset(seed=3)
    n = 3000
    gym_rewards = np.array([bj.gymnasium_episode(env, pi)[1] for _ in range(n)])
    *_, rewards = bj.play(pi, 200_000, seed=3)
    for r in (-1, 0, 1):
        p_sim = np.mean(rewards == r)
        se = np.sqrt(p_sim * (1 - p_sim) / n)
        assert abs(np.mean(gym_rewards == r) - p_sim) < 4 * se


def test_gymnasium_exploring_start_matches_exact_q():
    env = gymnasium.make("Blackjack-v1", sab=True).unwrapped
    env.reset(seed=5)
    ex = bj.exact()
    for start, action in [((0, 13, 2), bj.STICK), ((1, 18, 9), bj.HIT)]:
        visited, _ = bj.gymnasium_episode(env, bj.stick_on(20), start, action)
        assert visited[0] == (start[0], start[1] - 12, start[2] - 1)
        G = [bj.gymnasium_episode(env, ex.pi, start, action)[1] for _ in range(1500)]
        q = ex.Q[start[0], start[1] - 12, start[2] - 1, action]
        assert abs(np.mean(G) - q) < 4 * np.std(G) / np.sqrt(len(G))


def test_naturals_are_dealt_and_paid():
    ep, s, a, reward = bj.play(bj.stick_on(20), 100_000, seed=2)
    first = np.r_[True, ep[1:] != ep[:-1]]
    natural_state = 100 + 90  # usable ace, 21, any dealer card
    at_21 = (s[first] >= natural_state) & (s[first] < natural_state + 10)
    assert 0.03 < at_21.mean() < 0.06  # P(natural) = 2 * 1/13 * 4/13 = 0.047
    assert set(np.unique(reward)) == {-1.0, 0.0, 1.0}


@pytest.mark.parametrize(
    "call",
    [
        lambda: bj.play(np.zeros((2, 10)), 10),
        lambda: bj.play(np.full(bj.SHAPE, 2), 10),
        lambda: bj.mc_prediction(bj.stick_on(20), 10, checkpoints=(20,)),
        lambda: bj.mc_es(0),
    ],
)
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()


def test_bad_types_raise_type_error():
    with pytest.raises(TypeError):
        bj.mc_es(10.5)
    with pytest.raises(TypeError):
        bj.stick_on("20")


def _transitions(walk):
    from rlnotes.loop import Transition

    return [
        Transition(s, 0, float(s1 == 6), s1, s1 in (0, 6), False)
        for s, s1 in zip(walk[:-1], walk[1:], strict=True)
    ]


def test_random_walk_batches_are_the_exact_batch_limits():
    from rlnotes import batch

    out = batch.random_walk_batches(runs=4, episodes=12, seed=3)
    for k, walks in enumerate(out["walks"]):
        assert len(walks) == 12 and all(w[0] == 3 and w[-1] in (0, 6) for w in walks)
        episodes = [_transitions(w) for w in walks]
        ce = batch.certainty_equivalence(episodes, 7, V0=0.5)
        means = batch.sample_means(episodes, 7, V0=0.5)
        np.testing.assert_allclose(out["V_TD"][k, 1:6], ce[1:6], atol=1e-12)
        np.testing.assert_allclose(out["V_MC"][k, 1:6], means[1:6], atol=1e-12)
        # and batch TD(0) itself converges to the same values
        td = batch.batch_td0(episodes, 7, alpha=0.01, V0=0.5)
        np.testing.assert_allclose(td[1:6], ce[1:6], atol=1e-6)


def test_random_walk_batches_td_beats_mc():
    from rlnotes import batch

    out = batch.random_walk_batches(runs=30, episodes=60, seed=0)
    assert out["TD"][0] == out["MC"][0]
    assert np.mean(out["TD"][20:] < out["MC"][20:]) > 0.9
    with pytest.raises(ValueError):
        batch.random_walk_batches(runs=0)


def test_on_policy_mc_control_epsilon_greedy_and_glie():
    ex = bj.exact()
    gap = np.abs(ex.Q[..., bj.HIT] - ex.Q[..., bj.STICK])
    Q, pi, N = bj.mc_control(300_000, seed=0, epsilon=0.1, batch=5000)[300_000]
    assert N.min() > 0  # epsilon-soft: every pair is tried
    assert (pi == ex.pi).sum() >= 170
    assert np.all(pi[gap > 0.7] == ex.pi[gap > 0.7])
    # 1/k decays so fast that some pairs are never tried in 300 000 episodes
    *_, N_glie = bj.mc_control(300_000, seed=0, epsilon="glie", batch=5000)[300_000]
    assert (N_glie == 0).sum() > (N == 0).sum()
    with pytest.raises(ValueError):
        bj.mc_control(10, epsilon="1/k")
    with pytest.raises(ValueError):
        bj.mc_control(10, epsilon=1.5)
