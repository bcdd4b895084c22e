"""Chapter 4's graded project: the 4x3 world as a gymnasium environment.

The student writes a class ``GridWorld4x3(slip=0.2, max_steps=100)``, a
gymnasium environment of chapter 4's grid (Russell & Norvig's 4x3 world): 3 rows
and 4 columns, a wall at ``(1, 1)``, exits ``+1`` at ``(0, 3)`` and ``-1`` at
``(1, 3)``, start ``(2, 0)``; actions 0 up, 1 down, 2 right, 3 left; a move goes
as intended with probability ``1 - slip`` and at right angles with ``slip / 2``
each, a move into the wall or the edge stays; every move pays -0.04 and a move
into an exit adds the exit's +1 or -1 and terminates the episode; an episode is
truncated after ``max_steps`` steps. The instances live in the sandbox; the
grader drives them through ``reset`` and ``step`` and compares what they return
with the package's model of the same grid, :func:`model` (an
:class:`rlnotes.envs.grid.GridMDP`, the model of ``rlnotes/GridWorld4x3-v0``).

Criteria (:func:`criteria`):

- *spaces* and *returns*: ``action_space`` is ``Discrete(4)``,
  ``observation_space`` ``Tuple(Discrete(3), Discrete(4))``; ``reset`` returns
  a tuple ``(obs, info)`` and ``step`` a 5-tuple ``(obs, reward, terminated,
  truncated, info)``, with ``obs`` a tuple of two ints in the grid, the reward a
  number, the flags bools, ``info`` a dict (gymnasium's env checker, asked
  through the sandbox);
- *dynamics*: with ``slip=0`` every ``(cell, action)``, started there with
  ``reset(options={"start": cell})``, gives the model's next cell, reward and
  ``terminated`` exactly;
- *slip*: with ``slip=0.2``, :data:`SAMPLES` steps from each of two cells
  (:data:`SLIP_PAIRS`); every sampled step must be one the model allows, with
  its reward and flag, and the share of each outcome must lie within
  :func:`slip_bounds` of its probability (4.5 standard deviations: a correct
  environment fails with probability below 1e-4,
  ``benchmarks/grade_gridworld_env.py``);
- *time limit*: ``truncated`` (and not ``terminated``) exactly at step
  ``max_steps``; an exit entered earlier is ``terminated``, not ``truncated``;
  the same in a second episode of the instance (``reset`` restarts the count);
- *after the end*: ``step`` after ``terminated`` or ``truncated`` raises
  ``RuntimeError`` until the next ``reset``;
- *seeding*: ``reset(seed=k)`` makes the episode reproducible, in the same
  instance and in another one; another seed gives another episode.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from math import sqrt

import numpy as np

from ..envs import examples, grid
from .functions import BadResult, Outcome, Project, outcome
from .sandbox import SubmissionError

__all__ = [
    "CONTRACT",
    "MAX_STEPS",
    "PROJECT",
    "SAMPLES",
    "SLIP",
    "SLIP_PAIRS",
    "criteria",
    "model",
    "slip_bounds",
    "slip_check",
    "slip_sample",
]

#: The default slip probability and step limit of the contract.
SLIP, MAX_STEPS = 0.2, 100
ACTIONS = ("up", "down", "right", "left")
#: (cell, action) pairs of the slip check: three different outcomes each.
SLIP_PAIRS = (((2, 2), 0), ((0, 2), 2))
#: Steps sampled from each pair of SLIP_PAIRS.
SAMPLES = 2000
#: Width of the slip check's bounds, in standard deviations.
WIDTH = 4.5
#: A step's reward within this of the model's.
TOLERANCE = 1e-9
SEED = 4


def model(slip: float = SLIP) -> grid.GridMDP:
    """The package's model of the grid with slip probability ``slip``.

    Examples
    --------
    >>> m = model()
    >>> s, a = m.index((0, 2)), 2  # right, next to the +1 exit
    >>> [(m.states[t], float(m.P[s, a, t]), round(float(m.reward[s, a, t]), 2))
    ...  for t in np.flatnonzero(m.P[s, a])]
    [((0, 2), 0.1, -0.04), ((0, 3), 0.8, 0.96), ((1, 2), 0.1, -0.04)]
    """
    return grid.build(
        examples.RUSSELL_NORVIG_4X3_MAP,
        step_reward=-0.04,
        terminals={"+": 0.96, "-": -1.04},
        slip=slip,
    )


def slip_bounds(p: float, n: int = SAMPLES) -> tuple[float, float]:
    """The allowed share of an outcome of probability ``p`` in ``n`` samples:
    ``p`` plus or minus :data:`WIDTH` standard deviations.

    Examples
    --------
    >>> [f"{x:.3f}" for x in slip_bounds(0.8)]
    ['0.760', '0.840']
    """
    sd = sqrt(p * (1 - p) / n)
    return p - WIDTH * sd, p + WIDTH * sd


def _values(objects, calls, *, what: str) -> list:
    """The results of ``calls`` as plain data, what is not (strings in ``info``)
    as None: the environment's ``info`` may hold anything."""
    return [value for _, value in objects.typed(calls, what=what)]


