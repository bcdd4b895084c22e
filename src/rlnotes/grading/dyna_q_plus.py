"""Chapter 12's graded project: a Dyna-Q+ agent (S&B section 8.3).

The student writes a class ``DynaQPlus(n_states, n_actions, lr, discount,
epsilon, planning_steps, kappa, seed=None)`` with the chapter's agent API,
``predict(s)`` (epsilon-greedy, ties at random) and ``learn(s, a, r, s1, t)``,
and an attribute ``Q`` (``Q[s][a]``, all 0 at the start); states are ints. After
the ``k``-th real transition ``learn`` makes (1) the Q-learning update of
``(s, a)``, no bonus; (2) ``Model(s, a) = (r, s1, t)``, the last outcome, and
``(s, a)`` tried at step ``k``; (3) ``planning_steps`` planning updates: a state
seen before (one ``learn`` was called from) and *any* action at random, the
model's outcome, ``(0, s, False)`` for an action never tried there (S&B's
footnote), the reward plus ``kappa sqrt(tau)``, ``tau = k -`` the step at which
the pair was last tried (``k`` if never), and the Q-learning update on it. This
is :class:`rlnotes.learn.planning.DynaQPlusAgent`. The instances live in the
sandbox; the mazes stay in the grader.

Criteria (:func:`criteria`), by scripted transitions through the API, each
constructed so that the verdict does not depend on which pairs the agent's own
generator draws for planning:

- *Q-learning*: with ``planning_steps = 0`` (and ``kappa > 0``) the agent is
  Q-learning: ``Q`` after every step equals the grader's replay;
- *model*: one state and one action, so that planning can only draw that pair:
  ``n`` planning steps repeat the update ``n`` times, a closed form, on the
  *last* outcome of the pair (terminal, to an unseen state, a self-loop);
- *bonus*: one action, three states, ``lr = 1`` and many planning steps, terminal
  outcomes: after every real step each seen pair holds its planning target
  ``r + kappa sqrt(tau)`` exactly (a pair missed by all :data:`BONUS_PLANNING`
  draws of a step would fail: probability below 1e-9 over the whole script);
- *untried actions*: two actions, one tried: the untried one is planned as a step
  back to the same state with reward 0 plus the bonus, so its ``Q`` is the fixed
  point ``max(b / (1 - gamma), b + gamma Q(s, tried))``, ``b = kappa sqrt(k)``;
- *shortcut* (behaviour): :data:`RUNS` agents on Sutton & Barto's shortcut maze
  (:func:`rlnotes.envs.examples.shortcut_maze`), the shortcut opened after
  :data:`CHANGE` of :data:`STEPS` real steps; a run *takes the shortcut* when in
  the last :data:`WINDOW` steps it reaches the goal more often than the old path
  allows, ``ceil(WINDOW / 16)`` times. At least :data:`NEED` of the runs must;
  ``benchmarks/grade_dyna_q_plus.py`` calibrates this against plain Dyna-Q.
"""

from __future__ import annotations

from collections.abc import Iterator
from math import ceil, sqrt

import numpy as np

from ..envs.examples import shortcut_maze
from ..learn.planning import greedy_path_length
from .functions import BadResult, Outcome, Project, action, outcome, q_table, vector
from .sandbox import SubmissionError

__all__ = [
    "BONUS_PLANNING",
    "CHANGE",
    "CONTRACT",
    "MISTAKES",
    "NEED",
    "PROJECT",
    "RUNS",
    "STEPS",
    "TOLERANCE",
    "WINDOW",
    "bonus_script",
    "bonus_values",
    "criteria",
    "model_script",
    "model_values",
    "q_learning",
    "shortcut",
    "untried_value",
]

#: Q after each scripted step within TOLERANCE * (1 + |Q|).
TOLERANCE = 1e-9
#: Q-learning: (lr, discount, kappa) of the agents with planning_steps = 0.
Q_SETTINGS = ((0.5, 0.9, 0.5), (1.0, 0.5, 1.0), (0.3, 0.95, 0.2))
Q_STATES, Q_ACTIONS, Q_STEPS = 4, 3, 30
#: model: (planning_steps, lr, discount) of the one-pair agents (kappa 0.5).
MODEL_SETTINGS = ((3, 0.5, 0.9), (10, 0.2, 0.8), (1, 0.7, 0.5))
#: bonus: three states, one action, lr 1; planning steps per real step.
BONUS_PLANNING, BONUS_KAPPA, BONUS_DISCOUNT = 60, 0.5, 0.9
#: untried actions: one state, two actions, lr 1.
UNTRIED_PLANNING, UNTRIED_KAPPA, UNTRIED_DISCOUNT = 200, 0.5, 0.5
#: The behaviour task (S&B Figure 8.5, Zhang's alpha and kappa).
RUNS, STEPS, CHANGE, WINDOW, NEED = 6, 3000, 1500, 500, 5
LR, DISCOUNT, EPSILON, PLANNING, KAPPA = 1.0, 0.95, 0.1, 10, 1e-3
SEED = 12

