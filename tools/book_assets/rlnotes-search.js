// Search previews that work from file:// and show typeset math (search page only).
//
// Sphinx's searchtools fetches each result's HTML page to quote a preview.
// From file:// Chromium refuses that fetch (console errors, no previews), and
// the quoted text is the page source, so math shows as raw TeX "\(T = \infty\)".
// The build writes the prose of every page (sections kept, math as \(...\))
// to rlnotes-search-text.js (window.RLNOTES_SEARCH_TEXT = {docname: html});
// here the fetch of a book page is answered from it, a preview cut inside a
// formula is trimmed to whole formulas, and MathJax typesets what remains.
(() => {
  "use strict";
  const pages = window.RLNOTES_SEARCH_TEXT;
  if (!pages || typeof DOCUMENTATION_OPTIONS === "undefined") return;
  DOCUMENTATION_OPTIONS.SHOW_SEARCH_SUMMARY = true;

  const suffix = DOCUMENTATION_OPTIONS.FILE_SUFFIX || ".html";
  const root = new URL(document.documentElement.dataset.content_root || "./",
    document.baseURI).href;
  const docnameOf = (url) => {
    const href = new URL(url, document.baseURI).href.split("#")[0].split("?")[0];
    if (!href.startsWith(root) || !href.endsWith(suffix)) return null;
    return decodeURI(href.slice(root.length, href.length - suffix.length));
  };

  const realFetch = window.fetch.bind(window);
  window.fetch = (input, init) => {
    const docname = docnameOf(typeof input === "string" ? input : input.url);
    if (docname !== null && Object.hasOwn(pages, docname)) {
      const body = `<div role="main">${pages[docname]}</div>`;
      return Promise.resolve(new Response(body, {
        status: 200, headers: { "Content-Type": "text/html; charset=utf-8" },
      }));
    }
    return realFetch(input, init);
  };

  // A preview is 240 characters cut anywhere: keep whole formulas only.
  const wholeFormulas = (text) => {
    const open = text.indexOf("\\("), close = text.indexOf("\\)");
    if (close >= 0 && (open < 0 || close < open)) text = "..." + text.slice(close + 2);
    const lastOpen = text.lastIndexOf("\\("), lastClose = text.lastIndexOf("\\)");
    if (lastOpen > lastClose) text = text.slice(0, lastOpen) + "...";
    return text;
  };

  // Result titles are section titles, which may hold math too ("2.6. Why not
  // both \(T = \infty\) ..."): typeset each result once it is listed.
  const typeset = (nodes) => {
    if (!(window.MathJax && MathJax.startup && MathJax.startup.promise)) return;
    MathJax.startup.promise.then(() => MathJax.typesetPromise(nodes)).catch(() => {});
  };
  const results = document.getElementById("search-results");
  if (results && window.MutationObserver) {
    new MutationObserver(() => {
      const fresh = [...results.querySelectorAll("li > a:not([data-rlnotes-typeset])")];
      fresh.forEach((a) => a.setAttribute("data-rlnotes-typeset", ""));
      if (fresh.some((a) => a.textContent.includes("\\("))) typeset(fresh);
    }).observe(results, { childList: true, subtree: true });
  }

  const makeSummary = Search.makeSearchSummary;
  Search.makeSearchSummary = (htmlText, keywords, anchor) => {
    const summary = makeSummary(htmlText, keywords, anchor);
    if (!summary) return summary;
    summary.textContent = wholeFormulas(summary.textContent.replace(/\s+/g, " "));
    if (summary.textContent.includes("\\(")) {
      summary.classList.add("rlnotes-math-pending");
      // after searchtools has added it to the page and highlighted the terms
      setTimeout(() => {
        const done = () => summary.classList.remove("rlnotes-math-pending");
        if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
          MathJax.startup.promise
            .then(() => MathJax.typesetPromise([summary]))
            .then(done, done);
        }
      }, 0);
    }
    return summary;
  };
})();
