"""Reading a gymnasium toy-text env's table ``P[s][a] = [(p, s', r, terminated)]``.

:func:`read_table` turns the table into the arrays of a model; ``MDP.from_gymnasium``
(:mod:`rlnotes.mdp.models`) builds the MDP from them. Nothing here imports gymnasium:
the table is read from any object that has one.
"""

from __future__ import annotations

from numbers import Integral, Real

import numpy as np

from .. import _checks
from ._storage import CSR, graph, reachable


def read_table(env) -> tuple[CSR, np.ndarray, np.ndarray]:
    """The model of a gymnasium toy-text env, read from ``env.unwrapped.P``: its
    ``(S*A, S)`` transitions as CSR arrays, ``R[s, a]`` and the terminal mask.

    Works for any env whose table is ``P[s][a] = [(p, s', r, terminated), ...]``
    (FrozenLake, CliffWalking, Taxi). A state entered with ``terminated=True``
    becomes terminal here: the episode ends there, so its own rows of the table
    are never used, and we replace them by a zero-reward self-loop. So do the
    states that can be occupied only after an episode has ended, never from the
    start states (``initial_state_distrib``): Taxi's passenger-at-destination
    states.
    """
    base = getattr(env, "unwrapped", env)
    table = getattr(base, "P", None)
    if not isinstance(table, dict):
        raise TypeError(
            "env.unwrapped.P must be the toy-text table P[s][a] = "
            f"[(p, s', r, terminated), ...]; {type(base).__name__} has none"
        )
    try:
        S, A = int(env.observation_space.n), int(env.action_space.n)
    except AttributeError:
        raise TypeError(
            "the env needs Discrete observation and action spaces"
        ) from None
    R = np.zeros((S, A))
    rows = []  # per (s, a): {s': P[s, a, s']}, summed in the table's order
    ends = np.zeros(S, dtype=bool)  # entered with terminated=True
    edges = []  # (s, s') with probability > 0 ...
    steps = []  # ... and the episode goes on
    for s in range(S):
        for a in range(A):
            row = {}
            for p, s1, r, done in _outcomes(table, s, a, S):
                row[s1] = row.get(s1, 0.0) + p
                R[s, a] += p * r
                if p > 0:
                    edges.append((s, s1))
                    if not done:
                        steps.append((s, s1))
                    ends[s1] |= bool(done)
            rows.append(row)
    start = getattr(base, "initial_state_distrib", None)
    if start is None:
        start = ~ends
    else:
        name = "env.unwrapped.initial_state_distrib"
        start = _checks.real_array(name, start, (S,)) > 0
    steps = [(s, s1) for s, s1 in steps if not ends[s]]
    live = reachable(graph(steps, S), start)
    for s in np.flatnonzero(live & ~ends):
        for a in range(A):
            for p, s1, _, done in table[s][a]:
                if p > 0 and ends[s1] and not done:
                    raise ValueError(
                        f"state {s1} ends the episode on some transitions but not "
                        f"on (s={s}, a={a}); a terminal state cannot model that"
                    )
    terminal = ends | (reachable(graph(edges, S), ends) & ~live)
    for s in np.flatnonzero(terminal):
        for a in range(A):
            rows[s * A + a] = {int(s): 1.0}
        R[s] = 0.0
    counts = np.array([len(row) for row in rows])
    indptr = np.zeros(S * A + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    indices = np.array([s1 for row in rows for s1 in sorted(row)], dtype=np.int64)
    data = np.array([row[s1] for row in rows for s1 in sorted(row)], dtype=float)
    csr = CSR.build(indptr, indices, data, (S * A, S))
    return csr, R, terminal


def _outcomes(table, s: int, a: int, S: int) -> list:
    """The checked list ``table[s][a]`` of a toy-text env."""
    try:
        outcomes = list(table[s][a])
    except (KeyError, IndexError, TypeError):
        raise ValueError(f"env.unwrapped.P has no entry P[{s}][{a}]") from None
    where = f"env.unwrapped.P[{s}][{a}]"
    for outcome in outcomes:
        if not isinstance(outcome, tuple | list) or len(outcome) != 4:
            raise ValueError(
                f"{where} has {outcome!r}; expected tuples (p, s', r, terminated)"
            )
        p, s1, r, _ = outcome
        for name, x in (("probability p", p), ("reward r", r)):
            if _checks.not_a_number(x) or not isinstance(x, Real) or not np.isfinite(x):
                raise TypeError(
                    f"{where} has {outcome!r}; its {name} must be a finite real "
                    f"number, got {x!r}"
                )
        if (
            isinstance(s1, bool | np.bool_)
            or not isinstance(s1, Integral)
            or not 0 <= s1 < S
        ):
            raise ValueError(
                f"{where} has {outcome!r}; expected tuples "
                f"(p, s', r, terminated) with 0 <= s' < {S}"
            )
    return outcomes