#: name -> the message of a mistake whose Q the submission's matches.
MISTAKES = {
    "bonus in the real update": "it matches the bonus added to the real update: "
    "kappa sqrt(tau) is for planning only",
    "first seen": "it matches planning with the first outcome seen for the pair: "
    "the model keeps the last (r, s1)",
    "no bonus": "it matches planning without the bonus (plain Dyna-Q): is kappa used?",
    "kappa tau": "it matches the bonus kappa * tau: the bonus is kappa sqrt(tau)",
    "tau since first try": "it matches tau counted from the pair's first try: "
    "tau restarts each time the pair is tried",
    "tau since start": "it matches tau counted from the start for every pair: "
    "tau restarts each time the pair is tried",
    "untried not planned": "it matches untried actions never planned: Dyna-Q+ plans "
    "any action of a seen state, an untried one as (0, s, False)",
    "untried terminal": "it matches an untried action planned as ending the "
    "episode: it leads back to the same state, no terminal",
    "untried no bonus": "it matches an untried action planned without the bonus",
}


def q_learning(steps, lr, discount, shape, kappa=0.0, mistake=None):
    """``Q`` after each ``(s, a, r, s1, t)`` of ``steps``: Q-learning from 0; with
    ``mistake="bonus in the real update"`` each target gets ``kappa sqrt(tau)``.

    >>> [q[0].tolist() for q in q_learning([(0, 1, 1.0, 1, True)], 0.5, 0.9, (2, 2))]
    [[0.0, 0.5]]
    """
    Q, last, out = np.zeros(shape), {}, []
    for k, (s, a, r, s1, t) in enumerate(steps, start=1):
        target = r + (0.0 if t else discount * Q[s1].max())
        if mistake == "bonus in the real update":
            target += kappa * sqrt(k - last.get((s, a), 0))
        Q[s, a] += lr * (target - Q[s, a])
        last[(s, a)] = k
        out.append(Q.copy())
    return out


def model_script(rng):
    """The one-pair script: ``(r, s1, t)`` of (0, 0): to an unseen state, terminal,
    a self-loop.

    >>> [x[1:] for x in model_script(np.random.default_rng(0))]
    [(1, False), (2, True), (0, False)]
    """
    r = np.round(rng.normal(0.0, 1.0, size=3), 2).tolist()
    return [(r[0], 1, False), (r[1], 2, True), (r[2], 0, False)]


def model_values(script, n, lr, discount, mistake=None) -> list[float]:
    """``Q(0, 0)`` after each step of a one-pair ``script``: the real update and
    ``n`` planning updates on the last outcome (``mistake="first seen"``: the
    first), each with the bonus ``kappa sqrt(0) = 0``.

    >>> model_values([(1.0, 1, True)], 1, 0.5, 0.9)  # 0.5, then 0.75
    [0.75]
    """
    q, out = 0.0, []
    for r, s1, t in script:
        for i in range(n + 1):
            rr, ss, tt = script[0] if (mistake == "first seen" and i) else (r, s1, t)
            target = rr + (0.0 if tt else discount * (q if ss == 0 else 0.0))
            q += lr * (target - q)
        out.append(q)
    return out


def bonus_script(rng):
    """Terminal outcomes ``(s, r)`` of the pairs (s, 0), s in 0..2: a first try of
    each, then re-tries with new rewards.

    >>> [s for s, _ in bonus_script(np.random.default_rng(0))][:5]
    [0, 1, 2, 1, 1]
    """
    order = [0, 1, 2, 1, 1, 0, 2, 2, 1, 0, 2, 1]
    rewards = np.round(rng.normal(0.0, 1.0, size=len(order)), 2).tolist()
    return list(zip(order, rewards, strict=True))


