"""Blackjack (rlnotes.games.blackjack): exact DP, the simulator vs gymnasium, MC ES."""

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


def _gymnasium_on_cards(env, cards, actions, monkeypatch):
    """Play ``Blackjack-v1`` (sab) dealing ``cards`` (one row per episode) through
    the module's ``draw_card``; ``actions(i, obs, k)`` is the k-th decision's action
    of episode ``i``. Returns per episode: the decision states (flat index), the
    rewards and terminations of every step, and the number of cards used."""
    from gymnasium.envs.toy_text import blackjack as gym_bj

    row, used = [None], [0]

    def draw_card(np_random):
        card = int(row[0][used[0]])
        used[0] += 1
        return card

    monkeypatch.setattr(gym_bj, "draw_card", draw_card)
    out = []
    for i, cards_i in enumerate(cards):
        row[0], used[0] = cards_i, 0
        obs, _ = env.reset()
        states, rewards, terminations, terminated = [], [], [], False
        while not terminated:
            total, up, usable = obs
            if total < 12:  # the player always hits below 12: not a decision
                a = bj.HIT
            else:
                states.append(100 * int(usable) + 10 * (total - 12) + up - 1)
                a = actions(i, obs, len(states) - 1)
            obs, r, terminated, truncated, _ = env.step(a)
            assert not truncated
            rewards.append(r)
            terminations.append(terminated)
        out.append((states, rewards, terminations, used[0]))
    return out


def _per_episode(ep, values):
    """The simulator's flat decisions (ordered by round) split by episode."""
    order = np.argsort(ep, kind="stable")
    return np.split(values[order], np.flatnonzero(np.diff(ep[order])) + 1)


def _first_decisions(ep, s):
    """Each episode's first decision state (the simulator orders by round)."""
    _, first = np.unique(ep, return_index=True)
    return s[first]


@pytest.mark.parametrize("policy", ["stick-on-20", "stick-on-17", "random", "uniform"])
def test_simulator_deals_like_gymnasium_card_for_card(policy, monkeypatch):
    """The same cards through Blackjack-v1 (sab=True) and the simulator: the same
    decision states, actions, rewards and ends, deal by deal."""
    n, rng = 4000, np.random.default_rng(11)
    cards = np.minimum(rng.integers(1, 14, (n, 40)), 10)  # the infinite deck
    env = gymnasium.make("Blackjack-v1", sab=True).unwrapped
    env.reset(seed=0)
    if policy == "uniform":  # act at random: the simulator's epsilon = 1 branch
        pi = bj.stick_on(20).ravel()
        ep, s, a, reward = bj._simulate(
            np.random.default_rng(5), pi, n, epsilon=np.ones(n), cards=cards
        )
    else:
        pi = {
            "stick-on-20": bj.stick_on(20),
            "stick-on-17": bj.stick_on(17),
            "random": rng.integers(0, 2, bj.SHAPE),  # a random deterministic policy
        }[policy]
        ep, s, a, reward = bj.play(pi, n, cards=cards)
    assert np.array_equal(np.unique(ep), np.arange(n))  # every deal has a decision
    states = _per_episode(ep, s)
    acts = _per_episode(ep, a)
    if policy == "uniform":
        assert 0.45 < a.mean() < 0.55

        def choose(i, obs, k):
            return int(acts[i][k])  # replay the simulator's random actions
    else:
        flat = np.asarray(pi).ravel()

        def choose(i, obs, k):
            total, up, usable = obs
            return int(flat[100 * int(usable) + 10 * (total - 12) + up - 1])

    played = _gymnasium_on_cards(env, cards, choose, monkeypatch)
    decisions = 0
    for i, (g_states, g_rewards, g_ends, g_used) in enumerate(played):
        assert g_states == states[i].tolist(), i
        decisions += len(g_states)
        assert g_rewards[-1] == reward[i], i
        assert all(r == 0 for r in g_rewards[:-1])  # blackjack pays at the end only
        assert g_ends == [False] * (len(g_ends) - 1) + [True]
        if policy != "uniform":
            assert acts[i].tolist() == [int(pi.ravel()[x]) for x in g_states]
        assert g_used <= cards.shape[1]
    assert decisions == len(s)
    # every outcome occurs, and the deals exercise naturals, busts and dealer draws
    assert set(np.unique(reward)) == {-1.0, 0.0, 1.0}
    assert sum(g[3] > 4 for g in played) > n / 2


