"""Check (or fix) that the book writes each symbol with its one MathJax macro.

The macros are defined once, in ``_config.yml``
(``sphinx.config.mathjax3_config.tex.macros``); the book and, through
``tools/slides.py``, the decks read them from there. This script finds the
spelled-out forms of those symbols (``\\mathbb{E}`` for ``\\E``, ``V_\\pi`` for
``\\Vpi``, ``\\lVert x \\rVert_\\infty`` for ``\\supnorm{x}``, ...) and, with
``--fix``, replaces them by the macro. Each macro expands to exactly the form it
replaces, so the rendered page does not change.

Only math is touched: ``$...$``, ``$$...$$``, ```` ```{math} ```` fences and
amsmath environments (``\\begin{align}`` ...) in markdown cells of notebooks
and in markdown pages. Code cells, outputs (matplotlib's mathtext does not know
MathJax macros), code fences and inline code are left alone.

Usage::

    python -m tools.macros --check book/*.ipynb book/*.md   # exit 1 if any
    python -m tools.macros --fix book/*.ipynb book/*.md     # rewrite in place
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "_config.yml"

# A spelled-out form is not rewritten right after one of these: they take their
# argument unbraced (``\hat V_\pi`` is ``\hat{V}_\pi``, but ``\hat\Vpi`` would
# put the hat over ``V_\pi``), or, for ``\left``/``\big``, a delimiter.
_ARGUMENT_COMMANDS = (
    "hat bar tilde widehat widetilde overline underline vec dot ddot check breve "
    "acute grave mathbf mathrm mathit mathsf mathtt mathcal mathbb boldsymbol bm "
    "sqrt frac dfrac tfrac operatorname text underbrace overbrace left right "
    "middle big Big bigg Bigg bigl bigr Bigl Bigr biggl biggr Biggl Biggr"
).split()
_GUARD = re.compile(r"(?:[_^]|\\(?:" + "|".join(_ARGUMENT_COMMANDS) + r"))\s*$")


def _guarded(math: str, start: int) -> bool:
    """True if the text before ``start`` ends in ``_``, ``^`` or such a command."""
    return _GUARD.search(math, max(0, start - 24), start) is not None


_SUB = r"(?:{tok}|\{{\s*{tok}\s*\}})"
_NOT_LETTER = r"(?![A-Za-z])"


def _sub(base: str, tok: str) -> str:
    return base + "_" + _SUB.format(tok=tok) + _NOT_LETTER


def _font(command: str, letter: str) -> str:
    return rf"\\{command}\s*(?:\{{\s*{letter}\s*\}}|\s{letter}{_NOT_LETTER})"


# Spelled-out forms of each macro, as regexes over math text. Every macro in
# _config.yml has an entry here (tests/test_macros.py checks both ways), and
# the first spelling of each is its expansion in _config.yml.
SPELLINGS: dict[str, list[str]] = {
    "E": [_font("mathbb", "E")],
    "P": [_font("mathbb", "P")],
    "S": [_font("mathcal", "S")],
    "A": [_font("mathcal", "A")],
    "R": [_font("mathcal", "R")],
    "Pcal": [_font("mathcal", "P")],
    "argmax": [
        r"\\operatorname\*\s*\{\s*arg\s*\\,\s*max\s*\}",
        r"\\arg\s*\\max" + _NOT_LETTER,
    ],
    "argmin": [
        r"\\operatorname\*\s*\{\s*arg\s*\\,\s*min\s*\}",
        r"\\arg\s*\\min" + _NOT_LETTER,
    ],
    "Vpi": [_sub("V", r"\\pi")],
    "Qpi": [_sub("Q", r"\\pi")],
    "Vstar": [_sub("V", r"\*")],
    "Qstar": [_sub("Q", r"\*")],
    "pistar": [_sub(r"\\pi", r"\*")],
}
# One-argument macros, matched by a function (the argument must be balanced).
ARGUMENT_MACROS = ("supnorm",)
_SUPNORM = re.compile(r"\\lVert(?![A-Za-z])")
_SUPNORM_END = re.compile(r"\\rVert_(?:\\infty(?![A-Za-z])|\{\s*\\infty\s*\})")


def config_macros(config: Path = CONFIG) -> dict[str, str | list]:
    """The ``mathjax3_config`` macros of the book's ``_config.yml``."""
    data = yaml.safe_load(config.read_text(encoding="utf-8"))
    return data["sphinx"]["config"]["mathjax3_config"]["tex"]["macros"]