def bonus_values(script, kappa, mistake=None) -> list[np.ndarray]:
    """``Q[:, 0]`` after each ``(s, r)`` of a bonus script (lr 1, every seen pair
    planned): ``r_last + kappa sqrt(k - last)``; ``mistake`` a wrong variant.

    >>> [q.tolist() for q in bonus_values([(0, 1.0), (1, 2.0)], 0.5)]
    [[1.0, 0.0, 0.0], [1.5, 2.0, 0.0]]
    """
    last, first, reward, first_reward, out = {}, {}, {}, {}, []
    for k, (s, r) in enumerate(script, start=1):
        last[s], reward[s] = k, r
        first.setdefault(s, k)
        first_reward.setdefault(s, r)
        q = np.zeros(3)
        for x in last:
            tau = {"tau since first try": k - first[x], "tau since start": k}.get(
                mistake, k - last[x]
            )
            bonus = {"no bonus": 0.0, "kappa tau": kappa * tau}.get(
                mistake, kappa * sqrt(tau)
            )
            base = first_reward[x] if mistake == "first seen" else reward[x]
            q[x] = base + bonus  # the pair just tried: tau = 0
        out.append(q)
    return out


def untried_value(k, tried, kappa, discount, mistake=None) -> float:
    """The fixed point of the untried action's planning update after step ``k``:
    ``x = b + discount max(tried, x)``, ``b = kappa sqrt(k)``.

    >>> untried_value(4, 0.5, 0.5, 0.5)  # b = 1: max(1 / 0.5, 1 + 0.25)
    2.0
    """
    b = 0.0 if mistake == "untried no bonus" else kappa * sqrt(k)
    if mistake == "untried not planned":
        return 0.0
    if mistake == "untried terminal":
        return b
    return max(b / (1 - discount), b + discount * tried)


def _close(x, y) -> bool:
    return bool(np.allclose(x, y, rtol=TOLERANCE, atol=TOLERANCE))


def _new(objects, S, A, lr, discount, epsilon, n, kappa, seed):
    what = f"DynaQPlus({S}, {A}, {lr:g}, {discount:g}, {epsilon:g}, {n}, {kappa:g})"
    key = objects.new(S, A, lr, discount, epsilon, n, kappa, seed=seed, what=what)
    q0 = q_table(objects.invoke([(key, "Q", None)], what=f"{what}: Q")[0], (S, A))
    if np.any(q0 != 0):
        raise BadResult(f"{what}: Q = {vector(q0)} at the start, expected zeros")
    return key, what


def _learn_q(objects, key, what, step, shape):
    out = objects.invoke(
        [(key, "learn", list(step)), (key, "Q", None)], what=f"{what}: learn, Q"
    )
    return q_table(out[-1], shape)


def _step_text(step) -> str:
    return "learn(" + ", ".join(map(str, step)) + ")"


def _check_q_learning(objects, setting, rng, index) -> str:
    lr, discount, kappa = setting
    shape = (Q_STATES, Q_ACTIONS)
    s = rng.integers(Q_STATES, size=Q_STEPS)
    steps = [
        (
            int(s[i]),
            int(rng.integers(Q_ACTIONS)),
            float(np.round(rng.normal(), 2)),
            int(rng.integers(Q_STATES)),
            bool(rng.random() < 0.2),
        )
        for i in range(Q_STEPS)
    ]
    want = q_learning(steps, lr, discount, shape)
    wrong = q_learning(steps, lr, discount, shape, kappa, "bonus in the real update")
    try:
        key, what = _new(objects, *shape, lr, discount, 0.1, 0, kappa, index)
        for i, step in enumerate(steps):
            got = _learn_q(objects, key, what, step, shape)
            if not _close(got, want[i]):
                s0, a = step[:2]
                hint = (
                    MISTAKES["bonus in the real update"]
                    if _close(got, wrong[i])
                    else ""
                )
                return (
                    f"{what}: step {i + 1} {_step_text(step)}: expected "
                    f"Q[{s0}][{a}] = {want[i][s0, a]:.4f}, got {got[s0, a]:.4f}"
                    + (f": {hint}" if hint else "")
                )
    except (SubmissionError, BadResult) as err:
        return str(err)
    return ""


