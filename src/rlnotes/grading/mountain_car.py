"""Chapter 13's graded project: tile-coded semi-gradient SARSA on Mountain Car.

The student writes a class ``TileSarsa(low, high, tiles, tilings, n_actions,
alpha, discount, epsilon, seed=None)`` (S&B section 10.1, the chapter's
:class:`~rlnotes.learn.fa.TileCoder` and :class:`~rlnotes.learn.fa.LinearSarsaAgent`
in one class, written from scratch) with

- ``tiles(s)``: the indices of the active tiles of the state ``s``, one per tiling,
  exactly as the chapter's tile coder numbers them (offsets ``i (1, 3, 5, ...) /
  tilings`` tile widths, clipping to the box);
- ``predict(s)``: an epsilon-greedy action in ``q(s, .)``;
- ``learn(s, a, r, s1, t)``: episodic semi-gradient SARSA, each active weight of
  ``(s, a)`` moving by ``alpha / tilings (target - q(s, a))``, so that ``q(s, a)``
  moves by ``alpha (target - q(s, a))`` (the chapter's ``alpha = 0.5 / 8`` per tile
  is ``alpha = 0.5`` here);
- ``w``: the weights, ``(n_actions, n_features)``, 0 at the start.

Criteria (:func:`criteria`):

- *tiles*: scripted points (inside the box, outside it, at ``low``) on
  :data:`CODERS`; ``tiles(s)`` must equal :class:`~rlnotes.learn.fa.TileCoder`'s.
- *terminal rule*, *SARSA target*, *episodes*, *greedy*: scripted transitions
  (random states and rewards, the submission's own actions); after every
  ``learn`` the grader reads ``w`` and compares it with one step of the rule from
  the ``w`` it read before (:func:`step`), on the submission's own ``tiles(s)``.
  A failure names the step, the expected and the returned ``q(s, a)`` and the
  mistake every wrong step matches (:data:`MISTAKES`).
- *exploring*: in the scripted steps at epsilon 1, of the ``predict`` calls where
  one action has the largest ``q``, at most :data:`MAX_GREEDY` may choose it
  (uniform draws choose it a third of the time; an agent that ignores epsilon,
  always). With ``n >= MIN_EXPLORED`` such calls a uniform agent exceeds the
  bound with probability below 1e-9 (binomial, n = 40: 2e-10).
- *goal*, *steps* (behaviour): :data:`RUNS` agents with 8 tilings of 8 x 8 tiles,
  alpha 0.5, epsilon 0, gamma 1 on gymnasium's ``MountainCar-v0`` (cut at
  :data:`LIMIT` steps), kept in the grader: every run must reach the goal within
  the first :data:`GOAL_BY` episodes, and the mean length of episodes
  :data:`FROM` to :data:`EPISODES` must be at most :data:`STEPS`.
  ``benchmarks/grade_mountain_car.py`` calibrates both.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace

import numpy as np

from ..learn.fa import MOUNTAIN_CAR_HIGH, MOUNTAIN_CAR_LOW, TileCoder
from .functions import BadResult, Outcome, Project, action, outcome, vector
from .sandbox import Limits, SubmissionError

__all__ = [
    "CODERS",
    "CONTRACT",
    "EPISODES",
    "FROM",
    "GOAL_BY",
    "LIMIT",
    "MISTAKES",
    "PROJECT",
    "RULES",
    "RUNS",
    "STEPS",
    "TOLERANCE",
    "CarRuns",
    "behaviour_criteria",
    "criteria",
    "mountain_car",
    "rule_criteria",
    "step",
]

#: w after each scripted step within TOLERANCE * (1 + |w|).
TOLERANCE = 1e-9
#: The tile coders of the rule checks: name -> (low, high, tiles, tilings).
CODERS = {
    "1-d": ((0.0,), (1.0,), 5, 3),
    "2-d": ((-1.0, 0.0), (1.0, 10.0), 4, 4),
    "mountain car": (MOUNTAIN_CAR_LOW, MOUNTAIN_CAR_HIGH, 8, 8),
}
#: Points per coder in the *tiles* check: inside the box, and outside it.
INSIDE, OUTSIDE = 40, 10
#: Actions of the scripted checks.
N_ACTIONS = 3
#: (coder, alpha, discount, epsilon) of each scripted criterion's agents.
TERMINAL = (("2-d", 0.5, 0.9, 1.0), ("1-d", 0.3, 1.0, 1.0))
TARGET = (
    ("2-d", 0.5, 0.9, 1.0),
    ("1-d", 0.4, 0.8, 1.0),
    ("mountain car", 0.5, 1.0, 1.0),
)
EPISODIC = (("2-d", 0.2, 1.0, 1.0), ("1-d", 0.5, 0.5, 1.0))
GREEDY = (("2-d", 0.5, 1.0, 0.0), ("1-d", 0.5, 0.9, 0.0))
#: *exploring*: at epsilon 1, at most MAX_GREEDY of the predicts with one largest
#: q may choose it (uniform: 1/3), over at least MIN_EXPLORED such predicts.
MAX_GREEDY, MIN_EXPLORED = 0.8, 40
#: Steps of a scripted episode without an end; episodes of the other checks.
LONG, SHORT_EPISODES, ONE_STEP_EPISODES = 30, 8, 15
#: The behaviour task: runs, episodes, the time limit of an episode.
RUNS, EPISODES, LIMIT = 4, 10, 1000
#: Every run must reach the goal within the first GOAL_BY episodes.
GOAL_BY = 5
#: The mean length of episodes FROM..EPISODES over the runs: at most STEPS.
FROM, STEPS = 6, 600
#: The behaviour agents: alpha, discount, epsilon.
CAR_ALPHA, CAR_DISCOUNT, CAR_EPSILON = 0.5, 1.0, 0.0
SEED = 13

#: name -> the mistake's message.
MISTAKES = {
    "all features": "it matches a step on every weight of action a: the gradient of "
    "q(s, a) is 1 on the active tiles of s and 0 elsewhere",
    "not divided": "it matches a step of alpha on each active weight, which moves "
    "q(s, a) tilings times too far: divide alpha by the number of tilings",
    "bootstrap terminal": "it matches a bootstrap from q(s1, .) on a terminal step: "
    "after t=True the target is r alone",
    "q-learning": "it matches Q-learning's target r + discount max_b q(s1, b): "
    "SARSA bootstraps from q(s1, a1), a1 the action predict(s1) returned",
    "other action": "it matches a bootstrap from another action than the one "
    "predict(s1) returned: draw A' once, and take it",
    "no discount": "it matches r + q(s1, a1): is discount used?",
}


def coder(name: str) -> TileCoder:
    """The grader's tile coder :data:`CODERS` ``[name]``."""
    low, high, tiles, tilings = CODERS[name]
    return TileCoder(low, high, tiles, tilings)


