"""The notebook guarantees themselves: nbval fails on a changed output, nbcheck on
missing outputs, and ``make execute`` writes notebooks atomically."""

import copy
import subprocess
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest

from tools import execute, nbcheck

ROOT = Path(__file__).resolve().parents[1]

SOURCE = ROOT / "book" / "01_markov_processes.ipynb"


def small_copy() -> nbformat.NotebookNode:
    """The chapter's first code cells, up to the first one that prints (stdout)."""
    nb = nbformat.read(SOURCE, as_version=4)
    cells = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        cells.append(cell)
        if any(out.output_type == "stream" for out in cell.outputs):
            break
    small = copy.deepcopy(nb)
    small.cells = cells
    return small


def nbval(*paths: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pytest", "--nbval", "--nbval-current-env"]
        + ["-p", "no:cacheprovider", "-q", "-rf", "-p", "no:xdist"]
        + [p.name for p in paths],
        cwd=paths[0].parent,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.timeout(600)  # two kernels under nbval
def test_nbval_fails_when_one_stored_output_differs(tmp_path):
    # one nbval run over two copies: the unchanged one passes every cell, the
    # changed one fails exactly the cell whose stored output was edited
    nb = small_copy()
    assert len(nb.cells) >= 3 and not nbcheck.problems(nb)
    unchanged, changed = tmp_path / "a_unchanged.ipynb", tmp_path / "b_changed.ipynb"
    nbformat.write(nb, unchanged)
    stream = next(o for o in nb.cells[-1].outputs if o.output_type == "stream")
    stream.text = stream.text.replace("0", "1", 1) if "0" in stream.text else "x"
    nbformat.write(nb, changed)
    run = nbval(unchanged, changed)
    assert run.returncode == 1, run.stdout[-2000:]
    n = len(nb.cells)
    assert f"1 failed, {2 * n - 1} passed" in run.stdout, run.stdout[-2000:]
    failed = [line for line in run.stdout.splitlines() if line.startswith("FAILED")]
    assert len(failed) == 1 and f"b_changed.ipynb::Cell {n - 1}" in failed[0], failed


def test_nbcheck_refuses_a_notebook_stored_without_outputs():
    nb = small_copy()
    stripped = copy.deepcopy(nb)
    for cell in stripped.cells:
        cell.outputs = []  # nbstripout --keep-count: counts kept, outputs gone
    found = nbcheck.problems(stripped)
    untagged = [
        c for c in nb.cells if nbcheck.NO_OUTPUT_TAG not in c.metadata.get("tags", [])
    ]
    assert len(found) == len(untagged) >= 2
    assert all("has no stored output" in problem for problem in found)


def test_nbcheck_flags_a_stale_no_output_tag():
    nb = small_copy()
    cell = nb.cells[-1]
    cell.metadata["tags"] = [nbcheck.NO_OUTPUT_TAG]
    assert nbcheck.problems(nb) == [
        f"cell {len(nb.cells) - 1} (id {cell.id}) is tagged 'no-output' but has "
        "outputs: drop the tag"
    ]


def test_the_book_tags_only_cells_without_outputs():
    for path in sorted((ROOT / "book").glob("*.ipynb")):
        assert nbcheck.problems(nbformat.read(path, as_version=4)) == [], path.name


def test_execute_writes_atomically(tmp_path, monkeypatch):
    path = tmp_path / "nb.ipynb"
    nb = small_copy()
    nbformat.write(nb, path)
    before = path.read_bytes()

    def broken_write(nb, f):
        f.write('{"cells": [')  # half a notebook, then the "kill"
        raise KeyboardInterrupt

    monkeypatch.setattr(execute.nbformat, "write", broken_write)
    with pytest.raises(KeyboardInterrupt):
        execute.write_atomically(nb, path)
    assert path.read_bytes() == before  # the old notebook is whole
    assert [p.name for p in tmp_path.iterdir()] == ["nb.ipynb"]  # no temp file left
    monkeypatch.undo()
    nb.cells = nb.cells[:1]
    execute.write_atomically(nb, path)
    assert len(nbformat.read(path, as_version=4).cells) == 1
    assert [p.name for p in tmp_path.iterdir()] == ["nb.ipynb"]


def test_nbcheck_refuses_a_figure_whose_alt_text_myst_nb_would_not_read():
    nb = nbformat.v4.new_notebook(metadata={"kernelspec": nbcheck.KERNELSPEC})
    cell = nbformat.v4.new_code_cell("plt.show()", execution_count=1)
    cell.outputs = [nbformat.v4.new_output("display_data", {"text/plain": "fig"})]
    cell.metadata = {
        "mystnb": {"figure": {"name": "fig-99-x", "caption": "A figure."}},
        "image": {"alt": "misplaced: myst-nb reads mystnb.image.alt"},
    }
    nb.cells = [cell]
    (found,) = nbcheck.problems(nb)
    assert "no alt text in mystnb.image.alt" in found and "move it" in found
    cell.metadata["mystnb"]["image"] = cell.metadata.pop("image")
    assert not nbcheck.problems(nb)
    del cell.metadata["mystnb"]["figure"]["caption"]
    assert nbcheck.problems(nb) == [
        f"cell 0 (id {cell.id}): figure metadata has no 'caption'"
    ]


# -- outputs that print CPU-dependent digits -----------------------------------------


def planted(source: str, text: str, tags=()) -> nbformat.NotebookNode:
    """A one-cell notebook whose cell ran ``source`` and printed ``text``."""
    nb = small_copy()
    cell = nbformat.v4.new_code_cell(source, execution_count=1, id="planted")
    cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text=text)]
    cell.metadata["tags"] = list(tags)
    nb.cells = [cell]
    return nb


