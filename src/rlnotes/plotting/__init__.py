"""Plotting helpers for the book: deterministic SVG figures and RL-specific plots.

By job: :mod:`~rlnotes.plotting.plots` (learning curves, value maps, bandits),
:mod:`~rlnotes.plotting.graphs` (chains, MRPs and MDPs as graphs),
:mod:`~rlnotes.plotting.diagrams` (backup, agent-environment and GPI diagrams),
:mod:`~rlnotes.plotting.textsize` (the smallest text a figure draws).
"""

from __future__ import annotations

import matplotlib as mpl

from .diagrams import BACKUPS, agent_environment_loop, backup_diagram, gpi_diagram
from .graphs import LAYOUTS, GraphLayout, circle_layout, default_layout, model_graph
from .plots import (
    CLIFF_MOVES,
    GRID_MOVES,
    bandit_arms,
    bandit_curves,
    bandit_parameter_study,
    learning_curve,
    path_updates,
    policy_arrows,
    q_table,
    value_heatmap,
)
from .textsize import CSS_PX_PER_INCH, check_text_size, text_sizes

__all__ = [
    "BACKUPS",
    "CLIFF_MOVES",
    "CSS_PX_PER_INCH",
    "GRID_MOVES",
    "LAYOUTS",
    "GraphLayout",
    "agent_environment_loop",
    "backup_diagram",
    "bandit_arms",
    "bandit_curves",
    "bandit_parameter_study",
    "check_text_size",
    "circle_layout",
    "default_layout",
    "gpi_diagram",
    "learning_curve",
    "model_graph",
    "path_updates",
    "policy_arrows",
    "q_table",
    "setup_notebook",
    "text_sizes",
    "value_heatmap",
]


def setup_notebook() -> None:
    """Inline figures as deterministic SVG, so nbval can compare them.

    A fixed ``svg.hashsalt`` makes matplotlib's element ids repeatable and dropping
    the ``Date`` metadata removes the timestamp.
    """
    from matplotlib_inline.backend_inline import set_matplotlib_formats

    mpl.rcParams["svg.hashsalt"] = "rlnotes"
    mpl.rcParams["figure.figsize"] = (6.4, 4.0)
    set_matplotlib_formats("svg", metadata={"Date": None})