def _check_model(objects, setting, rng, index) -> str:
    n, lr, discount = setting
    script = model_script(rng)
    want, first = (
        model_values(script, n, lr, discount, m) for m in (None, "first seen")
    )
    try:
        key, what = _new(objects, 3, 1, lr, discount, 0.0, n, 0.5, index)
        for i, (r, s1, t) in enumerate(script):
            step = (0, 0, r, s1, t)
            got = float(_learn_q(objects, key, what, step, (3, 1))[0, 0])
            if not _close(got, want[i]):
                hint = ""
                if _close(got, first[i]):
                    hint = MISTAKES["first seen"]
                for other in (n - 1, n + 1, 0):
                    if (
                        not hint
                        and other >= 0
                        and _close(got, model_values(script, other, lr, discount)[i])
                    ):
                        hint = f"it matches {other} planning updates, not {n}"
                history = ", ".join(_step_text((0, 0, *x)) for x in script[: i + 1])
                return (
                    f"{what}: after {history}: expected Q[0][0] = {want[i]:.4f}, "
                    f"got {got:.4f} (one state, one action: every planning "
                    "update is of this pair)" + (f": {hint}" if hint else "")
                )
    except (SubmissionError, BadResult) as err:
        return str(err)
    return ""


def _check_bonus(objects, rng, index) -> str:
    script = bonus_script(rng)
    want = bonus_values(script, BONUS_KAPPA)
    try:
        key, what = _new(
            objects, 3, 1, 1.0, BONUS_DISCOUNT, 0.0, BONUS_PLANNING, BONUS_KAPPA, index
        )
        for i, (s, r) in enumerate(script):
            got = _learn_q(objects, key, what, (s, 0, r, 3, True), (3, 1))[:, 0]
            if not _close(got, want[i]):
                hint = next(
                    (
                        MISTAKES[m]
                        for m in (
                            "no bonus",
                            "kappa tau",
                            "tau since first try",
                            "tau since start",
                            "first seen",
                        )
                        if _close(got, bonus_values(script, BONUS_KAPPA, m)[i])
                    ),
                    "",
                )
                x = int(np.argmax(np.abs(got - want[i])))
                return (
                    f"{what}: step {i + 1} of the script (s, r) = "
                    f"{', '.join(f'({a}, {b:g})' for a, b in script[: i + 1])}, "
                    f"each learn(s, 0, r, 3, True): expected Q[{x}][0] = "
                    f"{want[i][x]:.4f}, got {got[x]:.4f} (Q[s][0] = r + kappa "
                    "sqrt(tau), tau the steps since (s, 0) was last tried)"
                    + (f": {hint}" if hint else "")
                )
    except (SubmissionError, BadResult) as err:
        return str(err)
    return ""


def _check_untried(objects, rng, index) -> str:
    rewards = np.round(rng.normal(1.0, 1.0, size=4), 2).tolist()
    kappa, discount = UNTRIED_KAPPA, UNTRIED_DISCOUNT
    try:
        key, what = _new(
            objects, 2, 2, 1.0, discount, 0.0, UNTRIED_PLANNING, kappa, index
        )
        for k, r in enumerate(rewards, start=1):
            got = _learn_q(objects, key, what, (0, 0, r, 1, True), (2, 2))
            want = untried_value(k, r, kappa, discount)
            if not (_close(got[0, 0], r) and _close(got[0, 1], want)):
                hint = next(
                    (
                        MISTAKES[m]
                        for m in (
                            "untried not planned",
                            "untried terminal",
                            "untried no bonus",
                        )
                        if _close(got[0, 1], untried_value(k, r, kappa, discount, m))
                    ),
                    "",
                )
                return (
                    f"{what}: step {k}, learn(0, 0, {r:g}, 1, True), action 1 "
                    f"never tried: expected Q[0] = [{r:.4f}, {want:.4f}], got "
                    f"[{got[0, 0]:.4f}, {got[0, 1]:.4f}]"
                    + (f": {hint}" if hint else "")
                )
    except (SubmissionError, BadResult) as err:
        return str(err)
    return ""


# --- Behaviour: the shortcut maze ----------------------------------------------------


def _tables():
    """Cells as ints ``row * columns + col``; per maze (before, after the change)
    ``next[s, a]``, ``reward[s, a]``, ``terminal[s]``; the start; the mazes."""
    mazes = (shortcut_maze(), shortcut_maze(changed=True))
    rows, cols = mazes[0].layout.shape
    out = []
    for m in mazes:
        index = np.array([r * cols + c for r, c in m.states])
        nxt = np.repeat(np.arange(rows * cols)[:, None], m.n_actions, axis=1)
        rew, term = np.zeros((rows * cols, m.n_actions)), np.zeros(rows * cols, bool)
        nxt[index] = index[np.asarray(m.P).argmax(axis=2)]
        rew[index], term[index] = np.asarray(m.R), np.asarray(m.terminal)
        out.append((nxt, rew, term))
    r0, c0 = mazes[0].layout.start
    return out, r0 * cols + c0, mazes, cols


