"""Cut the slide decks out of the built book, and print their PDF handouts.

The slides are written in the chapters, as ``{slide}`` directives
(tools/sphinx_offline.py) that Sphinx renders, hidden, into each chapter
page. ``python -m tools.slides build`` reads the built pages
(``_build/html/book/NN_*.html``) and writes one reveal.js deck per chapter,
``_build/html/slides/NN_*.slides.html``: a title slide, then one slide per
``{slide}``, whose speaker notes are the book text that follows it up to the
next slide. Numbers, cross-references, citations and boxes are Sphinx's, so
they are the book's by construction. ``book/lecture.yml`` lists slide ids for
the seed lecture as one deck, ``lecture.slides.html``.

``python -m tools.slides check`` applies the slide rules (RULES) to the
built decks; ``survey`` prints per deck the numbers the rules are about.

``python -m tools.slides pdf`` prints each deck (reveal's ``?print-pdf``
view, headless Chromium) to ``NAME.pdf`` and a notes handout (each slide, then
its notes) to ``NAME-notes.pdf``. Without Chromium it says so and skips,
unless ``RLNOTES_REQUIRE_BROWSER=1``.
"""

from __future__ import annotations

import argparse
import copy
import html
import json
import os
import posixpath
import re
import statistics
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from bs4 import BeautifulSoup, NavigableString, Tag

from tools import browser, web_assets
from tools.toc import chapter_number, toc_docnames

ROOT = web_assets.ROOT
TEMPLATE = ROOT / "templates" / "rlnotes_reveal"
HTML_DIR = ROOT / "_build" / "html"
SLIDES_SUBDIR = "slides"
LECTURE = ROOT / "book" / "lecture.yml"
SLIDE_WIDTH, SLIDE_HEIGHT = 1280, 720


class _Handouts:
    """Where a deck named ``name`` and its two PDF handouts live (from the root)."""

    name: str
    docname: str

    @property
    def page(self) -> str:
        """The book page the deck belongs to, relative to the HTML root."""
        return f"{self.docname}.html"

    @property
    def deck(self) -> str:
        """The deck, relative to the HTML root."""
        return f"{SLIDES_SUBDIR}/{self.name}.slides.html"

    @property
    def pdf(self) -> str:
        """The PDF handout, relative to the HTML root."""
        return f"{SLIDES_SUBDIR}/{self.name}.pdf"

    @property
    def notes_pdf(self) -> str:
        """The notes handout (slides with their speaker notes), relative to the root."""
        return f"{SLIDES_SUBDIR}/{self.name}-notes.pdf"


@dataclass(frozen=True)
class Deck(_Handouts):
    """A chapter notebook and where its page and deck live in the book."""

    notebook: Path
    docname: str  # e.g. "book/01_markov_processes", as in _toc.yml

    @property
    def name(self) -> str:
        return Path(self.docname).name

    @property
    def chapter(self) -> int:
        """The chapter number, from the file prefix (contract 1)."""
        return chapter_number(self.notebook)


@dataclass(frozen=True)
class LectureDeck(_Handouts):
    """The seed lecture as one deck: slides picked from the chapters by label.

    Its book page is the index, which links it.
    """

    spec: Path = LECTURE
    name: str = "lecture"
    docname: str = "book/index"
    notebook: None = None
    chapter: None = None


def decks(root: Path = ROOT) -> list[Deck]:
    """The chapters in ``_toc.yml`` that are notebooks, in book order.

    A chapter is a notebook with a two-digit file prefix (contract 1); an
    unnumbered notebook page such as ``book/errata`` is an appendix with no deck.
    """
    found = [
        Deck(root / f"{name}.ipynb", name)
        for name in toc_docnames(root / "_toc.yml")
        if (root / f"{name}.ipynb").is_file() and chapter_number(name) is not None
    ]
    names = [deck.name for deck in found]
    clashes = sorted({name for name in names if names.count(name) > 1})
    if clashes:
        raise ValueError(f"two chapters would share a deck file name: {clashes}")
    return found


def book_config(root: Path = ROOT) -> dict:
    """The book's ``_config.yml``."""
    return yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8"))


