"""Malformed input across rlnotes' public API: is each one refused with a clear message?

A catalogue of bad calls (wrong shapes, non-stochastic rows, negative entries, NaN
and inf, strings, bools, complex numbers, gamma outside [0, 1], unknown states, bad
sparse input, bad gymnasium tables, bad step sizes, schedules, grid maps, envs...).
Each case is a call and the words its error message must contain (the argument it is
about, as a whole word). A case counts as *refused* when the call raises
``ValueError`` or ``TypeError`` whose message names one of those words (for the two
call-order cases, ``step`` before ``reset``, a ``RuntimeError`` saying so); otherwise it is *accepted*
(returned without error: the input was taken silently), *unclear* (another
exception, or a message that does not name the problem) or *hung* (still running
after ``--limit`` seconds, default 10).

It prints the count and lists every case that was not refused. Run against an older
checkout with ``PYTHONPATH=<checkout>/src``: a case whose function does not exist
there is *unavailable* (not counted). ``tests/test_badinput.py`` runs it so that the
count stays true.

Usage::

    python scripts/badinput.py [--limit 10] [--verbose]
"""

# ruff: noqa: E501  (a catalogue: one case per call, names and calls kept whole)
from __future__ import annotations

import argparse
import re
import signal
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass
class Case:
    group: str
    name: str
    call: Callable
    words: tuple[str, ...]
    errors: tuple[type, ...] = (ValueError, TypeError)


CASES: list[Case] = []


def add(group: str, name: str, call: Callable, *words: str, errors=None) -> None:
    CASES.append(Case(group, name, call, words, errors or (ValueError, TypeError)))


# --- fixtures: small good models, built inside the calls -------------------------


def rl():
    import rlnotes

    return rlnotes


P2 = [[0.5, 0.5], [0.0, 1.0]]
R2 = [1.0, 0.0]


def mdp2(gamma=0.9):
    """Two states, two actions; state 1 terminal."""
    P = np.zeros((2, 2, 2))
    P[0, 0] = [0.5, 0.5]
    P[0, 1] = [0.0, 1.0]
    P[1, :, 1] = 1.0
    R = np.array([[1.0, 0.0], [0.0, 0.0]])
    return rl().MDP(P, R, gamma, terminal=np.array([False, True]))


def P_mdp():
    return mdp2().P.copy()


def R_mdp():
    return np.array(mdp2().R)


def env2():
    from rlnotes.envs import MDPEnv

    return MDPEnv(mdp2())


def agent(cls="QLearningAgent", **kw):
    from rlnotes import agents

    args = {"lr": 0.5, "discount": 0.9, "n_actions": 2, "epsilon": 0.1, "seed": 0}
    args.update(kw)
    return getattr(agents, cls)(args.pop("lr"), args.pop("discount"), **args)


def sparse(M):
    import scipy.sparse as sp

    return sp.csr_array(np.asarray(M, dtype=float))


# --- MarkovChain -----------------------------------------------------------------

G = "MarkovChain"
bad_P = {
    "1-d P": ([0.5, 0.5], ("P",)),
    "3-d P": ([[[1.0]]], ("P",)),
    "non-square P": ([[0.5, 0.5]], ("P", "square")),
    "empty P": ([], ("P",)),
    "row sums to 0.9": ([[0.5, 0.4], [0.0, 1.0]], ("P", "sums")),
    "row sums to 1.1": ([[0.6, 0.5], [0.0, 1.0]], ("P", "sums")),
    "negative entry": ([[1.5, -0.5], [0.0, 1.0]], ("P", "negative")),
    "NaN entry": ([[np.nan, 1.0], [0.0, 1.0]], ("P", "NaN")),
    "inf entry": ([[np.inf, 0.0], [0.0, 1.0]], ("P", "infinite")),
    "numeric strings": ([["1", "0"], ["0", "1"]], ("P", "string")),
    "non-numeric strings": ([["a", "b"], ["c", "d"]], ("P", "string")),
    "bool array": (np.eye(2, dtype=bool), ("P", "bool")),
    "bool nested list": ([[True, False], [False, True]], ("P", "bool")),
    "complex array": (np.eye(2) + 0j, ("P", "complex")),
    "complex entry in a list": ([[1 + 1j, 0], [0, 1]], ("P", "complex")),
    "ragged rows": ([[1.0], [0.0, 1.0]], ("P",)),
    "None": (None, ("P",)),
    "a string": ("identity", ("P", "string")),
    "object array with None": (np.array([[None, 1.0], [0.0, 1.0]], dtype=object), ("P",)),
    "dict": ({0: [1.0]}, ("P",)),
}  # fmt: skip
for name, (value, words) in bad_P.items():
    add(G, f"P: {name}", lambda v=value: rl().MarkovChain(v), *words)

add(G, "states: too few labels", lambda: rl().MarkovChain(P2, states=["a"]), "states")
add(
    G,
    "states: repeated labels",
    lambda: rl().MarkovChain(P2, states=["a", "a"]),
    "states",
    "distinct",
)  # noqa: E501
add(G, "states: a string", lambda: rl().MarkovChain(P2, states="ab"), "states")
add(
    G,
    "states: unhashable label",
    lambda: rl().MarkovChain(P2, states=[[0], [1]]),
    "states",
    "hashable",
)  # noqa: E501
add(G, "states: an int", lambda: rl().MarkovChain(P2, states=2), "states")
add(
    G,
    "sparse P: wrong shape",
    lambda: rl().MarkovChain(sparse([[1.0, 0, 0]])),
    "P",
    "shape",
)  # noqa: E501
add(
    G,
    "sparse P: row sums to 0.5",
    lambda: rl().MarkovChain(sparse([[0.5, 0], [0, 1]])),
    "P",
    "sums",
)  # noqa: E501
add(
    G,
    "sparse P: negative entry",
    lambda: rl().MarkovChain(sparse([[1.5, -0.5], [0, 1]])),
    "P",
    "negative",
)  # noqa: E501
add(
    G,
    "sparse P: NaN entry",
    lambda: rl().MarkovChain(sparse([[np.nan, 1], [0, 1]])),
    "P",
    "NaN",
)  # noqa: E501
add(
    G,
    "sparse P: complex data",
    lambda: rl().MarkovChain(sparse(np.eye(2)).astype(complex)),
    "P",
    "complex",
)  # noqa: E501
add(
    G,
    "sparse P: bool data",
    lambda: rl().MarkovChain(sparse(np.eye(2)).astype(bool)),
    "P",
    "bool",
)  # noqa: E501


