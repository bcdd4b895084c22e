"""In-page checks shared by the book and deck tests (run through Playwright)."""

from __future__ import annotations

from pathlib import Path

OVERFLOW_JS = (Path(__file__).parent / "overflow.js").read_text(encoding="utf-8")

#: Wait until MathJax 3, if the page loads it, has typeset everything.
WAIT_FOR_MATH = """async () => {
  if (!(window.MathJax && MathJax.startup && MathJax.startup.promise)) return false;
  await MathJax.startup.promise;
  return true;
}"""

#: Visible text that still looks like TeX source (see raw_tex.js).
RAW_TEX_JS = (Path(__file__).parent / "raw_tex.js").read_text(encoding="utf-8")

#: Number of math elements the page asks MathJax to typeset, and done.
MATH_COUNTS_JS = """() => ({
  math: document.querySelectorAll("div.math, span.math").length,
  typeset: document.querySelectorAll("mjx-container").length,
})"""
