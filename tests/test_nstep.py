"""n-step TD and TD(lambda) prediction (rlnotes.td) on S&B's random walks."""

import numpy as np
import pytest

import rlnotes as rl
from rlnotes import examples, td


@pytest.fixture(scope="module")
def walk19():
    mdp = examples.random_walk_chain()
    return mdp, rl.envs.MDPEnv(mdp, start=10), rl.uniform_policy(mdp)


def test_random_walk_19_true_values(walk19):
    mdp, _, pi = walk19
    assert mdp.n_states == 21 and mdp.terminal[[0, 20]].all()
    V = mdp.mrp(pi).values()
    i = np.arange(1, 20)
    np.testing.assert_allclose(V[1:20], i / 10 - 1, atol=1e-12)  # S&B Example 7.1
    assert V[0] == V[20] == 0.0
    assert mdp.R[1, 0] == -1.0 and mdp.R[19, 1] == 1.0
    assert np.count_nonzero(mdp.R) == 2


def test_random_walk_chain_generalises_example_6_2():
    five = examples.random_walk_chain(5, left_reward=0.0)
    original = examples.random_walk()
    np.testing.assert_array_equal(five.P, original.P)
    np.testing.assert_array_equal(five.R, original.R)
    np.testing.assert_array_equal(five.terminal, original.terminal)


def test_n_step_by_hand(walk5, scripted):
    # C D E R from V = 0.5: with n = 2, C's target is 0 + 0 + V(E) = 0.5 and the
    # returns of D and E reach the end: 1
    V = td.n_step_td_prediction(walk5, scripted([1, 1, 1]), 2, 1, 0.1, 1.0, V0=0.5)
    assert V[[3, 4, 5]] == pytest.approx([0.5, 0.55, 0.55])
    assert V[6] == 0.0  # the terminal state entered
    # with n = 3 or more every return is the Monte Carlo return 1
    V = td.n_step_td_prediction(walk5, scripted([1, 1, 1]), 3, 1, 0.1, 1.0, V0=0.5)
    assert V[[3, 4, 5]] == pytest.approx([0.55, 0.55, 0.55])


def test_n_step_truncated_bootstraps(walk5, scripted):
    # C D E, truncated after 2 steps in E: both returns bootstrap from V(E) = 0.5
    V = td.n_step_td_prediction(
        walk5, scripted([1, 1]), 4, 1, 0.5, 0.9, V0=0.5, max_steps=2
    )
    assert V[[3, 4, 5]] == pytest.approx([0.5 + 0.5 * (0.81 * 0.5 - 0.5), 0.475, 0.5])


@pytest.mark.parametrize("seed", [0, 7])
def test_one_step_and_lambda_zero_are_td0(walk19, seed):
    _, env, pi = walk19
    args = (env, pi)
    td0 = td.td0_prediction(*args, 30, 0.1, 1.0, seed, history=True)
    one = td.n_step_td_prediction(*args, 1, 30, 0.1, 1.0, seed, history=True)
    lam0 = td.td_lambda_prediction(*args, 0.0, 30, 0.1, 1.0, seed, history=True)
    np.testing.assert_array_equal(one, td0)  # same random numbers, same floats
    np.testing.assert_array_equal(lam0, td0)
    rep = td.td_lambda_prediction(
        *args, 0.0, 30, 0.1, 1.0, seed, history=True, traces="replacing"
    )
    np.testing.assert_array_equal(rep, td0)


def rms_first_10(env, pi, true, n, alpha, runs):
    errors = [
        td.n_step_td_prediction(env, pi, n, 10, alpha, 1.0, seed=k, history=True)
        for k in range(runs)
    ]
    H = np.array(errors)[:, :, 1:20]
    return np.sqrt(((H - true) ** 2).mean(axis=2)).mean()


