"""The slide decks in Chromium, offline: one per notebook chapter of _toc.yml."""

from __future__ import annotations

import posixpath
import re

import nbformat
import pytest
from checks import OVERFLOW_JS, RAW_TEX_JS
from conftest import HTML, SCHEMES, SCREENSHOTS, toc_decks

DECKS = toc_decks()
IDS = [deck.name for deck in DECKS]
READY = "window.Reveal && Reveal.isReady()"


def slide_types(deck) -> list[str]:
    nb = nbformat.read(deck.notebook, as_version=4)
    return [c.metadata.get("slideshow", {}).get("slide_type", "-") for c in nb.cells]


def expected_slides(deck) -> int:
    """Slides nbconvert makes: the first visible cell, then each slide/subslide."""
    types = slide_types(deck)
    first = next(i for i, t in enumerate(types) if t not in {"notes", "skip"})
    return 1 + sum(t in {"slide", "subslide"} for t in types[first + 1 :])


def open_deck(open_page, deck, scheme="http", query=""):
    visit = open_page(deck.deck, scheme, query)
    visit.page.wait_for_function(READY, timeout=20000)
    return visit


def test_every_chapter_has_one_deck_and_no_stale_decks():
    built = sorted(p.name for p in (HTML / "slides").glob("*.slides.html"))
    assert built == sorted(posixpath.basename(deck.deck) for deck in DECKS)


@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("deck", DECKS, ids=IDS)
def test_deck_is_self_sufficient(open_page, deck, scheme):
    visit = open_deck(open_page, deck, scheme)
    page = visit.page
    page.wait_for_load_state("load")
    assert page.evaluate("document.documentElement.dataset.mathjax") == "done"
    assert visit.blocked == [], f"{deck.name} tried to reach the network"
    assert visit.errors == [], f"{deck.name} logged errors"
    assert page.evaluate(RAW_TEX_JS, ".reveal .slides") == []
    if any("$" in c.source for c in nbformat.read(deck.notebook, 4).cells):
        assert page.locator(".reveal .slides mjx-container").count() > 0


@pytest.mark.parametrize("deck", DECKS, ids=IDS)
def test_slide_count_matches_notebook(open_page, deck):
    visit = open_deck(open_page, deck)
    assert visit.page.evaluate("Reveal.getTotalSlides()") == expected_slides(deck)


@pytest.mark.parametrize("deck", DECKS, ids=IDS)
def test_right_arrow_advances(open_page, deck):
    page = open_deck(open_page, deck).page
    before = page.evaluate("JSON.stringify(Reveal.getIndices())")
    page.locator(".reveal").click()
    page.keyboard.press("ArrowRight")
    page.wait_for_function(f"JSON.stringify(Reveal.getIndices()) !== {before!r}")
    assert page.evaluate("Reveal.getProgress()") > 0


@pytest.mark.parametrize("deck", DECKS, ids=IDS)
def test_speaker_notes(open_page, deck):
    n_notes = slide_types(deck).count("notes")
    visit = open_deck(open_page, deck)
    page = visit.page
    asides = page.eval_on_selector_all(
        ".reveal .slides aside.notes", "els => els.map(e => e.textContent.trim())"
    )
    assert len(asides) == n_notes and all(asides)
    if not n_notes:
        return
    page.evaluate(
        "() => { const s = Reveal.getSlides().find(s => Reveal.getSlideNotes(s));"
        " const i = Reveal.getIndices(s); Reveal.slide(i.h, i.v); }"
    )
    with page.expect_popup() as popup:
        page.keyboard.press("s")
    view = popup.value
    view.wait_for_function(
        "(document.querySelector('.speaker-controls-notes .value') || {})"
        ".textContent?.trim().length > 0",
        timeout=15000,
    )
    notes = view.text_content(".speaker-controls-notes .value")
    assert re.sub(r"\s+", " ", notes).strip()[:30] in re.sub(r"\s+", " ", asides[0])
    assert visit.blocked == [] and visit.errors == []


@pytest.mark.parametrize("deck", DECKS, ids=IDS)
def test_no_slide_overflows_at_1280x720(open_page, deck):
    problems = open_deck(open_page, deck).page.evaluate(OVERFLOW_JS, 2)
    report = "\n".join(
        f"  slide {p['slide']} (h={p['h']}, v={p['v']}) {p['title']!r}: {p['what']} "
        f"sticks out {max(p['right'], p['bottom'])} px"
        for p in problems
    )
    assert not problems, f"{deck.name}: slides overflow at 1280x720:\n{report}"


@pytest.mark.parametrize("deck", DECKS, ids=IDS)
def test_deck_links_back_to_its_chapter(open_page, deck):
    page = open_deck(open_page, deck).page
    href = page.get_attribute("a.rlnotes-chapter-link", "href")
    assert posixpath.normpath(posixpath.join("slides", href)) == deck.page
    with page.expect_navigation():
        page.click("a.rlnotes-chapter-link")
    assert page.url.endswith(deck.page)
    assert page.locator("article a.rlnotes-deck-link").count() == 1


@pytest.mark.usefixtures("chromium")  # the handouts exist only with Chromium
@pytest.mark.parametrize("deck", DECKS, ids=IDS)
def test_pdf_handout_has_a_page_per_slide(deck):
    pdf = HTML / deck.pdf
    assert pdf.is_file(), f"{pdf} is missing: run `make slides-pdf`"
    data = pdf.read_bytes()
    assert data.startswith(b"%PDF")
    assert len(re.findall(rb"/Type\s*/Page\b", data)) == expected_slides(deck)
    # printed in reveal's print-pdf layout: every page has the 16:9 slide's shape
    # (not a portrait Letter page with the slides reflowed onto it)
    boxes = re.findall(rb"/MediaBox\s*\[\s*0\s+0\s+([\d.]+)\s+([\d.]+)\s*\]", data)
    assert boxes, "no page sizes found in the PDF"
    ratios = {round(float(w) / float(h), 2) for w, h in boxes}
    assert ratios == {round(1280 / 720, 2)}, f"page width/height ratios {ratios}"


def test_screenshots_of_first_two_slides(open_page):
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page = open_deck(open_page, DECKS[0], "file").page
    page.evaluate("Reveal.configure({transition: 'none'})")
    for n in (1, 2):
        page.evaluate(
            f"(() => {{ const i = Reveal.getIndices(Reveal.getSlides()[{n - 1}]);"
            " Reveal.slide(i.h, i.v); })()"
        )
        path = SCREENSHOTS / f"{DECKS[0].name}-slide{n}.png"
        page.screenshot(path=str(path))
        assert path.stat().st_size > 10_000