def _cell(obs, what: str) -> tuple[int, int]:
    if (
        not isinstance(obs, list)
        or len(obs) != 2
        or not all(isinstance(x, int) and not isinstance(x, bool) for x in obs)
    ):
        raise BadResult(f"{what}: the observation {obs!r:.60} is not a pair (row, col)")
    return int(obs[0]), int(obs[1])


def _step(out, what: str):
    """``(cell, reward, terminated, truncated)`` of a step's plain result."""
    if not isinstance(out, list) or len(out) != 5:
        raise BadResult(f"{what}: step returned {out!r:.80}, not 5 values")
    obs, r, terminated, truncated, _ = out
    if isinstance(r, bool) or not isinstance(r, int | float):
        raise BadResult(f"{what}: the reward {r!r:.40} is not a number")
    return _cell(obs, what), float(r), bool(terminated), bool(truncated)


def _reset(out, what: str) -> tuple[int, int]:
    if not isinstance(out, list) or len(out) != 2:
        raise BadResult(f"{what}: reset returned {out!r:.80}, not (obs, info)")
    return _cell(out[0], what)


def _name(cell, a) -> str:
    return f"{cell}, {ACTIONS[a]}"


def _expected(m: grid.GridMDP, cell, a, got) -> str:
    """``""`` if the step ``got`` = (cell', r, terminated, _) from ``(cell, a)``
    is one the model ``m`` allows, else what is wrong with it."""
    s = m.index(cell)
    cell1, r, terminated, _ = got
    support = [m.states[t] for t in np.flatnonzero(m.P[s, a])]
    if cell1 not in support:
        where = "outside the grid" if not (0 <= cell1[0] < 3 and 0 <= cell1[1] < 4) \
            else "into the wall" if cell1 == (1, 1) else "not a neighbour"  # fmt: skip
        return (f"step from {_name(cell, a)} went to {cell1} ({where}); the model "
                f"allows {', '.join(map(str, support))}")  # fmt: skip
    t = m.index(cell1)
    want = float(m.reward[s, a, t])
    if abs(r - want) > TOLERANCE:
        return (f"step from {_name(cell, a)} to {cell1} paid {r:g}, expected "
                f"{want:g}")  # fmt: skip
    if terminated != bool(m.terminal[t]):
        return (f"step from {_name(cell, a)} to {cell1}: terminated={terminated}, "
                f"expected {bool(m.terminal[t])}")  # fmt: skip
    return ""


def _spaces_and_returns(objects) -> tuple[list[str], list[str]]:
    """Messages of the *spaces* and the *returns* criteria."""
    what = f"GridWorld4x3(slip={SLIP:g}, max_steps={MAX_STEPS})"
    spaces, returns = [], []
    try:
        key = objects.new(slip=SLIP, max_steps=MAX_STEPS, what=what)
        out = objects.typed(
            [(key, "action_space", None), (key, "observation_space", None),
             (key, "reset", [], {"seed": 0}), (key, "step", [0])],
            what=f"{what}: spaces, reset(seed=0), step(0)",
        )  # fmt: skip
    except (SubmissionError, BadResult) as err:
        return [str(err)], [str(err)]
    for (kind, _), name, want in zip(
        out[:2], ("action_space", "observation_space"),
        ("Discrete(4)", "Tuple(Discrete(3), Discrete(4))"), strict=True,
    ):  # fmt: skip
        if kind != want:
            spaces.append(f"{name} is {kind}, expected {want}")
    cell = r"(int|numpy\.int\d+)"
    obs = rf"tuple\[{cell}, {cell}\]"
    flag = r"(bool|numpy\.bool_?)"
    number = r"(float|int|numpy\.float\d+|numpy\.int\d+)"
    (reset_kind, reset_value), (step_kind, step_value) = out[2:]
    if not re.fullmatch(rf"tuple\[{obs}, dict\]", reset_kind):
        returns.append(
            f"reset(seed=0) returned {reset_kind}, expected a tuple (obs, info): obs "
            "a tuple (row, col) of ints, info a dict"
        )
    elif tuple(reset_value[0]) != (2, 0):
        returns.append(f"reset(seed=0) started in {tuple(reset_value[0])}, expected "
                       "the start cell (2, 0)")  # fmt: skip
    if not re.fullmatch(rf"tuple\[{obs}, {number}, {flag}, {flag}, dict\]", step_kind):
        returns.append(f"step(0) returned {step_kind}, expected a tuple (obs, reward, "
                       "terminated, truncated, info): a tuple of ints, a number, two "
                       "bools, a dict")  # fmt: skip
    elif not (0 <= step_value[0][0] < 3 and 0 <= step_value[0][1] < 4):
        returns.append(f"step(0) returned the observation {step_value[0]}: not in "
                       "the observation space")  # fmt: skip
    return spaces, returns


