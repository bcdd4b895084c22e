"""Plots of learning: curves, value heat maps, policy arrows, Q tables, bandits.

Each takes ``ax=`` (default: a new figure) and returns the Axes.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .. import _checks
from ..envs.grid import ACTIONS, MOVES

# -- RL plots: each takes ``ax=`` (default: a new figure) and returns the Axes. -------

#: ``(d_row, d_col)`` of each action index of the rlnotes grid worlds.
GRID_MOVES = MappingProxyType({i: MOVES[a] for i, a in enumerate(ACTIONS)})
#: The same for gymnasium's CliffWalking (0 up, 1 right, 2 down, 3 left).
CLIFF_MOVES = MappingProxyType({0: (-1, 0), 1: (0, 1), 2: (1, 0), 3: (0, -1)})


def _axes(ax):
    if ax is None:
        _, ax = plt.subplots()
    return ax


def _runs(results, y: str) -> tuple[np.ndarray, np.ndarray]:
    """``(x, Y)``: episode numbers and a (runs, episodes) array of ``y``."""
    if isinstance(results, pd.DataFrame):
        results = [results]
    if (
        isinstance(results, list | tuple)
        and results
        and all(isinstance(r, pd.DataFrame) for r in results)
    ):
        missing = [i for i, r in enumerate(results) if y not in r]
        if missing:
            raise ValueError(f"results {missing} have no column {y!r}")
        lengths = {len(r) for r in results}
        if len(lengths) != 1:
            raise ValueError(f"the runs have different numbers of episodes {lengths}")
        Y = np.array([r[y].to_numpy(dtype=float) for r in results])
        x = (
            results[0]["episode"].to_numpy()
            if "episode" in results[0]
            else np.arange(Y.shape[1])
        )
        return x, Y
    Y = _checks.real_array("results", results)
    if Y.ndim == 1:
        Y = Y[None, :]
    if Y.ndim != 2 or Y.shape[1] == 0:
        raise ValueError(
            f"results must be (episodes,) or (runs, episodes), got shape {Y.shape}"
        )
    return np.arange(Y.shape[1]), Y


def learning_curve(
    results,
    y: str = "return",
    *,
    window: int = 1,
    band: str | None = "std",
    label: str | None = None,
    color=None,
    ax=None,
):
    """The mean over runs of a per-episode quantity, smoothed, with a band.

    Parameters
    ----------
    results
        A DataFrame from :func:`rlnotes.run_episodes`, a list of them (one per
        seed), or an array of shape (episodes,) or (runs, episodes).
    y
        The column to plot (for DataFrames), e.g. ``"return"`` or ``"steps"``.
    window
        Trailing rolling mean over this many episodes, per run, before averaging.
    band
        ``"std"`` (mean +- one standard deviation over runs), ``"minmax"`` or
        ``None``; no band for a single run.
    """
    window = _checks.positive_int("window", window)
    if band not in ("std", "minmax", None):
        raise ValueError(f"band must be 'std', 'minmax' or None, got {band!r}")
    ax = _axes(ax)
    x, Y = _runs(results, y)
    smooth = pd.DataFrame(Y.T).rolling(window, min_periods=1).mean().to_numpy().T
    mean = smooth.mean(axis=0)
    (line,) = ax.plot(x, mean, label=label, color=color)
    if band is not None and len(smooth) > 1:
        if band == "std":
            low, high = mean - smooth.std(axis=0), mean + smooth.std(axis=0)
        else:
            low, high = smooth.min(axis=0), smooth.max(axis=0)
        ax.fill_between(x, low, high, color=line.get_color(), alpha=0.2, linewidth=0)
    ax.set_xlabel("episode")
    ax.set_ylabel(y if window == 1 else f"{y} (mean of {window})")
    if label is not None:
        ax.legend()
    return ax


def _cell(state, shape: tuple[int, int]) -> tuple[int, int]:
    """``(row, col)`` of a state: a pair as it is, an integer in row-major order."""
    n_rows, n_cols = shape
    if isinstance(state, int | np.integer) and not isinstance(state, bool):
        row, col = divmod(int(state), n_cols)
    elif (
        isinstance(state, tuple)
        and len(state) == 2
        and all(isinstance(i, int | np.integer) for i in state)
    ):
        row, col = int(state[0]), int(state[1])
    else:
        raise TypeError(f"a grid state must be (row, col) or an integer, got {state!r}")
    if not (0 <= row < n_rows and 0 <= col < n_cols):
        raise ValueError(f"state {state!r} is outside the grid of shape {shape}")
    return row, col


def _shape(shape, states) -> tuple[int, int]:
    if shape is not None:
        if len(shape) != 2:
            raise ValueError(f"shape must be (n_rows, n_cols), got {shape!r}")
        return (
            _checks.positive_int("n_rows", shape[0]),
            _checks.positive_int("n_cols", shape[1]),
        )
    cells = [s for s in states if isinstance(s, tuple) and len(s) == 2]
    if not cells or len(cells) != len(states):
        raise ValueError("give shape=(n_rows, n_cols) unless the states are (row, col)")
    return max(r for r, _ in cells) + 1, max(c for _, c in cells) + 1


def _mapping(values, shape, mdp, name: str) -> tuple[dict, tuple[int, int]]:
    """``({(row, col): value}, shape)`` from a mapping, an array over ``mdp.states``,
    a 2-D grid, or an array over row-major integer states (with ``shape``)."""
    if mdp is not None:
        if len(values) != mdp.n_states:
            raise ValueError(
                f"{name} has {len(values)} entries for {mdp.n_states} states"
            )
        values = dict(zip(mdp.states, values, strict=True))
        if shape is None and hasattr(mdp, "layout"):
            shape = mdp.layout.shape
    elif not isinstance(values, Mapping):
        grid = np.asarray(values)
        if grid.ndim == 2 and shape in (None, grid.shape):
            values = {cell: grid[cell] for cell in np.ndindex(grid.shape)}
        elif shape is not None and grid.ndim >= 1 and len(grid) == shape[0] * shape[1]:
            values = dict(enumerate(grid))
        else:
            raise ValueError(
                f"{name} must be a mapping state -> value, a 2-D grid, an array over "
                f"row-major states with shape=, or an array over mdp.states; got an "
                f"array of shape {grid.shape} with shape={shape}"
            )
    shape = _shape(shape, list(values))
    return {_cell(s, shape): v for s, v in values.items()}, shape


def _annotate(ax, image, grid: np.ndarray, fmt: str, dy: float) -> None:
    """Write each finite value on its cell, black or white for contrast."""
    for (row, col), value in np.ndenumerate(grid):
        if np.isfinite(value):
            red, green, blue, _ = image.cmap(image.norm(value))
            dark = 0.299 * red + 0.587 * green + 0.114 * blue < 0.5
            ax.text(
                col,
                row + dy,
                fmt.format(value),
                ha="center",
                va="center",
                fontsize="small",
                color="white" if dark else "black",
            )


def _image(ax, grid: np.ndarray, cmap, fmt: str | None, dy: float = 0.0):
    cmap = plt.get_cmap(cmap).with_extremes(bad="lightgrey")
    finite = grid[np.isfinite(grid)]
    vmin, vmax = (finite.min(), finite.max()) if finite.size else (0.0, 1.0)
    image = ax.imshow(np.ma.masked_invalid(grid), cmap=cmap, vmin=vmin, vmax=vmax)
    if fmt is not None:
        _annotate(ax, image, grid, fmt, dy)
    return image


def value_heatmap(
    V,
    shape: tuple[int, int] | None = None,
    *,
    mdp=None,
    policy=None,
    moves: Mapping | None = None,
    fmt: str | None = "{:.2f}",
    cmap="viridis",
    colorbar: bool = False,
    ax=None,
):
    """A state-value function on its grid, each cell annotated with its value.

    ``V`` is a mapping ``(row, col) -> value`` (or integer states in row-major order
    with ``shape``), a 2-D grid, or with ``mdp`` an array over ``mdp.states`` (which
    must be ``(row, col)``; a grid MDP gives its shape, walls stay blank). Cells
    without a value are grey. ``policy`` (as for :func:`policy_arrows`, with the
    same ``mdp`` and ``moves``) adds arrows below the values.
    """
    ax = _axes(ax)
    values, shape = _mapping(V, shape, mdp, "V")
    grid = np.full(shape, np.nan)
    for cell, value in values.items():
        grid[cell] = float(value)
    image = _image(ax, grid, cmap, fmt, dy=0.0 if policy is None else -0.25)
    if colorbar:
        ax.figure.colorbar(image, ax=ax)
    ax.set_xticks(range(shape[1]))
    ax.set_yticks(range(shape[0]))
    if policy is not None:
        policy_arrows(
            policy, shape, mdp=mdp, moves=moves or GRID_MOVES, ax=ax, _dy=0.18
        )
    return ax


def policy_arrows(
    policy,
    shape: tuple[int, int] | None = None,
    *,
    mdp=None,
    moves: Mapping = GRID_MOVES,
    color="black",
    ax=None,
    _dy: float = 0.0,
):
    """A greedy (or any deterministic) policy as one arrow per cell and best action.

    ``policy`` maps a state to an action index, or to an array of action values
    (an arrow for every maximal action, so ties show; e.g. ``agent.Q``). With
    ``mdp``, ``policy`` is an (S, A) array (arrows on each row's most probable
    actions) or an (S,) array of actions; terminal states get no arrow. ``moves``
    gives ``(d_row, d_col)`` of each action (``CLIFF_MOVES`` for CliffWalking).
    Draw it over :func:`value_heatmap` by passing the same ``ax``.
    """
    ax = _axes(ax)
    values, shape = _mapping(policy, shape, mdp, "policy")
    if mdp is not None:
        terminal = zip(mdp.states, mdp.terminal, strict=True)
        ends = {_cell(s, shape) for s, t in terminal if t}
        values = {cell: v for cell, v in values.items() if cell not in ends}
    # One action: an arrow across the cell. Ties: arrows out of the centre (tail
    # pivot), so that two opposite or perpendicular arrows don't read as a cross.
    arrows = {"middle": ([], [], [], []), "tail": ([], [], [], [])}
    length = 0.6 if _dy == 0 else 0.4
    for (row, col), value in values.items():
        value = np.asarray(value)
        actions = (
            [int(value)]
            if value.ndim == 0
            else np.flatnonzero(value == value.max()).tolist()
        )
        pivot, size = ("middle", length) if len(actions) == 1 else ("tail", length / 2)
        for a in actions:
            if a not in moves:
                raise ValueError(f"action {a} has no entry in moves {dict(moves)}")
            d_row, d_col = moves[a]
            X, Y, U, W = arrows[pivot]
            X.append(col)
            Y.append(row + _dy)
            U.append(size * d_col)
            W.append(size * d_row)
    if not ax.images:
        ax.set_xlim(-0.5, shape[1] - 0.5)
        ax.set_ylim(shape[0] - 0.5, -0.5)
        ax.set_aspect("equal")
        ax.set_xticks(range(shape[1]))
        ax.set_yticks(range(shape[0]))
    for pivot, (X, Y, U, W) in arrows.items():
        if X:
            ax.quiver(
                X,
                Y,
                U,
                W,
                angles="xy",
                scale_units="xy",
                scale=1,
                pivot=pivot,
                color=color,
            )
    return ax


def path_updates(
    mdp,
    path: Sequence,
    pairs: Sequence = (),
    *,
    moves: Mapping = GRID_MOVES,
    color="C3",
    ax=None,
):
    """One episode on a grid MDP: the ``path`` of cells taken, and an arrow for
    each ``(state index, action)`` in ``pairs`` (e.g. the pairs an update changed,
    :func:`rlnotes.experiments.figure_7_4`). ``S`` and ``G`` label the first and
    last cell; walls are grey.
    """
    ax = _axes(ax)
    shape = mdp.layout.shape
    grid = np.full(shape, np.nan)
    for cell in mdp.states:
        grid[_cell(cell, shape)] = 1.0
    ax.imshow(
        np.ma.masked_invalid(grid),
        cmap=plt.get_cmap("Greys").with_extremes(bad="lightgrey"),
        vmin=0,
        vmax=8,
    )
    cells = np.array([_cell(c, shape) for c in path], dtype=float)
    ax.plot(cells[:, 1], cells[:, 0], color="grey", linewidth=1.2, marker=".")
    for (row, col), text in ((cells[0], "S"), (cells[-1], "G")):
        ax.text(col, row, text, ha="center", va="center", fontweight="bold")
    if pairs:
        arrows: dict = {}
        for s, a in pairs:
            row = arrows.setdefault(mdp.states[s], np.zeros(mdp.n_actions))
            row[a] = 1.0
        policy_arrows(arrows, shape, moves=moves, color=color, ax=ax)
    ax.set_xticks(range(shape[1]))
    ax.set_yticks(range(shape[0]))
    return ax


def q_table(
    Q, states=None, *, actions=None, fmt: str | None = "{:.2f}", cmap="viridis", ax=None
):
    """A Q-table as an annotated heatmap: one row per state, one column per action.

    ``Q`` is an (S, A) array or a mapping state -> action values (``agent.Q``; rows
    in the order of ``states``, default sorted). ``actions`` labels the columns.
    """
    ax = _axes(ax)
    if isinstance(Q, Mapping):
        if states is None:
            states = sorted(Q)
        table = _checks.real_array("Q", [Q[s] for s in states])
    else:
        table = _checks.real_array("Q", Q)
        if states is None:
            states = range(len(table))
    if table.ndim != 2 or len(table) != len(states):
        raise ValueError(
            f"Q must be (S, A) with one row per state, got shape {table.shape}"
        )
    if actions is None:
        actions = range(table.shape[1])
    if len(actions) != table.shape[1]:
        raise ValueError(f"{len(actions)} action labels for {table.shape[1]} actions")
    _image(ax, table, cmap, fmt)
    ax.set_aspect("auto")
    ax.set_xticks(range(table.shape[1]), [str(a) for a in actions])
    ax.set_yticks(range(len(table)), [str(s) for s in states])
    ax.set_xlabel("action")
    ax.set_ylabel("state")
    return ax


# -- The k-armed testbed (rlnotes.games.bandits) --------------------------------------


def _bandit_label(key) -> str:
    """A legend entry: a number key is an epsilon (``figure_2_2``), a string as is."""
    if isinstance(key, str):
        return key
    return f"ε = {key:g}"


def _mapping_of(name: str, value, cls) -> None:
    """Refuse anything but a non-empty mapping of names to ``cls`` instances."""
    if not isinstance(value, Mapping) or not value:
        raise TypeError(
            f"{name} must be a non-empty mapping of name -> {cls.__name__}, "
            f"got {value!r}"
        )
    bad = [k for k, v in value.items() if not isinstance(v, cls)]
    if bad:
        raise TypeError(f"{name}[{bad[0]!r}] must be a {cls.__name__}")


def bandit_curves(results, *, ax=None, window: int = 1):
    """The two panels of Sutton & Barto's Figures 2.2-2.5: average reward and the
    % of runs that chose the optimal action, against the step.

    Parameters
    ----------
    results
        A mapping ``{name: BanditResult}``, as
        :func:`rlnotes.experiments.figure_2_2`, ``figure_2_3`` and ``figure_2_4``
        return it; a number key is read as an epsilon (legend "ε = 0.1"), a
        string key is the legend entry.
    ax
        ``None`` (a new figure) or two Axes: reward on the first, % optimal on
        the second.
    window
        Plot the mean of each block of ``window`` steps at the block's last step
        (1: every step), for long runs whose per-step curves are mostly noise.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..games.bandits import BanditResult

    window = _checks.positive_int("window", window)
    _mapping_of("results", results, BanditResult)
    steps = {len(r.average_reward) for r in results.values()}
    if len(steps) > 1:
        raise ValueError(
            f"results must have the same number of steps, got {sorted(steps)}"
        )
    if ax is None:
        fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    else:
        axes = list(ax) if not isinstance(ax, mpl.axes.Axes) else [ax]
        if len(axes) != 2:
            raise ValueError(f"ax must be None or two Axes, got {len(axes)}")
        fig = axes[0].figure
    steps = steps.pop()
    if steps % window:
        raise ValueError(f"window must divide the {steps} steps, got {window}")
    t = np.arange(window, steps + 1, window)

    def blocks(y):
        return y if window == 1 else y.reshape(-1, window).mean(axis=1)

    for key, r in results.items():
        label = _bandit_label(key)
        axes[0].plot(t, blocks(r.average_reward), lw=1.0, label=label)
        axes[1].plot(t, 100 * blocks(r.optimal), lw=1.0, label=label)
    axes[0].set(xlabel="steps", ylabel="average reward")
    axes[1].set(xlabel="steps", ylabel="% optimal action", ylim=(0, 100))
    axes[1].legend(loc="lower right")
    if ax is None:
        fig.tight_layout()
    return fig


