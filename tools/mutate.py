"""Mutation testing of the core modules: how many small bugs do the unit tests catch?

``make mutate`` runs this. For each module it makes *mutants*, copies of one function
with one small change (``<`` for ``<=``, ``+`` for ``-``, a constant off by one, a
condition negated, an assignment of ``None``...), and runs that module's unit tests
against each. A mutant is *killed* when a test fails (or its run takes more than
4 times the CPU seconds its tests took without it: a hang), and *survives* when
every test still passes: then no test checks that behaviour. It prints one row per
module (mutants, killed, survived, kill %) and every survivor, so that a test can
be written for it.

How it runs, and why not mutmut: the parent process imports rlnotes and its heavy
dependencies once; each mutant runs in a forked child, which swaps the mutated
function's code object in (``func.__code__``, so every reference to the function sees
it, including ``from x import f`` copies), then runs ``pytest -x`` on the module's
test files. Nothing is copied or written to disk, the tree is never modified, and a
mutant costs the tests up to the first failure: its tests run cheapest first (as
timed in the baseline run), so that a kill is found early.

Scope: code inside functions and methods, plus module-level ``NAME = number``
constants. Not mutated: docstrings, f-strings and the message of a ``raise`` (text
for people, not behaviour), annotations, decorators and class bodies.

Equivalent mutants (changes no test can detect because behaviour does not change)
are listed with a reason in ``scripts/mutate_equivalent.txt``; they are reported
separately and not counted in the kill rate.

Usage::

    python scripts/mutate.py [--modules policies,dp] [--jobs 2] [--list]
    python scripts/mutate.py --modules policies --keys survivors.txt
    python scripts/mutate.py --modules dp --progress   # each outcome as it comes
"""

from __future__ import annotations

import argparse
import ast
import importlib
import json
import os
import signal
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EQUIVALENT = ROOT / "scripts" / "mutate_equivalent.txt"

#: module -> the unit-test files that exercise it (kept small: each mutant runs them).
MODULES = {
    "policies": ["test_policies.py", "test_behaviour.py", "test_dp.py"],
    "returns": ["test_returns.py", "test_validation.py"],
    # test_agents.py: the schedules' own tests are there too.
    "schedules": ["test_agents.py", "test_validation.py"],
    "mc": ["test_prediction.py", "test_behaviour.py"],
    # test_nstep.py: n_step_td_prediction and td_lambda_prediction live in td.py too.
    "td": ["test_prediction.py", "test_behaviour.py", "test_nstep.py"],
    # _episodes: the TD(0) and MC updates and the runs= sampler behind mc and td.
    "_episodes": ["test_prediction.py", "test_behaviour.py", "test_nstep.py"],
    "chains": ["test_chains.py", "test_models.py"],
    "agents": ["test_agents.py", "test_behaviour.py"],
    "loop": ["test_loop.py", "test_behaviour.py"],
    "models": ["test_models.py", "test_validation.py", "test_chains.py", "test_dp.py"],
    "dp": ["test_dp.py", "test_behaviour.py", "test_classic_dp.py"],
}
DEFAULT = list(MODULES)
APPLY_ERROR = 99  # exit code of a child that could not install its mutant
#: A mutant's CPU-time limit: this many times the baseline CPU seconds of the tests
#: it runs (the factor is _Runner's timeout_factor, 4), and never less than
#: MIN_CPU_LIMIT. WALL_FACTOR times the limit bounds its wall time too.
MIN_CPU_LIMIT = 30.0
WALL_FACTOR = 10.0

PYTEST_ARGS = ["-q", "-p", "no:cacheprovider", "-o", "addopts="]

COMPARE = {
    ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt,
    ast.Eq: ast.NotEq, ast.NotEq: ast.Eq, ast.Is: ast.IsNot, ast.IsNot: ast.Is,
    ast.In: ast.NotIn, ast.NotIn: ast.In,
}  # fmt: skip
BINARY = {
    ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult,
    ast.FloorDiv: ast.Div, ast.Mod: ast.Div, ast.Pow: ast.Mult, ast.MatMult: ast.Mult,
    ast.BitAnd: ast.BitOr, ast.BitOr: ast.BitAnd, ast.BitXor: ast.BitAnd,
    ast.LShift: ast.RShift, ast.RShift: ast.LShift,
}  # fmt: skip


