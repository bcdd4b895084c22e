// Text a reader can see under `root` that still looks like TeX source.
// Code is skipped (it may show TeX on purpose, e.g. matplotlib labels), and
// so are speaker notes (typeset in the speaker view) and MathJax's output.
(root) => {
  const pattern =
    /\$\$|\\begin\{|\\end\{|\\\(|\\\)|\\\[|\\\]|\\(frac|mathcal|mathbb|sum|gamma|pi)\b/;
  const skip =
    "pre, code, script, style, textarea, mjx-container, .highlight, aside.notes";
  const found = [];
  const walker = document.createTreeWalker(
    document.querySelector(root) || document.body, NodeFilter.SHOW_TEXT);
  while (walker.nextNode()) {
    const node = walker.currentNode;
    const parent = node.parentElement;
    if (!parent || parent.closest(skip)) continue;
    if (pattern.test(node.textContent)) {
      found.push(node.textContent.trim().slice(0, 80));
    }
  }
  return found;
}
