"""Turn a book notebook into a lecture deck that nbconvert's reveal template renders.

nbconvert knows CommonMark and ``$`` math, not MyST, and a notebook is not yet
a lecture. :class:`DeckPreprocessor` rewrites a copy of each chapter:

- a generated title slide (course, "Chapter N — title", the lecture credit,
  links to the chapter page and the handouts);
- no vertical stacks: every ``subslide`` becomes a ``slide``, so → and space
  step through every slide in order;
- package source never on a slide: cells with ``inspect.getsource`` or a
  ``literalinclude`` are left out;
- MyST rewritten as the book shows it: citations formatted by
  sphinxcontrib-bibtex's own referencing style (the one ``_config.yml`` sets),
  directives (``prf:*``, ``exercise``, admonitions) as titled boxes numbered
  per chapter, labelled equations ``\\tag{N.k}``, and ``{eq}``, ``{numref}``,
  ``{prf:ref}``, ``{ref}`` resolved with the labels of every chapter
  (:mod:`numbering`, the one place for the numbering rules);
- figures (contract 2) get "Figure N.k: caption" and their alt text; a
  figure in a folded solution is shown on its exercise's slide as a fragment;
- headings carry the book's section numbers ("5.2. Policy evaluation",
  :func:`numbering.section_numbers`);
- a slide that starts without a heading gets "<last heading> (continued)"
  (contract 5).
"""

from __future__ import annotations

import html
import re
from dataclasses import dataclass, field
from pathlib import Path

import nbformat
import numbering
from nbconvert.preprocessors import Preprocessor

FENCE = numbering.FENCE
OPTION = numbering.OPTION
LABELLED_EQ = numbering.LABELLED_EQ
TARGET = re.compile(r"^\(([\w:.-]+)\)=\s*$", re.MULTILINE)
ROLE = re.compile(r"\{(?P<role>[\w:-]+)\}`(?P<text>[^`]*)`")
HEADING = re.compile(r"^(?P<hashes>#{1,3})\s+(?P<text>.+?)\s*#*\s*$", re.MULTILINE)
CONTINUED = " (continued)"

#: Cells that show package source (contract 3): never on a slide.
SOURCE_LISTING = re.compile(r"\binspect\.getsource\b|\bgetsource\(|\{literalinclude\}")

#: Titles of directives that are not numbered.
TITLES = {
    "prf:proof": "Proof",
    "solution-start": "Solution",
    "solution": "Solution",
    "admonition": "Note",
    "note": "Note",
    "tip": "Tip",
    "important": "Important",
    "warning": "Warning",
    "caution": "Caution",
    "attention": "Attention",
    "hint": "Hint",
    "seealso": "See also",
    "dropdown": "Details",
}
#: Directives with no text of their own on a slide.
SILENT = {"solution-end"}
#: MyST citation roles -> sphinxcontrib-bibtex role names ({cite} is cite:p).
CITE_ROLES = {
    "cite": "p",
    "cite:p": "p",
    "cite:ps": "ps",
    "cite:t": "t",
    "cite:ts": "ts",
    "cite:ct": "ct",
    "cite:cts": "cts",
    "cite:author": "author",
    "cite:year": "year",
    "cite:yearpar": "yearpar",
}


class Citations:
    """Format citations exactly as sphinxcontrib-bibtex does in the book.

    Uses the referencing style named by ``bibtex_reference_style`` (the
    book's ``_config.yml``), through sphinxcontrib-bibtex's plugin registry,
    so a slide prints what the chapter page prints.
    """

    def __init__(self, bibfiles: list[Path], style: str = "author_year"):
        import pybtex.database
        import sphinxcontrib.bibtex.plugin as plugins

        self.entries = {}
        for path in bibfiles:
            data = pybtex.database.parse_file(str(path))
            self.entries.update(data.entries)
        try:
            cls = plugins.find_plugin("sphinxcontrib.bibtex.style.referencing", style)
        except Exception as error:  # pybtex raises its own PluginNotFound
            raise ValueError(f"unknown bibtex_reference_style {style!r}") from error
        self.style = cls()

    def format(self, role: str, keys: list[str]) -> str:
        """The text of ``{role}`keys``` ("[Sutton and Barto, 2018]")."""
        import pybtex.plugin
        from pybtex.richtext import BaseMultipartText
        from sphinxcontrib.bibtex.style.referencing import format_references
        from sphinxcontrib.bibtex.style.template import SphinxReferenceInfo

        if role not in CITE_ROLES:
            raise ValueError(f"unknown citation role {{{role}}}")
        missing = [k for k in keys if k not in self.entries]
        if missing:
            raise ValueError(f"citation keys not in the BibTeX files: {missing}")
        refs = [
            (self.entries[k], None, SphinxReferenceInfo(None, "", "", k, None, "", ""))
            for k in keys
        ]
        text = format_references(self.style, CITE_ROLES[role], refs)
        plain = pybtex.plugin.find_plugin("pybtex.backends", "plaintext")()

        def flat(node) -> str:
            if isinstance(node, str):
                return node
            if isinstance(node, BaseMultipartText):
                return "".join(flat(part) for part in node.parts)
            return node.render(plain)

        return flat(text)


