"""Diagrams: backup diagrams, the agent-environment loop, GPI."""

from __future__ import annotations

from types import MappingProxyType

import matplotlib as mpl
import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.path import Path

from ._ink import (
    INK,
    LABEL_PT,
    NODE_PT,
    new_figure,
    text_extent,
)

# -- Diagrams: backup diagrams --------------------------------------------------------

_STATE_R = 0.11  # open circle of a state, inches
_ACTION_R = 0.05  # solid dot of an action
_LEVEL = 0.62  # vertical distance between levels

#: ``kind: (title, target)`` of :func:`backup_diagram`, in the book's notation.
BACKUPS = MappingProxyType(
    {
        "mrp": (
            r"$V$ of an MRP",
            r"$\mathcal{R}_s + \gamma\sum_{s'}\mathcal{P}_{ss'} V(s')$",
        ),
        "v_pi": (
            r"$V_\pi$: expectation",
            r"$\sum_a \pi(a|s)\,(\mathcal{R}^a_s + \gamma\sum_{s'}"
            r"\mathcal{P}^a_{ss'} V_\pi(s'))$",
        ),
        "q_pi": (
            r"$Q_\pi$: expectation",
            r"$\mathcal{R}^a_s + \gamma\sum_{s'}\mathcal{P}^a_{ss'}"
            r"\sum_{a'}\pi(a'|s')\,Q_\pi(s',a')$",
        ),
        "v_star": (
            r"$V_*$: optimality",
            r"$\max_a\,(\mathcal{R}^a_s + \gamma\sum_{s'}\mathcal{P}^a_{ss'} V_*(s'))$",
        ),
        "q_star": (
            r"$Q_*$: optimality",
            r"$\mathcal{R}^a_s + \gamma\sum_{s'}\mathcal{P}^a_{ss'}"
            r"\max_{a'} Q_*(s',a')$",
        ),
        "td0": ("TD(0)", r"$R_{t+1} + \gamma V(S_{t+1})$"),
        "mc": ("Monte Carlo", r"$G_t$"),
        "sarsa": ("SARSA", r"$R_{t+1} + \gamma Q(S_{t+1}, A_{t+1})$"),
        "q_learning": ("Q-learning", r"$R_{t+1} + \gamma \max_a Q(S_{t+1}, a)$"),
        "expected_sarsa": (
            "Expected SARSA",
            r"$R_{t+1} + \gamma \sum_a \pi(a|S_{t+1})\, Q(S_{t+1}, a)$",
        ),
    }
)


class _Tree:
    """States (open circles), actions (dots), terminals (squares), lines, arcs, text."""

    def __init__(self):
        self.nodes: list[tuple[float, float, str]] = []
        self.lines: list[tuple[int, int]] = []
        self.arcs: list[tuple[int, float, float]] = []  # node, from, to (degrees)
        self.texts: list[tuple[float, float, str, str, str]] = []

    def node(self, x: float, y: float, kind: str) -> int:
        self.nodes.append((x, y, kind))
        return len(self.nodes) - 1

    def child(self, parent: int, x: float, kind: str) -> int:
        i = self.node(x, self.nodes[parent][1] - _LEVEL, kind)
        self.lines.append((parent, i))
        return i

    def fan(self, parent: int, kind: str, n: int, width: float) -> list[int]:
        x = self.nodes[parent][0]
        return [
            self.child(parent, x + dx, kind) for dx in np.linspace(-width, width, n)
        ]

    def arc(self, parent: int, children: list[int], label: bool = True) -> None:
        x, y, _ = self.nodes[parent]
        angles = [
            np.degrees(np.arctan2(self.nodes[c][1] - y, self.nodes[c][0] - x))
            for c in children
        ]
        self.arcs.append((parent, min(angles), max(angles)))
        if label:
            self.label(x - 0.3, y - 0.22, "max", "right", "center")

    def label(self, x: float, y: float, text: str, ha="left", va="center") -> None:
        self.texts.append((x, y, text, ha, va))

    def beside(self, i: int, text: str, side: str = "right") -> None:
        x, y, kind = self.nodes[i]
        r = _STATE_R if kind != "action" else _ACTION_R
        dx = (r + 0.07) * (1 if side == "right" else -1)
        self.label(x + dx, y, text, "left" if side == "right" else "right")

    def on_line(self, i: int, j: int, text: str, side: str = "left", t: float = 0.5):
        (x0, y0, _), (x1, y1, _) = self.nodes[i], self.nodes[j]
        x, y = x0 + t * (x1 - x0), y0 + t * (y1 - y0)
        dx = -0.08 if side == "left" else 0.08
        self.label(x + dx, y, text, "right" if side == "left" else "left")


