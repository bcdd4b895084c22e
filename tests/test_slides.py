"""The deck cutter (tools/slides.py) and the slide rules, on small made-up pages.

Each rule of issue 17 has a planted fault here: a deck that keeps every rule
passes, and the same deck with one fault fails with a message naming it.
"""

from __future__ import annotations

import pytest

from tools import slides

IMG = '<img alt="a plot" src="../_images/plot.svg"/>'


def page(body: str) -> str:
    """A built chapter page as Jupyter Book writes it, around ``body``."""
    return (
        '<html><body><article class="bd-article" role="main">'
        '<section id="dp"><h1>5. Dynamic programming'
        '<a class="headerlink" href="#dp">#</a></h1>'
        '<p class="rlnotes-deck-links"><a href="../slides/x.html">Slides</a></p>'
        f"<p>Opening words of the chapter.</p>{body}</section></article></body></html>"
    )


def slide(
    label: str, heading: str, body: str = "<ul><li><p>one point</p></li></ul>", **data
) -> str:
    attrs = "".join(f' data-{k}="{v}"' for k, v in data.items())
    return (
        f'<div class="rl-slide" hidden="hidden" id="slide-{label}"{attrs}>'
        f'<p class="rl-slide-title">{heading}</p>{body}</div>'
    )


FIGURE = (
    '<div class="cell tag_fig docutils container">'
    '<div class="cell_output docutils container">'
    '<figure class="align-default" id="fig-05-grid">' + IMG + "<figcaption><p>"
    '<span class="caption-number">Figure 5.1 </span>'
    '<span class="caption-text">The grid after two sweeps.</span>'
    '<a class="headerlink" href="#fig-05-grid">#</a></p></figcaption>'
    "</figure></div></div>"
)


def chapter() -> slides.Chapter:
    body = (
        '<section id="policy-evaluation"><h2>5.1. Policy evaluation</h2>'
        + slide("s05-pe", "Policy evaluation", show="fig-05-grid")
        + "<p>The book explains policy evaluation here.</p>"
        + '<div class="cell docutils container"><div class="cell_input">'
        + "<pre>print(1)</pre></div></div>"
        + '<div class="dropdown admonition"><p>A folded solution.</p></div>'
        + FIGURE
        + "</section>"
        + '<section id="sweeps"><h2>5.2. Sweeps</h2>'
        + slide("s05-sweeps", "Sweeps", fragments="true")
        + "<p>Sweeps are explained here.</p></section>"
    )
    return slides.cut_chapter(page(body), "book/05_dynamic_programming.html")


def test_the_notes_are_the_book_text_up_to_the_next_slide():
    ch = chapter()
    assert ch.title == "Dynamic programming" and ch.number == 5
    assert "Opening words" in ch.intro and "Slides" not in ch.intro
    first, second = ch.slides
    assert first.label == "s05-pe" and first.heading == "Policy evaluation"
    assert "The book explains policy evaluation here." in first.notes
    assert "print(1)" not in first.notes and "folded solution" not in first.notes
    assert "Sweeps are explained" not in first.notes
    assert "5.2. Sweeps" in second.notes or "Sweeps are explained here." in second.notes
    assert first.book_url == "book/05_dynamic_programming.html#policy-evaluation"
    assert first.section == "5.1. Policy evaluation"


def test_a_shown_figure_keeps_its_number_and_gives_its_caption_to_the_notes():
    first = chapter().slides[0]
    assert 'id="fig-05-grid"' in first.body and "Figure 5.1" in first.body
    assert "after two sweeps" not in first.body
    assert "The grid after two sweeps." in first.notes
    assert 'src="@root/_images/plot.svg"' in first.body


def test_fragments_and_frames():
    second = chapter().slides[1]
    assert second.body.count('class="fragment"') == 1
    frames = (
        '<div class="cell tag_frames-05 docutils container"><div class="cell_output">'
        + IMG * 3
        + "</div></div>"
    )
    ch = slides.cut_chapter(
        page(
            slide("s05-anim", "Sweep by sweep", frames="frames-05")
            + "<p>Notes.</p>"
            + frames
        ),
        "book/05_x.html",
    )
    body = ch.slides[0].body
    assert body.count('class="rl-frame') == 3 and body.count("fragment") == 2
    assert 'class="r-stack rl-frames"' in body


