"""``make bench``: rlnotes against pymdptoolbox, QuantEcon and the hardware floor.

Not a test: it times, in one process, each case side by side with interleaved
repeats and reports medians. Every value iteration stops on the same rule,
``max_s |V_{k+1}(s) - V_k(s)| < 1e-8`` with gamma 0.95 (pymdptoolbox's own rule is
the span of ``V_{k+1} - V_k``; we set its threshold to 1e-8 too). The *floor* is
the number of sweeps rlnotes needed times one bare sweep
``(R + gamma * (P_csr @ V)).reshape(S, A).max(1)``; for policy iteration it is
the number of evaluations times one ``spsolve`` of ``I - gamma P_pi`` plus one
sweep. Writes the table to ``benchmarks/results.md`` (the README's "Benchmarks").

Usage: ``python benchmarks/run.py [--repeats N] [--quick]``.
"""

from __future__ import annotations

import argparse
import os

# One BLAS thread: on a small shared machine OpenBLAS's spinning threads make a
# 200 x 200 solve 100x slower (measured), which would time the contention, not
# the algorithm. Set before numpy is imported; the same for every library.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
import platform  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402

import rlnotes as rl  # noqa: E402

HERE = Path(__file__).resolve().parent
GAMMA = 0.95
TOL = 1e-8
#: A peer whose single run takes longer than this (s) is not repeated.
BUDGET = 30.0
#: Cases a peer is not run on, with the reason shown in the table. pymdptoolbox
#: loops over the actions with scipy.sparse products and checks its input in
#: Python: a first full run measured 788 s for forest S=1e4 on this machine.
_SLOW = "not run: > 10 min here (788 s measured for forest S=10000)"
SKIP = {
    ("pymdptoolbox", case): _SLOW
    for case in (
        "forest S=10000, VI",
        "random sparse S=10000 (<= 5 successors), VI",
        "random sparse S=100000 (<= 5 successors), VI",
        "100x100 grid via rl.grid.build (S=10000), build + VI",
        "300x300 grid via rl.grid.build (S=90000), build + VI",
    )
}


# --- models ------------------------------------------------------------------------


def forest(S: int, r1: float = 4.0, r2: float = 2.0, p: float = 0.1):
    """pymdptoolbox's forest-management MDP (``mdptoolbox.example.forest``) as CSR
    ``(S*A, S)`` (row ``s*A + a``) and ``R (S, A)``; action 0 waits, 1 cuts."""
    s = np.arange(S)
    rows = np.concatenate([2 * s, 2 * s, 2 * s + 1])
    cols = np.concatenate(
        [np.zeros(S, int), np.minimum(s + 1, S - 1), np.zeros(S, int)]
    )
    vals = np.concatenate([np.full(S, p), np.full(S, 1 - p), np.ones(S)])
    P = sp.csr_array((vals, (rows, cols)), shape=(2 * S, S))
    P.sum_duplicates()
    R = np.zeros((S, 2))
    R[S - 1, 0] = r1
    R[1:, 1] = 1.0
    R[S - 1, 1] = r2
    return P, R


def random_sparse(S: int, A: int = 3, successors: int = 5, seed: int = 0):
    """Each (s, a) moves to 1..``successors`` random states (Dirichlet weights)."""
    rng = np.random.default_rng(seed)
    k = rng.integers(1, successors + 1, size=S * A)
    rows = np.repeat(np.arange(S * A), k)
    cols = rng.integers(0, S, size=k.sum())
    w = rng.exponential(size=k.sum())
    w /= np.bincount(rows, weights=w)[rows]
    P = sp.csr_array((w, (rows, cols)), shape=(S * A, S))
    P.sum_duplicates()
    P.data /= np.repeat(P.sum(axis=1), np.diff(P.indptr))  # exact row sums
    return P, rng.uniform(-1, 1, size=(S, A))


def open_grid(n: int):
    rows = ["S" + "." * (n - 1)] + ["." * n] * (n - 2) + ["." * (n - 1) + "G"]
    return rl.grid.build(
        rows, step_reward=-1.0, terminals={"G": 0.0}, slip=0.2, gamma=GAMMA
    )


# --- solvers ---------------------------------------------------------------------


def floor_vi(P, R, sweeps: int) -> Callable[[], None]:
    S, A = R.shape
    flat = R.ravel()

    def run():
        V = np.zeros(S)
        for _ in range(sweeps):
            V = (flat + GAMMA * (P @ V)).reshape(S, A).max(1)

    return run