def _start_distribution():
    """P(first decision state) from the deal, by enumeration: the player's two
    cards, then hits below 12; the dealer's card independent. Shape (2, 10, 10)."""
    p_card = {c: (4 if c == 10 else 1) / 13 for c in range(1, 11)}
    player = np.zeros((2, 10))

    def hit_until_12(hand, ace, p):
        value = hand + 10 if ace and hand <= 11 else hand
        if value >= 12:
            player[int(ace and hand <= 11), value - 12] += p
            return
        for c, q in p_card.items():
            hit_until_12(hand + c, ace or c == 1, p * q)

    for c0, p0 in p_card.items():
        for c1, p1 in p_card.items():
            hit_until_12(c0 + c1, c0 == 1 or c1 == 1, p0 * p1)
    dealer = np.array([p_card[d] for d in range(1, 11)])
    return player[:, :, None] * dealer


def test_starting_states_are_distributed_alike():
    """The first decision state from the deal: gymnasium's own draws and the
    simulator's against the exact distribution (chi-square, 199 dof)."""
    from scipy import stats

    expected = _start_distribution()
    assert expected.sum() == pytest.approx(1.0)
    assert expected.min() > 0  # every one of the 200 states can start an episode
    env = gymnasium.make("Blackjack-v1", sab=True).unwrapped
    env.reset(seed=21)
    n_gym, gym_counts = 10_000, np.zeros(bj.SHAPE)
    for _ in range(n_gym):
        (total, up, usable), _ = env.reset()
        while total < 12:
            (total, up, usable), *_ = env.step(bj.HIT)
        gym_counts[int(usable), total - 12, up - 1] += 1
    ep, s, _, _ = bj.play(bj.stick_on(20), 200_000, seed=8)
    first = _first_decisions(ep, s)
    sim_counts = np.bincount(first, minlength=200).reshape(bj.SHAPE)
    for counts in (gym_counts, sim_counts):
        n = counts.sum()
        chi2 = ((counts - n * expected) ** 2 / (n * expected)).sum()
        assert stats.chi2.sf(chi2, 199) > 1e-3, chi2
    # and the two samples against each other: a two-sample chi-square
    table = np.stack([gym_counts.ravel(), sim_counts.ravel()])
    assert stats.chi2_contingency(table).pvalue > 1e-3


def test_play_cards_seam_checks_its_input():
    pi = bj.stick_on(20)
    with pytest.raises(ValueError, match="cards must be integers"):
        bj.play(pi, 3, cards=np.full((2, 30), 5))  # one row short
    with pytest.raises(ValueError, match="cards must be integers"):
        bj.play(pi, 2, cards=np.full((2, 30), 11))
    with pytest.raises(ValueError, match="more than its 4 cards"):
        bj.play(pi, 2, cards=np.full((2, 4), 2))  # 2 + 2 < 12: the player must hit
    # fixed deals: dealer 10 + 7, player 10 + 9; sticking on 19 wins, and
    # stick-on-20 hits, drawing the fifth card (a 3 busts)
    ep, s, a, reward = bj.play(bj.stick_on(19), 1, cards=[[10, 7, 10, 9]])
    assert s.tolist() == [10 * (19 - 12) + 9] and a.tolist() == [bj.STICK]
    assert reward.tolist() == [1.0]
    ep, s, a, reward = bj.play(pi, 1, cards=[[10, 7, 10, 9, 3]])
    assert a.tolist() == [bj.HIT] and reward.tolist() == [-1.0]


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
    first = _first_decisions(ep, s)
    assert len(first) == 100_000
    natural_state = 100 + 90  # usable ace, 21, any dealer card
    at_21 = (first >= natural_state) & (first < natural_state + 10)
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
    from rlnotes.learn.loop import Transition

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


@pytest.mark.parametrize(
    "control",
    [
        lambda: bj.mc_es(4000, seed=0, checkpoints=[1000]),
        lambda: bj.mc_control(4000, seed=0, checkpoints=[1000]),
        lambda: bj.off_policy_mc_control(4000, seed=0, checkpoints=[1000]),
    ],
    ids=["mc_es", "mc_control", "off_policy_mc_control"],
)
def test_a_checkpoint_keeps_its_own_counts(control):
    # The counts recorded at episode 1000 are those of then, not a view that later
    # batches go on filling (each episode adds at least one visit or weight).
    out = control()
    early, late = out[1000][2], out[4000][2]
    assert early.sum() < late.sum()
    assert np.all(early <= late)