@pytest.mark.parametrize(
    "attrs, message",
    [
        ({"show": "fig-nowhere"}, "not on the page"),
        ({"frames": "nowhere"}, "not on the page"),
        ({"demo": "nowhere"}, "not on the page"),
    ],
)
def test_a_missing_reference_is_an_error(attrs, message):
    with pytest.raises(ValueError, match=message):
        slides.cut_chapter(page(slide("s05-x", "X", **attrs)), "book/05_x.html")


def test_a_label_twice_is_an_error():
    with pytest.raises(ValueError, match="used twice"):
        slides.cut_chapter(
            page(slide("s05-x", "X") + slide("s05-x", "Y")), "book/05_x.html"
        )


# --- the rules ---------------------------------------------------------------------


def deck(sections: list[str]) -> str:
    return (
        '<div class="reveal"><div class="slides">' + "".join(sections) + "</div></div>"
    )


def good_slide(
    k: int, body: str | None = None, notes: str = "<p>What to say.</p>"
) -> str:
    body = body if body is not None else f"<ul><li><p>point {k}</p></li></ul>{IMG}"
    aside = f'<aside class="notes">{notes}</aside>' if notes else ""
    return (
        f'<section id="s{k}" class="rl-slide"><h2>Idea {k}</h2>'
        f'<div class="rl-body">{body}</div>{aside}</section>'
    )


TITLE = (
    '<section id="title" class="rl-title"><h1>Dynamic programming</h1>'
    "<p>Course</p></section>"
)


def good_deck(n: int = 10) -> list[str]:
    return [TITLE] + [good_slide(k) for k in range(1, n)]


def test_a_deck_that_keeps_every_rule_passes():
    assert slides.violations(deck(good_deck())) == []
    summary = slides.summary(deck(good_deck()))
    assert summary["slides"] == 10 and summary["figure_share"] == 1.0


WORDS_26 = " ".join(["word"] * 26)


@pytest.mark.parametrize(
    "fault, message",
    [
        (f"<p>{WORDS_26}</p>", "a paragraph of 26 words"),
        (
            "<ul>"
            + "".join(f"<li><p>{' '.join(['w'] * 8)}</p></li>" for _ in range(4))
            + "</ul>",
            "32 visible words",
        ),
        (
            "<pre>"
            + "\n".join(f"x = {i}" for i in range(13))
            + "</pre><p>Look at x.</p>",
            "13 lines of code",
        ),
        ('<div class="highlight"><pre>plot(V)</pre></div>', "code alone"),
    ],
)
def test_a_planted_fault_on_one_slide_fails(fault, message):
    sections = good_deck()
    sections[4] = good_slide(4, body=fault)
    found = slides.violations(deck(sections))
    assert any(message in line and "'s4'" in line for line in found), found


def test_a_continued_heading_fails():
    sections = good_deck()
    sections[3] = sections[3].replace("<h2>Idea 3</h2>", "<h2>Idea 2 (continued)</h2>")
    assert any("(continued)" in line for line in slides.violations(deck(sections)))


def test_a_slide_without_heading_fails():
    sections = good_deck()
    sections[3] = sections[3].replace("<h2>Idea 3</h2>", "")
    assert any("no heading" in line for line in slides.violations(deck(sections)))


def test_a_missing_speaker_note_fails():
    sections = good_deck()
    sections[2] = good_slide(2, notes="")
    assert any("no speaker notes" in line for line in slides.violations(deck(sections)))


def test_too_many_slides_fail_and_the_lecture_may_have_ninety():
    assert any("46 slides" in line for line in slides.violations(deck(good_deck(46))))
    assert (
        slides.violations(deck(good_deck(90)), max_slides=slides.MAX_LECTURE_SLIDES)
        == []
    )
    too_many = slides.violations(
        deck(good_deck(91)), max_slides=slides.MAX_LECTURE_SLIDES
    )
    assert any("91 slides" in line for line in too_many)


