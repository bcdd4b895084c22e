"""Diagrams: the numbers drawn are the model's, labels don't collide, text is
large enough, bad input is refused, and the SVG is the same twice."""

import re

import matplotlib
import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np
import pytest
from IPython.core.pylabtools import print_figure

import rlnotes as rl
from rlnotes import plotting

MINUS = "\u2212"


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def texts(fig, role=None):
    return [
        t.get_text()
        for ax in fig.axes
        for t in ax.texts
        if role is None or t.get_label() == role
    ]


def number(text):
    return float(text.replace(MINUS, "-").replace("R = ", ""))


def patches(fig, cls):
    return [p for ax in fig.axes for p in ax.patches if type(p) is cls]


def edited_chain(row, new):
    """The student chain with one row of P replaced."""
    chain = rl.examples.student_chain()
    P = np.array(chain.P)
    P[chain.index(row)] = 0.0
    for s, p in new.items():
        P[chain.index(row), chain.index(s)] = p
    return rl.MarkovChain(P, chain.states)


def expected_probabilities(P, ends):
    """Labels of the nonzero P[s, s'], without the implied loops of end states."""
    return sorted(
        f"{P[i, j]:.2g}"
        for i, j in zip(*np.nonzero(P), strict=True)
        if not (i == j and ends[i])
    )


# -- the text size check ---------------------------------------------------------------
def test_text_sizes_in_css_px_at_the_column_width():
    fig = plt.figure(figsize=(6.0, 2.0))
    fig.text(0.0, 0.5, "left", fontsize=12)
    fig.text(0.9, 0.5, "right", fontsize=9)
    sizes = plotting.text_sizes(fig)  # narrower than 720 px: not scaled
    assert [t for _, t in sizes] == ["right", "left"]
    assert sizes[0][0] == pytest.approx(12.0) and sizes[1][0] == pytest.approx(16.0)
    assert plotting.check_text_size(fig) == pytest.approx(12.0)
    # on a 390 px phone the figure (its tight box plus padding) is scaled down
    (px, _), _ = plotting.text_sizes(fig, 390)
    natural = fig.get_tightbbox().width + 2 * matplotlib.rcParams["savefig.pad_inches"]
    assert px == pytest.approx(12.0 * 390 / (natural * 96))
    # a slide that stretches figures scales them up
    (px, _), _ = plotting.text_sizes(fig, 2 * natural * 96, upscale=True)
    assert px == pytest.approx(24.0)


def test_check_text_size_names_the_small_texts():
    # Figure 4.1's panels side by side in one wide figure: digits below 9 px
    fig, axes = plt.subplots(1, 6, figsize=(16.0, 3.0))
    mdp = rl.examples.gridworld_4x4()
    V = rl.dp.policy_evaluation(mdp, rl.uniform_policy(mdp))
    for ax in axes.flat:
        plotting.value_heatmap(V, mdp=mdp, fmt="{:.1f}", ax=ax)
    with pytest.raises(ValueError, match=r"texts render below 9.0 px at 720 px wide"):
        plotting.check_text_size(fig)
    with pytest.raises(ValueError, match="draws no text"):
        plotting.check_text_size(plt.figure())
    with pytest.raises(ValueError, match="width_px must be > 0"):
        plotting.check_text_size(fig, width_px=0)


# -- model graphs ----------------------------------------------------------------------
def test_student_chain_draws_its_probabilities_and_states():
    chain = rl.examples.student_chain()
    fig = plotting.model_graph(chain)
    ends = chain.absorbing()
    assert sorted(texts(fig, "probability")) == expected_probabilities(chain.P, ends)
    assert texts(fig, "state") == list(chain.states)
    assert len(patches(fig, mpatches.Rectangle)) == ends.sum() == 1  # Sleep
    assert len(patches(fig, mpatches.Circle)) == chain.n_states - 1
    assert not texts(fig, "reward") and not texts(fig, "value")


def test_a_changed_probability_changes_its_label():
    before = texts(plotting.model_graph(rl.examples.student_chain()), "probability")
    chain = edited_chain("C1", {"C2": 0.7, "FB": 0.3})
    after = texts(plotting.model_graph(chain), "probability")
    assert sorted(after) == expected_probabilities(chain.P, chain.absorbing())
    assert before.count("0.5") - after.count("0.5") == 2
    assert "0.7" in after and "0.3" in after and "0.7" not in before


