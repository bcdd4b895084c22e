"""Build the slide decks and their PDF handouts, one per chapter notebook.

``python scripts/slides.py build`` renders every notebook listed in
``_toc.yml`` with the ``templates/rlnotes_reveal`` nbconvert template into
``_build/html/slides/NAME.slides.html`` and copies reveal.js and MathJax next
to it, so the decks work from ``file://`` and on GitHub Pages.

``python scripts/slides.py pdf`` prints each deck (reveal's ``?print-pdf``
view, headless Chromium) to ``_build/html/slides/NAME.pdf``, and a notes
handout (each slide followed by its speaker notes, reveal's ``showNotes``)
to ``_build/html/slides/NAME-notes.pdf``. Without Chromium it says so and
skips, unless ``RLNOTES_REQUIRE_BROWSER=1``.
"""

from __future__ import annotations

import argparse
import copy
import html
import os
import re
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import nbformat
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))

import myst_slides  # noqa: E402
import numbering  # noqa: E402
import web_assets  # noqa: E402

import browser  # noqa: E402

ROOT = web_assets.ROOT
TEMPLATES = ROOT / "templates"
TEMPLATE = "rlnotes_reveal"
HTML_DIR = ROOT / "_build" / "html"
SLIDES_SUBDIR = "slides"
SLIDE_WIDTH, SLIDE_HEIGHT = 1280, 720


@dataclass(frozen=True)
class Deck:
    """A chapter notebook and where its page and deck live in the book."""

    notebook: Path
    docname: str  # e.g. "book/01_markov_processes", as in _toc.yml

    @property
    def name(self) -> str:
        return Path(self.docname).name

    @property
    def page(self) -> str:
        """The chapter page, relative to the HTML root."""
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

    @property
    def chapter(self) -> int:
        """The chapter number, from the file prefix (contract 1)."""
        return numbering.chapter_number(self.notebook)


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


def decks(root: Path = ROOT) -> list[Deck]:
    """The chapters in ``_toc.yml`` that are notebooks, in book order.

    A chapter is a notebook with a two-digit file prefix (contract 1); an
    unnumbered notebook page such as ``book/errata`` is an appendix with no deck.
    """
    found = [
        Deck(root / f"{name}.ipynb", name)
        for name in toc_docnames(root / "_toc.yml")
        if (root / f"{name}.ipynb").is_file()
        and numbering.PREFIX.match(Path(name).name)
    ]
    names = [deck.name for deck in found]
    clashes = sorted({name for name in names if names.count(name) > 1})
    if clashes:
        raise ValueError(f"two chapters would share a deck file name: {clashes}")
    return found


def mathjax_config(root: Path = ROOT) -> dict:
    """The book's ``mathjax3_config`` (same macros), plus ``$`` delimiters.

    The book's Markdown parser turns ``$..$`` into ``\\(..\\)`` before MathJax
    sees it; nbconvert leaves the dollars in, so the decks must accept them.
    """
    config = yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8"))
    sphinx = (config.get("sphinx") or {}).get("config") or {}
    mj = copy.deepcopy(sphinx.get("mathjax3_config") or {})
    tex = mj.setdefault("tex", {})
    tex.setdefault("inlineMath", [["$", "$"], ["\\(", "\\)"]])
    tex.setdefault("displayMath", [["$$", "$$"], ["\\[", "\\]"]])
    tex.setdefault("processEscapes", True)
    tex.setdefault("processEnvironments", True)
    return mj


def book_config(root: Path = ROOT) -> dict:
    """The book's ``_config.yml``."""
    return yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8"))


def references(found: list[Deck], root: Path = ROOT) -> myst_slides.References:
    """Citations (the book's BibTeX files and style) and the labels of all decks."""
    config = book_config(root)
    sphinx = (config.get("sphinx") or {}).get("config") or {}
    bibfiles = [root / bib for bib in config.get("bibtex_bibfiles") or []]
    citations = None
    if bibfiles:
        style = sphinx.get("bibtex_reference_style", "label")
        citations = myst_slides.Citations(bibfiles, style)
    return myst_slides.References.from_notebooks(
        [deck.notebook for deck in found], citations
    )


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


