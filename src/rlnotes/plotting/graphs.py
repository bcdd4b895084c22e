"""Graphs of Markov chains, MRPs and MDPs: layouts and :func:`model_graph`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import matplotlib.patches as mpatches
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.path import Path

from .. import _checks
from ._ink import (
    ACCENT,
    GAP,
    INK,
    LABEL_PT,
    NODE_PT,
    dense,
    number,
    signed,
    text_extent,
)

# -- Diagrams: graphs of Markov chains, MRPs and MDPs ---------------------------------


@dataclass(frozen=True)
class GraphLayout:
    """Where :func:`model_graph` draws a model, in inches (at ``scale=1``).

    Parameters
    ----------
    pos
        ``{state: (x, y)}``, the centre of every state.
    bends
        ``{(s, s'): rad}``: curvature of the edge from ``s`` to ``s'`` (matplotlib's
        ``arc3`` rad, positive bends to the right of the direction of travel).
        Unlisted edges are straight, or bent apart when several join two nodes or
        a straight line would cross a node.
    loops
        ``{state: degrees}``: direction of the self-loop(s) of a state (0 = right,
        90 = up); default: the widest gap between the state's edges.
    notes
        ``{state: degrees}``: direction of a state's ``R = ...`` note (MRPs).
    dots
        ``{(state, action): (x, y)}``: the black dot of a stochastic action (MDPs);
        default: towards the successors.
    """

    pos: Mapping
    bends: Mapping = field(default_factory=dict)
    loops: Mapping = field(default_factory=dict)
    notes: Mapping = field(default_factory=dict)
    dots: Mapping = field(default_factory=dict)


_STUDENT = {"C1": (0.0, 1.0), "C2": (1.8, 1.0), "C3": (3.6, 1.0), "FB": (0.0, 2.5)}

#: Default layouts of the book's models, after the lecture's and David Silver's
#: drawings (RL course, lecture 2): the student chain, MRP (same states) and MDP;
#: and Sutton & Barto's random walk.
LAYOUTS = MappingProxyType(
    {
        "sleep_run_icecream": GraphLayout(
            pos={"Sleep": (0.0, 0.0), "Run": (2.8, 0.0), "Ice Cream": (1.4, 2.3)},
            bends={
                ("Sleep", "Run"): 0.18,
                ("Run", "Sleep"): 0.18,
                ("Sleep", "Ice Cream"): 0.18,
                ("Ice Cream", "Sleep"): 0.18,
                ("Run", "Ice Cream"): 0.18,
                ("Ice Cream", "Run"): 0.18,
            },
            loops={"Sleep": 210.0, "Run": -30.0, "Ice Cream": 90.0},
        ),
        "student_chain": GraphLayout(
            pos={
                **_STUDENT,
                "Pass": (5.3, 1.0),
                "Pub": (2.7, -0.5),
                "Sleep": (4.45, 2.5),
            },
            loops={"FB": 135.0},
        ),
        "student_mdp": GraphLayout(
            pos={**_STUDENT, "C2": (2.0, 1.0), "C3": (4.0, 1.0), "Sleep": (4.0, 2.6)},
            dots={("C3", "Pub"): (3.0, -0.4)},
            loops={"FB": 135.0},
        ),
        # Sutton & Barto's random walk (Example 6.2): a row, terminal ends.
        "random_walk": GraphLayout(
            pos={s: (1.25 * i, 0.0) for i, s in enumerate("LABCDER")},
        ),
    }
)


def circle_layout(states: Sequence, spacing: float = 2.0) -> GraphLayout:
    """The states on a circle, clockwise from the top, ``spacing`` inches apart."""
    n = len(states)
    if n == 1:
        return GraphLayout({states[0]: (0.0, 0.0)})
    radius = spacing / (2 * np.sin(np.pi / n)) if n > 2 else spacing / 2
    angles = np.pi / 2 - 2 * np.pi * np.arange(n) / n
    return GraphLayout(
        {
            s: (float(radius * np.cos(t)), float(radius * np.sin(t)))
            for s, t in zip(states, angles, strict=True)
        }
    )


def default_layout(model) -> GraphLayout:
    """The entry of :data:`LAYOUTS` whose states are the model's, else a circle."""
    states = set(model.states)
    for layout in LAYOUTS.values():
        if set(layout.pos) == states:
            return layout
    return circle_layout(list(model.states))


@dataclass
class _Node:
    xy: np.ndarray
    shape: str  # "circle", "square" or "dot"
    size: float  # radius or half side, in data units
    lines: tuple = ()  # (text, role, fontsize, weight, colour) top to bottom


@dataclass
class _Edge:
    u: int
    v: int
    text: str
    role: str
    rad: float | None = None
    loop: float | None = None  # direction of a self-loop, radians
    path: Path | None = None
    samples: np.ndarray | None = None
    anchors: list = field(default_factory=list)  # (point, normal, sides)


def _inside(node: _Node, points: np.ndarray, gap: float) -> np.ndarray:
    d = points - node.xy
    if node.shape == "square":
        return np.max(np.abs(d), axis=1) < node.size + gap
    return np.hypot(d[:, 0], d[:, 1]) < node.size + gap


def _quad(p, c, q, t):
    t = np.asarray(t)[:, None]
    return (1 - t) ** 2 * p + 2 * (1 - t) * t * c + t**2 * q


def _bezier_edge(edge: _Edge, nodes: list, gap: float) -> None:
    """Path, samples and label anchors of an edge between two different nodes."""
    u, v = nodes[edge.u], nodes[edge.v]
    p, q = u.xy, v.xy
    d = q - p
    c = (p + q) / 2 + edge.rad * np.array([d[1], -d[0]])
    t = np.linspace(0.0, 1.0, 401)
    pts = _quad(p, c, q, t)
    out_u = np.flatnonzero(~_inside(u, pts, gap))
    out_v = np.flatnonzero(~_inside(v, pts, gap))
    t0, t1 = t[out_u[0]], t[out_v[-1]]
    a, b = _quad(p, c, q, [t0, t1])
    control = a + (t1 - t0) * ((1 - t0) * (c - p) + t0 * (q - c))
    edge.path = Path([a, control, b], [Path.MOVETO, Path.CURVE3, Path.CURVE3])
    edge.samples = _quad(p, c, q, np.linspace(t0, t1, 41))
    side = np.array([d[1], -d[0]]) / np.hypot(*d)  # right of travel
    bulge = side if edge.rad > 0 else -side
    anchors = []
    for k in (0.5, 0.42, 0.58, 0.34, 0.66, 0.26, 0.74):
        point = _quad(p, c, q, [t0 + k * (t1 - t0)])[0]
        sides = ("out", "on", "in") if edge.rad != 0 else ("on", "out", "in")
        anchors.append((point, bulge, sides))
    edge.anchors = anchors


def _loop_edge(edge: _Edge, nodes: list, gap: float, scale: float) -> None:
    """A self-loop: a cubic Bezier out of and back into the node at ``edge.loop``."""
    node = nodes[edge.u]
    theta, spread = edge.loop, np.radians(24)
    reach = node.size + 0.85 / scale

    def at(r, angle):
        return node.xy + r * np.array([np.cos(angle), np.sin(angle)])

    r0 = node.size if node.shape == "circle" else node.size * 1.1
    p0, p3 = at(r0 + 0.005, theta + spread), at(r0 + gap, theta - spread)
    c1, c2 = at(reach, theta + 1.45 * spread), at(reach, theta - 1.45 * spread)
    edge.path = Path([p0, c1, c2, p3], [Path.MOVETO] + [Path.CURVE4] * 3)
    t = np.linspace(0, 1, 41)[:, None]
    edge.samples = (
        (1 - t) ** 3 * p0
        + 3 * (1 - t) ** 2 * t * c1
        + 3 * (1 - t) * t**2 * c2
        + t**3 * p3
    )
    outward = np.array([np.cos(theta), np.sin(theta)])
    edge.anchors = [(edge.samples[20], outward, ("out",))]


def _gaps(node_i: int, edges: list, nodes: list, taken: list) -> list[float]:
    """Directions (radians) away from a node's edges, widest gap first."""
    angles = list(taken)
    for e in edges:
        if e.loop is not None or e.path is None or node_i not in (e.u, e.v):
            continue
        # the curve leaves (and enters) a node towards its control point
        p, q = nodes[e.u].xy, nodes[e.v].xy
        d = q - p
        control = (p + q) / 2 + e.rad * np.array([d[1], -d[0]])
        direction = control - nodes[node_i].xy
        angles.append(float(np.arctan2(direction[1], direction[0])))
    if not angles:
        return [np.pi / 2 + k * np.pi / 4 for k in range(8)]
    angles = np.sort(np.mod(angles, 2 * np.pi))
    widths = np.diff(np.append(angles, angles[0] + 2 * np.pi))
    order = np.argsort(-widths, kind="stable")
    return [float(angles[i] + widths[i] / 2) for i in order]


class _Placer:
    """Greedy placement of label boxes away from nodes, edges and other labels."""

    def __init__(self, nodes: list, edges: list, gap: float):
        self.centres = np.array([n.xy for n in nodes])
        self.reach = np.array([n.size for n in nodes]) + gap
        self.square = np.array([n.shape == "square" for n in nodes])
        self.points = np.concatenate([e.samples for e in edges])
        self.owner = np.repeat(np.arange(len(edges)), [len(e.samples) for e in edges])
        self.boxes: list[np.ndarray] = []  # (x0, y0, x1, y1)

    def score(self, box: np.ndarray, own: int | None, on_line: bool) -> float:
        x0, y0, x1, y1 = box
        nearest = np.clip(self.centres, [x0, y0], [x1, y1]) - self.centres
        distance = np.where(
            self.square, np.max(np.abs(nearest), axis=1), np.hypot(*nearest.T)
        )
        cost = 1000.0 * np.count_nonzero(distance < self.reach)
        if self.boxes:
            other = np.array(self.boxes)
            w = np.minimum(x1, other[:, 2]) - np.maximum(x0, other[:, 0])
            h = np.minimum(y1, other[:, 3]) - np.maximum(y0, other[:, 1])
            hit = (w > 0) & (h > 0)
            cost += np.sum(hit * (1000 + 1000 * w * h))
        pts = self.points
        hits = (pts[:, 0] > x0) & (pts[:, 0] < x1) & (pts[:, 1] > y0) & (pts[:, 1] < y1)
        if own is not None and on_line:
            mine = self.owner == own
            if np.count_nonzero(hits & mine) > 0.6 * np.count_nonzero(mine):
                cost += 500.0  # the label would hide most of its own edge
            hits &= ~mine
        return float(cost + 10 * np.count_nonzero(hits))

    def place(self, candidates, half: np.ndarray, own: int | None) -> np.ndarray:
        """The best of ``candidates`` ``[(centre, on_line, penalty)]``, earlier
        ones on ties."""
        best, best_cost = None, np.inf
        for k, (centre, on_line, penalty) in enumerate(candidates):
            box = np.concatenate([centre - half, centre + half])
            cost = self.score(box, own, on_line) + penalty + 0.01 * k
            if cost < best_cost - 1e-9:
                best, best_cost = (centre, box), cost
        self.boxes.append(best[1])
        return best[0]


def _edge_candidates(edge: _Edge, half: np.ndarray, gap: float) -> list:
    """``[(centre, on_line, penalty)]`` for an edge's label, the preferred first.

    A label on a straight line, or outside a bend, clearly belongs to its edge;
    beside a straight line or inside a bend it could be read as the neighbour's,
    so those places cost a little more.
    """
    out = []
    straight = edge.loop is None and edge.rad == 0
    for point, normal, sides in edge.anchors:
        push = abs(normal[0]) * half[0] + abs(normal[1]) * half[1] + gap
        for side in sides:
            if side == "on":
                out.append((point, True, 0.0))
            else:
                sign = 1 if side == "out" else -1
                penalty = 5.0 if straight or side == "in" else 0.0
                out.append((point + sign * push * normal, False, penalty))
    return out


def _model_kind(model) -> str:
    from ..mdp.models import MDP, MRP, MarkovChain

    for cls, name in ((MDP, "mdp"), (MRP, "mrp"), (MarkovChain, "chain")):
        if isinstance(model, cls):
            return name
    raise TypeError(
        f"model_graph draws a MarkovChain, MRP or MDP, got {type(model).__name__}"
    )


def _state_values(model, kind: str, values) -> np.ndarray | None:
    if values is None:
        return None
    if isinstance(values, str):
        if values != "compute":
            raise ValueError(
                f"values must be an array, a mapping or 'compute', got {values!r}"
            )
        if kind == "chain":
            raise ValueError("a MarkovChain has no values; give an MRP or an MDP")
        if kind == "mrp":
            return model.values()
        from ..mdp import dp

        return dp.value_iteration(model).V
    if isinstance(values, Mapping):
        missing = [s for s in model.states if s not in values]
        if missing:
            raise ValueError(f"values has no entry for states {missing}")
        values = [values[s] for s in model.states]
    return _checks.real_array("values", values, (model.n_states,))


def _resolve_layout(model, layout) -> GraphLayout:
    if layout is None:
        layout = default_layout(model)
    elif isinstance(layout, str):
        if layout not in LAYOUTS:
            raise ValueError(f"unknown layout {layout!r}; known: {sorted(LAYOUTS)}")
        layout = LAYOUTS[layout]
    elif isinstance(layout, Mapping):
        layout = GraphLayout(dict(layout))
    elif not isinstance(layout, GraphLayout):
        raise TypeError(
            "layout must be a GraphLayout, a mapping {state: (x, y)} or a name in "
            f"LAYOUTS, got {type(layout).__name__}"
        )
    missing = [s for s in model.states if s not in layout.pos]
    if missing:
        raise ValueError(f"the layout has no position for states {missing}")
    for s in model.states:
        xy = layout.pos[s]
        if len(xy) != 2 or not np.all(np.isfinite(np.asarray(xy, dtype=float))):
            raise ValueError(f"the position of state {s!r} must be (x, y), got {xy!r}")
    return layout


def _wrap(label: str, size: float, width: float = 0.62) -> str:
    """Break a label wider than ``width`` inches at its spaces ("Ice\\nCream")."""
    if " " in label and text_extent(label, size)[0] > width:
        return label.replace(" ", "\n")
    return label


def _graph(model, values, layout, labels, value_fmt, prob_fmt, scale):
    """Nodes, edges and ``R = ...`` notes of a model, in layout units (``scale``
    inches each); sizes of text and nodes are fixed in inches."""
    kind = _model_kind(model)
    layout = _resolve_layout(model, layout)
    V = _state_values(model, kind, values)
    S = model.n_states
    labels = dict(labels or {})
    names = [_wrap(str(labels.get(s, s)), NODE_PT) for s in model.states]
    P = dense(model.P)
    if kind == "mdp":
        ends = np.asarray(model.terminal, dtype=bool)
    else:
        absorbing = np.abs(np.diag(P) - 1.0) <= _checks.ATOL
        ends = absorbing & (np.asarray(model.R) == 0) if kind == "mrp" else absorbing

    # Node sizes: one radius for all states, fitting the widest label (and value).
    nodes: list[_Node] = []
    blocks = []
    for i in range(S):
        lines = [(names[i], "state", NODE_PT, "normal", INK)]
        if V is not None:
            lines.append((number(V[i], value_fmt), "value", LABEL_PT, "bold", ACCENT))
        blocks.append(lines)
    w, h = 0.0, 0.0
    for lines in blocks:
        ext = [text_extent(t, size, weight) for t, _, size, weight, _ in lines]
        w = max(w, max(e[0] for e in ext))
        h = max(h, sum(e[1] for e in ext) + 0.03 * (len(ext) - 1))
    radius = max(0.3, 0.5 * np.hypot(w, h) + 0.05) / scale
    for i, s in enumerate(model.states):
        xy = np.asarray(layout.pos[s], dtype=float)
        nodes.append(
            _Node(
                xy,
                "square" if ends[i] else "circle",
                radius * (0.9 if ends[i] else 1.0),
                tuple(blocks[i]),
            )
        )

    edges: list[_Edge] = []
    rewards = {}
    if kind in ("chain", "mrp"):
        for i in range(S):
            for j in np.flatnonzero(P[i] > 0):
                if i == j and ends[i]:
                    continue
                edges.append(_Edge(i, int(j), number(P[i, j], prob_fmt), "probability"))
        if kind == "mrp":
            rewards = {i: f"R = {signed(float(model.R[i]))}" for i in range(S)}
    else:
        R = np.asarray(model.R, dtype=float)
        allowed = np.asarray(model.allowed, dtype=bool)
        for i in range(S):
            if ends[i]:
                continue
            for a in np.flatnonzero(allowed[i]):
                action = model.actions[a]
                text = f"{action}\nR = {signed(float(R[i, a]))}"
                succ = np.flatnonzero(P[i, a] > 0)
                if len(succ) == 1:
                    edges.append(_Edge(i, int(succ[0]), text, "action"))
                    continue
                key = (model.states[i], action)
                if key in layout.dots:
                    xy = np.asarray(layout.dots[key], dtype=float)
                else:
                    # half-way to the expected next position, or one unit away
                    # from the middle of the drawing if that is the state itself
                    centre = P[i, a] @ np.array([n.xy for n in nodes[:S]])
                    d = (centre - nodes[i].xy) / 2
                    if np.hypot(*d) < 2 * radius:
                        d = nodes[i].xy - np.mean([n.xy for n in nodes[:S]], axis=0)
                        if np.hypot(*d) < 1e-9:
                            d = np.array([0.0, -1.0])
                        d = d / np.hypot(*d)
                    xy = nodes[i].xy + d
                nodes.append(_Node(xy, "dot", 0.055 / scale))
                dot = len(nodes) - 1
                edges.append(_Edge(i, dot, text, "action"))
                for j in succ:
                    edges.append(
                        _Edge(dot, int(j), number(P[i, a, j], prob_fmt), "probability")
                    )

    # Curvature: given, or spread apart where several edges join two nodes.
    state_of = {i: s for i, s in enumerate(model.states)}
    groups: dict = {}
    for e in edges:
        if e.u != e.v:
            groups.setdefault((min(e.u, e.v), max(e.u, e.v)), []).append(e)
    for (lo, _), group in groups.items():
        for k, e in enumerate(group):
            given = layout.bends.get((state_of.get(e.u), state_of.get(e.v)))
            if given is not None:
                e.rad = float(given)
                continue
            # n edges between two nodes: bends spread evenly over [-0.22, 0.22]
            n = len(group)
            offset = 0.0 if n == 1 else 0.44 * (k / (n - 1) - 0.5)
            e.rad = offset if e.u == lo else -offset
    gap = GAP / scale
    for e in edges:
        if e.u == e.v:
            continue
        if e.rad == 0.0:
            for rad in (0.0, 0.15, -0.15, 0.3, -0.3, 0.45, -0.45):
                e.rad = rad
                _bezier_edge(e, nodes, gap)
                others = [n for k, n in enumerate(nodes) if k not in (e.u, e.v)]
                if not any(_inside(n, e.samples, gap).any() for n in others):
                    break
        _bezier_edge(e, nodes, gap)
    # Self-loops go in the widest gap between a state's other edges.
    for i in range(S):
        loops = [e for e in edges if e.u == e.v == i]
        taken = []
        for k, e in enumerate(loops):
            given = layout.loops.get(model.states[i])
            if given is not None and k == 0:
                e.loop = np.radians(given)
            else:
                e.loop = _gaps(i, edges, nodes, taken)[0]
            taken.extend([e.loop - 0.6, e.loop, e.loop + 0.6])
            _loop_edge(e, nodes, gap, scale)
    notes = []
    for i, text in rewards.items():
        loops = [e.loop + d for e in edges if e.u == e.v == i for d in (-0.6, 0, 0.6)]
        given = layout.notes.get(model.states[i])
        angles = ([np.radians(given)] if given is not None else []) + _gaps(
            i, edges, nodes, loops
        )
        notes.append((i, text, angles))
    return nodes, edges, notes


def _draw_graph(ax, nodes, edges, notes, scale):
    placer = _Placer(nodes, edges, GAP / scale)
    texts = []
    for k, e in enumerate(edges):
        w, h = text_extent(e.text, LABEL_PT)
        half = np.array([w / 2 + 0.03, h / 2 + 0.02]) / scale
        centre = placer.place(_edge_candidates(e, half, GAP / scale), half, k)
        texts.append((centre, e.text, e.role, INK, placer.boxes[-1]))
    for i, text, angles in notes:
        w, h = text_extent(text, LABEL_PT)
        half = np.array([w / 2 + 0.03, h / 2 + 0.02]) / scale
        node = nodes[i]
        candidates = []
        for angle in list(angles[:3]) + [np.pi * k / 6 for k in range(12)]:
            n = np.array([np.cos(angle), np.sin(angle)])
            reach = node.size + GAP / scale + abs(n[0]) * half[0] + abs(n[1]) * half[1]
            candidates.append((node.xy + reach * n, False, 0.0))
        centre = placer.place(candidates, half, None)
        texts.append((centre, text, "reward", ACCENT, placer.boxes[-1]))

    boxes = [b for *_, b in texts]
    boxes += [np.concatenate([n.xy - n.size, n.xy + n.size]) for n in nodes]
    boxes += [
        np.concatenate([e.samples.min(axis=0), e.samples.max(axis=0)]) for e in edges
    ]
    boxes = np.array(boxes)
    low, high = boxes[:, :2].min(axis=0), boxes[:, 2:].max(axis=0)
    margin = 0.06 / scale
    if ax is None:
        return low - margin, high + margin
    for node in nodes:
        if node.shape == "circle":
            patch = mpatches.Circle(node.xy, node.size, fc="white", ec=INK, lw=1.3)
        elif node.shape == "square":
            corner = node.xy - node.size
            patch = mpatches.Rectangle(
                corner, 2 * node.size, 2 * node.size, fc="white", ec=INK, lw=1.3
            )
        else:
            patch = mpatches.Circle(node.xy, node.size, fc=INK, ec=INK, lw=0)
        patch.set_zorder(3)
        ax.add_patch(patch)
        if node.lines:
            heights = [
                text_extent(t, size, weight)[1] / scale
                for t, _, size, weight, _ in node.lines
            ]
            y = node.xy[1] + (sum(heights) + 0.03 / scale * (len(heights) - 1)) / 2
            for (text, role, size, weight, colour), height in zip(
                node.lines, heights, strict=True
            ):
                ax.text(
                    node.xy[0],
                    y - height / 2,
                    text,
                    ha="center",
                    va="center",
                    fontsize=size,
                    fontweight=weight,
                    color=colour,
                    zorder=4,
                    label=role,
                    linespacing=1.2,
                )
                y -= height + 0.03 / scale
    for e in edges:
        arrow = mpatches.FancyArrowPatch(
            path=e.path,
            arrowstyle="-|>,head_length=0.5,head_width=0.22",
            mutation_scale=14,
            lw=1.1,
            color=INK,
            zorder=2,
        )
        ax.add_patch(arrow)
    for centre, text, role, colour, _ in texts:
        ax.text(
            centre[0],
            centre[1],
            text,
            ha="center",
            va="center",
            fontsize=LABEL_PT,
            color=colour,
            zorder=5,
            label=role,
            linespacing=1.2,
            bbox=dict(boxstyle="square,pad=0.05", fc="white", ec="none"),
        )
    return low - margin, high + margin


def model_graph(
    model,
    values=None,
    layout=None,
    *,
    labels: Mapping | None = None,
    value_fmt: str = "{:.1f}",
    prob_fmt: str = "{:.2g}",
    scale: float = 1.0,
    ax=None,
):
    """A Markov chain, MRP or MDP as a graph, in David Silver's style.

    States are circles labelled with ``model.states`` (``labels`` renames some),
    terminal states squares (absorbing states of a chain, zero-reward absorbing
    states of an MRP, ``mdp.terminal``; their self-loops are implied). Edges
    carry the nonzero transition probabilities of ``model.P``, self-loops as
    loops. An MRP writes ``R = R[s]`` next to each state. An MDP draws each
    available action as an edge labelled with its name and ``R[s, a]``: straight to
    the next state when it is certain, else to a black dot from which edges with
    the probabilities lead on.

    Parameters
    ----------
    values
        ``V`` to write into the states, rounded with ``value_fmt``: an array over
        ``model.states``, a mapping ``{state: value}``, or ``"compute"`` for
        ``mrp.values()`` or, for an MDP, ``V_*`` by value iteration.
    layout
        A :class:`GraphLayout`, a mapping ``{state: (x, y)}`` in inches, or a name
        in :data:`LAYOUTS`; default: the layout of the book's model with these
        states (:func:`default_layout`), else a circle.
    scale
        Inches per layout unit; text keeps its size. With ``ax`` the distances are
        scaled to fill the axes instead (text still keeps its size, so a small
        ``ax`` crowds the drawing: give it about the size of a standalone call).

    Every text's ``get_label()`` says what it is: ``"state"``, ``"value"``,
    ``"probability"``, ``"reward"`` (MRP) or ``"action"`` (MDP: name and reward).
    Returns the Figure.
    """
    scale = _checks.positive_real("scale", scale)
    args = (model, values, layout, labels, value_fmt, prob_fmt)
    if ax is not None:
        # fit the drawing to the given axes: text keeps its size, distances scale
        box = ax.get_position()
        size = np.array([box.width, box.height]) * ax.figure.get_size_inches()
        for _ in range(2):
            low, high = _draw_graph(None, *_graph(*args, scale), scale)
            scale *= float(np.min(size / ((high - low) * scale)))
    nodes, edges, notes = _graph(*args, scale)
    if ax is None:
        fig = plt.figure()
        ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
        low, high = _draw_graph(ax, nodes, edges, notes, scale)
        fig.set_size_inches(*((high - low) * scale))
    else:
        low, high = _draw_graph(ax, nodes, edges, notes, scale)
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_aspect("equal")
    ax.set_axis_off()
    return ax.figure