def mathjax_config(root: Path = ROOT) -> dict:
    """The book's ``mathjax3_config``: the same macros on the slides."""
    sphinx = (book_config(root).get("sphinx") or {}).get("config") or {}
    return copy.deepcopy(sphinx.get("mathjax3_config") or {})


def lecture_credit(config: dict) -> str:
    """The lecture the book is based on, as ``_config.yml``'s author names it."""
    author = str(config.get("author") or "")
    match = re.search(r"\b(Based on .+?)\.?$", author)
    if not match:
        raise ValueError(
            f"_config.yml's author {author!r} does not name the lecture"
            " ('Based on ...')"
        )
    return match.group(1)


# --- cutting a chapter page ---------------------------------------------------


@dataclass
class Slide:
    """One slide cut out of a chapter page (HTML fragments, URLs from the root)."""

    label: str
    heading: str
    body: str
    notes: str
    book_url: str  # the section of the book the slide summarises
    section: str  # its number and title, e.g. "5.2 Policy evaluation"
    classes: list[str] = field(default_factory=list)
    shown: tuple[str, ...] = ()  # ids of the book elements shown on the slide


@dataclass
class Chapter:
    """A chapter page cut into its title, its opening text and its slides."""

    docname: str
    number: int | None
    title: str
    intro: str
    slides: list[Slide]


#: Book elements that are not notes: code, its output, the page's own links.
NOT_NOTES = (
    "div.cell",
    "p.rlnotes-deck-links",
    "div.dropdown",
    "details",
    "figure",
    "table",
    "div.rl-slide",
    "div.pst-scrollable-table-container",
)


def _relink(element: Tag, page: str) -> None:
    """Rewrite the relative URLs of ``element`` (from ``page``) to the HTML root."""
    base = posixpath.dirname(page)
    for tag in element.find_all(True):
        for attr in ("src", "href"):
            url = tag.get(attr)
            if not url or re.match(r"^[a-z][a-z0-9+.-]*:", url):
                continue
            if url.startswith("#"):
                url = page + url
            else:
                url = posixpath.normpath(posixpath.join(base, url))
            tag[attr] = "@root/" + url


def _plain(element: Tag) -> str:
    return " ".join(element.get_text(" ").split())


def _section_title(section: Tag) -> str:
    heading = section.find(re.compile(r"^h[1-6]$"))
    return _plain(heading).rstrip("#").strip() if heading else ""


def _notes_blocks(block: Tag) -> list[Tag]:
    """What of a book block goes into the notes (a copy): text, math, boxes."""
    if block.name == "figure" or block.select_one("figure"):
        return [
            BeautifulSoup(f"<p>{_plain(caption)}</p>", "html.parser").p
            for caption in block.select("figcaption")
        ]
    if block.css.match(", ".join(NOT_NOTES)):
        return []
    keep = copy.copy(block)
    for sel in NOT_NOTES + ("a.headerlink", "span.eqno"):
        for inner in keep.select(sel):
            inner.decompose()
    return [_flatten(keep)] if _plain(keep) else []


def _flatten(element: Tag) -> Tag:
    """``element`` with its inner ``<section>`` (sphinx-proof's) made ``<div>``.

    Reveal takes every ``section`` under the slides for a slide.
    """
    for inner in element.find_all("section"):
        inner.name = "div"
    if element.name == "section":
        element.name = "div"
    return element


def _shows(block: Tag, shown: tuple[str, ...]) -> bool:
    """Whether ``block`` is, or holds the figure, one of the ids in ``shown``."""
    if not shown:
        return False
    ids = {block.get("id")} | {f.get("id") for f in block.select("figure[id]")}
    return bool(ids & set(shown))


def _walk(node: Tag, sections: list[Tag]):
    """The page's blocks in reading order, each with its enclosing sections."""
    for child in node.children:
        if not isinstance(child, Tag):
            continue
        if child.name == "section":
            yield child, [*sections, child], "section"
            yield from _walk(child, [*sections, child])
        elif child.name in ("h1", "h2", "h3", "h4", "h5", "h6"):
            continue
        else:
            yield child, sections, "block"


