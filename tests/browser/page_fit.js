// What does not fit on a book page at the current viewport width.
// Returns {page, wider: [...], equations: [...]}:
//  - page: how far the whole page scrolls sideways (0 when it fits);
//  - wider: the outermost elements of the article that stick out of it
//    (not inside a box of their own that scrolls), with where they are;
//  - equations: every display equation with how much of it is out of view
//    ("hidden" px, then it must scroll with a visible cue), and whether its
//    visible part overlaps its number.
(tolerance) => {
  const article = document.querySelector("article.bd-article") || document.body;
  const box = article.getBoundingClientRect();
  const scrolls = (el) => ["auto", "scroll", "hidden", "clip"].includes(getComputedStyle(el).overflowX);
  const describe = (el) => {
    const cls = el.getAttribute("class");
    const where = el.closest("[id]");
    return {
      what: el.tagName.toLowerCase() + (cls ? "." + cls.trim().split(/\s+/).join(".") : ""),
      near: where ? "#" + where.id : "",
      text: (el.textContent || "").replace(/\s+/g, " ").trim().slice(0, 60),
    };
  };
  const wider = [];
  const flagged = new Set();
  for (const el of article.querySelectorAll("*")) {
    if (el.tagName !== "MJX-CONTAINER" && el.closest("mjx-container")) continue;
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.height === 0) continue;
    let inside = false;
    for (let a = el.parentElement; a && a !== article; a = a.parentElement) {
      if (flagged.has(a) || scrolls(a)) { inside = true; break; }
    }
    if (inside) continue;
    const right = r.right - box.right, left = box.left - r.left;
    if (right > tolerance || left > tolerance) {
      flagged.add(el);
      wider.push({ ...describe(el), by: Math.round(Math.max(right, left)) });
    }
  }
  const equations = [];
  for (const div of article.querySelectorAll("div.math")) {
    const mjx = div.querySelector(":scope > mjx-container");
    const eqno = div.querySelector(":scope > span.eqno");
    const item = { id: div.id, eqno: eqno ? eqno.textContent.trim() : "", typeset: !!mjx };
    if (mjx) {
      const style = getComputedStyle(mjx);
      item.hidden = mjx.scrollWidth - mjx.clientWidth;
      item.scrolls = ["auto", "scroll"].includes(style.overflowX);
      item.cue = /gradient/.test(style.backgroundImage);
      const math = mjx.querySelector("mjx-math");
      if (eqno && math) {
        const m = math.getBoundingClientRect(), c = mjx.getBoundingClientRect();
        const seen = { left: Math.max(m.left, c.left), right: Math.min(m.right, c.right),
          top: Math.max(m.top, c.top), bottom: Math.min(m.bottom, c.bottom) };
        const n = eqno.getBoundingClientRect();
        item.overlap = seen.right > n.left + 0.5 && n.right > seen.left + 0.5 &&
          seen.bottom > n.top + 0.5 && n.bottom > seen.top + 0.5;
      }
    }
    equations.push(item);
  }
  const page = document.documentElement.scrollWidth - window.innerWidth;
  return { page, wider, equations };
}
