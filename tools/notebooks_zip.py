"""A zip of the book's notebooks with the package they import, for download.

The book's index page links to ``rlnotes-notebooks.zip`` in the HTML output;
the book build (``tools/sphinx_offline.py``) writes it when it finishes, so
every build carries the notebooks it was built from. The notebooks import
``rlnotes``, so the zip holds the package source and what installs it too:

    rlnotes-notebooks/README.md, pyproject.toml, requirements.lock,
    references.bib, book/*.ipynb (the chapters of _toc.yml), src/rlnotes/*.py

Unzip, ``python -m venv .venv && .venv/bin/pip install -r requirements.lock
-e .``, then open ``book/`` in Jupyter. The archive is deterministic: the
same files give the same bytes (sorted names, fixed timestamps and modes).

Usage: ``python -m tools.notebooks_zip OUT.zip`` (from the repository).
"""

from __future__ import annotations

import sys
import zipfile
from pathlib import Path

from tools.toc import toc_docnames

ROOT = Path(__file__).resolve().parents[1]

ZIP_NAME = "rlnotes-notebooks.zip"
FOLDER = "rlnotes-notebooks"
#: Files next to the notebooks that make them runnable.
EXTRA_FILES = ("README.md", "pyproject.toml", "requirements.lock", "references.bib")
#: 1980-01-01, the earliest time a zip entry can carry.
EPOCH = (1980, 1, 1, 0, 0, 0)


def toc_notebooks(root: Path) -> list[Path]:
    """The notebook chapters listed in ``root/_toc.yml``, in its order."""
    toc_file = Path(root) / "_toc.yml"
    if not toc_file.is_file():
        raise FileNotFoundError(f"{toc_file} is missing")
    notebooks = [Path(root) / f"{name}.ipynb" for name in toc_docnames(toc_file)]
    return [nb for nb in notebooks if nb.is_file()]


def members(root: Path) -> list[tuple[str, Path]]:
    """``(name in the zip, file)`` pairs, sorted by name."""
    root = Path(root)
    files = toc_notebooks(root)
    if not files:
        raise ValueError(f"_toc.yml in {root} lists no notebooks")
    files += [root / name for name in EXTRA_FILES if (root / name).is_file()]
    files += sorted((root / "src" / "rlnotes").rglob("*.py"))
    pairs = {f"{FOLDER}/{f.relative_to(root).as_posix()}": f for f in files}
    return sorted(pairs.items())


def write_zip(root: Path, out: Path) -> Path:
    """Write the notebooks zip of the repository at ``root`` to ``out``."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(out, "w") as archive:
        for name, path in members(root):
            info = zipfile.ZipInfo(name, date_time=EPOCH)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            info.create_system = 3  # unix, so the mode above is honoured
            archive.writestr(info, path.read_bytes(), compresslevel=9)
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    print(f"wrote {write_zip(ROOT, Path(argv[0]))}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
