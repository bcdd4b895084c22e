"""Headless Chromium for printing the decks and for the browser tests.

One place for how the browser is started (Debian's Chromium, never a
Playwright download) and for how the network is cut off, so the PDF handouts
and the tests see the pages exactly as an offline reader does.
"""

from __future__ import annotations

import os
import sys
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