def chain():
    return rl().MarkovChain(P2, states=["a", "b"])


add(G, "sample: unknown start", lambda: chain().sample("z", 3), "state", "z")
add(G, "sample: negative steps", lambda: chain().sample("a", -1), "steps")
add(G, "sample: float steps", lambda: chain().sample("a", 2.5), "steps")
add(G, "sample: bool steps", lambda: chain().sample("a", True), "steps")
add(G, "sample: string steps", lambda: chain().sample("a", "3"), "steps")
add(G, "distribution: negative k", lambda: chain().distribution(-1, "a"), "k")
add(
    G,
    "distribution: start vector of wrong length",
    lambda: chain().distribution(1, [1.0]),
    "start",
)  # noqa: E501
add(
    G,
    "distribution: start vector sums to 2",
    lambda: chain().distribution(1, [1.0, 1.0]),
    "start",
    "sums",
)  # noqa: E501
add(
    G,
    "distribution: negative start vector",
    lambda: chain().distribution(1, [1.5, -0.5]),
    "start",
    "negative",
)  # noqa: E501
add(
    G,
    "distribution: unknown start state",
    lambda: chain().distribution(1, "z"),
    "state",
    "z",
)  # noqa: E501
add(G, "index: unknown state", lambda: chain().index("z"), "state", "z")

# --- MRP ---------------------------------------------------------------------------

G = "MRP"
add(G, "R: wrong length", lambda: rl().MRP(P2, [1.0], 0.9), "R")
add(G, "R: 2-d", lambda: rl().MRP(P2, [[1.0, 0.0]], 0.9), "R")
add(G, "R: NaN", lambda: rl().MRP(P2, [np.nan, 0.0], 0.9), "R", "NaN")
add(G, "R: inf", lambda: rl().MRP(P2, [np.inf, 0.0], 0.9), "R", "infinite")
add(G, "R: strings", lambda: rl().MRP(P2, ["1", "0"], 0.9), "R", "string")
add(G, "R: bools", lambda: rl().MRP(P2, [True, False], 0.9), "R", "bool")
add(G, "R: complex", lambda: rl().MRP(P2, [1j, 0.0], 0.9), "R", "complex")
add(G, "R: None", lambda: rl().MRP(P2, None, 0.9), "R")
add(
    G,
    "P: row sums to 0.9",
    lambda: rl().MRP([[0.5, 0.4], [0, 1]], R2, 0.9),
    "P",
    "sums",
)  # noqa: E501
add(G, "P: negative", lambda: rl().MRP([[1.5, -0.5], [0, 1]], R2, 0.9), "P", "negative")
for value, words in [
    (1.5, ("gamma",)),
    (-0.1, ("gamma",)),
    (np.nan, ("gamma",)),
    (np.inf, ("gamma",)),
    ("0.9", ("gamma",)),
    (True, ("gamma",)),
    (0.9 + 0j, ("gamma",)),
    (None, ("gamma",)),
    ([0.9], ("gamma",)),
]:
    add(G, f"gamma = {value!r}", lambda v=value: rl().MRP(P2, R2, v), *words)


def mrp(gamma=0.9):
    return rl().MRP(P2, R2, gamma)


add(G, "values: unknown method", lambda: mrp().values(method="magic"), "method")
add(G, "values: theta = 0", lambda: mrp().values(method="iterate", theta=0.0), "theta")
add(
    G,
    "values: negative theta",
    lambda: mrp().values(method="iterate", theta=-1.0),
    "theta",
)  # noqa: E501
add(
    G,
    "values: string theta",
    lambda: mrp().values(method="iterate", theta="1e-6"),
    "theta",
)  # noqa: E501
add(
    G,
    "values: negative max_sweeps",
    lambda: mrp().values(method="iterate", max_sweeps=-1),
    "max_sweeps",
)  # noqa: E501
add(
    G,
    "values: float max_sweeps",
    lambda: mrp().values(method="iterate", max_sweeps=2.5),
    "max_sweeps",
)  # noqa: E501
add(
    G,
    "values: gamma=1, reward loop (infinite value)",
    lambda: rl().MRP([[1.0]], [1.0], 1.0).values(),
    "gamma",
)  # noqa: E501
add(
    G,
    "values iterate: gamma=1, reward loop",
    lambda: rl().MRP([[1.0]], [1.0], 1.0).values(method="iterate"),
    "gamma",
)  # noqa: E501
add(G, "backup: V of wrong length", lambda: mrp().backup([0.0]), "V")
add(G, "backup: V with NaN", lambda: mrp().backup([np.nan, 0.0]), "V", "NaN")
add(G, "backup: V strings", lambda: mrp().backup(["0", "0"]), "V", "string")

# --- MDP ---------------------------------------------------------------------------

G = "MDP"


def _P(edit):
    P = P_mdp()
    edit(P)
    return P