@dataclass(frozen=True)
class Finding:
    """One spelled-out symbol: where it is, what it says, and its macro."""

    where: str
    text: str
    macro: str

    def __str__(self) -> str:
        return (
            f"{self.where}: {self.text!r} spelled out: write \\{self.macro} "
            "(run tools/macros.py --fix)"
        )


# ---------------------------------------------------------------- math spans

_FENCE = re.compile(r"^\s*(`{3,}|~{3,})\s*(.*?)\s*$")
_CODE_DIRECTIVES = {
    "{code}",
    "{code-block}",
    "{code-cell}",
    "{sourcecode}",
    "{literalinclude}",
    "{eval-rst}",
    "{raw}",
}
_MATH_DIRECTIVES = {"{math}"}
_ENVIRONMENTS = (
    "equation align alignat gather multline flalign eqnarray "
    "equation* align* alignat* gather* multline* flalign* eqnarray*"
).split()
_BEGIN = re.compile(
    r"^[ \t]*\\begin\{(" + "|".join(re.escape(e) for e in _ENVIRONMENTS) + r")\}",
    re.M,
)


def math_spans(text: str) -> list[tuple[int, int]]:
    """(start, end) offsets of the math in a MyST markdown text.

    Fenced code (a language, ``{code-block}``, ``{literalinclude}``, ...) is
    skipped; a ``{math}`` fence is math; any other directive fence
    (``{exercise}``, ``{glossary}``, ...) holds markdown and is read as such.
    In markdown, inline code is skipped and ``$$...$$``, ``$...$`` and amsmath
    environments are math.
    """
    spans: list[tuple[int, int]] = []
    stack: list[tuple[str, int, str]] = []  # (fence char, length, kind)
    markdown: list[tuple[int, int]] = []
    pos = 0
    for line in text.splitlines(keepends=True):
        start, pos = pos, pos + len(line)
        kind = stack[-1][2] if stack else "markdown"
        fence = _FENCE.match(line)
        if fence:
            char, length, info = fence.group(1)[0], len(fence.group(1)), fence.group(2)
            if stack and not info and char == stack[-1][0] and length >= stack[-1][1]:
                stack.pop()
                continue
            if kind != "code" and kind != "math":
                directive = info.split()[0] if info else ""
                if directive in _MATH_DIRECTIVES:
                    new = "math"
                elif not directive.startswith("{") or directive in _CODE_DIRECTIVES:
                    new = "code"
                else:
                    new = "markdown"
                stack.append((char, length, new))
                continue
        if kind == "math":
            if not line.lstrip().startswith(":"):  # directive options
                spans.append((start, pos))
        elif kind == "markdown":
            if markdown and markdown[-1][1] == start:
                markdown[-1] = (markdown[-1][0], pos)
            else:
                markdown.append((start, pos))
    for a, b in markdown:
        spans += _inline_math(text, a, b)
    return sorted(spans)


def _inline_math(text: str, a: int, b: int) -> Iterator[tuple[int, int]]:
    i = a
    while i < b:
        c = text[i]
        if c == "\\" and text.startswith("\\$", i):
            i += 2
        elif c == "`":
            run = len(text[i:b]) - len(text[i:b].lstrip("`"))
            close = text.find("`" * run, i + run, b)
            i = b if close < 0 else close + run
        elif c == "$":
            delim = "$$" if text.startswith("$$", i) else "$"
            j = i + len(delim)
            close = _unescaped(text, delim, j, b)
            if close < 0:
                i = j
                continue
            yield (j, close)
            i = close + len(delim)
        elif c == "\\" and (m := _BEGIN.match(text, i, b)) and _line_start(text, i):
            end = text.find(f"\\end{{{m.group(1)}}}", m.end(), b)
            if end < 0:
                i = m.end()
                continue
            yield (i, end)
            i = end
        else:
            i += 1


def _line_start(text: str, i: int) -> bool:
    return text[text.rfind("\n", 0, i) + 1 : i].strip() == ""


def _unescaped(text: str, delim: str, start: int, end: int) -> int:
    while True:
        k = text.find(delim, start, end)
        if k < 0 or text[k - 1] != "\\":
            return k
        start = k + 1


# ---------------------------------------------------------------- rewriting

_COMPILED = [
    (name, re.compile(pattern)) for name, pats in SPELLINGS.items() for pattern in pats
]


