"""The built book in Chromium, offline: every page of _toc.yml and more.

Each page is opened once per scheme (http and file) and everything is
measured on that one load (``report``): at 1366x768 and, on the same page
resized, at a 390 px phone width. The tests then judge the reports, so a
failure names the page and what is wrong on it.
"""

from __future__ import annotations

import json
import posixpath
import re
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import nbformat
import pytest
import yaml
from checks import (
    CODE_CONTRAST_JS,
    FIGURES_JS,
    MATH_COUNTS_JS,
    PAGE_FIT_JS,
    RAW_TEX_JS,
    WAIT_FOR_MATH,
    axe_violations,
    is_file_path,
    label_numbers,
)

from conftest import (
    HTML,
    ROOT,
    SCHEMES,
    SCREENSHOTS,
    SESSION_START,
    book_group,
    open_visit,
    toc_decks,
    toc_pages,
)
from tools import book_pdf, notebooks_zip
from tools.sphinx_offline import chapter_number

PAGES = [*toc_pages(), "index.html", "search.html"]
CHAPTERS = [f"{deck.docname}.html" for deck in toc_decks()]
#: The chapter whose Q-learning equation and two figures are shot.
CHAPTER_07 = next(page for page in CHAPTERS if "07_" in page)
#: Screenshots of chapter 7's figures: a figure with its caption (the first one
#: that is not a diagram) and the backup diagrams of SARSA, Q-learning and
#: Expected SARSA.
FIGURE_SHOTS = {
    "book-figure-caption.png": (
        "article figure:not([id*='backup']):has(figcaption):has(img)"
    ),
    "book-backup-diagram.png": "article figure[id*='backup']:has(img)",
}
DECKS = {f"{deck.docname}.html": deck for deck in toc_decks()}
DESKTOP = {"width": 1366, "height": 768}
PHONE = {"width": 390, "height": 844}
TOLERANCE = 1  # px

#: Figures without ``mystnb`` metadata (contract 2) are counted and printed;
#: True makes every figure without a numbered caption and a real alt text fail.
#: Figures WITH metadata must always render numbered, captioned and with alt.
STRICT_FIGURES = True
#: Display equations wider than the column at 1366 px scroll inside their box
#: (never clipped, never under their number). True fails any that needs to
#: scroll at 1366 px (the chapters break long ones with aligned/split).
STRICT_EQUATION_FIT = True

CONFIG = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
REPOSITORY = CONFIG["repository"]["url"].rstrip("/")

SIDEBAR_HREFS_JS = """() => [...document.querySelectorAll(
  "nav.bd-docs-nav a.reference.internal")].map((a) => a.getAttribute("href"))"""

PAGE_FACTS_JS = """() => {
  const visible = (el) => {
    const r = el.getBoundingClientRect(), s = getComputedStyle(el);
    return r.width > 0 && r.height > 0 && s.visibility !== "hidden";
  };
  const article = document.querySelector("article.bd-article");
  const search = [...document.querySelectorAll(
    ".search-button-field, button.search-button, form.bd-search, input[type=search]")]
    .filter((el) => !(article && article.contains(el)) && !el.closest("dialog"))
    .filter(visible);
  const icon = document.querySelector("link[rel~='icon']");
  return {
    links: [...document.querySelectorAll("a[href]")].map((a) => a.getAttribute("href")),
    search: search.map((el) => el.className || el.tagName),
    favicon: icon ? icon.getAttribute("href") : null,
    h1: (document.querySelector("article h1") || {}).textContent || "",
    cells: document.querySelectorAll("div.cell_input").length,
    without_copy: [...document.querySelectorAll("div.cell_input")]
      .filter((c) => !c.querySelector("button.copybtn")).length,
    deck: (document.querySelector("article a.rlnotes-deck-link") || {}).href ?
      document.querySelector("article a.rlnotes-deck-link").getAttribute("href") : null,
    handout: (document.querySelector("article a.rlnotes-pdf-link") || {}).href ?
      document.querySelector("article a.rlnotes-pdf-link").getAttribute("href") : null,
    notes: (document.querySelector("article a.rlnotes-notes-link") || {}).href ?
      document.querySelector("article a.rlnotes-notes-link").getAttribute("href")
      : null,
  };
}"""


