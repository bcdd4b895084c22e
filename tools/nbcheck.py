"""Check (or fix) that the stored notebooks in book/ are clean and reproducible.

Checked for every notebook:

* the kernelspec is the canonical ``python3`` one (so the project's venv kernel
  is used by ``make execute`` and nbval);
* no cell stores execution timing metadata (``metadata.execution``);
* every cell has an ``id`` (nbformat >= 4.5 would otherwise invent random ones);
* code cells were run top to bottom in one session (execution counts 1, 2, ...);
* printed output is one stream output per stream and cell: ipykernel flushes
  stdout every 0.2 s, so under load one ``print`` can arrive split in two, which
  would make re-execution differ;
* every code cell with source has stored outputs, unless it is tagged
  ``no-output`` (cell metadata ``"tags": ["no-output"]``): a cell that prints
  nothing on purpose (imports, definitions). Otherwise a notebook saved without
  its outputs (``nbstripout --keep-count``) would pass nbval, which then has
  nothing to compare. A ``no-output`` cell that does have outputs is reported
  too (the tag is stale);
* no stored output prints a float with ``LONG_FLOAT_DIGITS`` (15) or more
  significant digits: such digits come out of summation order, BLAS, LAPACK or
  libm and differ from one CPU to the next, so nbval would fail on another
  machine. Print a few digits, or a bound (``max |row sum - 1| < 1e-12``). A
  cell whose long digits are the point (IEEE arithmetic done in plain Python,
  the same on every machine, e.g. the lecture's own printed returns) carries
  the cell tag ``exact-output``. Text outputs are read (stream text, and every
  ``text/*`` representation), images are not;
* a figure cell (``metadata.mystnb.figure``) has a ``name``, a ``caption`` and
  its alt text where myst-nb reads it, ``metadata.mystnb.image.alt``: an alt
  text anywhere else is silently ignored and the page shows the file name;
* a slide cell (a markdown cell with a ``{slide}`` directive, tools/slides.py)
  holds that one directive and nothing else, has the cell id of its
  ``:label:`` and is ``skip`` for RISE; no cell is a "Speaker notes" box (the
  notes of a slide are the book text after it).

Checked for every notebook and markdown page (``.md``) given: each symbol that
has a MathJax macro in ``_config.yml`` is written with it (``\\E``, not
``\\mathbb{E}``), as ``tools/macros.py --check`` reports; ``tools/macros.py
--fix`` rewrites them (``--fix`` here does not).

``--fix`` rewrites the kernelspec, drops timing metadata and merges split
streams; it is run by
``make execute`` right after the notebooks are re-executed.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import nbformat

from tools import macros

NO_OUTPUT_TAG = "no-output"
EXACT_OUTPUT_TAG = "exact-output"
LONG_FLOAT_DIGITS = 15

# A decimal float as Python, numpy and pandas print one: digits with a point
# and/or an exponent, not part of a longer word or number (ids, versions).
_FLOAT = re.compile(
    r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+(?=[eE]))(?:[eE][-+]?\d+)?(?![\w.])"
)

KERNELSPEC = {
    "display_name": "Python 3 (ipykernel)",
    "language": "python",
    "name": "python3",
}


#: A slide cell: one ``{slide}`` directive (backtick or colon fence), nothing else.
_SLIDE = re.compile(
    r"\A(`{3,}|:{3,})\{slide\}[^\n]*\n(?P<body>.*?)^\1[ \t]*\Z", re.M | re.S
)
SLIDE_START = re.compile(r"^(`{3,}|:{3,})\{slide\}", re.M)
_LABEL = re.compile(r"^:label:\s*(\S+)\s*$", re.M)
SPEAKER_NOTES = re.compile(r"^:{3,}\{admonition\}\s*Speaker notes", re.M)


def _slide_problems(i: int, cell) -> list[str]:
    """A slide cell's shape (see the module docstring)."""
    name = f"cell {i} (id {cell.get('id')})"
    source = cell.source.strip()
    if SPEAKER_NOTES.search(source):
        return [f"{name} is a 'Speaker notes' box: the slide's notes are the book text"]
    if not SLIDE_START.search(source):
        return []
    match = _SLIDE.match(source)
    if match is None or len(SLIDE_START.findall(source)) != 1:
        return [f"{name}: a slide cell holds one {{slide}} directive and nothing else"]
    label = _LABEL.search(match.group("body"))
    found = []
    if label is None:
        found.append(f"{name}: the slide has no :label:")
    elif label.group(1) != cell.get("id"):
        found.append(
            f"{name}: the cell id should be the slide label {label.group(1)!r}"
        )
    slide_type = cell.get("metadata", {}).get("slideshow", {}).get("slide_type")
    if slide_type != "skip":
        found.append(f"{name}: a slide cell is slide_type 'skip' for RISE")
    return found


