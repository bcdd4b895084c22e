"""The assignment's autograder: ``python -m rlnotes.grade my_agent.py``.

A student's file defines the template's agents, ``SarsaAgent`` and ``QLearningAgent``
(``__init__(self, lr, discount)``, ``learn(self, s, a, r, s1, t)``,
``predict(self, s)``). The grader imports the file (an error is reported, not raised),
checks the template API, trains each agent on ``rlnotes/Assignment-v0`` over several
seeds and evaluates what it learned against the optimum computed by value iteration.
It prints one PASS/FAIL line per criterion and exits with 0 if all pass, else 1.

Criteria, for each agent class:

- **API**: the class exists; ``__init__`` takes ``(lr, discount)``, ``learn`` takes
  ``(s, a, r, s1, t)`` and ``predict`` takes ``(s)``, each after ``self``.
- **runs**: it trains for ``episodes`` episodes on every seed without raising and
  returns only legal actions (integers ``0 .. 3``), within ``time_limit`` seconds.
- **reaches a goal**: after training, the evaluation episodes end on a goal.
- **near-optimal**: their discounted return from the start is within ``tolerance``
  of ``V*(start)``.
- **step budget**: training took at most ``step_budget`` environment steps.

The last three are judged per seed; a criterion passes if at least ``pass_fraction``
of the seeds pass it (``Criterion.failed_seeds`` lists the others). Evaluation
does not call ``learn``; if the agent has an attribute ``epsilon`` it is set to 0
first (greedy), otherwise the agent is run as it is. Keyword arguments
``n_actions``, ``epsilon`` and ``seed`` are passed to the constructor only if it
accepts them. Put experiments in your file under
``if __name__ == "__main__":``: the grader imports the file, which runs the rest.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import inspect
import random
import signal
import sys
import traceback
import types
from collections.abc import Sequence
from dataclasses import dataclass, field
from numbers import Integral
from pathlib import Path

import numpy as np

from . import _checks

__all__ = ["Criterion", "Report", "grade", "load_module", "main"]

ENV_ID = "rlnotes/Assignment-v0"
#: The template's class names, graded by default.
AGENTS = ("SarsaAgent", "QLearningAgent")
#: The template's parameters after ``self``.
SIGNATURES = {
    "__init__": ("lr", "discount"),
    "learn": ("s", "a", "r", "s1", "t"),
    "predict": ("s",),
}


@dataclass(frozen=True)
class Criterion:
    """One line of the report: who, what, PASS or FAIL, and why.

    ``failed_seeds``: for a per-seed criterion, the seeds that did not meet it
    (it may still pass, if enough others did: ``pass_fraction``).
    """

    agent: str  # "" for the file itself
    name: str
    passed: bool
    detail: str
    notes: tuple[str, ...] = ()
    failed_seeds: tuple[int, ...] = ()


@dataclass
class Report:
    """All criteria of one graded file or module; ``passed`` if all of them passed."""

    name: str
    header: list[str] = field(default_factory=list)
    criteria: list[Criterion] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return bool(self.criteria) and all(c.passed for c in self.criteria)

    def add(self, agent, name, passed, detail, notes=(), failed_seeds=()) -> bool:
        self.criteria.append(
            Criterion(
                agent, name, bool(passed), detail, tuple(notes), tuple(failed_seeds)
            )
        )
        return bool(passed)

    def text(self) -> str:
        """The report as printed by ``python -m rlnotes.grade``."""
        lines = list(self.header)
        agent = None
        for c in self.criteria:
            if c.agent != agent:
                agent = c.agent
                if agent:
                    lines.append(agent)
            indent = "  " if c.agent else ""
            verdict = "PASS" if c.passed else "FAIL"
            lines.append(f"{indent}{verdict}  {c.name:<15} {c.detail}")
            lines.extend(f"{indent}        {note}" for note in c.notes)
        failed = sum(not c.passed for c in self.criteria)
        total = len(self.criteria)
        lines.append(
            f"RESULT: PASS (all {total} criteria)"
            if self.passed
            else f"RESULT: FAIL ({failed} of {total} criteria failed)"
        )
        return "\n".join(lines)


class IllegalAction(Exception):
    """``predict`` returned something that is not an action index."""


class TimeLimit(Exception):
    """A run took longer than the time limit."""


def _error(err: BaseException, path: Path | None) -> str:
    """``TypeName: message``, with the line of the student's file it came from."""
    where = ""
    for frame in reversed(traceback.extract_tb(err.__traceback__)):
        if path is not None and Path(frame.filename).resolve() == path.resolve():
            where = f" (line {frame.lineno}: {(frame.line or '').strip()})"
            break
    if isinstance(err, SyntaxError) and err.lineno is not None:
        where = f" (line {err.lineno})"
    message = str(err) if not isinstance(err, SyntaxError) else err.msg
    return f"{type(err).__name__}: {message}{where}"


