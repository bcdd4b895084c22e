"""The plots of chapter 10 (rlnotes.plotting.bandit_curves and bandit_arms)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from rlnotes import bandits, experiments, plotting  # noqa: E402


@pytest.fixture(scope="module")
def results():
    bed = bandits.testbed(50, seed=0)
    return {
        0.0: bandits.simulate(bed, 30, epsilon=0.0, seed=1),
        "UCB, c = 2": bandits.simulate(bed, 30, c=2.0, seed=1),
    }


def test_bandit_curves_draws_both_panels_from_the_results(results):
    fig = plotting.bandit_curves(results)
    reward_ax, optimal_ax = fig.axes
    assert [t.get_text() for t in optimal_ax.get_legend().get_texts()] == [
        "ε = 0",
        "UCB, c = 2",
    ]
    for line, r in zip(reward_ax.lines, results.values(), strict=True):
        np.testing.assert_array_equal(line.get_xdata(), np.arange(1, 31))
        np.testing.assert_array_equal(line.get_ydata(), r.average_reward)
    for line, r in zip(optimal_ax.lines, results.values(), strict=True):
        np.testing.assert_allclose(line.get_ydata(), 100 * r.optimal)
    assert optimal_ax.get_ylabel() == "% optimal action"
    assert plotting.check_text_size(fig) >= 9  # readable in the book's column
    plt.close(fig)


def test_bandit_curves_uses_given_axes(results):
    fig, axes = plt.subplots(1, 2)
    assert plotting.bandit_curves(results, ax=axes) is fig
    assert len(axes[0].lines) == len(axes[1].lines) == 2
    with pytest.raises(ValueError, match="two Axes"):
        plotting.bandit_curves(results, ax=axes[0])
    plt.close(fig)


def test_bandit_curves_rejects_bad_input(results):
    with pytest.raises(TypeError, match="mapping"):
        plotting.bandit_curves([results[0.0]])
    with pytest.raises(TypeError, match="mapping"):
        plotting.bandit_curves({})
    with pytest.raises(TypeError, match=r"results\['x'\] must be a BanditResult"):
        plotting.bandit_curves({"x": np.zeros(3)})
    short = bandits.simulate(bandits.testbed(5, seed=0), 10, seed=0)
    with pytest.raises(ValueError, match=r"same number of steps, got \[10, 30\]"):
        plotting.bandit_curves({"a": results[0.0], "b": short})


def test_bandit_arms_marks_each_q_star():
    q_star = bandits.testbed(1, seed=0).q_star[0]
    fig = plotting.bandit_arms(q_star)
    (ax,) = fig.axes
    marks = ax.lines[: q_star.size]  # then the dashed zero line
    assert [line.get_ydata()[0] for line in marks] == list(q_star)
    assert [float(np.mean(line.get_xdata())) for line in marks] == list(range(1, 11))
    # one violin per arm, centred on q*(a): its widest point is at the mark
    for a, (violin, q) in enumerate(zip(ax.collections, q_star, strict=True), 1):
        xy = violin.get_paths()[0].vertices
        widest = xy[np.argmax(xy[:, 0])]
        assert widest[1] == pytest.approx(q) and widest[0] == pytest.approx(a + 0.4)
    assert plotting.check_text_size(fig) >= 9
    plt.close(fig)


def test_bandit_arms_rejects_bad_input():
    with pytest.raises(ValueError, match="1-d"):
        plotting.bandit_arms(np.zeros((2, 3)))
    with pytest.raises(TypeError, match="q_star"):
        plotting.bandit_arms("abc")


def test_bandit_curves_window_plots_block_means(results):
    fig = plotting.bandit_curves(results, window=10)
    reward_ax, optimal_ax = fig.axes
    r = results[0.0]
    np.testing.assert_array_equal(reward_ax.lines[0].get_xdata(), [10, 20, 30])
    np.testing.assert_allclose(
        reward_ax.lines[0].get_ydata(), r.average_reward.reshape(3, 10).mean(axis=1)
    )
    np.testing.assert_allclose(
        optimal_ax.lines[0].get_ydata(), 100 * r.optimal.reshape(3, 10).mean(axis=1)
    )
    plt.close(fig)
    with pytest.raises(ValueError, match="divide the 30 steps"):
        plotting.bandit_curves(results, window=7)
    with pytest.raises(ValueError, match="window"):
        plotting.bandit_curves(results, window=0)


@pytest.fixture(scope="module")
def study():
    bed = bandits.testbed(30, seed=0)
    run_reward = np.stack(
        [bandits.simulate(bed, 20, c=c, seed=1).run_reward for c in (0.25, 1.0, 4.0)]
    )
    ucb = experiments.ParameterStudy("c", np.array([0.25, 1.0, 4.0]), run_reward, 20)
    eps = experiments.ParameterStudy("epsilon", np.array([1 / 8]), run_reward[:1], 20)
    return {"UCB": ucb, "epsilon-greedy": eps}


def test_bandit_parameter_study_draws_each_curve_on_a_log2_axis(study):
    fig = plotting.bandit_parameter_study(study)
    (ax,) = fig.axes
    ucb, eps = ax.lines[0], ax.lines[-1]  # then each curve's error-bar caps
    np.testing.assert_array_equal(ucb.get_xdata(), [-2, 0, 2])
    np.testing.assert_allclose(ucb.get_ydata(), study["UCB"].average_reward)
    np.testing.assert_array_equal(eps.get_xdata(), [-3])
    labels = [t.get_text() for t in ax.get_xticklabels()]
    assert labels == ["1/8", "1/4", "1/2", "1", "2", "4"]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "UCB (c)",
        "epsilon-greedy (ε)",
    ]
    # the error bars are +-2 standard errors of the run means
    (bars,) = [c for c in ax.collections if len(c.get_segments()) == 3]
    heights = [seg[1, 1] - seg[0, 1] for seg in bars.get_segments()]
    se = study["UCB"].run_reward.std(axis=1, ddof=1) / np.sqrt(30)
    np.testing.assert_allclose(heights, 4 * se)
    assert "first 20 steps" in ax.get_ylabel()
    assert plotting.check_text_size(fig) >= 9
    plt.close(fig)


def test_bandit_parameter_study_rejects_bad_input(study):
    with pytest.raises(TypeError, match="mapping"):
        plotting.bandit_parameter_study([study["UCB"]])
    with pytest.raises(TypeError, match=r"study\['x'\] must be a ParameterStudy"):
        plotting.bandit_parameter_study({"x": 1.0})
    other = experiments.ParameterStudy("c", np.array([1.0]), np.zeros((1, 5)), 50)
    with pytest.raises(ValueError, match=r"one number of steps, got \[20, 50\]"):
        plotting.bandit_parameter_study({"a": study["UCB"], "b": other})