def test_sleep_run_icecream_has_nine_edges_with_self_loops():
    chain = rl.examples.sleep_run_icecream()
    fig = plotting.model_graph(chain)
    assert sorted(texts(fig, "probability")) == sorted(
        f"{p:.2g}" for p in np.ravel(chain.P)
    )
    assert texts(fig, "state") == ["Sleep", "Run", "Ice\nCream"]
    arrows = patches(fig, mpatches.FancyArrowPatch)
    assert len(arrows) == 9


def test_student_mrp_rewards_and_values():
    mrp = rl.examples.student_mrp()
    fig = plotting.model_graph(mrp, values="compute")
    assert [number(t) for t in texts(fig, "reward")] == list(mrp.R)
    assert "R = +10" in texts(fig, "reward") and "R = 0" in texts(fig, "reward")
    shown = [number(t) for t in texts(fig, "value")]
    np.testing.assert_array_equal(shown, np.round(mrp.values(), 1))
    assert shown[:3] == [-5.0, 0.9, 4.1]  # Silver's slide, gamma 0.9
    # values given by the caller, as an array or a mapping, are the ones drawn
    V = mrp.values()
    fig = plotting.model_graph(mrp, values=dict(zip(mrp.states, V, strict=True)))
    np.testing.assert_array_equal([number(t) for t in texts(fig, "value")], shown)
    fig = plotting.model_graph(mrp, values=V, value_fmt="{:.2f}")
    assert texts(fig, "value")[0] == f"{V[0]:.2f}".replace("-", MINUS)
    # another discount, other values; another reward, another label
    fig = plotting.model_graph(rl.examples.student_mrp(gamma=0.5), values="compute")
    assert [number(t) for t in texts(fig, "value")] != shown
    R = np.array(mrp.R)
    R[mrp.index("Pub")] = 3.0
    fig = plotting.model_graph(rl.MRP(mrp.P, R, mrp.gamma, mrp.states))
    assert "R = +3" in texts(fig, "reward") and "R = +1" not in texts(fig, "reward")


def test_student_mdp_actions_rewards_and_stochastic_dots():
    mdp = rl.examples.student_mdp()
    fig = plotting.model_graph(mdp)
    expected = sorted(
        f"{mdp.actions[a]}\nR = {'+' if r > 0 else ''}{r:g}".replace("-", MINUS)
        for s in range(mdp.n_states)
        if not mdp.terminal[s]
        for a in np.flatnonzero(mdp.allowed[s])
        for r in [mdp.R[s, a]]
    )
    assert sorted(texts(fig, "action")) == expected
    assert len(expected) == 8
    # only Pub is stochastic: one dot, and its three probabilities
    assert sorted(texts(fig, "probability")) == ["0.2", "0.4", "0.4"]
    dots = [
        c for c in patches(fig, mpatches.Circle) if c.get_facecolor()[:3] == (0, 0, 0)
    ]
    assert len(dots) == 1
    # a changed reward shows; values="compute" is V_*: Silver's 6, 8, 10, 6
    R = np.array(mdp.R)
    R[mdp.index("C3"), mdp.action_index("Study")] = 12.0
    changed = rl.MDP(
        mdp.P,
        R,
        mdp.gamma,
        mdp.states,
        mdp.actions,
        terminal=mdp.terminal,
        allowed=mdp.allowed,
    )
    assert "Study\nR = +12" in texts(plotting.model_graph(changed), "action")
    fig = plotting.model_graph(mdp, values="compute")
    assert [number(t) for t in texts(fig, "value")] == [6.0, 8.0, 10.0, 6.0, 0.0]
    # the uniform random policy's values, computed by the caller
    V = rl.dp.policy_evaluation(mdp, rl.uniform_policy(mdp))
    fig = plotting.model_graph(mdp, values=V)
    assert [number(t) for t in texts(fig, "value")] == [-1.3, 2.7, 7.4, -2.3, 0.0]


