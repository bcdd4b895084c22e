"""Headless Chromium for printing the book and the decks, and for the browser tests.

One place for how the browser is started (Debian's Chromium, never a
Playwright download), for how the network is cut off, so the PDFs and the
tests see the pages exactly as an offline reader does, and for printing pages
to PDF (``print_pages``: one browser for every PDF, two pages at a time).
"""

from __future__ import annotations

import os
import sys
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlsplit

CHROMIUM = Path(os.environ.get("RLNOTES_CHROMIUM", "/usr/bin/chromium"))
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
)
#: Set to 1 (as .ci/run does) to make a missing browser an error, not a skip.
REQUIRE_ENV = "RLNOTES_REQUIRE_BROWSER"
LOCAL_SCHEMES = {"file", "data", "blob", "about"}
LOCAL_HOSTS = {"127.0.0.1", "localhost", "::1"}


def browser_required() -> bool:
    """Whether the environment asks for browser checks to run, not skip."""
    return os.environ.get(REQUIRE_ENV, "") == "1"


def missing_browser() -> str | None:
    """Return why Chromium + Playwright cannot run here, or None if they can."""
    if not CHROMIUM.is_file():
        return f"{CHROMIUM} not found (install it with `apt-get install chromium`)"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "the playwright Python package is not installed (run `make venv`)"
    return None


def unavailable(target: str, skipped: str) -> int | None:
    """``None`` if Chromium can run; else say so and return the exit code.

    Without Chromium a print target is skipped (exit 0, ``skipped`` says what is
    left out), unless ``RLNOTES_REQUIRE_BROWSER=1`` makes it a failure (exit 1).
    """
    missing = missing_browser()
    if missing is None:
        return None
    if browser_required():
        print(f"{target}: cannot print: {missing}", file=sys.stderr)
        return 1
    print(f"{target}: SKIPPED, {missing}; {skipped}")
    return 0


def is_local(url: str) -> bool:
    """True for URLs that stay on this machine (files, loopback servers)."""
    parts = urlsplit(url)
    return parts.scheme in LOCAL_SCHEMES or parts.hostname in LOCAL_HOSTS


@dataclass
class NetworkLog:
    """Requests a page tried to send off the machine (all of them aborted)."""

    blocked: list[str] = field(default_factory=list)


def block_network(context) -> NetworkLog:
    """Abort every non-local request made in a Playwright browser context."""
    log = NetworkLog()

    def handle(route) -> None:
        url = route.request.url
        if is_local(url):
            route.continue_()
        else:
            log.blocked.append(url)
            route.abort()

    context.route("**/*", handle)
    return log


def launch(playwright):
    """Start Debian's Chromium headless with the project's fixed flags."""
    return playwright.chromium.launch(
        executable_path=str(CHROMIUM), args=list(FLAGS), headless=True
    )


@dataclass
class PrintJob:
    """One page to print to PDF: where it is, how it is laid out, when it is ready.

    ``ready`` is a JavaScript expression (or function) that becomes truthy
    when the page is laid out for printing; ``init_script`` runs before the
    page's own scripts (e.g. to catch an event). ``pdf`` holds Playwright's
    ``page.pdf`` options; ``media`` is emulated before printing when given.
    """

    url: str
    target: Path
    viewport: dict
    ready: str
    init_script: str | None = None
    media: str | None = None
    pdf: dict = field(default_factory=dict)
    timeout_ms: float = 300_000


#: How many pages are laid out at the same time (Chromium runs each page's
#: scripts in its own renderer process, so two use both cores).
PARALLEL = int(os.environ.get("RLNOTES_PRINT_PARALLEL", "2"))


def _start(chromium, job: PrintJob):
    """Open ``job``'s page in a fresh context with the network cut off."""
    context = chromium.new_context(viewport=job.viewport)
    context.set_default_timeout(job.timeout_ms)
    log = block_network(context)
    page = context.new_page()
    if job.init_script:
        page.add_init_script(job.init_script)
    # "commit" returns once the navigation starts: the page goes on loading
    # and typesetting while the other pages in flight are printed
    page.goto(job.url, wait_until="commit", timeout=job.timeout_ms)
    return context, page, log


def _finish(job: PrintJob, context, page, log) -> Path:
    try:
        page.wait_for_load_state("load", timeout=job.timeout_ms)
        page.wait_for_function(job.ready, timeout=job.timeout_ms)
        page.evaluate("document.fonts.ready.then(() => true)")
        if job.media:
            page.emulate_media(media=job.media)
        job.target.parent.mkdir(parents=True, exist_ok=True)
        page.pdf(path=str(job.target), **job.pdf)
    finally:
        context.close()
    if log.blocked:
        raise RuntimeError(f"printing {job.url} tried to load {log.blocked}")
    return job.target


def print_pages(jobs, parallel: int = PARALLEL, done=None) -> list[Path]:
    """Print every ``PrintJob`` with one headless Chromium, ``parallel`` at a time.

    Pages are started in order and printed in order; ``done(job)`` is called
    after each PDF is written (to report progress). Returns the PDFs written.
    """
    from playwright.sync_api import sync_playwright

    if parallel < 1:
        raise ValueError(f"parallel must be at least 1, not {parallel}")
    pending, in_flight, written = deque(jobs), deque(), []
    with sync_playwright() as p:
        chromium = launch(p)
        try:
            while pending or in_flight:
                while pending and len(in_flight) < parallel:
                    job = pending.popleft()
                    in_flight.append((job, *_start(chromium, job)))
                job, context, page, log = in_flight.popleft()
                written.append(_finish(job, context, page, log))
                if done is not None:
                    done(job)
        finally:
            for _job, context, _page, _log in in_flight:
                context.close()
            chromium.close()
    return written