add(G, "P: 2-d", lambda: rl().MDP(np.eye(2), R_mdp(), 0.9), "P")
add(
    G,
    "P: (S, A, S') with S' != S",
    lambda: rl().MDP(np.ones((2, 2, 3)) / 3, R_mdp(), 0.9),
    "P",
)  # noqa: E501
add(
    G,
    "P: row sums to 0.5",
    lambda: rl().MDP(_P(lambda P: P.__setitem__((0, 0), [0.25, 0.25])), R_mdp(), 0.9),
    "P",
    "sums",
)  # noqa: E501
add(
    G,
    "P: negative entry",
    lambda: rl().MDP(_P(lambda P: P.__setitem__((0, 0), [1.5, -0.5])), R_mdp(), 0.9),
    "P",
    "negative",
)  # noqa: E501
add(
    G,
    "P: NaN entry",
    lambda: rl().MDP(_P(lambda P: P.__setitem__((0, 0, 0), np.nan)), R_mdp(), 0.9),
    "P",
    "NaN",
)  # noqa: E501
add(G, "P: strings", lambda: rl().MDP(P_mdp().astype(str), R_mdp(), 0.9), "P", "string")  # noqa: E501
add(G, "P: bools", lambda: rl().MDP(P_mdp().astype(bool), R_mdp(), 0.9), "P", "bool")
add(
    G,
    "P: complex",
    lambda: rl().MDP(P_mdp().astype(complex), R_mdp(), 0.9),
    "P",
    "complex",
)  # noqa: E501
add(G, "R: wrong shape (S,)", lambda: rl().MDP(P_mdp(), [1.0, 0.0], 0.9), "R")
add(G, "R: wrong shape (A, S)", lambda: rl().MDP(P_mdp(), np.zeros((3, 2)), 0.9), "R")
add(G, "R: NaN", lambda: rl().MDP(P_mdp(), [[np.nan, 0], [0, 0]], 0.9), "R", "NaN")
add(
    G,
    "R: strings",
    lambda: rl().MDP(P_mdp(), [["1", "0"], ["0", "0"]], 0.9),
    "R",
    "string",
)  # noqa: E501
add(
    G,
    "R: bools",
    lambda: rl().MDP(P_mdp(), np.zeros((2, 2), dtype=bool), 0.9),
    "R",
    "bool",
)  # noqa: E501
add(
    G,
    "R: complex",
    lambda: rl().MDP(P_mdp(), np.zeros((2, 2)) + 0j, 0.9),
    "R",
    "complex",
)  # noqa: E501
add(G, "gamma = 2", lambda: rl().MDP(P_mdp(), R_mdp(), 2.0), "gamma")
add(G, "gamma = -1", lambda: rl().MDP(P_mdp(), R_mdp(), -1.0), "gamma")
add(G, "gamma = '0.9'", lambda: rl().MDP(P_mdp(), R_mdp(), "0.9"), "gamma")
add(G, "gamma = True", lambda: rl().MDP(P_mdp(), R_mdp(), True), "gamma")
add(G, "gamma = NaN", lambda: rl().MDP(P_mdp(), R_mdp(), np.nan), "gamma")
add(
    G,
    "actions: wrong count",
    lambda: rl().MDP(P_mdp(), R_mdp(), 0.9, actions=["x"]),
    "actions",
)  # noqa: E501
add(
    G,
    "actions: repeated",
    lambda: rl().MDP(P_mdp(), R_mdp(), 0.9, actions=["x", "x"]),
    "actions",
    "distinct",
)  # noqa: E501
add(
    G,
    "states: wrong count",
    lambda: rl().MDP(P_mdp(), R_mdp(), 0.9, states=[0, 1, 2]),
    "states",
)  # noqa: E501
add(
    G,
    "terminal: ints, not bools",
    lambda: rl().MDP(P_mdp(), R_mdp(), 0.9, terminal=[0, 1]),
    "terminal",
)  # noqa: E501
add(
    G,
    "terminal: wrong shape",
    lambda: rl().MDP(P_mdp(), R_mdp(), 0.9, terminal=[True]),
    "terminal",
)  # noqa: E501
add(
    G,
    "terminal: not absorbing",
    lambda: rl().MDP(P_mdp(), R_mdp(), 0.9, terminal=[True, True]),
    "terminal",
)  # noqa: E501
add(
    G,
    "terminal: non-zero reward",
    lambda: rl().MDP(P_mdp(), [[1, 0], [0, 1]], 0.9, terminal=[False, True]),
    "terminal",
)  # noqa: E501
add(
    G,
    "allowed: ints",
    lambda: rl().MDP(P_mdp(), R_mdp(), 0.9, allowed=np.ones((2, 2), dtype=int)),
    "allowed",
)  # noqa: E501
add(
    G,
    "allowed: wrong shape",
    lambda: rl().MDP(P_mdp(), R_mdp(), 0.9, allowed=[True, True]),
    "allowed",
)  # noqa: E501
add(
    G,
    "allowed: forbidden action has a row",
    lambda: rl().MDP(P_mdp(), R_mdp(), 0.9, allowed=[[True, False], [True, True]]),
    "allowed",
)  # noqa: E501
add(
    G,
    "allowed: a state with no action",
    lambda: rl().MDP(
        _P(lambda P: P.__setitem__((0,), 0.0)),
        np.zeros((2, 2)),
        0.9,
        allowed=[[False, False], [True, True]],
    ),
    "action",
)  # noqa: E501
add(
    G,
    "sparse P: rows not a multiple of S",
    lambda: rl().MDP(sparse(np.ones((3, 2)) / 2), R_mdp(), 0.9),
    "P",
)
add(
    G,
    "sparse P: row sums to 0.5",
    lambda: rl().MDP(sparse(P_mdp().reshape(4, 2) / 2), R_mdp(), 0.9),
    "P",
    "sums",
)  # noqa: E501
add(
    G,
    "sparse P: NaN",
    lambda: rl().MDP(
        sparse(_P(lambda P: P.__setitem__((0, 0, 0), np.nan)).reshape(4, 2)),
        R_mdp(),
        0.9,
    ),
    "P",
    "NaN",
)  # noqa: E501
add(
    G,
    "sparse P: complex",
    lambda: rl().MDP(sparse(P_mdp().reshape(4, 2)).astype(complex), R_mdp(), 0.9),
    "P",
    "complex",
)  # noqa: E501
add(
    G,
    "sparse P list: different shapes",
    lambda: rl().MDP([sparse(np.eye(2)), sparse(np.eye(3))], R_mdp(), 0.9),
    "P",
)  # noqa: E501
add(
    G,
    "action_index: unknown action",
    lambda: mdp2().action_index("jump"),
    "action",
    "jump",
)  # noqa: E501
add(G, "index: unknown state", lambda: mdp2().index(7), "state", "7")
add(G, "mrp: policy of wrong shape", lambda: mdp2().mrp(np.ones((2, 3)) / 3), "polic*")
add(
    G,
    "mrp: policy rows not summing to 1",
    lambda: mdp2().mrp(np.ones((2, 2))),
    "polic*",
    "sums",
)  # noqa: E501
add(
    G,
    "mrp: negative policy",
    lambda: mdp2().mrp([[1.5, -0.5], [0.5, 0.5]]),
    "polic*",
    "negative",
)  # noqa: E501
add(
    G,
    "mrp: policy with NaN",
    lambda: mdp2().mrp([[np.nan, 1], [0.5, 0.5]]),
    "polic*",
    "NaN",
)  # noqa: E501
add(
    G,
    "mrp: policy strings",
    lambda: mdp2().mrp([["1", "0"], ["1", "0"]]),
    "polic*",
    "string",
)  # noqa: E501
add(G, "q_from_v: V of wrong length", lambda: rl().q_from_v(mdp2(), [0.0]), "V")
add(G, "q_from_v: V NaN", lambda: rl().q_from_v(mdp2(), [np.nan, 0.0]), "V", "NaN")
add(G, "q_from_v: not an MDP", lambda: rl().q_from_v(mrp(), [0.0, 0.0]), "MDP")