def shortcut(objects, seed: int = SEED, runs: int = RUNS) -> dict[str, list[int]]:
    """``{"goals": [...], "paths": [...]}``: per run, the goals reached in the last
    :data:`WINDOW` steps and the greedy path length in the changed maze at the end.

    ``runs`` agents (lr, discount, epsilon, planning steps and kappa of the
    module's constants) take :data:`STEPS` real steps each on the shortcut maze,
    all in one batch per step (the previous transitions, then ``predict``); the
    shortcut opens after :data:`CHANGE` steps; an episode that reaches the goal
    restarts at S.
    """
    tables, start, mazes, cols = _tables()
    S = len(tables[0][2])
    keys = [
        objects.new(
            S,
            4,
            LR,
            DISCOUNT,
            EPSILON,
            PLANNING,
            KAPPA,
            seed=seed * 1000 + i,
            what=f"DynaQPlus({S}, 4, {LR:g}, {DISCOUNT:g}, {EPSILON:g}, "
            f"{PLANNING}, {KAPPA:g})",
        )
        for i in range(runs)
    ]
    state, goals, learn = [start] * runs, [0] * runs, []
    for step in range(STEPS):
        nxt, rew, term = tables[step >= CHANGE]
        what = f"shortcut maze, step {step + 1}: learn, then predict"
        out = objects.invoke(
            learn + [(k, "predict", [s]) for k, s in zip(keys, state, strict=True)],
            what=what,
        )
        learn = []
        for i, a in enumerate(out[-runs:]):
            s, a = state[i], action(a, 4, what)
            s1, r, t = int(nxt[s, a]), float(rew[s, a]), bool(term[nxt[s, a]])
            learn.append((keys[i], "learn", [s, a, r, s1, t]))
            goals[i] += t and step >= STEPS - WINDOW
            state[i] = start if t else s1
    objects.invoke(learn, what="shortcut maze: the last learn")
    after = mazes[1]
    rows = [r * cols + c for r, c in after.states]
    paths = []
    for key in keys:
        Q = objects.invoke([(key, "Q", None)], what="shortcut maze: Q")[0]
        Q = q_table(Q, (S, 4))
        paths.append(greedy_path_length(Q[rows], after))
    return {"goals": goals, "paths": paths}


LONG_WAY = 16  # the shortest path before the change
MOST = ceil(WINDOW / LONG_WAY)  # goals in WINDOW steps without the shortcut


def criteria(objects) -> Iterator[Outcome]:
    """*Q-learning*, *model*, *bonus*, *untried actions*, then *shortcut*."""
    rng = np.random.default_rng(SEED)
    failed = [_check_q_learning(objects, x, rng, i) for i, x in enumerate(Q_SETTINGS)]
    failed = [m for m in failed if m]
    yield outcome(
        "Q-learning",
        failed,
        f"{len(Q_SETTINGS) - len(failed)} of "
        f"{len(Q_SETTINGS)} agents with planning_steps 0 match Q-learning "
        f"after each of {Q_STEPS} steps (no bonus in the real update)",
    )
    failed = [
        _check_model(objects, x, rng, 10 + i) for i, x in enumerate(MODEL_SETTINGS)
    ]
    failed = [m for m in failed if m]
    yield outcome(
        "model",
        failed,
        f"{len(MODEL_SETTINGS) - len(failed)} of "
        f"{len(MODEL_SETTINGS)} one-pair agents: n planning steps repeat "
        "the update n times on the last outcome (closed form)",
    )
    failed = [m for m in [_check_bonus(objects, rng, 20)] if m]
    yield outcome(
        "bonus",
        failed,
        f"one action, 3 states, lr 1, {BONUS_PLANNING} "
        f"planning steps, kappa {BONUS_KAPPA:g}: after each of 12 steps "
        "Q[s][0] = r + kappa sqrt(tau) for every seen s",
    )
    failed = [m for m in [_check_untried(objects, rng, 30)] if m]
    yield outcome(
        "untried actions",
        failed,
        "one state, action 1 never tried: "
        "planned as (0, s, False) with the bonus, Q at its fixed point",
    )
    try:
        result = shortcut(objects)
    except (SubmissionError, BadResult) as err:
        yield Outcome("shortcut", False, f"not measured: {err}")
        return
    took = sum(g > MOST for g in result["goals"])
    limit = shortcut_maze(changed=True).n_states
    paths = ", ".join(str(p) if p <= limit else "none" for p in result["paths"])
    yield Outcome(
        "shortcut",
        took >= NEED,
        f"{took} of {RUNS} runs took the shortcut (more than {MOST} goals in the last "
        f"{WINDOW} steps; at least {NEED}); goals {result['goals']}; greedy paths at "
        f"the end {paths} (not graded)",
    )


