"""Calibrate the mountain-car project's behaviour criteria: false fails and passes.

``python benchmarks/grade_mountain_car.py [--seeds 3000] [--wrong-seeds 100]``
(not part of ``make test``; about ten minutes) writes
``benchmarks/grade_mountain_car.md``.

One grader seed is :data:`~rlnotes.grading.mountain_car.RUNS` runs on Mountain Car;
through the sandbox it costs about 10 s, so thousands of seeds are simulated by
:func:`runs`, a numpy replica of the grader's task vectorised over runs (the same
dynamics, :func:`rlnotes.learn.fa.mountain_car_step`, equal to gymnasium's; the
float32 observations; the time limit; the agent of the contract and the wrong
variants of tests/submissions/mountain-car). The replica is checked against the
test submissions themselves: :func:`rlnotes.grading.mountain_car.mountain_car` on
a few grader seeds with :class:`rlnotes.grading.functions.LocalObjects`.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from calibration import above, submitted_class

from rlnotes.grading import mountain_car as mc
from rlnotes.grading.functions import LocalObjects
from rlnotes.learn.control import greedy
from rlnotes.learn.fa import (
    MOUNTAIN_CAR_HIGH,
    MOUNTAIN_CAR_LOW,
    TileCoder,
    mountain_car_step,
)

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "tests" / "submissions" / "mountain-car"
OUT = ROOT / "benchmarks" / "grade_mountain_car.md"
#: replica variant -> (its submission, is it correct?). None: wrong, but the
#: behaviour criteria are not aimed at it (the rule checks catch it).
VARIANTS = {
    None: ("pure_python", True),
    "not divided": ("not_divided", False),
    "all features": ("all_features", False),
    "no offsets": ("no_offsets", None),
    "bootstrap terminal": ("bootstrap_terminal", None),
    "other action": ("draw_twice", None),
    "q-learning": ("q_learning", None),
}
#: Grader seeds of the real submissions, to check the replica.
CHECK_SEEDS = 2
#: Runs simulated at once (the weights of 4000 runs take 62 MB).
CHUNK = 4000


def runs(n: int, mistake: str | None = None, seed: int = 0):
    """``n`` runs of the grader's task with the contract's agent or ``mistake``.

    Returns ``(first, mean)``: the first episode at the goal per run (0: none in
    the first GOAL_BY episodes, where the grader stops) and the mean length of
    episodes FROM..EPISODES (nan for a stopped run).
    """
    coder = TileCoder(MOUNTAIN_CAR_LOW, MOUNTAIN_CAR_HIGH, 8, 8)
    if mistake == "no offsets":
        coder.offsets = np.zeros_like(coder.offsets)
    rate = mc.CAR_ALPHA / (1 if mistake == "not divided" else coder.tilings)
    rng = np.random.default_rng(seed)
    w = np.zeros((n, 3, coder.n_features))
    rows, acts = np.arange(n), np.arange(3)[None, :, None]
    steps = np.zeros((n, mc.EPISODES), dtype=np.int64)
    first = np.zeros(n, dtype=np.int64)
    episode, t = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)

    def tiles_of(p, v):  # the agent sees gymnasium's float32 observations
        return coder.encode(p.astype(np.float32) * 1.0, v.astype(np.float32) * 1.0)

    def q_all(tiles, r=rows):
        return w[r[:, None, None], acts, tiles[:, None, :]].sum(axis=2)

    pos, vel = rng.uniform(-0.6, -0.4, n), np.zeros(n)
    tiles = tiles_of(pos, vel)
    A = greedy(q_all(tiles), rng)
    live = np.ones(n, dtype=bool)
    with np.errstate(all="ignore"):  # the wrong steps overflow
        while live.any():
            q_sa = w[rows[:, None], A[:, None], tiles].sum(axis=1)
            pos, vel, term = mountain_car_step(pos, vel, A)
            t += 1
            end = term | (t >= mc.LIMIT)
            tiles1 = tiles_of(pos, vel)
            q1 = q_all(tiles1)
            A1 = greedy(q1, rng)
            boot = greedy(q1, rng) if mistake == "other action" else A1
            b = q1.max(axis=1) if mistake == "q-learning" else q1[rows, boot]
            stop = term & (mistake != "bootstrap terminal")
            delta = rate * (-1.0 + np.where(stop, 0.0, b) - q_sa) * live
            if mistake == "all features":
                w[rows, A, :] += delta[:, None]
            else:
                w[rows[:, None], A[:, None], tiles] += delta[:, None]
            done = np.flatnonzero(end & live)
            steps[done, episode[done]] = t[done]
            reached = done[term[done] & (first[done] == 0)]
            first[reached] = episode[reached] + 1
            episode[done] += 1
            live &= episode < mc.EPISODES
            live &= (episode < mc.GOAL_BY) | (first > 0)
            fresh = np.flatnonzero(end)
            pos[fresh], vel[fresh], t[fresh] = rng.uniform(-0.6, -0.4, fresh.size), 0, 0
            tiles1[fresh] = tiles_of(pos[fresh], vel[fresh])
            A1[fresh] = greedy(q_all(tiles1[fresh], fresh), rng)
            tiles, A = tiles1, A1
    mean = np.where(first > 0, steps[:, mc.FROM - 1 :].mean(axis=1), np.nan)
    return first, mean


def verdicts(first, mean, n_seeds: int):
    """Per grader seed (RUNS runs each): goal passed, the mean steps."""
    first = first[: n_seeds * mc.RUNS].reshape(n_seeds, mc.RUNS)
    mean = mean[: n_seeds * mc.RUNS].reshape(n_seeds, mc.RUNS)
    goal = ((first > 0) & (first <= mc.GOAL_BY)).all(axis=1)
    return goal, mean.mean(axis=1)


def check_submission(name: str) -> str:
    """The real submission on CHECK_SEEDS grader seeds, in this process."""
    cls = submitted_class(SUBMISSIONS, name, "TileSarsa")
    firsts, means, errors = [], [], 0
    for seed in range(CHECK_SEEDS):
        try:
            out = mc.mountain_car(LocalObjects(cls), seed=seed)
        except (ArithmeticError, LookupError, ValueError):
            errors += 1  # the weights diverged and the agent failed
            continue
        firsts += out.first_goal.tolist()
        if (out.first_goal > 0).all():
            means.append(out.mean_steps())
    reached = np.array(firsts) > 0
    text = (
        f"first goal {np.mean(np.array(firsts)[reached]):.2f}" if reached.any() else ""
    )
    text += f"; mean steps {np.mean(means):.0f}" if means else ""
    text += f"; {errors} seeds raised" if errors else ""
    return text or "never reached the goal"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3000)
    parser.add_argument("--wrong-seeds", type=int, default=100)
    args = parser.parse_args()
    start = time.perf_counter()
    rows = []
    for mistake, (name, correct) in VARIANTS.items():
        n_seeds = args.seeds if correct else args.wrong_seeds
        n = n_seeds * mc.RUNS
        parts = [
            runs(min(CHUNK, n - k), mistake, seed=1000 * len(rows) + k)
            for k in range(0, n, CHUNK)
        ]
        first, mean = (np.concatenate(x) for x in zip(*parts, strict=True))
        goal, steps = verdicts(first, mean, n_seeds)
        passed = goal & (steps <= mc.STEPS)
        hist = np.bincount(first, minlength=mc.GOAL_BY + 1)
        p_steps = above(steps[goal], mc.STEPS) if goal.sum() > 1 else 0.0
        if correct:
            # a run misses the goal with (misses or, if none, 3) / runs
            p = f"{mc.RUNS * (hist[0] or 3) / first.size + p_steps:.1e}"
            kind, verdict = "correct", f"fails {int((~passed).sum())}"
        else:
            # every one of the RUNS runs must reach the goal: p_run ** RUNS
            p_run = (first.size - hist[0] or 3) / first.size
            p = f"{p_run**mc.RUNS * (1 - p_steps if goal.sum() > 1 else 1):.1e}"
            p = "-" if correct is None else p
            kind = "wrong" if correct is False else "wrong, not aimed at"
            verdict = f"passes {int(passed.sum())}"
        reached = steps[goal]
        per_seed = (
            f"{reached.mean():.0f} ± {reached.std(ddof=1):.0f} "
            f"(max {reached.max():.0f})"
            if reached.size > 1
            else "-"
        )
        rows.append(
            f"| {name} ({kind}) | {' / '.join(map(str, hist[1:].tolist()))} / "
            f"{hist[0]} | {per_seed} | {verdict} of {n_seeds} | {p} | "
            f"{check_submission(name)} |"
        )
        print(rows[-1], flush=True)
    lines = [
        "# The mountain-car project: calibration of its behaviour criteria",
        "",
        f"`python benchmarks/grade_mountain_car.py --seeds {args.seeds} "
        f"--wrong-seeds {args.wrong_seeds}`. A grader seed is {mc.RUNS} runs of "
        f"{mc.EPISODES} episodes on MountainCar-v0 cut at {mc.LIMIT} steps (8 "
        f"tilings of 8 x 8 tiles, alpha {mc.CAR_ALPHA:g}, epsilon "
        f"{mc.CAR_EPSILON:g}, gamma {mc.CAR_DISCOUNT:g}); *goal* passes if every "
        f"run reaches the goal within its first {mc.GOAL_BY} episodes, *steps* if "
        f"the mean length of episodes {mc.FROM}-{mc.EPISODES} is at most "
        f"{mc.STEPS}. Simulated by the numpy replica `runs` ({args.seeds} seeds "
        f"of the correct agent, {args.wrong_seeds} of each wrong one).",
        "",
        "Columns: the runs whose first goal came in episode 1 / 2 / ... / "
        f"{mc.GOAL_BY} / never (within {mc.GOAL_BY}); per seed that passed goal, "
        "the mean steps of episodes "
        f"{mc.FROM}-{mc.EPISODES} (mean ± sd); the seeds with the wrong verdict; "
        "P(wrong verdict): for the correct agent, RUNS x the chance that one run "
        "misses the goal (3 / runs, the 95 % bound, when none did) plus the normal "
        "tail of steps; for a wrong one, the chance that one run reaches the goal "
        "(3 / runs when none did) to the power RUNS, times the normal tail of "
        "steps. The last column: the "
        f"test submission itself on {CHECK_SEEDS} grader seeds through "
        "`mountain_car` (LocalObjects), to check the replica.",
        "",
        "| agent | first goal in episode | steps per seed | seeds | "
        "P(wrong verdict) | the submission |",
        "|---|---|---|---|---|---|",
        *rows,
        "",
        "The behaviour criteria aim at the agents that do not learn: alpha not "
        "divided by the tilings (q moves 8 times too far; the weights diverge, and "
        "the submission raises once they are nan) and the step on all features. "
        "The other wrong agents learn Mountain Car about as well as the correct "
        "one (at epsilon 0 SARSA and Q-learning choose alike) or a little worse "
        "(no offsets): their rule checks fail them.",
        "",
        f"Run time: {time.perf_counter() - start:.0f} s.",
        "",
    ]
    OUT.write_text("\n".join(lines))


if __name__ == "__main__":
    main()