def load_module(path):
    """Import the file at ``path`` as a module; ``(module, None)`` or ``(None, why)``.

    Any exception while importing (a syntax error, a missing package, code at module
    level that fails or calls ``sys.exit``) is caught and described.
    """
    path = Path(path)
    if not path.is_file():
        return None, f"no such file: {path}"
    if path.suffix != ".py":
        return None, f"expected a .py file, got {path.name}"
    name = f"_rlnotes_submission_{abs(hash(str(path.resolve())))}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    try:
        with _time_limit(60.0):
            spec.loader.exec_module(module)
    except (Exception, SystemExit, TimeLimit) as err:
        return None, _error(err, path)
    return module, None


@contextlib.contextmanager
def _time_limit(seconds: float | None):
    """Raise :class:`TimeLimit` after ``seconds`` (Unix, main thread; else no limit).

    An alarm that was already set (e.g. by pytest-timeout) is restored afterwards,
    with the time that is left of it.
    """
    import threading
    import time

    if (
        seconds is None
        or not hasattr(signal, "setitimer")
        or threading.current_thread() is not threading.main_thread()
    ):
        yield
        return

    def expire(signum, frame):
        raise TimeLimit(f"took longer than {seconds:g} s")

    start = time.monotonic()
    previous = signal.signal(signal.SIGALRM, expire)
    delay, interval = signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if delay > 0:
            left = max(delay - (time.monotonic() - start), 1e-3)
            signal.setitimer(signal.ITIMER_REAL, left, interval)


def _check_api(cls) -> list[str]:
    """What is wrong with ``cls``'s template API (empty if nothing)."""
    problems = []
    for method, params in SIGNATURES.items():
        function = inspect.getattr_static(cls, method, None)
        if method == "__init__" and function is object.__init__:
            problems.append("__init__(self, lr, discount) is not defined")
            continue
        if function is None or not callable(getattr(cls, method, None)):
            problems.append(f"{method}(self, {', '.join(params)}) is not defined")
            continue
        if isinstance(function, staticmethod | classmethod):
            problems.append(f"{method} must be a plain method (with self)")
            continue
        try:
            signature = inspect.signature(function)
        except (TypeError, ValueError):
            continue  # a builtin or C function: trust it
        try:
            signature.bind(None, *params)
        except TypeError:
            shown = str(signature)
            hint = ""
            if list(signature.parameters)[:1] != ["self"] and len(
                signature.parameters
            ) == len(params):
                hint = " (missing self?)"
            problems.append(
                f"{method}{shown} cannot be called as "
                f"{method}(self, {', '.join(params)}){hint}"
            )
    return problems


def _construct(cls, lr: float, discount: float, seed: int):
    """``cls(lr, discount)``, plus ``n_actions``, ``epsilon``, ``seed`` if accepted."""
    extras = {"n_actions": 4, "epsilon": 0.1, "seed": seed}
    try:
        parameters = inspect.signature(cls).parameters
    except (TypeError, ValueError):
        parameters = {}
    accepts_any = any(p.kind is p.VAR_KEYWORD for p in parameters.values())
    kwargs = {k: v for k, v in extras.items() if k in parameters and not accepts_any}
    return cls(lr, discount, **kwargs)


class _Checked:
    """The student's agent, with every action checked before it reaches the env."""

    def __init__(self, agent, n_actions: int):
        self.agent, self.n_actions = agent, n_actions
        if callable(getattr(agent, "end_episode", None)):
            self.end_episode = agent.end_episode

    def predict(self, s):
        a = self.agent.predict(s)
        if isinstance(a, bool | np.bool_) or not isinstance(a, Integral):
            raise IllegalAction(f"predict({s!r}) returned {a!r}, not an integer")
        if not 0 <= a < self.n_actions:
            raise IllegalAction(
                f"predict({s!r}) returned {a}, not an action 0..{self.n_actions - 1}"
            )
        return int(a)

    def learn(self, s, a, r, s1, t):
        return self.agent.learn(s, a, r, s1, t)


