"""Chapter 10's graded project: the nonstationary bandit (S&B Exercise 2.5).

The student writes a class ``EpsilonGreedy(k, epsilon, alpha=None, seed=None)``
with ``act()`` (an arm, epsilon-greedy on the estimates) and ``learn(a, r)`` (the
incremental update of ``Q[a]``: sample averages, step ``1 / N(a)``, when ``alpha``
is None, else the constant step ``alpha``), and an attribute ``Q``, the ``k``
estimates, 0 at the start. The instances live in the sandbox; the bandits stay in
the grader, which asks for actions and sends rewards.

Criteria (:func:`criteria`):

- *rules*: scripted ``learn(a, r)`` sequences on fresh agents; after each one
  ``Q`` must equal the grader's own incremental estimate within
  :data:`TOLERANCE` (sample averages, and constant steps of :data:`ALPHAS`);
- *greedy*: with epsilon 0, ``act()`` returns the arm of the largest ``Q``;
- *exploration*: with epsilon 1 every arm is drawn about equally often, and with
  epsilon 0.1 the share of non-greedy arms lies in :data:`EXPLORE_SHARE`; the
  bounds are 6 standard deviations wide, so a correct agent misses them with
  probability below 1e-8 (:func:`exploration_bounds`);
- *tracking* (behaviour, the point of Exercise 2.5 in a sharp form):
  :data:`RUNS` bandits of :data:`K` arms whose best arm changes after
  :data:`CHANGE` of :data:`STEPS` steps; over the last :data:`LAST` steps the
  constant-step agent (alpha 0.1) must choose the new best arm in a share of at
  least :data:`TRACKING`. The sample-average agent's share is reported, not
  graded: it depends on luck (on how high the new best arm's few early rewards
  happen to be), so that no threshold on it, or on the difference, keeps false
  fails rare; ``benchmarks/grade_bandit.py`` measures both over grader seeds.
"""

from __future__ import annotations

from collections.abc import Iterator
from math import sqrt

import numpy as np

from .functions import BadResult, Outcome, Project, outcome, vector
from .sandbox import SubmissionError

__all__ = [
    "ALPHAS",
    "CHANGE",
    "CONTRACT",
    "EXPLORE_SHARE",
    "K",
    "LAST",
    "PROJECT",
    "RUNS",
    "STEPS",
    "TOLERANCE",
    "TRACKING",
    "criteria",
    "expected_q",
    "exploration_bounds",
    "track",
]

#: Q after each scripted learn within TOLERANCE * (1 + |Q|).
TOLERANCE = 1e-9
#: The constant steps of the rule checks.
ALPHAS = (0.1, 0.5, 0.9)
#: Rule checks: agents per method, learn calls per agent, arms.
AGENTS, LEARNS, RULE_K = 3, 25, 5
#: Exploration: pulls at epsilon 1 and at epsilon 0.1.
UNIFORM_PULLS, EPSILON_PULLS = 1000, 2000
#: The behaviour task: runs, arms, steps, the step of the change, the last steps.
RUNS, K, STEPS, CHANGE, LAST = 10, 10, 1000, 500, 250
#: Over the last LAST steps: the constant-step agent's least share of the best arm.
TRACKING = 0.7
#: epsilon of the behaviour task and of the exploration share check.
EPSILON = 0.1
SEED = 10


def exploration_bounds(n: int = EPSILON_PULLS, epsilon: float = EPSILON, k=RULE_K):
    """``(low, high)``: the allowed share of non-greedy arms in ``n`` pulls.

    A correct agent explores with probability ``epsilon`` and then draws every
    arm, the greedy one too, so the share is ``epsilon (k - 1) / k``; the bounds
    lie 6 standard deviations either side (a false fail has probability 2e-9).

    Examples
    --------
    >>> low, high = exploration_bounds()
    >>> print(f"{low:.3f} {high:.3f}")
    0.044 0.116
    """
    share = epsilon * (k - 1) / k
    sd = sqrt(share * (1 - share) / n)
    return share - 6 * sd, share + 6 * sd


EXPLORE_SHARE = exploration_bounds()


def _script(rng, k: int = RULE_K, n: int = LEARNS):
    """``n`` scripted ``(a, r)``: arms at random, rewards with 3 decimals."""
    arms = rng.integers(k, size=n)
    rewards = np.round(rng.normal(0.0, 2.0, size=n), 3)
    return [(int(a), float(r)) for a, r in zip(arms, rewards, strict=True)]


