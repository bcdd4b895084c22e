"""The built book in Chromium, offline: every page of _toc.yml and more."""

from __future__ import annotations

import posixpath

import pytest
from checks import MATH_COUNTS_JS, RAW_TEX_JS, WAIT_FOR_MATH
from conftest import HTML, SCHEMES, SCREENSHOTS, toc_decks, toc_pages

PAGES = [*toc_pages(), "index.html", "search.html", "genindex.html"]
CHAPTERS = [f"{deck.docname}.html" for deck in toc_decks()]


def _resolve(page: str, href: str) -> str:
    """An href on ``page`` as a path relative to the HTML root."""
    return posixpath.normpath(
        posixpath.join(posixpath.dirname(page), href.split("#")[0])
    )


@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("page", PAGES)
def test_page_is_self_sufficient(open_page, page, scheme):
    visit = open_page(page, scheme)
    visit.page.wait_for_load_state("load")
    visit.page.evaluate(WAIT_FOR_MATH)
    assert visit.blocked == [], f"{page} tried to reach the network"
    assert visit.errors == [], f"{page} logged errors"
    counts = visit.page.evaluate(MATH_COUNTS_JS)
    assert counts["typeset"] >= counts["math"], f"{page}: math left untypeset"
    assert visit.page.evaluate(RAW_TEX_JS, "main") == [], f"{page}: raw TeX visible"


def test_chapters_have_equations_typeset(open_page):
    typeset = {}
    for page in CHAPTERS:
        visit = open_page(page)
        assert visit.page.evaluate(WAIT_FOR_MATH), f"{page} loads no MathJax"
        typeset[page] = visit.page.evaluate(MATH_COUNTS_JS)["typeset"]
    assert all(n > 0 for n in typeset.values()), typeset


@pytest.mark.parametrize("page", toc_pages())
def test_sidebar_lists_chapters_in_toc_order(open_page, page):
    visit = open_page(page)
    hrefs = visit.page.eval_on_selector_all(
        "nav.bd-docs-nav a.reference.internal",
        "els => els.map(e => e.getAttribute('href'))",
    )
    listed = []
    for href in hrefs:
        target = _resolve(page, href) if href != "#" else page
        if target in toc_pages() and target not in listed:
            listed.append(target)
    root = toc_pages()[0]  # the root page may sit in the navbar, not the list
    expected = [p for p in toc_pages() if p != root or root in listed]
    assert listed == expected


@pytest.mark.parametrize("scheme", SCHEMES)
def test_search_finds_a_chapter_for_bellman(open_page, scheme):
    visit = open_page("search.html", scheme, "?q=Bellman")
    visit.page.wait_for_selector("#search-results .search-summary", timeout=15000)
    hrefs = visit.page.eval_on_selector_all(
        "#search-results li a", "els => els.map(e => e.getAttribute('href'))"
    )
    found = {_resolve("search.html", href) for href in hrefs}
    assert found & set(CHAPTERS), f"no chapter among the results {sorted(found)}"
    assert visit.errors == [] and visit.blocked == []


@pytest.mark.parametrize("page", CHAPTERS)
def test_code_cells_have_copy_buttons(open_page, page):
    visit = open_page(page)
    visit.page.wait_for_load_state("load")  # copybutton.js adds them on load
    cells = visit.page.locator("div.cell_input")
    assert cells.count() > 0, f"{page} has no code cells"
    without = visit.page.evaluate(
        "() => [...document.querySelectorAll('div.cell_input')]"
        ".filter(c => !c.querySelector('button.copybtn')).length"
    )
    assert without == 0


def test_a_figure_svg_is_visible(open_page):
    shown = []
    for page in CHAPTERS:
        visit = open_page(page)
        visit.page.wait_for_load_state("load")
        images = visit.page.locator("div.cell_output img[src$='.svg']")
        for i in range(images.count()):
            image = images.nth(i)
            image.scroll_into_view_if_needed()
            loaded = image.evaluate("img => img.complete && img.naturalWidth > 0")
            assert loaded, f"{page}: figure {i} did not load"
            box = image.bounding_box()
            assert box and box["width"] > 50 and box["height"] > 50
            shown.append(page)
    assert shown, "no chapter shows an SVG figure"


@pytest.mark.parametrize("page", CHAPTERS)
def test_chapter_links_to_its_deck_and_handout(open_page, page):
    visit = open_page(page)
    for selector in ("a.rlnotes-deck-link", "a.rlnotes-pdf-link"):
        href = visit.page.get_attribute(f"article {selector}", "href")
        assert href, f"{page} has no {selector}"
        assert (HTML / _resolve(page, href)).is_file(), f"{page}: {href} is missing"


def test_screenshots(open_page):
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    for name, page in (("index", "index.html"), ("chapter", CHAPTERS[0])):
        visit = open_page(page, "file")
        visit.page.evaluate(WAIT_FOR_MATH)
        path = SCREENSHOTS / f"{name}.png"
        visit.page.screenshot(path=str(path))
        assert path.stat().st_size > 10_000