def _evaluate(rl, checked, env, episodes: int, max_steps: int, gamma: float):
    """Goal rate, mean discounted return and one example episode, no learning."""
    if hasattr(checked.agent, "epsilon"):
        with contextlib.suppress(Exception):
            checked.agent.epsilon = 0.0
    goals, returns, example = 0, [], None
    for _ in range(episodes):
        steps = list(rl.loop.rollout(env, checked.predict, max_steps=max_steps))
        rewards = [step.r for step in steps]
        returns.append(rl.discounted_return(rewards, gamma))
        last = steps[-1]
        reached = last.terminated and last.r > 0
        goals += reached
        if example is None:
            end = (
                f"goal {last.s1}"
                if reached
                else (f"obstacle {last.s1}" if last.terminated else "time limit")
            )
            example = f"{len(steps)} steps, {end}"
    return goals / episodes, float(np.mean(returns)), example


def _grade_agent(report, rl, cls, name, path, options) -> None:
    problems = _check_api(cls)
    if not report.add(
        name,
        "API",
        not problems,
        "__init__(lr, discount), learn(s, a, r, s1, t), predict(s)"
        if not problems
        else "; ".join(problems),
    ):
        return
    o = options
    mdp = rl.examples.assignment_grid(gamma=o["discount"])
    V_star = rl.dp.value_iteration(mdp).V[mdp.index((0, 0))]
    seeds = list(o["seeds"])
    per_seed, failure = [], None
    for seed in seeds:
        random.seed(seed)
        np.random.seed(seed)
        import gymnasium

        env = gymnasium.make(ENV_ID, max_episode_steps=o["max_steps"])
        try:
            with _time_limit(o["time_limit"]):
                agent = _construct(cls, o["lr"], o["discount"], seed)
                checked = _Checked(agent, 4)
                results = rl.run_episodes(
                    checked, env, o["episodes"], max_steps=o["max_steps"], seed=seed
                )
                rate, G, example = _evaluate(
                    rl, checked, env, o["eval_episodes"], o["max_steps"], o["discount"]
                )
        except IllegalAction as err:
            failure = f"seed {seed}: illegal action: {err}"
            break
        except TimeLimit as err:
            failure = f"seed {seed}: {err}"
            break
        except Exception as err:
            failure = f"seed {seed}: {_error(err, path)}"
            break
        per_seed.append((seed, int(results["steps"].sum()), rate, G, example))
    total = len(seeds) * o["episodes"]
    if not report.add(
        name,
        "runs",
        failure is None,
        f"{total} training episodes on seeds {_span(seeds)}, no errors, actions 0..3"
        if failure is None
        else failure,
    ):
        return
    need = int(np.ceil(o["pass_fraction"] * len(seeds) - 1e-9))

    def judge(title, ok, what, show):
        passed = [row for row in per_seed if ok(row)]
        notes = [f"seed {row[0]}: {show(row)}" for row in per_seed if not ok(row)]
        detail = f"{len(passed)} of {len(seeds)} seeds {what} (need {need})"
        failed = [row[0] for row in per_seed if not ok(row)]
        report.add(name, title, len(passed) >= need, detail, notes, failed)

    judge(
        "reaches a goal",
        lambda row: row[2] >= 1.0,
        "end every evaluation episode on a goal",
        lambda row: f"{row[2]:.0%} of evaluation episodes on a goal ({row[4]})",
    )
    judge(
        "near-optimal",
        lambda row: row[3] >= V_star - o["tolerance"],
        f"within {o['tolerance']:g} of V*(start) = {V_star:.4f}",
        lambda row: f"return {row[3]:.4f} ({row[4]})",
    )
    judge(
        "step budget",
        lambda row: row[1] <= o["step_budget"],
        f"train in at most {o['step_budget']} steps",
        lambda row: f"{row[1]} training steps",
    )


def _span(seeds: Sequence[int]) -> str:
    if len(seeds) > 2 and list(seeds) == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}..{seeds[-1]}"
    return ", ".join(map(str, seeds))


