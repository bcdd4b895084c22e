"""Chapter 7's graded project: king's moves and a stochastic wind (S&B Exercises
6.9 and 6.10).

The student writes ``windy_model(moves, stochastic)``: the model ``(P, R)`` of
Sutton & Barto's windy gridworld with ``moves`` = 4 (up, down, right, left), 8
(king's moves) or 9 (king's moves and "stay"), and a stochastic wind if
``stochastic``, in the package's array convention: ``P[s, a, s']`` and ``R[s,
a]``, states ``s = 10 row + col``. The expected answer is the package's MDP,
:func:`rlnotes.envs.examples.windy_gridworld` (its rules are
:func:`rlnotes.envs.grid.build`'s). Criteria (:func:`criteria`):

- *returns*: each of the :data:`CASES` returns ``(P, R)`` of the right shapes;
- *probabilities*: every ``P[s, a]`` is a distribution (within :data:`TOLERANCE`);
- *four moves*, *king's moves*, *stay*, *stochastic wind*: every ``(s, a)``'s
  next-state distribution and expected reward within :data:`TOLERANCE` of the
  package's, the first mismatches named with their cell, action, the expected
  and the returned next cells, and a hint for the typical mistakes;
- *optimal length* (behaviour, exact): policy iteration on the submission's own
  model gives the optimal expected episode length from the start, which must be
  the package's (15, 7, 7 and the stochastic optima) within :data:`TOLERANCE_LENGTH`;
- *SARSA* (behaviour): the package's :class:`~rlnotes.learn.agents.SarsaAgent`,
  as in the chapter (alpha 0.5, epsilon 0.1, gamma 1), learns on the
  submission's king's-move model, run in the grader: in each of :data:`SEEDS`
  runs of :data:`EPISODES` episodes, the mean length of the last :data:`LAST`
  episodes is at most :data:`MAX_LENGTH` steps. benchmarks/grade_windy.py
  measures the false-fail rate of a correct model (and of the wrong ones).

The submission runs in the sandbox; its arrays come back as plain data, and the
grader builds the MDP and the environment from them.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from functools import cache

import numpy as np

from ..envs import examples
from ..envs.environments import GridWorldEnv
from ..envs.grid import ACTION_SETS, MOVES, GridMDP
from ..learn.agents import SarsaAgent
from ..learn.loop import EpisodeLimitWarning, run_episodes
from ..mdp import dp
from .functions import BadResult, Function, Outcome, Project, outcome
from .sandbox import SubmissionError

__all__ = [
    "CASES",
    "CONTRACT",
    "EPISODES",
    "LAST",
    "MAX_LENGTH",
    "PROJECT",
    "SEEDS",
    "TOLERANCE",
    "TOLERANCE_LENGTH",
    "as_mdp",
    "check_model",
    "criteria",
    "expected",
    "optimal_length",
    "sarsa_lengths",
]

#: The calls ``windy_model(moves, stochastic)``, each graded under its criterion.
CASES = (
    ("four moves", 4, False),
    ("king's moves", 8, False),
    ("stay", 9, False),
    ("stochastic wind", 4, True),
    ("stochastic wind", 8, True),
    ("stochastic wind", 9, True),
)
#: Every P[s, a, s'] and R[s, a] within TOLERANCE of the package's.
TOLERANCE = 1e-9
#: The optimal expected episode length within TOLERANCE_LENGTH of the package's.
TOLERANCE_LENGTH = 1e-6
#: SARSA on the king's-move model: runs (seeds 0..SEEDS-1), episodes per run, the
#: last episodes measured, their largest allowed mean length, a step cap per episode.
SEEDS, EPISODES, LAST, MAX_LENGTH, CAP = 3, 150, 50, 40.0, 2000
#: The chapter's SARSA: step size, exploration.
ALPHA, EPSILON = 0.5, 0.1
N_ROWS, N_COLS = 7, 10
START, GOAL = (3, 0), (3, 7)
_MOVES = {4: "four", 8: "king", 9: "king+stay"}


def _call(moves: int, stochastic: bool) -> str:
    return f"windy_model({moves}, {stochastic})"


@cache
def expected(moves: int, stochastic: bool) -> GridMDP:
    """The package's model for ``windy_model(moves, stochastic)``.

    Examples
    --------
    >>> mdp = expected(9, True)
    >>> mdp.P.shape, mdp.actions[-1]
    ((70, 9, 70), 'stay')
    """
    return examples.windy_gridworld(moves=_MOVES[moves], stochastic=stochastic)


def optimal_length(mdp) -> float:
    """The optimal expected episode length from the start: ``-V*(start)``, by
    policy iteration (every step pays -1).

    Examples
    --------
    >>> [round(optimal_length(expected(m, s)), 4) for m, s in ((4, False), (8, False),
    ...                                                        (8, True))]
    [15.0, 7.0, 11.8198]
    """
    return -float(dp.policy_iteration(mdp).V[mdp.index(START)])


def _returned(f: Function, moves: int, stochastic: bool):
    """``(P, R)`` as float arrays of the right shapes, or the message why not."""
    call = _call(moves, stochastic)
    try:
        out = f(moves, stochastic, what=call)
    except (SubmissionError, BadResult) as err:
        return str(err)
    if not isinstance(out, list) or len(out) != 2:
        kind = f"{len(out)} values" if isinstance(out, list) else "one value"
        return f"{call} returned {kind}, expected a pair (P, R)"
    try:
        P, R = (np.asarray(x, dtype=float) for x in out)
    except (TypeError, ValueError):
        return f"{call}: P and R must be arrays (or nested lists) of numbers"
    S = N_ROWS * N_COLS
    for name, x, shape in (("P", P, (S, moves, S)), ("R", R, (S, moves))):
        if x.shape != shape:
            why = f"{call}: {name} has shape {x.shape}, expected {shape}"
            if moves == 9 and x.shape[1:2] == (8,):
                why += ": the ninth action is 'stay'"
            return why
        if not np.isfinite(x).all():
            return f"{call}: {name} is not finite"
    return P, R


def _cell(s: int) -> tuple[int, int]:
    return divmod(int(s), N_COLS)


def _spread(p) -> str:
    """``{(0, 7): 0.333, (1, 7): 0.667}``: a next-state distribution in cells."""
    items = [f"{_cell(t)}: {p[t]:.3g}" for t in np.flatnonzero(np.abs(p) > 1e-12)]
    return "{" + ", ".join(items[:5]) + (", ..." if len(items) > 5 else "") + "}"


def _probabilities(name: str, P) -> str:
    """``""`` if every row of ``P`` is a distribution, else the first bad row."""
    sums = P.sum(axis=2)
    bad = (np.abs(sums - 1) > TOLERANCE) | (P < -TOLERANCE).any(axis=2)
    if not bad.any():
        return ""
    s, a = (int(i) for i in np.argwhere(bad)[0])
    action = ACTION_SETS["king+stay"][a]
    why = f"{name}: state {_cell(s)}, action {action}: P sums to {sums[s, a]:.4g}"
    if (P < -TOLERANCE).any():
        why += ", with negative entries"
    if _cell(s) == GOAL:
        why += ": the goal is absorbing, P[goal, a, goal] = 1"
    elif abs(sums[s, a] - 2 / 3) < 1e-6 or abs(sums[s, a] - 1 / 3) < 1e-6:
        why += (": where two pushes of the wind land on the same cell (at the top"
                " edge), add their probabilities (+=), do not overwrite")  # fmt: skip
    return f"{why} ({int(bad.sum())} rows of {bad.size} are not distributions)"


def _hint(mismatches, P, moves, stochastic) -> str:
    """A hint from the mismatched ``(s, a)`` pairs for the typical mistakes."""
    wind = examples.WINDY_GRIDWORLD_WIND
    actions = ACTION_SETS[_MOVES[moves]]
    moves_of = {a: MOVES[actions[a]] for a in range(len(actions))}
    far = [
        (s, a) for s, a in mismatches
        if any(abs(_cell(t)[0] - _cell(s)[0]) > 4 or abs(_cell(t)[1] - _cell(s)[1]) > 1
               for t in np.flatnonzero(P[s, a] > 1e-12))
    ]  # fmt: skip
    if far:
        s, a = far[0]
        return (f"from {_cell(s)} it lands on {_spread(P[s, a])}: a move or a push "
                "off the grid wraps around (a negative index counts from the end "
                "in Python); clip at the edge")  # fmt: skip
    diagonal = [(s, a) for s, a in mismatches if all(moves_of[a])]
    if diagonal and len(diagonal) == len(mismatches):
        s, a = diagonal[0]
        r, c = _cell(s)
        dr, dc = moves_of[a]
        if not (0 <= r + dr < N_ROWS and 0 <= c + dc < N_COLS):
            return (
                "a diagonal move that would leave the grid is blocked as a whole"
                " (the agent stays, then the wind blows), not clipped per axis"
            )
    across = [
        (s, a) for s, a in mismatches
        if moves_of[a][1] != 0 and 0 <= _cell(s)[1] + moves_of[a][1] < N_COLS
        and wind[_cell(s)[1]] != wind[_cell(s)[1] + moves_of[a][1]]
    ]  # fmt: skip
    if across and len(across) == len(mismatches):
        return (
            "every mismatch is a move between columns of different wind: the "
            "wind is that of the column the agent leaves, not the one it enters"
        )
    want = expected(moves, stochastic).P
    gusts = [
        (s, a) for s, a in mismatches
        if wind[_cell(s)[1]] == 0 and (P[s, a] > 1e-12).sum() > (want[s, a] > 0).sum()
    ]  # fmt: skip
    if stochastic and gusts:
        return ("a calm column (wind 0) has no gusts: the stochastic wind varies "
                "by one cell only where there is wind")  # fmt: skip
    return ""


def check_model(name: str, moves: int, stochastic: bool, P, R) -> str:
    """``""`` if ``(P, R)`` is the package's model, else the mismatches and a hint.

    Examples
    --------
    >>> mdp = expected(8, False)
    >>> check_model("king's moves", 8, False, mdp.P, mdp.R)
    ''
    """
    want = expected(moves, stochastic)
    call = _call(moves, stochastic)
    wrong = (np.abs(P - want.P) > TOLERANCE).any(axis=2)
    wrong |= np.abs(R - want.R) > TOLERANCE
    if not wrong.any():
        return ""
    pairs = [(int(s), int(a)) for s, a in np.argwhere(wrong)]
    shown = []
    for s, a in pairs[:2]:
        action = want.actions[a]
        text = f"state {_cell(s)}, action {action}: expected {_spread(want.P[s, a])}"
        text += f", got {_spread(P[s, a])}"
        if abs(R[s, a] - want.R[s, a]) > TOLERANCE:
            text += f"; expected R = {want.R[s, a]:g}, got {R[s, a]:.4g}"
        shown.append(text)
    hint = _hint(pairs, P, moves, stochastic)
    return (f"{call}: {len(pairs)} of {wrong.size} (s, a) differ; " + "; ".join(shown)
            + (f": {hint}" if hint else ""))  # fmt: skip


def as_mdp(moves: int, stochastic: bool, P, R) -> GridMDP:
    """The submission's model as a :class:`GridMDP` on the package's layout
    (ValueError if ``P`` is not a model)."""
    want = expected(moves, stochastic)
    return GridMDP(P, R, 1.0, states=want.states, actions=want.actions,
                   terminal=want.terminal, layout=want.layout)  # fmt: skip


def sarsa_lengths(mdp: GridMDP, seeds: int = SEEDS, first_seed: int = 0) -> list:
    """Per run: the mean length of the last :data:`LAST` of :data:`EPISODES`
    episodes of the chapter's SARSA on ``mdp`` (``inf`` if one was cut at
    :data:`CAP` steps)."""
    env = GridWorldEnv(mdp)
    out = []
    for seed in range(first_seed, first_seed + seeds):
        agent = SarsaAgent(ALPHA, 1.0, n_actions=mdp.n_actions, epsilon=EPSILON,
                           seed=seed)  # fmt: skip
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", EpisodeLimitWarning)
            frame = run_episodes(agent, env, EPISODES, max_steps=CAP, seed=seed)
        last = frame.iloc[-LAST:]
        out.append(float(last["steps"].mean()) if last["terminated"].all()
                   else float("inf"))  # fmt: skip
    return out


def criteria(f: Function) -> Iterator[Outcome]:
    """*returns*, *probabilities*, the four model criteria, *optimal length*,
    *SARSA*."""
    got = {(m, st): _returned(f, m, st) for _, m, st in CASES}
    bad = [x for x in got.values() if isinstance(x, str)]
    shapes = "(P, R) of shapes (70, moves, 70) and (70, moves)"
    yield outcome("returns", bad, f"{len(CASES) - len(bad)} of {len(CASES)} calls "
                  f"return {shapes}")  # fmt: skip
    usable = {k: v for k, v in got.items() if not isinstance(v, str)}
    problems = {k: _probabilities(_call(*k), v[0]) for k, v in usable.items()}
    yield outcome("probabilities", [m for m in problems.values() if m],
                  f"every P[s, a] of the {len(usable)} usable calls sums to 1 "
                  f"(within {TOLERANCE:g}) with no negative entry")  # fmt: skip
    for name in dict.fromkeys(n for n, _, _ in CASES):
        keys = [(m, st) for n, m, st in CASES if n == name]
        failed = [got[k] if isinstance(got[k], str) else
                  check_model(name, *k, *got[k]) for k in keys]  # fmt: skip
        calls = ", ".join(_call(*k) for k in keys)
        yield outcome(name, [m for m in failed if m],
                      f"{calls}: every (s, a) as rlnotes.examples.windy_gridworld, "
                      f"within {TOLERANCE:g}")  # fmt: skip
    models, failed = {}, []
    for k, (P, R) in usable.items():
        if problems[k]:
            failed.append(f"{_call(*k)}: not measured, P is not a distribution")
            continue
        want = optimal_length(expected(*k))
        try:
            mdp = as_mdp(*k, P, R)
            length = optimal_length(mdp)
        except (ValueError, np.linalg.LinAlgError) as err:
            failed.append(f"{_call(*k)}: no optimal policy: {err}")
            continue
        models[k] = mdp  # SARSA runs only where DP found the goal reachable
        if not abs(length - want) <= TOLERANCE_LENGTH:
            failed.append(f"{_call(*k)}: the optimal episode length on your model "
                          f"is {length:.4f} steps, expected {want:.4f}")  # fmt: skip
    if len(usable) < len(CASES):
        failed.append(f"{len(CASES) - len(usable)} calls not usable")
    yield outcome("optimal length", failed, "policy iteration on your model: the "
                  "optimal expected episode length from (3, 0), as the package's "
                  f"(15, 7, 7, {optimal_length(expected(4, True)):.4f}, "
                  f"{optimal_length(expected(8, True)):.4f}, "
                  f"{optimal_length(expected(9, True)):.4f})")  # fmt: skip
    yield _sarsa(models.get((8, False)))


def _sarsa(mdp) -> Outcome:
    name = "SARSA"
    if mdp is None:
        return Outcome(name, False, f"not measured: {_call(8, False)} is not a "
                       "usable model (see returns, probabilities and optimal "
                       "length)")  # fmt: skip
    lengths = sarsa_lengths(mdp)
    shown = ", ".join(f"{x:.1f}" for x in lengths)
    return Outcome(
        name,
        max(lengths) <= MAX_LENGTH,
        f"the chapter's SARSA (alpha {ALPHA:g}, epsilon {EPSILON:g}) on your "
        f"king's-move model, {SEEDS} runs of {EPISODES} episodes: mean length of "
        f"the last {LAST} {shown} steps; each at most {MAX_LENGTH:g}",
    )


CONTRACT = f"""\
the contract (chapter 7, project windy-king: S&B Exercises 6.9 and 6.10):
  Your file defines windy_model(moves, stochastic) and returns (P, R), the model
  of the windy gridworld: 7 rows x 10 columns, start (3, 0), goal (3, 7), the
  upward wind of each column {examples.WINDY_GRIDWORLD_WIND}.
  - States: s = 10 * row + col (row 0 at the top). P[s, a, s'] (shape (70, moves,
    70)) is the probability of s' after action a in s; R[s, a] (shape (70,
    moves)) the expected reward: -1 for every step, the step into the goal too.
  - moves = 4: actions 0 up, 1 down, 2 right, 3 left; moves = 8 adds 4 up-right,
    5 down-right, 6 down-left, 7 up-left (king's moves); moves = 9 adds 8 stay.
  - A step: the move first; a move that would leave the grid leaves the agent
    where it is (a diagonal one too: it is one move, not clipped per axis; stay
    does not move). Then the wind of the column the agent LEFT pushes it up that
    many cells, stopping at the top row.
  - stochastic = True: in a windy column the push is the column's wind - 1, + 0
    or + 1 cell, each with probability 1/3; a calm column (wind 0) never pushes.
  - The goal is absorbing: P[37, a, 37] = 1 and R[37, a] = 0 for every a.

criteria (the expected answer: rlnotes.examples.windy_gridworld(moves=...,
stochastic=...), the package's MDP):
  API              windy_model(moves, stochastic) is defined
  returns          windy_model(4|8|9, False|True): (P, R) of the shapes above
  probabilities    every P[s, a] sums to 1 (within {TOLERANCE:g}), no negative entry
  four moves       windy_model(4, False): every P[s, a, s'] and R[s, a] within
                   {TOLERANCE:g} of the package's
  king's moves     windy_model(8, False): the same
  stay             windy_model(9, False): the same
  stochastic wind  windy_model(4|8|9, True): the same
  optimal length   policy iteration on your model: the optimal expected episode
                   length from the start within {TOLERANCE_LENGTH:g} of the
                   package's (15 steps, 7 with king's moves)
  SARSA            the package's SarsaAgent (alpha {ALPHA:g}, epsilon {EPSILON:g},
                   gamma 1) learns on your windy_model(8, False), in the grader:
                   {SEEDS} runs of {EPISODES} episodes, each run's last {LAST}
                   episodes at most {MAX_LENGTH:g} steps long on average
  own code         the file does not use rlnotes
  The grader's SARSA runs use fixed seeds: the verdict is not random.
"""

PROJECT = Project(
    name="windy-king",
    title="chapter 7: king's moves and stochastic wind",
    function="windy_model",
    params=("moves", "stochastic"),
    keywords=(),
    criteria=criteria,
    header=(
        f"{len(CASES)} calls graded exactly (tolerance {TOLERANCE:g}); SARSA: "
        f"{SEEDS} runs of {EPISODES} episodes",
    ),
    contract=CONTRACT,
)
