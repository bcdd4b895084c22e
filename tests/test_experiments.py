"""The figure drivers of rlnotes.experiments: the facts the book's figures show."""

import numpy as np
import pytest

from rlnotes import experiments


@pytest.fixture(scope="module")
def fig_6_3():
    return experiments.figure_6_3(
        alphas=(0.1, 0.5, 1.0),
        interim_runs=20,
        asymptotic_runs=4,
        asymptotic_episodes=200,
        seed=3,
    )


def test_figure_6_3_interim(fig_6_3):
    sarsa, se_s = fig_6_3["interim", "SARSA"]
    expected, se_e = fig_6_3["interim", "Expected SARSA"]
    q, se_q = fig_6_3["interim", "Q-learning"]
    assert (se_s > 0).all() and (se_s < 6).all()
    # Expected SARSA's interim return rises with alpha and beats SARSA's at
    # large alpha (S&B: "Expected Sarsa ... at large values of alpha")
    assert expected[0] < expected[1] < expected[2]
    assert (expected[1:] - sarsa[1:] > 4 * np.hypot(se_e, se_s)[1:]).all()
    # Q-learning's online return is below SARSA's: it walks along the edge
    assert (sarsa - q).mean() > 4 * np.hypot(se_s, se_q).mean() / np.sqrt(3)
    assert (q < -70).all() and (sarsa > -145).all()


def test_figure_6_3_asymptotic(fig_6_3):
    sarsa, se_s = fig_6_3["asymptotic", "SARSA"]
    expected, se_e = fig_6_3["asymptotic", "Expected SARSA"]
    q, se_q = fig_6_3["asymptotic", "Q-learning"]
    # Expected SARSA does not lose at large alpha; SARSA, with the variance of
    # its target, falls far below it at alpha = 1
    assert expected[2] > expected[1] - 2 * np.hypot(se_e[2], se_e[1])
    assert expected[2] - sarsa[2] > 4 * np.hypot(se_e[2], se_s[2])
    assert expected[2] > q[2] + 4 * np.hypot(se_e[2], se_q[2])
    for name in experiments.FIGURE_6_3_METHODS:  # later episodes earn more
        assert (fig_6_3["asymptotic", name][0] > fig_6_3["interim", name][0]).all()
    for phase in ("interim", "asymptotic"):
        for name in experiments.FIGURE_6_3_METHODS:
            mean, se = fig_6_3[phase, name]
            assert mean.shape == se.shape == (3,) and (mean < -13).all()  # >= 13 steps


def test_figure_6_3_arguments():
    with pytest.raises(ValueError, match="alpha"):
        experiments.figure_6_3(alphas=(0.0,))
    with pytest.raises(ValueError, match="interim_runs"):
        experiments.figure_6_3(interim_runs=0)


def test_figure_7_4_updates_the_last_n_pairs_of_the_path():
    out = experiments.figure_7_4(ns=(1, 3, 10))
    mdp = out.mdp
    states = [mdp.index(c) for c in out.path]
    pairs = list(zip(states[:-1], out.actions, strict=True))
    assert mdp.terminal[states[-1]] and not mdp.terminal[states[:-1]].any()
    assert len(pairs) > 10  # long enough to tell n = 10 from Monte Carlo
    assert out.updated[1] == (pairs[-1],)  # one-step SARSA: the last pair only
    for n in (3, 10):
        last = list(dict.fromkeys(reversed(pairs[-n:])))[::-1]  # by last visit
        assert list(out.updated[n]) == last
    assert len(out.updated[10]) == 10  # the default episode repeats no pair there
    Q = out.Q[10]
    s, a = pairs[-1]
    assert Q[s, a] == 0.5  # alpha * reward 1
    assert (Q >= 0).all() and np.count_nonzero(Q) == 10


def test_figure_7_4_arguments():
    with pytest.raises(ValueError, match="n"):
        experiments.figure_7_4(ns=(0,))
    with pytest.raises(ValueError, match="explore"):
        experiments.figure_7_4(explore=1.5)