def expected_q(script, k: int, alpha: float | None) -> list[np.ndarray]:
    """``Q`` after each ``learn(a, r)`` of ``script``, from ``Q = 0``.

    Examples
    --------
    >>> [q.tolist() for q in expected_q([(0, 1.0), (0, 3.0)], 2, None)]
    [[1.0, 0.0], [2.0, 0.0]]
    >>> [q.tolist() for q in expected_q([(1, 1.0), (1, 1.0)], 2, 0.5)]
    [[0.0, 0.5], [0.0, 0.75]]
    """
    Q, N, out = np.zeros(k), np.zeros(k), []
    for a, r in script:
        N[a] += 1
        Q[a] += (r - Q[a]) * (1.0 / N[a] if alpha is None else alpha)
        out.append(Q.copy())
    return out


def _name(alpha) -> str:
    return "sample averages" if alpha is None else f"alpha={alpha:g}"


def _hint(script, k, alpha, step, got) -> str:
    """What a wrong ``Q`` matches, if it is a known mistake."""
    a, r = script[step]
    before = expected_q(script, k, alpha)[step - 1] if step else np.zeros(k)
    others = np.arange(k) != a
    if not np.allclose(got[others], before[others]):
        return f"learn({a}, {r:g}) changed other arms: only Q[{a}] may move"
    if alpha is None:
        n = sum(1 for b, _ in script[: step + 1] if b == a)
        if np.isclose(got[a], before[a] + (r - before[a]) / (n + 1)):
            return (f"reward {n} of arm {a} moved Q[{a}] by (r - Q) / {n + 1}, not "
                    f"/ {n}: does N(a) start at 1?")  # fmt: skip
    for other in (None, 0.1, 0.5, 0.9, 1.0):
        if other != alpha and np.allclose(got, expected_q(script, k, other)[step]):
            if other is None:
                return "it is the sample average: is alpha used?"
            return f"it is a constant step {other:g}: alpha=None means step 1/N(a)"
    return ""


def _rules(objects, alpha, rng) -> list[str]:
    """Messages of the scripted checks of one method (``[]``: all pass)."""
    failed = []
    for i in range(AGENTS):
        script = _script(rng)
        expected = expected_q(script, RULE_K, alpha)
        what = f"EpsilonGreedy({RULE_K}, 0, alpha={alpha}, seed={i})"
        calls = [("key", "Q", None)]
        for a, r in script:
            calls += [("key", "learn", [a, r]), ("key", "Q", None)]
        try:
            key = objects.new(RULE_K, 0.0, alpha=alpha, seed=i, what=what)
            calls = [(key, *call[1:]) for call in calls]
            out = objects.invoke(calls, what=f"{what}: learn and Q")
            Qs = [np.asarray(q, dtype=float) for q in out[0::2]]
        except (SubmissionError, BadResult) as err:
            missing = "has no attribute 'Q'" in str(err)
            failed.append(str(err) + (": the grader reads the estimates from the "
                                      "attribute Q" if missing else ""))  # fmt: skip
            continue
        except (TypeError, ValueError):
            failed.append(f"{what}: Q is not {RULE_K} numbers")
            continue
        if Qs[0].shape != (RULE_K,) or np.any(Qs[0] != 0):
            failed.append(f"{what}: Q = {vector(Qs[0])} at the start, expected "
                          f"{RULE_K} zeros")  # fmt: skip
            continue
        for step, (got, want) in enumerate(zip(Qs[1:], expected, strict=True)):
            if got.shape != want.shape or not np.allclose(
                got, want, rtol=TOLERANCE, atol=TOLERANCE
            ):
                hint = _hint(script, RULE_K, alpha, step, got)
                if got.shape != want.shape:
                    hint = f"Q has shape {got.shape}, expected ({RULE_K},)"
                    got = np.zeros(RULE_K)
                history = ", ".join(f"({b}, {s:g})" for b, s in script[: step + 1])
                failed.append(
                    f"{_name(alpha)}: after learn(a, r) with (a, r) = {history}: "
                    f"expected Q = {vector(want)}, got {vector(got)}"
                    + (f": {hint}" if hint else "")
                )
                break
    return failed