def _backup_tree(kind: str) -> _Tree:
    tree = _Tree()
    if kind == "mrp":
        s = tree.node(0.0, 0.0, "state")
        leaves = tree.fan(s, "state", 3, 0.6)
        tree.beside(s, "$s$")
        tree.on_line(s, leaves[0], r"$\mathcal{P}_{ss'}$")
        tree.beside(leaves[2], "$s'$")
    elif kind in ("v_pi", "v_star"):
        s = tree.node(0.0, 0.0, "state")
        actions = tree.fan(s, "action", 3, 0.78)
        leaves = [tree.fan(a, "state", 2, 0.22) for a in actions]
        tree.beside(s, "$s$")
        if kind == "v_pi":
            tree.on_line(s, actions[0], r"$\pi$")
        tree.beside(actions[2], "$a$")
        tree.on_line(actions[2], leaves[2][1], "$r$", "right", 0.6)
        tree.beside(leaves[2][1], "$s'$")
        tree.on_line(actions[0], leaves[0][0], "$p$", "left", 0.6)
        if kind == "v_star":
            tree.arc(s, actions)
    elif kind in ("q_pi", "q_star"):
        sa = tree.node(0.0, 0.0, "action")
        states = tree.fan(sa, "state", 2, 0.6)
        leaves = [tree.fan(s, "action", 3, 0.25) for s in states]
        tree.beside(sa, "$s, a$")
        tree.on_line(sa, states[0], "$p$")
        tree.on_line(sa, states[1], "$r$", "right")
        tree.beside(states[1], "$s'$")
        if kind == "q_pi":
            tree.on_line(states[0], leaves[0][0], r"$\pi$", "left", 0.6)
        tree.beside(leaves[1][2], "$a'$")
        if kind == "q_star":
            for state, acts in zip(states, leaves, strict=True):
                tree.arc(state, acts, label=state == states[0])
    elif kind == "td0":
        s = tree.node(0.0, 0.0, "state")
        a = tree.child(s, 0.0, "action")
        s1 = tree.child(a, 0.0, "state")
        tree.beside(s, "$S_t$")
        tree.beside(a, "$A_t$")
        tree.on_line(a, s1, "$R_{t+1}$", "right")
        tree.beside(s1, "$S_{t+1}$")
    elif kind == "mc":
        s = tree.node(0.0, 0.0, "state")
        tree.beside(s, "$S_t$")
        node = s
        for step in range(3):
            a = tree.child(node, 0.0, "action")
            node = tree.child(a, 0.0, "state" if step < 2 else "terminal")
            if step == 0:
                tree.beside(a, "$A_t$")
                tree.on_line(a, node, "$R_{t+1}$", "right")
        tree.beside(node, "$T$ (terminal)")
    elif kind in ("sarsa", "q_learning", "expected_sarsa"):
        sa = tree.node(0.0, 0.0, "action")
        s1 = tree.child(sa, 0.0, "state")
        tree.beside(sa, "$S_t, A_t$")
        tree.on_line(sa, s1, "$R_{t+1}$", "right")
        tree.beside(s1, "$S_{t+1}$")
        if kind == "sarsa":
            a1 = tree.child(s1, 0.0, "action")
            tree.beside(a1, "$A_{t+1}$")
        else:
            fan = tree.fan(s1, "action", 3, 0.5)
            tree.beside(fan[2], "$a$")
            if kind == "q_learning":
                tree.arc(s1, fan)
            else:
                tree.on_line(s1, fan[0], r"$\pi$", "left", 0.55)
    else:
        raise ValueError(
            f"unknown backup diagram kind {kind!r}; known: {list(BACKUPS)}"
        )
    return tree


