// rlnotes: make every slide fit the 1280x720 slide at hall size, before
// reveal.js starts (so reveal counts, numbers and prints the final slides).
//
// Text is never made smaller than its minimum (body 28 px, code 22 px, set
// in rlnotes.css). Instead a slide whose content is taller than the slide is
// split at the last block that fits (paragraph, list item, equation, code
// block, output, table row, or a line of a long code listing); the rest goes
// on a new slide headed "<heading> (continued)" (contract 5). Figures are
// scaled to the space left under the heading (never below MIN_FIGURE px
// unless they have a slide of their own). Each part carries the slide's
// speaker notes (the later ones marked as continued). Layout is measured
// unscaled, with every slide shown in turn.
//
// The cut is a function of the content only, the same on every load, over
// http or file:// and in the ?print-pdf view (so a handout has the slides
// the lecturer shows): it runs once everything that sizes the layout is in
// (rlnotesSettle: the page loaded, every web font loaded, every image
// decoded), in the slide's own 1280 px coordinates whatever the window, and
// compares whole pixels.

// Every font face the page declares, loaded (not only those some layout has
// asked for so far: headings and captions are in the theme's Source Sans
// Pro, and a slide measured while its face is still loading would be cut
// with the fallback font's metrics).
function rlnotesFontsLoaded() {
  var faces = [];
  document.fonts.forEach(function (face) {
    faces.push(face.load().catch(function () { return null; }));
  });
  return Promise.all(faces).then(function () { return document.fonts.ready; });
}

// Resolves when the page has loaded, its fonts are loaded and every image
// on the slides is decoded (its intrinsic size known).
function rlnotesSettle() {
  var loaded = document.readyState === "complete" ? Promise.resolve() :
    new Promise(function (resolve) { window.addEventListener("load", resolve, { once: true }); });
  return loaded.then(rlnotesFontsLoaded).then(function () {
    var images = document.querySelectorAll(".reveal .slides img");
    return Promise.all(Array.prototype.map.call(images, function (img) {
      return img.decode ? img.decode().catch(function () { return null; }) : null;
    }));
  });
}