def _variant(name: str, kind: str) -> TileCoder:
    """A tile coder with a known mistake in its offsets: ``none``, ``uniform``."""
    c = coder(name)
    if kind == "none":
        c.offsets = np.zeros_like(c.offsets)
    else:
        c.offsets = np.repeat(np.arange(c.tilings)[:, None] / c.tilings, c.dims, 1)
    return c


def _points(rng, name: str) -> np.ndarray:
    """Points for the *tiles* check: inside the box (not within 1e-6 tile widths
    of a tile's edge in any tiling), outside it, and ``low``."""
    c = coder(name)
    width = (c.high - c.low) / c.tiles
    inside = []
    while len(inside) < INSIDE:
        x = np.round(rng.uniform(c.low, c.high), 4)
        u = (x - c.low) / width + c.offsets
        if np.abs(u - np.round(u)).min() > 1e-6:
            inside.append(x)
    outside = rng.uniform(c.low - 2 * width, c.high + 2 * width, (OUTSIDE, c.dims))
    for x in outside:
        x[rng.integers(c.dims)] = (
            (c.low - rng.uniform(0.1, 2) * width)[0]
            if rng.random() < 0.5
            else (c.high + rng.uniform(0.1, 2) * width)[0]
        )
    outside = np.round(outside, 4)
    return np.vstack([inside, outside, c.low[None, :]])


def _agent(name, alpha, discount, epsilon, index) -> tuple[tuple, str]:
    low, high, tiles, tilings = CODERS[name]
    args = (list(low), list(high), tiles, tilings, N_ACTIONS, alpha, discount, epsilon)
    what = (
        f"TileSarsa({list(low)}, {list(high)}, {tiles}, {tilings}, {N_ACTIONS}, "
        f"{alpha:g}, {discount:g}, {epsilon:g}, seed={index})"
    )
    return args, what


