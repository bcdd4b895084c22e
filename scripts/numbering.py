"""One numbering for the book, the decks and the PDFs (contract 1).

The chapter number is the two-digit prefix of the notebook's file name
(``05_dynamic_programming.ipynb`` is chapter 5, ``00_...`` chapter 0). Inside a
chapter every kind of numbered thing has its own counter, counted in document
order: equations "(5.3)", "Figure 5.1", "Table 5.1", "Exercise 5.2",
"Algorithm 5.1", "Definition 5.1", "Theorem 5.1", ... What is numbered:

- a display equation with a label, ``$$ ... $$ (label)`` or ``{math}`` with
  ``:label:`` (unlabelled equations carry no number, as in Sphinx);
- a ``{prf:...}`` directive (not ``prf:proof``) or ``{exercise}``, unless it has
  ``:nonumber:``;
- a code cell with ``mystnb.figure`` metadata (contract 2), a ``{figure}`` with a
  caption, a ``{table}`` / ``{list-table}`` with a title.

:func:`chapter_targets` lists them with their labels; the decks build resolves
``{eq}``, ``{numref}``, ``{prf:ref}`` and ``{ref}`` with them, and the book
(Sphinx, with per-chapter numbering) must print the same numbers.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

PREFIX = re.compile(r"^(?P<n>\d{2})_")
FENCE = re.compile(
    r"^(?P<indent>\s*)(?P<fence>`{3,}|:{3,})\{(?P<name>[\w:-]+)\}\s*(?P<arg>.*)$"
)
OPTION = re.compile(r"^\s*:(?P<key>[\w-]+):\s*(?P<value>.*)$")
LABELLED_EQ = re.compile(
    r"\$\$(?P<body>.+?)\$\$[ \t]*\((?P<label>[\w:.-]+)\)", re.DOTALL
)
TARGET_HEADING = re.compile(
    r"^\((?P<label>[\w:.-]+)\)=\s*\n+(?P<hashes>#{1,6})\s+(?P<title>.+)$", re.M
)

#: Directive name -> the kind it is numbered as (one counter per kind).
KINDS = {
    "prf:algorithm": "Algorithm",
    "prf:axiom": "Axiom",
    "prf:conjecture": "Conjecture",
    "prf:corollary": "Corollary",
    "prf:criterion": "Criterion",
    "prf:definition": "Definition",
    "prf:example": "Example",
    "prf:lemma": "Lemma",
    "prf:observation": "Observation",
    "prf:property": "Property",
    "prf:proposition": "Proposition",
    "prf:remark": "Remark",
    "prf:theorem": "Theorem",
    "exercise": "Exercise",
    "figure": "Figure",
    "table": "Table",
    "list-table": "Table",
    "math": "Equation",
}


@dataclass(frozen=True)
class Target:
    """Something a cross-reference can point at, with its number."""

    label: str
    kind: str  # "Equation", "Figure", "Definition", ..., "Section"
    number: str  # "5.3"; "" when not numbered
    title: str = ""  # directive title, figure caption or section heading
    chapter: int = 0

    @property
    def name(self) -> str:
        """How the book names it: "(5.3)", "Figure 5.1", "Definition 5.1"."""
        if self.kind == "Equation":
            return f"({self.number})"
        if self.kind == "Section" or not self.number:
            return self.title or self.kind
        return f"{self.kind} {self.number}"


def chapter_number(path: str | Path) -> int | None:
    """Chapter number of a notebook or page by contract 1: its two-digit prefix.

    ``book/05_dynamic_programming.ipynb`` (or the docname
    ``book/05_dynamic_programming``) is chapter 5, ``00_introduction`` chapter 0;
    a page without the prefix (index, references, errata) has none: ``None``.
    The one definition, used by the decks, the numbering and the book's Sphinx
    extension (scripts/sphinx_offline.py).
    """
    if not isinstance(path, str | Path):
        raise TypeError(f"path must be a str or Path, not {type(path).__name__}")
    match = PREFIX.match(Path(path).name)
    return int(match.group("n")) if match else None


def number(chapter: int, k: int) -> str:
    """The k-th (1-based) item of its kind in ``chapter``: "5.3"."""
    if chapter < 0 or k < 1:
        raise ValueError(f"no number for chapter {chapter}, item {k}")
    return f"{chapter}.{k}"


def _options(lines: list[str], start: int) -> dict[str, str]:
    out = {}
    for line in lines[start:]:
        opt = OPTION.match(line)
        if not opt:
            break
        out[opt.group("key")] = opt.group("value").strip()
    return out


def _markdown_items(source: str) -> list[tuple[int, str, str, str, bool]]:
    """(position, kind, label, title, numbered) of what ``source`` defines."""
    items = []
    for match in LABELLED_EQ.finditer(source):
        items.append((match.start(), "Equation", match.group("label"), "", True))
    lines = source.splitlines(keepends=True)
    position = 0
    for i, line in enumerate(lines):
        match = FENCE.match(line.rstrip("\n"))
        if match:
            name, arg = match.group("name"), match.group("arg").strip()
            options = _options([x.rstrip("\n") for x in lines], i + 1)
            kind = KINDS.get(name)
            label = options.get("label") or options.get("name") or ""
            if kind == "Equation":
                numbered = bool(label)  # Sphinx numbers labelled math only
            elif kind == "Table":
                numbered = bool(arg)  # a table is numbered by its title
            else:
                numbered = "nonumber" not in options
            if kind is not None:
                items.append((position, kind, label, arg, numbered))
        position += len(line)
    for match in TARGET_HEADING.finditer(source):
        title = match.group("title").strip()
        items.append((match.start(), "Section", match.group("label"), title, False))
    return sorted(items, key=lambda item: item[0])


def cell_items(cell) -> list[tuple[str, str, str, bool]]:
    """(kind, label, title, numbered) of one notebook cell, in document order."""
    if cell.get("cell_type") == "markdown":
        source = cell.get("source", "")
        if isinstance(source, list):
            source = "".join(source)
        return [item[1:] for item in _markdown_items(source)]
    figure = (cell.get("metadata", {}).get("mystnb") or {}).get("figure")
    if cell.get("cell_type") == "code" and isinstance(figure, dict):
        return [("Figure", figure.get("name", ""), figure.get("caption", ""), True)]
    return []


def cell_targets(cells, chapter: int) -> list[list[Target]]:
    """The numbered or labelled items of each cell, counted over the chapter."""
    counters: dict[str, int] = {}
    out = []
    for cell in cells:
        found = []
        for kind, label, title, numbered in cell_items(cell):
            n = ""
            if numbered:
                counters[kind] = counters.get(kind, 0) + 1
                n = number(chapter, counters[kind])
            found.append(Target(label, kind, n, title, chapter))
        out.append(found)
    return out


def chapter_targets(cells, chapter: int) -> list[Target]:
    """Every numbered or labelled item of a chapter's cells, in document order."""
    return [target for found in cell_targets(cells, chapter) for target in found]


