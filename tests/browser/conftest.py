"""Fixtures for checking the built book and decks in headless Chromium.

The pages come from ``_build/html`` (run ``make book`` first), served by a
loopback HTTP server and also opened from ``file://``. Every request that
would leave the machine is aborted and recorded; console errors are recorded.
Without /usr/bin/chromium the tests are skipped with a message, unless
``RLNOTES_REQUIRE_BROWSER=1`` (set by .ci/run), which makes that a failure.
"""

from __future__ import annotations

import functools
import http.server
import os
import posixpath
import re
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from tools import browser, slides, toc

ROOT = Path(__file__).resolve().parents[2]

HTML = ROOT / "_build" / "html"
SCREENSHOTS = ROOT / "_build" / "screenshots"
VIEWPORT = {"width": 1280, "height": 720}
SCHEMES = ("http", "file")
#: Playwright timeout per action on a page (ms).
TIMEOUT_MS = 120_000
#: When this test run started (the controller's clock, passed on to the xdist
#: workers): screenshot checks refuse files older than that, left by an earlier run.
SESSION_START = float(os.environ.setdefault("RLNOTES_TEST_START", str(time.time())))


@dataclass
class Visit:
    """A page opened with the network cut off, and what went wrong on it."""

    page: object
    blocked: list[str]
    errors: list[str] = field(default_factory=list)


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002
        pass


@pytest.fixture(scope="session")
def chromium():
    missing = browser.missing_browser()
    if missing:
        if browser.browser_required():
            pytest.fail(
                f"{browser.REQUIRE_ENV}=1 but the browser tests cannot run: {missing}",
                pytrace=False,
            )
        pytest.skip(
            f"browser tests skipped: {missing}. "
            f"Set {browser.REQUIRE_ENV}=1 to make this a failure."
        )
    if not (HTML / "index.html").is_file():
        pytest.fail(f"{HTML / 'index.html'} is missing: run `make book` first", False)
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        chrome = browser.launch(p)
        yield chrome
        chrome.close()


@pytest.fixture(scope="session")
def server():
    """Serve _build/html on a loopback port; yields the base URL."""
    handler = functools.partial(_QuietHandler, directory=str(HTML))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}/"
    httpd.shutdown()
    httpd.server_close()


def open_visit(
    chrome,
    base_url: str,
    relpath: str,
    scheme: str = "http",
    query: str = "",
    viewport: dict | None = None,
):
    """Open ``relpath`` of the book with the network cut off.

    Returns ``(visit, context)``; the caller closes the context. Requests that
    would leave the machine are aborted and listed in ``visit.blocked``;
    console errors, page errors and HTTP errors (e.g. a favicon 404) are
    listed in ``visit.errors``.
    """
    if scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {SCHEMES}, not {scheme!r}")
    context = chrome.new_context(viewport=viewport or VIEWPORT)
    # a loaded machine (CI runners, parallel jobs) needs more than the 30 s
    # default to load and typeset a chapter
    context.set_default_timeout(TIMEOUT_MS)
    log = browser.block_network(context)
    visit = Visit(page=None, blocked=log.blocked)

    def on_console(msg):
        if msg.type == "error":
            visit.errors.append(f"console: {msg.text}")

    def on_response(response):
        if response.status >= 400:
            visit.errors.append(f"HTTP {response.status}: {response.url}")

    context.on("console", on_console)
    context.on("weberror", lambda e: visit.errors.append(f"page: {e.error}"))
    context.on("response", on_response)
    page = context.new_page()
    base = base_url if scheme == "http" else HTML.resolve().as_uri() + "/"
    # Tests that need every resource wait for "load" themselves.
    page.goto(base + relpath + query, wait_until="domcontentloaded")
    redirect = _redirect_target(relpath)
    if redirect:
        page.wait_for_url(f"**/{redirect}")
        page.wait_for_load_state("load")
    visit.page = page
    return visit, context


@pytest.fixture
def open_page(chromium, server):
    """Open ``relpath`` of the book over ``scheme`` ("http" or "file")."""
    contexts = []

    def _open(
        relpath: str, scheme: str = "http", query: str = "", viewport=None
    ) -> Visit:
        visit, context = open_visit(chromium, server, relpath, scheme, query, viewport)
        contexts.append(context)
        return visit

    yield _open
    for context in contexts:
        context.close()


def _redirect_target(relpath: str) -> str | None:
    """Where a meta-refresh page (the root index.html) sends the reader."""
    source = HTML / relpath
    if not source.is_file():
        return None
    match = re.search(
        r'http-equiv="refresh"\s+content="\d+;\s*url=([^"]+)"', source.read_text(), re.I
    )
    if not match:
        return None
    return posixpath.normpath(
        posixpath.join(posixpath.dirname(relpath), match.group(1))
    )


def toc_pages() -> list[str]:
    """Pages of the book, relative to _build/html, in _toc.yml order."""
    return [f"{name}.html" for name in toc.toc_docnames(ROOT / "_toc.yml")]


def toc_decks() -> list[slides.Deck]:
    return slides.decks(ROOT)


def pytest_collection_modifyitems(config, items):
    """Group the tests for ``--dist loadgroup`` (``make browser``): one group per
    page load that tests share.

    Every test of a deck (its http and file:// visits) is in that deck's group,
    so each deck is loaded once per scheme on one worker and the decks spread
    over the workers. The book's page reports (``test_book.report``) are
    cached per worker, so a test of one page is in its page's group
    (``book_group``); the few that read several pages' reports mark their
    group themselves. The rest go where there is room.
    """
    for item in items:
        callspec = getattr(item, "callspec", None)
        params = callspec.params if callspec else {}
        deck = params.get("deck_visit") or params.get("file_visit")
        if deck is not None:
            item.add_marker(pytest.mark.xdist_group(f"deck-{deck.name}"))
        elif (
            item.path.name == "test_book.py"
            and "report" in item.fixturenames
            and not item.get_closest_marker("xdist_group")
            and "page" in params
        ):
            item.add_marker(
                pytest.mark.xdist_group(
                    book_group(params["page"], params.get("scheme"))
                )
            )


#: Pages of the book whose reports the tests measure, in a fixed order.
BOOK_PAGES = [*toc_pages(), "index.html", "search.html"]


def book_group(page: str, scheme: str | None = "http") -> str:
    """The xdist group of a book page's tests: the http pages alternate in
    ``BOOK_PAGES`` order between two groups (the chapters' weights, long and
    short, then split about evenly), the file:// checks are a third.
    """
    if page not in BOOK_PAGES:
        raise ValueError(f"{page!r} is not one of the book pages {BOOK_PAGES}")
    if scheme == "file":
        return "book-file"
    return f"book-http-{BOOK_PAGES.index(page) % 2}"
