"""The Trainer end to end: the real server (the CLI, uvicorn) and the page in a real headless Chromium.

Debian's `chromium` driven by Playwright (`executable_path`, never `playwright install`). Without a
browser the test is skipped on a developer's machine and FAILS in CI (CI=true).

Set UPDATE_DOCS_IMG=1 to also write the screenshot used by the docs (docs/img/trainer.png).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from soccerdecide.data.io import read_dataset
from soccerdecide.humanoid.episode import DEFAULT_GOAL
from soccerdecide.humanoid.field import get_field
from soccerdecide.humanoid.skills import Skill
from soccerdecide.web.trialfile import read_trial

from ..web.helpers import expert_choice, quick_trial_index

pytestmark = [pytest.mark.slow, pytest.mark.e2e]

CHROMIUM = os.environ.get("SOCCERDECIDE_CHROMIUM", "/usr/bin/chromium")  # Debian's package
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]
REPO = Path(__file__).resolve().parents[2]
ARTIFACTS = REPO / "test-artifacts"
KEY_OF = {Skill.FORWARD_WALK: "w", Skill.TURN_LEFT: "q", Skill.TURN_RIGHT: "e", Skill.LEFT_WALK: "a",
          Skill.RIGHT_WALK: "d", Skill.BACKWARD_WALK: "s"}
SEED = 0


def _missing(reason: str):
    if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
        pytest.fail(f"browser test cannot run in CI: {reason}")
    pytest.skip(reason)


@pytest.fixture(scope="module")
def browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _missing("the playwright package is not installed (pip install -e '.[dev]')")
    if not (Path(CHROMIUM).exists() and shutil.which(CHROMIUM)):
        _missing(f"{CHROMIUM} not found (apt-get install chromium)")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, timeout=30_000)
        yield b
        b.close()


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def server(tmp_path):
    data = tmp_path / "data"
    port = _free_port()
    log = open(tmp_path / "server.log", "w+")  # noqa: SIM115
    proc = subprocess.Popen(
        [sys.executable, "-m", "soccerdecide", "trainer", "--data-dir", str(data), "--port", str(port),
         "--seed", str(SEED), "--trial-timeout", "45"],
        stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 30
    while True:
        try:
            with urllib.request.urlopen(url + "/api/hello", timeout=1) as r:
                json.load(r)
            break
        except OSError:
            if proc.poll() is not None or time.monotonic() > deadline:
                log.seek(0)
                proc.kill()
                pytest.fail(f"trainer server did not start:\n{log.read()}")
            time.sleep(0.1)
    info = {"url": url, "data": data, "proc": proc, "log": tmp_path / "server.log"}
    yield info
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    log.close()


def state(page) -> dict:
    return page.evaluate("window.trainer.state")


def wait_for(page, js: str, timeout_ms: int = 30_000) -> None:
    """Wait for the page's state; generous, because a loaded CI machine (load average 28 measured)
    once took more than 10 s to load a model. A bound on the user's wait, not a speed measurement."""
    page.wait_for_function(js, timeout=timeout_ms)


