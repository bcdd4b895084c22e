"""Notebook -> lecture deck rewrite and the shared numbering (no browser needed)."""

from __future__ import annotations

import myst_slides as ms
import nbformat
import numbering
import pytest

from conftest import ROOT

BIB = ROOT / "references.bib"


def md(source, slide_type="-"):
    cell = nbformat.v4.new_markdown_cell(source)
    cell.metadata["slideshow"] = {"slide_type": slide_type}
    return cell


def code(source, slide_type="-", **metadata):
    cell = nbformat.v4.new_code_cell(source)
    cell.metadata["slideshow"] = {"slide_type": slide_type}
    cell.metadata.update(metadata)
    return cell


FIGURE = {
    "mystnb": {
        "figure": {"caption": "The chain, see {eq}`eq-a`.", "name": "fig-05-chain"},
        "image": {"alt": "Three states in a ring."},
    }
}


def chapter_cells():
    return [
        md("# Dynamic programming\n\nIntro {cite}`sutton2018`.", "slide"),
        md("$$\na\n$$ (eq-a)\n\n:::{prf:definition} MDP\n:label: def-x\nA.\n:::"),
        code("print(inspect.getsource(f))", "subslide"),
        md("after the listing, {prf:ref}`def-x` and {eq}`eq-a`"),
        code("plot()", "subslide", **FIGURE),
        md(":::{exercise}\n:label: ex-1\nDo it.\n:::\n$$\nb\n$$ (eq-b)", "slide"),
        md(
            ":::{admonition} Speaker notes\n:class: dropdown\n\nSay {eq}`eq-b`.\n:::",
            "notes",
        ),
    ]


def test_chapter_number_is_the_file_prefix():
    assert numbering.chapter_number("book/05_dynamic_programming.ipynb") == 5
    assert numbering.chapter_number("00_introduction.ipynb") == 0
    assert numbering.chapter_number("book/05_dynamic_programming") == 5  # docname
    assert numbering.chapter_number(ROOT / "book" / "errata.ipynb") is None
    assert numbering.chapter_number("book/index.md") is None
    with pytest.raises(TypeError, match="str or Path"):
        numbering.chapter_number(5)
    with pytest.raises(ValueError, match="two-digit chapter prefix"):
        numbering.notebook_targets("book/errata.ipynb")


def test_one_counter_per_kind_in_document_order():
    targets = numbering.label_map(numbering.chapter_targets(chapter_cells(), 5))
    assert {k: t.name for k, t in targets.items()} == {
        "eq-a": "(5.1)",
        "def-x": "Definition 5.1",
        "fig-05-chain": "Figure 5.1",
        "ex-1": "Exercise 5.1",
        "eq-b": "(5.2)",
    }
    with pytest.raises(ValueError, match="defined twice"):
        numbering.label_map(numbering.chapter_targets(chapter_cells() * 2, 5))


def test_unlabelled_items_are_counted_but_unlabelled_math_is_not():
    cells = [
        md("$$\nx\n$$\n\n:::{exercise}\nA\n:::\n\n:::{exercise}\n:label: e2\nB\n:::")
    ]
    found = numbering.chapter_targets(cells, 3)
    assert [(t.kind, t.number) for t in found] == [
        ("Exercise", "3.1"),
        ("Exercise", "3.2"),
    ]
    nonumber = [md(":::{prf:remark}\n:nonumber:\nx\n:::")]
    assert numbering.chapter_targets(nonumber, 3)[0].number == ""


def test_citations_as_sphinxcontrib_bibtex_formats_them():
    citations = ms.Citations([BIB], "author_year")
    assert citations.format("cite", ["sutton2018"]) == "[Sutton and Barto, 2018]"
    assert citations.format("cite:t", ["watkins1989"]) == "Watkins [1989]"
    with pytest.raises(ValueError, match="not in the BibTeX"):
        citations.format("cite", ["nobody1900"])
    with pytest.raises(ValueError, match="unknown bibtex_reference_style"):
        ms.Citations([BIB], "no-such-style")


def deck(cells, chapter=5):
    nb = nbformat.v4.new_notebook(cells=cells)
    refs = ms.References(
        ms.Citations([BIB], "author_year"),
        numbering.label_map(numbering.chapter_targets(cells, chapter)),
    )
    title = ms.TitleSlide(
        "Course",
        chapter,
        "Dynamic programming",
        "Based on X",
        "c.html",
        "d.pdf",
        "d-notes.pdf",
    )
    resources = {"rlnotes": {"chapter": chapter, "title_slide": title}}
    nb, resources = ms.DeckPreprocessor(refs).preprocess(nb, resources)
    return nb.cells, resources