@dataclass
class Mutant:
    module: str
    qualname: str  # the module-level function or method whose code changes
    line: int
    before: str
    after: str
    tree: ast.Module  # the whole module with this one change
    top: ast.AST | None  # the def of ``qualname`` (None: a module constant)
    key: str = ""
    status: str = ""
    tests: list = None
    cpu_limit: float = 0.0

    def describe(self) -> str:
        where = f"{self.module}.py:{self.line} {self.qualname}"
        return f"{where}: {self.before} -> {self.after}"


def _short(node: ast.AST, limit: int = 90) -> str:
    text = " ".join(ast.unparse(node).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _docstring(node) -> ast.AST | None:
    body = getattr(node, "body", None)
    if (
        isinstance(body, list)
        and body
        and isinstance(body[0], ast.Expr)
        and isinstance(body[0].value, ast.Constant)
    ):
        if isinstance(body[0].value.value, str):
            return body[0].value
    return None


class _Sites(ast.NodeVisitor):
    """Collects, for every mutable node, the (qualname, top def) it belongs to."""

    def __init__(self):
        self.sites: list[tuple[ast.AST, str, ast.AST | None]] = []
        self.skip: set[int] = set()
        self.stack: list[str] = []
        self.top: ast.AST | None = None

    def visit_Module(self, node):
        doc = _docstring(node)
        if doc is not None:
            self.skip.add(id(doc))
        for stmt in node.body:
            if isinstance(stmt, ast.FunctionDef | ast.AsyncFunctionDef):
                self._def(stmt, stmt.name)
            elif isinstance(stmt, ast.ClassDef):
                doc = _docstring(stmt)
                for item in stmt.body:
                    if isinstance(item, ast.FunctionDef | ast.AsyncFunctionDef):
                        self._def(item, f"{stmt.name}.{item.name}")
            elif (
                isinstance(stmt, ast.Assign)
                and len(stmt.targets) == 1
                and isinstance(stmt.targets[0], ast.Name)
                and isinstance(stmt.value, ast.Constant)
                and isinstance(stmt.value.value, int | float)
                and not isinstance(stmt.value.value, bool)
            ):
                self.sites.append((stmt.value, stmt.targets[0].id, None))

    def _def(self, node, qualname):
        self.top, self.qualname = node, qualname
        doc = _docstring(node)
        if doc is not None:
            self.skip.add(id(doc))
        for default in node.args.defaults + [d for d in node.args.kw_defaults if d]:
            self.visit(default)
        for stmt in node.body:
            self.visit(stmt)

    def generic_visit(self, node):
        if id(node) in self.skip:
            return
        if isinstance(node, ast.JoinedStr):
            return  # f-strings: messages
        if isinstance(node, ast.Raise):
            # The exception's message is for people; mutate the rest of the raise.
            exc = node.exc
            if isinstance(exc, ast.Call):
                for arg in exc.args:
                    if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                        self.skip.add(id(arg))
            if node.exc is not None:
                self.visit(node.exc)
            return
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
            doc = _docstring(node)
            if doc is not None:
                self.skip.add(id(doc))
            args = node.args
            for default in args.defaults + [d for d in args.kw_defaults if d]:
                self.visit(default)
            body = node.body if isinstance(node.body, list) else [node.body]
            for stmt in body:
                self.visit(stmt)
            return
        if isinstance(node, ast.ClassDef):
            return
        if isinstance(node, ast.arg):
            return  # annotations
        if isinstance(node, ast.AnnAssign):
            if node.value is not None:
                self.sites.append((node, self.qualname, self.top))
                self.visit(node.value)
            return
        self.sites.append((node, self.qualname, self.top))
        super().generic_visit(node)


def _variants(node: ast.AST):
    """(before, after, apply, undo) for each mutation of ``node``."""
    out = []

    def swap(obj, attr, new):
        old = getattr(obj, attr)
        return (lambda: setattr(obj, attr, new), lambda: setattr(obj, attr, old))

    if isinstance(node, ast.Compare):
        for i, op in enumerate(node.ops):
            new = COMPARE.get(type(op))
            if new is not None:
                ops = list(node.ops)
                ops[i] = new()
                out.append(("ops", swap(node, "ops", ops)))
    elif isinstance(node, ast.BinOp | ast.AugAssign):
        new = BINARY.get(type(node.op))
        if new is not None:
            out.append(("op", swap(node, "op", new())))
    elif isinstance(node, ast.BoolOp):
        out.append(
            (
                "op",
                swap(
                    node, "op", ast.Or() if isinstance(node.op, ast.And) else ast.And()
                ),
            )
        )
    elif isinstance(node, ast.Constant):
        v = node.value
        if isinstance(v, bool):
            out.append(("value", swap(node, "value", not v)))
        elif isinstance(v, int):
            out.append(("value", swap(node, "value", v + 1)))
        elif isinstance(v, float):
            out.append(("value", swap(node, "value", v + 1.0)))
        elif isinstance(v, str):
            out.append(("value", swap(node, "value", f"XX{v}XX")))
    elif isinstance(node, ast.If | ast.While | ast.IfExp):
        test = node.test
        exact = (ast.Eq, ast.NotEq, ast.Is, ast.IsNot, ast.In, ast.NotIn)
        negates = isinstance(test, ast.UnaryOp) and isinstance(test.op, ast.Not)
        # ``a == b`` negated is the ``!=`` mutant already made: not again.
        negates |= isinstance(test, ast.Compare) and isinstance(test.ops[0], exact)
        negates &= not isinstance(test, ast.Compare) or len(test.ops) == 1
        if not negates:
            negated = ast.copy_location(ast.UnaryOp(ast.Not(), test), test)
            out.append(("test", swap(node, "test", negated)))
    elif isinstance(node, ast.Assign | ast.AnnAssign) and node.value is not None:
        if not (isinstance(node.value, ast.Constant) and node.value.value is None):
            none = ast.copy_location(ast.Constant(None), node.value)
            out.append(("value", swap(node, "value", none)))
    return out


class _Replace(ast.NodeTransformer):
    def __init__(self, target, new):
        self.target, self.new = target, new

    def generic_visit(self, node):
        if node is self.target:
            return self.new
        return super().generic_visit(node)


def mutants(module: str) -> list[Mutant]:
    path = ROOT / "src" / "rlnotes" / f"{module}.py"
    tree = ast.parse(path.read_text(), filename=str(path))
    sites = _Sites()
    sites.visit(tree)
    found = []
    for node, qualname, top in sites.sites:
        # ``not x`` -> ``x`` and ``-x`` -> ``x``; break <-> continue: node replacements.
        replacements = []
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not | ast.USub):
            replacements.append(node.operand)
        if isinstance(node, ast.Break | ast.Continue):
            other = ast.Continue() if isinstance(node, ast.Break) else ast.Break()
            replacements.append(ast.copy_location(other, node))
        for new in replacements:
            found.append((node, new, qualname, top, _short(node), _short(new)))
        for attr, change in _variants(node):
            if change is None:
                continue
            apply, undo = change
            # A branch is shown by its condition, not by its whole body.
            before = _short(node.test if attr == "test" else node)
            apply()
            after = _short(node.test if attr == "test" else node)
            undo()
            found.append((node, (apply, undo), qualname, top, before, after))
    result, seen = [], {}
    for node, change, qualname, top, before, after in found:
        key = f"{module}:{qualname}: {before} -> {after}"
        seen[key] = seen.get(key, 0) + 1
        if seen[key] > 1:
            key += f" [{seen[key]}]"
        result.append(
            Mutant(
                module,
                qualname,
                getattr(node, "lineno", 0),
                before,
                after,
                (tree, node, change),
                top,
                key,
            )  # fmt: skip
        )
    return result