def _slide_body(div: Tag, soup: BeautifulSoup, page: str) -> tuple[str, list[str]]:
    """The slide's visible body: its own text, then what it shows from the book."""
    body = _flatten(copy.copy(div))
    body.name = "div"
    title = body.select_one("p.rl-slide-title")
    if title:
        title.decompose()
    extra: list[str] = []
    if div.get("data-fragments"):
        for item in body.select(":scope > ul > li, :scope > ol > li"):
            item["class"] = [*item.get("class", []), "fragment"]
    parts = [body.decode_contents()]
    for ref in (div.get("data-show") or "").split():
        target = soup.find(id=ref)
        if target is None:
            raise ValueError(
                f"{page}: slide {div['id']} shows #{ref}, which is not on the page"
            )
        shown = _flatten(copy.copy(target))
        for caption in shown.select("figcaption"):
            number = caption.select_one("span.caption-number")
            extra.append(f"<p>{_plain(caption).rstrip('#').strip()}</p>")
            caption.clear()
            if number:
                caption.append(number)
        for link in shown.select("a.headerlink"):
            link.decompose()
        parts.append(str(shown))
    for tag in (div.get("data-frames") or "").split():
        cell = soup.select_one(f"div.cell.tag_{tag}")
        if cell is None:
            raise ValueError(
                f"{page}: slide {div['id']} animates cell tag {tag!r}, not on the page"
            )
        images = cell.select("div.cell_output img")
        if len(images) < 2:
            raise ValueError(
                f"{page}: cell tag {tag!r} has {len(images)} images, frames need 2+"
            )
        frames = []
        title = _plain(div.select_one("p.rl-slide-title") or div)
        for i, img in enumerate(images):
            img = copy.copy(img)
            img["class"] = ["rl-frame"] + (["fragment"] if i else [])
            img["data-frame"] = str(i + 1)
            img["alt"] = f"{title}: step {i + 1} of {len(images)}"
            frames.append(str(img))
        parts.append(f'<div class="r-stack rl-frames">{"".join(frames)}</div>')
    for tag in (div.get("data-demo") or "").split():
        cell = soup.select_one(f"div.cell.tag_{tag}")
        if cell is None:
            raise ValueError(
                f"{page}: slide {div['id']} runs cell tag {tag!r}, not on the page"
            )
        demo = _flatten(copy.copy(cell))
        for hidden in demo.select("details, div.dropdown, summary"):
            hidden.decompose()
        demo["class"] = ["rl-demo"]
        parts.append(str(demo))
    return "".join(parts), extra


def cut_chapter(page_html: str, page: str) -> Chapter:
    """Cut one built chapter page (``page`` is its path from the HTML root)."""
    soup = BeautifulSoup(page_html, "html.parser")
    article = soup.select_one("article.bd-article")
    if article is None:
        raise ValueError(f"{page}: no article.bd-article (not a Jupyter Book page?)")
    h1 = article.find("h1")
    title = _plain(h1).rstrip("#").strip() if h1 else page
    title = re.sub(r"^\d+\.\s*", "", title)
    for link in article.select("a.headerlink"):
        link.decompose()
    _relink(article, page)
    intro: list[str] = []
    slides: list[Slide] = []
    pending_heading: list[str] = []
    for block, sections, kind in _walk(article, []):
        if kind == "section":
            heading = block.find(re.compile(r"^h[2-6]$"), recursive=False)
            if heading is not None and (slides or intro):
                pending_heading.append(
                    f"<p><strong>{html.escape(_plain(heading))}</strong></p>"
                )
            continue
        notes = slides[-1].notes if slides else None
        if block.name == "div" and "rl-slide" in (block.get("class") or []):
            label = block["id"].removeprefix("slide-")
            head = block.select_one("p.rl-slide-title")
            body, extra = _slide_body(block, soup, page)
            section = sections[-1] if sections else None
            url = f"{page}#{section['id']}" if section is not None else page
            slides.append(
                Slide(
                    label=label,
                    heading=head.decode_contents() if head else "",
                    body=body,
                    notes="".join(extra),
                    book_url=url,
                    section=_section_title(section) if section is not None else title,
                    shown=tuple((block.get("data-show") or "").split()),
                )
            )
            pending_heading.clear()
            continue
        if slides and _shows(block, slides[-1].shown):
            continue  # on the slide itself: not again in its notes
        text = "".join(str(b) for b in _notes_blocks(block))
        if not text:
            continue
        text = "".join(pending_heading) + text
        pending_heading.clear()
        if notes is None:
            intro.append(text)
        else:
            slides[-1].notes += text
    labels = [s.label for s in slides]
    twice = sorted({x for x in labels if labels.count(x) > 1})
    if twice:
        raise ValueError(f"{page}: slide labels used twice: {twice}")
    return Chapter(
        page.removesuffix(".html"), chapter_number(page), title, "".join(intro), slides
    )