def test_other_models_get_a_circle_layout():
    mdp = rl.examples.random_walk()
    fig = plotting.model_graph(mdp)
    assert texts(fig, "state") == list(mdp.states)
    assert len(patches(fig, mpatches.Rectangle)) == 2  # the two terminal ends
    assert len(texts(fig, "action")) == 10
    layout = plotting.circle_layout(list(mdp.states))
    assert (
        len({np.round(xy, 6).tobytes() for xy in map(np.array, layout.pos.values())})
        == 7
    )
    fig = plotting.model_graph(
        mdp, layout={s: (1.2 * i, 0.0) for i, s in enumerate(mdp.states)}
    )
    centres = [p.center for p in patches(fig, mpatches.Circle)]
    assert [round(x, 6) for x, _ in centres] == [1.2, 2.4, 3.6, 4.8, 6.0]


def test_model_graph_into_given_axes():
    fig, ax = plt.subplots(figsize=(6, 4))
    assert plotting.model_graph(rl.examples.student_chain(), ax=ax) is fig
    assert len(ax.texts) > 7


def label_boxes(fig):
    renderer = fig.canvas.get_renderer()
    out = []
    for ax in fig.axes:
        for t in ax.texts:
            if t.get_label() in ("probability", "reward", "action"):
                out.append((t.get_text(), t.get_window_extent(renderer)))
    return out


def crossing_chain():
    """Two edges crossing in the middle: their labels must not both go there."""
    P = np.zeros((4, 4))
    P[0, 3] = P[1, 2] = 0.5
    P[0, 1] = P[1, 0] = 0.5
    P[2, 2] = P[3, 3] = 1.0
    return rl.MarkovChain(P, ("A", "B", "C", "D"))


CROSSING = {"A": (0.0, 0.0), "B": (2.0, 0.0), "C": (0.0, 2.0), "D": (2.0, 2.0)}


@pytest.mark.parametrize(
    "model, values, layout",
    [
        (rl.examples.sleep_run_icecream(), None, None),
        (rl.examples.student_chain(), None, None),
        (rl.examples.student_mrp(), "compute", None),
        (rl.examples.student_mdp(), "compute", None),
        (rl.examples.random_walk(), None, None),
        (crossing_chain(), None, CROSSING),
    ],
    ids=["sleep_run_icecream", "chain", "mrp", "mdp", "walk", "crossing"],
)
def test_labels_do_not_overlap_each_other_or_the_states(model, values, layout):
    fig = plotting.model_graph(model, values=values, layout=layout)
    boxes = label_boxes(fig)
    for k, (a, box_a) in enumerate(boxes):
        for b, box_b in boxes[k + 1 :]:
            assert not box_a.overlaps(box_b), (a, b)
    ax = fig.axes[0]
    to_px = ax.transData.transform
    for node in patches(fig, mpatches.Circle):
        centre = to_px(node.center)
        radius = to_px(np.add(node.center, (node.radius, 0)))[0] - centre[0]
        for text, box in boxes:
            nearest = np.clip(centre, [box.x0, box.y0], [box.x1, box.y1])
            assert np.hypot(*(nearest - centre)) > radius, (text, node.center)
    for node in patches(fig, mpatches.Rectangle):
        extent = node.get_window_extent(fig.canvas.get_renderer())
        for text, box in boxes:
            assert not extent.overlaps(box), (text, node)


def test_model_graph_bad_input():
    chain = rl.examples.student_chain()
    with pytest.raises(ValueError, match=r"no position for states \['Pub'\]"):
        layout = dict(plotting.LAYOUTS["student_chain"].pos)
        del layout["Pub"]
        plotting.model_graph(chain, layout=layout)
    with pytest.raises(ValueError, match="unknown layout 'student'"):
        plotting.model_graph(chain, layout="student")
    with pytest.raises(TypeError, match="layout must be a GraphLayout"):
        plotting.model_graph(chain, layout=[(0, 0)] * 7)
    with pytest.raises(ValueError, match="position of state 'C1' must be"):
        plotting.model_graph(
            chain, layout={**plotting.LAYOUTS["student_chain"].pos, "C1": (0,)}
        )
    with pytest.raises(ValueError, match="a MarkovChain has no values"):
        plotting.model_graph(chain, values="compute")
    with pytest.raises(
        ValueError, match="values must be an array, a mapping or 'compute'"
    ):
        plotting.model_graph(rl.examples.student_mrp(), values="exact")
    with pytest.raises(ValueError, match="values"):
        plotting.model_graph(rl.examples.student_mrp(), values=[1.0, 2.0])
    with pytest.raises(ValueError, match=r"no entry for states \['Sleep'\]"):
        plotting.model_graph(
            rl.examples.student_mrp(), values={s: 0.0 for s in chain.states[:-1]}
        )
    with pytest.raises(TypeError, match="draws a MarkovChain, MRP or MDP, got ndarray"):
        plotting.model_graph(np.eye(2))
    with pytest.raises(ValueError, match="scale must be > 0"):
        plotting.model_graph(chain, scale=0)


