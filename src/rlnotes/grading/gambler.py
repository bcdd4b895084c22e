"""Chapter 5's graded project: the gambler's problem (S&B Exercise 4.9).

The student writes ``gambler(p_h, goal=100)``: value iteration for a gambler who
stakes ``1 .. min(s, goal - s)`` of capital ``s`` on a coin that shows heads with
probability ``p_h``, and wins on reaching ``goal``; it returns ``(V, policy)``,
two sequences of ``goal + 1`` entries indexed by the capital, ``V[s]`` the
probability of reaching the goal from ``s`` and ``policy[s]`` a stake. Entries 0
and ``goal`` (the terminal states) are not checked.

The hidden cases (:data:`CASES`) are p = 0.25 and 0.4 with the default goal
and p from 0.25 to 0.55 with other goals. The expected answer is the package's
exact solution: :func:`rlnotes.mdp.dp.policy_iteration` of
:func:`rlnotes.envs.examples.gamblers_problem` (its last evaluation is a linear solve).
Criteria: *returns* (a pair of the right shapes), *V* (every ``V[s]`` within
:data:`TOLERANCE_V` of ``V*(s)``), *policy* (each stake allowed and optimal: its
``Q*(s, a)`` within :data:`TOLERANCE_Q` of the best), *policy value* (the
policy, evaluated exactly by the grader, within :data:`TOLERANCE_PI` of ``V*``
from every capital).

Why these tolerances. A ``V`` within ``TOLERANCE_V`` of ``V*`` gives
``Q_V(s, a) = p_h V(s + a) + (1 - p_h) V(s - a)`` within ``TOLERANCE_V`` of
``Q*(s, a)`` (the weights sum to 1), so a stake greedy on the submission's own
``V``, up to ties within :data:`TIE` (Q rounded to 5 decimals, as many solutions
do), has ``Q*`` within ``2 TOLERANCE_V + TIE`` of the best: that is
:data:`TOLERANCE_Q`, and a correct submission cannot fail the *policy* criterion.
On the hidden cases every stake so accepted is an exact tie (the worst policy
made of accepted stakes loses less than 1e-15, far under ``TOLERANCE_PI``), and
the smallest gap of a stake that is not optimal is 1.97e-5 (at p_h = 0.55), 1.6
``TOLERANCE_Q``; tests/test_grade_projects.py checks all three.

Time: value iteration at p_h > 1/2 needs many sweeps (about 2000 at goal 100,
0.9-1.5 s of CPU in plain Python), so p_h = 0.55 is graded at goal 40 (0.15-0.35
s alone, up to 1.5 s on a loaded machine): the per-call limit of 20 s leaves more
than 10x headroom (benchmarks/grade_projects.md).
"""

from __future__ import annotations

from collections.abc import Iterator
from functools import cache

import numpy as np

from ..envs import examples
from ..mdp import dp
from ..mdp.models import q_from_v
from ..mdp.policies import deterministic_policy
from .functions import BadResult, Function, Outcome, Project, vector
from .sandbox import SubmissionError

__all__ = [
    "CASES",
    "CONTRACT",
    "PROJECT",
    "TIE",
    "TOLERANCE_PI",
    "TOLERANCE_Q",
    "TOLERANCE_V",
    "check_policy",
    "check_v",
    "check_value",
    "solution",
]

#: (p_h, goal) of the hidden cases; goal None: called as gambler(p_h), goal 100.
CASES = ((0.25, None), (0.4, None), (0.55, 40), (0.4, 64), (0.25, 37), (0.55, 10),
         (0.45, 21))  # fmt: skip
#: max over capitals 1..goal-1 of |V(s) - V*(s)|.
TOLERANCE_V = 1e-6
#: Ties the submission may break either way: stakes whose Q (from its own V) is
#: within TIE of its best (Q rounded to 5 decimals).
TIE = 1e-5
#: A stake is optimal if Q*(s, stake) >= max_a Q*(s, a) - TOLERANCE_Q.
TOLERANCE_Q = 2 * TOLERANCE_V + TIE
#: The policy's own value must be >= V*(s) - TOLERANCE_PI from every capital.
TOLERANCE_PI = 1e-6


@cache
def solution(p_h: float, goal: int):
    """``(mdp, V*, Q*)`` of the package's exact solution; ``Q*`` is ``-inf`` on
    the stakes a capital does not allow.

    Examples
    --------
    >>> mdp, V, Q = solution(0.4, 100)
    >>> print(f"{V[50]:.4f}", Q[50].argmax() + 1)
    0.4000 50
    """
    mdp = examples.gamblers_problem(p_h, goal)
    V = dp.policy_iteration(mdp).V
    return mdp, V, np.where(mdp.allowed, q_from_v(mdp, V), -np.inf)


def _name(p_h, goal) -> str:
    return f"p_h={p_h:g}, goal={goal}"


