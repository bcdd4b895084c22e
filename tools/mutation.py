"""Mutation testing of the core modules with mutmut 3, and its per-module report.

``make mutate`` runs ``python -m tools.mutation run`` and then ``report``. mutmut
(configured in pyproject.toml's ``[tool.mutmut]``: the modules, the test files, the
time limit) makes *mutants*, copies of a function with one small change (``<`` for
``<=``, a constant off by one, ``and`` for ``or``, an argument dropped, an
assignment of ``None``...), and runs the tests that call that function against
each, in a forked child, quickest first, stopping at the first failure. A mutant is
*killed* when a test fails, a *timeout* when it runs past its CPU-time limit (a
hang), and *survives* when every test passes: then no test checks that behaviour.

``run`` calls ``mutmut run`` once per module, in the order given, passing only
the mutants without a result yet, so that a run stopped half-way resumes where it
stopped and leaves the finished modules whole. ``report`` writes
benchmarks/mutation.md: per module the mutants, killed, timeout, survived, no
tests, equivalent, not run, and the score, then the survivors by name
(``mutmut show NAME`` prints a diff).

Equivalent mutants (changes no test can detect because behaviour does not change)
are listed with a reason in tools/mutation_equivalent.txt; they are reported
separately and left out of the score. A listed mutant that a test kills is
reported as stale.

Usage::

    python -m tools.mutation run [--modules models,dp] [--jobs 1]
    python -m tools.mutation report
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tomllib
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EQUIVALENT = ROOT / "tools" / "mutation_equivalent.txt"
REPORT = ROOT / "benchmarks" / "mutation.md"
MUTMUT = str(Path(sys.executable).parent / "mutmut")
#: The report's columns, as mutmut names the outcomes (plus ours, "equivalent").
COLUMNS = ("killed", "timeout", "survived", "no tests", "equivalent", "not checked")


def modules() -> list[str]:
    """The modules ``[tool.mutmut] only_mutate`` lists, in its order, as dotted
    names inside the package (``src/rlnotes/mdp/dp.py`` -> ``mdp.dp``)."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    found = []
    for path in config["tool"]["mutmut"]["only_mutate"]:
        parts = Path(path).with_suffix("").parts
        found.append(".".join(parts[parts.index("rlnotes") + 1 :]))
    return found


def parse_results(text: str) -> dict[str, str]:
    """Mutant name -> outcome, from the output of ``mutmut results --all true``.

    >>> parse_results("    rlnotes.dp.x_f__mutmut_1: killed\\n"
    ...               "    rlnotes.dp.x_f__mutmut_2: no tests\\n")
    {'rlnotes.dp.x_f__mutmut_1': 'killed', 'rlnotes.dp.x_f__mutmut_2': 'no tests'}
    """
    found = {}
    for line in text.splitlines():
        name, sep, status = line.strip().rpartition(": ")
        if sep and "__mutmut_" in name:
            found[name] = status
    return found