def test_deck_rewrite():
    cells, resources = deck(chapter_cells())
    types = [c.metadata["slideshow"]["slide_type"] for c in cells]
    # title slide first; the listing is gone and its slide starts at the next cell;
    # no subslides remain (no vertical stacks)
    assert cells[0].metadata["rlnotes_title_slide"]
    assert "Chapter 5 — Dynamic programming" in cells[0].source
    assert not any("getsource" in c.source for c in cells)
    assert "subslide" not in types
    text = "\n".join(c.source for c in cells)
    assert "[Sutton and Barto, 2018]" in text
    assert "\\tag{5.1}" in text and "\\tag{5.2}" in text
    assert '<span class="rlnotes-eq" id="eq-a"></span>\n\n$$' in text
    assert "Definition 5.1 (MDP)" in text and "Exercise 5.1" in text
    assert "after the listing, Definition 5.1 and (5.1)" in text
    # continuation heading on the slides that start without one
    # (headings carry the book's section numbers, the title "5.")
    assert cells[1].source.startswith("# 5. Dynamic programming\n")
    assert cells[3].source.startswith("## 5. Dynamic programming (continued)\n")
    assert resources["rlnotes"]["continued"] == 3
    figure = next(c for c in cells if c.cell_type == "code")
    assert figure.metadata["rlnotes_caption"] == "Figure 5.1: The chain, see (5.1)."
    assert figure.metadata["rlnotes_alt"] == "Three states in a ring."
    notes = cells[-1]
    assert notes.source == "Say (5.2)."  # the admonition wrapper is unwrapped


def test_unknown_reference_is_an_error():
    with pytest.raises(ValueError, match="unknown label 'eq-zz'"):
        deck([md("# T\n\nsee {eq}`eq-zz`", "slide")])


def test_cross_chapter_references_use_the_other_chapters_numbers():
    other = numbering.chapter_targets([md("$$\nq\n$$ (eq-03-q)")], 3)
    refs = ms.References(None, numbering.label_map(other))
    assert ms.resolve_roles("by {eq}`eq-03-q`", refs) == "by (3.1)"


def test_nested_directives_are_boxes():
    chapter = ms._Chapter([], 1)
    out = ms.to_markdown(
        "::::{note}\n:::{admonition} Inner\nx\n:::\n::::", ms.References(), chapter
    )
    assert out.count('<div class="rlnotes-box') == 2
    assert '<p class="rlnotes-box-title">Inner</p>' in out


def test_every_book_chapter_rewrites():
    """All chapters as they are: every label resolves, every number is per chapter."""
    import slides

    found = slides.decks(ROOT)
    refs = slides.references(found, ROOT)
    for d in found:
        nb = nbformat.read(d.notebook, 4)
        title = ms.TitleSlide(
            "C", d.chapter, ms.chapter_title(nb.cells), "B", "c", "p", "n"
        )
        resources = {"rlnotes": {"chapter": d.chapter, "title_slide": title}}
        nb, _ = ms.DeckPreprocessor(refs).preprocess(nb, resources)
        text = "\n".join(c.source for c in nb.cells)
        for tag in __import__("re").findall(r"\\tag\{([\d.]+)\}", text):
            assert tag.startswith(f"{d.chapter}."), (d.name, tag)
        assert "{cite" not in text and "{eq}" not in text, d.name


def test_headings_carry_the_book_section_numbers():
    cells = [
        md("# Title\n\n## One\n\n```\n## not a heading\n```", "slide"),
        md("### Deeper\n\n## Two", "skip"),
        md("## Three", "slide"),
    ]
    assert numbering.section_numbers(cells, 5) == [["5", "5.1"], ["", "5.2"], ["5.3"]]
    assert numbering.section_numbers(cells, 5, depth=3)[1] == ["5.1.1", "5.2"]
    out, _ = deck(cells)
    assert out[1].source.startswith("# 5. Title\n\n## 5.1. One\n")
    assert "## not a heading" in out[1].source
    assert out[-1].source == "## 5.3. Three"  # the skipped cell is counted
    with pytest.raises(ValueError, match="2 headings but 1 numbers"):
        ms.number_headings("# a\n## b", ["5"])


def test_a_solution_figure_is_shown_on_its_exercise_slide():
    skipped = dict(FIGURE, mystnb=dict(FIGURE["mystnb"]))
    cells = [
        md("# T\n\n$$\na\n$$ (eq-a)", "slide"),
        md(":::{exercise}\n:label: ex-1\nDo it.\n:::", "slide"),
        md(":::{solution-start} ex-1\n:class: dropdown\n:::", "skip"),
        code("plot()", "skip", **skipped),
        md(":::{solution-end}\n:::", "skip"),
        code("plot()", "skip"),  # not a figure: stays off the deck
    ]
    assert ms.solution_figures(cells) == {3: "ex-1"}
    out, resources = deck(cells)
    figure = next(c for c in out if c.metadata.get("rlnotes_solution"))
    assert figure.metadata["rlnotes_solution"] == "Solution to Exercise 5.1"
    assert figure.metadata["slideshow"]["slide_type"] == "fragment"
    assert figure.metadata["transient"] == {"remove_source": True}
    assert out[-1].metadata["slideshow"]["slide_type"] == "skip"
    assert resources["rlnotes"]["solution_figures"] == 1
