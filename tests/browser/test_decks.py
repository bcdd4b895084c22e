"""The slide decks in Chromium, offline: one per notebook chapter of _toc.yml.

Each deck is loaded once per scheme (deck_fixtures.deck_visit, file_visit) and
every check below reads what was measured on that one page.
"""

from __future__ import annotations

import posixpath
import re
import zlib

import pytest
import yaml
from deck_fixtures import (  # noqa: F401 (deck_visit, file_visit are fixtures)
    DECKS,
    MIN_BODY,
    MIN_CODE,
    book_numbers,
    deck_visit,
    file_visit,
    report_missing_figure_text,
    run_axe,
)

from conftest import HTML, SCREENSHOTS, TIMEOUT_MS, VIEWPORT
from tools import browser, contact_sheet, slides

CHAPTERS = [d for d in DECKS if d.chapter is not None]
CHAPTER_5 = [next((d for d in CHAPTERS if d.chapter == 5), CHAPTERS[0])]
CHAPTER_4 = [next((d for d in CHAPTERS if d.chapter == 4), CHAPTERS[0])]
LECTURE = [d for d in DECKS if d.chapter is None]
#: How each slide reads: a hash of its text (notes and print-only parts left
#: out) and the heights given to its figures.
SLIDE_CUT_JS = """() => Reveal.getSlides().map((slide) => {
  const copy = slide.cloneNode(true);
  copy.querySelectorAll("aside.notes, .slide-number-pdf, .speaker-notes-pdf")
    .forEach((el) => el.remove());
  const text = copy.textContent.replace(/\\s+/g, " ").trim() + "|" +
    Array.from(slide.querySelectorAll(".rl-body img"))
      .map((img) => img.style.height).join(",");
  let h = 0x811c9dc5;  // FNV-1a, 32 bit
  for (let i = 0; i < text.length; i++) {
    h = Math.imul(h ^ text.charCodeAt(i), 0x01000193) >>> 0;
  }
  return h.toString(16).padStart(8, "0") + " " + text.slice(0, 60);
})"""
#: A diagram of rlnotes.plotting on a deck 04 slide: the agent-environment loop.
DIAGRAM = "fig-04-agent-environment"
SLIDE_CELL = re.compile(r"^(`{3,}|:{3,})\{slide\}", re.M)


def lecture_spec() -> dict:
    return yaml.safe_load(slides.LECTURE.read_text(encoding="utf-8"))


def expected_slides(deck) -> int:
    """The title slide, then one per ``{slide}`` cell (or per part and listed slide)."""
    if deck.chapter is None:
        parts = lecture_spec()["parts"]
        return 1 + len(parts) + sum(len(part["slides"]) for part in parts)
    source = deck.notebook.read_text(encoding="utf-8")
    import nbformat

    cells = nbformat.reads(source, as_version=4).cells
    return 1 + sum(
        len(SLIDE_CELL.findall(c.source)) for c in cells if c.cell_type == "markdown"
    )


def deck_title(deck) -> str:
    """The deck's <title> and its PDFs' title: "5. Dynamic programming"."""
    if deck.chapter is None:
        return lecture_spec()["title"]
    page = (HTML / deck.page).read_text(encoding="utf-8")
    return f"{deck.chapter}. {slides.cut_chapter(page, deck.page).title}"


def test_every_chapter_has_one_deck_and_no_stale_decks():
    built = sorted(p.name for p in (HTML / "slides").glob("*.slides.html"))
    assert built == sorted(posixpath.basename(deck.deck) for deck in DECKS)
    assert len(LECTURE) == 1, "the seed lecture deck (book/lecture.yml) is missing"


def check_self_sufficient(visit) -> None:
    deck = visit.deck
    assert visit.mathjax_done
    assert visit.blocked == [], f"{deck.name} tried to reach the network"
    assert visit.errors == [], f"{deck.name} logged errors"
    assert visit.raw_tex == []
    assert visit.math_count > 0
    assert visit.axe == [], f"{deck.name}: serious/critical axe violations"


def test_deck_over_http_is_self_sufficient_and_accessible(deck_visit):  # noqa: F811
    check_self_sufficient(deck_visit)


def test_deck_from_file_is_self_sufficient_and_accessible(file_visit):  # noqa: F811
    check_self_sufficient(file_visit)


