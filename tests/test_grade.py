"""The assignment's autograder, ``python -m rlnotes.grade`` (rlnotes.grade)."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from rlnotes import grade

CORRECT = """
import numpy as np


class Agent:
    def __init__(self, lr, discount, n_actions=4, epsilon=0.1, seed=None):
        self.lr, self.discount, self.epsilon = lr, discount, epsilon
        self.n_actions = n_actions
        self.Q = np.zeros((10, 10, n_actions))
        self.rng = np.random.default_rng(seed)
        self.next = None

    def choose(self, s):
        if self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.n_actions))
        q = self.Q[s]
        best = np.flatnonzero(q == q.max())
        return int(best[0]) if len(best) == 1 else int(self.rng.choice(best))

    def predict(self, s):
        pending, self.next = self.next, None
        if pending is not None and pending[0] == s:
            return pending[1]
        return self.choose(s)

    def learn(self, s, a, r, s1, t):
        target = r if t else r + self.discount * self.bootstrap(s1)
        self.Q[s][a] += self.lr * (target - self.Q[s][a])


class QLearningAgent(Agent):
    def bootstrap(self, s1):
        return self.Q[s1].max()


class SarsaAgent(Agent):
    def bootstrap(self, s1):
        a1 = self.choose(s1)
        self.next = (s1, a1)
        return self.Q[s1][a1]


if __name__ == "__main__":
    raise SystemExit("the grader imports the file; this must not run")
"""

BROKEN = """
import random


class QLearningAgent:  # runs, but returns 4, which is not an action
    def __init__(self, lr, discount):
        pass

    def learn(self, s, a, r, s1, t):
        pass

    def predict(self, s):
        return random.randint(0, 4)


class SarsaAgent:  # the template's slip: predict without self
    def __init__(self, lr, discount):
        pass

    def learn(self, s, a, r, s1, t):
        pass

    def predict(s):
        return 0