def _returned(f: Function, p_h, goal):
    """``(name, goal, V, policy)``, or ``(name, goal, message)`` if unusable."""
    call = f"gambler({p_h:g})" if goal is None else f"gambler({p_h:g}, goal={goal})"
    goal = 100 if goal is None else goal
    name = _name(p_h, goal)
    try:
        out = f(p_h, what=call) if call.endswith(f"({p_h:g})") else f(
            p_h, goal=goal, what=call)  # fmt: skip
    except (SubmissionError, BadResult) as err:
        return name, goal, str(err)
    if not isinstance(out, list) or len(out) != 2:
        kind = f"{len(out)} values" if isinstance(out, list) else "one value"
        return name, goal, f"{call} returned {kind}, expected a pair (V, policy)"
    try:
        V, policy = (np.asarray(x, dtype=float) for x in out)
    except (TypeError, ValueError):
        return name, goal, f"{call}: V and policy must be sequences of numbers"
    for what, x in (("V", V), ("policy", policy)):
        if x.shape != (goal + 1,):
            why = f"{call}: {what} has shape {x.shape}, expected ({goal + 1},)"
            return name, goal, f"{why}: one entry per capital 0..{goal}"
        if not np.isfinite(x).all():
            return name, goal, f"{call}: {what} is not finite"
    return name, goal, V, policy


def check_v(p_h, goal, V) -> str:
    """``""`` if ``V`` (an array of ``goal + 1``) passes the *V* criterion, else why.

    Examples
    --------
    >>> V = solution(0.4, 100)[1]
    >>> check_v(0.4, 100, V), check_v(0.4, 100, 0 * V).split(": ")[-2:]
    ('', ['V = 0', 'is the win (reward 1 on reaching the goal) counted?'])
    """
    _, star, _ = solution(p_h, goal)
    inner = slice(1, goal)
    error = np.abs(V[inner] - star[inner])
    if error.max() <= TOLERANCE_V:
        return ""
    s = 1 + int(error.argmax())
    hint = ""
    for other in (0.25, 0.4, 0.45, 0.55):
        if other != p_h:
            V_other = solution(other, goal)[1]
            if np.abs(V[inner] - V_other[inner]).max() <= TOLERANCE_V:
                hint = f": it is V* for p_h = {other:g}: is p_h used?"
    if not hint and np.abs(V[inner]).max() <= TOLERANCE_V:
        hint = ": V = 0: is the win (reward 1 on reaching the goal) counted?"
    return (
        f"{_name(p_h, goal)}: capital {s}: expected V*({s}) = {star[s]:.6f}, got "
        f"{V[s]:.6f} (off by {error.max():.2g}, tolerance {TOLERANCE_V:g}); V*[1:6] = "
        f"{vector(star[1:6], 6)}, got {vector(V[1:6], 6)}" + hint
    )


def _stakes(mdp, Q, s) -> np.ndarray:
    """The optimal stakes in capital ``s`` (Q* within the tolerance of the best)."""
    best = np.flatnonzero(Q[s] >= Q[s].max() - TOLERANCE_Q)
    return np.array(mdp.actions)[best]


def _short(stakes) -> str:
    items = ", ".join(map(str, stakes[:6]))
    return items + (f", ... ({len(stakes)} stakes)" if len(stakes) > 6 else "")


def _illegal(goal, policy) -> str:
    for s in range(1, goal):
        a = policy[s]
        top = min(s, goal - s)
        if a != int(a) or not 1 <= a <= top:
            zero = " (stake 0 never ends the episode)" if a == 0 else ""
            return (f"capital {s}: stake {a:g} is not allowed, the stakes are 1.."
                    f"{top}{zero}")  # fmt: skip
    return ""


def check_policy(p_h, goal, policy) -> str:
    """``""`` if every stake of ``policy`` is allowed and optimal, else why."""
    mdp, star, Q = solution(p_h, goal)
    illegal = _illegal(goal, policy)
    if illegal:
        return f"{_name(p_h, goal)}: {illegal}"
    bad = []
    for s in range(1, goal):
        a = int(policy[s])
        best = _stakes(mdp, Q, s)
        if a not in best:
            bad.append(
                f"capital {s}: stake {a} has Q* = {Q[s, a - 1]:.6f}, the best "
                f"{Q[s].max():.6f} (stakes {_short(best)})"
            )
    if not bad:
        return ""
    return (f"{_name(p_h, goal)}: {len(bad)} of {goal - 1} stakes not optimal; "
            + "; ".join(bad[:2]))  # fmt: skip