def test_title_slide_and_titles(deck_visit):  # noqa: F811
    deck = deck_visit.deck
    visit = deck_visit
    page = visit.page
    assert visit.survey["title"] == deck_title(deck)  # the deck's <title>
    first = visit.survey["slides"][0]
    assert first["title"]
    slide = page.locator(".reveal .slides > section").first
    text = slide.inner_text()
    assert "IKT-441" in text and "Lecture 2" in text and "Per-Arne Andersen" in text
    if deck.chapter is not None:
        assert first["heading"] == deck_title(deck).split(". ", 1)[1]
        assert f"Chapter {deck.chapter}" in text
    else:
        assert first["heading"] == "Reinforcement Learning"
    links = slide.locator(".rl-links a").evaluate_all(
        "els => els.map(a => a.getAttribute('href'))"
    )
    assert posixpath.normpath(posixpath.join("slides", links[0])) == deck.page
    assert (HTML / deck.page).is_file()
    assert [posixpath.basename(h) for h in links[1:]] == [
        posixpath.basename(deck.pdf),
        posixpath.basename(deck.notes_pdf),
    ]


def test_right_arrow_visits_every_slide_once_in_order(deck_visit):  # noqa: F811
    deck = deck_visit.deck
    visit = deck_visit
    survey = visit.survey
    # no vertical stacks, nothing split: one slide per {slide} cell, plus the title
    assert not any(s["stacked"] for s in survey["slides"])
    assert survey["total"] == expected_slides(deck)
    visited = [n for i, n in enumerate(visit.walk) if i == 0 or n != visit.walk[i - 1]]
    assert visited == list(range(survey["total"])), "→ skipped or repeated slides"
    assert visit.space_advances


def test_every_slide_has_a_visible_heading(deck_visit):  # noqa: F811
    deck = deck_visit.deck
    slides = deck_visit.survey["slides"]
    missing = [s["n"] for s in slides if not s["heading"]]
    assert not missing, f"{deck.name}: slides without a visible h1-h3: {missing}"


def test_hall_sized_text_that_fits_without_scrollbars(deck_visit):  # noqa: F811
    deck = deck_visit.deck
    slides = deck_visit.survey["slides"]
    small = [(s["n"], s["small"][0]) for s in slides if s["small"]]
    assert not small, f"text under {MIN_BODY} px / code under {MIN_CODE} px: {small}"
    scroll = [(s["n"], s["scrollbars"]) for s in slides if s["scrollbars"]]
    assert not scroll, f"{deck.name}: slides with a scrollbar: {scroll}"
    outside = [(s["n"], s["heading"], s["outside"]) for s in slides if s["outside"]]
    assert not outside, f"{deck.name}: content outside the 1280x720 slide: {outside}"


def test_figures_centred_sized_and_described(deck_visit):  # noqa: F811
    deck = deck_visit.deck
    survey = deck_visit.survey
    figures = [f for s in survey["slides"] for f in s["figures"]]
    assert figures, f"{deck.name} shows no figure"
    assert all(f["offCentre"] <= 8 for f in figures), "a figure is not centred"
    assert all(f["height"] >= 120 for f in figures), "a figure is squeezed"
    # every book figure on a slide: its number, and the alt text the book gives it
    numbered = [f for f in figures if f["id"]]
    assert all(re.fullmatch(r"Figure \d+\.\d+\.?", f["caption"]) for f in numbered), [
        f["caption"] for f in numbered
    ]
    assert all(f["alt"] and not f["alt"].startswith("No description") for f in figures)
    report_missing_figure_text(deck, survey)


def test_numbers_match_the_chapter_page(deck_visit):  # noqa: F811
    survey = deck_visit.survey
    assert survey["equations"] or survey["figures"]
    book_eq, book_fig = {}, {}
    for chapter in CHAPTERS:
        equations, figures = book_numbers(chapter)
        book_eq.update(equations)
        book_fig.update(figures)
    assert {k: book_eq.get(k) for k in survey["equations"]} == survey["equations"]
    assert {k: book_fig.get(k) for k in survey["figures"]} == survey["figures"]
    if deck_visit.deck.chapter is not None:
        prefix = f"{deck_visit.deck.chapter}."
        assert all(n.startswith(prefix) for n in survey["figures"].values())


def test_speaker_notes_on_every_slide(deck_visit):  # noqa: F811
    visit = deck_visit
    without = [
        s["n"] for s in visit.survey["slides"] if not s["notes"] and not s["part"]
    ]
    assert not without, f"{visit.deck.name}: slides without speaker notes: {without}"
    asides = visit.page.eval_on_selector_all(
        ".reveal .slides aside.notes", "els => els.map(e => e.textContent.trim())"
    )
    assert all(asides) and not any("Speaker notes" in a for a in asides)


