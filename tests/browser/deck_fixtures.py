"""One page load per deck and scheme, shared by every deck check.

Loading a deck (and MathJax typesetting it) is the slow part of a deck test,
so each deck is opened once per scheme and everything is measured on that
page: the walk with the arrow key, headings, font sizes, scrollbars, overflow,
figures, equation numbers and axe-core. The page is closed when the module's
tests are done.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path

import pytest
from checks import AXE_FAILING, AXE_UNREPORTABLE_JS, RAW_TEX_JS

from conftest import HTML, ROOT, TIMEOUT_MS, VIEWPORT, toc_decks
from tools import browser, slides

SURVEY_JS = (Path(__file__).parent / "deck_survey.js").read_text(encoding="utf-8")
AXE = ROOT / "node_modules" / "axe-core" / "axe.min.js"
READY = "window.Reveal && Reveal.isReady()"
MIN_BODY, MIN_CODE = 28, 22


@dataclass
class DeckVisit:
    """A deck opened once, with what was measured on it."""

    deck: object
    scheme: str
    page: object
    blocked: list[str]
    errors: list[str] = field(default_factory=list)
    survey: dict = field(default_factory=dict)
    walk: list[int] = field(default_factory=list)
    space_advances: bool = False
    axe: list[dict] = field(default_factory=list)
    raw_tex: list[str] = field(default_factory=list)
    mathjax_done: bool = False
    math_count: int = 0


def open_deck(chromium, server, deck, scheme: str) -> DeckVisit:
    """Open ``deck`` over ``scheme`` with the network cut off; wait for reveal."""
    context = chromium.new_context(viewport=VIEWPORT)
    # as open_visit: a loaded machine needs more than the 30 s default to load
    context.set_default_timeout(TIMEOUT_MS)
    log = browser.block_network(context)
    visit = DeckVisit(deck, scheme, None, log.blocked)
    context.on(
        "console",
        lambda m: visit.errors.append(f"console: {m.text}") if m.type == "error" else 0,
    )
    context.on("weberror", lambda e: visit.errors.append(f"page: {e.error}"))
    page = context.new_page()
    base = server if scheme == "http" else HTML.resolve().as_uri() + "/"
    page.goto(base + deck.deck)
    page.wait_for_function(READY, timeout=60000)
    visit.page = page
    return visit


#: [slide index, whether → has nowhere left to go], read in one round trip.
_WALK_STATE = (
    "[Reveal.getSlidePastCount(),"
    " Reveal.isLastSlide() && !Reveal.availableFragments().next]"
)

#: The rest of the walk inside the page: ``presses`` more → keydowns sent to
#: the document (where reveal listens), the slide index read after each, until
#: → has nowhere left to go. One round trip instead of two per press: reveal
#: itself needs ~55 ms a step on a 120-slide deck, Playwright's press and read
#: as much again.
_WALK_REST_JS = """(presses) => {
  const seen = [];
  const atEnd = () => Reveal.isLastSlide() && !Reveal.availableFragments().next;
  for (let i = 0; i < presses && !atEnd(); i++) {
    document.dispatchEvent(new KeyboardEvent("keydown",
      {key: "ArrowRight", code: "ArrowRight", keyCode: 39, which: 39, bubbles: true}));
    seen.push(Reveal.getSlidePastCount());
  }
  return seen;
}"""


def walk_with_arrow(page) -> list[int]:
    """Press → from slide 1 until it stops moving; the slide index after each press.

    The first press is a real key press on the focused deck (that proves → reaches
    reveal); the others are the same keydown sent to the document from the page.
    """
    page.evaluate("Reveal.configure({transition: 'none'}); Reveal.slide(0, 0, 0)")
    page.locator(".reveal").focus()
    presses = page.evaluate(
        "Reveal.getTotalSlides()"
        " + document.querySelectorAll('.reveal .fragment').length + 2"
    )
    past, at_end = page.evaluate(_WALK_STATE)
    seen = [past]
    if at_end:
        return seen
    page.keyboard.press("ArrowRight")
    past, at_end = page.evaluate(_WALK_STATE)
    seen.append(past)
    if not at_end:
        seen += page.evaluate(_WALK_REST_JS, presses - 1)
    return seen


def space_advances(page) -> bool:
    """Space on slide 1 goes to slide 2."""
    page.evaluate("Reveal.slide(0, 0, 0)")
    page.keyboard.press("Space")
    return page.evaluate("Reveal.getSlidePastCount()") == 1


#: Rules whose matcher or check passes every element not visible on screen
#: (colorContrastMatches/colorContrastEvaluate and linkInTextBlockMatches in
#: axe-core): on the whole deck they can only fail on the shown slide, which
#: the run on the shown slide checks.
_ON_SCREEN_ONLY = ["color-contrast", "color-contrast-enhanced", "link-in-text-block"]

#: axe-core on a deck at its current slide, as one run on the whole document
#: would check it, in two runs that cost a tenth of it: axe rebuilds its tree
#: of the whole document on every run (9 s on a 115-slide deck), though all
#: but the shown slide are hidden and skipped by nearly every rule.
#: 1. The rules that look at hidden elements too (``excludeHidden: false``,
#:    e.g. aria-hidden-focus, area-alt) on the whole deck, when
#:    ``whole`` is true (``run_axe``: on the first and the last slide checked).
#: 2. Every rule on the shown slide and the deck's chrome (controls, progress
#:    bar, slide number, the deck links) with the other slides taken out of
#:    the document for the run (and put back in place after it), so the slide
#:    is checked in its real layout, colour contrast included.
#: Rules that can never report a failing impact are off in both. Both run once
#: the slides' finite animations (fragments fading in) have ended: a full run
#: used to start seconds later anyway, while axe built its tree. Not the
#: controls' ones: reveal bounces the → arrow 50 times (100 s) on slide 1.
_DECK_AXE_JS = (
    """async ([impacts, whole]) => {
  const off = """
    + AXE_UNREPORTABLE_JS
    + """(impacts);
  const onScreenOnly = """
    + repr(_ON_SCREEN_ONLY).replace("'", '"')
    + """;
  // the shown slide's fragments fade in (a CSS transition): judge the colours
  // they end at, not a frame of the fade. Only the slides' own animations:
  // reveal's hint on the → control (bounce-right) runs 50 x 2 s.
  const slides = document.querySelector(".reveal .slides");
  await Promise.all(document.getAnimations()
    .filter((a) => a.effect.getTiming().iterations !== Infinity
      && a.effect.target && slides.contains(a.effect.target))
    .map((a) => a.finished.catch(() => null)));
  const failing = (result) => result.violations
    .filter((v) => impacts.includes(v.impact))
    .map((v) => ({id: v.id, impact: v.impact,
                  nodes: v.nodes.slice(0, 3).map((x) => x.target.join(" "))}));
  const hidden = axe._audit.rules.filter((r) => r.excludeHidden === false
      && r.enabled !== false && !off.includes(r.id) && !onScreenOnly.includes(r.id))
    .map((r) => r.id);
  const deck = whole ? failing(await axe.run(document, {resultTypes: ["violations"],
    preload: false, runOnly: {type: "rule", values: hidden}})) : [];
  const shown = Reveal.getCurrentSlide();
  const parked = Reveal.getSlides().filter((s) => s !== shown)
    .map((s) => [s, s.parentNode, s.nextSibling]);
  parked.forEach(([s]) => s.remove());
  let alone;
  try {
    alone = await axe.run(document, {resultTypes: ["violations"], preload: false,
      rules: Object.fromEntries(off.map((id) => [id, {enabled: false}]))});
  } finally {
    parked.reverse().forEach(([s, parent, next]) => parent.insertBefore(s, next));
  }
  return [...deck, ...failing(alone)];
}"""
)


def run_axe(page, slides: list[int]) -> list[dict]:
    """Serious and critical axe-core violations on each of ``slides`` (0-based).

    Each is ``{id, impact, nodes, slide}`` (``slide`` 1-based). axe-core is
    injected once per page. The rules that check hidden elements run on the
    whole deck at the first and the last of ``slides``: every other slide is
    hidden then, each in the state reveal gives every slide it does not show
    (``hidden``, ``aria-hidden``), before the shown one and after it.
    """
    if not page.evaluate("typeof window.axe !== 'undefined'"):
        page.add_script_tag(path=str(AXE))
    found = []
    for i, n in enumerate(slides):
        page.evaluate(
            f"(() => {{ const i = Reveal.getIndices(Reveal.getSlides()[{n}]);"
            " Reveal.slide(i.h, i.v, 99); })()"
        )
        whole = i in {0, len(slides) - 1}
        result = page.evaluate(_DECK_AXE_JS, [list(AXE_FAILING), whole])
        found += [dict(v, slide=n + 1) for v in result]
    return found


def axe_sample(survey: dict) -> list[int]:
    """The title slide, the first slide with code, a figure, an equation, a box."""
    slides = survey["slides"]
    picks = [0]
    for test in (
        lambda s: s["figures"],
        lambda s: s["equations"],
        lambda s: "(continued)" in s["heading"],
        lambda s: s["n"] == len(slides),
    ):
        hit = next((s["n"] - 1 for s in slides if test(s)), None)
        if hit is not None and hit not in picks:
            picks.append(hit)
    return picks


def visit_deck(chromium, server, deck, scheme: str) -> DeckVisit:
    """Everything the deck tests need from one page load."""
    visit = open_deck(chromium, server, deck, scheme)
    page = visit.page
    page.wait_for_load_state("load")
    visit.mathjax_done = page.evaluate("document.documentElement.dataset.mathjax") == (
        "done"
    )
    visit.math_count = page.locator(".reveal .slides mjx-container").count()
    visit.raw_tex = page.evaluate(RAW_TEX_JS, ".reveal .slides")
    if scheme == "http":
        visit.survey = page.evaluate(
            SURVEY_JS, {"minBody": MIN_BODY, "minCode": MIN_CODE}
        )
        visit.walk = walk_with_arrow(page)
        visit.space_advances = space_advances(page)
        visit.axe = run_axe(page, axe_sample(visit.survey))
    else:
        visit.axe = run_axe(page, [0])
    return visit


#: Every chapter's deck, then the seed lecture's (book/lecture.yml).
DECKS = [*toc_decks(), slides.LectureDeck()]
IDS = [deck.name for deck in DECKS]


@pytest.fixture(scope="module", params=DECKS, ids=IDS)
def deck_visit(request, chromium, server):
    """The deck (over http) loaded once and measured; pytest groups tests by deck."""
    visit = visit_deck(chromium, server, request.param, "http")
    yield visit
    visit.page.context.close()


@pytest.fixture(scope="module", params=DECKS, ids=IDS)
def file_visit(request, chromium, server):
    """The deck opened from file://, loaded once."""
    visit = visit_deck(chromium, server, request.param, "file")
    yield visit
    visit.page.context.close()


