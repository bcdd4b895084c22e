"""Words per chapter: prose (markdown a reader reads), speaker notes, exercises.

Prose is every markdown cell that is not a speaker-notes cell, with code fences,
directive option lines, display math and MyST roles removed; the reading time
assumes 200 words a minute. Folded dropdowns and exercise solutions count as
prose: a reader may open them.

Usage: ``python -m tools.wordcount book/*.ipynb``
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

WORDS_PER_MINUTE = 200


def words(text: str) -> int:
    """Count the words of one markdown cell, without code, options, math, roles."""
    text = re.sub(r"```.*?```", " ", text, flags=re.S)  # fenced code
    text = re.sub(r"^\s*:[\w-]+:.*$", " ", text, flags=re.M)  # directive options
    text = re.sub(r"\$\$.*?\$\$", " ", text, flags=re.S)  # display math
    text = re.sub(r"\{[\w:-]+\}`[^`]*`", " x ", text)  # roles count as one word
    return len(re.findall(r"[A-Za-z][A-Za-z'’-]*", text))


def count(path: str | Path) -> tuple[int, int, int]:
    """Return (prose words, speaker-note words, exercises) of a notebook."""
    nb = json.loads(Path(path).read_text(encoding="utf-8"))
    prose = notes = exercises = 0
    for cell in nb["cells"]:
        if cell["cell_type"] != "markdown":
            continue
        src = "".join(cell["source"])
        kind = cell.get("metadata", {}).get("slideshow", {}).get("slide_type")
        exercises += len(re.findall(r"^[`:]{3,}\{exercise\}", src, flags=re.M))
        if kind == "notes":
            notes += words(src)
        else:
            prose += words(src)
    return prose, notes, exercises


def main(paths: list[str]) -> int:
    print(f"{'notebook':34} {'prose':>6} {'notes':>6} {'ex':>3} {'min':>4}")
    for path in paths:
        prose, notes, exercises = count(path)
        minutes = prose / WORDS_PER_MINUTE
        name = Path(path).name
        print(f"{name:34} {prose:6d} {notes:6d} {exercises:3d} {minutes:4.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