function rlnotesFit(width, height) {
  var BOTTOM = 60;            // controls, slide number and deck links
  var LIMIT = height - BOTTOM;
  var MIN_FIGURE = 300;       // a smaller figure gets a slide of its own
  var BOOK_COLUMN = 720;      // px: the book's column (plotting.check_text_size
                              // keeps figure text >= 9 px at this width)
  var MIN_MATH = 22 / 28;     // smallest scale of a too-wide display equation
  var MIN_LINES = 4;          // never leave fewer code lines on a slide
  var FIGURE = ".jp-OutputArea-output img, .jp-RenderedSVG > svg";
  var root = document.documentElement;
  var slides = document.querySelector(".reveal .slides");
  if (!slides) { return; }
  root.classList.add("rlnotes-measuring");
  slides.style.width = width + "px";
  var sections = Array.prototype.slice.call(slides.querySelectorAll(":scope > section"));
  var splits = 0;
  var unfit = [];  // why a slide could not be made to fit (read by the tests)

  // Offsets from the slide's top in whole CSS px (tops rounded down,
  // bottoms up), so that sub-pixel layout never decides a cut.
  function top(el, sec) {
    return Math.floor(el.getBoundingClientRect().top - sec.getBoundingClientRect().top);
  }
  function bottom(el, sec) {
    return Math.ceil(el.getBoundingClientRect().bottom - sec.getBoundingClientRect().top);
  }
  function contentBottom(sec) {
    var last = 0;
    for (var i = 0; i < sec.children.length; i++) {
      var child = sec.children[i];
      if (child.matches("aside.notes")) { continue; }
      last = Math.max(last, bottom(child, sec));
    }
    return last;
  }
  // Blocks a slide may be split before, in document order.
  function blocks(sec) {
    var out = [];
    var cells = [];
    Array.prototype.forEach.call(sec.children, function (child) {
      if (child.matches(".jp-Cell, figure")) { cells.push(child); return; }
      if (child.matches("aside.notes")) { return; }
      // a fragment (or a continued one) holds cells
      Array.prototype.forEach.call(child.children, function (c) {
        if (c.matches(".jp-Cell, figure")) { cells.push(c); }
      });
    });
    cells.forEach(function (cell) {
      if (cell.matches("figure")) {
        // a figure cell splits like a code cell: its code, then its outputs
        // (the caption goes with the last of them)
        cell = cell.querySelector(".jp-Cell");
        if (!cell) { return; }
      }
      var md = cell.querySelector(".jp-RenderedMarkdown");
      if (cell.classList.contains("jp-MarkdownCell") && md) {
        Array.prototype.forEach.call(md.children, function (el) {
          if (el.matches("ul, ol") && el.children.length > 1) {
            Array.prototype.forEach.call(el.children, function (li) { out.push(li); });
          } else {
            out.push(el);
          }
        });
        return;
      }
      var input = cell.querySelector(".jp-Cell-inputWrapper");
      if (input) { out.push(input); }
      cell.querySelectorAll(".jp-OutputArea-child").forEach(function (o) { out.push(o); });
    });
    return out;
  }
  function isHeading(el) {
    return el.matches("h1, h2, h3");
  }
  function headingOf(sec) {
    return sec.querySelector("h1, h2, h3");
  }
  // Move `node` and everything after it (within `sec`) into a new section.
  function splitFrom(sec, node) {
    var notes = Array.prototype.slice.call(sec.querySelectorAll(":scope > aside.notes"));
    notes.forEach(function (n) { n.remove(); });
    var rest = sec.cloneNode(false);
    rest.removeAttribute("id");
    rest.classList.remove("rlnotes-measure-current");
    var moved = node;
    var cur = node;
    while (cur !== sec) {
      var parent = cur.parentNode;
      var target = parent === sec ? rest : parent.cloneNode(false);
      if (target !== rest && parent.id) {
        // one element per id: a figure's id goes with its image and caption
        // (moved on), anything else keeps it where it starts
        if (parent.tagName === "FIGURE") { parent.removeAttribute("id"); }
        else { target.removeAttribute("id"); }
      }
      var after = [];
      for (var s = cur.nextSibling; s; s = s.nextSibling) { after.push(s); }
      target.appendChild(moved);
      after.forEach(function (x) { target.appendChild(x); });
      if (target.tagName === "OL" && parent.tagName === "OL") {
        target.start = (parent.start || 1) + parent.children.length;
      }
      if (target.tagName === "TABLE" && parent.tHead && !target.tHead) {
        target.insertBefore(parent.tHead.cloneNode(true), target.firstChild);
      }
      moved = target;
      cur = parent;
    }
    notes.forEach(function (n) {
      sec.appendChild(n);
      // the continuation carries the same notes, marked as continued, so the
      // speaker view and the notes handout have them on every part
      var copy = n.cloneNode(true);
      copy.removeAttribute("id");
      if (!copy.classList.contains("rlnotes-notes-continued")) {
        copy.classList.add("rlnotes-notes-continued");
        var mark = document.createElement("p");
        mark.className = "rlnotes-notes-mark";
        mark.textContent = "(continued from the previous slide)";
        copy.insertBefore(mark, copy.firstChild);
      }
      rest.appendChild(copy);
    });
    sec.after(rest);
    var heading = headingOf(sec);
    if (heading) {
      var cell = document.createElement("div");
      cell.className = "jp-Cell jp-MarkdownCell jp-Notebook-cell rlnotes-continued";
      var md = document.createElement("div");
      md.className = "jp-RenderedHTMLCommon jp-RenderedMarkdown jp-MarkdownOutput";
      var h = heading.cloneNode(true);
      h.removeAttribute("id");
      h.querySelectorAll("[id]").forEach(function (e) { e.removeAttribute("id"); });
      h.querySelectorAll("a.anchor-link").forEach(function (e) { e.remove(); });
      var suffix = " (continued)";
      if (!(h.textContent.trim().endsWith("(continued)"))) {
        h.appendChild(document.createTextNode(suffix));
      }
      if (h.tagName === "H1") {
        var h2 = document.createElement("h2");
        while (h.firstChild) { h2.appendChild(h.firstChild); }
        h = h2;
      }
      md.appendChild(h);
      cell.appendChild(md);
      rest.insertBefore(cell, rest.firstChild);
    }
    // A continuation starts with its content shown, not behind a fragment.
    var first = rest.children[1];
    if (first && first.classList.contains("fragment")) {
      first.classList.remove("fragment");
      first.classList.add("rlnotes-was-fragment");
    }
    splits += 1;
    return rest;
  }
  // Split a long code listing between lines so that its first part fits.
  function splitPre(sec, pre) {
    var style = getComputedStyle(pre);
    var line = parseFloat(style.lineHeight) || parseFloat(style.fontSize) * 1.3;
    var room = LIMIT - top(pre, sec) - parseFloat(style.paddingTop) - parseFloat(style.paddingBottom) - 4;
    var lines = Math.floor(room / line);
    if (lines < MIN_LINES) { unfit.push("code block too low: " + lines + " lines"); return null; }
    var walker = document.createTreeWalker(pre, NodeFilter.SHOW_TEXT);
    var seen = 0;
    for (var t = walker.nextNode(); t; t = walker.nextNode()) {
      var at = -1;
      while ((at = t.data.indexOf("\n", at + 1)) >= 0) {
        seen += 1;
        if (seen === lines) {
          if (at + 1 >= t.data.length) {
            // the break is the end of this text node: split before the next one
            var next = t.nextSibling || t.parentNode.nextSibling;
            if (!next) { unfit.push("no node after line " + lines); return null; }
            return splitFrom(sec, next);
          }
          return splitFrom(sec, t.splitText(at + 1));
        }
      }
    }
    unfit.push("code block has fewer than " + lines + " lines"); return null;
  }
  // What must stay on the slide under a figure's image: the rest of its
  // figure (later outputs of the cell and the caption), or of its output.
  function ownBelow(img, sec) {
    var end = img.closest("figure") || img.closest(".jp-OutputArea-child") || img;
    return Math.max(0, bottom(end, sec) - bottom(img, sec));
  }
  // The height an image has in the book's column: its own, or less when it is
  // wider than the column. A slide shows it at least that tall when it can (on
  // a slide of its own if need be), so no figure text is smaller on a slide than
  // in the book; and never under MIN_FIGURE.
  function need(img) {
    var box = img.viewBox && img.viewBox.baseVal;
    var w = img.naturalWidth || (box && box.width) || 0;
    var h = img.naturalHeight || (box && box.height) || 0;
    if (!w || !h) { return MIN_FIGURE; }
    return Math.max(MIN_FIGURE, Math.floor(h * Math.min(1, BOOK_COLUMN / w)));
  }
  // The height an image gets when only its own figure stays under it.
  function figureRoom(img, sec) {
    return LIMIT - top(img, sec) - ownBelow(img, sec) - 8;
  }
  // Scale each figure into the room left under what precedes it: with all
  // that follows it on the slide if that leaves it its book height (need), else
  // with its own caption only (what follows then moves to a continuation slide).
  function sizeFigures(sec) {
    var images = sec.querySelectorAll(FIGURE);
    images.forEach(function (img) {
      img.style.height = "";
      img.style.maxHeight = "";
    });
    images.forEach(function (img) {
      var below = Math.max(0, contentBottom(sec) - bottom(img, sec));
      var room = LIMIT - top(img, sec) - below - 8;
      if (room < need(img)) { room = figureRoom(img, sec); }
      room = Math.max(room, 120);
      img.style.height = Math.floor(room) + "px";
      img.style.maxHeight = Math.floor(room) + "px";
    });
  }
  // A display equation wider than the slide is set smaller, down to
  // MIN_MATH of the body size (22 px, the code minimum), never below.
  // Inline math that runs past the slide's right edge (a long update rule
  // in a list item) likewise.
  function narrowEquations(sec) {
    sec.querySelectorAll("mjx-container[display='true']").forEach(function (mjx) {
      var room = sec.clientWidth - 48;
      var wide = mjx.scrollWidth;
      if (wide <= room) { return; }
      var factor = Math.max(MIN_MATH, room / wide);
      mjx.style.fontSize = (Math.floor(factor * 1000) / 10) + "%";
      if (factor === MIN_MATH) { unfit.push("equation " + wide + " px wide"); }
    });
    var edge = sec.getBoundingClientRect().right - parseFloat(getComputedStyle(sec).paddingRight);
    sec.querySelectorAll("mjx-container:not([display='true'])").forEach(function (mjx) {
      if (mjx.parentElement.closest("mjx-container")) { return; }
      var r = mjx.getBoundingClientRect();
      if (r.right <= edge + 1 || r.width === 0) { return; }
      var factor = Math.max(MIN_MATH, (edge - r.left - 2) / r.width);
      mjx.style.fontSize = (Math.floor(factor * 1000) / 10) + "%";
      if (factor === MIN_MATH) { unfit.push("inline math " + Math.round(r.width) + " px wide"); }
    });
  }
  function fit(sec) {
    narrowEquations(sec);
    sizeFigures(sec);
    var list = blocks(sec);
    var firstContent = list.findIndex(function (b) { return !isHeading(b); });
    for (var k = 0; k < list.length; k++) {
      var block = list[k];
      var img = block.matches(FIGURE) ? block : block.querySelector(FIGURE);
      if (img) {
        // a figure that would be shorter than in the book (with its caption
        // under it) starts a new slide
        if (figureRoom(img, sec) >= need(img) || k <= firstContent) { continue; }
      } else if (bottom(block, sec) <= LIMIT) {
        continue;
      }
      if (k > firstContent) {
        return splitFrom(sec, block);
      }
      // the first block itself is too tall: split inside it
      var pre = block.matches("pre") ? block : block.querySelector("pre");
      if (pre) { return splitPre(sec, pre); }
      var rows = block.querySelectorAll("tbody > tr");
      for (var r = 1; r < rows.length; r++) {
        if (bottom(rows[r], sec) > LIMIT) { return splitFrom(sec, rows[r]); }
      }
      unfit.push("cannot split " + block.tagName.toLowerCase() + " " + (block.className || ""));
      return null;
    }
    return null;
  }
  for (var i = 0; i < sections.length; i++) {
    var sec = sections[i];
    if (sec.querySelector(".rlnotes-title-slide")) { continue; }
    sec.classList.add("rlnotes-measure-current");
    var rest = fit(sec);
    sec.classList.remove("rlnotes-measure-current");
    if (rest) { sections.splice(i + 1, 0, rest); }
    if (unfit.length && !unfit[unfit.length - 1].startsWith("slide")) {
      unfit[unfit.length - 1] = "slide " + (i + 1) + ": " + unfit[unfit.length - 1];
    }
  }
  slides.style.width = "";
  root.classList.remove("rlnotes-measuring");
  window.rlnotesSplits = splits;
  window.rlnotesUnfit = unfit;
  root.setAttribute("data-rlnotes-fit", "done");
}

// The notes handout (?print-pdf&showNotes=separate-page): reveal prints each
// slide's notes after it, as a block as tall as its text and with a page
// break after it, the last one too. Make every notes page exactly one PDF
// page (as tall as a slide's page; long notes set smaller, down to 16 px) so
// the handout has one page per slide plus one per slide with notes, and no
// blank page at the end. Runs on reveal's "pdf-ready", before printing.
function rlnotesFitNotesPages() {
  var slides = document.querySelector(".reveal .slides");
  var page = slides && slides.querySelector(":scope > .pdf-page");
  if (!page) { return; }
  var height = page.getBoundingClientRect().height;
  var notes = slides.querySelectorAll(":scope > .speaker-notes-pdf[data-layout='separate-page']");
  notes.forEach(function (el) {
    el.style.boxSizing = "border-box";
    el.style.height = height + "px";
    el.style.overflow = "hidden";
    var size = parseFloat(getComputedStyle(el).fontSize);
    while (el.scrollHeight > el.clientHeight + 1 && size > 16) {
      size -= 1;
      el.style.fontSize = size + "px";
    }
  });
  var last = slides.lastElementChild;
  if (last) { last.style.pageBreakAfter = "avoid"; last.style.breakAfter = "avoid"; }
}