"""


def write(tmp_path, source, name="my_agent.py"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(source), encoding="utf-8")
    return path


def verdicts(report):
    return {(c.agent, c.name): c.passed for c in report.criteria}


def test_a_correct_agent_passes_every_criterion(tmp_path, capsys):
    path = write(tmp_path, CORRECT)
    report = grade.grade(path)
    assert report.passed, report.text()
    names = [c.name for c in report.criteria if c.agent == "QLearningAgent"]
    assert names == ["API", "runs", "reaches a goal", "near-optimal", "step budget"]
    assert {c.agent for c in report.criteria} == {"", "SarsaAgent", "QLearningAgent"}
    assert grade.main([str(path)]) == 0
    out = capsys.readouterr().out
    assert out.count("PASS  ") == 11 and "FAIL" not in out
    assert out.rstrip().endswith("RESULT: PASS (all 11 criteria)")
    assert "V*(start) = 0.8574" in out  # gamma^3: the 4-step path to (2, 2)


def test_a_broken_agent_fails_with_reasons(tmp_path, capsys):
    path = write(tmp_path, BROKEN)
    report = grade.grade(path)
    assert not report.passed
    assert verdicts(report) == {
        ("", "import"): True,
        ("SarsaAgent", "API"): False,
        ("QLearningAgent", "API"): True,
        ("QLearningAgent", "runs"): False,
    }
    text = report.text()
    assert "predict(s) cannot be called as predict(self, s) (missing self?)" in text
    assert "illegal action" in text and "returned 4, not an action 0..3" in text
    assert grade.main([str(path)]) == 1
    assert "RESULT: FAIL (2 of 4 criteria failed)" in capsys.readouterr().out


@pytest.mark.parametrize(
    "source, expected",
    [
        ("class SarsaAgent(\n", "SyntaxError: '(' was never closed (line 1)"),
        ("import no_such_package_xyz\n", "ModuleNotFoundError: No module named"),
        ("x = 1 / 0\n", "ZeroDivisionError: division by zero (line 1: x = 1 / 0)"),
        ("import sys\nsys.exit(3)\n", "SystemExit: 3 (line 2: sys.exit(3))"),
    ],
)
def test_a_file_that_does_not_import_is_reported(tmp_path, capsys, source, expected):
    path = write(tmp_path, source)
    report = grade.grade(path)
    assert verdicts(report) == {("", "import"): False}
    assert expected in report.text()
    assert grade.main([str(path)]) == 1
    captured = capsys.readouterr()
    assert "Traceback" not in captured.out + captured.err
    assert expected in captured.out


def test_missing_files_and_classes(tmp_path):
    report = grade.grade(tmp_path / "absent.py")
    assert "no such file" in report.text() and not report.passed
    path = write(tmp_path, "class Agent:\n    pass\n")
    report = grade.grade(path)
    assert verdicts(report) == {
        ("", "import"): True,
        ("SarsaAgent", "API"): False,
        ("QLearningAgent", "API"): False,
    }
    assert "class SarsaAgent not found (classes in the file: Agent)" in report.text()


def test_an_agent_that_raises_or_learns_nothing(tmp_path):
    source = CORRECT.replace(
        "    def learn(self, s, a, r, s1, t):\n",
        "    def learn(self, s, a, r, s1, t):\n        if s == (2, 1):\n"
        "            raise KeyError(s)\n",
    )
    report = grade.grade(write(tmp_path, source), agents=["QLearningAgent"])
    runs = next(c for c in report.criteria if c.name == "runs")
    assert not runs.passed and "KeyError: (2, 1) (line " in runs.detail
    # learning switched off: acts epsilon-greedily on Q = 0, i.e. at random
    idle = CORRECT.replace("self.Q[s][a] += ", "_ = ")
    report = grade.grade(write(tmp_path, idle, "idle.py"), seeds=[0, 1])
    assert verdicts(report)[("QLearningAgent", "runs")]
    assert not verdicts(report)[("QLearningAgent", "reaches a goal")]
    assert not verdicts(report)[("QLearningAgent", "near-optimal")]


def test_a_run_that_hangs_hits_the_time_limit(tmp_path):
    source = BROKEN.replace(
        "return random.randint(0, 4)", "while True:\n            pass"
    )
    report = grade.grade(
        write(tmp_path, source), agents=["QLearningAgent"], time_limit=0.5
    )
    runs = next(c for c in report.criteria if c.name == "runs")
    assert not runs.passed and "took longer than 0.5 s" in runs.detail


def test_the_step_budget_and_the_tolerance_are_criteria(tmp_path):
    path = write(tmp_path, CORRECT)
    report = grade.grade(
        path, agents=["QLearningAgent"], step_budget=100, tolerance=0.0, seeds=[0, 1]
    )
    found = verdicts(report)
    assert not found[("QLearningAgent", "step budget")]
    assert found[("QLearningAgent", "near-optimal")]  # greedy path is optimal
    failed = {c.name: c.failed_seeds for c in report.criteria}
    assert failed["step budget"] == (0, 1) and failed["near-optimal"] == ()


def test_a_criterion_can_pass_with_failed_seeds(tmp_path):
    """failed_seeds names the seeds that missed a per-seed criterion, also when it
    passes on the others (pass_fraction)."""
    path = write(tmp_path, CORRECT)
    seeds = [0, 1, 2]
    every = grade.grade(path, agents=["QLearningAgent"], seeds=seeds, step_budget=1)
    budget = next(c for c in every.criteria if c.name == "step budget")
    assert not budget.passed and budget.failed_seeds == (0, 1, 2)
    steps = {int(n.split()[1][:-1]): int(n.split()[2]) for n in budget.notes}
    assert sorted(steps) == seeds and len(set(steps.values())) == 3
    middle = sorted(steps.values())[1]  # two seeds meet it, one does not
    report = grade.grade(
        path, agents=["QLearningAgent"], seeds=seeds, step_budget=middle,
        pass_fraction=0.6,
    )  # fmt: skip
    budget = next(c for c in report.criteria if c.name == "step budget")
    over = tuple(s for s in seeds if steps[s] > middle)
    assert budget.passed and len(over) == 1 and budget.failed_seeds == over
    assert budget.notes == (f"seed {over[0]}: {steps[over[0]]} training steps",)


@pytest.mark.parametrize(
    "kwargs, error",
    [
        ({"seeds": []}, ValueError),
        ({"episodes": 0}, ValueError),
        ({"pass_fraction": 1.5}, ValueError),
        ({"tolerance": -1}, ValueError),
        ({"agents": "SarsaAgent"}, TypeError),
    ],
)
def test_bad_options_raise(tmp_path, kwargs, error):
    with pytest.raises(error):
        grade.grade(write(tmp_path, CORRECT), **kwargs)


def test_runs_as_a_module(tmp_path):
    path = write(tmp_path, "import no_such_package_xyz\n")
    done = subprocess.run(
        [sys.executable, "-m", "rlnotes.grade", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 1
    assert "FAIL  import" in done.stdout and "Traceback" not in done.stderr


def test_a_module_can_be_graded_directly(tmp_path):
    import types

    module = types.ModuleType("notebook")
    exec(compile(textwrap.dedent(CORRECT), "<notebook>", "exec"), module.__dict__)
    report = grade.grade(module, agents=["QLearningAgent"], seeds=[0, 1])
    assert report.passed, report.text()
    assert report.text().startswith("rlnotes.grade: notebook on rlnotes/Assignment-v0")
    with pytest.raises(TypeError, match="path to a .py file or a module"):
        grade.grade(3)
