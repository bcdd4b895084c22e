"""Chapter 3's graded project: the values of a policy, ``V_pi`` and ``Q_pi``.

The student writes ``policy_values(P, R, gamma, pi)`` for a finite MDP as
chapter 3 gives it: ``P[s, a, s']`` the transition probabilities, ``R[s, a]``
the expected reward of taking ``a`` in ``s`` (``R^a_s``), ``gamma`` in
``[0.5, 1]`` and a stochastic policy ``pi[s, a] = pi(a | s)``. It returns
``(V, Q)``: ``V`` of shape ``(S,)`` and ``Q`` of shape ``(S, A)``, the solution
of the Bellman expectation equations. In Silver's student MDP an action that is
not available in ``s`` has a zero row ``P[s, a] = 0``, ``R[s, a] = 0`` and
``pi[s, a] = 0``; its ``Q`` is not graded. With ``gamma = 1`` the MDP has
terminal states (absorbing, reward 0) that ``pi`` reaches from every state with
probability 1, so ``V_pi`` is finite and unique.

The expected answer is the package's: ``V = rlnotes.mdp.dp.evaluate(mdp, pi)``,
``Q = rlnotes.q_from_v(mdp, V)``. Criteria (:func:`criteria`):

- *returns*: every case returns a pair ``(V, Q)`` of the right shapes, finite
  where graded;
- *student MDP*, *gamma < 1*, *gamma = 1*: the hidden cases (:func:`cases`),
  every ``V(s)`` and every graded ``Q(s, a)`` within :data:`TOLERANCE` ``* (1 +
  max |V|)``; a failure names the case, the expected and the returned values
  and the mistake it matches (:func:`mistakes`: gamma ignored, pi's most likely
  action instead of its mixture, P transposed, V as the max of Q, the reward of
  the next state, sweeps stopped early, a terminal state not worth 0);
- *advantage*: on the submission's own answer, ``sum_a pi(a|s) (Q(s, a) -
  V(s)) = 0`` in every state (the chapter's exercise on the advantage), within the same
  tolerance.

The cases come from a fixed seed, so the verdict is not random;
``benchmarks/grade_policy_values.py`` measures the margins of the correct
submissions and of the wrong ones over 200 other seeds of :func:`cases`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np

from ..envs import examples
from ..mdp.dp import T_pi, evaluate, value_iteration
from ..mdp.models import MDP, q_from_v
from ..mdp.policies import deterministic_policy, uniform_policy
from .functions import BadResult, Outcome, Project, outcome, vector
from .sandbox import SubmissionError

__all__ = [
    "CONTRACT",
    "EARLY",
    "PROJECT",
    "TOLERANCE",
    "Case",
    "cases",
    "check_case",
    "expected",
    "mistakes",
]

#: Every V(s) and graded Q(s, a) within TOLERANCE * (1 + max_s |V(s)|).
TOLERANCE = 1e-6
#: (states, actions, gamma) of the random cases with gamma < 1.
DISCOUNTED = ((1, 2, 0.5), (2, 2, 0.5), (3, 2, 0.9), (5, 3, 0.75), (8, 4, 0.95),
              (12, 2, 0.6), (20, 4, 0.99), (30, 5, 0.8))  # fmt: skip
#: (states, actions, terminal states) of the random cases with gamma = 1.
UNDISCOUNTED = ((4, 2, 1), (8, 3, 2), (15, 4, 3), (30, 3, 5))
#: Discounts of the student MDP's cases with the uniform random policy.
STUDENT_GAMMAS = (1.0, 0.9, 0.5)
#: Sweeps from V = 0 that a returned V is compared with, to name an early stop.
EARLY = 200
#: Sweeps of value iteration for the hint "V is the max of Q" (gamma <= 0.99).
MAX_SWEEPS = 3000
SEED = 3

#: A hidden case: (name, P, R, gamma, pi, graded (S, A) mask, state labels).
Case = tuple


def _random_case(rng, S: int, A: int, terminals: int = 0):
    """A random MDP (some transitions 0) and a stochastic policy; the last
    ``terminals`` states absorb with reward 0 and every other state leaks into
    them, so every policy reaches them."""
    P = rng.dirichlet(np.ones(S), size=(S, A)) * (rng.random((S, A, S)) < 0.7)
    P[np.arange(S)[:, None], np.arange(A), rng.integers(S, size=(S, A))] += 0.05
    if terminals:
        P[:, :, S - terminals :] += 0.1
    P /= P.sum(axis=2, keepdims=True)
    R = np.round(rng.normal(scale=2.0, size=(S, A)), 3)
    if terminals:
        P[S - terminals :] = np.eye(S)[S - terminals :, None, :]
        R[S - terminals :] = 0.0
    pi = rng.dirichlet(np.ones(A), size=S) * (rng.random((S, A)) < 0.75)
    pi[np.arange(S), rng.integers(A, size=S)] += 0.1  # no row is all zero
    return P, R, pi / pi.sum(axis=1, keepdims=True)


def cases(seed: int = SEED) -> dict[str, list[Case]]:
    """The hidden cases by criterion: ``{criterion: [Case, ...]}``."""
    rng = np.random.default_rng(seed)
    student = examples.student_mdp()
    uniform = uniform_policy(student)
    diligent = deterministic_policy(student, ["Study", "Study", "Study", "Quit",
                                              "Sleep"])  # fmt: skip
    out = {"student MDP": [], "gamma < 1": [], "gamma = 1": []}
    for gamma, pi, label in [
        *((g, uniform, "uniform random") for g in STUDENT_GAMMAS),
        (1.0, diligent, "Study, Study, Study, Quit, Sleep"),
    ]:
        name = f"student MDP, {label} policy, gamma={gamma:g}"
        row = (name, student.P, student.R, gamma, pi, student.allowed, student.states)
        out["student MDP"].append(row)
    for i, (S, A, gamma) in enumerate(DISCOUNTED):
        P, R, pi = _random_case(rng, S, A)
        name = f"random case {i + 1} ({S} states, {A} actions, gamma={gamma:g})"
        out["gamma < 1"].append((name, P, R, gamma, pi, np.ones((S, A), bool), None))
    for i, (S, A, k) in enumerate(UNDISCOUNTED):
        P, R, pi = _random_case(rng, S, A, k)
        name = (f"terminal case {i + 1} ({S} states, {A} actions, the last {k} "
                "terminal, gamma=1)")  # fmt: skip
        out["gamma = 1"].append((name, P, R, 1.0, pi, np.ones((S, A), bool), None))
    return out


def _mdp(P, R, gamma, allowed) -> MDP:
    terminal = np.all((P[np.arange(len(P)), :, np.arange(len(P))] == 1) | ~allowed,
                      axis=1) & np.all(R == 0, axis=1)  # fmt: skip
    return MDP(P, R, gamma, allowed=allowed, terminal=terminal)


def expected(P, R, gamma, pi, allowed) -> tuple[np.ndarray, np.ndarray]:
    """``(V_pi, Q_pi)`` by the package: :func:`rlnotes.mdp.dp.evaluate` and
    :func:`rlnotes.q_from_v` (``-inf`` where an action is not available).

    Examples
    --------
    >>> import rlnotes as rl
    >>> mdp = rl.examples.student_mdp()
    >>> V, Q = expected(mdp.P, mdp.R, 1.0, rl.uniform_policy(mdp), mdp.allowed)
    >>> V.round(1)
    array([-1.3,  2.7,  7.4, -2.3,  0. ])
    """
    mdp = _mdp(P, R, gamma, allowed)
    V = evaluate(mdp, pi)
    return V, q_from_v(mdp, V)


def _values_or_none(P, R, gamma, pi, allowed):
    try:
        return expected(P, R, gamma, pi, allowed)[0]
    except (ValueError, np.linalg.LinAlgError):
        return None


def _transposed(P, R, gamma, pi, allowed):
    """V of the system with P read as P[s', a, s] (not stochastic: a solve)."""
    M = np.einsum("sa,tas->st", pi, P)
    try:
        return np.linalg.solve(np.eye(len(R)) - gamma * M, (pi * R).sum(axis=1))
    except np.linalg.LinAlgError:
        return None


def _max_of_q(P, R, gamma, pi, allowed):
    """V = max of Q over pi's actions: value iteration restricted to them."""
    support = pi > 0
    try:
        mdp = _mdp(P * support[..., None], R * support, gamma, support)
        return value_iteration(mdp, max_sweeps=MAX_SWEEPS).V
    except (ValueError, np.linalg.LinAlgError):
        return None


def _next_state_reward(P, R, gamma, pi, allowed):
    """V with the reward read as R[s', a], of the next state."""
    return _values_or_none(P, np.einsum("sat,ta->sa", P, R), gamma, pi, allowed)


def _most_likely(P, R, gamma, pi, allowed):
    """V of the deterministic policy of pi's most likely actions."""
    return _values_or_none(P, R, gamma, np.eye(pi.shape[1])[pi.argmax(axis=1)], allowed)


def mistakes(gamma: float) -> list[tuple[str, Callable]]:
    """``[(message, V of the mistake)]``: the known mistakes a wrong ``V`` is
    compared with, each ``V(P, R, gamma, pi, allowed)`` (None: not defined)."""

    def discounted(other):
        return lambda P, R, g, pi, ok: _values_or_none(P, R, other, pi, ok)

    out = [
        (f"it matches gamma = {other:g}: is gamma used?", discounted(other))
        for other in (0.9, 1.0, 0.99, 0.5, 0.0)
        if other != gamma
    ]
    out += [
        (
            "it is the value of pi's most likely action in each state: V_pi averages "
            "over pi's actions, sum_a pi(a|s) Q(s, a)",
            _most_likely,
        ),
        (
            "it solves the equations with P[s', a, s] for P[s, a, s']: P is "
            "transposed (P[s, a] is the distribution of the next state)",
            _transposed,
        ),
        (
            "it is V(s) = max_a Q(s, a) over pi's actions: that is an optimality "
            "equation; V_pi(s) = sum_a pi(a|s) Q(s, a)",
            _max_of_q,
        ),
        (
            "it reads the reward of the next state, R[s', a]: R[s, a] is the expected "
            "reward of taking a in s",
            _next_state_reward,
        ),
    ]
    return out


def _hint(V, P, R, gamma, pi, allowed, close) -> str:
    """What a wrong ``V`` matches, if it is a known mistake."""
    terminal = _mdp(P, R, gamma, allowed).terminal
    if gamma == 1 and terminal.any() and not close(V[terminal], 0.0):
        return ("a terminal state's V is not 0: with gamma = 1 the equations leave "
                "it free (I - P_pi is singular), so fix it to 0 and solve for the "
                "others")  # fmt: skip
    for message, wrong in mistakes(gamma):
        other = wrong(P, R, gamma, pi, allowed)
        if other is not None and np.all(np.isfinite(other)) and close(V, other):
            return message
    mdp = _mdp(P, R, gamma, allowed)
    W = np.zeros(len(R))
    for k in range(1, EARLY + 1):
        W = T_pi(mdp, pi, W)
        if close(V, W):
            return (
                f"it equals V_{k}, {k} sweeps from V = 0: stopped too early "
                "(sweep until the largest change is tiny, e.g. < 1e-10)"
            )
    return ""


def returned(f, case: Case):
    """``(V, Q)`` as float arrays from ``f``, or the message why not (a str)."""
    name, P, R, gamma, pi, allowed, _ = case
    call = f"{name}: policy_values(P, R, {gamma:g}, pi)"
    try:
        out = f(P, R, gamma, pi, what=call)
    except (SubmissionError, BadResult) as err:
        return str(err)
    if not isinstance(out, list | tuple) or len(out) != 2:
        kind = f"{len(out)} values" if isinstance(out, list | tuple) else "one value"
        return f"{call} returned {kind}, expected a pair (V, Q)"
    try:
        V, Q = (np.asarray(x, dtype=float) for x in out)
    except (TypeError, ValueError):
        return f"{call}: V and Q must be arrays of numbers"
    S, A = allowed.shape
    if V.shape != (S,):
        return f"{call}: V has shape {V.shape}, expected ({S},): one value per state"
    if Q.shape != (S, A):
        return (f"{call}: Q has shape {Q.shape}, expected ({S}, {A}): Q[s, a] for "
                "every state and action")  # fmt: skip
    if not np.isfinite(V).all() or not np.isfinite(Q[allowed]).all():
        return f"{call}: V or Q is not finite (V = {vector(V)})"
    return V, Q


def check_case(case: Case, V, Q, explain: bool = True) -> str:
    """``""`` if ``(V, Q)`` is right for ``case``, else the message."""
    name, P, R, gamma, pi, allowed, states = case
    V_pi, Q_pi = expected(P, R, gamma, pi, allowed)
    scale = TOLERANCE * (1 + np.abs(V_pi).max())

    def close(x, y):
        return bool(np.abs(np.asarray(x) - y).max() <= scale)

    label = (lambda s: s) if states is None else (lambda s: states[s])
    if not close(V, V_pi):
        worst = int(np.abs(V - V_pi).argmax())
        hint = _hint(V, P, R, gamma, pi, allowed, close) if explain else ""
        return (f"{name}: expected V = {vector(V_pi)}, got {vector(V)} (off by "
                f"{abs(V[worst] - V_pi[worst]):.2g} at state {label(worst)}, "
                f"tolerance {scale:.1g})" + (f": {hint}" if hint else ""))  # fmt: skip
    error = np.where(allowed, np.abs(Q - np.where(allowed, Q_pi, 0.0)), 0.0)
    if error.max() > scale:
        s, a = np.unravel_index(int(error.argmax()), error.shape)
        return (f"{name}: V is right, but expected Q[{label(s)}, {a}] = "
                f"{Q_pi[s, a]:.4f}, got {Q[s, a]:.4f}: Q(s, a) = R[s, a] + gamma "
                "sum_s' P[s, a, s'] V(s')")  # fmt: skip
    return ""


def advantage(case: Case, V, Q) -> str:
    """``""`` if ``sum_a pi(a|s) (Q(s, a) - V(s))`` is 0 in every state."""
    name, _, _, _, pi, allowed, states = case
    scale = TOLERANCE * (1 + np.abs(V).max())
    mean = (pi * np.where(pi > 0, Q - V[:, None], 0.0)).sum(axis=1)
    s = int(np.abs(mean).argmax())
    if abs(mean[s]) <= scale:
        return ""
    label = s if states is None else states[s]
    return (f"{name}: sum_a pi(a|s) (Q(s, a) - V(s)) = {mean[s]:.4g} at state "
            f"{label}: V must be the average of Q under pi, so the advantage "
            "averages to 0")  # fmt: skip


def criteria(f) -> Iterator[Outcome]:
    """*returns*, one criterion per group of :func:`cases`, then *advantage*."""
    groups = cases()
    results = {g: [(c, returned(f, c)) for c in rows] for g, rows in groups.items()}
    every = [(c, r) for rows in results.values() for c, r in rows]
    bad = [r for _, r in every if isinstance(r, str)]
    yield outcome("returns", bad, f"{len(every) - len(bad)} of {len(every)} cases "
                  "return (V, Q) with V (S,) and Q (S, A)")  # fmt: skip
    for group, rows in results.items():
        good = [(c, r) for c, r in rows if not isinstance(r, str)]
        failed = [m for m in (check_case(c, *r) for c, r in good) if m]
        failed += [f"{c[0]}: not checked, see returns" for c, r in rows
                   if isinstance(r, str)]  # fmt: skip
        yield outcome(group, failed, f"{len(rows) - len(failed)} of {len(rows)} cases "
                      "match rlnotes.mdp.dp.evaluate and q_from_v")  # fmt: skip
    good = [(c, r) for c, r in every if not isinstance(r, str)]
    if not good:
        yield Outcome("advantage", False, "not checked: no case returned (V, Q)")
        return
    failed = [m for m in (advantage(c, *r) for c, r in good) if m]
    yield outcome("advantage", failed, f"{len(good) - len(failed)} of {len(good)} "
                  "answers: sum_a pi(a|s) A(s, a) = 0 in every state")  # fmt: skip


_N = {k: len(v) for k, v in cases().items()}
_GAMMAS = [g for *_, g in DISCOUNTED]
_GAMMAS = f"{min(_GAMMAS):g} to {max(_GAMMAS):g}"
_SIZES = sorted({S for S, *_ in DISCOUNTED + UNDISCOUNTED})
_SIZES = f"{_SIZES[0]} to {_SIZES[-1]} states"
_N_STUDENT = _N["student MDP"]
_STUDENT = ", ".join(f"{g:g}" for g in STUDENT_GAMMAS)

CONTRACT = f"""\
the contract (chapter 3, project policy-values: V_pi and Q_pi of a policy):
  Your file defines policy_values(P, R, gamma, pi) and returns (V, Q): V an
  array (S,) with V_pi(s), Q an array (S, A) with Q_pi(s, a), the solution of
  V(s) = sum_a pi(a|s) Q(s, a), Q(s, a) = R[s, a] + gamma sum_s' P[s, a, s'] V(s').
  - P: a numpy float array (S, A, S), P[s, a, s'] the probability of s -> s'
    under action a; R: (S, A), R[s, a] the expected reward of taking a in s;
    gamma: a float from 0.5 to 1; pi: (S, A), pi[s, a] = pi(a|s), rows sum to 1.
  - In Silver's student MDP an action not available in s has P[s, a] = 0 (a
    zero row), R[s, a] = 0 and pi[s, a] = 0; its Q[s, a] is not graded.
  - With gamma = 1 the MDP has terminal states (P[s, a, s] = 1 and R[s, a] = 0
    for every action; value 0) and pi reaches one from every state with
    probability 1, so V_pi is finite and unique. With gamma < 1 there may be none.
  - Any method passes: a linear solve, or sweeps run until they settle.

criteria (each case: every V(s) and graded Q(s, a) within {TOLERANCE:g} * (1 + max |V|)
of rlnotes.mdp.dp.evaluate and rlnotes.q_from_v; a FAIL names the case, the
expected and the returned values, and the mistake it matches):
  API           policy_values(P, R, gamma, pi) is defined
  returns       every case returns a pair (V, Q) of shapes (S,) and (S, A)
  student MDP   chapter 3's uniform random policy, gamma {_STUDENT}, and the
                policy Study, Study, Study, Quit, Sleep, gamma 1 ({_N_STUDENT} cases)
  gamma < 1     {_N["gamma < 1"]} random MDPs of {_SIZES}, stochastic
                policies, gamma {_GAMMAS}
  gamma = 1     {_N["gamma = 1"]} random MDPs with terminal states, stochastic policies
  advantage     your own answers: sum_a pi(a|s) (Q(s, a) - V(s)) = 0 in every
                state, within the tolerance
  own code      the file does not use rlnotes (the package evaluates policies)
  The random cases are the grader's own (seeded); a FAIL prints the case.
"""

PROJECT = Project(
    name="policy-values",
    title="chapter 3: the values of a policy",
    function="policy_values",
    params=("P", "R", "gamma", "pi"),
    keywords=(),
    criteria=criteria,
    header=(
        f"{sum(_N.values())} hidden cases; tolerance {TOLERANCE:g} * (1 + max |V|)",
    ),  # fmt: skip
    contract=CONTRACT,
)
