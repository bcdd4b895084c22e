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
- Every chapter that is a notebook gets links to its slide deck and PDF
  handout (built by ``tools/slides.py`` into ``slides/``) under its title.

Loaded through ``sphinx.local_extensions`` in ``_config.yml``.
"""

from __future__ import annotations

import html
import json
import posixpath
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.environment.collectors.toctree import TocTreeCollector
from sphinx.errors import ConfigError, ExtensionError
from sphinx.util.docutils import SphinxDirective

from tools import notebooks_zip, web_assets
from tools.toc import chapter_number

SLIDES_SUBDIR = "slides"
HERE = Path(__file__).resolve().parent
#: Style sheet, scripts and favicon of the book (added to html_static_path).
ASSETS = HERE / "book_assets"
#: Template overrides (e.g. the search field's accessible name).
TEMPLATES = HERE / "book_templates"
#: Text of every page for the search previews, written next to the search page.
SEARCH_TEXT_JS = "rlnotes-search-text.js"


def _renumber(number, chapters: dict[int, int | None]):
    """``number`` (a tuple or list from Sphinx) with its chapter replaced."""
    if not number:
        return number
    chapter = chapters.get(number[0], number[0])
    if chapter is None:
        return None
    return type(number)([chapter, *number[1:]])


def _number_chapters_by_file(app, env) -> list[str]:
    """Give chapters the numbers of their files, then renumber the figures.

    Runs on ``env-get-updated`` after Sphinx's toctree collector (priority
    500), which numbered the chapters 1, 2, ... in toctree order: each
    top-level number is replaced by the chapter's file prefix (or dropped for
    a page without one), in ``env.toc_secnumbers`` and in the ``secnumber``
    of the toc and title nodes that the sidebar and headings print. Figure,
    table, equation, exercise and proof numbers are derived from the section
    numbers, so they are assigned again afterwards.
    """
    chapters: dict[int, int | None] = {}
    for docname, secnums in env.toc_secnumbers.items():
        own = secnums.get("")
        if own and len(own) == 1:
            chapters[own[0]] = chapter_number(docname)
    if not chapters:
        return []
    changed = []
    for docname in list(env.toc_secnumbers):
        secnums = env.toc_secnumbers[docname]
        own = secnums.get("")
        if own and chapters.get(own[0], own[0]) is None:
            del env.toc_secnumbers[docname]  # e.g. references: not numbered
        else:
            # (anchors past the toctree's depth have () or None: kept as is)
            env.toc_secnumbers[docname] = {
                a: _renumber(n, chapters) for a, n in secnums.items()
            }
        for ref in env.tocs[docname].findall(nodes.reference):
            if ref.get("secnumber"):
                ref["secnumber"] = _renumber(ref["secnumber"], chapters)
        title = env.titles.get(docname)
        if title is not None and title.get("secnumber"):
            title["secnumber"] = _renumber(title["secnumber"], chapters)
        changed.append(docname)
    return changed + TocTreeCollector().assign_figure_numbers(env)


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
    # One search box: the sidebar's field (and the header's magnifier where
    # the sidebar is folded away), not also pydata's top navbar field.
    config.html_theme_options = {**config.html_theme_options, "navbar_persistent": []}
    config.html_static_path = [*config.html_static_path, str(ASSETS)]
    config.templates_path = [str(TEMPLATES), *config.templates_path]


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
    context["body"] = _accessible(context["body"])
    if not str(app.env.doc2path(pagename)).endswith(".ipynb"):
        return
    if chapter_number(pagename) is None:  # an unnumbered notebook has no deck
        return
    name = posixpath.basename(pagename)
    deck = context["pathto"](f"{SLIDES_SUBDIR}/{name}.slides.html", 1)
    pdf = context["pathto"](f"{SLIDES_SUBDIR}/{name}.pdf", 1)
    notes = context["pathto"](f"{SLIDES_SUBDIR}/{name}-notes.pdf", 1)
    links = (
        '<p class="rlnotes-deck-links">'
        f'<a class="rlnotes-deck-link" href="{deck}">Slides</a> · '
        f'<a class="rlnotes-pdf-link" href="{pdf}">PDF handout</a> · '
        f'<a class="rlnotes-notes-link" href="{notes}">PDF with speaker notes</a></p>'
    )
    body = context["body"]
    end = body.find("</h1>")
    at = end + len("</h1>") if end >= 0 else 0
    context["body"] = body[:at] + links + body[at:]


#: Markup of other extensions that axe-core reports as serious or critical,
#: and what replaces it:
#: - myst-nb's folded cells ("Show code cell output") are labelled "Toggle
#:   hidden content", a name that leaves out their visible text
#:   (label-content-name-mismatch): the visible text names them.
#: - docutils' bibliography is a role="list" of role="doc-biblioentry"
#:   entries, a role ARIA 1.2 deprecated and no longer a list item
#:   (aria-required-children): the entries become list items.
_ACCESSIBLE = (
    ('<summary aria-label="Toggle hidden content">', "<summary>"),
    ('role="doc-biblioentry"', 'role="listitem"'),
)


def _accessible(body: str) -> str:
    for old, new in _ACCESSIBLE:
        body = body.replace(old, new)
    return body


def _search_page(app, pagename, templatename, context, doctree) -> None:
    """The search page ships the text of every page (see ``_search_text``)."""
    if pagename == "search":
        app.add_js_file(SEARCH_TEXT_JS, defer="defer", priority=800)
        app.add_js_file("rlnotes-search.js", defer="defer", priority=810)


class slide(nodes.General, nodes.Element):
    """A slide of the chapter's deck, hidden on the book page."""