def notebook_targets(path: str | Path) -> list[Target]:
    """:func:`chapter_targets` of the notebook at ``path``."""
    import nbformat

    chapter = chapter_number(path)
    if chapter is None:
        raise ValueError(
            f"{Path(path).name!r} has no two-digit chapter prefix such as '05_'"
        )
    nb = nbformat.read(Path(path), as_version=4)
    return chapter_targets(nb.cells, chapter)


def label_map(targets: list[Target]) -> dict[str, Target]:
    """Labelled targets by label; a label defined twice is an error."""
    out: dict[str, Target] = {}
    for target in targets:
        if not target.label:
            continue
        if target.label in out:
            raise ValueError(f"label {target.label!r} is defined twice")
        out[target.label] = target
    return out


#: Section depth numbered in the book (``_toc.yml``: ``options: numbered: 2``):
#: the chapter (``#``, "5.") and its sections (``##``, "5.2."); deeper
#: headings carry no number.
SECTION_DEPTH = 2
HEADING_LINE = re.compile(
    r"^(?P<hashes>#{1,6})[ \t]+(?P<text>\S.*?)[ \t]*#*[ \t]*$", re.M
)


def heading_matches(source: str) -> list[re.Match]:
    """The Markdown headings of ``source`` outside code fences, in order."""
    return [
        m
        for m in HEADING_LINE.finditer(source)
        if source[: m.start()].count("```") % 2 == 0
    ]


def section_numbers(cells, chapter: int, depth: int = SECTION_DEPTH) -> list[list[str]]:
    """Per cell, the number the book prints before each of its headings.

    Counted over the whole chapter in document order, as Sphinx numbers the
    toctree: the ``#`` title is "5", the k-th ``##`` section "5.k" (printed
    "5.k. Title"); a heading deeper than ``depth`` gets "".
    """
    if depth < 1:
        raise ValueError(f"depth must be at least 1, not {depth}")
    counters = [0] * 6
    out = []
    for cell in cells:
        found = []
        source = cell.get("source", "") if cell.get("cell_type") == "markdown" else ""
        if isinstance(source, list):
            source = "".join(source)
        for match in heading_matches(source):
            level = len(match.group("hashes"))
            if level == 1:
                found.append(str(chapter))
                continue
            counters[level - 1] += 1
            counters[level:] = [0] * (6 - level)
            if level <= depth:
                found.append(".".join([str(chapter), *map(str, counters[1:level])]))
            else:
                found.append("")
        out.append(found)
    return out