def _balanced(s: str) -> bool:
    depth = 0
    for i, c in enumerate(s):
        if c in "{}" and i and s[i - 1] == "\\":
            continue
        depth += {"{": 1, "}": -1}.get(c, 0)
        if depth < 0:
            return False
    return depth == 0


def _matches(math: str) -> list[tuple[int, int, str, str]]:
    """Non-overlapping (start, end, macro, replacement) in a math string."""
    found = []
    for m in _SUPNORM.finditer(math):
        end = _SUPNORM_END.search(math, m.end())
        if end is None:
            continue
        arg = math[m.end() : end.start()]
        guarded = _guarded(math, m.start())
        if _SUPNORM.search(arg) or not _balanced(arg) or guarded:
            continue
        found.append((m.start(), end.end(), "supnorm", f"\\supnorm{{{arg.strip()}}}"))
    for name, pattern in _COMPILED:
        for m in pattern.finditer(math):
            s, e = m.span()
            if _guarded(math, s) or _in_control_word(math, s):
                continue
            found.append((s, e, name, "\\" + name))
    found.sort(key=lambda f: (f[0], -(f[1] - f[0])))
    kept: list[tuple[int, int, str, str]] = []
    for f in found:
        if kept and f[0] < kept[-1][1]:
            continue  # inside a sup norm's argument: the next pass rewrites it
        kept.append(f)
    return kept


def _in_control_word(math: str, s: int) -> bool:
    """True if the match at ``s`` continues a control word (``\\gammaV``)."""
    j = s
    while j > 0 and math[j - 1].isalpha():
        j -= 1
    return j < s and j > 0 and math[j - 1] == "\\"


def rewrite_math(math: str) -> tuple[str, list[tuple[str, str]]]:
    """Replace spelled-out symbols in one math string; return it and the finds.

    Applied until nothing changes, so that the symbols inside a sup norm's
    argument are rewritten in the next pass.
    """
    finds: list[tuple[str, str]] = []
    while True:
        matches = _matches(math)
        if not matches:
            return math, finds
        out, last = [], 0
        for s, e, name, repl in matches:
            finds.append((math[s:e], name))
            out.append(math[last:s])
            if name != "supnorm" and math[e : e + 1].isalpha():
                repl += " "  # \mathbb{E}x -> \E x, not the control word \Ex
            out.append(repl)
            last = e
        out.append(math[last:])
        math = "".join(out)


def rewrite(text: str) -> tuple[str, list[tuple[str, str]]]:
    """Rewrite the math of one markdown text; return it and (spelling, macro)."""
    finds: list[tuple[str, str]] = []
    out, last = [], 0
    for a, b in math_spans(text):
        new, found = rewrite_math(text[a:b])
        out += [text[last:a], new]
        finds += found
        last = b
    out.append(text[last:])
    return "".join(out), finds


def _cells(nb: nbformat.NotebookNode) -> Iterator[nbformat.NotebookNode]:
    return (c for c in nb.cells if c.cell_type == "markdown")


def process(path: Path, fix: bool = False) -> list[Finding]:
    """Findings in one notebook or markdown page; with ``fix``, rewrite it."""
    path = Path(path)
    findings: list[Finding] = []
    if path.suffix == ".ipynb":
        nb = nbformat.read(path, as_version=4)
        changed = False
        for i, cell in enumerate(_cells(nb)):
            new, finds = rewrite(cell.source)
            where = f"{path}: cell {cell.get('id', i)}"
            findings += [Finding(where, t, m) for t, m in finds]
            if fix and new != cell.source:
                cell.source = new
                changed = True
        if changed:
            nbformat.write(nb, path)
    elif path.suffix == ".md":
        with open(path, encoding="utf-8", newline="") as f:
            text = f.read()
        new, finds = rewrite(text)
        findings += [Finding(str(path), t, m) for t, m in finds]
        if fix and new != text:
            with open(path, "w", encoding="utf-8", newline="") as f:
                f.write(new)
    else:
        raise ValueError(f"{path}: expected a .ipynb notebook or a .md page")
    return findings


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true", help="list, exit 1 if any")
    mode.add_argument("--fix", action="store_true", help="rewrite in place")
    parser.add_argument("files", nargs="+", type=Path)
    args = parser.parse_args(argv)
    total = 0
    for path in args.files:
        for finding in process(path, fix=args.fix):
            total += 1
            if args.check:
                print(finding)
    if args.fix:
        print(f"macros: rewrote {total} spelled-out symbol(s)")
        return 0
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main())
