"""Drawing helpers shared by the graphs and the diagrams (private to plotting)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.font_manager import FontProperties
from matplotlib.textpath import text_to_path

# -- Diagrams: shared drawing helpers --------------------------------------------------

INK = "black"
#: Rewards and values, red as on Silver's slides (contrast 6.1:1 on white).
ACCENT = "#b2182b"
LABEL_PT = 11.0
NODE_PT = 12.0
GAP = 0.04  # inches between a line and its label or node


def is_math(line: str) -> bool:
    return line.count("$") >= 2 and line.count("$") % 2 == 0


def text_extent(text: str, size: float, weight: str = "normal") -> tuple[float, float]:
    """``(width, height)`` in inches of a (multi-line, maybe mathtext) text."""
    prop = FontProperties(size=size, weight=weight)
    lines = text.split("\n")
    width = max(
        text_to_path.get_text_width_height_descent(line, prop, ismath=is_math(line))[0]
        for line in lines
    )
    tallest = max(
        sum(text_to_path.get_text_width_height_descent(line, prop, ismath=True)[1:])
        if is_math(line)
        else size
        for line in lines
    )
    return width / 72.0, (tallest + (len(lines) - 1) * 1.2 * size) / 72.0


def new_figure(ax, width: float, height: float):
    """A figure of ``width x height`` inches with one bare axes, or the given ``ax``."""
    if ax is None:
        fig = plt.figure(figsize=(width, height))
        ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_axis_off()
    ax.set_aspect("equal")
    return ax.figure, ax


def signed(x: float, fmt: str = "{:g}") -> str:
    """``x`` with an explicit sign and a typographic minus: ``+10``, ``−2``, ``0``."""
    text = fmt.format(abs(x))
    if float(text) == 0:
        return fmt.format(0.0)
    return ("+" if x > 0 else "\u2212") + text


def number(x: float, fmt: str) -> str:
    """``fmt.format(x)`` with a typographic minus and no ``-0``."""
    text = fmt.format(x)
    if float(text) == 0:
        text = fmt.format(0.0)
    return text.replace("-", "\u2212")


def dense(P) -> np.ndarray:
    """A dense array of a model's transition probabilities (sparse or not)."""
    if hasattr(P, "toarray"):
        P = P.toarray()
    return np.asarray(P, dtype=float)
