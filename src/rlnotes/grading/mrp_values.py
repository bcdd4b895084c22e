"""Chapter 2's graded project: the values of a Markov reward process.

The student writes ``mrp_values(P, R, gamma)``: ``P`` a row-stochastic numpy array
``(S, S)``, ``R`` an array ``(S,)`` (the expected reward on leaving each state),
``gamma`` a float in ``[0, 1]``; it returns ``V`` (an array or list of ``S``
numbers) solving ``V = R + gamma P V``. With ``gamma = 1`` the grader only asks
for MRPs in which every state reaches a zero-reward absorbing state, whose value
is 0. Any correct method passes: a linear solve, or sweeps run until they settle.

The hidden cases (:func:`cases`): the lecture's student MRP (gamma 0.5, 0.9, 1),
random dense MRPs of 1 to 50 states with gamma in ``[0, 1)``, random MRPs with
zero-reward absorbing states and gamma 1. Each answer is compared with
``rlnotes.MRP(P, R, gamma).values()``: every entry within :data:`TOLERANCE`
``* (1 + max_s |V(s)|)``. A failure names the case, the expected and the
returned ``V``, and what the returned ``V`` matches if it is a known mistake
(P transposed, another gamma, R left out, an early iterate).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator

import numpy as np

from ..envs import examples
from ..mdp.models import MRP
from .functions import Function, Outcome, Project, answer_vector, vector

__all__ = ["CONTRACT", "PROJECT", "TOLERANCE", "cases"]

#: Relative tolerance: max_s |V(s) - V*(s)| <= TOLERANCE * (1 + max_s |V*(s)|).
TOLERANCE = 1e-5
#: Discounts of the student MRP's cases.
STUDENT_GAMMAS = (0.5, 0.9, 1.0)
#: (states, gamma) of the random cases with gamma < 1.
DISCOUNTED = ((1, 0.9), (2, 0.0), (3, 0.5), (5, 0.9), (8, 0.3), (10, 0.99),
              (20, 0.75), (50, 0.95))  # fmt: skip
#: (states, absorbing states) of the random cases with gamma = 1.
UNDISCOUNTED = ((3, 1), (6, 2), (12, 3), (30, 5))
#: Sweeps from V = 0 that a returned V is compared with, to name an early stop.
EARLY = 2000


def _random_mrp(rng, S: int, absorbing: int = 0):
    """Dense random rows (some entries 0); the last ``absorbing`` states absorb."""
    P = rng.dirichlet(np.ones(S), size=S) * (rng.random((S, S)) < 0.7)
    P[np.arange(S), rng.integers(S, size=S)] += 0.05  # no row is all zero
    if absorbing:
        P[:, S - absorbing :] += 0.1  # every state reaches an absorbing one
    P /= P.sum(axis=1, keepdims=True)
    R = np.round(rng.normal(scale=2.0, size=S), 3)
    if absorbing:
        P[S - absorbing :] = np.eye(S)[S - absorbing :]
        R[S - absorbing :] = 0.0
    return P, R


def cases(seed: int = 2) -> dict[str, list[tuple]]:
    """The hidden cases by criterion: ``{criterion: [(name, P, R, gamma, states)]}``.

    ``states`` are the labels of the states (``None``: their indices).
    """
    rng = np.random.default_rng(seed)
    out = {"student MRP": [], "gamma < 1": [], "gamma = 1": []}
    for gamma in STUDENT_GAMMAS:
        mrp = examples.student_mrp(gamma)
        name = f"student MRP, gamma={gamma:g}"
        out["student MRP"].append((name, mrp.P, mrp.R, gamma, mrp.states))
    for i, (S, gamma) in enumerate(DISCOUNTED):
        P, R = _random_mrp(rng, S)
        name = f"random case {i + 1} ({S} states, gamma={gamma:g})"
        out["gamma < 1"].append((name, P, R, gamma, None))
    for i, (S, k) in enumerate(UNDISCOUNTED):
        P, R = _random_mrp(rng, S, k)
        name = f"absorbing case {i + 1} ({S} states, the last {k} absorbing, gamma=1)"
        out["gamma = 1"].append((name, P, R, 1.0, None))
    return out


def _solve(P, R, gamma):
    try:
        return MRP(P, R, gamma).values()
    except (ValueError, np.linalg.LinAlgError):
        return None


def _hint(got, P, R, gamma, close) -> str:
    """What a wrong ``got`` matches, if it is a known mistake."""
    if close(got, np.zeros_like(R)) and np.any(R):
        return "V = 0: is R used?"
    if gamma > 0 and close(got, R):
        return "V = R: the discounted future (gamma P V) is missing"
    S = len(R)
    if S > 1:
        try:
            A = np.eye(S) - gamma * P.T
            if close(got, np.linalg.solve(A, R)):
                return (
                    "it solves V = R + gamma P^T V: P is transposed (P[s, s'] is "
                    "the probability of s -> s', rows sum to 1)"
                )
        except np.linalg.LinAlgError:
            pass
    for other in (0.0, 0.5, 0.9, 0.99, 1.0):
        if other != gamma:
            V = _solve(P, R, other)
            if V is not None and close(got, V):
                return f"it matches gamma = {other:g}: is gamma used?"
    V = np.zeros(S)
    for k in range(1, EARLY + 1):
        V = R + gamma * P @ V
        if close(got, V):
            return (f"it equals V_{k}, {k} sweeps from V = 0: stopped too early "
                    "(stop when the largest change is tiny, e.g. < 1e-10)")  # fmt: skip
    return ""


def _check(f: Function, name, P, R, gamma, states) -> str:
    """``""`` if ``f`` gets this case right, else the message."""
    expected = MRP(P, R, gamma).values()
    scale = TOLERANCE * (1 + np.abs(expected).max())
    what = f"{name}: mrp_values(P, R, {gamma:g})"
    got, why = answer_vector(f, P, R, gamma, n=len(R), what=what)
    if got is None:
        return why

    def close(x, y):
        return bool(np.abs(np.asarray(x) - y).max() <= scale)

    if close(got, expected):
        return ""
    error = np.abs(got - expected)
    worst = int(error.argmax())
    label = worst if states is None else states[worst]
    hint = _hint(got, P, R, gamma, close)
    return (
        f"{name}: expected V = {vector(expected)}, got {vector(got)} (off by "
        f"{error[worst]:.2g} at state {label}, tolerance {scale:.1g})"
        + (f": {hint}" if hint else "")
    )


def criteria(f: Function) -> Iterator[Outcome]:
    """One criterion per group of :func:`cases`: all its cases must match."""
    for group, rows in cases().items():
        failed = [m for m in (_check(f, *row) for row in rows) if m]
        passed = len(rows) - len(failed)
        yield Outcome(
            group,
            not failed,
            f"{passed} of {len(rows)} cases match rlnotes.MRP(P, R, gamma).values()",
            tuple(failed[:3])
            + (
                (f"... and {len(failed) - 3} more",) if len(failed) > 3 else ()
            ),  # fmt: skip
        )


_N = {k: len(v) for k, v in cases().items()}
_STUDENT = ", ".join(f"{g:g}" for g in STUDENT_GAMMAS)
_GAMMAS = "{:g} to {:g}".format(
    *sorted(g for _, g in DISCOUNTED)[:: len(DISCOUNTED) - 1]
)
_SIZES = sorted({S for S, _ in itertools.chain(DISCOUNTED, UNDISCOUNTED)})
_SIZES = f"{_SIZES[0]} to {_SIZES[-1]} states"

CONTRACT = f"""\
the contract (chapter 2, project mrp-values):
  Your file defines mrp_values(P, R, gamma) and returns V, the values of the
  MRP: one number per state (a numpy array or a list), V = R + gamma P V.
  - P is a numpy float array (S, S), row-stochastic: P[s, s1] is the probability
    of s -> s1. R is an array (S,): R[s] the expected reward on leaving s.
    gamma is a float in [0, 1].
  - With gamma = 1 every state reaches an absorbing state with reward 0 (its
    value is 0), so V is finite and unique.
  - Any method passes: a linear solve, or Bellman sweeps run until they settle.
    Keep experiments under `if __name__ == "__main__":`.

criteria (each case: every V(s) within {TOLERANCE:g} * (1 + max |V*|) of
rlnotes.MRP(P, R, gamma).values(); a FAIL names the case, the expected and the
returned V):
  API           mrp_values(P, R, gamma) is defined
  student MRP   the lecture's student MRP, gamma {_STUDENT} ({_N["student MRP"]} cases)
  gamma < 1     {_N["gamma < 1"]} random dense MRPs of {_SIZES}, gamma {_GAMMAS}
  gamma = 1     {_N["gamma = 1"]} random MRPs with zero-reward absorbing states
  own code      the file does not use rlnotes (the package solves MRPs for you)
  The random cases are the grader's own (seeded); a FAIL prints the case.
"""

PROJECT = Project(
    name="mrp-values",
    title="chapter 2: the values of an MRP",
    function="mrp_values",
    params=("P", "R", "gamma"),
    keywords=(),
    criteria=criteria,
    header=(
        f"{sum(_N.values())} hidden cases; tolerance {TOLERANCE:g} * (1 + max |V|)",
    ),  # fmt: skip
    contract=CONTRACT,
)