def _dynamics(objects) -> list[str]:
    """The *dynamics* criterion: slip 0, every (cell, action) exactly."""
    m = model(0.0)
    what = f"GridWorld4x3(slip=0, max_steps={MAX_STEPS})"
    pairs = [(c, a) for s, c in enumerate(m.states) if not m.terminal[s]
             for a in range(4)]  # fmt: skip
    try:
        key = objects.new(slip=0.0, max_steps=MAX_STEPS, what=what)
        calls = []
        for cell, a in pairs:
            calls += [(key, "reset", [], {"seed": 0, "options": {"start": cell}}),
                      (key, "step", [a])]  # fmt: skip
        out = _values(objects, calls, what=f"{what}: reset(options=...), step")
        failed = []
        for i, (cell, a) in enumerate(pairs):
            where = f"{what}, reset(options={{'start': {cell}}})"
            start = _reset(out[2 * i], where)
            if start != cell:
                failed.append(f"{where} started in {start}")
                continue
            message = _expected(m, cell, a, _step(out[2 * i + 1], where))
            if message:
                failed.append(f"slip 0: {message}")
    except (SubmissionError, BadResult) as err:
        return [str(err)]
    return failed


def slip_sample(objects, seed: int = SEED) -> dict:
    """Steps from each cell and action of :data:`SLIP_PAIRS`, with ``slip``
    0.2, :data:`SAMPLES` each: ``{(cell, a): [(cell', r, terminated, trunc)]}``.

    One instance, seeded by its first ``reset(seed=seed)``; every later reset
    continues its generator.
    """
    what = f"GridWorld4x3(slip={SLIP:g}, max_steps={MAX_STEPS})"
    key = objects.new(slip=SLIP, max_steps=MAX_STEPS, what=what)
    found = {}
    for i, (cell, a) in enumerate(SLIP_PAIRS):
        calls = []
        for k in range(SAMPLES):
            first = {"seed": seed} if i == k == 0 else {}
            calls += [(key, "reset", [], {**first, "options": {"start": cell}}),
                      (key, "step", [a])]  # fmt: skip
        out = _values(objects, calls, what=f"{what}: reset and step from {cell}")
        found[cell, a] = [_step(x, f"{what}, from {cell}") for x in out[1::2]]
    return found


def slip_check(objects, seed: int = SEED) -> tuple[list[str], str]:
    """Messages of the *slip* criterion (``[]``: it passes), and the shares it
    measured on :func:`slip_sample`."""
    m = model(SLIP)
    try:
        found = slip_sample(objects, seed)
    except (SubmissionError, BadResult) as err:
        return [str(err)], "not measured"
    failed, shares = [], []
    for (cell, a), steps in found.items():
        bad = [msg for msg in (_expected(m, cell, a, got) for got in steps) if msg]
        if bad:
            failed.append(f"slip {SLIP:g}: {bad[0]} ({len(bad)} of {len(steps)} "
                          "steps)")  # fmt: skip
            continue
        s = m.index(cell)
        for t in np.flatnonzero(m.P[s, a]):
            p = float(m.P[s, a, t])
            share = sum(got[0] == m.states[t] for got in steps) / len(steps)
            low, high = slip_bounds(p, len(steps))
            shares.append(f"{share:.3f}")
            if not low <= share <= high:
                failed.append(
                    f"from {_name(cell, a)}: {share:.1%} of {len(steps)} steps went to "
                    f"{m.states[t]}, expected {p:.0%} ({low:.1%} to {high:.1%})"
                )
    return failed, ", ".join(shares)


def _episode(objects, key, actions, what):
    """reset(), then ``actions``: the plain results of the steps."""
    calls = [(key, "reset", [], {"seed": 0})] + [(key, "step", [a]) for a in actions]
    out = _values(objects, calls, what=what)
    _reset(out[0], what)
    return [_step(x, what) for x in out[1:]]