def floor_pi(P, R, pi_actions, evaluations: int) -> Callable[[], None]:
    S, A = R.shape
    rows = np.arange(S) * A + pi_actions
    P_pi, R_pi = P[rows], R.ravel()[rows]
    M = (sp.identity(S, format="csc") - GAMMA * P_pi).tocsc()
    flat = R.ravel()

    def run():
        for _ in range(evaluations):
            V = spla.spsolve(M, R_pi)
            (flat + GAMMA * (P @ V)).reshape(S, A).max(1)

    return run


def mdptoolbox_solver(P, R, method: str, dense: bool):
    import mdptoolbox.mdp as mdp

    S, A = R.shape
    P = sp.csr_array(P)
    per_action = [P[a::A] for a in range(A)]
    if dense:
        per_action = np.array([m.toarray() for m in per_action])
    else:
        per_action = [sp.csr_matrix(m) for m in per_action]

    def run():
        if method == "vi":
            solver = mdp.ValueIteration(per_action, R, GAMMA, max_iter=10**6)
            solver.thresh, solver.max_iter = TOL, 10**6
        else:
            solver = mdp.PolicyIteration(per_action, R, GAMMA, max_iter=10**6)
        solver.run()
        return solver

    return run


def quantecon_solver(P, R, method: str):
    from quantecon.markov import DiscreteDP

    S, A = R.shape
    s_idx, a_idx = np.divmod(np.arange(S * A), A)
    ddp = DiscreteDP(R.ravel(), sp.csr_matrix(P), GAMMA, s_idx, a_idx)
    epsilon = TOL * 2 * GAMMA / (1 - GAMMA)  # its rule: max|dV| < eps (1-b) / 2b

    def run():
        if method == "vi":
            return ddp.solve("value_iteration", epsilon=epsilon, max_iter=10**7)
        return ddp.solve("policy_iteration", max_iter=10**6)

    return run


# --- timing ---------------------------------------------------------------------


def measure(runs: dict[str, Callable], repeats: int) -> dict[str, object]:
    """Median seconds of each run, interleaved; an exception is recorded instead."""
    times: dict[str, list[float]] = {name: [] for name in runs}
    failed: dict[str, str] = {}
    for r in range(repeats):
        for name, run in runs.items():
            if name in failed or (r > 0 and times[name] and times[name][0] > BUDGET):
                continue
            t = time.perf_counter()
            try:
                run()
            except Exception as err:  # a peer that cannot run: say so in the table
                failed[name] = f"{type(err).__name__}: {str(err)[:60]}"
                continue
            times[name].append(time.perf_counter() - t)
    return {name: failed.get(name) or statistics.median(times[name]) for name in runs}


def fmt(x) -> str:
    if isinstance(x, str):
        return x if x.startswith("not run") else f"fails ({x})"
    if x is None:
        return ""
    return f"{x:.3g} s" if x >= 1e-3 else f"{x * 1e3:.3g} ms"


def ratio(a, b) -> str:
    if isinstance(a, float) and isinstance(b, float) and b > 0:
        return f"{a / b:.2f}"
    return "n/a"


def mdp_cases(quick: bool):
    sizes = dict(
        forest_small=1000, forest_big=10_000, rand_small=10_000, rand_big=100_000
    )
    if quick:
        sizes = dict(forest_small=200, forest_big=1000, rand_small=1000, rand_big=5000)
    yield (
        f"forest S={sizes['forest_small']}, VI",
        forest(sizes["forest_small"]),
        "vi",
        True,
    )
    yield (
        f"forest S={sizes['forest_small']}, PI",
        forest(sizes["forest_small"]),
        "pi",
        True,
    )
    yield (
        f"forest S={sizes['forest_big']}, VI",
        forest(sizes["forest_big"]),
        "vi",
        False,
    )
    yield (
        f"random sparse S={sizes['rand_small']} (<= 5 successors), VI",
        random_sparse(sizes["rand_small"]),
        "vi",
        False,
    )
    yield (
        f"random sparse S={sizes['rand_big']} (<= 5 successors), VI",
        random_sparse(sizes["rand_big"]),
        "vi",
        False,
    )


