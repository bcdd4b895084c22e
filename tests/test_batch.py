"""Batch updating (rlnotes.learn.batch): S&B Example 6.4 and Figure 6.2."""

from itertools import pairwise

import gymnasium as gym
import numpy as np
import pytest

import rlnotes as rl
from rlnotes import batch
from rlnotes.learn.loop import Transition

A, B, END = 0, 1, 2


def step(s, r, s1, terminated):
    return Transition(s, 0, r, s1, terminated, False)


@pytest.fixture
def you_are_the_predictor():
    """S&B Example 6.4's eight episodes: A,0,B,0 / B,1 (six times) / B,0."""
    return (
        [[step(A, 0.0, B, False), step(B, 0.0, END, True)]]
        + [[step(B, 1.0, END, True)]] * 6
        + [[step(B, 0.0, END, True)]]
    )


def test_example_6_4(you_are_the_predictor):
    episodes = you_are_the_predictor
    mc = batch.sample_means(episodes, 3)
    ce = batch.certainty_equivalence(episodes, 3)
    # S&B: both give V(B) = 3/4; batch MC says V(A) = 0, batch TD says 3/4
    assert mc[[A, B, END]] == pytest.approx([0.0, 0.75, 0.0])
    assert ce[[A, B, END]] == pytest.approx([0.75, 0.75, 0.0])
    np.testing.assert_allclose(batch.batch_td0(episodes, 3, alpha=0.01), ce, atol=1e-8)
    np.testing.assert_allclose(batch.batch_mc(episodes, 3, alpha=0.01), mc, atol=1e-8)


@pytest.fixture(scope="module")
def walk_batch():
    env = gym.make("rlnotes/RandomWalk-v0")
    rng = np.random.default_rng(3)
    return [
        list(
            rl.loop.rollout(
                env, lambda s: int(rng.integers(2)), seed=3 if i == 0 else None
            )
        )
        for i in range(50)
    ]


def test_batch_td_converges_to_certainty_equivalence(walk_batch):
    ce = batch.certainty_equivalence(walk_batch, 7, gamma=1.0)
    td = batch.batch_td0(walk_batch, 7, alpha=0.001, gamma=1.0, theta=1e-12)
    np.testing.assert_allclose(td, ce, atol=1e-6)
    # and it is the model's MRP: every estimated row is a distribution of counts
    V_true = np.arange(7) / 6
    V_true[6] = 0.0
    assert np.abs(ce - V_true)[1:6].max() < 0.25


def test_batch_mc_converges_to_sample_means(walk_batch):
    means = batch.sample_means(walk_batch, 7)
    mc = batch.batch_mc(walk_batch, 7, alpha=0.001, theta=1e-12)
    np.testing.assert_allclose(mc, means, atol=1e-6)
    # with gamma = 1 the return of every visit is the episode's final reward
    finals = {s: [] for s in range(1, 6)}
    for episode in walk_batch:
        for t in episode:
            finals[int(t.s)].append(episode[-1].r)
    assert means[1:6] == pytest.approx([np.mean(finals[s]) for s in range(1, 6)])
    first = batch.sample_means(walk_batch, 7, first_visit=True)
    assert not np.allclose(first[1:6], means[1:6])


def test_certainty_equivalence_with_discounting(walk_batch):
    ce = batch.certainty_equivalence(walk_batch, 7, gamma=0.8, V0=0.5)
    td = batch.batch_td0(walk_batch, 7, alpha=0.001, gamma=0.8, V0=0.5, theta=1e-12)
    np.testing.assert_allclose(td, ce, atol=1e-6)


def test_unvisited_states_keep_v0():
    episodes = [[step(A, 1.0, END, True)]]
    V = batch.certainty_equivalence(episodes, 4, V0=0.5)
    assert V.tolist() == [1.0, 0.5, 0.0, 0.5]
    assert batch.sample_means(episodes, 4, V0=0.5).tolist() == [1.0, 0.5, 0.0, 0.5]


def test_random_walk_batches_curves_are_the_exact_limits_episode_by_episode():
    """Figure 6.2's curves: after each episode, the RMS errors of the exact batch
    limits (certainty_equivalence, sample_means) on that run's batch so far."""
    runs, n_episodes = 3, 15
    out = batch.random_walk_batches(runs=runs, episodes=n_episodes, seed=5)
    true = np.arange(1, 6) / 6
    expected = {"TD": np.zeros(n_episodes), "MC": np.zeros(n_episodes)}
    for walks in out["walks"]:
        episodes = [
            [step(s, float(s1 == 6), s1, s1 in (0, 6)) for s, s1 in pairwise(w)]
            for w in walks
        ]
        for i in range(n_episodes):
            so_far = episodes[: i + 1]
            for name, limit in (
                ("TD", batch.certainty_equivalence),
                ("MC", batch.sample_means),
            ):
                V = limit(so_far, 7, V0=0.5)[1:6]
                expected[name][i] += np.sqrt(np.mean((V - true) ** 2)) / runs
    for name in ("TD", "MC"):
        np.testing.assert_allclose(out[name], expected[name], atol=1e-12)


def test_random_walk_batches_batch_td_beats_batch_mc():
    curves = batch.random_walk_batches(runs=20, episodes=60, seed=0)
    td, mc = curves["TD"], curves["MC"]
    assert td.shape == mc.shape == (60,)
    # S&B Figure 6.2: batch TD below batch MC after the first few episodes
    assert td[10:].mean() < mc[10:].mean() - 0.01
    assert (td[20:] < mc[20:]).mean() > 0.9
    assert td[-1] < 0.1


def test_bad_input(you_are_the_predictor):
    with pytest.raises(ValueError, match="empty"):
        batch.certainty_equivalence([], 3)
    with pytest.raises(TypeError, match="transitions"):
        batch.batch_td0([[(0, 0.0, 1, True)]], 3)
    with pytest.raises(ValueError, match="0 .. 1"):
        batch.sample_means(you_are_the_predictor, 2)
    with pytest.raises(ValueError, match="diverged"):
        batch.batch_td0(you_are_the_predictor, 3, alpha=1.0)