def _functions(mod) -> dict:
    """(qualname, first line) -> function object, for the module's own functions."""
    found = {}

    def add(fn):
        code = getattr(fn, "__code__", None)
        if code is not None and getattr(fn, "__module__", None) == mod.__name__:
            found[(code.co_qualname, code.co_firstlineno)] = fn

    for obj in vars(mod).values():
        if isinstance(obj, type) and obj.__module__ == mod.__name__:
            for member in vars(obj).values():
                if isinstance(member, property):
                    for f in (member.fget, member.fset, member.fdel):
                        if f is not None:
                            add(f)
                elif isinstance(member, staticmethod | classmethod):
                    add(member.__func__)
                else:
                    add(member)
        else:
            add(obj)
    return found


def _codes(code, found):
    found[(code.co_qualname, code.co_firstlineno)] = code
    for const in code.co_consts:
        if hasattr(const, "co_qualname"):
            _codes(const, found)
    return found


def _apply(m: Mutant) -> None:
    """Install mutant ``m`` in the running interpreter (in the forked child)."""
    tree, node, change = m.tree
    if isinstance(change, tuple):
        change[0]()
    else:
        tree = _Replace(node, change).visit(tree)
    ast.fix_missing_locations(tree)
    mod = importlib.import_module(f"rlnotes.{m.module}")
    if m.top is None:  # a module constant
        setattr(mod, m.qualname, node.value if isinstance(node, ast.Constant) else None)
        return
    code = compile(tree, mod.__file__, "exec")
    top = m.top
    lineno = top.decorator_list[0].lineno if top.decorator_list else top.lineno
    fn = _functions(mod)[(m.qualname, lineno)]
    fn.__code__ = _codes(code, {})[(m.qualname, lineno)]
    args = top.args
    if args.defaults:
        fn.__defaults__ = tuple(_eval(d, mod) for d in args.defaults)
    if fn.__kwdefaults__:
        fn.__kwdefaults__ = {
            a.arg: _eval(d, mod)
            for a, d in zip(args.kwonlyargs, args.kw_defaults, strict=True)
            if d is not None
        }