def test_an_algorithm_animated_in_fragments(deck_visit):  # noqa: F811
    """At least one slide steps through package-computed frames with →."""
    visit = deck_visit
    animated = [s for s in visit.survey["slides"] if s["frames"] >= 2]
    assert animated, f"{visit.deck.name}: no slide with frames"
    page, n = visit.page, animated[0]["n"] - 1
    page.evaluate(
        f"(() => {{ const i = Reveal.getIndices(Reveal.getSlides()[{n}]);"
        " Reveal.slide(i.h, i.v, -1); })()"
    )
    shown = page.evaluate(
        "Reveal.getCurrentSlide().querySelectorAll('.rl-frame.visible').length"
    )
    page.evaluate("Reveal.next()")
    after = page.evaluate(
        "Reveal.getCurrentSlide().querySelectorAll('.rl-frame.visible').length"
    )
    assert (shown, after) == (0, 1)


def test_overview_mode_and_slide_numbers(deck_visit):  # noqa: F811
    page = deck_visit.page
    page.evaluate("Reveal.slide(1, 0, 0)")
    page.locator(".reveal").focus()
    page.keyboard.press("o")
    assert page.evaluate("Reveal.isOverview()")
    page.keyboard.press("o")
    assert not page.evaluate("Reveal.isOverview()")
    number = page.text_content(".reveal .slide-number")
    total = deck_visit.survey["total"]
    assert re.sub(r"\s+", "", number) == f"2/{total}"


def test_contact_sheet(deck_visit):  # noqa: F811
    """Every slide of the deck on one PNG, in _build/screenshots/."""
    name = posixpath.basename(deck_visit.deck.deck).removesuffix(".slides.html")
    path = contact_sheet.sheet(deck_visit.page, name, SCREENSHOTS)
    assert path.stat().st_size > 50_000


@pytest.mark.parametrize("deck_visit", LECTURE, indirect=True, ids=["lecture"])
def test_the_lecture_deck_follows_the_seed_and_links_the_book(deck_visit):  # noqa: F811
    spec = lecture_spec()
    assert spec["subtitle"] == "IKT-441: Lecture 2"
    links = deck_visit.page.eval_on_selector_all(
        ".reveal .slides > section.rl-slide",
        "els => els.map(s => [s.id, (s.querySelector('a.rl-book-link') || {})"
        ".getAttribute?.call(s.querySelector('a.rl-book-link'), 'href')])",
    )
    listed = [label for part in spec["parts"] for label in part["slides"]]
    assert [label for label, _ in links] == listed
    for label, href in links:
        assert href, f"lecture slide {label} has no link to the book"
        path, _, anchor = posixpath.normpath(posixpath.join("slides", href)).partition(
            "#"
        )
        page = (HTML / path).read_text(encoding="utf-8")
        assert f'id="{anchor}"' in page, f"{label}: {href} is not a book section"
    index = (HTML / deck_visit.deck.page).read_text(encoding="utf-8")
    assert 'href="../slides/lecture.slides.html"' in index


#: Two faults planted on a loaded deck, and taking them out again: on slide
#: ``shown`` a span of #ddd text on white (1.4:1, under WCAG AA's 4.5:1); on
#: slide ``hidden`` an image map's link area without a text alternative.
PLANT_JS = """([shown, hidden, on]) => {
  document.querySelectorAll(".rlnotes-planted").forEach((el) => el.remove());
  if (!on) return;
  const slides = Reveal.getSlides();
  const body = (slide) => slide.querySelector(".rl-body") || slide;
  body(slides[shown]).insertAdjacentHTML("beforeend", '<p class="rlnotes-planted">'
    + '<span style="color: #ddd; background: #fff">Low contrast</span></p>');
  body(slides[hidden]).insertAdjacentHTML("beforeend", '<p class="rlnotes-planted">'
    + '<map name="rlnotes-planted"><area href="#" shape="rect" coords="0,0,9,9">'
    + '</map></p>');
}"""