# --- MDP.from_gymnasium --------------------------------------------------------------

G = "from_gymnasium"


class FakeEnv:
    """A toy-text-like env with a given table."""

    def __init__(self, table, S=2, A=1):
        import gymnasium

        self.P = table
        self.observation_space = gymnasium.spaces.Discrete(S)
        self.action_space = gymnasium.spaces.Discrete(A)
        self.unwrapped = self


def good_table():
    return {0: {0: [(1.0, 1, 1.0, True)]}, 1: {0: [(1.0, 1, 0.0, True)]}}


def table_with(entry):
    t = good_table()
    t[0][0] = entry
    return t


def from_gym(table, **kw):
    return rl().MDP.from_gymnasium(FakeEnv(table, **kw), 0.9)


add(G, "no P table", lambda: rl().MDP.from_gymnasium(object(), 0.9), "P")
add(
    G,
    "P is a list",
    lambda: rl().MDP.from_gymnasium(FakeEnv([[(1.0, 0, 0.0, True)]]), 0.9),
    "P",
)  # noqa: E501
add(
    G,
    "non-numeric probability",
    lambda: from_gym(table_with([("one", 1, 1.0, True)])),
    "P[0][0]",
)  # noqa: E501
add(
    G,
    "non-numeric reward",
    lambda: from_gym(table_with([(1.0, 1, "one", True)])),
    "P[0][0]",
)  # noqa: E501
add(
    G,
    "NaN probability",
    lambda: from_gym(table_with([(np.nan, 1, 1.0, True)])),
    "P[0][0]",
)  # noqa: E501
add(
    G,
    "probabilities sum to 0.5",
    lambda: from_gym(table_with([(0.5, 1, 1.0, True)])),
    "P",
)  # noqa: E501
add(
    G,
    "negative probability",
    lambda: from_gym(table_with([(-1.0, 1, 1.0, True), (2.0, 0, 0.0, False)])),
    "P",
)  # noqa: E501
add(
    G,
    "next state out of range",
    lambda: from_gym(table_with([(1.0, 5, 1.0, True)])),
    "P[0][0]",
)  # noqa: E501
add(
    G,
    "next state a string",
    lambda: from_gym(table_with([(1.0, "b", 1.0, True)])),
    "P[0][0]",
)  # noqa: E501
add(G, "outcome of 3 fields", lambda: from_gym(table_with([(1.0, 1, 1.0)])), "P[0][0]")
add(
    G,
    "missing action",
    lambda: from_gym({0: {}, 1: {0: [(1.0, 1, 0.0, True)]}}),
    "P[0]",
)  # noqa: E501
add(G, "missing state", lambda: from_gym({0: {0: [(1.0, 1, 1.0, True)]}}), "P[1]")
add(
    G, "gamma = 2", lambda: rl().MDP.from_gymnasium(FakeEnv(good_table()), 2.0), "gamma"
)  # noqa: E501
add(
    G,
    "Box observation space",
    lambda: rl().MDP.from_gymnasium(__import__("gymnasium").make("CartPole-v1"), 0.9),
    "P",
)  # noqa: E501


# --- policies and returns ---------------------------------------------------------------

G = "policies"
add(
    G,
    "check_policy: wrong shape",
    lambda: rl().check_policy(mdp2(), np.ones((3, 2)) / 2),
    "polic*",
)  # noqa: E501
add(
    G,
    "check_policy: bools",
    lambda: rl().check_policy(mdp2(), np.eye(2, dtype=bool)),
    "polic*",
    "bool",
)  # noqa: E501
add(
    G,
    "check_policy: complex",
    lambda: rl().check_policy(mdp2(), np.eye(2) + 0j),
    "polic*",
    "complex",
)  # noqa: E501


def mdp_forbidden():
    """mdp2 with action 1 not available in state 0."""
    P = P_mdp()
    P[0, 1] = 0.0
    R = R_mdp()
    allowed = np.array([[True, False], [True, True]])
    return rl().MDP(P, R, 0.9, terminal=[False, True], allowed=allowed)


add(
    G,
    "check_policy: probability on a forbidden action",
    lambda: rl().check_policy(mdp_forbidden(), [[0.5, 0.5], [1, 0]]),
    "polic*",
)  # noqa: E501
add(
    G,
    "deterministic_policy: unknown action",
    lambda: rl().deterministic_policy(mdp2(), [5, 0]),
    "action",
)  # noqa: E501
add(
    G,
    "deterministic_policy: wrong length",
    lambda: rl().deterministic_policy(mdp2(), [0]),
    "action*",
)  # noqa: E501
add(
    G,
    "deterministic_policy: float actions",
    lambda: rl().deterministic_policy(mdp2(), [0.5, 0]),
    "action",
)  # noqa: E501
add(G, "greedy_policy: V wrong length", lambda: rl().greedy_policy(mdp2(), [0.0]), "V")
add(G, "greedy_policy: V NaN", lambda: rl().greedy_policy(mdp2(), [np.nan, 0.0]), "V")
add(G, "greedy_policy: V strings", lambda: rl().greedy_policy(mdp2(), ["1", "0"]), "V")
add(G, "uniform_policy: not an MDP", lambda: rl().uniform_policy(mrp()), "MDP")

G = "returns"
add(
    G,
    "discounted_return: gamma 1.5",
    lambda: rl().discounted_return([1, 2], 1.5),
    "gamma",
)  # noqa: E501
add(
    G,
    "discounted_return: gamma string",
    lambda: rl().discounted_return([1, 2], "0.9"),
    "gamma",
)  # noqa: E501
add(
    G,
    "discounted_return: rewards strings",
    lambda: rl().discounted_return(["1", "2"], 0.9),
    "rewards",
)  # noqa: E501
add(
    G,
    "discounted_return: rewards NaN",
    lambda: rl().discounted_return([np.nan], 0.9),
    "rewards",
)  # noqa: E501
add(
    G,
    "discounted_return: rewards 2-d",
    lambda: rl().discounted_return([[1, 2]], 0.9),
    "rewards",
)  # noqa: E501
add(
    G,
    "discounted_return: rewards bools",
    lambda: rl().discounted_return([True, False], 0.9),
    "rewards",
)  # noqa: E501
add(G, "returns: gamma NaN", lambda: rl().returns([1, 2], np.nan), "gamma")
add(G, "returns: rewards complex", lambda: rl().returns([1j, 2], 0.9), "rewards")
add(G, "returns: rewards None", lambda: rl().returns(None, 0.9), "rewards")

