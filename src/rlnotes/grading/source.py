"""The file to grade when the submission is a module (a notebook's ``__main__``)."""

from __future__ import annotations

import inspect
import linecache
import types
from collections.abc import Sequence
from pathlib import Path

__all__ = ["file_problem", "source_file", "submission"]


def source_file(module: types.ModuleType, names: Sequence[str], folder: Path) -> Path:
    """A file with the code that defines ``names`` in ``module``.

    A module with a ``__file__`` is that file; otherwise (a notebook) the source of
    the cells that define the names, in order: the cells of a function's code, or
    of the methods of a class and of its bases defined there too (a base from a
    library, gymnasium.Env, comes with the cell's import).
    """
    if getattr(module, "__file__", None) and Path(module.__file__).is_file():
        return Path(module.__file__)
    files: list[str] = []
    for name in names:
        value = getattr(module, name, None)
        if inspect.isclass(value):
            codes = [
                getattr(v, "__code__", None)
                for klass in value.__mro__[:-1]
                if klass.__module__ == module.__name__
                for v in vars(klass).values()
            ]
        else:
            codes = [getattr(value, "__code__", None)]
        for code in codes:
            if code is not None and code.co_filename not in files:
                files.append(code.co_filename)
    lines = [line for f in files for line in [*linecache.getlines(f), "\n"]]
    path = folder / "submission.py"
    path.write_text("".join(lines), encoding="utf-8")
    return path


def submission(source, names: Sequence[str], folder: Path) -> tuple[Path, str]:
    """The file to grade (a path, or :func:`source_file` of a module) and its name."""
    if isinstance(source, types.ModuleType):
        return source_file(source, names, folder), source.__name__
    if isinstance(source, str | Path):
        return Path(source), Path(source).name
    raise TypeError(f"source must be a path to a .py file or a module, got {source!r}")


def file_problem(path: Path) -> str:
    """Why ``path`` cannot be graded (``""``: it can)."""
    if not path.is_file():
        return f"no such file: {path}"
    if path.suffix != ".py":
        return f"expected a .py file, got {path.name}"
    return ""
