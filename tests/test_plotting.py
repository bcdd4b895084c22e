"""Plots: what each draws (data, annotations, arrows), ``ax=`` and determinism."""

import io

import gymnasium as gym
import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

import rlnotes as rl
from rlnotes import plotting


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def frame(returns):
    return pd.DataFrame({"episode": np.arange(len(returns)), "return": returns})


LAKE = {0: (0, -1), 1: (1, 0), 2: (0, 1), 3: (-1, 0)}  # FrozenLake's action order


def texts(ax):
    return [t.get_text() for t in ax.texts]


def arrows(ax):
    """``{(row, col): {(d_row, d_col), ...}}`` drawn by the quivers, unit steps."""
    out = {}
    for quiver in quivers(ax):
        offsets = quiver.get_offsets()
        for (x, y), u, v in zip(offsets, quiver.U, quiver.V, strict=True):
            size = max(abs(u), abs(v))
            out.setdefault((round(y), round(x)), set()).add(
                (round(v / size), round(u / size))
            )
    return out


def quivers(ax):
    return [c for c in ax.collections if isinstance(c, matplotlib.quiver.Quiver)]


# -- learning curves -------------------------------------------------------------------
def test_learning_curve_mean_of_rolling_means_and_band():
    runs = [frame([0.0, 2.0, 4.0, 6.0]), frame([2.0, 2.0, 2.0, 2.0])]
    ax = plotting.learning_curve(runs, window=2, label="Q")
    (line,) = ax.lines
    # rolling means: [0, 1, 3, 5] and [2, 2, 2, 2]
    np.testing.assert_allclose(line.get_ydata(), [1.0, 1.5, 2.5, 3.5])
    np.testing.assert_array_equal(line.get_xdata(), [0, 1, 2, 3])
    (band,) = ax.collections
    ys = band.get_paths()[0].vertices[:, 1]
    assert ys.max() == pytest.approx(3.5 + 1.5) and ys.min() == pytest.approx(1.0 - 1.0)
    assert ax.get_ylabel() == "return (mean of 2)"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["Q"]


def test_learning_curve_arrays_single_run_and_ax():
    fig, ax = plt.subplots()
    out = plotting.learning_curve(np.arange(5.0), ax=ax)
    assert out is ax and not ax.collections
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), np.arange(5.0))
    plotting.learning_curve(np.ones((3, 5)), band="minmax", ax=ax, y="steps")
    assert len(ax.lines) == 2 and len(ax.collections) == 1
    assert ax.get_ylabel() == "steps"


def test_learning_curve_of_run_episodes():
    env = gym.make("rlnotes/RandomWalk-v0")
    agent = rl.agents.QLearningAgent(0.5, 1.0, n_actions=2, seed=0)
    results = rl.run_episodes(agent, env, 10, seed=0)
    ax = plotting.learning_curve(results, "steps")
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), results["steps"])


def test_learning_curve_bad_input():
    with pytest.raises(ValueError, match="different numbers of episodes"):
        plotting.learning_curve([frame([1.0, 2.0]), frame([1.0])])
    with pytest.raises(ValueError, match="no column 'steps'"):
        plotting.learning_curve(frame([1.0]), "steps")
    with pytest.raises(ValueError, match="band must be 'std', 'minmax' or None"):
        plotting.learning_curve(np.ones(3), band="sem")
    with pytest.raises(
        ValueError, match=r"must be \(episodes,\) or \(runs, episodes\)"
    ):
        plotting.learning_curve(np.ones((2, 2, 2)))


# -- value heatmaps --------------------------------------------------------------------
def test_value_heatmap_from_a_mapping():
    V = {(0, 0): 1.0, (0, 2): -0.5, (1, 1): 0.25}
    ax = plotting.value_heatmap(V, (2, 3))
    image = ax.images[0].get_array()
    np.testing.assert_array_equal(image.mask, [[0, 1, 0], [1, 0, 1]])
    np.testing.assert_array_equal(image.data[~image.mask], [1.0, -0.5, 0.25])
    assert texts(ax) == ["1.00", "-0.50", "0.25"]
    positions = [t.get_position() for t in ax.texts]
    assert positions == [(0, 0), (2, 0), (1, 1)]  # (x = col, y = row)