_STUDY_SYMBOLS = {"epsilon": "ε", "alpha": "α", "c": "c", "Q1": "$Q_1$"}


def bandit_parameter_study(study, *, ax=None):
    """Sutton & Barto's Figure 2.6: each method's average reward over its
    parameter, on a log2 axis labelled 1/128 .. 4, with a bar of +-2 standard
    errors at each point.

    Parameters
    ----------
    study
        A mapping ``{method: ParameterStudy}``, as
        :func:`rlnotes.experiments.figure_2_6` returns it.
    ax
        ``None`` (a new figure) or the Axes to draw on.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..experiments.bandits import ParameterStudy

    _mapping_of("study", study, ParameterStudy)
    steps = sorted({s.steps for s in study.values()})
    if len(steps) > 1:
        raise ValueError(f"study must have one number of steps, got {steps}")
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4.6))
    powers = set()
    for method, s in study.items():
        x = np.log2(s.values)
        symbol = _STUDY_SYMBOLS.get(s.parameter, s.parameter)
        ax.errorbar(
            x,
            s.average_reward,
            yerr=2 * s.standard_error,
            lw=1.2,
            capsize=2,
            label=f"{method} ({symbol})",
        )
        powers.update(np.round(x).astype(int).tolist())
    ticks = np.arange(min(powers), max(powers) + 1)
    labels = [f"{2.0**p:g}" if p >= 0 else f"1/{2**-p}" for p in ticks]
    ax.set_xticks(ticks, labels)
    ax.set(
        xlabel="parameter (ε, α, c, $Q_1$), log scale",
        ylabel=f"average reward\nover the first {steps[0]} steps",
    )
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=2, fontsize="small")
    ax.figure.tight_layout()
    return ax.figure


def bandit_arms(q_star, *, ax=None):
    """One k-armed bandit problem as Sutton & Barto's Figure 2.1 draws it: the
    reward distribution N(q*(a), 1) of each arm as a violin of its exact
    density, with q*(a) marked.

    Parameters
    ----------
    q_star
        The true values ``q*(a)`` of one problem, shape ``(k,)`` (a row of
        :attr:`rlnotes.games.bandits.Testbed.q_star`).
    ax
        ``None`` (a new figure) or the Axes to draw on.

    Returns
    -------
    matplotlib.figure.Figure
    """
    q_star = _checks.real_array("q_star", q_star)
    if q_star.ndim != 1 or q_star.size == 0:
        raise ValueError(
            f"q_star must be a non-empty 1-d array, got shape {q_star.shape}"
        )
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3.6))
    y = np.linspace(-3.0, 3.0, 121)
    half_width = 0.4 * np.exp(-0.5 * y**2)  # the N(0, 1) density, peak 0.4 wide
    for a, q in enumerate(q_star, start=1):
        ax.fill_betweenx(y + q, a - half_width, a + half_width, color="0.8", lw=0)
        label = "$q_*(a)$" if a == 1 else None
        ax.plot([a - 0.4, a + 0.4], [q, q], color="k", lw=1.5, label=label)
    ax.axhline(0.0, color="0.5", lw=0.6, ls="--")
    ax.legend(loc="upper right")
    ax.set(
        xlabel="action",
        ylabel="reward distribution",
        xticks=np.arange(1, q_star.size + 1),
        xlim=(0.4, q_star.size + 0.6),
    )
    ax.figure.tight_layout()
    return ax.figure
