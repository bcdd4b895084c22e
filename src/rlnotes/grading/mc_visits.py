"""Chapter 6's graded project: first-visit and every-visit Monte Carlo prediction.

The student writes ``mc_values(episodes, n_states, gamma, first_visit)``: the
Monte Carlo estimate of ``V`` from a batch of episodes, the mean of the returns
that follow the first visit of each state in each episode (``first_visit``
True), or every visit. ``episodes`` is a list of episodes, each a list of steps
``[s, r, s1]`` (state, reward, next state; the last step's ``s1`` is the
terminal state). It returns ``n_states`` numbers; a state with no return,
unvisited or terminal, has value 0.

The expected answer is the package's exact batch-MC limit,
:func:`rlnotes.learn.batch.sample_means`. Criteria (:func:`criteria`):

- *first-visit* and *every-visit*: the hidden cases (:func:`cases`): Sutton &
  Barto's Exercise 5.5 (one state, an episode of 10 steps), episodes of the
  five-state random walk, random episodes of random chains with discounts from
  0.5 to 1; every ``V(s)`` within :data:`TOLERANCE`;
- *unbiased* (behaviour): on Exercise 5.5's chain (stay with probability
  :data:`STAY`, reward 1 per step, so ``V = 1 / (1 - STAY)``) the mean of the
  first-visit estimates from :data:`BATCHES` one-episode batches lies within 4
  standard errors of ``V``, and the every-visit mean within 4 of ``(V + 1) / 2``,
  the mean of every-visit's biased estimate. The episodes are the grader's, drawn
  from a fixed seed, so the verdict is not random: a correct submission returns
  the reference's numbers, which pass with the margins that
  tests/test_grade_projects.py checks.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ..learn import batch
from ..learn.loop import Transition
from .functions import BadResult, Function, Outcome, Project, answer_vector, vector
from .sandbox import SubmissionError

__all__ = [
    "BATCHES",
    "CONTRACT",
    "PROJECT",
    "STAY",
    "TOLERANCE",
    "biased_means",
    "cases",
    "expected",
]

#: Every V(s) within TOLERANCE * (1 + max |V|).
TOLERANCE = 1e-9
#: Exercise 5.5's chain for the behaviour check: stay with this probability.
STAY = 0.9
#: One-episode batches of the behaviour check.
BATCHES = 400
SEED = 6


def _walk_episode(rng, n: int = 5):
    """One episode of the random walk: states 1..n, terminals 0 and n + 1,
    reward 1 on reaching n + 1."""
    s, steps = (n + 1) // 2, []
    while 0 < s <= n:
        s1 = s + (1 if rng.random() < 0.5 else -1)
        steps.append([s, float(s1 == n + 1), s1])
        s = s1
    return steps


def _chain_episode(rng, S: int, stay: float):
    """Random moves among ``S`` states, ended (state S) with probability 1 - stay;
    rewards with 2 decimals."""
    s, steps = int(rng.integers(S)), []
    while True:
        end = rng.random() > stay
        s1 = S if end else int(rng.integers(S))
        steps.append([s, float(np.round(rng.normal(), 2)), s1])
        if end:
            return steps
        s = s1


def cases(seed: int = SEED) -> list[tuple[str, list, int, float]]:
    """The hidden cases: ``(name, episodes, n_states, gamma)``."""
    rng = np.random.default_rng(seed)
    out = [("Exercise 5.5: one state, 10 steps of reward 1", [[[0, 1.0, 0]] * 9
            + [[0, 1.0, 1]]], 2, 1.0)]  # fmt: skip
    out.append(("random walk, 1 episode", [_walk_episode(rng)], 7, 1.0))
    out.append(("random walk, 20 episodes", [_walk_episode(rng) for _ in range(20)],
                7, 1.0))  # fmt: skip
    for i, (S, gamma, n) in enumerate(((3, 0.9, 5), (6, 0.5, 10), (10, 1.0, 30))):
        episodes = [_chain_episode(rng, S, 0.8) for _ in range(n)]
        out.append((f"chain {i + 1} ({S} states, {n} episodes, gamma={gamma:g})",
                    episodes, S + 1, gamma))  # fmt: skip
    return out


def expected(episodes, n_states: int, gamma: float, first_visit: bool) -> np.ndarray:
    """The package's batch-MC limit of plain-data ``episodes``.

    Examples
    --------
    >>> episode = [[0, 1.0, 0]] * 9 + [[0, 1.0, 1]]  # S&B Exercise 5.5
    >>> [float(expected([episode], 2, 1.0, fv)[0]) for fv in (True, False)]
    [10.0, 5.5]
    """
    steps = [
        [Transition(s, 0, r, s1, k == len(e) - 1, False) for k, (s, r, s1) in
         enumerate(e)] for e in episodes
    ]  # fmt: skip
    return batch.sample_means(steps, n_states, gamma, first_visit=first_visit)


def _hint(got, episodes, n, gamma, first_visit, close) -> str:
    visited = np.zeros(n, dtype=bool)
    visited[[step[0] for e in episodes for step in e]] = True
    want = expected(episodes, n, gamma, first_visit)
    if close(got[visited], want[visited]):
        states = ", ".join(map(str, np.flatnonzero(~visited)[:4]))
        return (
            f"the states with no return ({states}: never left, or terminal) "
            "must have value 0"
        )
    if close(got, expected(episodes, n, gamma, not first_visit)):
        other = "every-visit" if first_visit else "first-visit"
        return f"it is the {other} estimate: is first_visit used?"
    if gamma != 1 and close(got, expected(episodes, n, 1.0, first_visit)):
        return "it is the estimate with gamma = 1: is gamma used?"
    if first_visit:
        V, N = np.zeros(n), np.zeros(n)
        for e in episodes:
            G, later = 0.0, {}
            for s, r, _ in reversed(e):
                G = r + gamma * G
                later.setdefault(s, G)  # the return after the *last* visit
            for s, g in later.items():
                V[s] += g
                N[s] += 1
        if close(got, np.divide(V, N, out=np.zeros(n), where=N > 0)):
            return (
                "it averages the return after the last visit of each episode, not"
                " the first: in a backward loop, the first visit is the last seen"
            )
    return ""


def _check(f: Function, name, episodes, n, gamma, first_visit) -> str:
    want = expected(episodes, n, gamma, first_visit)
    call = f"mc_values(episodes, {n}, {gamma:g}, first_visit={first_visit})"
    got, why = answer_vector(f, episodes, n, gamma, first_visit, n=n,
                             what=f"{name}: {call}")  # fmt: skip
    if got is None:
        return why
    scale = TOLERANCE * (1 + np.abs(want).max())

    def close(x, y):
        return bool(np.abs(np.asarray(x) - y).max() <= scale)

    if close(got, want):
        return ""
    hint = _hint(got, episodes, n, gamma, first_visit, close)
    return (f"{name}: expected V = {vector(want)}, got {vector(got)}"
            + (f": {hint}" if hint else ""))  # fmt: skip


def biased_means(f, seed: int = SEED) -> tuple[float, float, float, float]:
    """``(first-visit mean, its standard error, every-visit mean, its SE)`` of
    ``f``'s estimates from :data:`BATCHES` one-episode batches of the chain."""
    rng = np.random.default_rng(seed + 1)
    first, every = [], []
    for b in range(BATCHES):
        k = int(rng.geometric(1 - STAY))  # steps until the end: 1, 2, ...
        episode = [[0, 1.0, 0]] * (k - 1) + [[0, 1.0, 1]]
        for fv, out in ((True, first), (False, every)):
            what = f"one-episode batch {b + 1} ({k} steps): first_visit={fv}"
            out.append(float(np.asarray(f([episode], 2, 1.0, fv, what=what))[0]))
    se = [np.std(x, ddof=1) / np.sqrt(BATCHES) for x in (first, every)]
    return float(np.mean(first)), float(se[0]), float(np.mean(every)), float(se[1])


