"""Chapter 9's graded project: n-step SARSA (S&B section 7.2).

The student writes a class ``NStepSarsa(n, n_states, n_actions, lr, discount,
epsilon, seed=None)`` with ``predict(s)`` (an epsilon-greedy action, ties broken
at random), ``learn(s, a, r, s1, t)`` and an attribute ``Q`` (``Q[s][a]``, all 0
at the start). States are ints ``0 .. n_states - 1``. After ``learn`` of the step
``t`` (``S_t, A_t, R_{t+1}, S_{t+1}``) and the next ``predict(S_{t+1})``, which
returns ``A_{t+1}``, the pair ``n - 1`` steps back, ``tau = t - n + 1``, has moved
towards ``G_{tau:tau+n}``: ``n`` discounted rewards and ``gamma^n Q(S_{t+1},
A_{t+1})``; ``learn(..., t=True)`` moves every pair left, with no bootstrap. The
instances live in the sandbox; the environments stay in the grader.

Criteria (:func:`criteria`):

- *one-step*, *n-step return*, *flush*: scripted transitions (random states and
  rewards, the submission's own actions at epsilon 1); after every step ``Q``
  must equal the grader's replay (:func:`replay`) within :data:`TOLERANCE`. A
  failure names the step, the expected and the returned ``Q`` and the mistake it
  matches (:data:`MISTAKES`: n off by one, n ignored, no flush, bootstrap past
  the terminal, gamma applied once, rewards undiscounted).
- *speed* (behaviour): :data:`RUNS` agents with ``n = 8`` on a corridor of
  :data:`LENGTH` cells (goal at the right end, +1); the mean episode length of
  episodes 2 to :data:`EPISODES` must be at most :data:`SPEED`. One-step SARSA
  in its place needs about three times as long; ``benchmarks/grade_nstep.py``
  calibrates both over grader seeds.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from .functions import BadResult, Outcome, Project, action, outcome, q_table, vector
from .sandbox import SubmissionError

__all__ = [
    "CONTRACT",
    "EPISODES",
    "LENGTH",
    "MISTAKES",
    "PROJECT",
    "RUNS",
    "SPEED",
    "TOLERANCE",
    "corridor_speed",
    "criteria",
    "replay",
]

#: Q after each scripted step within TOLERANCE * (1 + |Q|).
TOLERANCE = 1e-9
#: States and actions of the scripted checks.
N_STATES, N_ACTIONS = 4, 3
#: (n, lr, discount) of each scripted criterion.
ONE_STEP = ((1, 0.5, 0.9), (1, 0.3, 0.5))
N_STEP = ((2, 0.5, 0.9), (3, 0.3, 0.8), (5, 0.5, 0.5), (4, 1.0, 1.0))
FLUSH = ((2, 0.5, 0.9), (4, 0.4, 0.8), (3, 1.0, 0.5))
#: Steps of the one long episode of an n-step check; episodes of a flush check.
LONG, SHORT_EPISODES = 30, 8
#: The behaviour task: a corridor, runs, episodes, n, lr, discount, epsilon.
LENGTH, RUNS, EPISODES = 12, 20, 6
SPEED_N, SPEED_LR, SPEED_DISCOUNT, SPEED_EPSILON = 8, 0.5, 0.9, 0.1
#: An episode is cut off after this many steps (and counts them).
MAX_STEPS = 1000
#: The largest allowed mean length of episodes 2..EPISODES (calibrated).
SPEED = 45.0
SEED = 9

#: name -> the mistake's message.
MISTAKES = {
    "one-step": "it matches one-step SARSA: is n used?",
    "n + 1": "it matches n + 1 rewards before the bootstrap: off by one in n?",
    "n - 1": "it matches n - 1 rewards before the bootstrap: off by one in n?",
    "no flush": "it matches no flush at the end: the last pairs of an episode "
    "must move towards their returns when t is True",
    "bootstrap terminal": "it matches a bootstrap from Q(S_T, .) at the end: "
    "after t=True nothing follows",
    "gamma once": "it matches gamma (not gamma^n) on the bootstrap",
    "undiscounted": "it matches rewards summed without discount",
}


def replay(steps, n, lr, discount, mistake=None, shape=(N_STATES, N_ACTIONS)):
    """``Q`` after each of ``steps``, n-step SARSA from ``Q = 0``.

    ``steps`` are ``(s, a, r, s1, t, a1)``: ``a1`` the next action, ``None``
    after ``t``. ``mistake`` (a key of :data:`MISTAKES`, or an int ``b``: a
    bootstrap past the terminal from ``Q(S_T, b)``) replays a wrong variant.

    Examples
    --------
    >>> steps = [(0, 0, 1.0, 1, False, 1), (1, 1, 2.0, 0, True, None)]
    >>> [q[:2].tolist() for q in replay(steps, 2, 0.5, 0.9, shape=(2, 2))]
    [[[0.0, 0.0], [0.0, 0.0]], [[1.4, 0.0], [0.0, 1.0]]]
    """
    k = {"n + 1": n + 1, "n - 1": max(n - 1, 1), "one-step": 1}.get(mistake, n)
    Q, buffer, out = np.zeros(shape), [], []

    def update(tail_q):
        s, a, _ = buffer[0]
        rates = 1.0 if mistake == "undiscounted" else discount
        G = sum(rates**i * r for i, (_, _, r) in enumerate(buffer))
        weight = discount if mistake == "gamma once" else discount ** len(buffer)
        Q[s, a] += lr * (G + weight * tail_q - Q[s, a])
        buffer.pop(0)

    for s, a, r, s1, t, a1 in steps:
        buffer.append((s, a, r))
        if not t:
            if len(buffer) == k:
                update(Q[s1, a1])
        elif mistake == "no flush":
            if len(buffer) == k:
                update(0.0)
            buffer.clear()
        else:
            while buffer:
                b = mistake if isinstance(mistake, int) else None
                update(0.0 if b is None else Q[s1, b])
        out.append(Q.copy())
    return out


def _hint(steps, n, lr, discount, got) -> str:
    """The message of the first mistake whose replay matches ``got`` at every step."""
    candidates = [m for m in MISTAKES if m != "bootstrap terminal"]
    candidates += list(range(N_ACTIONS))
    for mistake in candidates:
        if n == 1 and mistake in ("n - 1", "one-step"):
            continue
        want = replay(steps, n, lr, discount, mistake)
        if all(
            np.allclose(g, w, rtol=TOLERANCE, atol=TOLERANCE)
            for g, w in zip(got, want, strict=True)
        ):
            return MISTAKES[
                "bootstrap terminal" if isinstance(mistake, int) else mistake
            ]
    s, a, r, s1, t, a1 = steps[-1]
    for b in range(N_ACTIONS):
        if not t and b != a1:
            want = replay([*steps[:-1], (s, a, r, s1, t, b)], n, lr, discount)[-1]
            if np.allclose(got[-1], want, rtol=TOLERANCE, atol=TOLERANCE):
                return (
                    f"it matches a bootstrap from Q({s1}, {b}), but predict({s1}) "
                    f"returned {a1}: draw A_(t+1) once, and take it"
                )
    return ""


def _episode_plan(rng, kind: str) -> list[list[tuple[float, int, bool]]]:
    """Episodes of ``(r, s1, t)``: one long one without an end, or short ones."""
    if kind == "long":
        lengths = [LONG]
    else:
        lengths = rng.integers(1, 8, size=SHORT_EPISODES).tolist()
    plan = []
    for length in lengths:
        rewards = np.round(rng.normal(0.0, 1.0, size=length), 2)
        states = rng.integers(N_STATES, size=length)
        ends = [kind != "long" and i == length - 1 for i in range(length)]
        plan.append(
            [
                (float(r), int(s), e)
                for r, s, e in zip(rewards, states, ends, strict=True)
            ]
        )
    return plan


def _check(objects, setting, kind, rng, index) -> str:
    """A message if the submission's ``Q`` leaves the replay (``""``: passes)."""
    n, lr, discount = setting
    what = (
        f"NStepSarsa({n}, {N_STATES}, {N_ACTIONS}, {lr:g}, {discount:g}, 1, "
        f"seed={index})"
    )
    plan = _episode_plan(rng, kind)
    steps, got = [], []
    try:
        key = objects.new(
            n, N_STATES, N_ACTIONS, lr, discount, 1.0, seed=index, what=what
        )
        q0 = objects.invoke([(key, "Q", None)], what=f"{what}: Q")[0]
        q0 = q_table(q0, (N_STATES, N_ACTIONS))
        if np.any(q0 != 0):
            return f"{what}: Q = {vector(q0)} at the start, expected zeros"
        for e, episode in enumerate(plan):
            s = int(rng.integers(N_STATES))
            a = action(
                objects.invoke([(key, "predict", [s])], what=f"{what}: predict")[0],
                N_ACTIONS,
                what,
            )
            for r, s1, t in episode:
                calls = [(key, "learn", [s, a, r, s1, t])]
                calls += [] if t else [(key, "predict", [s1])]
                calls += [(key, "Q", None)]
                out = objects.invoke(calls, what=f"{what}: learn, predict, Q")
                a1 = None if t else action(out[1], N_ACTIONS, what)
                steps.append((s, a, r, s1, t, a1))
                got.append(q_table(out[-1], (N_STATES, N_ACTIONS)))
                want = replay(steps, n, lr, discount)[-1]
                if not np.allclose(got[-1], want, rtol=TOLERANCE, atol=TOLERANCE):
                    hint = _hint(steps, n, lr, discount, got)
                    bad = np.argwhere(
                        ~np.isclose(got[-1], want, rtol=TOLERANCE, atol=TOLERANCE)
                    )[0]
                    i, b = int(bad[0]), int(bad[1])
                    end = ", the last of its episode" if t else ""
                    return (
                        f"{what}: episode {e + 1}, step {len(steps)} "
                        f"learn({s}, {a}, {r:g}, {s1}, {t}){end}: expected "
                        f"Q[{i}][{b}] = {want[i, b]:.4f}, got {got[-1][i, b]:.4f}"
                        + (f": {hint}" if hint else "")
                    )
                if not t:
                    s, a = s1, a1
    except (SubmissionError, BadResult) as err:
        return str(err)
    return ""