def test_nbcheck_flags_a_float_printed_at_full_precision():
    # the dot product's last bits depend on the CPU's summation kernel
    value = np.ones(10) @ np.full(10, 0.1)
    nb = planted("print(repr(np.ones(10) @ np.full(10, 0.1)))", repr(value) + "\n")
    (problem,) = nbcheck.problems(nb)
    digits = repr(float(value))  # repr(value) is np.float64(...) in numpy 2
    assert problem.startswith(f"cell 0 (id planted) prints {digits} (16 significant")
    assert "'exact-output'" in problem
    # the same cell printing a few digits, or tagged as exact, passes
    assert nbcheck.problems(planted("...", f"{value:.10f}\n")) == []
    tagged = planted("...", repr(value) + "\n", tags=[nbcheck.EXACT_OUTPUT_TAG])
    assert nbcheck.problems(tagged) == []


def test_nbcheck_reads_every_text_output_but_no_images():
    nb = planted("...", "ok\n")
    long = "0.30000000000000004"
    nb.cells[0].outputs = [
        nbformat.v4.new_output("execute_result", data={"text/html": f"<b>{long}</b>"}),
        nbformat.v4.new_output("display_data", data={"image/svg+xml": long}),
    ]
    (problem,) = nbcheck.problems(nb)
    assert long in problem


@pytest.mark.parametrize(
    ("text", "found"),
    [
        ("-1.8697699999999997", [("-1.8697699999999997", 17)]),
        ("1.0000000000000002e+17 GB", [("1.0000000000000002e+17", 17)]),
        ("4.440892098500626e-16", [("4.440892098500626e-16", 16)]),
        ("0.000123456789012345", [("0.000123456789012345", 15)]),
        ("99.9999999999999", [("99.9999999999999", 15)]),
        ("99.999999999999", []),  # 14 digits
        ("1.2e-16 0.8235294118 -14.000000", []),  # few digits, or padded
        ("id 123456789012345678, Python 3.11.7.12345678901234", []),  # no floats
    ],
)
def test_long_floats_counts_significant_digits(text, found):
    out = nbformat.v4.new_output("stream", name="stdout", text=text)
    assert nbcheck.long_floats([out]) == found


# -- slide cells (issue 17) ------------------------------------------------------


def slide_notebook(source: str, cell_id: str = "s05-x", slide_type: str = "skip"):
    nb = small_copy()
    cell = nbformat.v4.new_markdown_cell(source, id=cell_id)
    cell.metadata["slideshow"] = {"slide_type": slide_type}
    nb.cells = [cell]
    return nb


GOOD_SLIDE = "```{slide} One idea\n:label: s05-x\n\n- a bullet\n```"


@pytest.mark.parametrize(
    "source, cell_id, slide_type, message",
    [
        (GOOD_SLIDE, "s05-x", "skip", None),
        (GOOD_SLIDE, "s05-y", "skip", "cell id should be the slide label 's05-x'"),
        (GOOD_SLIDE, "s05-x", "slide", "slide_type 'skip'"),
        (GOOD_SLIDE.replace(":label: s05-x\n", ""), "s05-x", "skip", "no :label:"),
        (GOOD_SLIDE + "\n\nBook text after it.", "s05-x", "skip", "nothing else"),
        (GOOD_SLIDE + "\n\n" + GOOD_SLIDE, "s05-x", "skip", "one {slide} directive"),
        (
            ":::{admonition} Speaker notes\n:class: dropdown\n\nSay this.\n:::",
            "n1",
            "notes",
            "'Speaker notes' box",
        ),
    ],
)
def test_nbcheck_slide_cells(source, cell_id, slide_type, message):
    found = nbcheck.problems(slide_notebook(source, cell_id, slide_type))
    if message is None:
        assert found == []
    else:
        assert len(found) == 1 and message in found[0], found


def test_every_chapter_has_slides_and_no_speaker_notes_boxes():
    for path in sorted((ROOT / "book").glob("[0-9][0-9]_*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        sources = [c.source for c in nb.cells if c.cell_type == "markdown"]
        assert any(nbcheck.SLIDE_START.search(s) for s in sources), path.name
        assert not any(nbcheck.SPEAKER_NOTES.search(s) for s in sources), path.name