# --- dp -----------------------------------------------------------------------------------

G = "dp"


def dp():
    from rlnotes import dp

    return dp


def loop_mdp(S=1):
    """No absorbing state, reward 1 everywhere, gamma = 1: no finite value."""
    P = np.zeros((S, 1, S))
    P[np.arange(S), 0, (np.arange(S) + 1) % S] = 1.0
    return rl().MDP(P, np.ones((S, 1)), 1.0)


add(
    G,
    "policy_evaluation: not an MDP",
    lambda: dp().policy_evaluation(mrp(), [[1.0]]),
    "MDP",
)  # noqa: E501
add(
    G,
    "policy_evaluation: bad policy",
    lambda: dp().policy_evaluation(mdp2(), np.ones((2, 2))),
    "polic*",
)  # noqa: E501
add(
    G,
    "policy_evaluation: theta 0",
    lambda: dp().policy_evaluation(mdp2(), rl().uniform_policy(mdp2()), theta=0.0),
    "theta",
)  # noqa: E501
add(
    G,
    "policy_evaluation: theta string",
    lambda: dp().policy_evaluation(mdp2(), rl().uniform_policy(mdp2()), theta="x"),
    "theta",
)  # noqa: E501
add(
    G,
    "policy_evaluation: gamma=1, no absorbing state",
    lambda: dp().policy_evaluation(loop_mdp(), [[1.0]]),
    "gamma",
)  # noqa: E501
add(
    G,
    "value_iteration: gamma=1, no absorbing state",
    lambda: dp().value_iteration(loop_mdp()),
    "gamma",
)  # noqa: E501
add(
    G,
    "value_iteration: gamma=1, 50-state cycle",
    lambda: dp().value_iteration(loop_mdp(50)),
    "gamma",
)  # noqa: E501
add(
    G,
    "value_iteration: theta negative",
    lambda: dp().value_iteration(mdp2(), theta=-1.0),
    "theta",
)  # noqa: E501
add(
    G,
    "value_iteration: theta NaN",
    lambda: dp().value_iteration(mdp2(), theta=np.nan),
    "theta",
)  # noqa: E501
add(
    G,
    "value_iteration: max_sweeps -1",
    lambda: dp().value_iteration(mdp2(), max_sweeps=-1),
    "max_sweeps",
)  # noqa: E501
add(
    G,
    "value_iteration: max_sweeps 1.5",
    lambda: dp().value_iteration(mdp2(), max_sweeps=1.5),
    "max_sweeps",
)  # noqa: E501
add(G, "value_iteration: not an MDP", lambda: dp().value_iteration(P_mdp()), "MDP")
add(
    G,
    "value_iteration: epsilon with gamma=1",
    lambda: dp().value_iteration(
        rl().MDP(P_mdp(), R_mdp(), 1.0, terminal=[False, True]), epsilon=0.1
    ),
    "epsilon",
)  # noqa: E501
add(
    G,
    "value_iteration: epsilon 0",
    lambda: dp().value_iteration(mdp2(), epsilon=0.0),
    "epsilon",
)  # noqa: E501
add(
    G,
    "value_iteration: epsilon and in_place",
    lambda: dp().value_iteration(mdp2(), epsilon=0.1, in_place=True),
    "epsilon",
)  # noqa: E501
add(
    G,
    "policy_iteration: max_iterations 0",
    lambda: dp().policy_iteration(mdp2(), max_iterations=0),
    "max_iterations",
)  # noqa: E501
add(
    G,
    "policy_iteration: max_iterations 'ten'",
    lambda: dp().policy_iteration(mdp2(), max_iterations="ten"),
    "max_iterations",
)  # noqa: E501
add(
    G,
    "policy_iteration: bad start policy",
    lambda: dp().policy_iteration(mdp2(), policy=np.ones((2, 2))),
    "polic*",
)  # noqa: E501
add(
    G,
    "policy_iteration: gamma=1, no absorbing state",
    lambda: dp().policy_iteration(loop_mdp()),
    "gamma",
)  # noqa: E501
add(
    G,
    "policy_improvement: V wrong length",
    lambda: dp().policy_improvement(mdp2(), [0.0, 0.0, 0.0]),
    "V",
)  # noqa: E501
add(
    G,
    "modified_policy_iteration: k = -1",
    lambda: dp().modified_policy_iteration(mdp2(), k=-1),
    "k",
)  # noqa: E501
add(
    G,
    "modified_policy_iteration: k = 1.5",
    lambda: dp().modified_policy_iteration(mdp2(), k=1.5),
    "k",
)  # noqa: E501
add(
    G,
    "modified_policy_iteration: gamma=1, no absorbing state",
    lambda: dp().modified_policy_iteration(loop_mdp()),
    "gamma",
)  # noqa: E501

# --- chains (structure) -----------------------------------------------------------------

G = "chains"


def chains():
    from rlnotes import chains

    return chains


# Every structure function checks P as a transition matrix, not only the ones that
# solve for a distribution: a graph read off a non-stochastic P would be wrong too.
from rlnotes.chains import STRUCTURE  # noqa: E402

bad_chain_P = {  # built inside each call, like the fixtures above
    "non-square": lambda: [[0.5, 0.5]],
    "not stochastic": lambda: [[0.5, 0.2], [0, 1]],
    "strings": lambda: [["1", "0"], ["0", "1"]],
    "complex": lambda: np.eye(2) + 0j,
    "bools": lambda: np.eye(2, dtype=bool),
    "sparse not stochastic": lambda: sparse([[0.5, 0.2], [0, 1]]),
    "sparse complex": lambda: sparse(np.eye(2)).astype(complex),
    "sparse bools": lambda: sparse(np.eye(2)).astype(bool),
}
for fname in STRUCTURE:
    for kind, build in bad_chain_P.items():
        add(
            G,
            f"{fname}: {kind}",
            lambda f=fname, b=build: getattr(chains(), f)(b()),
            "P",
        )
add(
    G,
    "stationary_distributions: sparse NaN",
    lambda: chains().stationary_distributions(sparse([[np.nan, 1.0], [0.0, 1.0]])),
    "P",
)  # noqa: E501
add(
    G, "period: negative entry", lambda: chains().period([[1.5, -0.5], [0.0, 1.0]]), "P"
)  # noqa: E501
add(G, "gth_solve: non-square", lambda: chains().gth_solve([[1.0, 0.0]]), "A")
add(G, "gth_solve: NaN", lambda: chains().gth_solve([[np.nan, 1.0], [1.0, 0.0]]), "A")
add(
    G,
    "gth_solve: sparse complex",
    lambda: chains().gth_solve(sparse(np.eye(2)).astype(complex)),
    "A",
)
add(G, "gth_solve: bools", lambda: chains().gth_solve(np.eye(2, dtype=bool)), "A")