@pytest.mark.parametrize("deck_visit", CHAPTER_5, indirect=True, ids=["05"])
def test_axe_finds_faults_planted_on_a_later_slide_and_a_hidden_one(deck_visit):  # noqa: F811
    """The deck's axe runs can fail: contrast on slide 10, an image map on 30.

    The low-contrast text is found on slide 10 when it is shown (in its real
    layout), not on slide 1; the area without alt text on slide 30, never
    shown, by the whole-deck run of the rules that check hidden elements.
    """
    page = deck_visit.page
    assert deck_visit.survey["total"] > 30
    page.evaluate(PLANT_JS, [9, 29, True])
    try:
        found = run_axe(page, [0, 9])
    finally:
        page.evaluate(PLANT_JS, [9, 29, False])
    assert page.locator(".rlnotes-planted").count() == 0
    by_slide = {(v["id"], v["slide"]) for v in found}
    assert ("color-contrast", 10) in by_slide, found
    assert ("color-contrast", 1) not in by_slide, found
    assert ("area-alt", 1) in by_slide, found
    assert ("area-alt", 10) in by_slide, found
    assert len(found) == 3, found


def check_speaker_view(visit) -> None:
    page = visit.page
    page.evaluate(
        "() => { const s = Reveal.getSlides().find(s => Reveal.getSlideNotes(s));"
        " const i = Reveal.getIndices(s); Reveal.slide(i.h, i.v); }"
    )
    aside = page.evaluate(
        "Reveal.getCurrentSlide().querySelector('aside.notes').textContent"
    )
    with page.expect_popup() as popup:
        page.keyboard.press("s")
    view = popup.value
    view.wait_for_function(
        "(document.querySelector('.speaker-controls-notes .value') || {})"
        ".textContent?.trim().length > 0",
        timeout=30000,
    )
    notes = view.text_content(".speaker-controls-notes .value")
    assert re.sub(r"\s+", " ", notes).strip()[:30] in re.sub(r"\s+", " ", aside)
    # the timer and the next slide are there too
    assert view.locator(".speaker-controls-time").count() == 1
    assert view.locator("#upcoming-slide, .speaker-controls-upcoming").count() >= 1
    view.close()


@pytest.mark.parametrize("deck_visit", CHAPTER_5, indirect=True, ids=["05"])
def test_speaker_view_shows_the_notes(deck_visit):  # noqa: F811
    check_speaker_view(deck_visit)


@pytest.mark.parametrize("file_visit", CHAPTER_5, indirect=True, ids=["05"])
def test_speaker_view_shows_the_notes_from_file(file_visit):  # noqa: F811
    check_speaker_view(file_visit)


def _pdf_pages_and_title(data: bytes) -> tuple[int, str]:
    pages = len(re.findall(rb"/Type\s*/Page\b", data))
    title = ""
    match = re.search(rb"/Title\s*(\((?:\\.|[^\\)])*\)|<[0-9A-Fa-f]+>)", data)
    if match:
        raw = match.group(1)
        if raw.startswith(b"<"):
            title = bytes.fromhex(raw[1:-1].decode()).decode("utf-16")
        else:
            body = re.sub(rb"\\(.)", rb"\1", raw[1:-1])
            title = (
                body.decode("utf-16")
                if body.startswith(b"\xfe\xff")
                else body.decode("latin-1")
            )
    if not title:  # the Info dictionary may sit in a compressed object stream
        for stream in re.findall(rb"stream\r?\n(.*?)endstream", data, re.S):
            try:
                text = zlib.decompress(stream)
            except zlib.error:
                continue
            if b"/Title" in text:
                return pages, _pdf_pages_and_title(text)[1]
    return pages, title


def _handouts(visit):
    """(pdf name, pages counted in the file, pages the deck just surveyed has)."""
    deck, survey = visit.deck, visit.survey
    total = survey["total"]
    with_notes = sum(s["notes"] for s in survey["slides"])
    for pdf, pages in ((deck.pdf, total), (deck.notes_pdf, total + with_notes)):
        path = HTML / pdf
        assert path.is_file(), f"{path} is missing: run `make slides-pdf`"
        data = path.read_bytes()
        assert data.startswith(b"%PDF")
        yield pdf, data, _pdf_pages_and_title(data), pages


def test_pdf_handout_page_counts(deck_visit):  # noqa: F811
    for pdf, _, (count, _), pages in _handouts(deck_visit):
        assert count == pages, f"{pdf}: {count} pages, expected {pages}"


