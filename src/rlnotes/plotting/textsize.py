"""Figure text size: the smallest text a figure draws, in CSS pixels."""

from __future__ import annotations

import matplotlib as mpl
from matplotlib.backends.backend_agg import RendererAgg

from .. import _checks

# -- Figure text size ------------------------------------------------------------------

#: CSS pixels per inch (and 72 points per inch): how browsers size an SVG given in pt.
CSS_PX_PER_INCH = 96.0


class _TextRecorder(RendererAgg):
    """An Agg renderer that records the size of every text it is asked to draw."""

    def __init__(self, width: int, height: int, dpi: float):
        super().__init__(width, height, dpi)
        self.texts: list[tuple[float, str]] = []

    def draw_text(self, gc, x, y, s, prop, angle, ismath=False, mtext=None):
        if s.strip():
            self.texts.append((prop.get_size_in_points(), s))

    def draw_tex(self, gc, x, y, s, prop, angle, *, mtext=None):
        self.draw_text(gc, x, y, s, prop, angle, mtext=mtext)


def text_sizes(
    fig, width_px: float = 720.0, *, upscale: bool = False
) -> list[tuple[float, str]]:
    """``(css_px, text)`` of every text a figure draws, smallest first.

    The notebooks show a figure as SVG cropped to its tight bounding box (the
    inline backend's ``bbox_inches="tight"``, padded by ``savefig.pad_inches``),
    ``width_in * 96`` CSS px wide; a page narrower than that scales it down to
    ``width_px`` (CSS ``max-width: 100%``), never up unless ``upscale`` (a slide
    that stretches figures). A font of ``pt`` points then renders at
    ``pt * 96 / 72 * scale`` CSS px.
    """
    width_px = _checks.positive_real("width_px", width_px)
    dpi = fig.dpi
    width, height = fig.get_size_inches()
    renderer = _TextRecorder(int(width * dpi), int(height * dpi), dpi)
    fig.draw(renderer)
    bbox = fig.get_tightbbox(renderer)
    natural = (bbox.width + 2 * mpl.rcParams["savefig.pad_inches"]) * CSS_PX_PER_INCH
    scale = width_px / natural
    if not upscale:
        scale = min(scale, 1.0)
    px = CSS_PX_PER_INCH / 72.0 * scale
    return sorted((size * px, text) for size, text in renderer.texts)


def check_text_size(
    fig, width_px: float = 720.0, min_px: float = 9.0, *, upscale: bool = False
) -> float:
    """The smallest text of ``fig`` in CSS px at ``width_px``; raise below ``min_px``.

    Use it on every figure of the book (column about 720 px) and the decks:
    ``check_text_size(fig)`` raises ``ValueError`` naming the texts that would
    render smaller than ``min_px``, e.g. the digits of a figure too wide for the
    column. See :func:`text_sizes` for how the size is computed.
    """
    sizes = text_sizes(fig, width_px, upscale=upscale)
    if not sizes:
        raise ValueError("the figure draws no text")
    small = [(round(px, 1), text) for px, text in sizes if px < min_px]
    if small:
        shown = ", ".join(f"{text!r} {px} px" for px, text in small[:8])
        more = f" and {len(small) - 8} more" if len(small) > 8 else ""
        raise ValueError(
            f"{len(small)} texts render below {min_px} px at {width_px:g} px wide: "
            f"{shown}{more}"
        )
    return sizes[0][0]