# --- agents and schedules ---------------------------------------------------------------

G = "agents"
for cls in (
    "QLearningAgent",
    "SarsaAgent",
    "ExpectedSarsaAgent",
    "DoubleQLearningAgent",
):  # noqa: E501
    add(G, f"{cls}: lr 0", lambda c=cls: agent(c, lr=0.0), "lr")
    add(G, f"{cls}: lr 1.5", lambda c=cls: agent(c, lr=1.5), "lr")
    add(G, f"{cls}: lr '0.1'", lambda c=cls: agent(c, lr="0.1"), "lr")
    add(G, f"{cls}: discount -0.1", lambda c=cls: agent(c, discount=-0.1), "discount")
    add(G, f"{cls}: discount True", lambda c=cls: agent(c, discount=True), "discount")
    add(G, f"{cls}: epsilon 1.1", lambda c=cls: agent(c, epsilon=1.1), "epsilon")
    add(G, f"{cls}: epsilon NaN", lambda c=cls: agent(c, epsilon=np.nan), "epsilon")
    add(G, f"{cls}: n_actions 0", lambda c=cls: agent(c, n_actions=0), "n_actions")
    add(G, f"{cls}: n_actions 2.0", lambda c=cls: agent(c, n_actions=2.0), "n_actions")
add(G, "epsilon: a lambda", lambda: agent(epsilon=lambda t: 0.1), "epsilon")
add(G, "epsilon: string", lambda: agent(epsilon="0.1"), "epsilon")
add(G, "epsilon: complex", lambda: agent(epsilon=0.1 + 0j), "epsilon")
add(G, "initial_value: string", lambda: agent(initial_value="1"), "initial_value")
add(G, "initial_value: NaN", lambda: agent(initial_value=np.nan), "initial_value")
add(G, "initial_value: array", lambda: agent(initial_value=[1.0, 2.0]), "initial_value")
add(G, "epsilon setter: 2", lambda: setattr(agent(), "epsilon", 2.0), "epsilon")
add(
    G,
    "SarsaLambdaAgent: lambda 1.5",
    lambda: rl().agents.SarsaLambdaAgent(0.5, 0.9, n_actions=2, lam=1.5),
    "lam",
)  # noqa: E501
add(
    G,
    "SarsaLambdaAgent: lambda string",
    lambda: rl().agents.SarsaLambdaAgent(0.5, 0.9, n_actions=2, lam="0.9"),
    "lam",
)  # noqa: E501
add(
    G,
    "learn: action out of range",
    lambda: agent().learn(0, 5, 0.0, 1, False),
    "action",
)  # noqa: E501
add(
    G, "learn: reward NaN", lambda: agent().learn(0, 0, np.nan, 1, False), "r", "reward"
)
add(
    G, "learn: reward string", lambda: agent().learn(0, 0, "1", 1, False), "r", "reward"
)
add(G, "learn: action a float", lambda: agent().learn(0, 0.5, 0.0, 1, False), "action")

G = "schedules"


def sched():
    from rlnotes import schedules

    return schedules


add(G, "Constant(1.5)", lambda: sched().Constant(1.5), "epsilon")
add(G, "Constant('0.1')", lambda: sched().Constant("0.1"), "epsilon")
add(G, "Constant(True)", lambda: sched().Constant(True), "epsilon")
add(G, "Constant(NaN)", lambda: sched().Constant(np.nan), "epsilon")
add(G, "LinearDecay: start 2", lambda: sched().LinearDecay(2.0, 0.1, 10), "start")
add(G, "LinearDecay: end -1", lambda: sched().LinearDecay(1.0, -1.0, 10), "end")
add(G, "LinearDecay: steps 0", lambda: sched().LinearDecay(1.0, 0.1, 0), "steps")
add(G, "LinearDecay: steps 2.5", lambda: sched().LinearDecay(1.0, 0.1, 2.5), "steps")
add(G, "ExponentialDecay: decay 0", lambda: sched().ExponentialDecay(1.0, 0.0), "decay")
add(
    G,
    "ExponentialDecay: decay 1.5",
    lambda: sched().ExponentialDecay(1.0, 1.5),
    "decay",
)
add(
    G,
    "ExponentialDecay: start string",
    lambda: sched().ExponentialDecay("1", 0.9),
    "start",
)  # noqa: E501
add(G, "as_schedule: a function", lambda: sched().as_schedule(lambda t: 0.1), "epsilon")

# --- loop, mc, td ---------------------------------------------------------------------------

G = "loop/mc/td"


def run_ep(**kw):
    args = {"episodes": 2, "seed": 0}
    args.update(kw)
    return rl().run_episodes(agent(), env2(), **args)


def mc(**kw):
    args = {"episodes": 2, "gamma": 0.9, "seed": 0}
    args.update(kw)
    return rl().mc.mc_prediction(
        env2(), args.pop("policy", [[0.5, 0.5], [1, 0]]), **args
    )


def td0(**kw):
    args = {"episodes": 2, "alpha": 0.1, "gamma": 0.9, "seed": 0}
    args.update(kw)
    return rl().td.td0_prediction(
        env2(), args.pop("policy", [[0.5, 0.5], [1, 0]]), **args
    )  # noqa: E501