def results() -> dict[str, str]:
    """Every mutant's outcome so far (empty before the first run)."""
    if not (ROOT / "mutants").is_dir():
        return {}
    out = subprocess.run(
        [MUTMUT, "results", "--all", "true"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return parse_results(out)


def module_of(name: str) -> str:
    """The module of a mutant, as :func:`modules` names it.

    >>> module_of("rlnotes._episodes.xǁModelRunsǁ_next__mutmut_20")
    '_episodes'
    >>> module_of("rlnotes.mdp.dp.x_value_iteration__mutmut_3")
    'mdp.dp'
    """
    parts = name.split(".")
    function = next(i for i, p in enumerate(parts) if p.startswith(("x_", "xǁ")))
    return ".".join(parts[1:function])


def equivalent(path: Path = EQUIVALENT) -> dict[str, str]:
    """The documented equivalent mutants: ``name  # reason`` per line."""
    found = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            name, sep, reason = line.partition("  # ")
            if not sep or not reason.strip():
                raise ValueError(f"{path.name}: no '  # reason' in {line!r}")
            found[name.strip()] = reason.strip()
    return found


def tally(outcomes: dict[str, str], equiv: dict[str, str]) -> dict[str, Counter]:
    """Per module, the count of each outcome; a surviving listed mutant is "equivalent".

    Outcomes mutmut has other names for (segfault, suspicious, ...) count under
    their own name and, like survivors, not as killed.

    >>> t = tally({"rlnotes.dp.x_f__mutmut_1": "killed",
    ...            "rlnotes.dp.x_f__mutmut_2": "survived",
    ...            "rlnotes.dp.x_f__mutmut_3": "survived"},
    ...           {"rlnotes.dp.x_f__mutmut_3": "same floats"})
    >>> dict(t["dp"]), score(t["dp"])
    ({'killed': 1, 'survived': 1, 'equivalent': 1}, 0.5)
    """
    table: dict[str, Counter] = {}
    for name, status in outcomes.items():
        if status == "survived" and name in equiv:
            status = "equivalent"
        table.setdefault(module_of(name), Counter())[status] += 1
    return table


def score(counts: Counter) -> float | None:
    """(killed + timeout) / the mutants that ran, equivalent ones left out."""
    ran = sum(counts.values()) - counts["not checked"] - counts["skipped"]
    ran -= counts["equivalent"]
    return None if ran <= 0 else (counts["killed"] + counts["timeout"]) / ran


def render(outcomes: dict[str, str], equiv: dict[str, str], order: list[str]) -> str:
    """The markdown report: one row per module, then survivors and stale entries."""
    table = tally(outcomes, equiv)
    head = ["module", "mutants", *COLUMNS, "score"]
    lines = [
        "# Mutation testing (`make mutate`)",
        "",
        "Written by `python -m tools.mutation report` from mutmut 3's results in",
        "`mutants/`. Score: (killed + timeout) / (mutants run - equivalent); "
        "survivors and",
        "mutants no test calls (no tests) count against it; not checked: not run yet.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "|".join("---:" if h != "module" else "---" for h in head) + "|",
    ]
    total: Counter = Counter()
    for module in order:
        counts = table.get(module, Counter())
        total += counts
        lines.append(_row(module, counts))
    lines.append(_row("**all**", total))
    others = sorted({s for c in table.values() for s in c} - set(COLUMNS))
    if others:
        lines += ["", "Other outcomes (counted as not killed): " + ", ".join(others)]
    missed = ("survived", "no tests")
    survivors = sorted(n for n, s in outcomes.items() if s in missed and n not in equiv)
    stale = sorted(n for n in equiv if outcomes.get(n) in ("killed", "timeout"))
    unknown = sorted(n for n in equiv if n not in outcomes)
    if survivors:
        lines += ["", f"## Survivors ({len(survivors)})", ""]
        lines += [f"- `{n}` ({outcomes[n]})" for n in survivors]
    if stale or unknown:
        lines += ["", "## Equivalent-list entries to check", ""]
        lines += [f"- `{n}`: {outcomes[n]}, not survived" for n in stale]
        lines += [f"- `{n}`: no such mutant" for n in unknown]
    return "\n".join(lines) + "\n"


def _row(module: str, counts: Counter) -> str:
    s = score(counts)
    cells = [module, str(sum(counts.values())), *(str(counts[c]) for c in COLUMNS)]
    cells.append("-" if s is None else f"{s:.1%}")
    return "| " + " | ".join(cells) + " |"


def run(selected: list[str], jobs: int) -> int:
    """``mutmut run`` for each module in turn, on its mutants without a result."""
    for module in selected:
        outcomes = results()
        mine = [n for n in outcomes if module_of(n) == module]
        pending = [n for n in mine if outcomes[n] == "not checked"]
        if mine and not pending:
            print(f"{module}: every mutant has a result", flush=True)
            continue
        names = pending or [f"rlnotes.{module}.*"]
        print(f"{module}: {len(pending) or 'all'} mutants to run", flush=True)
        code = subprocess.run(
            [MUTMUT, "run", "--max-children", str(jobs), *names], cwd=ROOT
        ).returncode
        if code:
            return code
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("command", choices=("run", "report"))
    parser.add_argument("--modules", help="comma-separated, default: all, in order")
    parser.add_argument("--jobs", type=int, default=1, help="mutmut's --max-children")
    args = parser.parse_args(argv)
    order = modules()
    selected = order
    if args.modules:
        selected = [m.strip() for m in args.modules.split(",") if m.strip()]
        unknown = sorted(set(selected) - set(order))
        if unknown:
            parser.error(f"--modules: unknown {unknown}; choose from {order}")
    if args.jobs < 1:
        parser.error(f"--jobs must be at least 1, got {args.jobs}")
    if args.command == "run":
        return run(selected, args.jobs)
    text = render(results(), equivalent(), order)
    REPORT.write_text(text, encoding="utf-8")
    print(text.split("\n## ")[0], end="")
    print(f"wrote {REPORT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
