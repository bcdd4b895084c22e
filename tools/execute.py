"""Execute notebooks and store their outputs, writing each file atomically.

``make execute`` runs this on every notebook in book/. Each notebook is executed with
the same settings as ``jupyter nbconvert --to notebook --execute --inplace``
(kernel ``python3``, 600 s per cell, no timing metadata, the notebook's folder as
the working directory), written to a temporary file next to it and then renamed
over it (``os.replace``): a run killed half-way leaves the old notebook whole,
never a truncated one. A notebook whose execution fails is left untouched.

Prints the seconds each notebook took and the total.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import nbformat
from nbconvert.preprocessors import ExecutePreprocessor

KERNEL = "python3"
TIMEOUT = 600  # seconds per cell


def execute(path: Path) -> float:
    """Execute ``path`` in place (atomically); return the seconds it took."""
    nb = nbformat.read(path, as_version=4)
    start = time.perf_counter()
    ExecutePreprocessor(
        kernel_name=KERNEL, timeout=TIMEOUT, record_timing=False
    ).preprocess(nb, {"metadata": {"path": str(path.parent)}})
    seconds = time.perf_counter() - start
    write_atomically(nb, path)
    return seconds


def write_atomically(nb: nbformat.NotebookNode, path: Path) -> None:
    """Write ``nb`` to a temporary file in ``path``'s folder, then rename it."""
    fd, tmp = tempfile.mkstemp(
        dir=path.parent, prefix=f".{path.stem}.", suffix=".ipynb.tmp"
    )
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            nbformat.write(nb, f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, path.stat().st_mode & 0o777 if path.exists() else 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="+", type=Path)
    args = parser.parse_args(argv)
    total = 0.0
    for path in args.notebooks:
        seconds = execute(path)
        total += seconds
        print(f"{path}: {seconds:.1f} s", flush=True)
    print(f"total: {total:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