@dataclass
class References:
    """What cross-references resolve to, gathered from every chapter first."""

    citations: Citations | None = None
    targets: dict[str, numbering.Target] = field(default_factory=dict)

    @classmethod
    def from_notebooks(cls, paths, citations: Citations | None = None):
        targets: list[numbering.Target] = []
        for path in paths:
            targets += numbering.notebook_targets(path)
        return cls(citations, numbering.label_map(targets))

    def target(self, label: str) -> numbering.Target:
        try:
            return self.targets[label]
        except KeyError:
            raise ValueError(f"reference to unknown label {label!r}") from None


def _title(name: str, arg: str, target: numbering.Target | None) -> str:
    """The title line of a directive box, as the book prints it."""
    arg = arg.strip()
    if name in SILENT:
        return ""
    if name.startswith("solution"):
        return "Solution"  # the argument is the exercise's label, not a title
    if target is not None and target.kind != "Equation":
        head = f"{target.kind} {target.number}".strip()
        return f"{head} ({arg})" if arg else head
    if name == "admonition":
        return arg or "Note"
    kind = TITLES.get(name, name.split(":")[-1].replace("-", " ").capitalize())
    return f"{kind} ({arg})" if arg else kind


class _Chapter:
    """Hands out the numbers of a chapter's items as its cells are rewritten.

    The numbers come from :func:`numbering.cell_targets` over the whole
    notebook, so leaving a cell off the deck never renumbers the rest.
    """

    def __init__(self, cells, chapter: int):
        self.chapter = chapter
        self.by_cell = {
            id(cell): list(found)
            for cell, found in zip(
                cells, numbering.cell_targets(cells, chapter), strict=True
            )
        }
        self.queue: list[numbering.Target] = []

    def start(self, cell) -> None:
        self.queue = self.by_cell.get(id(cell), [])

    def next(self, kind: str, label: str) -> numbering.Target:
        for i, target in enumerate(self.queue):
            if target.kind == kind and (target.label == label or not label):
                return self.queue.pop(i)
        raise ValueError(f"no number for {kind} {label!r}")


def _directives(lines: list[str], chapter: _Chapter) -> list[str]:
    """Rewrite directive blocks (nested ones too) as titled HTML boxes."""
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
        options = {}
        while j < len(lines) and OPTION.match(lines[j]):
            opt = OPTION.match(lines[j])
            options[opt.group("key")] = opt.group("value").strip()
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
        body = _directives(lines[body_start:j], chapter)
        i = j + 1
        if name in SILENT:
            continue
        if name == "math":
            label = options.get("label", "")
            tag = ""
            if label:
                tag = f" \\tag{{{chapter.next('Equation', label).number}}}"
            out += ["$$", *body[:-1], (body[-1] if body else "") + tag, "$$"]
            continue
        kind = numbering.KINDS.get(name)
        target = None
        if kind and kind not in {"Equation", "Figure", "Table"}:
            if "nonumber" not in options:
                target = chapter.next(kind, options.get("label", ""))
        elif kind == "Table" and match.group("arg").strip():
            chapter.next(kind, options.get("label") or options.get("name", ""))
        title = html.escape(_title(name, match.group("arg"), target))
        css = "rlnotes-box rlnotes-" + re.sub(r"[^\w-]", "-", name)
        out += [
            "",
            f'<div class="{css}">',
            f'<p class="rlnotes-box-title">{title}</p>',
            "",
            *body,
            "",
            "</div>",
            "",
        ]
    return out