def test_value_heatmap_of_a_grid_mdp_masks_walls():
    mdp = rl.examples.lecture_maze()
    result = rl.dp.value_iteration(mdp)
    ax = plotting.value_heatmap(result.V, mdp=mdp, fmt="{:.1f}")
    image = ax.images[0].get_array()
    assert image.shape == (5, 5) and image.mask.sum() == 25 - mdp.n_states
    assert image[0, 0] == pytest.approx(result.V[mdp.index((0, 0))])
    assert len(ax.texts) == mdp.n_states


def test_value_heatmap_integer_states_and_grids():
    V = np.arange(48.0)  # CliffWalking: state = 12 * row + col
    ax = plotting.value_heatmap(V, (4, 12), fmt=None)
    np.testing.assert_array_equal(ax.images[0].get_array(), V.reshape(4, 12))
    assert not ax.texts
    ax = plotting.value_heatmap(np.eye(2), colorbar=True)
    assert texts(ax) == ["1.00", "0.00", "0.00", "1.00"] and len(ax.figure.axes) == 2


def test_value_heatmap_with_a_policy_puts_arrows_below_the_values():
    mdp = rl.examples.lecture_maze()
    result = rl.dp.value_iteration(mdp)
    ax = plotting.value_heatmap(result.V, mdp=mdp, policy=result.policy)
    assert ax.texts[0].get_position() == (0, -0.25)
    drawn = arrows(ax)
    assert (4, 4) not in drawn  # the terminal target
    assert drawn[(0, 0)] == {(0, 1)} and drawn[(3, 4)] == {(1, 0)}


def test_value_heatmap_bad_input():
    with pytest.raises(ValueError, match="outside the grid"):
        plotting.value_heatmap({(2, 0): 1.0}, (2, 2))
    with pytest.raises(ValueError, match="give shape="):
        plotting.value_heatmap({0: 1.0, 1: 2.0})
    with pytest.raises(TypeError, match=r"a grid state must be \(row, col\)"):
        plotting.value_heatmap({"A": 1.0}, (1, 1))
    with pytest.raises(ValueError, match="V has 3 entries for 17 states"):
        plotting.value_heatmap(np.zeros(3), mdp=rl.examples.lecture_maze())
    with pytest.raises(ValueError, match="array of shape"):
        plotting.value_heatmap(np.zeros(5), (2, 3))


# -- policies as arrows ----------------------------------------------------------------
def test_policy_arrows_actions_ties_and_moves():
    up, right = 0, 2
    ax = plotting.policy_arrows(
        {(0, 0): right, (1, 1): up, (1, 0): [1.0, 1.0, 0.0, 0.5]}
    )
    assert arrows(ax) == {
        (0, 0): {(0, 1)},
        (1, 1): {(-1, 0)},
        (1, 0): {(-1, 0), (1, 0)},
    }
    assert ax.get_ylim() == (1.5, -0.5)  # row 0 at the top
    # tied actions start at the cell centre, so two of them never read as a cross
    pivots = {
        q.pivot: {(round(y), round(x)) for x, y in q.get_offsets()} for q in quivers(ax)
    }
    assert pivots == {"middle": {(0, 0), (1, 1)}, "tail": {(1, 0)}}
    Q = {s: np.eye(4)[a] for s, a in [(36, 0), (24, 1), (35, 2), (25, 3)]}
    ax = plotting.policy_arrows(Q, (4, 12), moves=plotting.CLIFF_MOVES)
    assert arrows(ax) == {
        (3, 0): {(-1, 0)},
        (2, 0): {(0, 1)},
        (2, 11): {(1, 0)},
        (2, 1): {(0, -1)},
    }


