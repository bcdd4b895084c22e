// For every slide of a reveal.js deck: show it, then list the elements whose
// box leaves the slide box (".reveal .slides", scaled like the slides).
// Returns [{slide, h, v, title, what, right, bottom}] (empty when all fit).
async (tolerance) => {
  Reveal.configure({ transition: "none", backgroundTransition: "none" });
  const box = document.querySelector(".reveal .slides").getBoundingClientRect();
  const problems = [];
  const slides = Reveal.getSlides();
  for (let n = 0; n < slides.length; n++) {
    const slide = slides[n];
    const idx = Reveal.getIndices(slide);
    Reveal.slide(idx.h, idx.v, Number.MAX_SAFE_INTEGER);
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    for (const el of slide.querySelectorAll("*")) {
      // Notes are never shown on the slide; MathJax's inner glyph boxes include
      // invisible measuring helpers, so a formula is judged by its container.
      if (el.closest("aside.notes")) continue;
      if (el.tagName !== "MJX-CONTAINER" && el.closest("mjx-container")) continue;
      const r = el.getBoundingClientRect();
      if (r.width === 0 && r.height === 0) continue;
      const right = r.right - box.right, bottom = r.bottom - box.bottom;
      const left = box.left - r.left, top = box.top - r.top;
      if (right > tolerance || bottom > tolerance || left > tolerance || top > tolerance) {
        const heading = slide.querySelector("h1, h2, h3");
        problems.push({
          slide: n + 1, h: idx.h, v: idx.v,
          title: heading ? heading.textContent.replace("¶", "").trim() : "",
          what: el.tagName.toLowerCase() + (el.className && el.className.baseVal === undefined ? "." + String(el.className).split(" ").join(".") : ""),
          right: Math.round(right), bottom: Math.round(bottom),
        });
        break;
      }
    }
  }
  Reveal.slide(0, 0, 0);
  return problems;
}