def _time_limit_and_end(objects) -> tuple[list[str], list[str]]:
    """Messages of the *time limit* and the *after the end* criteria."""
    limit, end = [], []
    scripts = [
        # left from the start bumps the edge: truncated at step 5, nothing else
        ("5 x left", [3] * 5, 5, [(False, False)] * 4 + [(False, True)]),
        # up, up, right, right, right enters the +1 exit at step 5
        ("to the exit", [0, 0, 2, 2, 2], MAX_STEPS, [(False, False)] * 4
         + [(True, False)]),
        ("to the exit at the limit", [0, 0, 2, 2, 2], 5, [(False, False)] * 4
         + [(True, None)]),
    ]  # fmt: skip
    for name, actions, max_steps, flags in scripts:
        what = f"GridWorld4x3(slip=0, max_steps={max_steps}), {name}"
        try:
            key = objects.new(slip=0.0, max_steps=max_steps, what=what)
            steps = _episode(objects, key, actions, what)
        except (SubmissionError, BadResult) as err:
            limit.append(str(err))
            end.append(f"{what}: not checked, the episode did not run")
            continue
        limit += _flags(steps, flags, what)
        try:
            _values(objects, [(key, "step", [0])], what=f"{what}: one more step")
            end.append(f"{what}: step after the episode ended returned, expected a "
                       "RuntimeError (call reset first)")  # fmt: skip
        except SubmissionError as err:
            if "RuntimeError" not in str(err):
                end.append(f"{what}: step after the end raised {err}, expected a "
                           "RuntimeError")  # fmt: skip
        except BadResult as err:
            end.append(f"{what}: step after the end: {err}")
        # the same instance again: reset must restart the step count
        again = f"{what}, a second episode after reset"
        try:
            limit += _flags(_episode(objects, key, actions, again), flags, again)
        except (SubmissionError, BadResult) as err:
            limit.append(f"{err}: is the step count reset?")
    return limit, end


def _flags(steps, flags, what) -> list[str]:
    """The message if the steps' (terminated, truncated) differ from ``flags``."""
    for k, ((_, _, term, trunc), (want_term, want_trunc)) in enumerate(
        zip(steps, flags, strict=True)
    ):
        if term != want_term or want_trunc is not None and trunc != want_trunc:
            return [
                f"{what}: step {k + 1} returned terminated={term}, "
                f"truncated={trunc}, expected terminated={want_term}"
                + ("" if want_trunc is None else f", truncated={want_trunc}")
                + (" (a time limit is no terminal state)" if want_trunc else "")
                + (": is the step count reset?" if "second" in what else "")
            ]
    return []


def _seeding(objects) -> list[str]:
    """The *seeding* criterion."""
    actions = np.random.default_rng(SEED).integers(4, size=30).tolist()
    what = f"GridWorld4x3(slip={SLIP:g}, max_steps={MAX_STEPS})"

    def episode(key, seed):
        """reset(seed=seed), then the actions until the episode ends."""
        call = f"{what}: reset(seed={seed})"
        reset = [(key, "reset", [], {"seed": seed})]
        _reset(_values(objects, reset, what=call)[0], call)
        steps = []
        for a in actions:
            out = _values(objects, [(key, "step", [a])], what=f"{call}, step({a})")[0]
            steps.append(_step(out, f"{call}, step({a})"))
            if steps[-1][2] or steps[-1][3]:
                break
        return steps

    try:
        a = objects.new(slip=SLIP, max_steps=MAX_STEPS, what=what)
        b = objects.new(slip=SLIP, max_steps=MAX_STEPS, what=what)
        first, again = episode(a, 11), episode(a, 11)
        other_instance, other_seed = episode(b, 11), episode(b, 12)
    except (SubmissionError, BadResult) as err:
        return [str(err)]
    failed = []
    if first != again:
        failed.append("reset(seed=11) twice on one instance: different episodes")
    if first != other_instance:
        failed.append(
            "reset(seed=11) on two instances: different episodes (does reset seed "
            "the generator, super().reset(seed=seed)?)"
        )
    if first == other_seed:
        failed.append("reset(seed=11) and reset(seed=12) give the same episode: is "
                      "the seed used?")  # fmt: skip
    return failed