# --- writing a deck ------------------------------------------------------------


def _resolve(fragment: str, out_dir: str) -> str:
    """Turn ``@root/...`` URLs into URLs relative to the deck's folder."""

    def fix(match: re.Match) -> str:
        return match.group(1) + posixpath.relpath(match.group(2), out_dir)

    return re.sub(r'((?:src|href)=")@root/([^"]*)', fix, fragment)


def slide_html(slide: Slide, *, book_link: bool = True) -> str:
    """One ``<section>`` of a deck."""
    link = ""
    if book_link:
        link = (
            f'<a class="rl-book-link" href="@root/{html.escape(slide.book_url)}">'
            f"Book: {html.escape(slide.section)}</a>"
        )
    notes = f'<aside class="notes">{slide.notes}</aside>' if slide.notes else ""
    classes = " ".join(["rl-slide", *slide.classes])
    return (
        f'<section id="{html.escape(slide.label)}" class="{classes}">'
        f'<div class="rl-inner"><h2>{slide.heading}</h2>'
        f'<div class="rl-body">{slide.body}</div>{link}</div>{notes}</section>'
    )


def title_slide(
    *,
    kicker: str,
    title: str,
    lines: list[str],
    links: list[tuple[str, str]],
    notes: str,
) -> str:
    """The first slide of a deck: what it is, whose it is, and where the rest is."""
    items = "".join(f"<p>{line}</p>" for line in lines)
    anchors = " · ".join(
        f'<a href="{html.escape(url)}">{html.escape(text)}</a>' for text, url in links
    )
    aside = f'<aside class="notes">{notes}</aside>' if notes else ""
    return (
        '<section id="title" class="rl-title">'
        f'<p class="rl-kicker">{kicker}</p><h1>{title}</h1>{items}'
        f'<p class="rl-links">{anchors}</p>{aside}</section>'
    )


def page(*, title: str, sections: list[str], out_dir: str, mathjax_url: str) -> str:
    """The deck page: reveal.js, the notes plugin and MathJax, all local files."""
    template = (TEMPLATE / "deck.html").read_text(encoding="utf-8")
    body = _resolve("\n".join(sections), out_dir)
    return (
        template.replace("@TITLE@", html.escape(title))
        .replace("@MATHJAX_CONFIG@", json.dumps(mathjax_config()))
        .replace("@MATHJAX_URL@", mathjax_url)
        .replace("@REVEAL_URL@", "assets/reveal.js")
        .replace("@WIDTH@", str(SLIDE_WIDTH))
        .replace("@HEIGHT@", str(SLIDE_HEIGHT))
        .replace("@SLIDES@", body)
    )


def chapter_deck(deck: Deck, chapter: Chapter, config: dict, mathjax_url: str) -> str:
    """The chapter's deck: its title slide, then its slides."""
    name = deck.name
    lines = [
        html.escape(str(config.get("title", ""))),
        html.escape(lecture_credit(config)),
    ]
    links = [
        ("Chapter in the book", f"@root/{deck.page}"),
        ("PDF handout", f"@root/{deck.pdf}"),
        ("Notes handout", f"@root/{deck.notes_pdf}"),
    ]
    first = title_slide(
        kicker=f"Chapter {deck.chapter}",
        title=html.escape(chapter.title),
        lines=lines,
        links=links,
        notes=chapter.intro,
    )
    sections = [first, *(slide_html(s) for s in chapter.slides)]
    return (
        page(
            title=f"{deck.chapter}. {chapter.title}",
            sections=sections,
            out_dir=SLIDES_SUBDIR,
            mathjax_url=mathjax_url,
        )
        if name
        else ""
    )


