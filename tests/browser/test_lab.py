"""`make lab`: a chapter opens in JupyterLab with RISE, offline.

Starts the same command as ``make lab`` (tools/lab.py) headless on a
loopback port with a token, opens one chapter in Chromium with the network
blocked, checks that the notebook renders (its markdown typeset, its code
cells shown) and that RISE's slideshow command is in the notebook toolbar,
then stops the server.
"""

from __future__ import annotations

import os
import secrets
import signal
import socket
import subprocess
import time
import urllib.request
from pathlib import Path

import pytest

from conftest import SCREENSHOTS
from tools import browser, lab

CHAPTER = "01_markov_processes.ipynb"
#: Seconds for the server to answer and (in ms) for the page to show the
#: notebook: JupyterLab renders a notebook's cells a few at a time after its
#: first markdown cell, and on a loaded machine (2 cores, parallel jobs) that
#: takes well over the 30 s Playwright default.
START_TIMEOUT = 120  # s
RENDER_TIMEOUT_MS = 120_000


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def lab_server(tmp_path):
    """The `make lab` server, headless on a loopback port; yields its URL."""
    port, token = _free_port(), secrets.token_hex(16)
    command = lab.lab_command(
        "--no-browser",
        "--ServerApp.ip=127.0.0.1",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}",
    )
    env = lab.lab_environment()
    # settings, workspaces and runtime files of this run stay in tmp_path
    for name in ("JUPYTER_RUNTIME_DIR", "JUPYTERLAB_SETTINGS_DIR",
                 "JUPYTERLAB_WORKSPACES_DIR", "JUPYTER_CONFIG_DIR"):  # fmt: skip
        env[name] = str(tmp_path / name.lower())
    log = (tmp_path / "lab.log").open("w")
    server = subprocess.Popen(
        command, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
    )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + START_TIMEOUT
        while True:
            if server.poll() is not None:
                pytest.fail(f"jupyter lab exited: {(tmp_path / 'lab.log').read_text()}")
            try:
                urllib.request.urlopen(f"{url}/api/status?token={token}", timeout=2)
                break
            except OSError:
                if time.monotonic() > deadline:
                    pytest.fail(f"jupyter lab did not start in {START_TIMEOUT} s")
                time.sleep(0.3)
        yield url, token
    finally:
        server.send_signal(signal.SIGTERM)
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGKILL)
            server.wait(timeout=5)
        log.close()


def test_make_lab_opens_a_chapter_with_rise(chromium, lab_server):
    url, token = lab_server
    context = chromium.new_context(viewport={"width": 1366, "height": 768})
    log = browser.block_network(context)
    errors: list[str] = []
    context.on("weberror", lambda e: errors.append(str(e.error)))
    try:
        page = context.new_page()
        page.goto(f"{url}/lab/tree/{CHAPTER}?token={token}&reset")
        page.wait_for_selector(".jp-Notebook .jp-MarkdownCell .jp-RenderedMarkdown h1",
                               timeout=RENDER_TIMEOUT_MS)  # fmt: skip
        # the cells after the title are rendered later, in batches: wait for
        # a code cell with its source in the editor, not a fixed time
        try:
            page.wait_for_function(
                "[...document.querySelectorAll('.jp-Notebook .jp-CodeCell"
                " .jp-InputArea-editor')].some((e) => e.textContent.trim())",
                timeout=RENDER_TIMEOUT_MS,
            )
        except Exception:  # Playwright's TimeoutError: the assert says what
            pass
        code_cells = page.locator(".jp-Notebook .jp-CodeCell").count()
        assert code_cells > 0, "the notebook shows no code cells"
        title = page.locator(
            ".jp-Notebook .jp-RenderedMarkdown h1"
        ).first.text_content()
        assert title.strip(), "the chapter title is empty"
        rise = page.locator(
            ".jp-NotebookPanel-toolbar [data-command^='RISE:'],"
            " .jp-NotebookPanel-toolbar [data-jp-item-name*='rise' i]"
        )
        rise.first.wait_for(timeout=RENDER_TIMEOUT_MS)
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / "lab-01-markov-processes.png"))
        assert log.blocked == [], (
            f"JupyterLab tried to reach the network: {log.blocked}"
        )
        assert errors == [], f"page errors: {errors}"
    finally:
        context.close()
    assert Path(lab.NOTEBOOK_DIR / CHAPTER).is_file()