add(G, "run_episodes: episodes -1", lambda: run_ep(episodes=-1), "episodes")
add(G, "run_episodes: episodes 2.5", lambda: run_ep(episodes=2.5), "episodes")
add(G, "run_episodes: episodes '2'", lambda: run_ep(episodes="2"), "episodes")
add(G, "run_episodes: max_steps 0", lambda: run_ep(max_steps=0), "max_steps")
add(G, "run_episodes: max_steps -5", lambda: run_ep(max_steps=-5), "max_steps")
add(G, "run_episodes: max_steps 10.5", lambda: run_ep(max_steps=10.5), "max_steps")
add(
    G,
    "run_episodes: agent without predict",
    lambda: rl().run_episodes(object(), env2(), 1),
    "agent",
    "predict",
)  # noqa: E501
add(
    G,
    "run_episodes: env not an env",
    lambda: rl().run_episodes(agent(), object(), 1),
    "env",
    "reset",
)  # noqa: E501
for fn, name in ((mc, "mc_prediction"), (td0, "td0_prediction")):
    add(G, f"{name}: episodes 0", lambda f=fn: f(episodes=0), "episodes")
    add(G, f"{name}: gamma 1.5", lambda f=fn: f(gamma=1.5), "gamma")
    add(G, f"{name}: gamma '0.9'", lambda f=fn: f(gamma="0.9"), "gamma")
    add(G, f"{name}: alpha 0", lambda f=fn: f(alpha=0.0), "alpha")
    add(G, f"{name}: alpha 2", lambda f=fn: f(alpha=2.0), "alpha")
    add(G, f"{name}: max_steps 0", lambda f=fn: f(max_steps=0), "max_steps")
    add(
        G,
        f"{name}: policy of wrong shape",
        lambda f=fn: f(policy=np.ones((3, 2)) / 2),
        "polic*",
    )  # noqa: E501
    add(
        G,
        f"{name}: policy rows not summing to 1",
        lambda f=fn: f(policy=np.ones((2, 2))),
        "polic*",
    )  # noqa: E501
    add(
        G,
        f"{name}: policy strings",
        lambda f=fn: f(policy=[["1", "0"], ["1", "0"]]),
        "polic*",
    )  # noqa: E501
    add(G, f"{name}: V0 of wrong length", lambda f=fn: f(V0=[0.0, 0.0, 0.0]), "V0")
    add(G, f"{name}: V0 NaN", lambda f=fn: f(V0=np.nan), "V0")
    add(G, f"{name}: V0 string", lambda f=fn: f(V0="0"), "V0")
    add(
        G,
        f"{name}: Box observation env",
        lambda f=fn, n=name: getattr(
            rl(), n[:2] if n.startswith("mc") else "td"
        ).__dict__[n](
            __import__("gymnasium").make("CartPole-v1"),
            lambda s, rng: 0,
            1,
            *((0.9,) if n.startswith("mc") else (0.1, 0.9)),
        ),
        "Discrete",
    )  # noqa: E501

# --- grid maps -------------------------------------------------------------------------------

G = "grid"


def grid():
    from rlnotes import grid

    return grid


MAP = ["S..", ".#G"]
add(
    G,
    "parse: ragged rows",
    lambda: grid().parse(["S..", ".G"], terminals={"G": 1.0}),
    "row",
)  # noqa: E501
add(G, "parse: empty map", lambda: grid().parse([]), "map")
add(G, "parse: unknown character", lambda: grid().parse(["S.X"]), "X")
add(G, "parse: two start cells", lambda: grid().parse(["S.S"]), "start")
add(G, "parse: only walls", lambda: grid().parse(["##"]), "wall*")
add(
    G,
    "parse: terminal not in the map",
    lambda: grid().parse(MAP, terminals={"G": 1.0, "H": -1.0}),
    "H",
)  # noqa: E501
add(
    G,
    "parse: terminal reward string",
    lambda: grid().parse(MAP, terminals={"G": "1"}),
    "terminals",
)  # noqa: E501
add(
    G,
    "parse: terminal reward NaN",
    lambda: grid().parse(MAP, terminals={"G": np.nan}),
    "terminals",
)  # noqa: E501
add(
    G,
    "parse: teleport not a pair",
    lambda: grid().parse(["SA.B"], teleports={"A": "B"}),
    "teleports",
)  # noqa: E501
add(
    G,
    "parse: teleport destination absent",
    lambda: grid().parse(["SA."], teleports={"A": ("B", 1.0)}),
    "B",
)  # noqa: E501
add(
    G,
    "parse: wind of wrong length",
    lambda: grid().parse(MAP, terminals={"G": 1.0}, wind=[0, 1]),
    "wind",
)  # noqa: E501
add(
    G,
    "parse: negative wind",
    lambda: grid().parse(MAP, terminals={"G": 1.0}, wind=[0, -1, 0]),
    "wind",
)  # noqa: E501
add(
    G,
    "parse: wind a string",
    lambda: grid().parse(MAP, terminals={"G": 1.0}, wind="010"),
    "wind",
)  # noqa: E501
add(G, "parse: map an int", lambda: grid().parse(5), "map")
add(
    G,
    "build: slip 1.5",
    lambda: grid().build(MAP, terminals={"G": 1.0}, slip=1.5),
    "slip",
)  # noqa: E501
add(
    G,
    "build: slip string",
    lambda: grid().build(MAP, terminals={"G": 1.0}, slip="0.1"),
    "slip",
)  # noqa: E501
add(
    G,
    "build: step_reward string",
    lambda: grid().build(MAP, terminals={"G": 1.0}, step_reward="-1"),
    "step_reward",
)  # noqa: E501
add(
    G,
    "build: step_reward NaN",
    lambda: grid().build(MAP, terminals={"G": 1.0}, step_reward=np.nan),
    "step_reward",
)  # noqa: E501
add(
    G,
    "build: off_grid_reward bool",
    lambda: grid().build(MAP, terminals={"G": 1.0}, off_grid_reward=True),
    "off_grid_reward",
)  # noqa: E501
add(
    G,
    "build: gamma 1.5",
    lambda: grid().build(MAP, terminals={"G": 1.0}, gamma=1.5),
    "gamma",
)  # noqa: E501

# --- envs ---------------------------------------------------------------------------------------

G = "envs"


def MDPEnv(*a, **kw):
    from rlnotes.envs import MDPEnv

    return MDPEnv(*a, **kw)


def ended_step():
    env = MDPEnv(mdp2(), start=0)
    env.reset(seed=0)
    while not env.step(1)[2]:
        pass
    return env.step(0)


def stepped(action):
    env = env2()
    env.reset(seed=0)
    return env.step(action)