#: Options of the ``slide`` directive, written as ``data-`` attributes.
SLIDE_OPTIONS = ("show", "frames", "demo")


class SlideDirective(SphinxDirective):
    """``{slide} Heading``: the text of one slide, kept next to the book text.

    The body (a few bullets, an equation) is rendered by Sphinx like any other
    MyST, and hidden on the page; ``tools/slides.py`` cuts the decks out of
    the built chapter, with the book text up to the next slide as the speaker
    notes. Options: ``:label:`` (required, the slide's id ``slide-LABEL``),
    ``:show:`` ids of the book's figures, equations or boxes to show on the
    slide, ``:frames:`` the tag of a code cell whose images are shown one after
    the other (an animation in fragments), ``:demo:`` the tag of a code cell
    shown with its output, ``:fragments:`` bullets one at a time.
    """

    required_arguments = 1
    final_argument_whitespace = True
    has_content = True
    option_spec = {
        "label": directives.unchanged_required,
        "show": directives.unchanged,
        "frames": directives.unchanged,
        "demo": directives.unchanged,
        "fragments": directives.flag,
    }

    def run(self):
        label = self.options.get("label", "").strip()
        if not label:
            raise self.error("a slide needs a :label:")
        node = slide(ids=[f"slide-{label}"], classes=["rl-slide"])
        for option in SLIDE_OPTIONS:
            if self.options.get(option):
                node[option] = " ".join(self.options[option].split())
        node["fragments"] = "fragments" in self.options
        title, messages = self.state.inline_text(self.arguments[0], self.lineno)
        node += nodes.paragraph("", "", *title, classes=["rl-slide-title"])
        self.state.nested_parse(self.content, self.content_offset, node)
        return [node, *messages]


def _visit_slide_html(translator, node) -> None:
    attributes = {
        f"data-{option}": node[option] for option in SLIDE_OPTIONS if node.get(option)
    }
    if node.get("fragments"):
        attributes["data-fragments"] = "true"
    translator.body.append(
        translator.starttag(
            node, "div", CLASS="rl-slide", hidden="hidden", **attributes
        )
    )


def _depart_slide_html(translator, node) -> None:
    translator.body.append("</div>\n")


def _skip_slide(translator, node) -> None:
    raise nodes.SkipNode


#: Nodes whose text is not prose: code, cell outputs, raw HTML, comments.
_SKIP_NODES = (
    nodes.literal_block,
    nodes.raw,
    nodes.comment,
    nodes.system_message,
    slide,
)
_SKIP_ELEMENTS = {"cell_code_source", "cell_code_output"}


def _prose(node) -> str:
    """The readable text under ``node`` as HTML: sections kept, math as TeX.

    Math is kept as ``\\(...\\)`` (display math too) so that the search page
    can typeset it in the preview, as MathJax does on the page itself.
    """
    if isinstance(node, nodes.Text):
        return html.escape(str(node), quote=False)
    if isinstance(node, _SKIP_NODES) or node.get("nb_element") in _SKIP_ELEMENTS:
        return ""
    if isinstance(node, nodes.math | nodes.math_block):
        tex = " ".join(node.astext().split())
        return html.escape(f" \\({tex}\\) ", quote=False)
    inner = "".join(_prose(child) for child in node.children)
    if isinstance(node, nodes.section) and node["ids"]:
        return f'<section id="{html.escape(node["ids"][0])}">{inner}</section>'
    if isinstance(node, nodes.TextElement):
        return inner + " "
    return inner


def _search_text(app) -> dict[str, str]:
    """Per page, the prose the search previews quote (``{docname: html}``)."""
    env = app.env
    return {
        docname: _prose(env.get_and_resolve_doctree(docname, app.builder))
        for docname in sorted(env.found_docs)
    }


def _finish(app, exception) -> None:
    if exception is not None or app.builder.format != "html":
        return
    outdir = Path(app.outdir)
    web_assets.vendor_mathjax(outdir / "_static")
    text = json.dumps(_search_text(app), ensure_ascii=False, sort_keys=True)
    (outdir / "_static" / SEARCH_TEXT_JS).write_text(
        f"window.RLNOTES_SEARCH_TEXT = {text};\n", encoding="utf-8"
    )
    notebooks_zip.write_zip(Path(app.srcdir), outdir / notebooks_zip.ZIP_NAME)


def setup(app):
    app.add_node(
        slide,
        html=(_visit_slide_html, _depart_slide_html),
        latex=(_skip_slide, None),
        text=(_skip_slide, None),
        man=(_skip_slide, None),
        texinfo=(_skip_slide, None),
    )
    app.add_directive("slide", SlideDirective)
    app.connect("config-inited", _check_config)
    # after the toctree collector (500) has numbered the toctree
    app.connect("env-get-updated", _number_chapters_by_file, priority=900)
    # MathJax on every page, so the search previews can typeset their math
    app.set_html_assets_policy("always")
    app.add_css_file("rlnotes.css", priority=900)
    # before _page_context, which copies the page's script list
    app.connect("html-page-context", _search_page, priority=400)
    app.connect("html-page-context", _page_context)
    app.connect("build-finished", _finish)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