def _draw_tree(ax, tree: _Tree) -> None:
    sizes = {"state": _STATE_R, "action": _ACTION_R, "terminal": _STATE_R}
    for i, j in tree.lines:
        (x0, y0, k0), (x1, y1, k1) = tree.nodes[i], tree.nodes[j]
        d = np.array([x1 - x0, y1 - y0])
        d /= np.hypot(*d)
        a = np.array([x0, y0]) + sizes[k0] * d
        b = np.array([x1, y1]) - sizes[k1] * d
        ax.plot(
            [a[0], b[0]],
            [a[1], b[1]],
            color=INK,
            lw=1.1,
            zorder=1,
            solid_capstyle="butt",
        )
    for x, y, kind in tree.nodes:
        if kind == "state":
            patch = mpatches.Circle((x, y), _STATE_R, fc="white", ec=INK, lw=1.3)
        elif kind == "action":
            patch = mpatches.Circle((x, y), _ACTION_R, fc=INK, ec=INK, lw=0)
        else:
            h = _STATE_R
            patch = mpatches.Rectangle(
                (x - h, y - h), 2 * h, 2 * h, fc="0.6", ec=INK, lw=1.3
            )
        patch.set_zorder(2)
        ax.add_patch(patch)
    for i, theta1, theta2 in tree.arcs:
        x, y, _ = tree.nodes[i]
        ax.add_patch(
            mpatches.Arc(
                (x, y), 0.6, 0.6, theta1=theta1, theta2=theta2, color=INK, lw=1.1
            )
        )
    for x, y, text, ha, va in tree.texts:
        ax.text(x, y, text, ha=ha, va=va, fontsize=LABEL_PT, color=INK, label="node")


def _tree_extent(tree: _Tree) -> tuple[np.ndarray, np.ndarray]:
    points = [np.array([x, y]) for x, y, _ in tree.nodes]
    low = np.min(points, axis=0) - _STATE_R
    high = np.max(points, axis=0) + _STATE_R
    for x, y, text, ha, _ in tree.texts:
        w, h = text_extent(text, LABEL_PT)
        x0 = x if ha == "left" else x - w
        low = np.minimum(low, [x0, y - h / 2])
        high = np.maximum(high, [x0 + w, y + h / 2])
    return low, high