def exporter(refs: myst_slides.References):
    """nbconvert's SlidesExporter on the rlnotes template, offline assets."""
    from nbconvert.exporters import SlidesExporter
    from nbconvert.exporters.slides import _RevealMetadataPreprocessor
    from traitlets.config import Config

    c = Config()
    c.TemplateExporter.extra_template_basedirs = [str(TEMPLATES)]
    c.SlidesExporter.template_name = TEMPLATE
    c.SlidesExporter.reveal_url_prefix = "assets/reveal.js"
    c.SlidesExporter.reveal_theme = web_assets.REVEAL_THEME
    c.SlidesExporter.reveal_transition = "slide"
    c.SlidesExporter.reveal_number = "c/t"
    c.SlidesExporter.reveal_width = str(SLIDE_WIDTH)
    c.SlidesExporter.reveal_height = str(SLIDE_HEIGHT)
    c.HTMLExporter.embed_images = True
    # Jupyter Book's cell tags mean the same on a slide; what the book folds
    # away behind a toggle is left off the slide.
    c.TagRemovePreprocessor.enabled = True
    c.TagRemovePreprocessor.remove_cell_tags = ["remove-cell", "hide-cell"]
    c.TagRemovePreprocessor.remove_input_tags = ["remove-input", "hide-input"]
    c.TagRemovePreprocessor.remove_all_outputs_tags = ["remove-output", "hide-output"]
    c.TemplateExporter.exclude_input_prompt = True
    c.TemplateExporter.exclude_output_prompt = True
    slides = SlidesExporter(config=c)
    # The deck rewrite changes slide types, so it runs before nbconvert's reveal
    # metadata step: take that step out of the template's list, add it after.
    slides._preprocessors = [
        p
        for p in slides._preprocessors
        if not isinstance(p, _RevealMetadataPreprocessor)
    ]
    slides.register_preprocessor(myst_slides.DeckPreprocessor(refs), enabled=True)
    slides.register_preprocessor(_RevealMetadataPreprocessor(), enabled=True)
    slides.register_preprocessor(myst_slides.OneSectionPerSlide(), enabled=True)
    return slides


def build(html_dir: Path = HTML_DIR) -> list[Path]:
    """Render every deck into ``html_dir/slides`` with its assets."""
    html_dir = Path(html_dir)
    out_dir = html_dir / SLIDES_SUBDIR
    web_assets.vendor_reveal(out_dir / "assets")
    component = web_assets.vendor_mathjax(html_dir / "_static")
    mj = mathjax_config()
    config = book_config()
    found = decks()
    slides = exporter(references(found))
    written = []
    for deck in found:
        target = html_dir / deck.deck
        chapter_url = os.path.relpath(html_dir / deck.page, out_dir).replace(
            os.sep, "/"
        )
        title = myst_slides.chapter_title(nbformat.read(deck.notebook, 4).cells)
        title_slide = myst_slides.TitleSlide(
            course=str(config.get("title", "")),
            chapter=deck.chapter,
            title=title,
            credit=lecture_credit(config),
            chapter_url=chapter_url,
            pdf_url=Path(deck.pdf).name,
            notes_url=Path(deck.notes_pdf).name,
        )
        resources = {
            "rlnotes": {
                "reveal_url": "assets/reveal.js",
                "mathjax_url": os.path.relpath(component, out_dir).replace(os.sep, "/"),
                "mathjax_config": mj,
                "chapter_url": chapter_url,
                "pdf_url": title_slide.pdf_url,
                "notes_url": title_slide.notes_url,
                "chapter": deck.chapter,
                "title_slide": title_slide,
            },
            "metadata": {"path": str(deck.notebook.parent)},
        }
        body, _ = slides.from_filename(str(deck.notebook), resources=resources)
        body = re.sub(
            r"<title>.*?</title>",
            f"<title>{html.escape(title_slide.deck_title)}</title>",
            body,
            count=1,
            flags=re.S,
        )
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(body, encoding="utf-8")
        written.append(target)
        shown = target.relative_to(ROOT) if target.is_relative_to(ROOT) else target
        print(f"slides: {shown}")
    return written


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
    out_dir = Path(html_dir) / SLIDES_SUBDIR
    sources = sorted(out_dir.glob("*.slides.html"))
    if not sources:
        raise FileNotFoundError(f"no decks in {out_dir}: run `make slides` first")
    return [
        browser.PrintJob(
            url=source.resolve().as_uri() + query,
            target=source.with_name(source.name.replace(".slides.html", suffix)),
            viewport={"width": SLIDE_WIDTH, "height": SLIDE_HEIGHT},
            ready="window.rlnotesPdfReady === true",
            init_script=PDF_READY_SCRIPT,
            pdf={"prefer_css_page_size": True, "print_background": True},
        )
        for source in sources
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
    parser.add_argument("command", choices=["build", "pdf"])
    parser.add_argument("--html-dir", type=Path, default=HTML_DIR)
    args = parser.parse_args(argv)
    if args.command == "build":
        build(args.html_dir)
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
