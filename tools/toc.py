"""The book's table of contents and chapter numbers (contract 1).

The bottom layer of the build scripts: the Sphinx extension, the notebooks
zip and the decks all read the chapters from here.
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
#: Contract 1: a chapter is a page whose file name starts with two digits.
PREFIX = re.compile(r"^(?P<n>\d{2})_")


def chapter_number(path: str | Path) -> int | None:
    """Chapter number of a notebook or page by contract 1: its two-digit prefix.

    ``book/05_dynamic_programming.ipynb`` (or the docname
    ``book/05_dynamic_programming``) is chapter 5; a page without the prefix
    (index, references, errata) has none. The one definition, used by the book
    and the decks.

    >>> chapter_number("book/05_dynamic_programming"), chapter_number("book/errata")
    (5, None)
    """
    if not isinstance(path, str | Path):
        raise TypeError(f"path must be a str or Path, not {type(path).__name__}")
    match = PREFIX.match(Path(path).name)
    return int(match.group("n")) if match else None


def toc_docnames(toc_path: Path = ROOT / "_toc.yml") -> list[str]:
    """Every ``file:`` entry of a jb-book ``_toc.yml``, root first, in order."""
    toc = yaml.safe_load(Path(toc_path).read_text(encoding="utf-8"))
    names: list[str] = []

    def walk(node) -> None:
        if isinstance(node, dict):
            for key in ("root", "file"):
                if isinstance(node.get(key), str):
                    names.append(node[key])
            for key in ("parts", "chapters", "sections"):
                for child in node.get(key) or []:
                    walk(child)
        elif isinstance(node, list):
            for child in node:
                walk(child)

    walk(toc)
    return [
        str(Path(name).with_suffix("")) if name.endswith(".ipynb") else name
        for name in names
    ]