def _tile_list(value, c: TileCoder, what: str) -> np.ndarray:
    """``value`` as ``tilings`` distinct feature indices, or BadResult."""
    try:
        got = np.asarray(value)
        ok = got.shape == (c.tilings,) and np.all(got == np.round(got))
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise BadResult(f"{what} returned {value!r:.80}, not {c.tilings} ints")
    got = got.astype(np.int64)
    if got.min() < 0 or got.max() >= c.n_features or np.unique(got).size < got.size:
        raise BadResult(
            f"{what} returned {got.tolist()}: expected {c.tilings} different indices "
            f"in 0..{c.n_features - 1}, one per tiling"
        )
    return got


def _check_tiles(objects, name: str, rng, index: int) -> list[str]:
    """Messages of the *tiles* check of one coder (``[]``: it passes)."""
    c = coder(name)
    points = _points(rng, name)
    args, what = _agent(name, 0.5, 1.0, 0.0, index)
    try:
        key = objects.new(*args, seed=index, what=what)
        out = objects.invoke(
            [(key, "tiles", [x]) for x in points], what=f"{what}: tiles"
        )
    except (SubmissionError, BadResult) as err:
        return [str(err)]
    want = c(points)
    variants = {
        "no offsets": _variant(name, "none")(points),
        "uniform offsets": _variant(name, "uniform")(points),
    }
    failed, kinds = [], []
    for i, (x, got) in enumerate(zip(points, out, strict=True)):
        call = f"{what}.tiles({vector(x)})"
        if len(failed) < 3:
            try:
                got = _tile_list(got, c, call)
            except BadResult as err:
                failed.append(str(err))
                kinds.append(None)
                continue
        else:
            got = np.asarray(got)
        if got.shape == want[i].shape and np.array_equal(got, want[i]):
            continue
        kinds.append(
            {k for k, v in variants.items() if np.array_equal(got, v[i])}
            | ({"outside"} if np.any((x < c.low) | (x > c.high)) else set())
        )
        failed.append(
            f"{call}: expected {want[i].tolist()}, got {np.asarray(got).tolist()}"
        )
    if not failed:
        return []
    common = set.intersection(*[k for k in kinds if k is not None] or [set()])
    if "no offsets" in common:
        hint = (
            "every tiling gives the same tile: are the offsets applied? Tiling i "
            "is shifted by i (1, 3, 5, ...) / tilings tile widths"
        )
    elif "uniform offsets" in common:
        hint = (
            "it matches offsets i / tilings in every dimension: the offsets are "
            "asymmetric, i (1, 3, 5, ...) / tilings"
        )
    elif "outside" in common:
        hint = "only points outside the box are wrong: clip them to [low, high]"
    else:
        hint = ""
    bad = len(failed)
    return [f"{failed[0]}" + (f": {hint}" if hint else "")] + (
        [f"{bad - 1} more of {len(points)} points are wrong"] if bad > 1 else []
    )


def step(w, tiles_s, tiles_s1, a, r, t, a1, alpha, discount, mistake=None):
    """``w`` after one semi-gradient SARSA update (a copy).

    ``tiles_s``, ``tiles_s1``: the active tiles of ``s`` and ``s1``; ``a1`` the
    action ``predict(s1)`` returned (``None`` after ``t``). Each active weight of
    ``(s, a)`` moves by ``alpha / tilings (target - q(s, a))``, ``target = r`` if
    ``t`` else ``r + discount q(s1, a1)``. ``mistake``, a key of :data:`MISTAKES`
    (``"bootstrap terminal"`` and ``"other action"`` as ``(name, b)``), gives the
    wrong variant instead.

    >>> w = np.zeros((2, 4))
    >>> step(w, [0, 2], [1, 2], 1, 1.0, True, None, 0.5, 1.0).tolist()
    [[0.0, 0.0, 0.0, 0.0], [0.25, 0.0, 0.25, 0.0]]
    """
    w = np.array(w, dtype=float)
    tiles_s, tiles_s1 = np.asarray(tiles_s), np.asarray(tiles_s1)
    kind, b = mistake if isinstance(mistake, tuple) else (mistake, a1)
    q = w[a, tiles_s].sum()
    q1 = w[:, tiles_s1].sum(axis=1)
    target = float(r)
    if kind == "bootstrap terminal" or not t:
        rate = 1.0 if kind == "no discount" else discount
        target += rate * (q1.max() if kind == "q-learning" else q1[b])
    rate = alpha if kind == "not divided" else alpha / tiles_s.size
    if kind == "all features":
        w[a] += rate * (target - q)
    else:
        w[a, tiles_s] += rate * (target - q)
    return w


