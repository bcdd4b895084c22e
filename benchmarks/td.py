"""Timing of the TD core: the prediction functions of ``rlnotes.learn.td`` and the
sweeps of ``rlnotes.learn.traces`` (Figures 7.2 and 12.6).

One run steps a gymnasium env (the 19-state walk); ``runs=`` samples the model with
numpy; the sweeps update every (n or lambda, alpha, run) at once. Median seconds of
``--repeats`` interleaved repeats. A benchmark, not a test: the numbers depend on the
machine and its load; compare two versions of the package side by side
(``PYTHONPATH=... python benchmarks/td.py``).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import rlnotes as rl
from rlnotes import experiments, td


def cases() -> dict:
    walk = rl.examples.random_walk_chain()
    env, pi = rl.envs.MDPEnv(walk, start=10), rl.uniform_policy(walk)
    kw = dict(gamma=1.0, seed=0)
    return {
        "td0, 1 run x 300 episodes": lambda: td.td0_prediction(
            env, pi, 300, alpha=0.1, **kw
        ),
        "n-step n=4, 1 run x 300": lambda: td.n_step_td_prediction(
            env, pi, 300, n=4, alpha=0.1, **kw
        ),
        "n-step n=64, 1 run x 300": lambda: td.n_step_td_prediction(
            env, pi, 300, n=64, alpha=0.1, **kw
        ),
        "TD(0.8), 1 run x 300": lambda: td.td_lambda_prediction(
            env, pi, 300, lam=0.8, alpha=0.1, **kw
        ),
        "td0, 200 runs x 100": lambda: td.td0_prediction(
            env, pi, 100, alpha=0.1, runs=200, history=True, **kw
        ),
        "n-step n=4, 200 runs x 100": lambda: td.n_step_td_prediction(
            env, pi, 100, n=4, alpha=0.1, runs=200, history=True, **kw
        ),
        "n-step n=64, 200 runs x 100": lambda: td.n_step_td_prediction(
            env, pi, 100, n=64, alpha=0.1, runs=200, history=True, **kw
        ),
        "TD(0.8), 200 runs x 100": lambda: td.td_lambda_prediction(
            env, pi, 100, lam=0.8, alpha=0.1, runs=200, history=True, **kw
        ),
        "figure_7_2_sweep()": experiments.figure_7_2_sweep,
        "figure_12_6()": experiments.figure_12_6,
        "figure_12_6(replacing)": lambda: experiments.figure_12_6(traces="replacing"),
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    runs = cases()
    times = {name: [] for name in runs}
    for _ in range(args.repeats):
        for name, f in runs.items():
            start = time.perf_counter()
            f()
            times[name].append(time.perf_counter() - start)
    print(f"| case | median s ({args.repeats} repeats) |\n|---|---|")
    for name, t in times.items():
        print(f"| {name} | {statistics.median(t):.3f} |")
    print(f"numpy {np.__version__}, rlnotes from {rl.__file__}")


if __name__ == "__main__":
    main()
