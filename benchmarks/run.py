"""``make bench``: rlnotes against pymdptoolbox, QuantEcon and the hardware floor.

Not a test: it times, in one process, each case side by side with interleaved
repeats and reports medians. Every value iteration stops on the same rule,
``max_s |V_{k+1}(s) - V_k(s)| < 1e-8`` with gamma 0.95, except pymdptoolbox's,
whose own rule (the span of ``V_{k+1} - V_k``) stops far earlier: it runs exactly
rlnotes' number of sweeps instead. The *floor* is
the number of sweeps rlnotes needed times one bare sweep
``(R + gamma * (P_csr @ V)).reshape(S, A).max(1)``; for policy iteration it is
the number of evaluations times one ``spsolve`` of ``I - gamma P_pi`` plus one
sweep. Only the solve is timed: each library's model is built beforehand (for
pymdptoolbox that skips its constructor's input check and iteration bound, Python
loops over the states that take O(S * nnz) on sparse input). The grid rows also
build the grid and solve it in a fresh process, for time and peak memory.
Writes the table to ``benchmarks/results.md`` and into the README.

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
import re  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402

import rlnotes as rl  # noqa: E402

HERE = Path(__file__).resolve().parent
README = HERE.parent / "README.md"
GAMMA = 0.95
TOL = 1e-8
#: A solver whose single run takes longer than this (s) is not repeated.
BUDGET = 30.0
PEERS = ("rlnotes", "pymdptoolbox", "quantecon", "floor")
RATIOS = ("floor", "pymdptoolbox", "quantecon")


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
    """An n x n slippery grid, -1 a step, the goal in the far corner."""
    rows = ["S" + "." * (n - 1)] + ["." * n] * (n - 2) + ["." * (n - 1) + "G"]
    return rl.grid.build(
        rows, step_reward=-1.0, terminals={"G": 0.0}, slip=0.2, gamma=GAMMA
    )


def mdp_cases(quick: bool) -> list[tuple[str, Callable, str, bool]]:
    """``(name, make (P, R), method, pymdptoolbox gets dense arrays)``."""
    f1, f2, f3, r1, r2 = (
        (50, 200, 1000, 1000, 5000) if quick else (100, 1000, 10_000, 10_000, 100_000)
    )
    rand = "random sparse S={} (<= 5 successors), VI"
    return [
        (f"forest S={f1}, VI", lambda: forest(f1), "vi", True),
        (f"forest S={f2}, VI", lambda: forest(f2), "vi", True),
        (f"forest S={f2}, PI", lambda: forest(f2), "pi", True),
        (f"forest S={f3}, VI", lambda: forest(f3), "vi", False),
        (rand.format(r1), lambda: random_sparse(r1), "vi", False),
        (rand.format(r2), lambda: random_sparse(r2), "vi", False),
    ]


# --- solvers: each factory returns a fresh zero-argument run (only it is timed) ----


def floor_vi(P, R, sweeps: int) -> Callable[[], Callable[[], None]]:
    S, A = R.shape
    flat = R.ravel()

    def run():
        V = np.zeros(S)
        for _ in range(sweeps):
            V = (flat + GAMMA * (P @ V)).reshape(S, A).max(1)

    return lambda: run


def floor_pi(P, R, pi_actions, evaluations: int) -> Callable[[], Callable[[], None]]:
    S, A = R.shape
    rows = np.arange(S) * A + pi_actions
    P_pi, R_pi = P[rows], R.ravel()[rows]
    M = (sp.identity(S, format="csc") - GAMMA * P_pi).tocsc()
    flat = R.ravel()

    def run():
        for _ in range(evaluations):
            V = spla.spsolve(M, R_pi)
            (flat + GAMMA * (P @ V)).reshape(S, A).max(1)

    return lambda: run


def rlnotes_solver(mdp, method: str) -> Callable[[], Callable[[], object]]:
    if method == "vi":
        return lambda: lambda: rl.dp.value_iteration(mdp, theta=TOL)
    return lambda: lambda: rl.dp.policy_iteration(mdp)


def mdptoolbox_solver(P, R, method: str, dense: bool, sweeps: int):
    """pymdptoolbox's own ``run()``. Value iteration is set up without its
    constructor (whose iteration bound alone is O(S * nnz) on sparse input) and
    runs exactly ``sweeps`` sweeps, rlnotes' number: its span rule would stop
    much earlier (at 65 sweeps instead of 350 on random sparse S=5000)."""
    import mdptoolbox.mdp as mdp

    S, A = R.shape
    P = sp.csr_array(P)
    per_action = [P[a::A] for a in range(A)]
    if dense:
        per_action = [m.toarray() for m in per_action]
    else:
        per_action = [sp.csr_matrix(m) for m in per_action]
    rewards = tuple(np.ascontiguousarray(R[:, a]) for a in range(A))

    def prepare():
        if method == "pi":
            P_in = np.array(per_action) if dense else per_action
            return mdp.PolicyIteration(P_in, R, GAMMA, max_iter=10**6).run
        solver = object.__new__(mdp.ValueIteration)
        solver.S, solver.A, solver.discount = S, A, GAMMA
        solver.P, solver.R = tuple(per_action), rewards
        solver.V, solver.iter, solver.verbose = np.zeros(S), 0, False
        solver.thresh, solver.max_iter = -np.inf, sweeps
        return solver.run

    return prepare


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

    return lambda: run


# --- timing ---------------------------------------------------------------------


def measure(factories: dict[str, Callable], repeats: int) -> dict[str, object]:
    """Median seconds of each run, interleaved; an exception is recorded instead."""
    times: dict[str, list[float]] = {name: [] for name in factories}
    failed: dict[str, str] = {}
    for r in range(repeats):
        for name, prepare in factories.items():
            if name in failed or (r > 0 and times[name] and times[name][0] > BUDGET):
                continue
            try:
                run = prepare()
                t = time.perf_counter()
                run()
                times[name].append(time.perf_counter() - t)
            except Exception as err:  # a peer that cannot run: say so in the table
                failed[name] = f"{type(err).__name__}: {str(err)[:60]}"
    return {n: failed.get(n) or statistics.median(times[n]) for n in factories}


def fmt(x) -> str:
    if isinstance(x, str):
        return f"fails ({x})"
    if x is None:
        return ""
    return f"{x:.3g} s" if x >= 1e-3 else f"{x * 1e3:.3g} ms"


def ratio(a, b) -> str:
    if isinstance(a, float) and isinstance(b, float) and b > 0:
        return f"{a / b:.2f}"
    return "n/a"


def table_row(case: str, sweeps: int, factories: dict, repeats: int, **extra):
    """Time ``factories`` side by side; the row of the table, printed as it is done."""
    row = measure(factories, repeats)
    row.update(extra, case=case, iterations=sweeps)
    shown = ", ".join(f"{k} {fmt(row.get(k))}" for k in PEERS)
    print(f"  {case}: {shown}" + (f" ({row['note']})" if "note" in row else ""))
    return row


def peers(P, R, method: str, dense_peer: bool, sweeps: int) -> dict:
    return {
        "pymdptoolbox": mdptoolbox_solver(P, R, method, dense_peer, sweeps),
        "quantecon": quantecon_solver(P, R, method),
    }


def run_mdp_cases(repeats: int, quick: bool) -> list[dict]:
    table = []
    for name, make, method, dense_peer in mdp_cases(quick):
        P, R = make()
        mdp = rl.MDP(P, R, GAMMA)
        ours = rlnotes_solver(mdp, method)
        probe = ours()()
        if method == "vi":
            floor = floor_vi(P, R, probe.iterations)
        else:
            floor = floor_pi(P, R, probe.policy.argmax(1), probe.iterations)
        factories = {
            "rlnotes": ours,
            **peers(P, R, method, dense_peer, probe.iterations),
        }
        factories["floor"] = floor
        table.append(table_row(name, probe.iterations, factories, repeats))
    return table


# Run with cwd=HERE: ``python -c`` puts the working directory first on sys.path.
GRID_SCRIPT = """
import resource, time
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
    """Build + solve in a fresh process each repeat (time and peak memory), then
    the solve side by side with the peers and the floor on the same ``P_sa``."""
    table = []
    for n in (30, 60) if quick else (100, 300):
        samples = []
        for _ in range(repeats):
            out = subprocess.run(
                [sys.executable, "-c", GRID_SCRIPT.format(n=n)],
                cwd=HERE,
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
        factories = {
            "rlnotes": rlnotes_solver(mdp, "vi"),
            **peers(P, R, "vi", False, int(sweeps)),
        }
        factories["floor"] = floor_vi(P, R, int(sweeps))
        note = (
            f"fresh process: build {built:.2f} s + VI {total - built:.2f} s = "
            f"{total:.2f} s, peak RSS {rss_kb / 1024:.0f} MB"
        )
        case = f"{n}x{n} grid via rl.grid.build (S={n * n}), VI"
        table.append(table_row(case, int(sweeps), factories, repeats, note=note))
    return table


def learning_loop(repeats: int, quick: bool) -> list[str]:
    """Q-learning on CliffWalking-v1 (``benchmarks/loop.py``'s three loops):
    rlnotes' run_episodes, the minimal numpy loop and the bare environment."""
    import gymnasium as gym
    import loop

    episodes, n_env = (50, 20_000) if quick else (300, 100_000)
    env = gym.make(loop.ENV_ID)
    loop.rlnotes_run(env, 2, 0)  # warm up: the first call imports pandas
    runs = {
        "rlnotes run_episodes": lambda k: loop.timed(
            loop.rlnotes_run, env, episodes, k
        ),
        "minimal numpy loop": lambda k: loop.timed(loop.minimal, env, episodes, k),
        "bare env (random actions)": lambda k: loop.timed(loop.floor, env, n_env, k),
    }
    rates = {name: [] for name in runs}
    for k in range(repeats):  # interleaved, so drifting load hits all three
        for name, run in runs.items():
            rates[name].append(run(k))
    rates = {name: statistics.median(r) for name, r in rates.items()}
    base = rates["minimal numpy loop"]
    return [
        "| loop (CliffWalking-v1, Q-learning) | steps/s | / minimal loop |",
        "|---|---|---|",
        *(f"| {k} | {v:,.0f} | {v / base:.2f} |" for k, v in rates.items()),
    ]


def import_time(n: int = 11) -> list[str]:
    """Wall time of fresh interpreters (``.pyc`` files written and used), 11
    interleaved runs each: ``import rlnotes`` and, for scale, what it builds on."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    codes = {
        "`import rlnotes`": "import rlnotes",
        "`import numpy`": "import numpy",
        "`import numpy, gymnasium`": "import numpy, gymnasium",
        "`python -c pass`": "pass",
    }

    def wall(code):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True, env=env)
        return time.perf_counter() - t

    for code in codes.values():
        wall(code)  # writes the bytecode caches
    times = {label: [] for label in codes}
    for _ in range(n):
        for label, code in codes.items():
            times[label].append(wall(code))
    return [
        f"| start-up (fresh process, {n} runs) | min | median |",
        "|---|---|---|",
        *(
            f"| {label} | {min(t):.2f} s | {statistics.median(t):.2f} s |"
            for label, t in times.items()
        ),
    ]


# --- report ---------------------------------------------------------------------------


def write_readme(text: str) -> None:
    """Copy the results between the README's ``benchmarks/results.md`` markers."""
    start, end = (
        "<!-- benchmarks/results.md -->\n",
        "<!-- end benchmarks/results.md -->",
    )
    readme = README.read_text()
    pattern = re.compile(re.escape(start) + ".*?" + re.escape(end), re.S)
    if not pattern.search(readme):
        print("README.md has no benchmarks/results.md markers; not updated")
        return
    body = text.split("\n", 2)[2]  # without the "do not edit" line
    README.write_text(pattern.sub(lambda _: start + body + end, readme))


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="small sizes (smoke run)")
    args = parser.parse_args(argv)
    load = os.getloadavg()[0]
    print(f"make bench: {args.repeats} interleaved repeats, medians", flush=True)
    start = time.perf_counter()
    quantecon_solver(*forest(10), "vi")()()  # compiles QuantEcon's numba code
    rows = run_mdp_cases(args.repeats, args.quick)
    rows += run_grid_cases(args.repeats, args.quick)
    loop = learning_loop(args.repeats, args.quick)
    imports = import_time()
    load_end = os.getloadavg()[0]
    import mdptoolbox  # noqa: F401  (versions for the record)
    import quantecon

    lines = [
        "| case | sweeps | rlnotes | pymdptoolbox | QuantEcon DiscreteDP | floor "
        "| rlnotes / floor | rlnotes / pymdptoolbox | rlnotes / QuantEcon |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['case']} | {r['iterations']} | "
            + " | ".join(fmt(r[k]) for k in PEERS)
            + " | "
            + " | ".join(ratio(r["rlnotes"], r[k]) for k in RATIOS)
            + " |"
        )
    conditions = (
        f"Conditions: {platform.machine()}, {os.cpu_count()} cores shared with "
        f"other jobs, load average {load:.1f} at the start and {load_end:.1f} at "
        "the end, so absolute times are inflated and noisy; the ratios, measured "
        "side by side in one process with interleaved repeats, are the meaningful "
        f"part. One BLAS thread; Python {platform.python_version()}, numpy "
        f"{np.__version__}, scipy {scipy.__version__}, rlnotes {rl.__version__}, "
        f"QuantEcon {quantecon.__version__}; {args.repeats} repeats, medians"
        + (" (--quick sizes)" if args.quick else "")
        + f"; the whole run took {time.perf_counter() - start:.0f} s."
    )
    text = "\n".join(
        [
            "<!-- written by `make bench` (benchmarks/run.py); do not edit -->",
            "",
            "Value iteration stops at max|V_{k+1} - V_k| < 1e-8 (QuantEcon starts one "
            "sweep ahead, from max_a R; pymdptoolbox runs rlnotes' number of sweeps, "
            "as its span rule would stop far earlier), gamma 0.95. "
            "Policy iteration runs until the policy is stable. The floor is sweeps x "
            "one `(R + gamma * (P_csr @ V)).reshape(S, A).max(1)` (PI: evaluations x "
            "one `spsolve` + one sweep). Only the solve is timed, each library's "
            "model being built beforehand (pymdptoolbox's value iteration without its "
            "constructor, whose input check and iteration bound are O(S * nnz) "
            "Python loops on sparse input). pymdptoolbox gets dense arrays for "
            "forests up to S=1000, scipy.sparse matrices elsewhere.",
            "",
            *lines,
            "",
            *(f"- {r['case']}: {r['note']}." for r in rows if r.get("note")),
            "",
            *loop,
            "",
            *imports,
            "",
            conditions,
            "",
        ]
    )
    (HERE / "results.md").write_text(text)
    write_readme(text)
    print()
    print(text)


if __name__ == "__main__":
    main()