def _explanations(w, T, T1, a, r, t, a1, alpha, discount, got) -> set:
    """The mistakes of :data:`MISTAKES` whose :func:`step` gives ``got``."""
    found = set()
    candidates = ["all features", "not divided"]
    if t:
        candidates += [("bootstrap terminal", b) for b in range(N_ACTIONS)]
    else:
        candidates += ["q-learning", "no discount"]
        candidates += [("other action", b) for b in range(N_ACTIONS) if b != a1]
    for m in candidates:
        want = step(w, T, T1, a, r, t, a1, alpha, discount, m)
        if np.allclose(got, want, rtol=TOLERANCE, atol=TOLERANCE):
            found.add(m[0] if isinstance(m, tuple) else m)
    return found


def _plan(rng, c: TileCoder, kind: str):
    """Episodes of ``(r, s1, t)`` and their start states, random in the box."""
    lengths = {
        "long": [LONG],
        "terminal": [1] * ONE_STEP_EPISODES,
        "short": rng.integers(1, 8, size=SHORT_EPISODES).tolist(),
    }[kind]
    plan = []
    for length in lengths:
        states = np.round(rng.uniform(c.low, c.high, (length + 1, c.dims)), 3)
        rewards = np.round(rng.normal(-1.0, 1.0, size=length), 2)
        ends = [kind != "long" and i == length - 1 for i in range(length)]
        plan.append((states[0], [(float(rewards[i]), states[i + 1], ends[i])
                                 for i in range(length)]))  # fmt: skip
    return plan


def _weights(value, c: TileCoder, what: str) -> np.ndarray:
    try:
        w = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise BadResult(f"{what}: w is {value!r:.60}, not numbers") from None
    if w.shape != (N_ACTIONS, c.n_features):
        raise BadResult(
            f"{what}: w has shape {w.shape}, expected ({N_ACTIONS}, {c.n_features}): "
            "one row per action, one column per tile"
        )
    return w


def _not_greedy(w, T, s, a, what) -> str:
    """A message if ``a`` is not an action of the largest ``q(s, .)``."""
    q = w[:, T].sum(axis=1)
    if q[a] >= q.max() - TOLERANCE * (1 + abs(q.max())):
        return ""
    return (
        f"{what}: predict({vector(s, 3)}) returned {a} with q(s, .) = {vector(q)}: "
        "with epsilon 0 it is an action of the largest q"
    )


@dataclass(frozen=True)
class _Found:
    """What one scripted agent showed: update and greedy failures."""

    update: str = ""
    greedy: str = ""
    #: epsilon 1: (predicts of a greedy action, predicts with one largest q)
    explored: tuple[int, int] = (0, 0)


def _argmax(w, T) -> int | None:
    """The one action of the largest ``q(s, .)`` on the tiles ``T``; None: a tie."""
    q = np.sort(w[:, T].sum(axis=1))
    if q[-1] - q[-2] <= TOLERANCE * (1 + abs(q[-1])):
        return None
    return int(w[:, T].sum(axis=1).argmax())