def backup_diagram(kind, *, ax=None):
    """Backup diagram(s) in Sutton & Barto's style (Figures 3.4, 3.5, 6.x).

    Open circles are states, solid dots actions, a grey square the terminal
    state, an arc a maximum. ``kind`` is one of :data:`BACKUPS` (``"mrp"``, ``"v_pi"``,
    ``"q_pi"``, ``"v_star"``, ``"q_star"``, ``"td0"``, ``"mc"``, ``"sarsa"``,
    ``"q_learning"``, ``"expected_sarsa"``), or a list of them for panels side by
    side (then ``ax`` is None or one Axes per kind). Each panel has the kind's
    name above and the target of its update below. Returns the Figure.
    """
    kinds = [kind] if isinstance(kind, str) else list(kind)
    if not kinds:
        raise ValueError("give at least one backup diagram kind")
    for k in kinds:
        if not isinstance(k, str) or k not in BACKUPS:
            raise ValueError(
                f"unknown backup diagram kind {k!r}; known: {list(BACKUPS)}"
            )
    axes = None
    if ax is not None:
        axes = [ax] if isinstance(ax, mpl.axes.Axes) else list(ax)
        if len(axes) != len(kinds):
            raise ValueError(
                f"{len(kinds)} kinds need {len(kinds)} axes, got {len(axes)}"
            )
    panels = []
    for k in kinds:
        tree = _backup_tree(k)
        title, target = BACKUPS[k]
        low, high = _tree_extent(tree)
        title_h = text_extent(title, NODE_PT, "bold")[1]
        target_w, target_h = text_extent(target, LABEL_PT)
        title_w = text_extent(title, NODE_PT, "bold")[0]
        half = max(-low[0], high[0], target_w / 2, title_w / 2) + 0.12
        top = high[1] + 0.16 + title_h
        bottom = low[1] - 0.18 - target_h
        panels.append((tree, title, target, half, top, bottom, low, high))
    width = sum(2 * p[3] for p in panels)
    top = max(p[4] for p in panels) + 0.05
    bottom = min(p[5] for p in panels) - 0.05
    if axes is None:
        fig = plt.figure(figsize=(width, top - bottom))
        left = 0.0
        axes = []
        for p in panels:
            axes.append(fig.add_axes((left / width, 0.0, 2 * p[3] / width, 1.0)))
            left += 2 * p[3]
    for a, (tree, title, target, half, _, _, low, high) in zip(
        axes, panels, strict=True
    ):
        _draw_tree(a, tree)
        a.text(
            0.0,
            high[1] + 0.16,
            title,
            ha="center",
            va="bottom",
            fontsize=NODE_PT,
            fontweight="bold",
            label="title",
        )
        a.text(
            0.0,
            low[1] - 0.18,
            target,
            ha="center",
            va="top",
            fontsize=LABEL_PT,
            label="target",
        )
        a.set_xlim(-half, half)
        a.set_ylim(bottom, top)
        a.set_aspect("equal")
        a.set_axis_off()
    return axes[0].figure


# -- Diagrams: the agent-environment loop and GPI -------------------------------------


def _arrow(ax, points, *, head: bool = True, style: str = "-", lw: float = 1.3):
    """A polyline through ``points`` (inches), with an arrowhead at the end."""
    path = Path(np.asarray(points, dtype=float))
    ax.add_patch(
        mpatches.FancyArrowPatch(
            path=path,
            arrowstyle="-|>,head_length=0.5,head_width=0.22" if head else "-",
            mutation_scale=14,
            lw=lw,
            linestyle=style,
            color=INK,
            joinstyle="miter",
            capstyle="butt",
            zorder=2,
        )
    )


def _box(ax, centre, width: float, height: float, text: str) -> None:
    x, y = centre
    ax.add_patch(
        mpatches.FancyBboxPatch(
            (x - width / 2, y - height / 2),
            width,
            height,
            boxstyle="round,pad=0,rounding_size=0.08",
            fc="white",
            ec=INK,
            lw=1.4,
            zorder=3,
        )
    )
    ax.text(
        x,
        y,
        text,
        ha="center",
        va="center",
        fontsize=NODE_PT + 1,
        fontweight="bold",
        zorder=4,
        label="box",
    )