def criteria(objects) -> Iterator[Outcome]:
    """*spaces*, *returns*, *dynamics*, *slip*, *time limit*, *after the end*,
    *seeding*."""
    spaces, returns = _spaces_and_returns(objects)
    yield outcome("spaces", spaces, "action_space Discrete(4), observation_space "
                  "Tuple(Discrete(3), Discrete(4))")  # fmt: skip
    yield outcome("returns", returns, "reset() -> (obs, info), step(a) -> (obs, "
                  "reward, terminated, truncated, info)")  # fmt: skip
    yield outcome("dynamics", _dynamics(objects), "slip 0: every cell and action "
                  "gives the model's next cell, reward and terminated")  # fmt: skip
    failed, shares = slip_check(objects)
    yield outcome("slip", failed, f"slip {SLIP:g}: {SAMPLES} steps from each of "
                  f"{', '.join(_name(c, a) for c, a in SLIP_PAIRS)}: allowed, and "
                  f"each outcome's share within {WIDTH:g} sd ({shares})")  # fmt: skip
    limit, end = _time_limit_and_end(objects)
    yield outcome("time limit", limit, "truncated at step max_steps, terminated "
                  "on entering an exit")  # fmt: skip
    yield outcome("after the end", end, "step after the end raises RuntimeError")
    seeding = "reset(seed=k) reproduces an episode, in one instance and in two"
    yield outcome("seeding", _seeding(objects), f"{seeding}; another seed differs")


_LOW, _HIGH = slip_bounds(1 - SLIP)
_SIDE = slip_bounds(SLIP / 2)

CONTRACT = f"""\
the contract (chapter 4, project gridworld-env: the 4x3 world as an environment):
  Your file defines a class GridWorld4x3(slip={SLIP:g}, max_steps={MAX_STEPS}), a
  gymnasium environment (subclass gymnasium.Env) of chapter 4's grid:
  - 3 rows x 4 columns, cells (row, col), row 0 at the top; a wall at (1, 1);
    exits +1 at (0, 3) and -1 at (1, 3); start (2, 0).
  - action_space = Discrete(4): 0 up, 1 down, 2 right, 3 left;
    observation_space = Tuple((Discrete(3), Discrete(4))); an observation is
    a tuple (row, col) of ints.
  - reset(seed=None, options=None) returns (obs, info), info a dict: the start
    (2, 0), or options["start"], a tuple (row, col) of a cell that is not an
    exit or the wall. reset(seed=k) seeds your generator
    (super().reset(seed=seed), then self.np_random); seed None continues it.
  - step(action) returns (obs, reward, terminated, truncated, info): the move
    goes as intended with probability 1 - slip and at right angles with slip / 2
    each way; into the wall or the edge, the agent stays. Every move pays -0.04;
    a move into an exit adds its +1 or -1 and sets terminated. truncated is set
    when the episode reaches max_steps steps without an exit (an exit entered at
    that step: terminated, truncated either). After terminated or truncated,
    step raises RuntimeError until reset.

criteria (the expected dynamics: rlnotes.envs.grid.build of chapter 4's map,
the model of rlnotes/GridWorld4x3-v0; a FAIL names the call, the expected and
what it got):
  API           the class, its constructor, reset() and step(action)
  spaces        action_space and observation_space as above
  returns       reset(seed=0) and step(0): the types above, in the grid
  dynamics      slip=0: every cell and action, started there with
                reset(options={{"start": cell}}): next cell, reward, terminated
  slip          slip={SLIP:g}: {SAMPLES} steps from each of (2, 2) up and (0, 2) right:
                every step one the model allows, with its reward; the share of
                the intended move within {_LOW:.1%} to {_HIGH:.1%}, of each side
                within {_SIDE[0]:.1%} to {_SIDE[1]:.1%} ({WIDTH:g} sd)
  time limit    max_steps=5: truncated, not terminated, at step 5; an exit
                reached at step 5 of 100: terminated, not truncated; the
                same again in a second episode of the instance, after reset
  after the end step after terminated or truncated raises RuntimeError
  seeding       reset(seed=11) gives the same episode twice and in a second
                instance; reset(seed=12) another
  own code      the file does not use rlnotes
  Chosen so that a correct environment fails slip with probability < 1e-4
  (benchmarks/grade_gridworld_env.md).
"""

PROJECT = Project(
    name="gridworld-env",
    title="chapter 4: the 4x3 world as an environment",
    function="GridWorld4x3",
    params=(),
    keywords=("slip", "max_steps"),
    methods={"reset": (), "step": ("action",)},
    criteria=criteria,
    header=(
        f"dynamics: 36 pairs at slip 0; slip: {SAMPLES} steps from each of "
        f"{len(SLIP_PAIRS)} pairs",
    ),
    contract=CONTRACT,
)