def test_pdf_handouts(deck_visit):  # noqa: F811
    deck = deck_visit.deck
    for pdf, data, (_, title), _ in _handouts(deck_visit):
        assert title.strip("\ufeff") == deck_title(deck), pdf
        boxes = re.findall(rb"/MediaBox\s*\[\s*0\s+0\s+([\d.]+)\s+([\d.]+)\s*\]", data)
        ratios = {round(float(w) / float(h), 2) for w, h in boxes}
        assert ratios == {round(1280 / 720, 2)}, f"page width/height ratios {ratios}"


def slide_cut(chromium, server, deck, query: str) -> list[str]:
    """Open ``deck`` (http, network cut off) with ``query``; how it is cut."""
    context = chromium.new_context(viewport=VIEWPORT)
    context.set_default_timeout(TIMEOUT_MS)
    browser.block_network(context)
    try:
        page = context.new_page()
        page.add_init_script(slides.PDF_READY_SCRIPT)
        page.goto(server + deck.deck + query)
        ready = "window.rlnotesPdfReady === true" if "print-pdf" in query else None
        page.wait_for_function(ready or "window.Reveal && Reveal.isReady()")
        return page.evaluate(SLIDE_CUT_JS)
    finally:
        context.close()


@pytest.mark.parametrize("deck_visit", CHAPTER_5, indirect=True, ids=["05"])
def test_the_print_view_shows_the_slides_as_presented(deck_visit, chromium, server):  # noqa: F811
    """The deck as presented, and loaded again in the ?print-pdf view the
    handouts are printed from: same slides, same text on each, same figures.
    """
    deck = deck_visit.deck
    shown = deck_visit.page.evaluate(SLIDE_CUT_JS)
    assert len(shown) == deck_visit.survey["total"]
    printed = slide_cut(chromium, server, deck, "?print-pdf")
    assert len(printed) == len(shown), f"{deck.name}: printed and shown slide counts"
    pairs = enumerate(zip(shown, printed, strict=True), start=1)
    differ = [(n, a, b) for n, (a, b) in pairs if a != b]
    assert not differ, f"{deck.name}: slides cut differently when printed: {differ[:3]}"


@pytest.mark.parametrize("deck_visit", CHAPTER_5, indirect=True, ids=["05"])
def test_screenshots(deck_visit):  # noqa: F811
    """Title, figure and equation slides of chapter 5 (or the first deck)."""
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    visit, deck = deck_visit, deck_visit.deck
    page, slides = visit.page, visit.survey["slides"]
    page.evaluate("Reveal.configure({transition: 'none'})")
    picks = {
        "title": 0,
        "figure": next((s["n"] - 1 for s in slides if s["figures"]), None),
        "equation": next((s["n"] - 1 for s in slides if s["equations"]), None),
    }
    for what, n in picks.items():
        if n is None:
            continue
        page.evaluate(
            f"(() => {{ const i = Reveal.getIndices(Reveal.getSlides()[{n}]);"
            " Reveal.slide(i.h, i.v, 99); })()"
        )
        # drawn: the slide is the current one and two frames have been painted
        page.wait_for_function(f"Reveal.getCurrentSlide() === Reveal.getSlides()[{n}]")
        page.evaluate(
            "new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))"
        )
        path = SCREENSHOTS / f"deck-{deck.notebook.name[:2]}-{what}.png"
        page.screenshot(path=str(path))
        assert path.stat().st_size > 10_000


@pytest.mark.parametrize("deck_visit", CHAPTER_4, indirect=True, ids=["04"])
def test_screenshot_of_a_diagram_slide(deck_visit):  # noqa: F811
    """The agent-environment loop of rlnotes.plotting, as deck 04 shows it."""
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    page, slides = deck_visit.page, deck_visit.survey["slides"]
    shown = [(s["n"], f) for s in slides for f in s["figures"] if f["id"] == DIAGRAM]
    assert shown, f"{DIAGRAM} is on no slide of {deck_visit.deck.name}"
    n, figure = shown[0]
    assert figure["height"] >= 300, figure
    assert figure["caption"].startswith(f"Figure {deck_visit.deck.chapter}.")
    page.evaluate("Reveal.configure({transition: 'none'})")
    page.evaluate(
        f"(() => {{ const i = Reveal.getIndices(Reveal.getSlides()[{n - 1}]);"
        " Reveal.slide(i.h, i.v, 99); })()"
    )
    page.wait_for_timeout(50)
    path = SCREENSHOTS / "deck-diagram.png"
    page.screenshot(path=str(path))
    assert path.stat().st_size > 10_000