def run_mdp_cases(repeats: int, quick: bool) -> list[dict]:
    table = []
    for name, (P, R), method, dense_peer in mdp_cases(quick):
        mdp = rl.MDP(P, R, GAMMA)
        if method == "vi":
            probe = rl.dp.value_iteration(mdp, theta=TOL)
            ours = lambda mdp=mdp: rl.dp.value_iteration(mdp, theta=TOL)  # noqa: E731
            floor = floor_vi(P, R, probe.iterations)
        else:
            probe = rl.dp.policy_iteration(mdp)
            ours = lambda mdp=mdp: rl.dp.policy_iteration(mdp)  # noqa: E731
            floor = floor_pi(P, R, probe.policy.argmax(1), probe.iterations)
        runs = {
            "rlnotes": ours,
            "pymdptoolbox": mdptoolbox_solver(P, R, method, dense_peer),
            "quantecon": quantecon_solver(P, R, method),
            "floor": floor,
        }
        skipped = {k: SKIP[k, name] for k in runs if (k, name) in SKIP}
        result = measure({k: v for k, v in runs.items() if k not in skipped}, repeats)
        result.update(skipped)
        result.update(case=name, iterations=probe.iterations)
        table.append(result)
        print(
            f"  {name}: " + ", ".join(f"{k} {fmt(result[k])}" for k in runs), flush=True
        )
    return table


GRID_SCRIPT = """
import resource, sys, time
sys.path.insert(0, {here!r})
from run import open_grid, TOL
import rlnotes as rl
t = time.perf_counter()
mdp = open_grid({n})
built = time.perf_counter() - t
result = rl.dp.value_iteration(mdp, theta=TOL)
total = time.perf_counter() - t
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(built, total, result.iterations, rss)
"""


def run_grid_cases(repeats: int, quick: bool) -> list[dict]:
    """Build + solve in a fresh process each repeat (time and peak memory); the
    peers and the floor solve the same P_sa in this process."""
    table = []
    for n in (30, 60) if quick else (100, 300):
        samples = []
        for _ in range(repeats):
            out = subprocess.run(
                [sys.executable, "-c", GRID_SCRIPT.format(here=str(HERE), n=n)],
                capture_output=True,
                text=True,
                check=True,
            ).stdout.split()
            samples.append([float(x) for x in out])
        built, total, sweeps, rss_kb = (
            statistics.median(c) for c in zip(*samples, strict=True)
        )
        mdp = open_grid(n)
        P, R = mdp.P_sa, np.asarray(mdp.R)
        runs = {
            "pymdptoolbox": mdptoolbox_solver(P, R, "vi", False),
            "quantecon": quantecon_solver(P, R, "vi"),
            "floor": floor_vi(P, R, int(sweeps)),
        }
        case = f"{n}x{n} grid via rl.grid.build (S={n * n}), build + VI"
        skipped = {k: SKIP[k, case] for k in runs if (k, case) in SKIP}
        result = measure({k: v for k, v in runs.items() if k not in skipped}, repeats)
        result.update(skipped)
        result.update(
            case=case,
            rlnotes=total,
            iterations=int(sweeps),
            note=f"build {built:.2f} s, peak RSS {rss_kb / 1024:.0f} MB",
        )
        table.append(result)
        print(
            f"  {result['case']}: rlnotes {fmt(total)} ({result['note']})", flush=True
        )
    return table


# --- hooks filled by the learning-loop work -----------------------------------------


def learning_loop(repeats: int, quick: bool) -> list[str]:
    """Q-learning on CliffWalking-v1: rlnotes' run_episodes, a minimal numpy loop,
    and the bare environment (random actions), in steps per second."""
    import gymnasium as gym

    episodes = 50 if quick else 300
    alpha, eps = 0.5, 0.1

    def ours():
        env = gym.make("CliffWalking-v1")
        agent = rl.agents.QLearningAgent(alpha, 1.0, n_actions=4, epsilon=eps, seed=0)
        return int(rl.run_episodes(agent, env, episodes, seed=0)["steps"].sum())

    def minimal():
        env = gym.make("CliffWalking-v1")
        rng = np.random.default_rng(0)
        Q = np.zeros((48, 4))
        steps = 0
        for i in range(episodes):
            s, _ = env.reset(seed=0 if i == 0 else None)
            done = False
            while not done:
                q = Q[s]
                a = (
                    int(rng.integers(4))
                    if rng.random() < eps
                    else int(rng.choice(np.flatnonzero(q == q.max())))
                )
                s1, r, term, trunc, _ = env.step(a)
                Q[s, a] += alpha * (r + (0.0 if term else Q[s1].max()) - Q[s, a])
                s, done, steps = s1, term or trunc, steps + 1
        return steps

    n_env = 20_000 if quick else 100_000

    def bare():
        env = gym.make("CliffWalking-v1")
        actions = np.random.default_rng(0).integers(4, size=n_env).tolist()
        env.reset(seed=0)
        for a in actions:
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        return n_env

    rates = {}
    for name, run in (
        ("rlnotes run_episodes", ours),
        ("minimal numpy loop", minimal),
        ("bare env (random actions)", bare),
    ):
        samples = []
        for _ in range(repeats):
            t = time.perf_counter()
            steps = run()
            samples.append(steps / (time.perf_counter() - t))
        rates[name] = statistics.median(samples)
    base = rates["minimal numpy loop"]
    return [
        "| loop (CliffWalking-v1, Q-learning) | steps/s | / minimal loop |",
        "|---|---|---|",
        *(f"| {k} | {v:,.0f} | {v / base:.2f} |" for k, v in rates.items()),
    ]