def _eval(node, mod):
    expr = ast.fix_missing_locations(ast.Expression(node))
    return eval(compile(expr, mod.__file__, "eval"), vars(mod))  # noqa: S307


def _tops(module: str) -> list[tuple[int, int, str]]:
    """(first line, last line, qualname) of each module-level function and method."""
    path = ROOT / "src" / "rlnotes" / f"{module}.py"
    tree = ast.parse(path.read_text())
    found = []
    for stmt in tree.body:
        defs = [(stmt, getattr(stmt, "name", ""))]
        if isinstance(stmt, ast.ClassDef):
            defs = [(d, f"{stmt.name}.{getattr(d, 'name', '')}") for d in stmt.body]
        for d, qualname in defs:
            if isinstance(d, ast.FunctionDef | ast.AsyncFunctionDef):
                first = d.decorator_list[0].lineno if d.decorator_list else d.lineno
                found.append((first, d.end_lineno, qualname))
    return found


def _run_items(items) -> bool:
    """Run pytest items (setup, call, teardown each); False at the first failure."""
    from _pytest.runner import runtestprotocol

    # ``nextitem`` as pytest passes it, so module-scoped fixtures are kept between
    # consecutive tests of a module instead of being rebuilt for each.
    for item, nextitem in zip(items, [*items[1:], None], strict=True):
        reports = runtestprotocol(item, log=False, nextitem=nextitem)
        if any(r.failed for r in reports):
            return False
    return True


def _fork(work) -> int:
    """Run ``work()`` in a child with its output discarded; its exit code is
    0 when it returns True, 1 when False, 4 when it raises."""
    pid = os.fork()
    if pid:
        return pid
    code = 4
    try:
        if not os.environ.get("MUTATE_VERBOSE"):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.dup2(devnull, 2)
        code = 0 if work() else 1
    except SystemExit as stop:
        code = stop.code if isinstance(stop.code, int) else 4
    except BaseException:  # noqa: BLE001  (a mutant that breaks the code is killed)
        if os.environ.get("MUTATE_VERBOSE"):
            import traceback

            traceback.print_exc()
    finally:
        os._exit(code)