@dataclass
class Report:
    """Everything measured on one page load."""

    page: str
    scheme: str
    blocked: list[str]
    errors: list[str]
    math: dict = field(default_factory=dict)
    raw_tex: list[str] = field(default_factory=list)
    facts: dict = field(default_factory=dict)
    sidebar: list[str] = field(default_factory=list)
    figures: list[dict] = field(default_factory=list)
    desktop: dict = field(default_factory=dict)
    phone: dict = field(default_factory=dict)
    axe: list[dict] = field(default_factory=list)
    code_contrast: list[dict] = field(default_factory=list)


def _screenshot(page, name: str, selector: str | None = None) -> None:
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    if selector:
        target = page.locator(selector).first
        if target.count() == 0:
            return
        target.scroll_into_view_if_needed()
        page.evaluate("window.scrollBy(0, -120)")
    page.screenshot(path=str(SCREENSHOTS / name))


def _measure(chrome, server, page_name: str, scheme: str) -> Report:
    visit, context = open_visit(chrome, server, page_name, scheme, viewport=DESKTOP)
    try:
        page = visit.page
        page.wait_for_load_state("load")
        page.evaluate(WAIT_FOR_MATH)
        page.evaluate("document.fonts.ready.then(() => true)")
        report = Report(page_name, scheme, visit.blocked, visit.errors)
        report.math = page.evaluate(MATH_COUNTS_JS)
        report.raw_tex = page.evaluate(RAW_TEX_JS, "main")
        report.facts = page.evaluate(PAGE_FACTS_JS)
        if scheme == "file":
            return report
        report.sidebar = page.evaluate(SIDEBAR_HREFS_JS)
        report.figures = page.evaluate(FIGURES_JS)
        report.desktop = page.evaluate(PAGE_FIT_JS, TOLERANCE)
        report.axe = axe_violations(page)
        report.code_contrast = page.evaluate(CODE_CONTRAST_JS, 4.5)
        stem = posixpath.basename(page_name).removesuffix(".html")
        if page_name in CHAPTERS:
            _screenshot(page, f"book-{stem}-1366.png", "div.math mjx-container")
        if "07_" in stem:
            _screenshot(
                page, "book-07-qlearning-1366.png", "#equation-eq-07-q-learning"
            )
        if page_name == CHAPTER_07:  # its figures: one chapter, the same every run
            for name, selector in FIGURE_SHOTS.items():
                figure = page.locator(selector).first
                if figure.count():
                    figure.scroll_into_view_if_needed()
                    figure.screenshot(path=str(SCREENSHOTS / name))
        page.set_viewport_size(PHONE)
        page.evaluate(
            "new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))"
        )
        report.phone = page.evaluate(PAGE_FIT_JS, TOLERANCE)
        if page_name in CHAPTERS:
            _screenshot(page, f"book-{stem}-390.png", "div.math mjx-container")
        if "07_" in stem:
            _screenshot(page, "book-07-qlearning-390.png", "#equation-eq-07-q-learning")
        return report
    finally:
        context.close()


@pytest.fixture(scope="session")
def report(chromium, server):
    """``report(page, scheme)``: the page's Report, measured on first use."""
    cache: dict[tuple[str, str], Report] = {}

    def get(page_name: str, scheme: str = "http") -> Report:
        key = (page_name, scheme)
        if key not in cache:
            cache[key] = _measure(chromium, server, page_name, scheme)
        return cache[key]

    return get


def _resolve(page: str, href: str) -> str:
    """An href on ``page`` as a path relative to the HTML root."""
    return posixpath.normpath(
        posixpath.join(posixpath.dirname(page), href.split("#")[0])
    )


def _lines(items) -> str:
    return "\n".join(f"  {item}" for item in items)


# ---- Offline, no errors, math typeset (both schemes) ----------------------


@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("page", PAGES)
def test_page_is_self_sufficient(report, page, scheme):
    r = report(page, scheme)
    assert r.blocked == [], f"{page} tried to reach the network"
    assert r.errors == [], f"{page} logged errors"
    assert r.math["typeset"] >= r.math["math"], f"{page}: math left untypeset"
    assert r.raw_tex == [], f"{page}: raw TeX visible"


@pytest.mark.parametrize("page", CHAPTERS)
def test_chapters_have_equations_typeset(report, page):
    typeset = report(page).math["typeset"]
    assert typeset > 0, f"{page}: {typeset} equations typeset"


