"""The package's import graph: no cycle, no private name imported from another
module, no import from a lower layer to a higher one.

The graph is read from the source (``ast``), every ``import`` statement counted,
the ones inside functions too. ``python tests/test_layers.py`` prints it, one line
per module: ``dp -> _checks, models, policies``.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "rlnotes"

#: Lowest first: the subpackages in the order they build on each other. A module
#: may import from its own layer or a lower one; the cycle check keeps imports
#: inside a layer honest. ``mdp.*`` are the modules of the mdp subpackage (and so
#: on); ``__init__`` is the package itself. The tabular core (mdp) comes first; the
#: environments are views of it; learning uses both; the games use learning's
#: Monte Carlo core; the book's experiment drivers compose all of them; plotting
#: draws their results; grading checks submissions against everything below.
LAYERS = [
    ["_checks", "_sampling", "_registration"],
    ["mdp", "mdp.*"],
    ["envs", "envs.*"],
    ["learn", "learn.*"],
    ["games", "games.*"],
    ["experiments", "experiments.*"],
    ["plotting", "plotting.*"],
    ["grading", "grading.*", "grade"],
    ["__init__"],
]


#: Private names still imported across modules, to be removed by the work named
#: (the test fails once such an import is gone, so that the entry goes with it).
ALLOWED_PRIVATE: dict[tuple[str, str], set[str]] = {}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE).with_suffix("").parts)
    if parts[-1] == "__init__" and len(parts) > 1:
        parts.pop()
    return ".".join(parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _resolve(name: str, node: ast.ImportFrom, packages: set) -> str | None:
    """The package-relative module a ``from ... import`` reads, or None (outside)."""
    if node.level == 0:
        if not (node.module or "").startswith("rlnotes"):
            return None
        return (node.module or "").removeprefix("rlnotes").lstrip(".") or "__init__"
    if name == "__init__":
        package = []
    elif name in packages:  # a subpackage
        package = name.split(".")
    else:
        package = name.split(".")[:-1]
    base = package[: len(package) - (node.level - 1)]
    if node.module:
        base = [*base, *node.module.split(".")]
    return ".".join(base) or "__init__"


def imports(name: str, path: Path, mods: dict) -> list[tuple[str, str | None]]:
    """``(module, imported name or None)`` for each import of a package module."""
    packages = {m for m, p in mods.items() if p.name == "__init__.py"}
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == "rlnotes" or alias.name.startswith("rlnotes."):
                    out.append(
                        (alias.name.removeprefix("rlnotes.") or "__init__", None)
                    )
        elif isinstance(node, ast.ImportFrom):
            target = _resolve(name, node, packages)
            if target is None:
                continue
            for alias in node.names:
                sub = alias.name if target == "__init__" else f"{target}.{alias.name}"
                if sub in mods:  # ``from . import dp``: the module itself
                    out.append((sub, None))
                else:
                    out.append((target, alias.name))
    return out


def graph() -> dict[str, dict[str, set]]:
    """module -> {imported module -> set of names imported from it}."""
    mods = modules()
    edges: dict[str, dict[str, set]] = {}
    for name, path in mods.items():
        edges[name] = {}
        for target, imported in imports(name, path, mods):
            if target != name:
                edges[name].setdefault(target, set())
                if imported is not None:
                    edges[name][target].add(imported)
    return edges


def layer_of(name: str) -> int:
    for i, layer in enumerate(LAYERS):
        if name in layer or ("." in name and name.split(".")[0] + ".*" in layer):
            return i
    raise KeyError(name)


def cycles(edges) -> list[list[str]]:
    """Every elementary cycle found by a depth-first search (one per back edge)."""
    found, state = [], {}

    def visit(node, stack):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == "open":
                found.append([*stack[stack.index(nxt) :], nxt])
            elif nxt not in state:
                visit(nxt, stack)
        stack.pop()
        state[node] = "done"

    for node in sorted(edges):
        if node not in state:
            visit(node, [])
    return found


def render(edges) -> str:
    return "\n".join(
        f"{m} -> {', '.join(sorted(edges[m])) or '(nothing)'}" for m in sorted(edges)
    )


def test_every_module_has_a_layer():
    missing = [m for m in modules() if _try_layer(m) is None]
    assert not missing, f"add these modules to LAYERS: {missing}"


def _try_layer(name):
    try:
        return layer_of(name)
    except KeyError:
        return None


def test_no_import_cycle():
    assert cycles(graph()) == []


def test_no_private_name_is_imported_from_another_module():
    edges = graph()
    bad = [
        f"{m} imports {n} from {t}"
        for m, targets in edges.items()
        for t, names in targets.items()
        for n in sorted(names)
        if n.startswith("_") and n not in ALLOWED_PRIVATE.get((m, t), ())
    ]
    assert not bad, "\n".join(bad)
    stale = [
        (pair, sorted(names - edges.get(pair[0], {}).get(pair[1], set())))
        for pair, names in ALLOWED_PRIVATE.items()
        if names - edges.get(pair[0], {}).get(pair[1], set())
    ]
    assert not stale, f"remove from ALLOWED_PRIVATE what is no longer imported: {stale}"


def test_no_import_from_a_lower_layer_to_a_higher_one():
    bad = [
        f"{m} (layer {layer_of(m)}) imports {t} (layer {layer_of(t)})"
        for m, targets in graph().items()
        for t in targets
        if _try_layer(m) is not None
        and _try_layer(t) is not None
        and layer_of(t) > layer_of(m)
    ]
    assert not bad, "\n".join(bad)


def test_the_checks_see_what_they_must(tmp_path, monkeypatch):
    # A cycle, a private import and an upward import in a fake package are found.
    fake = tmp_path / "rlnotes"
    (fake / "mdp").mkdir(parents=True)
    (fake / "__init__.py").write_text("")
    (fake / "_checks.py").write_text("from .mdp.models import MDP\n")
    (fake / "mdp" / "__init__.py").write_text("")
    (fake / "mdp" / "models.py").write_text(
        "from .. import _checks\nfrom .dp import _solve\n"
        "def f():\n    from . import dp\n"
    )
    (fake / "mdp" / "dp.py").write_text("from .models import MDP\n")
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", fake)
    edges = graph()
    assert edges["mdp.models"] == {"_checks": set(), "mdp.dp": {"_solve"}}
    assert ["mdp.models", "mdp.dp", "mdp.models"] in cycles(edges)
    assert layer_of("_checks") < layer_of("mdp.models")
    with pytest.raises(AssertionError, match="imports _solve from mdp.dp"):
        test_no_private_name_is_imported_from_another_module()
    with pytest.raises(AssertionError, match=r"_checks \(layer 0\) imports mdp.models"):
        test_no_import_from_a_lower_layer_to_a_higher_one()


if __name__ == "__main__":
    edges = graph()
    print(render(edges))
    print("cycles:", cycles(edges) or "none")