def agent_environment_loop(*, ax=None):
    """The agent-environment interface (Sutton & Barto 2018, Figure 3.1).

    The agent in state ``S_t`` with reward ``R_t`` sends the action ``A_t``; the
    environment answers with ``R_{t+1}`` and ``S_{t+1}``, which cross the dashed
    line to become the agent's ``R_t`` and ``S_t`` of the next time step.
    Returns the Figure.
    """
    fig, ax = new_figure(ax, 5.6, 2.7)
    agent, env = (3.3, 2.3), (3.4, 0.55)
    _box(ax, agent, 1.5, 0.6, "Agent")
    _box(ax, env, 2.1, 0.6, "Environment")
    right, left = agent[0] + 0.75, env[0] - 1.05
    # the action leaves the agent to the right and enters the environment
    _arrow(
        ax, [(right, agent[1]), (5.0, agent[1]), (5.0, env[1]), (env[0] + 1.05, env[1])]
    )
    ax.text(
        5.1,
        (agent[1] + env[1]) / 2,
        "action\n$A_t$",
        ha="left",
        va="center",
        fontsize=LABEL_PT + 1,
        label="signal",
        linespacing=1.3,
    )
    # reward (inner) and state (outer) leave the environment to the left
    inner, outer = 1.45, 0.95
    y_r, y_s = env[1] + 0.13, env[1] - 0.13
    into = agent[0] - 0.75
    _arrow(
        ax,
        [(left, y_r), (inner, y_r), (inner, agent[1] - 0.13), (into, agent[1] - 0.13)],
    )
    _arrow(
        ax,
        [(left, y_s), (outer, y_s), (outer, agent[1] + 0.13), (into, agent[1] + 0.13)],
    )
    ax.text(
        inner + 0.1,
        1.45,
        "reward\n$R_t$",
        ha="left",
        va="center",
        fontsize=LABEL_PT + 1,
        label="signal",
        linespacing=1.3,
    )
    ax.text(
        outer - 0.1,
        1.45,
        "state\n$S_t$",
        ha="right",
        va="center",
        fontsize=LABEL_PT + 1,
        label="signal",
        linespacing=1.3,
    )
    # the time step: what the environment emits now is what the agent sees next
    x_step = 1.8
    ax.plot(
        [x_step, x_step],
        [env[1] - 0.42, env[1] + 0.42],
        color=INK,
        lw=1.0,
        ls=(0, (3, 2)),
        zorder=1,
    )
    ax.text(
        (x_step + left) / 2,
        y_r + 0.04,
        "$R_{t+1}$",
        ha="center",
        va="bottom",
        fontsize=LABEL_PT,
        label="signal",
    )
    ax.text(
        (x_step + left) / 2,
        y_s - 0.04,
        "$S_{t+1}$",
        ha="center",
        va="top",
        fontsize=LABEL_PT,
        label="signal",
    )
    ax.set_xlim(0.2, 5.8)
    ax.set_ylim(0.0, 2.7)
    return fig


def _gpi_lines(ax) -> None:
    """Sutton & Barto's converging lines, with the zig-zag of GPI between them."""
    star = np.array([4.4, 1.0])
    up_start, low_start = np.array([0.3, 2.0]), np.array([0.3, 0.0])

    def on(start, x):
        return start + (x - start[0]) / (star[0] - start[0]) * (star - start)

    ax.plot(*np.transpose([up_start, star]), color=INK, lw=1.6)
    ax.plot(*np.transpose([low_start, star]), color=INK, lw=1.6)
    ax.text(
        0.3,
        2.1,
        r"$V = V_\pi$",
        ha="left",
        va="bottom",
        fontsize=NODE_PT,
        label="line",
        rotation=-13.4,
        rotation_mode="anchor",
    )
    ax.text(
        0.45,
        -0.1,
        r"$\pi = \mathrm{greedy}(V)$",
        ha="left",
        va="top",
        fontsize=NODE_PT,
        label="line",
        rotation=13.4,
        rotation_mode="anchor",
    )
    point = np.array([0.55, 0.75])
    xs = star[0] - (star[0] - point[0]) * 0.74 ** np.arange(1, 8)
    for k, x in enumerate(xs):
        target = on(up_start if k % 2 == 0 else low_start, x)
        if np.hypot(*(target - star)) < 0.25:
            break
        _arrow(ax, [point, target], lw=1.1)
        if k == 0:
            ax.text(
                *(point + target) / 2 + np.array([-0.1, 0.0]),
                "evaluation",
                ha="right",
                va="center",
                fontsize=LABEL_PT,
                label="step",
            )
        if k == 1:
            ax.text(
                *target + np.array([0.12, -0.12]),
                "improvement",
                ha="left",
                va="top",
                fontsize=LABEL_PT,
                label="step",
            )
        point = target
    ax.plot([point[0], star[0]], [point[1], star[1]], color=INK, lw=1.0, ls=":")
    ax.add_patch(mpatches.Circle(star, 0.06, color=INK, zorder=3))
    ax.text(
        star[0] + 0.15,
        star[1],
        r"$V_*,\ \pi_*$",
        ha="left",
        va="center",
        fontsize=NODE_PT,
        label="point",
    )
    ax.add_patch(mpatches.Circle(np.array([0.55, 0.75]), 0.05, color=INK, zorder=3))
    ax.text(
        0.45,
        0.75,
        r"$V_0,\ \pi_0$",
        ha="right",
        va="center",
        fontsize=LABEL_PT,
        label="point",
    )