# ---- Navigation, search, reader features -----------------------------------


@pytest.mark.parametrize("page", toc_pages())
def test_sidebar_lists_chapters_in_toc_order(report, page):
    listed = []
    for href in report(page).sidebar:
        target = _resolve(page, href) if href != "#" else page
        if target in toc_pages() and target not in listed:
            listed.append(target)
    root = toc_pages()[0]  # the root page may sit in the navbar, not the list
    expected = [p for p in toc_pages() if p != root or root in listed]
    assert listed == expected


@pytest.mark.parametrize("page", toc_pages())
def test_one_search_box_no_empty_index_a_local_favicon(report, page):
    facts = report(page).facts
    assert len(facts["search"]) == 1, f"{page}: search boxes shown {facts['search']}"
    index_links = [
        h for h in facts["links"] if h.split("#")[0].endswith("genindex.html")
    ]
    assert not index_links, f"{page} links to the general index {index_links}"
    assert facts["favicon"], f"{page} has no favicon link"
    assert (HTML / _resolve(page, facts["favicon"])).is_file()


def test_no_general_index_is_built():
    assert not (HTML / "genindex.html").exists(), "genindex.html is built (and empty)"


@pytest.mark.parametrize("scheme", SCHEMES)
def test_search_finds_a_chapter_with_typeset_previews(chromium, server, scheme):
    visit, context = open_visit(chromium, server, "search.html", scheme, "?q=Bellman")
    try:
        page = visit.page
        page.wait_for_selector("#search-results .search-summary", timeout=15000)
        hrefs = page.eval_on_selector_all(
            "#search-results li a", "els => els.map(e => e.getAttribute('href'))"
        )
        found = {_resolve("search.html", href) for href in hrefs}
        assert found & set(CHAPTERS), f"no chapter among the results {sorted(found)}"
        page.wait_for_function(
            "document.querySelectorAll('#search-results p.context').length > 0"
            " && !document.querySelector('.rlnotes-math-pending')",
            timeout=15000,
        )
        try:  # titles and previews are typeset as they are listed
            page.wait_for_function(
                f"({RAW_TEX_JS})('#search-results').length === 0", timeout=15000
            )
        except Exception:  # Playwright's TimeoutError: reported just below
            pass
        previews = page.eval_on_selector_all(
            "#search-results p.context", "els => els.map(e => e.textContent)"
        )
        assert len(previews) >= len(found & set(CHAPTERS)), previews
        assert page.evaluate(RAW_TEX_JS, "#search-results") == []
        typeset = page.locator("#search-results p.context mjx-container").count()
        assert typeset > 0, "no preview shows typeset math"
        assert visit.errors == [] and visit.blocked == []
    finally:
        context.close()


@pytest.mark.parametrize("page", CHAPTERS)
def test_code_cells_have_copy_buttons(report, page):
    facts = report(page).facts
    assert facts["cells"] > 0, f"{page} has no code cells"
    assert facts["without_copy"] == 0


@pytest.mark.parametrize("page", CHAPTERS)
def test_chapter_links_to_its_deck_and_handout(report, page):
    facts = report(page).facts
    for key in ("deck", "handout", "notes"):
        assert facts[key], f"{page} has no {key} link"
        assert (HTML / _resolve(page, facts[key])).is_file(), f"{page}: {facts[key]}"


@pytest.mark.parametrize("page", CHAPTERS)
def test_launch_and_repository_buttons_from_one_url(report, page):
    links = report(page).facts["links"]
    notebook = f"{DECKS[page].docname}.ipynb"
    repo = REPOSITORY.removeprefix("https://github.com/")
    expected = {
        "repository": REPOSITORY,
        "issues": f"{REPOSITORY}/issues/new?title=Issue%20on%20page%20",
        "colab": f"https://colab.research.google.com/github/{repo}/blob/main/{notebook}",
        "binder": f"https://mybinder.org/v2/gh/{repo}/main?urlpath=tree/{notebook}",
    }
    for name, url in expected.items():
        assert any(h.startswith(url) for h in links), f"{page}: no {name} link {url}"
    external = [h for h in links if re.match(r"https?://", h)]
    other = [h for h in external if not h.startswith(tuple(expected.values()))]
    assert all("rlnotes" not in h or h.startswith(REPOSITORY) for h in other), other