def grade(
    source,
    *,
    agents: Sequence[str] = AGENTS,
    seeds: Sequence[int] = range(5),
    episodes: int = 200,
    max_steps: int = 200,
    lr: float = 0.5,
    discount: float = 0.95,
    eval_episodes: int = 5,
    tolerance: float = 0.1,
    step_budget: int = 10_000,
    pass_fraction: float = 0.8,
    time_limit: float | None = 60.0,
) -> Report:
    """Grade the agents of the file at ``path``; see the module docstring.

    Parameters
    ----------
    source : str, Path or module
        The student's ``.py`` file, or a module that holds the classes (in a
        notebook: ``import __main__`` and pass ``__main__``).
    agents : sequence of str
        Class names to grade (default the template's ``SarsaAgent``,
        ``QLearningAgent``).
    seeds : sequence of int
        One training run per seed (``env.reset(seed=...)``, ``random.seed``,
        ``numpy.random.seed``, and ``seed=`` to the constructor if it takes one).
    episodes, max_steps : int
        Training episodes per seed and the step limit of every episode (the
        lecture's 200 and 200).
    lr, discount : float
        The template's constructor arguments, alpha and gamma.
    eval_episodes : int
        Episodes from the start after training, without learning.
    tolerance : float
        How far below ``V*(start)`` (value iteration, same gamma) the mean
        discounted evaluation return may be.
    step_budget : int
        Most environment steps a seed's training may take.
    pass_fraction : float
        Share of the seeds that must pass a per-seed criterion.
    time_limit : float or None
        Seconds per seed (Unix main thread only); None: no limit.
    """
    import rlnotes as rl  # deferred: the grader's own import stays light

    seeds = [int(s) for s in seeds]
    if not seeds:
        raise ValueError("seeds must not be empty")
    for label, value in [
        ("episodes", episodes),
        ("max_steps", max_steps),
        ("eval_episodes", eval_episodes),
        ("step_budget", step_budget),
    ]:
        _checks.positive_int(label, value, allow_zero=False)
    if not 0 < pass_fraction <= 1:
        raise ValueError(f"pass_fraction must be in (0, 1], got {pass_fraction!r}")
    if not tolerance >= 0:
        raise ValueError(f"tolerance must be >= 0, got {tolerance!r}")
    if isinstance(agents, str):
        raise TypeError("agents must be a sequence of class names, not a str")
    if isinstance(source, types.ModuleType):
        module, why = source, None
        name = source.__name__
        path = Path(source.__file__) if getattr(source, "__file__", None) else None
    elif isinstance(source, str | Path):
        path = Path(source)
        name = path.name
        module, why = load_module(path)
    else:
        raise TypeError(
            f"source must be a path to a .py file or a module, got {source!r}"
        )
    options = {
        "seeds": seeds,
        "episodes": episodes,
        "max_steps": max_steps,
        "lr": _checks.unit_interval("lr", lr, open_low=True),
        "discount": _checks.unit_interval("discount", discount),
        "eval_episodes": eval_episodes,
        "tolerance": tolerance,
        "step_budget": step_budget,
        "pass_fraction": pass_fraction,
        "time_limit": time_limit,
    }
    report = Report(name)
    report.header = [
        f"rlnotes.grade: {name} on {ENV_ID}",
        f"{len(seeds)} seeds ({_span(seeds)}), {episodes} training episodes of at "
        f"most {max_steps} steps, lr={lr:g}, discount={discount:g}",
        "",
    ]
    if not report.add("", "import", module is not None, why or f"{name} imports"):
        return report
    for name in agents:
        cls = getattr(module, name, None)
        if not inspect.isclass(cls):
            found = sorted(
                k
                for k, v in vars(module).items()
                if inspect.isclass(v) and v.__module__ == module.__name__
            )
            report.add(
                name,
                "API",
                False,
                f"class {name} not found (classes in the file: "
                f"{', '.join(found) or 'none'})",
            )
            continue
        _grade_agent(report, rl, cls, name, path, options)
    return report


def main(argv: list[str] | None = None) -> int:
    """``python -m rlnotes.grade FILE [options]``: print the report, return 0 or 1."""
    parser = argparse.ArgumentParser(
        prog="python -m rlnotes.grade",
        description=f"Grade the assignment's SARSA and Q-learning agents on {ENV_ID}.",
    )
    parser.add_argument("file", help="your .py file with the agent classes")
    parser.add_argument(
        "--agent",
        action="append",
        dest="agents",
        metavar="CLASS",
        help="class to grade (repeatable; default: SarsaAgent and QLearningAgent)",
    )
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(5)))
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--lr", type=float, default=0.5)
    parser.add_argument("--discount", type=float, default=0.95)
    args = parser.parse_args(argv)
    try:
        report = grade(
            args.file,
            agents=args.agents or AGENTS,
            seeds=args.seeds,
            episodes=args.episodes,
            lr=args.lr,
            discount=args.discount,
        )
    except (TypeError, ValueError) as err:
        parser.error(str(err))
    print(report.text())
    return 0 if report.passed else 1


if __name__ == "__main__":
    sys.exit(main())