def import_time(repeats: int) -> list[str]:
    """``import rlnotes`` in a fresh interpreter, minus the interpreter's start-up."""

    def wall(code):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        return time.perf_counter() - t

    n = max(3, repeats)
    base = statistics.median(wall("pass") for _ in range(n))
    full = statistics.median(wall("import rlnotes") for _ in range(n))
    return [f"`import rlnotes`: {full - base:.2f} s (median of {n}, start-up excluded)"]


# --- report ---------------------------------------------------------------------------


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="small sizes (smoke run)")
    args = parser.parse_args(argv)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"make bench: {args.repeats} interleaved repeats, medians", flush=True)
    rows = run_mdp_cases(args.repeats, args.quick) + run_grid_cases(
        args.repeats, args.quick
    )
    loop = learning_loop(args.repeats, args.quick)
    start = import_time(args.repeats)
    import mdptoolbox  # noqa: F401  (versions for the record)
    import quantecon

    lines = [
        "| case | sweeps | rlnotes | pymdptoolbox | QuantEcon DiscreteDP | floor "
        "| rlnotes / floor | rlnotes / pymdptoolbox | rlnotes / QuantEcon |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['case']} | {r['iterations']} | {fmt(r['rlnotes'])} "
            f"| {fmt(r['pymdptoolbox'])} | {fmt(r['quantecon'])} | {fmt(r['floor'])} "
            f"| {ratio(r['rlnotes'], r['floor'])} "
            f"| {ratio(r['rlnotes'], r['pymdptoolbox'])} "
            f"| {ratio(r['rlnotes'], r['quantecon'])} |"
        )
    notes = [r for r in rows if r.get("note")]
    conditions = (
        f"Conditions: {platform.machine()}, {os.cpu_count()} cores, load average "
        f"{load:.1f} at the start (a shared machine: numbers are noisy), one BLAS "
        f"thread; Python "
        f"{platform.python_version()}, numpy {np.__version__}, scipy "
        f"{sp.__name__ and __import__('scipy').__version__}, rlnotes "
        f"{rl.__version__}, QuantEcon {quantecon.__version__}; "
        f"{args.repeats} interleaved repeats, medians"
        + (" (--quick sizes)" if args.quick else "")
        + "."
    )
    text = "\n".join(
        [
            "<!-- written by `make bench` (benchmarks/run.py); do not edit -->",
            "",
            "Value iteration stops at max|V_{k+1} - V_k| < 1e-8 (pymdptoolbox: span "
            "< 1e-8), gamma 0.95. Policy iteration runs until the policy is stable. "
            "The floor is sweeps x one `(R + gamma * (P_csr @ V)).reshape(S, A)"
            ".max(1)` (PI: evaluations x one `spsolve` + one sweep). Grid rows: "
            "rlnotes builds and solves in a fresh process; the peers and the floor "
            "solve the same `P_sa`. pymdptoolbox gets dense arrays for the "
            "S=1000 forest, scipy.sparse matrices elsewhere.",
            "",
            *lines,
            "",
            *(f"- {r['case']}: {r['note']}." for r in notes),
            "",
            *loop,
            "",
            *start,
            "",
            conditions,
            "",
        ]
    )
    (HERE / "results.md").write_text(text)
    print()
    print(text)


if __name__ == "__main__":
    main()
