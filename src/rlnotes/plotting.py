"""Plotting helpers for the book: deterministic SVG figures and RL-specific plots."""

from __future__ import annotations

import matplotlib as mpl


def setup_notebook() -> None:
    """Inline figures as deterministic SVG, so nbval can compare them.

    A fixed ``svg.hashsalt`` makes matplotlib's element ids repeatable and dropping
    the ``Date`` metadata removes the timestamp.
    """
    from matplotlib_inline.backend_inline import set_matplotlib_formats

    mpl.rcParams["svg.hashsalt"] = "rlnotes"
    mpl.rcParams["figure.figsize"] = (6.4, 4.0)
    set_matplotlib_formats("svg", metadata={"Date": None})
