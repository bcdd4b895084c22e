"""Print the whole book to one PDF with headless Chromium (no TeX needed).

The built pages of ``_toc.yml`` (index, chapters, references) are joined, in
order, into one HTML page next to them (so every relative link, image and
script resolves as on the site): each page's article becomes a section that
starts a new sheet, with its ids prefixed by the page so that the links
between pages become links inside the PDF. Chromium typesets the math with
the book's MathJax, applies the book's print style sheet
(``book_assets/rlnotes.css``) and prints, with an outline from the headings
and page numbers in the footer. The joined page is deleted afterwards.

Usage: ``python -m tools.book_pdf [--html-dir _build/html]`` writes
``_build/html/rlnotes-book.pdf``. Without /usr/bin/chromium it says so and
skips (exit 0), unless RLNOTES_REQUIRE_BROWSER=1 (exit 1), as ``slides.py pdf``.
"""

from __future__ import annotations

import argparse
import html
import posixpath
import re
import time
from pathlib import Path

import yaml

from tools import browser
from tools.toc import toc_docnames

ROOT = Path(__file__).resolve().parents[1]

HTML_DIR = ROOT / "_build" / "html"
PDF_NAME = "rlnotes-book.pdf"
PRINT_PAGE = "_rlnotes_print.html"
ARTICLE_START = '<article class="bd-article">'
_ID = re.compile(r'\bid="([^"]+)"')
_HREF = re.compile(r'\bhref="([^"#]*)(#[^"]*)?"')
#: Milliseconds allowed to load and typeset the joined page.
TIMEOUT = 900_000
MARGIN = {"top": "16mm", "bottom": "18mm", "left": "14mm", "right": "14mm"}
FOOTER = (
    '<div style="font-size:8px;width:100%;text-align:center;color:#555">'
    '<span class="pageNumber"></span> / <span class="totalPages"></span></div>'
)


def article(page_html: str, name: str) -> str:
    """The inner HTML of the page's ``<article class="bd-article">``."""
    start = page_html.find(ARTICLE_START)
    if start < 0:
        raise ValueError(f"{name} has no {ARTICLE_START}: not a built book page")
    start += len(ARTICLE_START)
    end = page_html.find("</article>", start)
    inner = page_html[start:end]
    if end < 0 or "<article" in inner:
        raise ValueError(f"{name}: cannot find the end of its article")
    return inner


def slug(docname: str) -> str:
    """Prefix for the ids of one page in the joined document."""
    return re.sub(r"[^A-Za-z0-9_-]", "-", docname)


def relink(inner: str, docname: str, pages: dict[str, str]) -> str:
    """Prefix the ids of ``docname``'s article; point links to other pages inside.

    ``pages`` maps each joined page's file (relative to the joined page) to its
    docname. Links to anything else (decks, downloads, the web) are kept.
    """
    own = slug(docname)
    inner = _ID.sub(lambda m: f'id="{own}--{m.group(1)}"', inner)

    def href(match: re.Match) -> str:
        target, fragment = match.group(1), (match.group(2) or "")[1:]
        if target == "":
            return f'href="#{own}--{fragment}"' if fragment else match.group(0)
        if target not in pages:
            return match.group(0)
        other = slug(pages[target])
        return f'href="#{other}--{fragment or "top"}"'

    inner = _HREF.sub(href, inner)
    # every image must be there when the page is printed
    return inner.replace(' loading="lazy"', "")


def joined_page(html_dir: Path, docnames: list[str]) -> tuple[Path, str]:
    """The joined HTML of ``docnames`` and where it must be written."""
    html_dir = Path(html_dir)
    folders = {posixpath.dirname(d) for d in docnames}
    if len(folders) != 1:
        raise ValueError(f"the book's pages are in several folders {sorted(folders)}")
    folder = folders.pop()
    pages = {f"{posixpath.basename(d)}.html": d for d in docnames}
    sections = []
    for docname in docnames:
        source = html_dir / f"{docname}.html"
        if not source.is_file():
            raise FileNotFoundError(f"{source} is missing: build the book first")
        inner = relink(
            article(source.read_text(encoding="utf-8"), docname), docname, pages
        )
        sections.append(
            f'<section class="rlnotes-print-page" id="{slug(docname)}--top">'
            f"{inner}</section>"
        )
    shell = (html_dir / f"{docnames[0]}.html").read_text(encoding="utf-8")
    config = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
    book_title = config.get("title") or "rlnotes"
    shell = re.sub(
        r"<title>.*?</title>",
        f"<title>{html.escape(book_title)}</title>",
        shell,
        count=1,
        flags=re.S,
    )
    start = shell.index(ARTICLE_START) + len(ARTICLE_START)
    end = shell.index("</article>", start)
    joined = shell[:start] + "".join(sections) + shell[end:]
    return html_dir / folder / PRINT_PAGE, joined


#: Ready to print: every page loaded and MathJax done typesetting.
MATH_READY = (
    "window.MathJax && MathJax.startup && MathJax.startup.promise"
    " && MathJax.startup.promise.then(() => true)"
)


def print_job(page: Path, out: Path) -> browser.PrintJob:
    """How the joined page ``page`` is printed to ``out``: A4, outline, page numbers."""
    return browser.PrintJob(
        url=Path(page).resolve().as_uri(),
        target=Path(out),
        viewport={"width": 1100, "height": 1400},
        # the whole book in one page: typesetting it takes a while
        ready=MATH_READY,
        media="print",
        pdf={
            "format": "A4",
            "print_background": True,
            "margin": MARGIN,
            "display_header_footer": True,
            "header_template": "<span></span>",
            "footer_template": FOOTER,
            "outline": True,
            "tagged": True,
        },
        timeout_ms=TIMEOUT,
    )


def print_book(html_dir: Path = HTML_DIR, out: Path | None = None) -> Path:
    """Print the book's pages, in _toc.yml order, to ``out`` (a PDF)."""
    html_dir = Path(html_dir)
    out = Path(out) if out else html_dir / PDF_NAME
    target, text = joined_page(html_dir, toc_docnames(ROOT / "_toc.yml"))
    target.write_text(text, encoding="utf-8")
    try:
        browser.print_pages([print_job(target, out)])
    finally:
        target.unlink(missing_ok=True)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--html-dir", type=Path, default=HTML_DIR)
    args = parser.parse_args(argv)
    code = browser.unavailable("book-pdf", "the book has no PDF")
    if code is not None:
        return code
    start = time.perf_counter()
    out = print_book(args.html_dir)
    size = out.stat().st_size / 1024
    print(f"book-pdf: {out} ({size:.0f} KiB) in {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
