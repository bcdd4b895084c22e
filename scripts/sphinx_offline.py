"""Sphinx extension: a book that needs no network, with links to the decks.

- MathJax 3 is served from ``_static/mathjax`` (copied from ``node_modules``
  when the build finishes); ``mathjax_path`` must be a local path.
- A page that would load a script or style sheet from another host fails the
  build, naming the page and the URL.
- No console errors from the stock setup: pydata-sphinx-theme gets a valid
  ``default_mode`` page variable (it logs an error for the empty default),
  and sphinx-thebe's assets, added twice by Jupyter Book (a redeclared
  ``const``), are dropped
  when thebe is off (live code needs a remote kernel anyway).
- From ``file://`` the search page lists results without the text snippets
  (fetching a page is refused there and logs errors); served, it shows them.
- Every chapter that is a notebook gets links to its slide deck and PDF
  handout (built by ``scripts/slides.py`` into ``slides/``) under its title.

Loaded through ``sphinx.local_extensions`` in ``_config.yml``.
"""

from __future__ import annotations

import posixpath
import sys
from pathlib import Path

from sphinx.errors import ConfigError, ExtensionError

sys.path.insert(0, str(Path(__file__).resolve().parent))

import web_assets  # noqa: E402

SLIDES_SUBDIR = "slides"


def _check_config(app, config) -> None:
    web_assets.package_dir("mathjax")  # fail early if `npm ci` was not run
    if "://" in config.mathjax_path or config.mathjax_path.startswith("//"):
        raise ConfigError(
            f"mathjax_path {config.mathjax_path!r} is remote; set it to "
            f"{web_assets.MATHJAX_PATH!r} (vendored into _static)"
        )
    # myst-nb would load require.js and the widget manager from CDNs on pages
    # with widget outputs; the book has none, so load nothing.
    if hasattr(config, "nb_ipywidgets_js"):
        config.nb_ipywidgets_js = {}


def _remote(files) -> list[str]:
    names = (getattr(f, "filename", f) for f in files)
    return [
        n for n in names if isinstance(n, str) and ("://" in n or n.startswith("//"))
    ]


def _thebe_on(app) -> bool:
    launch = (app.config.html_theme_options or {}).get("launch_buttons") or {}
    return bool(launch.get("thebe"))


def _is_thebe(asset) -> bool:
    name = getattr(asset, "filename", "") or ""
    body = (getattr(asset, "attributes", None) or {}).get("body", "")
    return "sphinx-thebe" in name or "THEBE_JS_URL" in body


def _page_context(app, pagename, templatename, context, doctree) -> None:
    if not context.get("default_mode"):
        context["default_mode"] = "auto"
    if not _thebe_on(app):
        for key in ("script_files", "css_files"):
            if key in context:
                context[key] = [f for f in context[key] if not _is_thebe(f)]
    remote = _remote(context.get("script_files", [])) + _remote(
        context.get("css_files", [])
    )
    if remote:
        raise ExtensionError(
            f"page {pagename!r} would load {remote} from the network; vendor it"
        )
    if doctree is None or "body" not in context:
        return
    if not str(app.env.doc2path(pagename)).endswith(".ipynb"):
        return
    name = posixpath.basename(pagename)
    deck = context["pathto"](f"{SLIDES_SUBDIR}/{name}.slides.html", 1)
    pdf = context["pathto"](f"{SLIDES_SUBDIR}/{name}.pdf", 1)
    links = (
        '<p class="rlnotes-deck-links">'
        f'<a class="rlnotes-deck-link" href="{deck}">Slides</a> · '
        f'<a class="rlnotes-pdf-link" href="{pdf}">PDF handout</a></p>'
    )
    body = context["body"]
    end = body.find("</h1>")
    at = end + len("</h1>") if end >= 0 else 0
    context["body"] = body[:at] + links + body[at:]


def _vendor(app, exception) -> None:
    if exception is None and app.builder.format == "html":
        web_assets.vendor_mathjax(Path(app.outdir) / "_static")


FILE_SEARCH_JS = (
    'if (location.protocol === "file:" && typeof DOCUMENTATION_OPTIONS !== "undefined")'
    " { DOCUMENTATION_OPTIONS.SHOW_SEARCH_SUMMARY = false; }"
)


def setup(app):
    app.add_js_file(None, body=FILE_SEARCH_JS, priority=210)
    app.connect("config-inited", _check_config)
    app.connect("html-page-context", _page_context)
    app.connect("build-finished", _vendor)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
