"""Copy the pinned web assets into the built book and decks.

The versions are pinned in ``package.json``/``package-lock.json`` and installed
with ``npm ci`` into ``node_modules/``; this module copies only the files the
pages load, so ``_build/html`` works from ``file://`` with no network.

Usage: ``python -m tools.web_assets OUTDIR`` copies MathJax into
``OUTDIR/_static/mathjax`` and reveal.js into ``OUTDIR/slides/assets``.
"""

from __future__ import annotations

import json
import re
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NODE_MODULES = ROOT / "node_modules"
LOCK = ROOT / "package-lock.json"

#: The MathJax 3 component every page loads (TeX and MathML in, HTML-CSS out).
MATHJAX_COMPONENT = "tex-mml-chtml.js"
#: What that component may load later: fonts, TeX extensions pulled in by
#: ``autoload`` or ``\require``, and the menu's accessibility tools.
MATHJAX_PARTS = (
    MATHJAX_COMPONENT,
    "output/chtml/fonts/woff-v2",
    "input/tex/extensions",
    "input/mml/extensions",
    "a11y",
    "ui",
    "sre",
    "adaptors",
)
#: URL of the component relative to the HTML output root (Sphinx's mathjax_path
#: is relative to ``_static``).
MATHJAX_PATH = f"mathjax/{MATHJAX_COMPONENT}"

#: Reveal themes that use no web fonts (their @import is a local file).
REVEAL_THEME = "white"
REVEAL_PARTS = (
    "LICENSE",
    "dist/reveal.css",
    "dist/reveal.js",
    "plugin/notes/notes.js",
    "dist/theme/fonts",
)


def locked_version(package: str) -> str:
    """Return the version of ``package`` pinned in package-lock.json."""
    lock = json.loads(LOCK.read_text(encoding="utf-8"))
    entry = lock.get("packages", {}).get(f"node_modules/{package}")
    if entry is None:
        raise ValueError(f"{package!r} is not in {LOCK.name}")
    return entry["version"]


def package_dir(package: str) -> Path:
    """Return the installed package folder, checking it is the locked version.

    Raises a clear error when ``npm ci`` has not been run or is stale, rather
    than building pages that silently miss their scripts.
    """
    folder = NODE_MODULES / package
    meta = folder / "package.json"
    if not meta.is_file():
        raise FileNotFoundError(
            f"{folder} is missing: run `npm ci` (or `make book`) to install the "
            "pinned web assets"
        )
    installed = json.loads(meta.read_text(encoding="utf-8"))["version"]
    wanted = locked_version(package)
    if installed != wanted:
        raise RuntimeError(
            f"node_modules has {package} {installed} but package-lock.json pins "
            f"{wanted}: run `npm ci`"
        )
    return folder


def _copy(src: Path, dest: Path) -> None:
    if src.is_dir():
        shutil.copytree(src, dest, dirs_exist_ok=True)
    else:
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dest)


def vendor_mathjax(static_dir: Path) -> Path:
    """Copy MathJax 3 into ``static_dir/mathjax``; return the component path."""
    src = package_dir("mathjax") / "es5"
    dest = Path(static_dir) / "mathjax"
    for part in MATHJAX_PARTS:
        _copy(src / part, dest / part)
    _copy(src.parent / "LICENSE", dest / "LICENSE")
    return dest / MATHJAX_COMPONENT


def vendor_reveal(dest: Path, theme: str = REVEAL_THEME) -> Path:
    """Copy reveal.js (core, notes plugin, ``theme``) into ``dest/reveal.js``.

    Raises ValueError for a theme that imports fonts from the web.
    """
    src = package_dir("reveal.js")
    theme_css = src / "dist" / "theme" / f"{theme}.css"
    if not theme_css.is_file():
        raise ValueError(f"reveal.js has no theme {theme!r}")
    remote = re.findall(r"@import\s+url\(\s*['\"]?(https?:|//)", theme_css.read_text())
    if remote:
        raise ValueError(
            f"reveal.js theme {theme!r} loads web fonts; use white, black or serif"
        )
    out = Path(dest) / "reveal.js"
    for part in (*REVEAL_PARTS, f"dist/theme/{theme}.css"):
        _copy(src / part, out / part)
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    outdir = Path(argv[0])
    print(f"vendored {vendor_mathjax(outdir / '_static')}")
    print(f"vendored {vendor_reveal(outdir / 'slides' / 'assets')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