def test_code_on_too_many_slides_and_too_few_figures_fail():
    sections = good_deck()
    for k in (1, 2):
        sections[k] = good_slide(k, body=f"<p>Run it.</p><pre>f({k})</pre>{IMG}")
    assert any("code on 22%" in line for line in slides.violations(deck(sections)))
    bare = [TITLE] + [good_slide(k, body=f"<p>point {k}</p>") for k in range(1, 10)]
    assert any("a figure on 0%" in line for line in slides.violations(deck(bare)))


def test_math_counts_as_one_word():
    body = (
        '<p>the update <span class="math">'
        "\\(V_{k+1}(s) = \\sum_a \\pi(a|s) Q(s,a)\\)</span></p>" + IMG
    )
    sections = good_deck()
    sections[1] = good_slide(1, body=body)
    assert slides.survey(deck(sections))[1]["words"] == 3


def test_the_lecture_deck_is_assembled_by_label():
    every = {s.label: s for s in chapter().slides}
    spec = {
        "title": "Reinforcement Learning",
        "subtitle": "IKT-441: Lecture 2",
        "author": "By Per-Arne Andersen",
        "parts": [{"title": "Dynamic programming", "slides": ["s05-pe", "s05-sweeps"]}],
    }
    html = slides.lecture_deck(spec, every, "../_static/mathjax/tex-mml-chtml.js")
    found = slides.survey(html)
    assert [s["id"] for s in found] == ["title", "part-1", "s05-pe", "s05-sweeps"]
    assert 'href="../book/05_dynamic_programming.html#policy-evaluation"' in html
    with pytest.raises(ValueError, match="no slide 's05-nope'"):
        slides.lecture_deck(
            {**spec, "parts": [{"title": "x", "slides": ["s05-nope"]}]}, every, ""
        )
    with pytest.raises(ValueError, match="listed twice"):
        twice = {**spec, "parts": [{"title": "x", "slides": ["s05-pe", "s05-pe"]}]}
        slides.lecture_deck(twice, every, "")


def test_a_demo_s_code_and_output_are_not_counted_as_words():
    code = "\n".join(f"value_{i} = compute_something_long({i})" for i in range(10))
    body = (
        "<p>Run it and read the last line.</p>"
        f'<div class="rl-demo"><div class="cell_input"><pre>{code}</pre></div>'
        '<div class="cell_output"><pre>'
        + "many printed words " * 20
        + "</pre></div></div>"
    )
    sections = good_deck()
    sections[1] = good_slide(1, body=body)
    (found,) = [s for s in slides.survey(deck(sections)) if s["id"] == "s1"]
    assert found["words"] == 7 and found["code_lines"] == 10 and not found["code_alone"]


def test_what_a_slide_shows_is_not_repeated_in_its_notes():
    body = (
        slide("s05-eq", "The update", show="equation-eq-05-x")
        + '<div class="math" id="equation-eq-05-x">\\[V = T V\\]</div>'
        + "<p>Explained here.</p>"
        + FIGURE
    )
    (first,) = slides.cut_chapter(page(body), "book/05_x.html").slides
    assert first.body.count("equation-eq-05-x") == 1
    assert "equation-eq-05-x" not in first.notes and "Explained here." in first.notes
    assert "The grid after two sweeps." in first.notes  # a figure not shown


def test_slide_labels_are_read_from_the_notebook(tmp_path):
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_markdown_cell("```{slide} A\n:label: s05-a\n\n- x\n```"),
        nbformat.v4.new_markdown_cell(
            ":::{slide} B `code`\n:show: fig-1\n:label: s05-b\n\n- y\n:::"
        ),
        nbformat.v4.new_markdown_cell("Book text with :label: s05-not-a-slide."),
    ]
    path = tmp_path / "05_x.ipynb"
    nbformat.write(nb, path)
    assert slides.slide_labels(path) == {"s05-a", "s05-b"}
