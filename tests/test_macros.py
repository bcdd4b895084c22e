"""tools/macros.py: one MathJax macro per symbol, written the same everywhere."""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest

from tools import macros, nbcheck

ROOT = Path(__file__).resolve().parents[1]

CONFIG = macros.config_macros()
BOOK = sorted((ROOT / "book").glob("*.ipynb")) + sorted((ROOT / "book").glob("*.md"))

_TOKEN = re.compile(r"\\[A-Za-z]+|\\.|\S")


def tokens(math: str) -> list[str]:
    """TeX tokens, without what does not change the rendering: whitespace, and
    braces around a one-token sub- or superscript (``V_{\\pi}`` is ``V_\\pi``)."""
    math = re.sub(r"([_^])\s*\{\s*(\\[A-Za-z]+|[^\\\s{}])\s*\}", r"\1\2", math)
    # inline (all the book's are), \arg\max_a sets as \operatorname*{arg\,max}_a
    math = re.sub(
        r"\\arg\s*\\(max|min)(?![A-Za-z])", r"\\operatorname*{arg\\,\1}", math
    )
    return _TOKEN.findall(math)


def expand(math: str) -> str:
    """Expand the config's macros textually, as MathJax does."""
    out, i = [], 0
    while i < len(math):
        m = re.compile(r"\\([A-Za-z]+)").match(math, i)
        if m is None or m.group(1) not in CONFIG:
            out.append(math[i] if m is None else m.group(0))
            i = i + 1 if m is None else m.end()
            continue
        body, i = CONFIG[m.group(1)], m.end()
        if isinstance(body, list):
            assert math[i] == "{", math[i:]
            depth, j = 0, i
            while True:
                depth += {"{": 1, "}": -1}.get(math[j], 0)
                if depth == 0:
                    break
                j += 1
            body = body[0].replace("#1", expand(math[i + 1 : j]))
            i = j + 1
        out.append(" " + body + " ")
    return "".join(out)


def test_every_config_macro_has_a_spelling_and_each_spelling_gives_its_macro():
    assert set(CONFIG) == set(macros.SPELLINGS) | set(macros.ARGUMENT_MACROS)
    for name, body in CONFIG.items():
        if isinstance(body, list):
            continue
        assert macros.rewrite_math(body)[0] == "\\" + name, name
    assert macros.rewrite_math(r"\lVert x \rVert_\infty")[0] == r"\supnorm{x}"


def test_the_new_names_shadow_no_mathjax_command():
    # \P (pilcrow) and \S (section sign) are TeX's and redefined on purpose;
    # every other name must be new to MathJax's TeX input.
    path = ROOT / "node_modules/mathjax/es5/tex-mml-chtml.js"
    assert path.exists(), f"{path} is missing: `make web-assets` installs it"
    bundle = path.read_text()
    for name in set(CONFIG) - {"P", "S"}:
        assert not re.search(r"[,{]" + name + r":", bundle), name


@pytest.mark.parametrize(
    ("before", "after"),
    [
        (r"\mathbb{E}_\pi[G_t]", r"\E_\pi[G_t]"),
        (r"\mathbb{E}x", r"\E x"),  # not the control word \Ex
        (r"V_{\pi}(s) = Q_\pi(s, a)", r"\Vpi(s) = \Qpi(s, a)"),
        (r"V_{\pi_*} = V_*", r"V_{\pistar} = \Vstar"),
        (r"\arg\max_a Q_*(s, a)", r"\argmax_a \Qstar(s, a)"),
        (r"\lVert V - V_* \rVert_\infty", r"\supnorm{V - \Vstar}"),
        (r"\lVert x_i - \mu \rVert^2", r"\lVert x_i - \mu \rVert^2"),  # not sup
        (r"\hat V_\pi", r"\hat V_\pi"),  # \hat\Vpi would hat the whole V_\pi
        (r"\left\lVert x \rVert_\infty", r"\left\lVert x \rVert_\infty"),
        (r"V_{\pi'} + V_{\pi_k} + v_\pi + V^*", r"V_{\pi'} + V_{\pi_k} + v_\pi + V^*"),
        (r"\mathcal{R}^a_s + \mathcal{P}^a_{ss'}", r"\R^a_s + \Pcal^a_{ss'}"),
    ],
)
def test_rewrite_math(before, after):
    assert macros.rewrite_math(before)[0] == after
    assert tokens(expand(after)) == tokens(before)


def test_math_spans_only_cover_math():
    text = (
        "Costs \\$5 and $\\mathbb{E}$, `\\mathbb{E}` is code, $$\\mathcal{S}$$\n"
        "```python\nx = '$\\mathbb{E}$'\n```\n"
        "````{exercise}\n:label: ex-00-a\nThe $\\mathcal{A}$.\n````\n"
        "```{math}\n:label: eq-a\n\\mathcal{R}\n```\n"
        "\\begin{align}\n\\mathbb{P} &= 1\n\\end{align}\n"
    )
    new, finds = macros.rewrite(text)
    assert [f[1] for f in finds] == ["E", "S", "A", "R", "P"]
    assert "`\\mathbb{E}` is code" in new and "x = '$\\mathbb{E}$'" in new
    assert "Costs \\$5 and $\\E$" in new and ":label: eq-a\n\\R\n" in new