_NQ, _NM = len(Q_SETTINGS), len(MODEL_SETTINGS)

CONTRACT = f"""\
the contract (chapter 12, project dyna-q-plus: Sutton & Barto section 8.3):
  Your file defines a class
  DynaQPlus(n_states, n_actions, lr, discount, epsilon, planning_steps, kappa,
            seed=None):
  - Q: an attribute, Q[s][a] for states 0..n_states-1 and actions
    0..n_actions-1 (a list of lists or a numpy array), all 0 at the start.
  - predict(s): epsilon-greedy in Q[s], ties broken at random; draw from your
    own generator, seeded with seed.
  - learn(s, a, r, s1, t), the k-th real transition (t True: s1 is terminal):
    1. the Q-learning update of Q[s][a], lr (r + discount max Q[s1] - Q[s][a]),
       no bootstrap when t, and no bonus;
    2. Model(s, a) = (r, s1, t), the last outcome; (s, a) was tried at step k;
    3. planning_steps times: a state seen before (one learn was called from)
       and any action, both at random; its outcome from the model, or (0, s,
       False) for an action never tried in that state (S&B's footnote); the
       reward plus kappa sqrt(tau), tau = k - the step the pair was last tried
       (k if never; 0 for the pair just tried); the same Q-learning update.
  - The grader calls learn and predict, and reads Q after each step.

criteria (a FAIL names the step, the expected and the returned Q, and the
mistake it matches):
  API              the class, its constructor, predict(s), learn(s, a, r, s1, t)
  Q-learning       planning_steps 0, kappa > 0: Q-learning after each of
                   {Q_STEPS} scripted steps, {_NQ} agents (no bonus in the real update)
  model            one state, one action: n planning steps repeat the update
                   n times on the last outcome (closed form), {_NM} agents
  bonus            one action, 3 states, lr 1, {BONUS_PLANNING} planning steps:
                   Q[s][0] = r + kappa sqrt(tau) for every seen s, 12 steps
  untried actions  one state, two actions, one never tried: its Q is the fixed
                   point of planning it as (0 + kappa sqrt(k), s, False)
                   (scripted: Q within {TOLERANCE:g}; the agent's planning draws
                   change a verdict with probability < 1e-9)
  shortcut         {RUNS} runs on the shortcut maze (S&B Figure 8.5): lr {LR:g},
                   discount {DISCOUNT:g}, epsilon {EPSILON:g}, {PLANNING} planning
                   steps, kappa {KAPPA:g}; {STEPS} steps, the shortcut opens
                   after {CHANGE}; a run takes it when it reaches the goal more
                   than {MOST} times in the last {WINDOW} steps (the old path
                   allows {MOST}); at least {NEED} of {RUNS} runs
  own code         the file does not use rlnotes
  Chosen so that a correct agent fails shortcut with probability < 0.1 % and
  plain Dyna-Q passes it with < 0.1 % (benchmarks/grade_dyna_q_plus.md).
"""

PROJECT = Project(
    name="dyna-q-plus",
    title="chapter 12: Dyna-Q+",
    function="DynaQPlus",
    params=(
        "n_states",
        "n_actions",
        "lr",
        "discount",
        "epsilon",
        "planning_steps",
        "kappa",
    ),
    keywords=("seed",),
    methods={"predict": ("s",), "learn": ("s", "a", "r", "s1", "t")},
    criteria=criteria,
    header=(
        f"rule checks: {len(Q_SETTINGS) + len(MODEL_SETTINGS) + 2} scripted agents; "
        f"behaviour: {RUNS} runs of {STEPS} steps on the shortcut maze",
    ),
    contract=CONTRACT,
)