def test_policy_arrows_of_an_mdp_with_integer_states():
    # gymnasium's FrozenLake: states 0..15 in row-major order, holes and goal terminal
    env = gym.make("FrozenLake-v1")
    mdp = rl.MDP.from_gymnasium(env, gamma=1.0)
    result = rl.dp.value_iteration(mdp)
    drawn = arrows(plotting.policy_arrows(result.policy, (4, 4), mdp=mdp, moves=LAKE))
    ends = {divmod(s, 4) for s in np.flatnonzero(mdp.terminal)}
    assert ends == {(1, 1), (1, 3), (2, 3), (3, 0), (3, 3)}
    assert set(drawn) == {cell for cell in np.ndindex(4, 4)} - ends


def test_policy_arrows_of_an_mdp_policy_over_a_heatmap():
    mdp = rl.examples.russell_norvig_4x3()
    result = rl.dp.value_iteration(mdp)
    fig, ax = plt.subplots()
    plotting.value_heatmap(result.V, mdp=mdp, ax=ax)
    assert plotting.policy_arrows(result.policy, mdp=mdp, ax=ax) is ax
    drawn = arrows(ax)
    # AIMA Figure 17.2: up from the start, and (1, 2) goes up, not into the -1 exit
    assert drawn[(2, 0)] == {(-1, 0)} and drawn[(1, 2)] == {(-1, 0)}
    assert (0, 3) not in drawn and (1, 3) not in drawn
    actions = np.argmax(result.policy, axis=1)
    assert arrows(plotting.policy_arrows(actions, mdp=mdp)) == drawn


def test_policy_arrows_unknown_action():
    with pytest.raises(ValueError, match="action 4 has no entry in moves"):
        plotting.policy_arrows({(0, 0): 4})


# -- Q-tables --------------------------------------------------------------------------
def test_q_table_of_an_agent():
    agent = rl.agents.QLearningAgent(0.5, 1.0, n_actions=2)
    agent.Q[2] = [1.0, 2.0]
    agent.Q[0] = [0.5, -1.0]
    ax = plotting.q_table(agent.Q, actions=["left", "right"])
    np.testing.assert_array_equal(ax.images[0].get_array(), [[0.5, -1.0], [1.0, 2.0]])
    assert [t.get_text() for t in ax.get_yticklabels()] == ["0", "2"]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["left", "right"]
    assert texts(ax) == ["0.50", "-1.00", "1.00", "2.00"]


def test_q_table_of_an_array_and_bad_input():
    ax = plotting.q_table(
        np.arange(6.0).reshape(3, 2), states=["a", "b", "c"], fmt=None
    )
    assert [t.get_text() for t in ax.get_yticklabels()] == ["a", "b", "c"]
    with pytest.raises(ValueError, match="one row per state"):
        plotting.q_table(np.zeros((3, 2)), states=["a"])
    with pytest.raises(ValueError, match="2 action labels for 3 actions"):
        plotting.q_table(np.zeros((1, 3)), actions=["x", "y"])


# -- determinism -----------------------------------------------------------------------
def test_figures_are_deterministic():
    def svg():
        mdp = rl.examples.lecture_maze()
        result = rl.dp.value_iteration(mdp)
        fig, axes = plt.subplots(1, 3)
        plotting.value_heatmap(result.V, mdp=mdp, policy=result.policy, ax=axes[0])
        plotting.learning_curve(np.arange(12.0).reshape(3, 4), window=2, ax=axes[1])
        plotting.q_table(result.Q, ax=axes[2])
        out = io.StringIO()
        with matplotlib.rc_context({"svg.hashsalt": "rlnotes"}):
            fig.savefig(out, format="svg", metadata={"Date": None})
        plt.close(fig)
        return out.getvalue()

    assert svg() == svg()


def test_path_updates_draws_the_path_and_one_arrow_per_pair():
    out = rl.experiments.figure_7_4(ns=(1, 10))
    ax = rl.plotting.path_updates(out.mdp, out.path, out.updated[10])
    (line,) = ax.lines
    assert len(line.get_xdata()) == len(out.path)
    arrows = sum(len(q.get_offsets()) for q in ax.collections)
    assert arrows == len(out.updated[10])
    assert {t.get_text() for t in ax.texts} == {"S", "G"}
    plt.close(ax.figure)