def _check(objects, setting, kind, rng, index) -> _Found:
    name, alpha, discount, epsilon = setting
    c = coder(name)
    args, what = _agent(name, alpha, discount, epsilon, index)
    plan = _plan(rng, c, kind)
    bad, kinds, greedy = [], [], ""
    explored = [0, 0]

    def count(a, *ws):  # epsilon 1: was a the one greedy action of every w?
        best = {_argmax(x, tiles[tuple(s)]) for x in ws}
        if epsilon == 1 and len(best) == 1 and None not in best:
            explored[0] += a in best
            explored[1] += 1

    try:
        key = objects.new(*args, seed=index, what=what)
        w = _weights(objects.invoke([(key, "w", None)], what=f"{what}: w")[0], c, what)
        if np.any(w != 0):
            return _Found(f"{what}: w = {vector(w)} at the start, expected zeros")
        states = [x for s0, episode in plan for x in [s0, *(e[1] for e in episode)]]
        out = objects.invoke([(key, "tiles", [x]) for x in states],
                             what=f"{what}: tiles")  # fmt: skip
        tiles = {
            tuple(x): _tile_list(v, c, f"{what}.tiles({vector(x)})")
            for x, v in zip(states, out, strict=True)
        }
        n = 0
        for e, (s, episode) in enumerate(plan):
            out = objects.invoke([(key, "predict", [s])], what=f"{what}: predict")
            a = action(out[0], N_ACTIONS, what)
            count(a, w)
            if epsilon == 0:
                greedy = greedy or _not_greedy(w, tiles[tuple(s)], s, a, what)
            for r, s1, t in episode:
                calls = [(key, "learn", [s, a, r, s1, t])]
                calls += [] if t else [(key, "predict", [s1])]
                calls += [(key, "w", None)]
                out = objects.invoke(calls, what=f"{what}: learn, predict, w")
                a1 = None if t else action(out[1], N_ACTIONS, what)
                got = _weights(out[-1], c, what)
                n += 1
                T, T1 = tiles[tuple(s)], tiles[tuple(s1)]
                want = step(w, T, T1, a, r, t, a1, alpha, discount)
                if not np.allclose(got, want, rtol=TOLERANCE, atol=TOLERANCE):
                    kinds.append(
                        _explanations(w, T, T1, a, r, t, a1, alpha, discount, got)
                    )
                    q_want, q_got = want[a, T].sum(), got[a, T].sum()
                    moved = np.flatnonzero(
                        ~np.isclose(got, want, rtol=TOLERANCE, atol=TOLERANCE).ravel()
                    ).size
                    then = "" if t else f", predict(s1) returned {a1}"
                    end = " (the last of its episode)" if t else ""
                    if np.isclose(q_got, q_want, rtol=TOLERANCE, atol=TOLERANCE):
                        result = (f"q(s, {a}) = {q_got:.4f} as expected, but {moved} "
                                  "weights are off")  # fmt: skip
                    else:
                        result = f"expected q(s, {a}) = {q_want:.4f}, got {q_got:.4f}"
                    bad.append(
                        f"{what}: episode {e + 1}, step {n}{end}: learn(s="
                        f"{vector(s, 3)}, {a}, {r:g}, s1={vector(s1, 3)}, {t}){then}: "
                        f"{result}"
                    )
                if epsilon == 0 and not t and not greedy:
                    # A' greedy in q(s1, .) before the update or after it: the
                    # target criteria judge which one it bootstraps from
                    T1 = tiles[tuple(s1)]
                    greedy = _not_greedy(w, T1, s1, a1, what) and _not_greedy(
                        got, T1, s1, a1, what
                    )
                before, w = w, got
                if not t:
                    s, a = s1, a1
                    count(a, before, w)  # A' from the w before the update or after
    except (SubmissionError, BadResult) as err:
        return _Found(str(err), greedy)
    if not bad:
        return _Found("", greedy, tuple(explored))
    common = set.intersection(*kinds)
    hint = next((MISTAKES[m] for m in MISTAKES if m in common), "")
    more = f" ({len(bad)} of {n} steps are wrong)" if len(bad) > 1 else ""
    return _Found(
        bad[0] + more + (f": {hint}" if hint else ""), greedy, tuple(explored)
    )


@dataclass(frozen=True)
class CarRuns:
    """What :func:`mountain_car` measured: ``steps[run, episode]`` (0 for the
    episodes not run) and ``goal[run, episode]``, True if it ended at the goal."""

    steps: np.ndarray
    goal: np.ndarray

    @property
    def first_goal(self) -> np.ndarray:
        """The first episode (from 1) that reached the goal, per run; 0 if none."""
        return np.where(self.goal.any(axis=1), self.goal.argmax(axis=1) + 1, 0)

    def mean_steps(self) -> float:
        """The mean length of episodes :data:`FROM` .. :data:`EPISODES`."""
        return float(self.steps[:, FROM - 1 :].mean())