def corridor_speed(objects, seed: int = SEED) -> float:
    """Mean length of episodes 2..:data:`EPISODES`, over :data:`RUNS` agents.

    A corridor of :data:`LENGTH` cells, start 0, actions 0 left (stay at 0) and
    1 right; entering the last cell pays +1 and ends the episode, every other
    step pays 0. All agents step at once, one batch per step.
    """
    keys = [
        objects.new(
            SPEED_N,
            LENGTH,
            2,
            SPEED_LR,
            SPEED_DISCOUNT,
            SPEED_EPSILON,
            seed=int(seed * 1000 + i),
            what=f"NStepSarsa({SPEED_N}, {LENGTH}, 2, "
            f"{SPEED_LR:g}, {SPEED_DISCOUNT:g}, {SPEED_EPSILON:g})",
        )
        for i in range(RUNS)
    ]
    state = [0] * RUNS
    episode, length, total = [0] * RUNS, [0] * RUNS, 0
    calls = [(key, "predict", [0]) for key in keys]
    live = list(range(RUNS))
    while live:
        out = objects.invoke(calls, what="corridor: learn, then predict")
        actions = [
            _corridor_action(a)
            for a, (_, method, _) in zip(out, calls, strict=True)
            if method == "predict"
        ]
        calls, still = [], []
        for i, a in zip(live, actions, strict=True):
            s = state[i]
            s1 = max(s - 1, 0) if a == 0 else s + 1
            t = s1 == LENGTH - 1
            length[i] += 1
            calls.append((keys[i], "learn", [s, a, 1.0 if t else 0.0, s1, t]))
            if t or length[i] >= MAX_STEPS:
                if episode[i] >= 1:
                    total += length[i]
                episode[i] += 1
                length[i], s1 = 0, 0
            state[i] = s1
            if episode[i] < EPISODES:
                calls.append((keys[i], "predict", [s1]))
                still.append(i)
        live = still
        if not live and calls:
            objects.invoke(calls, what="corridor: learn")
    return total / (RUNS * (EPISODES - 1))


