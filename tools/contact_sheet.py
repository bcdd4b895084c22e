"""A contact sheet per deck: every slide, as presented, on one PNG.

``python -m tools.contact_sheet [DECK ...]`` opens each built deck
(default: all of ``_build/html/slides/*.slides.html``) in headless Chromium
over ``file://``, shows every slide with all its fragments, and writes a grid
of thumbnails to ``_build/screenshots/NAME-contact.png``: the quick way to
look at a whole lecture at once.
"""

from __future__ import annotations

import argparse
import io
from pathlib import Path

from tools import browser, slides

OUT = slides.ROOT / "_build" / "screenshots"
THUMB = (427, 240)
COLUMNS = 6


def sheet(page, name: str, out_dir: Path = OUT) -> Path:
    """Every slide of the deck loaded in ``page`` (fragments shown), as one PNG.

    Written to ``out_dir/NAME-contact.png``; the deck is left on its first slide.
    """
    from PIL import Image, ImageDraw

    page.wait_for_function("window.Reveal && Reveal.isReady && Reveal.isReady()")
    page.evaluate("Reveal.configure({transition: 'none'})")
    total = page.evaluate("Reveal.getTotalSlides()")
    shots = []
    for i in range(total):
        page.evaluate(
            f"(() => {{ const s = Reveal.getSlides()[{i}];"
            " const k = Reveal.getIndices(s); Reveal.slide(k.h, k.v, 1e6); })()"
        )
        page.evaluate(
            "new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))"
        )
        page.wait_for_timeout(150)  # fragments fade in (a CSS transition)
        png = page.screenshot()
        shots.append(Image.open(io.BytesIO(png)).convert("RGB").resize(THUMB))
    page.evaluate("Reveal.slide(0, 0, 0)")
    rows = -(-len(shots) // COLUMNS)
    size = (COLUMNS * (THUMB[0] + 8) + 8, rows * (THUMB[1] + 28) + 8)
    grid = Image.new("RGB", size, "#888")
    draw = ImageDraw.Draw(grid)
    for k, shot in enumerate(shots):
        x = 8 + (k % COLUMNS) * (THUMB[0] + 8)
        y = 8 + (k // COLUMNS) * (THUMB[1] + 28)
        grid.paste(shot, (x, y + 20))
        draw.text((x, y + 4), f"{k + 1}", fill="#fff")
    out_dir.mkdir(parents=True, exist_ok=True)
    target = out_dir / f"{name}-contact.png"
    grid.save(target)
    return target


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("decks", nargs="*", type=Path)
    args = parser.parse_args(argv)
    code = browser.unavailable("contact-sheet", "no contact sheets")
    if code is not None:
        return code
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        chromium = browser.launch(p)
        page = chromium.new_page(
            viewport={"width": slides.SLIDE_WIDTH, "height": slides.SLIDE_HEIGHT}
        )
        for deck in args.decks or slides.built_decks():
            page.goto(deck.resolve().as_uri())
            name = deck.name.removesuffix(".slides.html")
            print(f"contact sheet: {sheet(page, name)}")
        chromium.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