def mountain_car(objects, seed: int = SEED) -> CarRuns:
    """:data:`RUNS` agents on gymnasium's ``MountainCar-v0`` (cut at :data:`LIMIT`
    steps), :data:`EPISODES` episodes each, all stepping at once: one batch per
    step, the runs' ``learn`` and then ``predict``. Run ``i``'s agent has seed
    ``seed * 1000 + i``, and so has its environment's first reset. If after
    :data:`GOAL_BY` episodes a run has never reached the goal, it stops there."""
    import gymnasium as gym

    envs = [gym.make("MountainCar-v0", max_episode_steps=LIMIT) for _ in range(RUNS)]
    seeds = [int(seed * 1000 + i) for i in range(RUNS)]
    low, high = list(MOUNTAIN_CAR_LOW), list(MOUNTAIN_CAR_HIGH)
    keys = [
        objects.new(low, high, 8, 8, 3, CAR_ALPHA, CAR_DISCOUNT, CAR_EPSILON, seed=s,
                    what=f"TileSarsa({low}, {high}, 8, 8, 3, {CAR_ALPHA:g}, "
                    f"{CAR_DISCOUNT:g}, {CAR_EPSILON:g}, seed={s})")
        for s in seeds
    ]  # fmt: skip
    steps = np.zeros((RUNS, EPISODES), dtype=np.int64)
    goal = np.zeros((RUNS, EPISODES), dtype=bool)
    state = [np.asarray(env.reset(seed=s)[0], dtype=float)
             for env, s in zip(envs, seeds, strict=True)]  # fmt: skip
    episode, length = [0] * RUNS, [0] * RUNS
    calls = [(key, "predict", [s]) for key, s in zip(keys, state, strict=True)]
    wanted = {i: i for i in range(RUNS)}  # run -> the call whose action it takes
    stopped = False
    try:
        while wanted and not stopped:
            out = objects.invoke(calls, what="Mountain Car: learn, then predict")
            actions = {i: _car_action(out[j]) for i, j in wanted.items()}
            calls, wanted = [], {}
            for i, a in actions.items():
                obs, r, term, trunc, _ = envs[i].step(a)
                s1 = np.asarray(obs, dtype=float)
                length[i] += 1
                calls.append((keys[i], "learn", [state[i], a, float(r), s1, term]))
                if not term:  # after a time limit too: predict(s1) follows learn
                    calls.append((keys[i], "predict", [s1]))
                state[i] = s1
                if term or trunc:
                    steps[i, episode[i]], goal[i, episode[i]] = length[i], term
                    episode[i] += 1
                    length[i] = 0
                    if episode[i] == GOAL_BY and not goal[i, :GOAL_BY].any():
                        stopped = True
                    if episode[i] == EPISODES:
                        continue
                    state[i] = np.asarray(envs[i].reset()[0], dtype=float)
                    calls.append((keys[i], "predict", [state[i]]))
                wanted[i] = len(calls) - 1
        if calls and not stopped:
            objects.invoke(calls, what="Mountain Car: learn")
    finally:
        for env in envs:
            env.close()
    return CarRuns(steps, goal)


def _car_action(a) -> int:
    if isinstance(a, bool) or a not in (0, 1, 2):
        raise BadResult(f"Mountain Car: predict returned {a!r}, not an action 0, 1, 2")
    return a


def criteria(objects) -> Iterator[Outcome]:
    """:func:`rule_criteria`, then *goal* and *steps* on Mountain Car."""
    yield from rule_criteria(objects)
    yield from behaviour_criteria(objects)


def rule_criteria(objects) -> Iterator[Outcome]:
    """*tiles*, *terminal rule*, *SARSA target*, *episodes* and *greedy*."""
    rng = np.random.default_rng(SEED)
    failed = []
    for index, name in enumerate(CODERS, start=1):
        failed += _check_tiles(objects, name, rng, index)
    yield outcome(
        "tiles",
        failed,
        f"{len(CODERS)} coders, {INSIDE + OUTSIDE + 1} points each (inside the box, "
        "outside it, at low): tiles(s) numbered as the chapter's TileCoder",
    )
    index = len(CODERS)
    explored = [0, 0]
    for name, settings, kind, detail in (
        ("terminal rule", TERMINAL, "terminal",
         f"{ONE_STEP_EPISODES} one-step episodes each: target r"),
        ("SARSA target", TARGET, "long",
         f"one episode of {LONG} steps each: target r + discount q(s1, a1), a1 "
         "the action predict(s1) returned"),
        ("episodes", EPISODIC, "short",
         f"{SHORT_EPISODES} episodes of 1-7 steps each"),
        ("greedy", GREEDY, "short", "epsilon 0: predict(s) is an action of the "
         "largest q(s, .)"),
    ):  # fmt: skip
        if name == "greedy":
            yield _exploring(explored)
        failed = []
        for setting in settings:
            index += 1
            found = _check(objects, setting, kind, rng, index)
            explored = [x + y for x, y in zip(explored, found.explored, strict=True)]
            if name == "greedy":
                failed += [found.greedy] if found.greedy else []
            elif found.update:
                failed.append(found.update)
        settings_text = "; (coder, alpha, discount) " + ", ".join(
            f"({c}, {a:g}, {d:g})" for c, a, d, _ in settings
        )
        if name == "greedy":
            settings_text = ""
        yield outcome(
            name,
            failed,
            f"{len(settings) - len(failed)} of {len(settings)} agents "
            + ("chose greedy actions" if name == "greedy" else "match after every step")
            + f"; {detail}{settings_text}",
        )