def _greedy_and_exploration(objects, rng) -> tuple[list[str], list[str]]:
    """Messages of the *greedy* and the *exploration* criteria."""
    greedy, explore = [], []
    script = _script(rng, n=40)
    Q = expected_q(script, RULE_K, None)[-1]
    best = int(np.argmax(Q))
    counts = {}
    for label, epsilon, pulls in (("greedy", 0.0, 50), ("uniform", 1.0, UNIFORM_PULLS),
                                  ("epsilon", EPSILON, EPSILON_PULLS)):  # fmt: skip
        what = f"EpsilonGreedy({RULE_K}, {epsilon:g}, seed=7)"
        try:
            key = objects.new(RULE_K, epsilon, alpha=None, seed=7, what=what)
            calls = [(key, "learn", [a, r]) for a, r in script]
            calls += [(key, "act", [])] * pulls
            arms = objects.invoke(calls, what=f"{what}: learn, then act")
        except (SubmissionError, BadResult) as err:
            (greedy if label == "greedy" else explore).append(str(err))
            continue
        arms = arms[len(script) :]
        bad = [a for a in arms if isinstance(a, bool) or a not in range(RULE_K)]
        if bad:
            message = f"{what}: act() returned {bad[0]!r}, not an arm 0..{RULE_K - 1}"
            (greedy if label == "greedy" else explore).append(message)
            continue
        counts[label] = np.bincount(arms, minlength=RULE_K)
    if "greedy" in counts and counts["greedy"][best] != 50:
        wrong = np.where(np.arange(RULE_K) == best, -1, counts["greedy"])
        other = int(np.argmax(wrong))
        greedy.append(
            f"epsilon 0, Q = {vector(Q, 3)}: act() returned arm {other} "
            f"{counts['greedy'][other]} times of 50, expected always {best}"
        )
    if "uniform" in counts:
        n, p = UNIFORM_PULLS, 1 / RULE_K
        low, high = n * p - 6 * sqrt(n * p * (1 - p)), n * p + 6 * sqrt(n * p * (1 - p))
        c = counts["uniform"]
        if c.min() < low or c.max() > high:
            explore.append(
                f"epsilon 1: the arms were drawn {c.tolist()} times in {n} pulls, "
                f"expected each {n * p:.0f} (from {low:.0f} to {high:.0f}): every "
                "arm equally likely"
            )
    if "epsilon" in counts:
        share = 1 - counts["epsilon"][best] / EPSILON_PULLS
        low, high = EXPLORE_SHARE
        if not low <= share <= high:
            explore.append(
                f"epsilon {EPSILON:g}: {share:.1%} of {EPSILON_PULLS} pulls were not "
                f"the greedy arm, expected {low:.1%} to {high:.1%} (explore with "
                "probability epsilon, uniformly)"
            )
    return greedy, explore


def track(objects, seed: int = SEED) -> dict[str, float]:
    """Share of the new best arm over the last :data:`LAST` steps, by method.

    :data:`RUNS` bandits of :data:`K` arms with rewards ``N(q(a), 1)``: every
    ``q`` is 0 except the best arm's, 1; the best arm changes after
    :data:`CHANGE` steps. Each run has one agent per method (alpha 0.1 and
    sample averages, epsilon 0.1, seeded); all of them step at once, one batch
    per step: the previous rewards, then ``act()``.
    """
    rng = np.random.default_rng(seed)
    first = rng.integers(K, size=RUNS)
    second = (first + rng.integers(1, K, size=RUNS)) % K
    keys = {}
    for alpha in (0.1, None):
        keys[alpha] = [
            objects.new(K, EPSILON, alpha=alpha, seed=int(seed * 1000 + i),
                        what=f"EpsilonGreedy({K}, {EPSILON:g}, alpha={alpha})")
            for i in range(RUNS)
        ]  # fmt: skip
    agents = [(alpha, run, k) for alpha in keys for run, k in enumerate(keys[alpha])]
    hits = {alpha: 0 for alpha in keys}
    learn = []
    for t in range(STEPS):
        calls = learn + [(key, "act", []) for _, _, key in agents]
        arms = objects.invoke(calls, what=f"step {t + 1}: learn, then act")
        arms = arms[len(learn) :]
        best = first if t < CHANGE else second
        learn = []
        for (alpha, run, key), a in zip(agents, arms, strict=True):
            if isinstance(a, bool) or a not in range(K):
                raise BadResult(f"step {t + 1}: act() returned {a!r}, not an arm")
            r = float(np.round(rng.normal(float(a == best[run]), 1.0), 6))
            learn.append((key, "learn", [a, r]))
            if t >= STEPS - LAST:
                hits[alpha] += a == best[run]
    name = {0.1: "constant", None: "sample"}
    return {name[alpha]: hits[alpha] / (RUNS * LAST) for alpha in keys}


