"""Calibrate the policy-values project's tolerance: margins of right and wrong answers.

``python benchmarks/grade_policy_values.py [--seeds 200]`` (not part of ``make
test``; a few minutes) writes ``benchmarks/grade_policy_values.md``. The grader's
verdict is not random (its cases come from one fixed seed), so the question is
whether the tolerance and the cases are a lucky draw. In this process, without
the sandbox, every submission of tests/submissions/policy-values named below
answers the cases of ``policy_values.cases(seed)`` for each of ``--seeds``
seeds (seed 3 is the grader's); per seed the worst ratio ``error / tolerance``
over its cases and the verdict of the value criteria (every case within the
tolerance, and the advantage averaging to 0). A correct submission must pass on
every seed with its worst ratio far below 1; a wrong one must fail on every seed,
and its *best* case shows how close one answer comes to the tolerance.
"""

from __future__ import annotations

import argparse
import importlib.util
import time
from pathlib import Path

import numpy as np
from calibration import write

from rlnotes.grading import policy_values as pv
from rlnotes.grading.sandbox import SubmissionError

ROOT = Path(__file__).resolve().parents[1]
SUBMISSIONS = ROOT / "tests" / "submissions" / "policy-values"
OUT = ROOT / "benchmarks" / "grade_policy_values.md"
#: submission -> is it correct?
SUBMITTED = {
    "solve": True,
    "iterate": True,
    "pure_python": True,
    "ignores_gamma": False,
    "most_likely_action": False,
    "transposed": False,
    "max_of_q": False,
    "next_state_reward": False,
    "ten_sweeps": False,
}


def function(name: str):
    """The submission's function, called as the grader calls it in the sandbox:
    ``f(*args, what=...)``, an exception of the submission a SubmissionError."""
    spec = importlib.util.spec_from_file_location(name, SUBMISSIONS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)

    def call(*args, what):
        try:
            return module.policy_values(*args)
        except Exception as err:  # noqa: BLE001 - the submission's, as in the child
            raise SubmissionError(f"{what}: {type(err).__name__}: {err}") from None

    return call


def ratio(case, V, Q) -> float:
    """The largest of ``|V - V_pi|``, ``|Q - Q_pi|`` (graded entries) and the
    advantage's mean under pi, each over its tolerance."""
    _, _, _, _, pi, allowed, _ = case
    V_pi, Q_pi = pv.expected(*case[1:6])
    scale = pv.TOLERANCE * (1 + np.abs(V_pi).max())
    values = max(np.abs(V - V_pi).max(), np.abs(Q - Q_pi)[allowed].max()) / scale
    mean = (pi * np.where(pi > 0, Q - V[:, None], 0.0)).sum(axis=1)
    return float(
        max(values, np.abs(mean).max() / (pv.TOLERANCE * (1 + np.abs(V).max())))
    )


def seed_result(f, seed: int) -> tuple[bool, list[float]]:
    """``(passes, ratios)`` over the cases of one seed (``inf``: no usable
    answer, the submission raised or returned the wrong shapes)."""
    passes, out = True, []
    for rows in pv.cases(seed).values():
        for case in rows:
            got = pv.returned(f, case)
            if isinstance(got, str):
                passes = False
                out.append(np.inf)
                continue
            passes &= pv.check_case(case, *got, explain=False) == ""
            passes &= pv.advantage(case, *got) == ""
            out.append(ratio(case, *got))
    return passes, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=200)
    args = parser.parse_args()
    start = time.perf_counter()
    rows = []
    seeds = sorted({pv.SEED, *range(args.seeds)})
    for name, correct in SUBMITTED.items():
        f = function(name)
        with np.errstate(all="ignore"):
            results = [seed_result(f, seed) for seed in seeds]
        passed = sum(p for p, _ in results)
        r = np.array([x for _, rs in results for x in rs])
        worst = np.array([max(rs) for _, rs in results])
        if correct:
            verdict = f"fails {len(seeds) - passed}"
            margin = f"largest error {r.max():.1e} x the tolerance"
        else:
            verdict = f"passes {passed}"
            wrong = r[r > 1]
            margin = (
                f"{(r <= 1).sum()} of {r.size} answers right by chance; the "
                f"closest wrong one {wrong.min():.3g} x the tolerance; the "
                f"worst answer of a seed at least {worst.min():.3g} x"
            )
        kind = "correct" if correct else "wrong"
        rows.append(f"| {name} ({kind}) | {verdict} of {len(seeds)} | {margin} |")
        print(rows[-1], flush=True)
    intro = (
        f"`python benchmarks/grade_policy_values.py --seeds {args.seeds}`: each "
        f"submission on the cases of {len(seeds)} seeds of `policy_values.cases` "
        f"(the grader's seed {pv.SEED} among them; each seed: the student MDP's 4 "
        f"cases, {len(pv.DISCOUNTED)} random MDPs with gamma < 1, "
        f"{len(pv.UNDISCOUNTED)} with gamma = 1). A submission passes a seed if "
        f"every V(s) and graded Q(s, a) lies within {pv.TOLERANCE:g} * (1 + max |V|) "
        "and its advantage averages to 0 under pi within the same tolerance. The "
        "verdict on a seed is exact (no sampling): the counts are the false fails "
        "of the correct submissions and the false passes of the wrong ones. The "
        "margin, in multiples of the tolerance (the error of V, Q or the "
        "advantage, whichever is largest; inf: the submission raised or returned "
        "no usable answer): for a correct submission its largest error over all "
        "cases and seeds; for a wrong one the answers that are right by chance "
        "(gamma = 0.9 for a submission that always uses 0.9; 10 sweeps of a policy "
        "whose episodes end within 10 steps), the smallest error of a wrong answer "
        "(how close the mistake comes to the tolerance) and the smallest over seeds "
        "of a seed's worst answer (what decides the verdict)."
    )
    header = ("submission", "seeds", "margin")
    title = "The policy-values project: calibration of its tolerance"
    write(OUT, title, [intro, (header, rows)], start)


if __name__ == "__main__":
    main()