def _corridor_action(a) -> int:
    if isinstance(a, bool) or a not in (0, 1):
        raise BadResult(f"corridor: predict returned {a!r}, not an action 0 or 1")
    return a


def criteria(objects) -> Iterator[Outcome]:
    """*one-step*, *n-step return*, *flush*, then *speed*."""
    rng = np.random.default_rng(SEED)
    index = 0
    for name, settings, kind, detail in (
        ("one-step", ONE_STEP, "short", "n = 1 is one-step SARSA"),
        (
            "n-step return",
            N_STEP,
            "long",
            f"one episode of {LONG} steps: "
            "G_{t:t+n} with n rewards and gamma^n Q(S_{t+n}, A_{t+n})",
        ),
        (
            "flush",
            FLUSH,
            "short",
            f"{SHORT_EPISODES} episodes of 1-7 steps: at t=True "
            "the last pairs move towards their returns, no bootstrap",
        ),
    ):
        failed = []
        for setting in settings:
            index += 1
            message = _check(objects, setting, kind, rng, index)
            if message:
                failed.append(message)
        ns = "(n, lr, gamma) " + ", ".join(map(str, settings))
        yield outcome(
            name,
            failed,
            f"{len(settings) - len(failed)} of {len(settings)} "
            f"agents match after every step; {detail}; {ns}",
        )
    try:
        speed = corridor_speed(objects)
    except (SubmissionError, BadResult) as err:
        yield Outcome("speed", False, f"not measured: {err}")
        return
    yield Outcome(
        "speed",
        speed <= SPEED,
        f"n = {SPEED_N} on a corridor of {LENGTH} cells: episodes 2-{EPISODES} took "
        f"{speed:.1f} steps on average over {RUNS} runs (at most {SPEED:g}; the "
        f"shortest path is {LENGTH - 1})",
    )