def test_operator_drives_logs_and_runs_a_trial(browser, server):
    t_start = time.monotonic()
    index, expert_s = quick_trial_index(SEED, candidates=40)
    assert index >= 0 and expert_s < 30
    page = browser.new_page(viewport={"width": 1560, "height": 1000})
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.goto(server["url"] + "/")
    wait_for(page, "window.trainer.hello !== null && window.trainer.state !== null")
    assert page.locator("#keys tr").count() == 7  # six actions + STOP, shown on the page

    # Connection
    page.fill("#operator", "Ann Lee")
    page.click("#connect")
    wait_for(page, "window.trainer.state.connected === true")
    # Drop Ball (random)
    page.click("#drop-random")
    wait_for(page, "window.trainer.state.logging.episode === 0")
    before = state(page)
    assert before["action"] is None and before["logging"]["rows"] == 0
    # hold Forward for 1 s with the keyboard, then STOP (Space)
    page.keyboard.down("w")
    time.sleep(1.0)
    page.keyboard.up("w")
    page.keyboard.press(" ")
    wait_for(page, "window.trainer.state.action === null")
    after = state(page)
    rows = after["logging"]["rows"]
    assert 25 <= rows <= 120, rows  # ~50 per second of walking (shared machine: loose)
    assert page.evaluate("window.trainer.rate") >= 25  # states per second received by the page
    journal = server["data"] / after["logging"]["journal"]
    lines = journal.read_text().splitlines()
    assert len(lines) == 1 + rows  # every row is in the file already (appended and flushed)
    assert {ln.split(",")[8] for ln in lines[1:]} == {"0"}  # current_skill = FORWARD_WALK
    x0, y0, th0 = before["robot"]
    x1, y1, _ = after["robot"]
    import math

    forward = (x1 - x0) * math.cos(th0) + (y1 - y0) * math.sin(th0)
    assert forward > 0.1, (before["robot"], after["robot"])  # the robot walked forward
    time.sleep(0.3)
    assert state(page)["logging"]["rows"] == rows  # STOP: logging paused

    # a click on the field drops the ball there (new episode)
    page.click("#field", position={"x": 440, "y": 300})
    wait_for(page, "window.trainer.state.logging.episode === 1")

    # Trial: the seeded placement list, driven with the keyboard by a scripted policy
    page.fill("#trial-index", str(index))
    page.click("#trial-start")
    wait_for(page, f"window.trainer.state.trial && window.trainer.state.trial.index === {index}")
    current: Skill | None = None
    deadline = time.monotonic() + 45
    while time.monotonic() < deadline:
        snap = state(page)
        if snap["trial"] is None:
            break
        choice = expert_choice(snap, current)
        if choice is not current:
            page.keyboard.press(KEY_OF[choice])
            current = choice
        time.sleep(0.03)
    wait_for(page, f"window.trainer.state.last_trial && window.trainer.state.last_trial.index === {index}")
    last = state(page)["last_trial"]
    assert last["outcome"] == "success", last
    rec = read_trial(server["data"] / last["files"][0])
    assert rec.meta["operator"] == "Ann Lee" and rec.meta["index"] == index
    assert DEFAULT_GOAL.reached(rec.result.final, get_field("simspark"))
    assert rec.result.action_changes == last["action_changes"] >= 1
    assert page.locator("#trial-last").inner_text().startswith(f"last: trial {index} success")

    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "trainer.png"))
    if os.environ.get("UPDATE_DOCS_IMG") == "1":
        page.screenshot(path=str(REPO / "docs" / "img" / "trainer.png"))

    # Disconnect writes the final dataset with every row logged
    page.click("#disconnect")
    wait_for(page, "window.trainer.state.connected === false")
    ds = read_dataset(server["data"] / after["logging"]["file"])
    assert ds.n_rows == rows and set(ds.meta["operator"]) == {"Ann Lee"}
    assert errors == []
    page.close()
    assert time.monotonic() - t_start < 60


def test_a_closed_tab_pauses_the_world_and_ctrl_c_keeps_the_rows(browser, server):
    page = browser.new_page()
    page.goto(server["url"] + "/")
    wait_for(page, "window.trainer.hello !== null")
    page.fill("#operator", "Bob")
    page.click("#connect")
    wait_for(page, "window.trainer.state.connected === true")
    page.click("#drop-random")
    wait_for(page, "window.trainer.state.logging.episode === 0")
    page.click("button[data-skill=TURN_LEFT]")
    wait_for(page, "window.trainer.state.logging.rows >= 10")
    file = state(page)["logging"]["file"]
    page.close()  # the browser goes away while the robot turns
    time.sleep(0.5)
    with urllib.request.urlopen(server["url"] + "/api/state", timeout=5) as r:
        s1 = json.load(r)
    time.sleep(0.3)
    with urllib.request.urlopen(server["url"] + "/api/state", timeout=5) as r:
        s2 = json.load(r)
    assert s1["paused"] == "browser disconnected: the world is paused" and s1["connected"]
    assert s1["cycle"] == s2["cycle"] and s1["logging"]["rows"] == s2["logging"]["rows"] >= 10
    proc = server["proc"]
    proc.send_signal(signal.SIGINT)  # Ctrl-C: the server writes the final file
    assert proc.wait(15) == 0
    assert read_dataset(server["data"] / file).n_rows == s2["logging"]["rows"]
    last_line = server["log"].read_text().strip().splitlines()[-1]
    assert last_line == (f"soccerdecide trainer: stopped; 1 data file(s) written ({file}), "
                         f"0 trial(s) saved under {server['data'] / 'trials'}")