def to_markdown(source: str, refs: References, chapter: _Chapter) -> str:
    """Rewrite one Markdown cell of ``chapter`` (numbers shared across its cells)."""

    def tag(match: re.Match) -> str:
        label = match.group("label")
        target = chapter.next("Equation", label)
        # the anchor lets a link (and the tests) find the equation by its label
        # (an HTML block of its own: "$$" must stay at the start of its line)
        start = match.string.rfind("\n", 0, match.start()) + 1
        indent = re.match(r"[ \t]*", match.string[start:]).group(0)
        anchor = f'<span class="rlnotes-eq" id="{html.escape(label)}"></span>'
        body = match.group("body").rstrip()
        return f"\n\n{indent}{anchor}\n\n{indent}$${body} \\tag{{{target.number}}}\n$$"

    text = LABELLED_EQ.sub(tag, source)
    text = TARGET.sub("", text)
    text = "\n".join(_directives(text.splitlines(), chapter))
    return resolve_roles(text, refs)


def resolve_roles(text: str, refs: References) -> str:
    """Replace MyST roles (citations, references, math) by the text they show."""

    def role(match: re.Match) -> str:
        name, content = match.group("role"), match.group("text")
        explicit = re.match(r"^(?P<text>.*?)\s*<(?P<target>[^>]+)>$", content, re.S)
        if explicit and explicit.group("text"):
            text = explicit.group("text")
            if name == "numref" and refs.targets.get(explicit.group("target")):
                found = refs.target(explicit.group("target"))
                text = text.replace("{number}", found.number)
                text = text.replace("%s", found.number)
            return text
        target = explicit.group("target") if explicit else content
        if name in CITE_ROLES:
            if refs.citations is None:
                raise ValueError("citations on a slide but no BibTeX files configured")
            keys = [k.strip() for k in target.split(",")]
            return refs.citations.format(name, keys)
        if name == "math":
            return f"${target}$"
        if name == "doc":
            return target
        if name in {"eq", "numref", "prf:ref", "ref"}:
            found = refs.target(target)
            if name == "ref" and found.kind == "Section":
                return found.title
            return found.name
        return content

    return ROLE.sub(role, text)


def number_headings(source: str, numbers: list[str]) -> str:
    """Put the book's section numbers before the headings: "## 5.2. Policy ..."."""
    matches = numbering.heading_matches(source)
    if len(matches) != len(numbers):
        raise ValueError(f"{len(matches)} headings but {len(numbers)} numbers")
    for match, n in reversed(list(zip(matches, numbers, strict=True))):
        if n:
            at = match.start("text")
            source = f"{source[:at]}{n}. {source[at:]}"
    return source


def _slide_type(cell) -> str:
    return cell.metadata.get("slideshow", {}).get("slide_type", "-")


def _set_slide_type(cell, slide_type: str) -> None:
    cell.metadata.setdefault("slideshow", {})["slide_type"] = slide_type


def shows_source(cell) -> bool:
    """Whether a cell prints package source (``inspect.getsource``, literalinclude)."""
    return bool(SOURCE_LISTING.search(cell.source))


def drop_source_listings(cells: list) -> list:
    """Leave out source listings; a slide they started starts at the next cell."""
    out, pending = [], None
    for cell in cells:
        kind = _slide_type(cell)
        if shows_source(cell):
            if kind in {"slide", "subslide"}:
                pending = kind
            continue
        if pending and kind not in {"notes", "skip"}:
            if kind in {"-", "fragment"}:
                _set_slide_type(cell, pending)
            pending = None
        out.append(cell)
    return out


SOLUTION_START = re.compile(
    r"^\s*(?:`{3,}|:{3,})\{solution-start\}\s*(?P<label>[\w:.-]*)", re.M
)
SOLUTION_END = re.compile(r"^\s*(?:`{3,}|:{3,})\{solution-end\}", re.M)


def _is_figure(cell) -> bool:
    return cell.cell_type == "code" and isinstance(
        (cell.metadata.get("mystnb") or {}).get("figure"), dict
    )