def problems(nb: nbformat.NotebookNode) -> list[str]:
    found = []
    if dict(nb.metadata.get("kernelspec", {})) != KERNELSPEC:
        found.append(f"kernelspec is {dict(nb.metadata.get('kernelspec', {}))}")
    expected = 1
    for i, cell in enumerate(nb.cells):
        if "id" not in cell:
            found.append(f"cell {i} has no id")
        if "execution" in cell.get("metadata", {}):
            found.append(f"cell {i} stores execution timing metadata")
        if cell.cell_type == "markdown":
            found += _slide_problems(i, cell)
        if cell.cell_type == "code" and cell.source.strip():
            if cell.execution_count != expected:
                found.append(
                    f"cell {i} has execution_count {cell.execution_count}, "
                    f"expected {expected} (run `make execute`)"
                )
            expected += 1
            if _split_streams(cell.get("outputs", [])):
                found.append(f"cell {i} has split stream outputs (run `make execute`)")
            tagged = NO_OUTPUT_TAG in cell.get("metadata", {}).get("tags", [])
            name = f"cell {i} (id {cell.get('id')})"
            if not cell.get("outputs") and not tagged:
                found.append(
                    f"{name} has no stored output: run `make execute`, or tag it "
                    f"{NO_OUTPUT_TAG!r} if it prints nothing on purpose"
                )
            elif cell.get("outputs") and tagged:
                found.append(
                    f"{name} is tagged {NO_OUTPUT_TAG!r} but has outputs: drop the tag"
                )
            found += _figure_problems(name, cell.get("metadata", {}))
            if EXACT_OUTPUT_TAG not in cell.get("metadata", {}).get("tags", []):
                found += [
                    f"{name} prints {number} ({digits} significant digits, which may "
                    f"depend on the CPU): print fewer digits or a bound, or tag "
                    f"the cell {EXACT_OUTPUT_TAG!r} if the digits are exact"
                    for number, digits in long_floats(cell.get("outputs", []))
                ]
    return found


def significant_digits(number: str) -> int:
    """How many significant digits a printed float has: ``0.0012500`` has 5."""
    mantissa = re.split(r"[eE]", number.lstrip("+-"))[0].replace(".", "")
    return len(mantissa.lstrip("0"))


def long_floats(outputs, limit: int = LONG_FLOAT_DIGITS) -> list[tuple[str, int]]:
    """The printed floats of ``outputs`` with ``limit`` or more significant digits
    (each distinct number once, in order), from stream text and ``text/*`` data."""
    found = {}
    for out in outputs:
        texts = [out.get("text", "")] if out.get("output_type") == "stream" else []
        texts += [
            "".join(value) if isinstance(value, list) else str(value)
            for mime, value in out.get("data", {}).items()
            if mime.startswith("text/")
        ]
        for text in texts:
            for match in _FLOAT.finditer(text):
                digits = significant_digits(match.group())
                if digits >= limit:
                    found.setdefault(match.group(), digits)
    return list(found.items())


def _figure_problems(name: str, metadata) -> list[str]:
    """Contract 2: a figure's name, caption and alt text, where myst-nb reads them."""
    mystnb = metadata.get("mystnb", {})
    if "figure" not in mystnb:
        return []
    figure = mystnb["figure"]
    found = [
        f"{name}: figure metadata has no {key!r}"
        for key in ("name", "caption")
        if not str(figure.get(key, "")).strip()
    ]
    if not str(mystnb.get("image", {}).get("alt", "")).strip():
        where = (
            " (it is under metadata.image, move it into mystnb)"
            if ("image" in metadata)
            else ""
        )
        found.append(f"{name}: figure has no alt text in mystnb.image.alt{where}")
    return found


def _split_streams(outputs) -> bool:
    return any(
        a.output_type == b.output_type == "stream" and a.name == b.name
        for a, b in zip(outputs, outputs[1:], strict=False)
    )


def _merge_streams(outputs) -> list:
    merged = []
    for out in outputs:
        last = merged[-1] if merged else None
        if (
            last is not None
            and out.output_type == last.output_type == "stream"
            and out.name == last.name
        ):
            last.text += out.text
        else:
            merged.append(out)
    return merged


def fix(nb: nbformat.NotebookNode) -> None:
    nb.metadata["kernelspec"] = dict(KERNELSPEC)
    for cell in nb.cells:
        cell.get("metadata", {}).pop("execution", None)
        if cell.cell_type == "code":
            cell.outputs = _merge_streams(cell.outputs)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="+", type=Path)
    parser.add_argument("--fix", action="store_true", help="normalise in place")
    args = parser.parse_args(argv)
    status = 0
    for path in args.notebooks:
        if path.suffix == ".ipynb":
            nb = nbformat.read(path, as_version=4)
            if args.fix:
                fix(nb)
                nbformat.write(nb, path)
            for problem in problems(nb):
                print(f"{path}: {problem}")
                status = 1
        for finding in macros.process(path):
            print(finding)
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
