"""MyST -> plain Markdown for the decks (no browser needed)."""

from __future__ import annotations

import myst_slides as ms

REFS = ms.References(
    citations={"sutton2018": "Sutton and Barto (2018)", "silver2015": "Silver (2015)"},
    labels={"def-mp": "Definition (Markov process)"},
)


def test_bibtex_author_year(tmp_path):
    bib = tmp_path / "refs.bib"
    bib.write_text(
        "@book{sutton2018,\n  author = {Sutton, Richard S. and Barto, Andrew G.},\n"
        "  year = {2018},\n}\n@misc{many,\n  author = {A One and B Two and C Three},\n"
        "  year = {2001},\n}\n"
    )
    assert ms.read_bibtex(bib) == {
        "sutton2018": "Sutton and Barto (2018)",
        "many": "One et al. (2001)",
    }


def test_citations_and_references():
    text = "See {cite}`sutton2018,silver2015` and {prf:ref}`def-mp`, {ref}`here <x>`."
    assert ms.to_markdown(text, REFS, {}) == (
        "See Sutton and Barto (2018); Silver (2015) and "
        "Definition (Markov process), here."
    )


def test_labelled_equations_are_numbered_in_order_and_referenced():
    cells = ["$$\na\n$$ (eq-a)\n\nthen {eq}`eq-b`", "$$\nb\n$$ (eq-b)"]
    numbers = ms.equation_numbers(cells)
    assert numbers == {"eq-a": 1, "eq-b": 2}
    assert ms.to_markdown(cells[0], REFS, numbers) == "$$\na \\tag{1}\n$$\n\nthen (2)"


def test_directives_become_titled_quotes_and_targets_vanish():
    text = (
        "(sec-x)=\n:::{prf:definition} Markov process\n:label: def-mp\n\n"
        "A *tuple*.\n:::\n```{solution-end}\n```"
    )
    assert ms.to_markdown(text, REFS, {}) == (
        "\n**Definition (Markov process).**\n\n>\n> A *tuple*.\n"
    )


def test_nested_directives_and_admonition_title():
    text = "::::{admonition} Speaker notes\n:::{note}\ninner\n:::\n::::"
    out = ms.to_markdown(text, REFS, {})
    assert out.startswith("**Speaker notes.**")
    assert "> **Note.**" in out and "> > inner" in out
    assert ms.directive_labels(":::{exercise}\n:label: ex-1\nx\n:::") == {
        "ex-1": "Exercise"
    }
