"""Turn the book's MyST Markdown into plain Markdown that nbconvert renders.

nbconvert knows CommonMark and ``$`` math, not MyST. Without this step a deck
shows ``{cite}`sutton2018``` and ``:::{prf:definition}`` as text. The
rewrite keeps the meaning: citations become "Sutton and Barto (2018)",
labelled equations get the number the book gives them (``\\tag{n}``, numbered
per chapter in order), ``{eq}`` references become "(n)", directives become a
bold title and a block quote, targets ``(label)=`` disappear.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from nbconvert.preprocessors import Preprocessor

FENCE = re.compile(
    r"^(?P<indent>\s*)(?P<fence>`{3,}|:{3,})\{(?P<name>[\w:-]+)\}\s*(?P<arg>.*)$"
)
OPTION = re.compile(r"^\s*:(?P<key>[\w-]+):\s*(?P<value>.*)$")
TARGET = re.compile(r"^\(([\w:.-]+)\)=\s*$", re.MULTILINE)
LABELLED_EQ = re.compile(
    r"\$\$(?P<body>.+?)\$\$[ \t]*\((?P<label>[\w:.-]+)\)", re.DOTALL
)
ROLE = re.compile(r"\{(?P<role>[\w:-]+)\}`(?P<text>[^`]*)`")
BIB_ENTRY = re.compile(r"@\w+\s*\{\s*(?P<key>[^,\s]+)\s*,(?P<body>.*?)\n\}", re.DOTALL)

TITLES = {
    "prf:definition": "Definition",
    "prf:theorem": "Theorem",
    "prf:lemma": "Lemma",
    "prf:proof": "Proof",
    "prf:example": "Example",
    "prf:algorithm": "Algorithm",
    "prf:remark": "Remark",
    "prf:property": "Property",
    "exercise": "Exercise",
    "solution-start": "Solution",
    "solution": "Solution",
}
#: Directives with no text of their own on a slide.
SILENT = {"solution-end"}


@dataclass
class References:
    """What cross-references resolve to, gathered from every chapter."""

    citations: dict[str, str] = field(default_factory=dict)  # key -> "Name (Year)"
    labels: dict[str, str] = field(default_factory=dict)  # label -> "Definition (..)"


def _bib_field(body: str, name: str) -> str:
    match = re.search(
        rf"\b{name}\s*=\s*[{{\"](?P<v>.*?)[}}\"]\s*,?\s*$", body, re.M | re.I
    )
    return re.sub(r"[{}]", "", match.group("v")).strip() if match else ""


def read_bibtex(path: Path) -> dict[str, str]:
    """Map each BibTeX key to an author-year label such as "Sutton and Barto (2018)"."""
    out = {}
    for entry in BIB_ENTRY.finditer(Path(path).read_text(encoding="utf-8")):
        body = entry.group("body")
        authors = [
            a.strip() for a in _bib_field(body, "author").split(" and ") if a.strip()
        ]
        surnames = [a.split(",")[0] if "," in a else a.split()[-1] for a in authors]
        if len(surnames) > 2:
            who = f"{surnames[0]} et al."
        else:
            who = " and ".join(surnames) or entry.group("key")
        year = _bib_field(body, "year")
        out[entry.group("key")] = f"{who} ({year})" if year else who
    return out


def directive_labels(source: str) -> dict[str, str]:
    """Labels defined by directives in ``source``, with the text a link shows."""
    out = {}
    lines = source.splitlines()
    for i, line in enumerate(lines):
        match = FENCE.match(line)
        if not match:
            continue
        for option in lines[i + 1 :]:
            opt = OPTION.match(option)
            if not opt:
                break
            if opt.group("key") == "label":
                out[opt.group("value").strip()] = _title(
                    match.group("name"), match.group("arg")
                )
    return out


def _title(name: str, arg: str) -> str:
    if name == "admonition":
        return arg.strip() or "Note"
    kind = TITLES.get(name, name.split(":")[-1].replace("-", " ").capitalize())
    if name.startswith("solution"):
        arg = ""  # the argument is the exercise's label, not a title
    return f"{kind} ({arg.strip()})" if arg.strip() else kind


def _directives(lines: list[str]) -> list[str]:
    """Rewrite directive blocks (nested ones too) as bold title + block quote."""
    out: list[str] = []
    i = 0
    while i < len(lines):
        match = FENCE.match(lines[i])
        if not match:
            out.append(lines[i])
            i += 1
            continue
        fence, name = match.group("fence"), match.group("name")
        close = re.compile(rf"^\s*{re.escape(fence[0])}{{{len(fence)},}}\s*$")
        j = i + 1
        while j < len(lines) and OPTION.match(lines[j]):
            j += 1
        body_start, depth = j, 0
        while j < len(lines):
            inner = FENCE.match(lines[j])
            if inner and inner.group("fence")[0] == fence[0]:
                depth += 1
            elif close.match(lines[j]):
                if depth == 0:
                    break
                depth -= 1
            j += 1
        body = _directives(lines[body_start:j])
        i = j + 1
        if name in SILENT:
            continue
        if name == "math":
            out += ["$$", *body, "$$"]
            continue
        out.append(f"**{_title(name, match.group('arg'))}.**")
        text = [f"> {line}" if line.strip() else ">" for line in body]
        if any(line.strip() for line in body):
            out += ["", *text]
        out.append("")
    return out


def to_markdown(source: str, refs: References, equations: dict[str, int]) -> str:
    """Rewrite one Markdown cell; ``equations`` numbers labels (shared per chapter)."""

    def number(match: re.Match) -> str:
        label = match.group("label")
        n = equations.setdefault(label, len(equations) + 1)
        return f"$${match.group('body').rstrip()} \\tag{{{n}}}\n$$"

    text = LABELLED_EQ.sub(number, source)
    text = TARGET.sub("", text)
    text = "\n".join(_directives(text.splitlines()))

    def role(match: re.Match) -> str:
        name, content = match.group("role"), match.group("text")
        explicit = re.match(r"^(?P<text>.*?)\s*<(?P<target>[^>]+)>$", content, re.S)
        if explicit and explicit.group("text"):
            return explicit.group("text")
        target = explicit.group("target") if explicit else content
        if name in {"cite", "cite:p", "cite:t", "cite:ps", "cite:ts"}:
            keys = [k.strip() for k in target.split(",")]
            return "; ".join(refs.citations.get(k, k) for k in keys)
        if name == "eq":
            return f"({equations[target]})" if target in equations else f"({target})"
        if name == "math":
            return f"${target}$"
        return refs.labels.get(target, target)

    return ROLE.sub(role, text)


def equation_numbers(cells: list[str]) -> dict[str, int]:
    """Number the labelled equations of a chapter in reading order."""
    out: dict[str, int] = {}
    for source in cells:
        for match in LABELLED_EQ.finditer(source):
            out.setdefault(match.group("label"), len(out) + 1)
    return out


class MystToMarkdown(Preprocessor):
    """nbconvert preprocessor applying :func:`to_markdown` to Markdown cells."""

    def __init__(self, refs: References, **kw):
        super().__init__(**kw)
        self.refs = refs

    def preprocess(self, nb, resources):
        markdown = [c for c in nb.cells if c.cell_type == "markdown"]
        equations = equation_numbers([c.source for c in markdown])
        for cell in markdown:
            cell.source = to_markdown(cell.source, self.refs, equations)
        return nb, resources