# -- backup diagrams -------------------------------------------------------------------
SHAPES = {  # open circles, solid dots, terminal squares, max arcs
    "mrp": (4, 0, 0, 0),
    "v_pi": (7, 3, 0, 0),
    "v_star": (7, 3, 0, 1),
    "q_pi": (2, 7, 0, 0),
    "q_star": (2, 7, 0, 2),
    "td0": (2, 1, 0, 0),
    "mc": (3, 3, 1, 0),
    "sarsa": (1, 2, 0, 0),
    "q_learning": (1, 4, 0, 1),
    "expected_sarsa": (1, 4, 0, 0),
}


@pytest.mark.parametrize("kind", list(SHAPES))
def test_backup_diagram_shapes_name_and_target(kind):
    fig = plotting.backup_diagram(kind)
    circles = patches(fig, mpatches.Circle)
    solid = [c for c in circles if c.get_facecolor()[:3] == (0, 0, 0)]
    squares = patches(fig, mpatches.Rectangle)
    arcs = patches(fig, mpatches.Arc)
    assert (len(circles) - len(solid), len(solid), len(squares), len(arcs)) == SHAPES[
        kind
    ]
    assert texts(fig, "title") == [plotting.BACKUPS[kind][0]]
    assert texts(fig, "target") == [plotting.BACKUPS[kind][1]]
    assert texts(fig, "node").count("max") == (SHAPES[kind][3] > 0)


def test_backup_diagram_targets_are_the_books():
    assert plotting.BACKUPS["td0"][1] == r"$R_{t+1} + \gamma V(S_{t+1})$"
    assert r"\max_a Q(S_{t+1}, a)" in plotting.BACKUPS["q_learning"][1]
    assert r"Q(S_{t+1}, A_{t+1})" in plotting.BACKUPS["sarsa"][1]
    assert plotting.BACKUPS["mc"][1] == "$G_t$"


def test_backup_diagram_panels_and_bad_input():
    fig = plotting.backup_diagram(["sarsa", "q_learning", "expected_sarsa"])
    assert len(fig.axes) == 3
    assert texts(fig, "title") == ["SARSA", "Q-learning", "Expected SARSA"]
    fig, axes = plt.subplots(1, 2)
    assert plotting.backup_diagram(["td0", "mc"], ax=axes) is fig
    assert plotting.backup_diagram("td0", ax=axes[0]) is fig
    with pytest.raises(ValueError, match="unknown backup diagram kind 'td'; known"):
        plotting.backup_diagram("td")
    with pytest.raises(ValueError, match="unknown backup diagram kind 'v'"):
        plotting.backup_diagram(["td0", "v"])
    with pytest.raises(ValueError, match="2 kinds need 2 axes, got 1"):
        plotting.backup_diagram(["td0", "mc"], ax=[axes[0]])
    with pytest.raises(ValueError, match="at least one"):
        plotting.backup_diagram([])


# -- agent-environment loop and GPI ----------------------------------------------------
def test_agent_environment_loop_signals():
    fig = plotting.agent_environment_loop()
    assert texts(fig, "box") == ["Agent", "Environment"]
    signals = texts(fig, "signal")
    for symbol in ("$A_t$", "$R_t$", "$S_t$", "$R_{t+1}$", "$S_{t+1}$"):
        assert any(symbol in s for s in signals), symbol
    assert len(patches(fig, mpatches.FancyArrowPatch)) == 3
    fig, ax = plt.subplots()
    assert plotting.agent_environment_loop(ax=ax) is fig