@pytest.mark.xdist_group(book_group("index.html"))
def test_index_links_to_the_downloads(report):
    links = report("index.html").facts["links"]
    page = toc_pages()[0]
    targets = {_resolve(page, h) for h in links}
    assert notebooks_zip.ZIP_NAME in targets
    assert book_pdf.PDF_NAME in targets


def test_notebooks_zip_holds_every_chapter_and_is_reproducible(tmp_path):
    built = HTML / notebooks_zip.ZIP_NAME
    assert built.is_file(), f"{built} is missing: build the book"
    again = notebooks_zip.write_zip(ROOT, tmp_path / "again.zip")
    assert again.read_bytes() == built.read_bytes(), "the zip is not reproducible"
    names = zipfile.ZipFile(built).namelist()
    for deck in toc_decks():
        assert f"{notebooks_zip.FOLDER}/{deck.docname}.ipynb" in names
    assert f"{notebooks_zip.FOLDER}/src/rlnotes/__init__.py" in names


@pytest.mark.usefixtures("chromium")  # the PDF exists only with Chromium
def test_book_pdf_has_every_page():
    pdf = HTML / book_pdf.PDF_NAME
    assert pdf.is_file(), f"{pdf} is missing: run `make book-pdf`"
    data = pdf.read_bytes()
    assert data.startswith(b"%PDF")
    sheets = len(re.findall(rb"/Type\s*/Page\b", data))
    assert sheets >= 3 * len(CHAPTERS), f"only {sheets} sheets"
    assert not (HTML / "book" / book_pdf.PRINT_PAGE).exists(), "print page left over"


# ---- Numbering (contract 1), read from the built pages ---------------------


@pytest.mark.parametrize("page", CHAPTERS)
def test_numbers_are_per_chapter_from_the_file_prefix(page):
    chapter = chapter_number(DECKS[page].docname)
    numbers = label_numbers(HTML / page)
    assert numbers, f"{page}: nothing numbered"
    kinds: dict[str, list[int]] = {}
    for label, (kind, number) in numbers.items():
        head, _, rest = number.partition(".")
        assert head == str(chapter), f"{page}: {kind} {label} is {number}"
        if kind not in {"chapter", "section"}:
            kinds.setdefault(kind, [])
            if int(rest) not in kinds[kind]:
                kinds[kind].append(int(rest))
    assert ("chapter", str(chapter)) in numbers.values(), f"{page}: title unnumbered"
    for kind, seen in kinds.items():
        assert seen == list(range(1, len(seen) + 1)), f"{page}: {kind} numbers {seen}"
    text = (HTML / page).read_text(encoding="utf-8")
    # every {eq} reference reads the number its equation has
    for label, shown in re.findall(
        r'href="[^"]*#equation-([^"]+)"[^>]*>\(([^)]+)\)', text
    ):
        target = numbers.get(label) or _numbers_anywhere(label)
        assert target and target.number == shown, f"{page}: ({shown}) -> {label}"


def _numbers_anywhere(label: str):
    for page in CHAPTERS:
        found = label_numbers(HTML / page).get(label)
        if found:
            return found
    return None


@pytest.mark.parametrize("page", ["index.html", "book/references.html"])
def test_index_and_references_are_unnumbered(page):
    path = HTML / page
    if _redirect(path):
        path = HTML / toc_pages()[0]
    numbers = label_numbers(path)
    assert numbers == {}, f"{page} is numbered: {numbers}"


def _redirect(path: Path) -> bool:
    return 'http-equiv="refresh"' in path.read_text(encoding="utf-8")


# ---- Figures (contract 2) -----------------------------------------------


def _figure_cells(page: str) -> dict[str, dict]:
    """``{figure name: mystnb metadata}`` of the chapter's figure cells."""
    nb = nbformat.read(DECKS[page].notebook, as_version=4)
    cells = {}
    for cell in nb.cells:
        meta = cell.metadata.get("mystnb", {})
        if "figure" in meta:
            cells[meta["figure"].get("name", "")] = meta
    return cells


#: The chapters of one xdist group (conftest.book_group): one of them shows an
#: SVG figure (so some chapter does), read from the reports that group measures.
SVG_GROUP = book_group(CHAPTERS[1])
SVG_CHAPTERS = [page for page in CHAPTERS if book_group(page) == SVG_GROUP]