def lecture_deck(spec: dict, slides: dict[str, Slide], mathjax_url: str) -> str:
    """The seed lecture as one deck: part title slides and chapter slides by id."""
    for key in ("title", "subtitle", "author", "parts"):
        if key not in spec:
            raise ValueError(f"{LECTURE.name}: missing {key!r}")
    sections = [
        title_slide(
            kicker=html.escape(spec["subtitle"]),
            title=html.escape(spec["title"]),
            lines=[html.escape(spec["author"]), html.escape(spec.get("note", ""))],
            links=[
                ("The book", f"@root/{LectureDeck().page}"),
                ("PDF handout", f"@root/{LectureDeck().pdf}"),
                ("Notes handout", f"@root/{LectureDeck().notes_pdf}"),
            ],
            notes=spec.get("notes", ""),
        )
    ]
    seen: set[str] = set()
    for k, part in enumerate(spec["parts"], 1):
        if "title" not in part or not part.get("slides"):
            raise ValueError(f"{LECTURE.name}: part {k} needs a title and slides")
        sections.append(
            f'<section id="part-{k}" class="rl-part"><p class="rl-kicker">Part {k}</p>'
            f"<h2>{html.escape(part['title'])}</h2></section>"
        )
        for label in part["slides"]:
            if label not in slides:
                raise ValueError(f"{LECTURE.name}: no slide {label!r} in any chapter")
            if label in seen:
                raise ValueError(f"{LECTURE.name}: slide {label!r} listed twice")
            seen.add(label)
            sections.append(slide_html(slides[label]))
    return page(
        title=spec["title"],
        sections=sections,
        out_dir=SLIDES_SUBDIR,
        mathjax_url=mathjax_url,
    )


#: The label of a ``{slide}`` directive in a notebook's markdown source.
_SLIDE_LABEL = re.compile(
    r"^(?:`{3,}|:{3,})\{slide\}[^\n]*\n(?::[\w-]+:[^\n]*\n)*?:label:\s*(\S+)", re.M
)