def test_gpi_diagram_kinds():
    both = plotting.gpi_diagram()
    assert len(both.axes) == 2
    lines = plotting.gpi_diagram("lines")
    assert r"$V_*,\ \pi_*$" in texts(lines, "point")
    assert {r"$V = V_\pi$", r"$\pi = \mathrm{greedy}(V)$"} == set(texts(lines, "line"))
    cycle = plotting.gpi_diagram("cycle")
    assert any(r"V \to V_\pi" in t for t in texts(cycle, "step"))
    assert any(r"\pi \to \mathrm{greedy}(V)" in t for t in texts(cycle, "step"))
    with pytest.raises(ValueError, match="kind must be 'both', 'cycle' or 'lines'"):
        plotting.gpi_diagram("zigzag")
    with pytest.raises(ValueError, match="needs 2 axes, got 1"):
        plotting.gpi_diagram("both", ax=plt.subplots()[1])


# -- every diagram: readable and deterministic -----------------------------------------
DIAGRAMS = {
    "agent_environment_loop": plotting.agent_environment_loop,
    "sleep_run_icecream": lambda: plotting.model_graph(
        rl.examples.sleep_run_icecream()
    ),
    "student_chain": lambda: plotting.model_graph(rl.examples.student_chain()),
    "student_mrp": lambda: plotting.model_graph(
        rl.examples.student_mrp(), values="compute"
    ),
    "student_mdp": lambda: plotting.model_graph(rl.examples.student_mdp()),
    "student_mdp_values": lambda: plotting.model_graph(
        rl.examples.student_mdp(), values="compute"
    ),
    "backup_mrp": lambda: plotting.backup_diagram("mrp"),
    "backup_v_q": lambda: plotting.backup_diagram(["v_pi", "q_pi"]),
    "backup_stars": lambda: plotting.backup_diagram(["v_star", "q_star"]),
    "backup_td_mc": lambda: plotting.backup_diagram(["td0", "mc"]),
    "backup_control": lambda: plotting.backup_diagram(
        ["sarsa", "q_learning", "expected_sarsa"]
    ),
    "gpi": plotting.gpi_diagram,
}


def notebook_svg(fig) -> str:
    """The SVG as the notebooks' inline backend writes it (setup_notebook)."""
    with matplotlib.rc_context({"svg.hashsalt": "rlnotes"}):
        return print_figure(fig, "svg", metadata={"Date": None})


@pytest.mark.parametrize("name", list(DIAGRAMS))
def test_diagram_is_readable_in_the_column_and_deterministic(name):
    fig = DIAGRAMS[name]()
    assert plotting.check_text_size(fig, width_px=720) >= 9.0
    # each figure fits the column nearly unscaled, so its text keeps its size
    assert fig.get_tightbbox().width <= 9.6
    first = notebook_svg(fig)
    plt.close("all")
    second = notebook_svg(DIAGRAMS[name]())
    assert first == second
    assert not re.search(r"0x[0-9a-f]{6,}", first)


def test_default_layouts_are_silvers_drawings_and_labels_rename():
    for model, name in [
        (rl.examples.student_chain(), "student_chain"),
        (rl.examples.student_mrp(), "student_chain"),
        (rl.examples.student_mdp(), "student_mdp"),
        (rl.examples.sleep_run_icecream(), "sleep_run_icecream"),
        (rl.examples.random_walk(), "random_walk"),
    ]:
        assert plotting.default_layout(model) is plotting.LAYOUTS[name]
        fig = plotting.model_graph(model)
        shapes = patches(fig, mpatches.Circle) + patches(fig, mpatches.Rectangle)
        drawn = sorted(
            tuple(np.round(p.center if hasattr(p, "center") else p.get_center(), 6))
            for p in shapes
            if not (isinstance(p, mpatches.Circle) and p.radius < 0.1)  # dots
        )
        expected = sorted(plotting.LAYOUTS[name].pos[s] for s in model.states)
        np.testing.assert_allclose(drawn, expected, atol=1e-6)
    fig = plotting.model_graph(
        rl.examples.student_chain(), labels={"C1": "Class 1", "FB": "Facebook"}
    )
    names = texts(fig, "state")
    assert names[0] == "Class 1" and names[5] == "Facebook" and names[1] == "C2"