def check_value(p_h, goal, policy) -> str:
    """``""`` if ``policy``, evaluated exactly, wins within TOLERANCE_PI of V*."""
    mdp, star, _ = solution(p_h, goal)
    illegal = _illegal(goal, policy)
    if illegal:
        return f"{_name(p_h, goal)}: not evaluated: {illegal}"
    stakes = [1, *(int(a) for a in policy[1:goal]), 1]
    V_pi = mdp.mrp(deterministic_policy(mdp, stakes)).values()
    loss = star - V_pi
    if loss.max() <= TOLERANCE_PI:
        return ""
    s = int(loss.argmax())
    return (f"{_name(p_h, goal)}: playing the policy from capital {s} wins with "
            f"probability {V_pi[s]:.6f}, V*({s}) = {star[s]:.6f} (short by "
            f"{loss[s]:.2g}, tolerance {TOLERANCE_PI:g})")  # fmt: skip


def _outcome(name, rows, check, what) -> Outcome:
    failed = [m for m in (check(*row) for row in rows) if m]
    notes = tuple(failed[:3]) + (
        (f"... and {len(failed) - 3} more",) if len(failed) > 3 else ())  # fmt: skip
    passed = len(rows) - len(failed)
    detail = f"{passed} of {len(rows)} cases: {what}"
    if not rows:
        detail = "not checked: no case returned a usable (V, policy)"
    return Outcome(name, bool(rows) and not failed, detail, notes)


def criteria(f: Function) -> Iterator[Outcome]:
    """*returns*, then *V*, *policy* and *policy value* on the usable cases."""
    results = [_returned(f, p_h, goal) for p_h, goal in CASES]
    bad = [r[2] for r in results if len(r) == 3]
    yield Outcome(
        "returns",
        not bad,
        f"{len(results) - len(bad)} of {len(results)} cases return (V, policy), "
        "each with goal + 1 numbers",
        tuple(bad[:3]),
    )
    good = [r for r in results if len(r) == 4]
    p = {r[0]: p_h for r, (p_h, _) in zip(results, CASES, strict=True)}
    rows_v = [(p[name], goal, V) for name, goal, V, _ in good]
    rows_pi = [(p[name], goal, pi) for name, goal, _, pi in good]
    yield _outcome("V", rows_v, check_v, f"V within {TOLERANCE_V:g} of V*")
    optimal = f"every stake optimal (Q* within {TOLERANCE_Q:g} of the best)"
    yield _outcome("policy", rows_pi, check_policy, optimal)
    value = f"the policy's value within {TOLERANCE_PI:g} of V*"
    yield _outcome("policy value", rows_pi, check_value, value)


_PS = ", ".join(f"{p:g}" for p in sorted({p for p, _ in CASES}))
_GOALS = ", ".join(str(g) for g in sorted({g or 100 for _, g in CASES}))

CONTRACT = f"""\
the contract (chapter 5, project gambler: Sutton & Barto Exercise 4.9):
  Your file defines gambler(p_h, goal=100) and returns (V, policy) found by value
  iteration: capital s in 0..goal, stakes 1..min(s, goal - s), heads (probability
  p_h) wins the stake, tails loses it; reaching goal pays 1, all else 0, no
  discount, so V*(s) is the largest probability of reaching the goal from s.
  - V and policy: sequences of goal + 1 numbers indexed by the capital, V[s] your
    estimate of V*(s), policy[s] your stake (an integer; 0 is not a stake).
    Entries 0 and goal are not checked (V(goal) = 0 or 1: either convention).
  - Sweep until the largest change is tiny (< 1e-9; at p_h = 0.55 the values
    settle slowly). Many stakes tie: any optimal one is right, and so is any
    stake whose Q (from your V) is within {TIE:g} of your best (Q rounded to 5
    decimals before the argmax is fine).
  - The grader calls gambler(p_h) for goal 100 and gambler(p_h, goal=g).

criteria (the expected answer: rlnotes.mdp.dp.policy_iteration of
rlnotes.envs.examples.gamblers_problem(p_h, goal), exact; capitals 1..goal-1):
  API           gambler(p_h, goal=...) is defined
  returns       every case returns (V, policy) with goal + 1 entries each
  V             |V(s) - V*(s)| <= {TOLERANCE_V:g}
  policy        every stake allowed, and optimal:
                Q*(s, stake) >= max_a Q*(s, a) - {TOLERANCE_Q:g}
                (2 x the V tolerance + {TIE:g}: a V that passes, and any stake
                greedy on it up to ties of {TIE:g}, pass)
  policy value  your policy, evaluated exactly by the grader, wins from every
                capital with probability >= V*(s) - {TOLERANCE_PI:g}
  own code      the file does not use rlnotes
  {len(CASES)} hidden cases: p_h in {{{_PS}}}, goals {_GOALS}.
"""

PROJECT = Project(
    name="gambler",
    title="chapter 5: the gambler's problem",
    function="gambler",
    params=("p_h",),
    keywords=("goal",),
    criteria=criteria,
    header=(
        f"{len(CASES)} hidden cases; tolerances: V {TOLERANCE_V:g}, stakes "
        f"{TOLERANCE_Q:g}, the policy's value {TOLERANCE_PI:g}",
    ),  # fmt: skip
    contract=CONTRACT,
)