def _instrument(module: str, hits: set) -> None:
    """Make every function of ``module`` record its name in ``hits`` when called:
    each def gets a first statement ``__mutate_hit__(name)`` (code swapped in as for
    a mutant). Much cheaper than a profiler, which sees every call in numpy too."""
    mod = importlib.import_module(f"rlnotes.{module}")
    tree = ast.parse(Path(mod.__file__).read_text(), filename=mod.__file__)
    names = {}
    for stmt in tree.body:
        defs = [(stmt, getattr(stmt, "name", ""))]
        if isinstance(stmt, ast.ClassDef):
            defs = [(d, f"{stmt.name}.{getattr(d, 'name', '')}") for d in stmt.body]
        for d, qualname in defs:
            if isinstance(d, ast.FunctionDef | ast.AsyncFunctionDef):
                call = ast.Expr(
                    ast.Call(
                        ast.Name("__mutate_hit__", ast.Load()),
                        [ast.Constant(f"{module}:{qualname}")],
                        [],
                    )
                )
                d.body.insert(0, ast.copy_location(call, d.body[0]))
                first = d.decorator_list[0].lineno if d.decorator_list else d.lineno
                names[(qualname, first)] = d
    ast.fix_missing_locations(tree)
    codes = _codes(compile(tree, mod.__file__, "exec"), {})
    mod.__mutate_hit__ = hits.add
    for key, fn in _functions(mod).items():
        if key in codes and key in names:
            fn.__code__ = codes[key]


def _coverage(items, selected, out: str) -> bool:
    """Baseline (in a child): run every item once and write, per item index, the
    ``module:function`` names of the selected modules it calls and the CPU seconds
    it took (setup included)."""
    hits: set = set()
    for module in selected:
        _instrument(module, hits)
    calls = []
    from _pytest.runner import runtestprotocol

    for item, nextitem in zip(items, [*items[1:], None], strict=True):
        hits.clear()
        cpu = time.process_time()
        reports = runtestprotocol(item, log=False, nextitem=nextitem)
        if any(r.failed for r in reports):
            print(f"baseline failure: {item.nodeid}", file=sys.__stderr__)
            return False
        calls.append({"calls": sorted(hits), "cpu": time.process_time() - cpu})
    Path(out).write_text(json.dumps(calls))
    return True


def _shared_fixtures(item) -> set:
    """Names of the fixtures of ``item`` wider than function scope."""
    info = getattr(item, "_fixtureinfo", None)
    if info is None:
        return set()
    return {
        name
        for name, defs in info.name2fixturedefs.items()
        if defs and defs[-1].scope != "function"
    }


def _order(tests: list, seconds: dict) -> list:
    """The order in which a mutant's tests run: cheapest first, so that a kill (the
    first failure) costs little. A test file's items stay together, since pytest
    keeps a module-scoped fixture only while consecutive items come from its module;
    items sharing such a fixture form one unit, costed with its setup (the baseline
    seconds of the item that built it). Units by cost within a file, files by cost."""
    files: dict = {}
    for item in tests:
        files.setdefault(item.path, []).append(item)
    ordered = []
    for group in files.values():
        units: list[tuple[set, list]] = []  # (fixture names, items)
        for item in group:
            names, members = _shared_fixtures(item), [item]
            for unit in [u for u in units if u[0] & names]:
                units.remove(unit)
                names, members = names | unit[0], unit[1] + members
            units.append((names, members))
        costs = [(sum(seconds[i] for i in u), u) for _, u in units]
        costs.sort(key=lambda c: c[0])  # stable: equal costs keep file order
        ordered.append([i for _, u in costs for i in sorted(u, key=group.index)])
    ordered.sort(key=lambda g: sum(seconds[i] for i in g))
    return [item for g in ordered for item in g]