def solution_figures(cells: list) -> dict[int, str]:
    """Figure cells inside a folded solution: ``{index: exercise label}``.

    A solution sits in skipped cells (the book folds it, the deck leaves it
    out), but its figure is what the lecturer shows once the room has
    guessed: the deck shows it (see :func:`show_solution_figures`).
    """
    found, label = {}, None
    for i, cell in enumerate(cells):
        if cell.cell_type == "markdown":
            start = SOLUTION_START.search(cell.source)
            if start:
                label = start.group("label")
            if SOLUTION_END.search(cell.source):
                label = None
        elif label is not None and _is_figure(cell) and _slide_type(cell) == "skip":
            found[i] = label
    return found


def show_solution_figures(cells: list, refs: References) -> int:
    """Put each figure of a folded solution on its exercise's slide, as a fragment.

    The exercise is shown first; → reveals the figure (output only, no code),
    titled "Solution to Exercise N.k" as in the book. A figure skipped
    outside a solution stays off the deck. Returns how many were shown.
    """
    shown = solution_figures(cells)
    for i, label in shown.items():
        cell = cells[i]
        _set_slide_type(cell, "fragment")
        cell.metadata["transient"] = {"remove_source": True}
        target = refs.targets.get(label)
        cell.metadata["rlnotes_solution"] = (
            f"Solution to {target.name}" if target else "Solution"
        )
    return len(shown)


def flatten(cells: list) -> None:
    """No vertical stacks: every subslide becomes a slide of its own."""
    for cell in cells:
        if _slide_type(cell) == "subslide":
            _set_slide_type(cell, "slide")


def unwrap_notes(source: str) -> str:
    """The body of a ``Speaker notes`` admonition (contract 4), or the text."""
    lines = source.strip().splitlines()
    match = FENCE.match(lines[0]) if lines else None
    if not (match and match.group("name") == "admonition"):
        return source
    fence = match.group("fence")
    close = re.compile(rf"^\s*{re.escape(fence[0])}{{{len(fence)},}}\s*$")
    if not close.match(lines[-1]):
        return source
    body = lines[1:-1]
    while body and OPTION.match(body[0]):
        body = body[1:]
    return "\n".join(body).strip()


def headings(source: str) -> list[str]:
    """The h1-h3 headings of a Markdown cell, in order."""
    return [
        m.group("text") for m in HEADING.finditer(source) if _outside_code(source, m)
    ]


def _outside_code(source: str, match: re.Match) -> bool:
    return source[: match.start()].count("```") % 2 == 0


def starts_with_heading(source: str) -> bool:
    """Whether a Markdown cell's first line is an h1-h3 heading."""
    stripped = source.lstrip()
    return bool(HEADING.match(stripped)) and stripped.startswith("#")


def continuation_headings(cells: list) -> int:
    """Give each slide that starts without a heading "<last heading> (continued)".

    Returns how many headings were added (contract 5). Runs after every other
    rewrite, so the heading text is plain Markdown and math.
    """
    last, added, index = "", 0, 0
    while index < len(cells):
        cell = cells[index]
        kind = _slide_type(cell)
        if kind == "slide":
            heading = cell.cell_type == "markdown" and starts_with_heading(cell.source)
            if not heading and last:
                text = f"## {last}{CONTINUED}"
                if cell.cell_type == "markdown":
                    cell.source = f"{text}\n\n{cell.source.lstrip()}"
                else:
                    _set_slide_type(cell, "-")
                    new = nbformat.v4.new_markdown_cell(text)
                    _set_slide_type(new, "slide")
                    cells.insert(index, new)
                    index += 1
                added += 1
        if cell.cell_type == "markdown" and kind not in {"notes", "skip"}:
            for text in headings(cell.source):
                last = text.removesuffix(CONTINUED)
        index += 1
    return added


def chapter_title(cells: list) -> str:
    """The text of the notebook's first ``# `` heading."""
    for cell in cells:
        if cell.cell_type == "markdown":
            match = re.search(r"^#\s+(.+?)\s*$", cell.source, re.MULTILINE)
            if match:
                return match.group(1)
    raise ValueError("the notebook has no '# ' title heading")