def _z(mean: float, target: float, se: float) -> float:
    if se > 0:
        return (mean - target) / se
    return 0.0 if mean == target else float(np.copysign(np.inf, mean - target))


def criteria(f: Function) -> Iterator[Outcome]:
    """*first-visit*, *every-visit*, then *unbiased*."""
    rows = cases()
    for first_visit in (True, False):
        failed = [m for m in (_check(f, *row, first_visit) for row in rows) if m]
        notes = tuple(failed[:3]) + ((f"... and {len(failed) - 3} more",)
                                     if len(failed) > 3 else ())  # fmt: skip
        yield Outcome(
            "first-visit" if first_visit else "every-visit",
            not failed,
            f"{len(rows) - len(failed)} of {len(rows)} cases match "
            "rlnotes.learn.batch.sample_means",
            notes,
        )
    V = 1 / (1 - STAY)
    try:
        m1, se1, m2, se2 = biased_means(f)
    except (SubmissionError, BadResult, TypeError, ValueError, IndexError) as err:
        yield Outcome("unbiased", False, f"not measured: {err}")
        return
    z1, z2 = _z(m1, V, se1), _z(m2, (V + 1) / 2, se2)
    yield Outcome(
        "unbiased",
        abs(z1) <= 4 and abs(z2) <= 4,
        f"{BATCHES} one-episode batches of Exercise 5.5's chain (V = {V:g}): "
        f"first-visit mean {m1:.2f} ({z1:+.1f} SE from V), every-visit {m2:.2f} "
        f"({z2:+.1f} SE from (V + 1) / 2 = {(V + 1) / 2:g}); within 4 SE",
    )


CONTRACT = f"""\
the contract (chapter 6, project mc-visits: first-visit and every-visit MC):
  Your file defines mc_values(episodes, n_states, gamma, first_visit) and returns
  V: n_states numbers, V[s] the mean of the returns that follow the first visit
  of s in each episode (first_visit True) or every visit of s (False).
  - episodes: a list of episodes, each a list of steps [s, r, s1]: the state, the
    reward on leaving it, the next state; the last step's s1 is the terminal
    state. States are ints 0..n_states-1. gamma: a float in [0, 1].
  - The return after step t is G_t = r_t + gamma G_(t+1), computed backwards.
  - A state with no return (never visited, or terminal) has value 0.

criteria (the expected answer: rlnotes.learn.batch.sample_means, exact):
  API           mc_values(episodes, n_states, gamma, first_visit) is defined
  first-visit   {len(cases())} hidden cases (S&B Exercise 5.5, random-walk episodes,
                random chains, gamma 0.5 to 1): V within {TOLERANCE:g} * (1 + max |V|)
  every-visit   the same cases with first_visit=False
  unbiased      {BATCHES} one-episode batches of Exercise 5.5's chain, staying with
                probability {STAY:g} (V = {1 / (1 - STAY):g}): the first-visit mean
                within 4 SE of V, the every-visit mean within 4 SE of (V + 1) / 2
  own code      the file does not use rlnotes
  The episodes are the grader's, from a fixed seed: the verdict is not random.
"""

PROJECT = Project(
    name="mc-visits",
    title="chapter 6: first-visit and every-visit MC",
    function="mc_values",
    params=("episodes", "n_states", "gamma", "first_visit"),
    keywords=(),
    criteria=criteria,
    header=(
        f"{len(cases())} hidden cases, each both ways; {BATCHES} batches for the bias",
    ),  # fmt: skip
    contract=CONTRACT,
)