_LR, _D, _E = (f"{x:g}" for x in (SPEED_LR, SPEED_DISCOUNT, SPEED_EPSILON))

CONTRACT = f"""\
the contract (chapter 9, project nstep-sarsa: Sutton & Barto section 7.2):
  Your file defines a class
  NStepSarsa(n, n_states, n_actions, lr, discount, epsilon, seed=None):
  - Q: an attribute, Q[s][a] for states 0..n_states-1 and actions
    0..n_actions-1 (a list of lists or a numpy array), all 0 at the start.
  - predict(s) returns an action: with probability epsilon one drawn uniformly,
    else one with the largest Q[s], ties broken uniformly at random. Draw from
    your own generator, seeded with seed.
  - learn(s, a, r, s1, t) gets the step S_t, A_t, R_(t+1), S_(t+1); t is True
    when S_(t+1) is terminal. Before a non-terminal step is finished the grader
    calls predict(s1), whose action is A_(t+1): SARSA bootstraps from the action
    it will take (drawn once; draw it in learn or in predict). By then the pair
    n - 1 steps back, tau = t - n + 1, has moved by lr (G - Q(S_tau, A_tau)),
    G = R_(tau+1) + ... + discount^(n-1) R_(tau+n) + discount^n Q(S_(tau+n),
    A_(tau+n)); after learn(..., t=True) every pair left has moved, in order,
    towards its discounted rewards to the end, with no bootstrap.
  - The grader reads Q after every step; the environments stay with it.

criteria (a FAIL names the step, the expected and the returned Q, and the
mistake it matches):
  API            the class, its constructor, predict(s) and learn(s, a, r, s1, t)
  one-step       n = 1: one-step SARSA; {SHORT_EPISODES} scripted episodes of 1-7 steps
  n-step return  n in 2..5, one scripted episode of {LONG} steps without an end
  flush          n in 2..4, {SHORT_EPISODES} scripted episodes of 1-7 steps, some
                 shorter than n
                 (scripted: {N_STATES} states, {N_ACTIONS} actions, epsilon 1, random
                 states and rewards; Q within {TOLERANCE:g} after every step)
  speed          {RUNS} runs, n = {SPEED_N}, lr {_LR}, discount {_D}, epsilon {_E}
                 on a corridor of {LENGTH} cells (start 0; 0 left, 1 right; +1 for
                 entering the last cell, which ends the episode; at most
                 {MAX_STEPS} steps, a cut episode's last learn has t=False and the
                 next step starts at 0): episodes 2-{EPISODES} must take at most
                 {SPEED:g} steps on average (one-step SARSA in its place fails)
  own code       the file does not use rlnotes
  Chosen so that a correct agent fails speed with probability < 0.1 % and
  one-step SARSA passes it with < 0.1 % (benchmarks/grade_nstep.md).
"""

PROJECT = Project(
    name="nstep-sarsa",
    title="chapter 9: n-step SARSA",
    function="NStepSarsa",
    params=("n", "n_states", "n_actions", "lr", "discount", "epsilon"),
    keywords=("seed",),
    methods={"predict": ("s",), "learn": ("s", "a", "r", "s1", "t")},
    criteria=criteria,
    header=(
        f"rule checks: {len(ONE_STEP) + len(N_STEP) + len(FLUSH)} scripted agents; "
        f"behaviour: {RUNS} runs of {EPISODES} episodes on a corridor",
    ),
    contract=CONTRACT,
)
