"""The one cumulative-row sampler (rlnotes._sampling): rows end at exactly 1, a
draw is searchsorted(side="right"), scalar and vectorised draws agree, and a
draw is rng.choice's for the same uniform."""

import numpy as np

from rlnotes._sampling import cumulative, cumulative_segments, draw, draws


def test_cumulative_rows_end_at_exactly_one_and_sample_by_bisection():
    # rows that sum to 1 only up to rounding (0.1 * 10 is 0.9999999999999999)
    pi = np.array([[0.1] * 10, [0.0] * 9 + [1.0], [0.5, 0.0, 0.5] + [0.0] * 7])
    rows = cumulative(pi)
    assert rows[:, -1].tolist() == [1.0, 1.0, 1.0]
    assert (np.diff(rows, axis=1) >= 0).all()
    assert np.allclose(np.diff(rows, axis=1, prepend=0.0), pi)
    # a draw u in [0, 1) picks action a with probability pi[s, a]; never a
    # zero-probability action, even for u just below 1
    for s, u, a in (
        (0, 0.0, 0),
        (0, 0.95, 9),
        (1, 0.0, 9),
        (1, 1 - 1e-16, 9),
        (2, 0.49, 0),
        (2, 0.5, 2),
        (2, 1 - 1e-16, 2),
    ):
        assert draw(rows[s].tolist(), u) == a
        assert draw(rows[s], u) == a
        assert draws(rows[[s]], np.array([u])).tolist() == [a]


def test_rows_of_zeros_stay_zero_and_higher_dimensions_work():
    P = np.zeros((2, 2, 3))
    P[0, 0] = [0.2, 0.3, 0.5]
    P[1, 1, 2] = 1.0
    cdf = cumulative(P)
    np.testing.assert_array_equal(cdf[0, 1], 0.0)
    np.testing.assert_array_equal(cdf[1, 1], [0.0, 0.0, 1.0])
    assert cdf[0, 0, -1] == 1.0


def test_segments_are_the_cumulative_rows_of_the_stored_entries():
    rng = np.random.default_rng(3)
    counts = rng.integers(0, 6, size=40)
    indptr = np.concatenate([[0], np.cumsum(counts)])
    data = rng.random(indptr[-1])
    cum = cumulative_segments(indptr, data)
    for r in range(40):
        lo, hi = indptr[r], indptr[r + 1]
        if hi > lo:
            # bit for bit what the dense cumulative row gives
            assert cum[lo:hi].tolist() == cumulative(data[lo:hi]).tolist()


def test_vectorised_draws_are_the_scalar_draws():
    rng = np.random.default_rng(0)
    p = rng.random((50, 7))
    p[:, 3] = 0.0  # a zero-probability entry is never drawn
    cdf = cumulative(p)
    u = rng.random(50)
    expected = [draw(cdf[i].tolist(), u[i]) for i in range(50)]
    assert draws(cdf, u).tolist() == expected
    assert 3 not in expected
    many = rng.random(200)
    assert draws(cdf[0], many).tolist() == [draw(cdf[0], x) for x in many]


def test_a_draw_is_rng_choice_for_the_same_uniform():
    p = np.array([0.1, 0.0, 0.25, 0.4, 0.25])
    a = np.random.default_rng(7).choice(len(p), size=1000, p=p)
    u = np.random.default_rng(7).random(1000)
    assert draws(cumulative(p), u).tolist() == a.tolist()
