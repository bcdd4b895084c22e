"""`make lab`: the book's notebooks in JupyterLab with RISE, from the venv.

A lecturer presents a chapter as a RISE slideshow inside JupyterLab (the
"Render as slideshow" button of the notebook toolbar, or Alt+R) and can run a
cell mid-slide. Everything comes from ``.venv`` (jupyterlab and jupyterlab-rise
are pinned in requirements.lock), and nothing is fetched from the web: the news
feed and the update check are off, so the lab works offline in a lecture hall.

Usage: ``python -m tools.lab [JUPYTER-LAB-OPTIONS...]`` (what ``make lab``
runs; ``make lab LAB_FLAGS="--port 8899 --no-browser"`` passes options on).
The test in tests/browser/test_lab.py starts the same command headless.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
NOTEBOOK_DIR = ROOT / "book"

#: Options that keep JupyterLab from reaching the network on its own: no news
#: feed, no update check, an extension manager that never queries PyPI.
OFFLINE_OPTIONS = (
    "--LabApp.news_url=None",
    "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
    "--LabApp.extension_manager=readonly",
)


def lab_command(*options: str, notebook_dir: Path = NOTEBOOK_DIR) -> list[str]:
    """The ``jupyter lab`` command line for the book's notebooks.

    ``options`` are passed on to ``jupyter lab`` after the project's own, so
    a caller can add ``--no-browser``, ``--port``, ``--IdentityProvider.token``.
    """
    jupyter = BIN / "jupyter"
    if not jupyter.is_file():
        raise FileNotFoundError(f"{jupyter} is missing: run `make venv` first")
    notebook_dir = Path(notebook_dir)
    if not notebook_dir.is_dir():
        raise ValueError(f"notebook_dir {notebook_dir} is not a folder")
    for option in options:
        if not isinstance(option, str):
            raise TypeError(f"options must be strings, not {type(option).__name__}")
    # containers and CI run as root, which jupyter-server refuses by default
    as_root = ["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
    return [
        str(jupyter),
        "lab",
        f"--ServerApp.root_dir={notebook_dir}",
        *OFFLINE_OPTIONS,
        *as_root,
        *options,
    ]


def lab_environment(base: dict[str, str] | None = None) -> dict[str, str]:
    """Environment for the server: the venv's kernels first, a fixed hash seed."""
    env = dict(os.environ if base is None else base)
    env.setdefault("JUPYTER_PREFER_ENV_PATH", "1")
    env.setdefault("PYTHONHASHSEED", "0")
    return env


def main(argv: list[str]) -> int:
    command = lab_command(*argv)
    print("lab:", " ".join(command), flush=True)
    os.execve(command[0], command, lab_environment())
    return 0  # not reached


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