@dataclass(frozen=True)
class TitleSlide:
    """What the generated first slide of a deck shows."""

    course: str
    chapter: int
    title: str
    credit: str
    chapter_url: str
    pdf_url: str
    notes_url: str

    @property
    def deck_title(self) -> str:
        """The deck's and the PDF's title: "5. Dynamic programming"."""
        return f"{self.chapter}. {self.title}"

    def cell(self):
        e = html.escape
        text = (
            '<div class="rlnotes-title-slide">\n'
            f'<p class="rlnotes-course">{e(self.course)}</p>\n'
            f'<h1 class="rlnotes-chapter-title">Chapter {self.chapter} — '
            f"{e(self.title)}</h1>\n"
            f'<p class="rlnotes-credit">{e(self.credit)}</p>\n'
            '<p class="rlnotes-title-links">'
            f'<a href="{e(self.chapter_url)}">Read the chapter</a> · '
            f'<a href="{e(self.pdf_url)}">Slides PDF</a> · '
            f'<a href="{e(self.notes_url)}">Notes handout PDF</a></p>\n'
            "</div>"
        )
        cell = nbformat.v4.new_markdown_cell(text)
        _set_slide_type(cell, "slide")
        cell.metadata["rlnotes_title_slide"] = True
        return cell


def figure_metadata(cell, refs: References, chapter: _Chapter) -> None:
    """Caption "Figure N.k: ..." and alt text of a figure cell (contract 2)."""
    mystnb = cell.metadata.get("mystnb") or {}
    figure = mystnb.get("figure")
    alt = (mystnb.get("image") or {}).get("alt", "")
    if alt:
        cell.metadata["rlnotes_alt"] = alt
    if not isinstance(figure, dict):
        return
    target = chapter.next("Figure", figure.get("name", ""))
    caption = resolve_roles(figure.get("caption", ""), refs).strip()
    cell.metadata["rlnotes_caption"] = f"Figure {target.number}: {caption}".rstrip(": ")
    cell.metadata["rlnotes_figure_label"] = figure.get("name", "")


class DeckPreprocessor(Preprocessor):
    """Make a lecture deck of a chapter notebook (see the module docstring).

    Runs before nbconvert's reveal metadata step. Needs
    ``resources["rlnotes"]["title_slide"]`` (a :class:`TitleSlide`) and
    ``resources["rlnotes"]["chapter"]``.
    """

    def __init__(self, refs: References, **kw):
        super().__init__(**kw)
        self.refs = refs

    def preprocess(self, nb, resources):
        info = resources["rlnotes"]
        chapter = _Chapter(nb.cells, info["chapter"])
        sections = {
            id(cell): found
            for cell, found in zip(
                nb.cells,
                numbering.section_numbers(nb.cells, info["chapter"]),
                strict=True,
            )
        }
        cells = drop_source_listings(list(nb.cells))
        flatten(cells)
        info["solution_figures"] = show_solution_figures(cells, self.refs)
        for cell in cells:
            chapter.start(cell)
            if cell.cell_type == "markdown":
                source = cell.source
                if _slide_type(cell) == "notes":
                    source = unwrap_notes(source)
                else:
                    source = number_headings(source, sections[id(cell)])
                cell.source = to_markdown(source, self.refs, chapter)
            elif cell.cell_type == "code":
                figure_metadata(cell, self.refs, chapter)
        visible = [c for c in cells if _slide_type(c) not in {"notes", "skip"}]
        if visible:
            _set_slide_type(visible[0], "slide")
        info["continued"] = continuation_headings(cells)
        nb.cells = [info["title_slide"].cell(), *cells]
        nb.metadata["title"] = info["title_slide"].deck_title
        return nb, resources


class OneSectionPerSlide(Preprocessor):
    """No vertical stacks in the HTML either: one ``<section>`` per slide.

    nbconvert's reveal template opens a slide's ``<section>`` and, inside it,
    one per subslide. After :func:`flatten` every slide is its own subslide,
    which would nest a ``<section>`` in each slide (a stack of one). Runs after
    nbconvert's reveal metadata step and drops the subslide markers.
    """

    def preprocess(self, nb, resources):
        for cell in nb.cells:
            cell.metadata.pop("subslide_start", None)
            cell.metadata.pop("subslide_end", None)
        return nb, resources
