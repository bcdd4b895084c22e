"""The assignment helper's pages: appendices in the toc, decks for chapters only."""

from __future__ import annotations

from pathlib import Path

import nbformat
import yaml

from tools import slides, toc
from tools.sphinx_offline import chapter_number

ROOT = Path(__file__).resolve().parents[1]

PAGES = ["book/notation", "book/glossary", "book/errata"]


def test_reference_pages_come_before_the_references_and_are_unnumbered():
    names = toc.toc_docnames(ROOT / "_toc.yml")
    at = [names.index(page) for page in PAGES]
    assert at == sorted(at) and at[-1] + 1 == names.index("book/references")
    assert max(i for i, n in enumerate(names) if chapter_number(n) is not None) < at[0]
    assert all(chapter_number(page) is None for page in PAGES)


def test_only_numbered_notebooks_get_a_deck(tmp_path):
    docnames = [deck.docname for deck in slides.decks(ROOT)]
    assert "book/errata" not in docnames
    numbered = [
        name
        for name in toc.toc_docnames(ROOT / "_toc.yml")
        if (ROOT / f"{name}.ipynb").is_file() and chapter_number(name) is not None
    ]
    assert docnames == numbered
    # a toc with one chapter and one unnumbered notebook: one deck
    (tmp_path / "book").mkdir()
    for name in ["01_x", "appendix"]:
        nbformat.write(nbformat.v4.new_notebook(), tmp_path / "book" / f"{name}.ipynb")
    spec = {"format": "jb-book", "root": "book/01_x",
            "chapters": [{"file": "book/appendix"}]}  # fmt: skip
    (tmp_path / "_toc.yml").write_text(yaml.safe_dump(spec), encoding="utf-8")
    assert [deck.docname for deck in slides.decks(tmp_path)] == ["book/01_x"]


def test_the_errata_cite_and_prove():
    nb = nbformat.read(ROOT / "book" / "errata.ipynb", as_version=4)
    headings = [
        line
        for cell in nb.cells
        if cell.cell_type == "markdown"
        for line in cell.source.splitlines()
        if line.startswith("### ")
    ]
    assert len(headings) >= 12
    # every erratum (a ### section) is followed by a code cell with stored output
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "markdown" and "\n### " in "\n" + cell.source:
            proof = nb.cells[i + 1]
            assert proof.cell_type == "code" and proof.outputs, cell.source[:60]