def _exploring(explored) -> Outcome:
    """*exploring*: at epsilon 1 the pooled share of greedy predicts, ~1/3."""
    greedy, counted = explored
    if counted < MIN_EXPLORED:
        return Outcome(
            "exploring",
            False,
            f"not measured: only {counted} predicts at epsilon 1 had one largest q "
            "(see the criteria above)",
        )
    share = greedy / counted
    ok = share <= MAX_GREEDY
    return Outcome(
        "exploring",
        ok,
        f"epsilon 1: {greedy} of {counted} predicts with one largest q(s, .) chose "
        f"it ({share:.0%}; uniform: 1/{N_ACTIONS}, at most {MAX_GREEDY:.0%})"
        + (
            ""
            if ok
            else ": is epsilon used? with probability epsilon predict draws "
            "an action uniformly"
        ),
    )


def behaviour_criteria(objects) -> Iterator[Outcome]:
    """*goal* and *steps*: :func:`mountain_car`."""
    try:
        runs = mountain_car(objects)
    except (SubmissionError, BadResult) as err:
        yield Outcome("goal", False, f"not measured: {err}")
        yield Outcome("steps", False, "not measured: the runs stopped")
        return
    first = runs.first_goal
    reached = (first > 0) & (first <= GOAL_BY)
    yield Outcome(
        "goal",
        bool(reached.all()),
        f"{RUNS} runs on MountainCar-v0 (at most {LIMIT} steps an episode): the "
        f"first episode at the goal was {', '.join(map(str, first))} (at most "
        f"{GOAL_BY} each; 0: not reached)",
    )
    if not reached.all():
        yield Outcome("steps", False, f"not measured: a run did not reach the goal in "
                      f"{GOAL_BY} episodes, so the runs stopped")  # fmt: skip
        return
    mean = runs.mean_steps()
    yield Outcome(
        "steps",
        mean <= STEPS,
        f"episodes {FROM}-{EPISODES} took {mean:.0f} steps on average over the "
        f"{RUNS} runs (at most {STEPS})",
    )


_C = "\n".join(
    f"    {name:13s} low {list(low)}, high {list(high)}, {tiles} tiles, {tilings} "
    "tilings"
    for name, (low, high, tiles, tilings) in CODERS.items()
)

_LOW, _HIGH = list(MOUNTAIN_CAR_LOW), list(MOUNTAIN_CAR_HIGH)
_A, _D, _E = (f"{x:g}" for x in (CAR_ALPHA, CAR_DISCOUNT, CAR_EPSILON))