def slide_labels(notebook: Path) -> set[str]:
    """The labels of the slide cells a chapter notebook holds."""
    cells = json.loads(Path(notebook).read_text(encoding="utf-8"))["cells"]
    sources = ("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    return {label for text in sources for label in _SLIDE_LABEL.findall(text)}


def build(html_dir: Path = HTML_DIR) -> list[Path]:
    """Cut every deck (and the lecture deck) out of the built book."""
    html_dir = Path(html_dir)
    out_dir = html_dir / SLIDES_SUBDIR
    web_assets.vendor_reveal(out_dir / "assets")
    for asset in ("deck.css", "deck.js"):
        (out_dir / asset).write_bytes((TEMPLATE / asset).read_bytes())
    component = web_assets.vendor_mathjax(html_dir / "_static")
    mathjax_url = os.path.relpath(component, out_dir).replace(os.sep, "/")
    config = book_config()
    written = []
    every: dict[str, Slide] = {}
    for deck in decks():
        source = html_dir / deck.page
        if not source.is_file():
            raise FileNotFoundError(f"{source} is not built: run `make html` first")
        chapter = cut_chapter(source.read_text(encoding="utf-8"), deck.page)
        missing = sorted(
            slide_labels(deck.notebook) - {s.label for s in chapter.slides}
        )
        if missing:
            raise ValueError(
                f"{deck.notebook.name}: slide cells {missing} are not on the built page"
                " (is the fence broken, e.g. a backtick in a ``` heading? use :::)"
            )
        for slide in chapter.slides:
            if slide.label in every:
                raise ValueError(f"slide label {slide.label!r} is used in two chapters")
            every[slide.label] = slide
        written.append(
            _write(
                html_dir / deck.deck, chapter_deck(deck, chapter, config, mathjax_url)
            )
        )
    lecture = LectureDeck()
    if lecture.spec.is_file():
        spec = yaml.safe_load(lecture.spec.read_text(encoding="utf-8"))
        text = lecture_deck(spec, every, mathjax_url)
        written.append(_write(html_dir / lecture.deck, text))
    return written


def _write(target: Path, text: str) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(text, encoding="utf-8")
    shown = target.relative_to(ROOT) if target.is_relative_to(ROOT) else target
    print(f"slides: {shown}")
    return target


# --- the slide rules ------------------------------------------------------------

#: The rules every deck keeps (issue 17): a lecture, not pages.
MAX_SLIDES = 45
MAX_LECTURE_SLIDES = 90
MAX_WORDS = 30
MAX_PARAGRAPH_WORDS = 25
MAX_CODE_LINES = 12
MAX_CODE_SHARE = 0.15
MIN_FIGURE_SHARE = 0.30


def _words(text: str) -> int:
    return len(re.findall(r"[\w’'-]+", text))


def _visible(section: Tag) -> Tag:
    """A copy of the slide without notes, link, kicker and math source."""
    visible = copy.copy(section)
    for sel in ("aside.notes", "a.rl-book-link", "p.rl-links"):
        for el in visible.select(sel):
            el.decompose()
    for el in visible.select("div.math, span.math, .MathJax"):
        el.replace_with(NavigableString(" x "))
    return visible


def _prose_only(visible: Tag) -> Tag:
    """A copy of a slide's visible part without code and code output (a demo's
    code has rules of its own: lines, share of slides, never alone)."""
    prose = copy.copy(visible)
    for el in prose.select("pre, div.highlight, div.cell_output, div.cell_input"):
        el.decompose()
    return prose


def survey_slide(section: Tag) -> dict:
    """What the rules look at on one slide."""
    visible = _visible(section)
    heading = visible.find(re.compile(r"^h[12]$"))
    heading = _plain(heading) if heading else ""
    for el in visible.select("h1, h2, figcaption, p.rl-kicker"):
        el.decompose()
    code = visible.select("pre")
    lines = max(
        (len(pre.get_text().rstrip("\n").splitlines()) for pre in code), default=0
    )
    pictures = visible.select("img, svg, figure")
    prose = _prose_only(visible)
    paragraphs = [_words(_plain(p)) for p in prose.select("p, li")]
    text = _plain(prose)
    return {
        "id": section.get("id", ""),
        "heading": heading,
        "words": _words(text),
        "longest_paragraph": max(paragraphs, default=0),
        "code_lines": lines,
        "code": bool(code),
        "code_alone": bool(code) and not pictures and _words(text) < 3,
        "figure": bool(pictures),
        "notes": bool(section.select_one("aside.notes"))
        and _words(_plain(section.select_one("aside.notes"))) > 0,
        "title": "rl-title" in (section.get("class") or [])
        or "rl-part" in (section.get("class") or []),
    }


def survey(deck_html: str) -> list[dict]:
    """The survey of every slide of a deck, in order."""
    soup = BeautifulSoup(deck_html, "html.parser")
    slides = soup.select("div.slides > section")
    leaves = []
    for top in slides:
        inner = top.find_all("section", recursive=False)
        leaves.extend(inner or [top])
    return [survey_slide(s) for s in leaves]


def violations(deck_html: str, *, max_slides: int = MAX_SLIDES) -> list[str]:
    """Every broken slide rule of a deck, as readable lines (empty: all kept)."""
    found = survey(deck_html)
    out = []
    if len(found) > max_slides:
        out.append(f"{len(found)} slides, more than {max_slides}")
    content = [s for s in found if not s["title"]]
    for s in found:
        where = f"slide {s['id']!r} ({s['heading'][:40]})"
        if not s["heading"]:
            out.append(f"{where}: no heading")
        if re.search(r"\(continued\)|\bcont(inued)?\.?$", s["heading"], re.I):
            out.append(f"{where}: a '(continued)' heading")
        if s["title"]:
            continue
        if s["words"] > MAX_WORDS:
            out.append(f"{where}: {s['words']} visible words, more than {MAX_WORDS}")
        if s["longest_paragraph"] > MAX_PARAGRAPH_WORDS:
            out.append(
                f"{where}: a paragraph of {s['longest_paragraph']} words,"
                f" more than {MAX_PARAGRAPH_WORDS}"
            )
        if s["code_lines"] > MAX_CODE_LINES:
            out.append(
                f"{where}: {s['code_lines']} lines of code, more than {MAX_CODE_LINES}"
            )
        if s["code_alone"]:
            out.append(f"{where}: code alone (say what it shows)")
        if not s["notes"]:
            out.append(f"{where}: no speaker notes")
    if content:
        code_share = sum(s["code"] for s in content) / len(content)
        figure_share = sum(s["figure"] for s in content) / len(content)
        if code_share > MAX_CODE_SHARE:
            out.append(
                f"code on {code_share:.0%} of slides, more than {MAX_CODE_SHARE:.0%}"
            )
        if figure_share < MIN_FIGURE_SHARE:
            out.append(
                f"a figure on {figure_share:.0%} of slides,"
                f" fewer than {MIN_FIGURE_SHARE:.0%}"
            )
    return out


def summary(deck_html: str) -> dict:
    """The per-deck numbers of the closing note."""
    found = survey(deck_html)
    content = [s for s in found if not s["title"]] or found
    words = [s["words"] for s in content]
    return {
        "slides": len(found),
        "median_words": statistics.median(words) if words else 0,
        "max_words": max(words, default=0),
        "paragraphs_over_25": sum(
            s["longest_paragraph"] > MAX_PARAGRAPH_WORDS for s in content
        ),
        "code_slides": sum(s["code"] for s in content),
        "figure_share": round(
            sum(s["figure"] for s in content) / max(len(content), 1), 2
        ),
        "continued": sum("(continued)" in s["heading"] for s in found),
    }


def built_decks(html_dir: Path = HTML_DIR) -> list[Path]:
    out_dir = Path(html_dir) / SLIDES_SUBDIR
    found = sorted(out_dir.glob("*.slides.html"))
    if not found:
        raise FileNotFoundError(f"no decks in {out_dir}: run `make slides` first")
    return found


def check(html_dir: Path = HTML_DIR) -> int:
    """Apply the slide rules to every built deck; 1 if any is broken."""
    bad = 0
    for path in built_decks(html_dir):
        limit = MAX_LECTURE_SLIDES if path.name.startswith("lecture.") else MAX_SLIDES
        for line in violations(path.read_text(encoding="utf-8"), max_slides=limit):
            print(f"{path.name}: {line}")
            bad += 1
    print(f"slides check: {bad} broken rule(s)")
    return 1 if bad else 0


# --- PDF handouts ---------------------------------------------------------------

#: (query, file suffix) of each handout: the slides, and the slides with notes
#: (reveal's showNotes on a page of their own after each slide).
PRINTS = (
    ("?print-pdf", ".pdf"),
    ("?print-pdf&showNotes=separate-page", "-notes.pdf"),
)


#: Reveal is "ready" before its print layout is done; printing then gives
#: portrait Letter pages with reflowed slides. Its own "pdf-ready" event marks
#: the end of the layout.
PDF_READY_SCRIPT = (
    "window.addEventListener('pdf-ready',"
    " () => { window.rlnotesPdfReady = true; }, true);"
)


def print_jobs(html_dir: Path = HTML_DIR) -> list[browser.PrintJob]:
    """The handouts of every built deck: its print view and its notes view."""
    return [
        browser.PrintJob(
            url=source.resolve().as_uri() + query,
            target=source.with_name(source.name.replace(".slides.html", suffix)),
            viewport={"width": SLIDE_WIDTH, "height": SLIDE_HEIGHT},
            ready="window.rlnotesPdfReady === true",
            init_script=PDF_READY_SCRIPT,
            pdf={"prefer_css_page_size": True, "print_background": True},
        )
        for source in built_decks(html_dir)
        for query, suffix in PRINTS
    ]


def print_pdfs(html_dir: Path = HTML_DIR) -> list[Path]:
    """Print every built deck to PDF with one headless Chromium."""

    def done(job: browser.PrintJob) -> None:
        size = job.target.stat().st_size
        print(f"slides-pdf: {job.target.name} ({size / 1024:.0f} KiB)", flush=True)

    return browser.print_pages(print_jobs(html_dir), done=done)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("command", choices=["build", "check", "survey", "pdf"])
    parser.add_argument("--html-dir", type=Path, default=HTML_DIR)
    parser.add_argument("decks", nargs="*", type=Path, help="survey: these deck files")
    args = parser.parse_args(argv)
    if args.command == "build":
        build(args.html_dir)
        return 0
    if args.command == "check":
        return check(args.html_dir)
    if args.command == "survey":
        for path in args.decks or built_decks(args.html_dir):
            print(path.name, json.dumps(summary(path.read_text(encoding="utf-8"))))
        return 0
    code = browser.unavailable("slides-pdf", "the decks have no PDF handouts")
    if code is not None:
        return code
    start = time.perf_counter()
    print_pdfs(args.html_dir)
    print(f"slides-pdf: done in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