@pytest.mark.xdist_group(SVG_GROUP)
def test_a_figure_svg_is_visible(report):
    shown = [
        (page, f)
        for page in SVG_CHAPTERS
        for f in report(page).figures
        if f["src"].endswith(".svg") and f["width"] > 50 and f["height"] > 50
    ]
    assert shown, f"none of {SVG_CHAPTERS} shows an SVG figure"


@pytest.mark.parametrize("page", CHAPTERS)
def test_figures_load(report, page):
    broken = [f["src"] for f in report(page).figures if not f["loaded"]]
    assert broken == [], f"{page}: figures that did not load: {broken}"


#: Sphinx's smartquotes: what the book prints for the ASCII of the metadata.
_TYPOGRAPHIC = str.maketrans({"\u2019": "'", "\u2018": "'", "\u201c": '"',
                              "\u201d": '"', "\u2013": "--", "\u2014": "---",
                              "\u2026": "..."})  # fmt: skip


def _as_authored(text: str) -> str:
    """Rendered caption text in the terms of the metadata: ASCII quotes, spaces."""
    return " ".join(text.translate(_TYPOGRAPHIC).split())


@pytest.mark.parametrize("page", CHAPTERS)
def test_figures_are_numbered_captioned_and_described(report, page):
    figures = report(page).figures
    declared = _figure_cells(page)
    by_id = {f["figure"]: f for f in figures if f["figure"]}
    wrong = []
    for name, meta in declared.items():
        shown = by_id.get(name)
        caption = " ".join(meta["figure"].get("caption", "").split())
        alt = meta.get("image", {}).get("alt", "")
        if shown is None:
            wrong.append(f"{name}: not rendered as a figure")
            continue
        if not re.fullmatch(r"Figure \d+\.\d+", shown["number"]):
            wrong.append(f"{name}: number {shown['number']!r}")
        # the caption is MyST: compare with its math as TeX, quotes as typed
        if caption and caption not in _as_authored(shown["captionTex"]):
            wrong.append(f"{name}: caption {shown['captionTex']!r}")
        if not alt or shown["alt"] != alt:
            wrong.append(f"{name}: alt {shown['alt']!r} (metadata {alt!r})")
    assert not wrong, f"{page}: figures with metadata render wrong:\n{_lines(wrong)}"
    # an animation's steps need an alt text, not a numbered caption each
    bare = [
        f
        for f in figures
        if is_file_path(f["alt"]) or not (f["figure"] or (f["frame"] and f["alt"]))
    ]
    print(f"{page}: {len(figures)} figures, {len(bare)} without caption or alt text")
    small = [
        f"{f['figure'] or f['src']}: {px:.1f} px"
        for f in figures
        if (px := _smallest_text_px(page, f)) is not None and px < MIN_TEXT_PX
    ]
    print(f"{page}: {len(small)} figures with text under {MIN_TEXT_PX} px {small}")
    if STRICT_FIGURES:
        assert not bare, f"{page}: figures without caption/alt:\n{_lines(bare)}"
        assert not small, f"{page}: figure text too small:\n{_lines(small)}"


#: Smallest readable figure text at the width the figure is shown (issue 7).
MIN_TEXT_PX = 9


def _smallest_text_px(page: str, figure: dict) -> float | None:
    """Size in CSS px of the smallest text in a matplotlib SVG, as shown.

    matplotlib draws text as glyph paths at size 100 scaled by
    ``fontsize / 100`` (``scale(0.1 -0.1)`` for 10 pt) in the SVG's user
    units, and the image is shown at ``width`` px for ``viewBox`` units.
    """
    if not figure["src"].endswith(".svg") or not figure["width"]:
        return None
    svg = (HTML / _resolve(page, figure["src"])).read_text(encoding="utf-8")
    box = re.search(r'viewBox="[\d.]+ [\d.]+ ([\d.]+) [\d.]+"', svg)
    scales = [float(x) for x in re.findall(r"scale\(([\d.]+) -[\d.]+\)", svg)]
    if not box or not scales:
        return None
    return min(scales) * 100 * figure["width"] / float(box.group(1))


# ---- Pages that fit ---------------------------------------------------------


@pytest.mark.parametrize("page", toc_pages())
def test_nothing_wider_than_its_column(report, page):
    r = report(page)
    for width, fit in (("1366", r.desktop), ("390", r.phone)):
        assert fit["page"] <= TOLERANCE, f"{page} scrolls sideways at {width} px"
        assert not fit["wider"], (
            f"{page} at {width} px: elements wider than the column:\n"
            + _lines(fit["wider"][:15])
        )