class _Runner:
    """pytest plugin: after collection, runs the whole mutation loop in place of
    pytest's own test loop (items are collected once; each mutant is a fork)."""

    def __init__(self, selected, jobs, timeout_factor=4.0, keys=None, progress=False):
        self.selected, self.jobs, self.factor = selected, jobs, timeout_factor
        self.keys, self.progress = keys, progress
        self.rows, self.survivors, self.failed = [], [], None

    def pytest_runtestloop(self, session):
        items = list(session.items)
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "calls.json")
            start = time.monotonic()
            pid = _fork(lambda: _coverage(items, self.selected, out))
            _, status = os.waitpid(pid, 0)
            if os.waitstatus_to_exitcode(status) != 0:
                self.failed = "the tests fail without any mutant; fix them first"
                return True
            calls = json.loads(Path(out).read_text())
        cost = {item: c["cpu"] for item, c in zip(items, calls, strict=True)}
        baseline = time.monotonic() - start
        print(f"  baseline: {len(items)} tests, {baseline:.0f} s", file=sys.stderr)
        equivalent = _equivalent()
        for module in self.selected:
            t0 = time.monotonic()
            files = set(MODULES[module])
            todo = mutants(module)
            if self.keys is not None:
                todo = [m for m in todo if m.key in self.keys]
            queue = []
            for m in todo:
                if m.key in equivalent:
                    m.status = "equivalent"
                    continue
                name = f"{module}:{m.qualname}"
                m.tests = _order(
                    [
                        item
                        for item, hit in zip(items, calls, strict=True)
                        if item.path.name in files
                        and (m.top is None or name in hit["calls"])
                    ],
                    cost,
                )
                if m.tests:
                    m.cpu_limit = max(
                        MIN_CPU_LIMIT, self.factor * sum(cost[i] for i in m.tests)
                    )
                    queue.append(m)
                else:
                    m.status = "survived"  # no test even calls it
            self._run(queue)
            counts = {
                s: sum(m.status == s for m in todo)
                for s in ("killed", "timeout", "survived", "equivalent")
            }
            seconds = time.monotonic() - t0
            self.rows.append((module, len(todo), counts, seconds))
            self.survivors += [m for m in todo if m.status == "survived"]
            print(
                f"  {module}: {len(todo)} mutants, {counts['survived']} survived "
                f"({seconds:.0f} s)",
                file=sys.stderr,
                flush=True,
            )
            for m in todo:
                if m.status == "survived":
                    print(f"    survived: {m.describe()}", file=sys.stderr, flush=True)
        return True

    def _run(self, queue):
        """Run the mutants ``self.jobs`` at a time. A child is stopped (a timeout,
        counted as a kill) when its CPU time passes its limit, or, as a backstop
        for a child that hangs without computing, its wall time passes
        ``WALL_FACTOR`` times that: CPU time, unlike wall time, does not grow with
        the load other processes put on the machine."""
        running: dict[int, tuple[Mutant, float]] = {}
        while queue or running:
            while queue and len(running) < self.jobs:
                m = queue.pop(0)
                pid = _fork(lambda m=m: _apply_and_run(m))
                running[pid] = (m, time.monotonic())
            time.sleep(0.01)
            for pid, (m, t0) in list(running.items()):
                done, status = os.waitpid(pid, os.WNOHANG)
                if done == 0:
                    wall = time.monotonic() - t0
                    if wall <= WALL_FACTOR * m.cpu_limit and (
                        wall <= m.cpu_limit or _cpu_seconds(pid) <= m.cpu_limit
                    ):
                        continue  # still running, within its limits
                    os.kill(pid, signal.SIGKILL)
                    os.waitpid(pid, 0)
                    m.status = "timeout"
                else:
                    code = os.waitstatus_to_exitcode(status)
                    if code == APPLY_ERROR:
                        sys.exit(f"stopping: the runner could not apply {m.describe()}")
                    m.status = "survived" if code == 0 else "killed"
                del running[pid]
                if self.progress:
                    print(f"    {m.status}: {m.key}", file=sys.stderr, flush=True)