def test_figure_7_2_intermediate_n_is_best(walk19):
    mdp, env, pi = walk19
    true = mdp.mrp(pi).values()[1:20]
    rms = {n: rms_first_10(env, pi, true, n, 0.4, runs=10) for n in (1, 4, 512)}
    # S&B Figure 7.2 at alpha = 0.4: n = 4 about 0.27, n = 1 about 0.42, and
    # n = 512 (Monte Carlo) far worse
    assert rms[4] < rms[1] - 0.05
    assert rms[4] < rms[512] - 0.2
    assert 0.2 < rms[4] < 0.35


def test_td_lambda_by_hand(walk5, scripted):
    # C D E R from V = 0.5: only the last step has delta = 1 - 0.5; the traces
    # are then (gamma lambda)^2, gamma lambda, 1 for C, D, E
    V = td.td_lambda_prediction(walk5, scripted([1, 1, 1]), 0.5, 1, 0.1, 1.0, V0=0.5)
    assert V[[3, 4, 5]] == pytest.approx([0.5125, 0.525, 0.55])
    V = td.td_lambda_prediction(walk5, scripted([1, 1, 1]), 1.0, 1, 0.1, 1.0, V0=0.5)
    assert V[[3, 4, 5]] == pytest.approx([0.55, 0.55, 0.55])  # = constant-alpha MC


def test_accumulating_and_replacing_traces(walk5, scripted):
    # C D C D E R: C and D are visited twice before the only nonzero delta
    path = [1, 0, 1, 1, 1]
    acc = td.td_lambda_prediction(walk5, scripted(path), 1.0, 1, 0.1, 1.0, V0=0.5)
    rep = td.td_lambda_prediction(
        walk5, scripted(path), 1.0, 1, 0.1, 1.0, V0=0.5, traces="replacing"
    )
    assert acc[[3, 4, 5]] == pytest.approx([0.6, 0.6, 0.55])  # traces 2, 2, 1
    assert rep[[3, 4, 5]] == pytest.approx([0.55, 0.55, 0.55])  # traces 1, 1, 1


def test_td_lambda_converges(walk5):
    mdp = walk5.unwrapped.mdp
    pi = rl.uniform_policy(mdp)
    true = mdp.mrp(pi).values()
    for traces in ("accumulating", "replacing"):
        V = td.td_lambda_prediction(
            walk5, pi, 0.8, 300, 0.02, 1.0, seed=1, V0=0.5, traces=traces
        )
        assert np.sqrt(((V - true)[1:6] ** 2).mean()) < 0.06


@pytest.mark.parametrize(
    "call, error",
    [
        (lambda e, p: td.n_step_td_prediction(e, p, 0, 1, 0.1, 1.0), ValueError),
        (lambda e, p: td.n_step_td_prediction(e, p, 2.0, 1, 0.1, 1.0), TypeError),
        (lambda e, p: td.n_step_td_prediction(e, p, 2, 1, None, 1.0), TypeError),
        (lambda e, p: td.td_lambda_prediction(e, p, 1.5, 1, 0.1, 1.0), ValueError),
        (lambda e, p: td.td_lambda_prediction(e, p, 0.5, 1, 0.0, 1.0), ValueError),
        (
            lambda e, p: td.td_lambda_prediction(e, p, 0.5, 1, 0.1, 1.0, traces="x"),
            ValueError,
        ),
    ],
)
def test_bad_arguments(walk5, call, error):
    pi = rl.uniform_policy(walk5.unwrapped.mdp)
    with pytest.raises(error):
        call(walk5, pi)


# --- Figure 7.2, vectorised (rlnotes.traces) ---------------------------------


def test_figure_7_2_intermediate_n_wins_at_scale():
    from rlnotes import traces

    alphas = (0.2, 0.4, 0.8)
    rms, _ = traces.figure_7_2_sweep(ns=(1, 4, 512), alphas=alphas, runs=40, seed=0)
    assert rms.shape == (3, 3)
    one, four, mc = rms
    assert four[1] < one[1] - 0.05 and four[1] < mc[1] - 0.2  # alpha = 0.4
    assert 0.2 < four.min() < 0.35
    assert (mc > 0.6).all()  # n = 512 is Monte Carlo: large errors at these alphas