CONTRACT = f"""\
the contract (chapter 13, project mountain-car: Sutton & Barto section 10.1):
  Your file defines a class
  TileSarsa(low, high, tiles, tilings, n_actions, alpha, discount, epsilon,
            seed=None):
  - low, high: lists of d numbers, the box of the states; a state s is a numpy
    array of d floats (Mountain Car: position, velocity).
  - tiles(s) returns the indices of the active tiles of s, one per tiling (a
    list or array of `tilings` ints), as the chapter's rl.fa.TileCoder numbers
    them: u_k = (s_k - low_k) / width_k, width_k = (high_k - low_k) / tiles,
    clipped to [0, tiles]; tiling i is shifted by o_ik = (i (2k + 1) mod
    tilings) / tilings tile widths (k = 0 .. d-1), so its tile is
    c_k = floor(u_k + o_ik) in 0..tiles; the index is
    i (tiles + 1)^d + sum_k c_k (tiles + 1)^(d - 1 - k). There are
    n_features = tilings (tiles + 1)^d features.
  - w: an attribute, the weights, n_actions rows of n_features (a list of lists
    or a numpy array), all 0 at the start; q(s, a) = sum of w[a][i] over the
    active tiles i of s.
  - predict(s) returns an action 0..n_actions-1: with probability epsilon one
    drawn uniformly, else one with the largest q(s, .) (ties: any). Draw from your
    own generator, seeded with seed.
  - learn(s, a, r, s1, t) is semi-gradient SARSA: before a non-terminal step is
    finished the grader calls predict(s1), whose action is A' (draw it once, in
    learn or in predict, and take it). Each active weight of (s, a) moves by
    alpha / tilings (target - q(s, a)), so q(s, a) moves by alpha (target -
    q(s, a)); target = r if t is True, else r + discount q(s1, A'). No other
    weight moves. (The chapter's lr = 0.5 / 8 per tile is alpha = 0.5 here.)
  - The grader reads w after every scripted step; the environment stays with it.

criteria (a FAIL names the step, the expected and the returned q(s, a), and the
mistake it matches):
  API            the class, its constructor, tiles(s), predict(s) and
                 learn(s, a, r, s1, t)
  tiles          {INSIDE} points inside the box, {OUTSIDE} outside it and low, on
{_C}
  terminal rule  {len(TERMINAL)} agents, {ONE_STEP_EPISODES} episodes of one step each
  SARSA target   {len(TARGET)} agents, one episode of {LONG} steps each, no end
  episodes       {len(EPISODIC)} agents, {SHORT_EPISODES} episodes of 1-7 steps each
                 (scripted: {N_ACTIONS} actions, epsilon 1, random states and rewards;
                 after every learn w within {TOLERANCE:g} of one step of the rule
                 from the w read before, on the active tiles your tiles(s) returns)
  exploring      in those scripted steps (epsilon 1), of the predicts where one
                 action has the largest q(s, .), at most {MAX_GREEDY:.0%} choose it
                 (uniform: 1/{N_ACTIONS})
  greedy         {len(GREEDY)} agents, epsilon 0: every predict(s) is an action of the
                 largest q(s, .)
  goal           {RUNS} runs on gymnasium's MountainCar-v0, at most {LIMIT} steps
                 an episode, 8 tilings of 8 x 8 tiles over low {_LOW},
                 high {_HIGH}, alpha {_A}, discount {_D}, epsilon {_E}
                 (w = 0 is optimistic), {EPISODES} episodes: every run reaches
                 the goal within its first {GOAL_BY} episodes (else the runs stop)
  steps          episodes {FROM}-{EPISODES} take at most {STEPS} steps on average over
                 the runs
                 (after a time limit learn gets t=False, then predict(s1) as
                 always, then the next episode starts with predict(s0))
  own code       the file does not use rlnotes
  Chosen so that a correct agent fails goal or steps with probability at most
  0.1 % (a 95 % bound: no correct run of the calibration missed the goal) and
  the agents that do not learn (alpha not divided by the tilings, the step on
  all features) pass with < 0.1 % (benchmarks/grade_mountain_car.md).
"""

PROJECT = Project(
    name="mountain-car",
    title="chapter 13: tile-coded SARSA on Mountain Car",
    function="TileSarsa",
    params=("low", "high", "tiles", "tilings", "n_actions", "alpha", "discount",
            "epsilon"),
    keywords=("seed",),
    methods={"tiles": ("s",), "predict": ("s",), "learn": ("s", "a", "r", "s1", "t")},
    criteria=criteria,
    header=(
        f"rule checks: {len(CODERS)} tile coders, "
        f"{len(TERMINAL) + len(TARGET) + len(EPISODIC) + len(GREEDY)} scripted "
        f"agents; behaviour: {RUNS} runs of {EPISODES} episodes on MountainCar-v0",
    ),
    contract=CONTRACT,
    #: the behaviour task takes about 20 s (benchmarks/grade_mountain_car.md)
    limits=Limits(total=120.0, call=20.0),
)  # fmt: skip

#: The rule checks alone (about a second): the chapter grades its reference
#: solution live with it; the command line runs :data:`PROJECT`.
RULES = replace(
    PROJECT,
    criteria=rule_criteria,
    header=(PROJECT.header[0].split(";")[0] + "; behaviour: not run (RULES only)",),
)