def _gpi_cycle(ax) -> None:
    """Sutton & Barto's evaluation/improvement cycle between pi and V."""
    pi, V = np.array([0.0, 0.0]), np.array([2.4, 0.0])
    for xy, text in ((pi, r"$\pi$"), (V, "$V$")):
        ax.text(*xy, text, ha="center", va="center", fontsize=NODE_PT + 4, label="node")
    for start, end, rad, label, y in (
        (
            pi + [0.2, 0.18],
            V + [-0.2, 0.18],
            -0.45,
            "evaluation\n" + r"$V \to V_\pi$",
            0.7,
        ),
        (
            V + [-0.2, -0.18],
            pi + [0.2, -0.18],
            -0.45,
            "improvement\n" + r"$\pi \to \mathrm{greedy}(V)$",
            -0.7,
        ),
    ):
        ax.add_patch(
            mpatches.FancyArrowPatch(
                start,
                end,
                connectionstyle=f"arc3,rad={rad}",
                arrowstyle="-|>,head_length=0.5,head_width=0.22",
                mutation_scale=14,
                lw=1.3,
                color=INK,
            )
        )
        ax.text(
            1.2,
            y,
            label,
            ha="center",
            va="bottom" if y > 0 else "top",
            fontsize=LABEL_PT,
            label="step",
            linespacing=1.3,
        )
    ax.text(
        1.2,
        -1.75,
        r"$\pi_*$" + "          " + r"$V_*$",
        ha="center",
        va="center",
        fontsize=NODE_PT + 2,
        label="node",
    )
    _arrow(ax, [(1.2, -1.28), (1.2, -1.55)], lw=1.0)


def gpi_diagram(kind: str = "both", *, ax=None):
    """Generalised policy iteration (Sutton & Barto 2018, Section 4.6).

    ``kind="cycle"``: evaluation ``V -> V_pi`` and improvement
    ``pi -> greedy(V)`` as two arrows between ``pi`` and ``V``; ``"lines"``: the
    two goals as lines that meet in ``(V_*, pi_*)``, with the zig-zag of
    alternating steps towards them; ``"both"`` side by side (``ax`` None or two
    Axes). Returns the Figure.
    """
    draws = {
        "cycle": [(_gpi_cycle, (-0.5, 2.9), (-2.1, 1.45))],
        "lines": [(_gpi_lines, (-0.4, 5.3), (-0.6, 2.45))],
    }
    draws["both"] = draws["cycle"] + draws["lines"]
    if kind not in draws:
        raise ValueError(f"kind must be 'both', 'cycle' or 'lines', got {kind!r}")
    panels = draws[kind]
    if ax is None:
        widths = [x1 - x0 for _, (x0, x1), _ in panels]
        height = max(y1 - y0 for _, _, (y0, y1) in panels)
        fig = plt.figure(figsize=(sum(widths), height))
        axes, left = [], 0.0
        for w in widths:
            axes.append(fig.add_axes((left / sum(widths), 0.0, w / sum(widths), 1.0)))
            left += w
    else:
        axes = [ax] if isinstance(ax, mpl.axes.Axes) else list(ax)
        if len(axes) != len(panels):
            raise ValueError(f"kind={kind!r} needs {len(panels)} axes, got {len(axes)}")
    height = max(y1 - y0 for _, _, (y0, y1) in panels)
    for a, (draw, (x0, x1), (y0, y1)) in zip(axes, panels, strict=True):
        draw(a)
        middle = (y0 + y1) / 2
        a.set_xlim(x0, x1)
        a.set_ylim(middle - height / 2, middle + height / 2)
        a.set_aspect("equal")
        a.set_axis_off()
    return axes[0].figure