class _Numbers(HTMLParser):
    """Equation and figure numbers of a built chapter page, by label."""

    def __init__(self):
        super().__init__()
        self.equations: dict[str, str] = {}
        self.figures: dict[str, str] = {}
        self._eq: str | None = None
        self._fig: list[str] = []
        self._in_eqno = self._in_fignum = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        ident, cls = a.get("id") or "", (a.get("class") or "").split()
        if ident.startswith("equation-"):
            self._eq = ident.removeprefix("equation-")
        if tag == "span" and "eqno" in cls and self._eq:
            self._in_eqno = True
            self.equations[self._eq] = ""
        if tag == "figure" or (tag == "div" and "figure" in cls):
            self._fig.append(ident)
        if tag == "span" and "caption-number" in cls and self._fig:
            self._in_fignum = True
            self.figures[self._fig[-1]] = ""

    def handle_endtag(self, tag):
        if tag == "span" and self._in_eqno:
            self._in_eqno, self._eq = False, None
        if tag == "span" and self._in_fignum:
            self._in_fignum = False
        if tag in {"figure"} and self._fig:
            self._fig.pop()

    def handle_data(self, data):
        if self._in_eqno:
            self.equations[self._eq] += data.strip()
        if self._in_fignum and self._fig:
            self.figures[self._fig[-1]] += data


def book_numbers(deck) -> tuple[dict[str, str], dict[str, str]]:
    """(equations {label: "(5.1)"}, figures {label: "5.1"}) of the chapter page."""
    parser = _Numbers()
    parser.feed((HTML / deck.page).read_text(encoding="utf-8"))
    equations = {}
    for label, text in parser.equations.items():  # "(5.1)" and the "#" permalink
        match = re.search(r"\([^()]*\)", text)
        equations[label] = match.group(0) if match else text
    figures = {}
    for label, text in parser.figures.items():
        match = re.search(r"(\d+(?:\.\d+)*)", text)
        figures[label] = match.group(1) if match else ""
    return equations, figures


def report_missing_figure_text(deck, survey: dict) -> list[str]:
    """Figures on slides without a caption or alt text (warned, listed)."""
    missing = []
    for slide in survey["slides"]:
        for figure in slide["figures"]:
            alt = figure["alt"]
            if not figure["caption"] or not alt or alt.startswith("No description"):
                missing.append(f"slide {slide['n']}")
    if missing:
        warnings.warn(
            f"{deck.name}: {len(missing)} figures without caption/alt"
            f" (mystnb metadata, contract 2): {', '.join(missing)}",
            stacklevel=2,
        )
    return missing