def _sample(path: Path) -> None:
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = dict(nbcheck.KERNELSPEC)
    md = nbformat.v4.new_markdown_cell(
        "The value $V_\\pi(s) = \\mathbb{E}_\\pi[G_t \\mid S_t = s]$ and\n\n"
        "$$\n\\lVert V - V_* \\rVert_\\infty \\le \\gamma\n$$ (eq-x)\n\n"
        "In code: `\\mathbb{E}`.",
        id="md-1",
    )
    md.metadata["slideshow"] = {"slide_type": "slide"}
    code = nbformat.v4.new_code_cell(
        "plt.title(r'$\\mathbb{E}[V_\\pi]$')", id="code-1", execution_count=1
    )
    code.outputs = [nbformat.v4.new_output("stream", text="$\\mathbb{E}$\n")]
    nb.cells = [md, code]
    nbformat.write(nb, path)


def test_fix_rewrites_markdown_only_and_is_idempotent(tmp_path):
    path = tmp_path / "sample.ipynb"
    _sample(path)
    before = nbformat.read(path, as_version=4)
    assert macros.main(["--check", str(path)]) == 1
    assert macros.main(["--fix", str(path)]) == 0
    after = nbformat.read(path, as_version=4)
    md, code = after.cells
    assert md.source == (
        "The value $\\Vpi(s) = \\E_\\pi[G_t \\mid S_t = s]$ and\n\n"
        "$$\n\\supnorm{V - \\Vstar} \\le \\gamma\n$$ (eq-x)\n\n"
        "In code: `\\mathbb{E}`."
    )
    assert md.id == "md-1" and md.metadata == before.cells[0].metadata
    assert code == before.cells[1]  # source, outputs and all
    # written as nbformat writes it, so a later nbformat write changes nothing
    text = path.read_text()
    assert text == nbformat.writes(after) + "\n" or text == nbformat.writes(after)
    assert macros.main(["--check", str(path)]) == 0
    assert macros.main(["--fix", str(path)]) == 0
    assert path.read_text() == text  # idempotent


def test_fix_leaves_a_clean_file_untouched(tmp_path):
    page = tmp_path / "page.md"
    page.write_bytes(b"# T\r\n\r\n$\\E$ and `\\mathbb{E}`\r\n")
    assert macros.process(page, fix=True) == []
    assert page.read_bytes() == b"# T\r\n\r\n$\\E$ and `\\mathbb{E}`\r\n"
    with pytest.raises(ValueError, match="expected a .ipynb notebook or a .md page"):
        macros.process(tmp_path / "x.py")


def test_nbcheck_fails_on_a_spelled_out_symbol(tmp_path, capsys):
    path = tmp_path / "sample.ipynb"
    _sample(path)
    assert nbcheck.main([str(path)]) == 1
    out = capsys.readouterr().out
    assert "cell md-1: '\\\\mathbb{E}' spelled out: write \\E" in out
    macros.main(["--fix", str(path)])
    capsys.readouterr()
    assert nbcheck.main([str(path)]) == 0


@pytest.mark.parametrize("path", BOOK, ids=lambda p: p.name)
def test_rewriting_the_book_renders_the_same(path):
    """Expanding the macros again gives back the very tokens of every equation."""
    if path.suffix == ".ipynb":
        texts = [c.source for c in macros._cells(nbformat.read(path, as_version=4))]
    else:
        texts = [path.read_text(encoding="utf-8")]
    for text in texts:
        new, _ = macros.rewrite(text)
        old_spans, new_spans = macros.math_spans(text), macros.math_spans(new)
        assert len(old_spans) == len(new_spans)
        for (a, b), (c, d) in zip(old_spans, new_spans, strict=True):
            assert tokens(expand(new[c:d])) == tokens(expand(text[a:b]))
        assert macros.rewrite(new)[1] == []  # idempotent


def test_pages_use_the_macros():
    """The pages this branch owns are rewritten; nbcheck keeps them so."""
    owned = [
        p
        for p in BOOK
        if p.suffix == ".md" or p.name[:2] in {"00", "01", "02", "03", "04"}
    ]
    for path in owned:
        assert macros.process(path) == [], path.name


def test_notation_page_lists_every_macro_as_configured():
    page = (ROOT / "book" / "notation.md").read_text(encoding="utf-8")
    rows = dict(re.findall(r"^\| `\\(\w+)(?:\{x\})?` \| `([^`]+)` \|", page, re.M))
    expected = {
        name: body[0].replace("#1", "x") if isinstance(body, list) else body
        for name, body in CONFIG.items()
    }
    assert rows == expected