add(G, "MDPEnv: not an MDP", lambda: MDPEnv(mrp()), "MDP")
add(G, "MDPEnv: unknown start state", lambda: MDPEnv(mdp2(), start=9), "start", "9")
add(G, "MDPEnv: start on a terminal", lambda: MDPEnv(mdp2(), start=1), "terminal")
add(
    G,
    "MDPEnv: start vector sums to 2",
    lambda: MDPEnv(mdp2(), start=[1.0, 1.0]),
    "start",
)  # noqa: E501
add(
    G,
    "MDPEnv: render_mode 'human'",
    lambda: MDPEnv(mdp2(), render_mode="human"),
    "render_mode",
)  # noqa: E501
add(
    G,
    "MDPEnv: reward of wrong shape",
    lambda: MDPEnv(mdp2(), reward=np.zeros((2, 2))),
    "reward",
)  # noqa: E501
add(
    G,
    "MDPEnv: reward not averaging to R",
    lambda: MDPEnv(mdp2(), reward=np.ones((2, 2, 2))),
    "reward",
)  # noqa: E501
add(
    G,
    "MDPEnv: every state terminal",
    lambda: MDPEnv(rl().MDP(np.ones((1, 1, 1)), [[0.0]], 0.9, terminal=[True])),
    "terminal",
)  # noqa: E501
add(G, "step: action out of range", lambda: stepped(5), "action")
add(G, "step: action a float", lambda: stepped(0.5), "action")
add(G, "step: action a bool", lambda: stepped(True), "action")
add(G, "step: action a string", lambda: stepped("0"), "action")
# Not an argument but the call order: gymnasium's own convention is an error that
# says to reset (``ResetNeeded``); a RuntimeError saying so counts.
add(G, "step before reset", lambda: env2().step(0), "reset()", errors=(RuntimeError,))
add(
    G,
    "step after the episode ended",
    lambda: ended_step(),
    "reset()",
    errors=(RuntimeError,),
)
add(
    G,
    "gymnasium.make: bad observation kind",
    lambda: (
        __import__("gymnasium")
        .make("rlnotes/Maze-5x5-v0", observation="pixels")
        .reset()
    ),
    "observation",
)  # noqa: E501
add(
    G,
    "gymnasium.make: reward string",
    lambda: __import__("gymnasium").make("rlnotes/GridWorld4x3-v0", reward="x").reset(),
    "reward",
)  # noqa: E501


# --- the harness ----------------------------------------------------------------------------------


class _Hung(BaseException):
    pass


def _alarm(signum, frame):
    raise _Hung


def classify(c: Case, limit: float) -> tuple[str, str]:
    """(outcome, detail): refused, accepted, unclear, hung or unavailable.

    The guard is SIGALRM; an alarm already set (pytest-timeout's) is put back after,
    with the time it has left, so the outer guard keeps working."""
    t0 = time.monotonic()
    outer_handler = signal.signal(signal.SIGALRM, _alarm)
    outer, _ = signal.setitimer(signal.ITIMER_REAL, limit)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            result = c.call()
    except _Hung:
        return "hung", f"still running after {limit:g} s"
    except c.errors as err:
        message = _own_message(str(err))
        if any(_names(message, w) for w in c.words):
            return "refused", f"{type(err).__name__}: {message}"
        return "unclear", f"{type(err).__name__} not naming {c.words}: {message}"
    except (AttributeError, ImportError) as err:
        if _missing_api(err):
            return "unavailable", f"{type(err).__name__}: {err}"
        return "unclear", f"{type(err).__name__}: {err}"
    except Exception as err:  # noqa: BLE001  (any other error is an unclear refusal)
        return "unclear", f"{type(err).__name__}: {err}"
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, outer_handler)
        if outer > 0:
            left = outer - (time.monotonic() - t0)
            signal.setitimer(signal.ITIMER_REAL, max(left, 1e-3))
    return "accepted", f"returned {_short(result)}"


def _own_message(message: str) -> str:
    """The message without what ``gymnasium.make`` appends (the env's kwargs, which
    name every argument whatever the error)."""
    return message.split(" was raised from the environment creator")[0]


def _names(message: str, word: str) -> bool:
    """Whether ``message`` names ``word``: as a whole word (a trailing ``*`` allows
    a longer word: ``polic*`` is policy or policies); words of one or two characters
    (``P``, ``R``, ``V``, ``k``) are matched case-sensitively."""
    prefix = word.endswith("*")
    word = word.rstrip("*")
    pattern = rf"(?<![A-Za-z0-9_]){re.escape(word)}"
    if not prefix and word[-1].isalnum():
        pattern += r"(?![A-Za-z0-9_])"
    flags = 0 if len(word) <= 2 else re.IGNORECASE
    return re.search(pattern, message, flags) is not None


def _missing_api(err) -> bool:
    """An AttributeError/ImportError about an rlnotes name (not in this version)."""
    text = str(err)
    return "rlnotes" in text and ("has no attribute" in text or "cannot import" in text)


def _short(value, limit: int = 70) -> str:
    text = " ".join(repr(value).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def run(limit: float = 10.0, verbose: bool = False, outcomes=None):
    """Classify every case; ``(counts per outcome, [(outcome, case, detail)])`` of
    the cases not refused (the unavailable ones left out). ``outcomes``, a dict,
    gets ``"[group] name" -> outcome`` for each case."""
    counts: dict[str, int] = {}
    failures = []
    for c in CASES:
        outcome, detail = classify(c, limit)
        if outcomes is not None:
            outcomes[f"[{c.group}] {c.name}"] = outcome
        counts[outcome] = counts.get(outcome, 0) + 1
        if verbose:
            print(f"{outcome:<11} [{c.group}] {c.name}: {detail}")
        if outcome not in ("refused", "unavailable"):
            failures.append((outcome, c, detail))
    return counts, failures


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--limit", type=float, default=10.0, help="seconds per case")
    parser.add_argument("--verbose", action="store_true", help="print every case")
    parser.add_argument("--json", help="also write {case: outcome} to this file")
    args = parser.parse_args(argv)
    import rlnotes

    outcomes = {}
    counts, failures = run(args.limit, args.verbose, outcomes)
    if args.json:
        import json

        with open(args.json, "w") as f:
            json.dump(outcomes, f, indent=1)
    total = len(CASES) - counts.get("unavailable", 0)
    refused = counts.get("refused", 0)
    print(f"rlnotes from {_where(rlnotes)}")
    print(
        f"{refused} of {total} malformed inputs refused with a message naming the "
        f"problem ({100.0 * refused / total:.1f} %)"
    )
    others = ", ".join(
        f"{counts.get(k, 0)} {k}"
        for k in ("accepted", "unclear", "hung", "unavailable")
    )
    print(f"not refused: {others}")
    for outcome, c, detail in failures:
        print(f"  {outcome:<9} [{c.group}] {c.name}: {detail}")
    return 0 if not failures else 1


def _where(module) -> str:
    from pathlib import Path

    path = Path(module.__file__).resolve().parents[2]
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return path.name


if __name__ == "__main__":
    sys.exit(main())