@pytest.mark.parametrize("page", toc_pages())
def test_display_equations_fit_or_scroll_with_a_cue(report, page):
    r = report(page)
    desktop, phone = r.desktop["equations"], r.phone["equations"]
    untypeset = [e["id"] for e in desktop if not e["typeset"]]
    assert not untypeset, f"{page}: equations not typeset {untypeset}"
    under = [e for e in desktop + phone if e.get("overlap")]
    assert not under, f"{page}: equations under their number:\n{_lines(under)}"
    no_cue = [e for e in desktop + phone if e["hidden"] > TOLERANCE
              and not (e["scrolls"] and e["cue"])]  # fmt: skip
    assert not no_cue, (
        f"{page}: cut-off equations with no scroll cue:\n{_lines(no_cue)}"
    )
    wide = [f"{e['eqno'] or e['id']}: {e['hidden']} px" for e in desktop
            if e["hidden"] > TOLERANCE]  # fmt: skip
    print(f"{page}: {len(wide)} of {len(desktop)} equations scroll at 1366 px {wide}")
    if STRICT_EQUATION_FIT:
        assert not wide, f"{page}: equations too wide at 1366 px:\n{_lines(wide)}"


# ---- Accessibility ------------------------------------------------------------


@pytest.mark.parametrize("page", [p for p in PAGES if p != "index.html"])
def test_axe_finds_no_serious_violations(report, page):
    violations = report(page).axe
    assert not violations, f"{page}: axe-core:\n" + _lines(
        json.dumps(v) for v in violations
    )
    low = report(page).code_contrast  # the code that axe leaves out
    assert not low, f"{page}: code colours under 4.5:1:\n{_lines(low)}"


@pytest.mark.xdist_group(book_group(CHAPTER_07))
def test_screenshots(report):
    # every other chapter's screenshots are taken when its report is measured
    # (test_page_is_self_sufficient measures every page); these are chapter 7's,
    # taken in this run (a file left by an earlier run does not count)
    report(CHAPTER_07)
    names = ["book-07-qlearning-1366.png", "book-07-qlearning-390.png", *FIGURE_SHOTS]
    for name in names:
        path = SCREENSHOTS / name
        assert path.is_file() and path.stat().st_size > 10_000, path
        assert path.stat().st_mtime >= SESSION_START, f"{path}: from an earlier run"


def test_label_numbers_reads_what_sphinx_prints():
    page = """<nav><section id="nav"><h2><span class="section-number">9. </span>X
    </h2></section></nav><main><article class="bd-article" role="main">
    <section id="dp"><h1><span class="section-number">5. </span>DP<a class="headerlink"
    href="#dp">#</a></h1><section id="pe"><span id="sec-05-pe"></span><h2>
    <span class="section-number">5.2. </span>Policy evaluation</h2>
    <div class="math notranslate nohighlight" id="equation-eq-05-bellman">
    <span class="eqno">(5.3)<a class="headerlink" href="#equation-eq-05-bellman">#</a>
    </span>\\[ v = r \\]</div>
    <figure class="align-default" id="fig-05-grid"><img alt="A grid" src="g.svg"/>
    <figcaption><p><span class="caption-number">Figure 5.1 </span><span
    class="caption-text">The grid.</span></p></figcaption></figure>
    <div class="proof algorithm admonition" id="alg-05-pe"><p class="admonition-title">
    <span class="caption-number">Algorithm 5.1 </span> (Policy evaluation)</p></div>
    <div class="exercise admonition" id="ex-05-2"><p class="admonition-title">
    <span class="caption-number">Exercise 5.2 </span></p></div>
    <section id="deep"><h3>Unnumbered</h3></section>
    </section></section></article></main>"""
    numbers = label_numbers(page)
    assert numbers == {
        "dp": ("chapter", "5"),
        "pe": ("section", "5.2"),
        "sec-05-pe": ("section", "5.2"),
        "eq-05-bellman": ("equation", "5.3"),
        "fig-05-grid": ("figure", "5.1"),
        "alg-05-pe": ("algorithm", "5.1"),
        "ex-05-2": ("exercise", "5.2"),
    }
    with pytest.raises(TypeError):
        label_numbers(5)