def _cpu_seconds(pid: int) -> float:
    """User plus system CPU seconds of process ``pid`` so far (Linux /proc)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return 0.0  # it has just ended: waitpid reports it next round
    fields = stat[stat.rindex(")") + 2 :].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _apply_and_run(m: Mutant) -> bool:
    try:
        _apply(m)
    except Exception as err:  # a bug of this runner, not a kill
        print(f"cannot apply {m.describe()}: {err!r}", file=sys.__stderr__)
        os._exit(APPLY_ERROR)
    return _run_items(m.tests)


def _equivalent() -> dict[str, str]:
    """The documented equivalent mutants: ``key  # reason`` per line."""
    found = {}
    if EQUIVALENT.exists():
        for line in EQUIVALENT.read_text().splitlines():
            if not line.strip() or line.startswith("#"):
                continue
            key, _, reason = line.partition("  # ")
            if not reason.strip():
                sys.exit(f"{EQUIVALENT.name}: no reason given for {key!r}")
            found[key.strip()] = reason.strip()
    return found


def report(rows, survivors) -> None:
    header = f"{'module':<10} {'mutants':>7} {'killed':>7} {'survived':>8} {'equiv.':>6} {'kill %':>7} {'time':>6}"  # noqa: E501
    print(header)
    print("-" * len(header))
    total = {"n": 0, "killed": 0, "survived": 0, "equivalent": 0}
    for module, n, c, seconds in rows:
        killed = c["killed"] + c["timeout"]
        counted = n - c["equivalent"]
        pct = 100.0 * killed / counted if counted else 100.0
        print(
            f"{module:<10} {n:>7} {killed:>7} {c['survived']:>8} {c['equivalent']:>6} "
            f"{pct:>6.1f}% {seconds:>5.0f}s"
        )
        total["n"] += n
        total["killed"] += killed
        total["survived"] += c["survived"]
        total["equivalent"] += c["equivalent"]
    counted = total["n"] - total["equivalent"]
    pct = 100.0 * total["killed"] / counted if counted else 100.0
    print("-" * len(header))
    print(
        f"{'total':<10} {total['n']:>7} {total['killed']:>7} {total['survived']:>8} "
        f"{total['equivalent']:>6} {pct:>6.1f}%"
    )
    print("(killed includes timeouts; equivalent mutants are not counted in kill %)")
    if survivors:
        print("\nsurvivors (no unit test notices these changes):")
        for m in survivors:
            print(f"  {m.describe()}")
            print(f"      key: {m.key}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--modules", default=",".join(DEFAULT))
    parser.add_argument(
        "--jobs", type=int, default=int(os.environ.get("MUTATE_JOBS", 2))
    )
    parser.add_argument("--list", action="store_true", help="list the mutants and stop")
    parser.add_argument(
        "--progress",
        action="store_true",
        help="print each mutant's outcome as it comes (a long run's partial figure)",
    )
    parser.add_argument(
        "--keys",
        help="run only the mutants whose keys this file lists (e.g. the 'key:' lines "
        "of an earlier run's survivors): to check that new tests kill them",
    )
    args = parser.parse_args(argv)
    selected = [m.strip() for m in args.modules.split(",") if m.strip()]
    unknown = [m for m in selected if m not in MODULES]
    if unknown:
        parser.error(f"unknown modules {unknown}; choose from {list(MODULES)}")
    if args.list:
        for module in selected:
            for m in mutants(module):
                print(m.key)
        return 0
    os.chdir(ROOT)
    os.environ.setdefault("PYTHONHASHSEED", "0")
    os.environ["MPLBACKEND"] = "Agg"
    # Import once in the parent so that each forked child starts warm.
    import gymnasium  # noqa: F401
    import pytest
    import scipy.sparse.csgraph  # noqa: F401

    import rlnotes  # noqa: F401

    for module in selected:
        importlib.import_module(f"rlnotes.{module}")
    files = sorted({t for m in selected for t in MODULES[m]})
    keys = None
    if args.keys:
        keys = set()
        for line in Path(args.keys).read_text().splitlines():
            line = line.strip()
            if line.startswith("key: "):
                line = line[len("key: ") :]
            if line and not line.startswith("#"):
                keys.add(line)
    runner = _Runner(selected, max(1, args.jobs), keys=keys, progress=args.progress)
    pytest.main(
        [*(str(ROOT / "tests" / f) for f in files), *PYTEST_ARGS], plugins=[runner]
    )
    if runner.failed:
        print(runner.failed, file=sys.stderr)
        return 1
    report(runner.rows, runner.survivors)
    return 0


if __name__ == "__main__":
    sys.exit(main())