def criteria(objects) -> Iterator[Outcome]:
    """*rules*, *greedy*, *exploration*, then *tracking*."""
    rng = np.random.default_rng(SEED)
    for alpha in (None, *ALPHAS):
        failed = _rules(objects, alpha, rng)
        yield outcome(
            "rule 1/N(a)" if alpha is None else f"rule alpha={alpha:g}",
            failed,
            f"{AGENTS - len(failed)} of {AGENTS} agents: Q after each of {LEARNS} "
            f"learn(a, r) as the {'step 1/N(a)' if alpha is None else 'constant step'}"
            " gives it",
        )
    greedy, explore = _greedy_and_exploration(objects, rng)
    yield outcome("greedy", greedy, "epsilon 0: act() is the arm of the largest Q")
    low, high = EXPLORE_SHARE
    yield outcome(
        "exploration",
        explore,
        f"epsilon 1: every arm equally often; epsilon {EPSILON:g}: {low:.1%} to "
        f"{high:.1%} of the arms not greedy",
    )
    try:
        share = track(objects)
    except (SubmissionError, BadResult) as err:
        yield Outcome("tracking", False, f"not measured: {err}")
        return
    c, s = share["constant"], share["sample"]
    yield Outcome(
        "tracking",
        c >= TRACKING,
        f"alpha 0.1 chose the new best arm in {c:.1%} of the last {LAST} steps "
        f"(at least {TRACKING:.0%}); sample averages in {s:.1%} (not graded)",
    )


_ALPHAS = ", ".join(f"{a:g}" for a in ALPHAS)
_SHARE = "{:.1%} to {:.1%}".format(*EXPLORE_SHARE)

CONTRACT = f"""\
the contract (chapter 10, project bandit: Sutton & Barto Exercise 2.5):
  Your file defines a class EpsilonGreedy(k, epsilon, alpha=None, seed=None):
  - Q: an attribute with the k estimates (a list or a numpy array), all 0 at the
    start; learn(a, r) updates Q[a] with the reward r of arm a:
    sample averages, Q[a] += (r - Q[a]) / N(a), when alpha is None, else the
    constant step Q[a] += alpha (r - Q[a]); no other arm changes.
  - act() returns an arm 0..k-1: with probability epsilon one drawn uniformly,
    else one with the largest Q. Draw from your own np.random.default_rng(seed).
  - The grader calls EpsilonGreedy(k, epsilon, alpha=..., seed=...), learn and
    act, and reads Q; the bandits and their rewards stay with the grader.

criteria (a FAIL names the calls, the expected and the returned Q):
  API           the class, its constructor, act() and learn(a, r)
  rule ...      {AGENTS} agents per method, {RULE_K} arms, {LEARNS} scripted learn(a, r)
                each: sample averages, and alpha in {{{_ALPHAS}}}; after
                each call Q within {TOLERANCE:g} of the incremental estimate
  greedy        epsilon 0: act() returns the arm of the largest Q, 50 times
  exploration   epsilon 1: every arm equally often ({UNIFORM_PULLS} pulls, 6 sd);
                epsilon {EPSILON:g}: {_SHARE} of {EPSILON_PULLS} pulls not greedy
  tracking      {RUNS} bandits, {K} arms, rewards N(q, 1), q = 1 for the best arm
                and 0 else; the best arm changes after step {CHANGE} of {STEPS};
                epsilon {EPSILON:g}. alpha 0.1 must choose the new best arm in at
                least {TRACKING:.0%} of the last {LAST} steps (the share of sample
                averages is printed, not graded: it depends on luck)
  own code      the file does not use rlnotes
  Chosen so that a correct agent fails tracking with probability < 0.1 % and
  sample averages in its place pass it with < 0.1 % (benchmarks/grade_bandit.md).
"""

PROJECT = Project(
    name="bandit",
    title="chapter 10: the nonstationary bandit",
    function="EpsilonGreedy",
    params=("k", "epsilon"),
    keywords=("alpha", "seed"),
    methods={"act": (), "learn": ("a", "r")},
    criteria=criteria,
    header=(
        f"rule checks: {AGENTS} agents per method; behaviour: {RUNS} runs of "
        f"{STEPS} steps, the best arm changes after {CHANGE}",
    ),
    contract=CONTRACT,
)
