"""The supervisor end to end: the real server (the CLI, uvicorn) and the page in a real headless Chromium.

Open a log, label three situations with keys, undo one with a key, reload: two examples saved, with
the right actions and provenance; then Ctrl-C and a restart on the same file resume there.

Debian's `chromium` driven by Playwright (`executable_path`, never `playwright install`). Without a
browser the test is skipped on a developer's machine and FAILS in CI (CI=true).
Set UPDATE_DOCS_IMG=1 to also write the screenshot used by the docs (docs/img/supervisor.png).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from soccerdecide.soccer2d.labels.examples import read_examples

from ..shared_paths import SHARED
from .test_trainer_browser import _free_port, browser  # noqa: F401  (the Chromium fixture)

pytestmark = [pytest.mark.slow, pytest.mark.e2e]

REPO = Path(__file__).resolve().parents[2]
ARTIFACTS = REPO / "test-artifacts"
LOG = SHARED / "rcss2d" / "helios_vs_helios_ulg6_first500.rcg.gz"
EXAMPLES_NAME = "helios_vs_helios_ulg6_first500.examples.csv"


class Server:
    """`soccerdecide supervisor LOG --folder DIR --port P` as a user starts it."""

    def __init__(self, folder: Path, out: Path) -> None:
        self.port = _free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.out = open(out, "w+")  # noqa: SIM115
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "soccerdecide", "supervisor", str(LOG), "--folder", str(folder),
             "--port", str(self.port)], stdout=self.out, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 90  # a loaded 2-core CI machine takes a while to open the replay
        while True:
            try:
                with urllib.request.urlopen(self.url + "/api/hello", timeout=1) as r:
                    json.load(r)
                return
            except OSError:
                if self.proc.poll() is not None or time.monotonic() > deadline:
                    self.stop()
                    pytest.fail(f"supervisor server did not start:\n{self.output()}")
                time.sleep(0.1)

    def output(self) -> str:
        self.out.seek(0)
        return self.out.read()

    def stop(self) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


@pytest.fixture
def folder(tmp_path):
    return tmp_path / "labels"


@pytest.fixture
def server(folder, tmp_path):
    s = Server(folder, tmp_path / "server1.log")
    yield s
    s.stop()
    s.out.close()


def sup(page) -> dict:
    return page.evaluate("window.supervisor.state")


def settle(page) -> None:
    page.wait_for_function("window.supervisor.ready === true && window.supervisor.pending === 0", timeout=10_000)


def press(page, key: str) -> None:
    page.keyboard.press(key)
    settle(page)


def test_label_three_with_keys_undo_one_reload_two_saved(browser, server, folder, tmp_path):  # noqa: F811
    t0 = time.monotonic()
    examples = folder / EXAMPLES_NAME
    page = browser.new_page(viewport={"width": 1720, "height": 900})
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.goto(server.url + "/")
    settle(page)
    assert page.locator("#actions button").count() == 15
    assert page.locator("#actions button[data-action='11'] kbd").inner_text() == "s"  # keys shown on the buttons
    assert page.locator("#actions button[data-action='10'] kbd").inner_text() == "0"
    assert page.locator("#counter").inner_text() == "0 / 105 labelled"
    assert page.locator("#attributes tr").count() == 35
    first = sup(page)["situation"]
    assert page.locator(f"#actions button[data-action='{first['suggestion']['action']}']").get_attribute(
        "class") == "suggested"  # the scheme's suggestion pre-highlighted
    assert page.evaluate("window.supervisor.shown") == first["frame"]  # the replay stands at the situation

    # three labels with keys: "3" (DIRECT_PASS_ATTACK), Enter (the suggestion), "s" (SHOOT)
    done = []
    for key in ("3", "Enter", "s"):
        s = sup(page)["situation"]
        expected = 3 if key == "3" else (s["suggestion"]["action"] if key == "Enter" else 11)
        press(page, key)
        done.append((s, expected))
        assert sup(page)["labelled"] == len(done)
        assert len(read_examples(examples)) == len(done)  # autosaved at once
    assert page.locator("#counter").inner_text() == "3 / 105 labelled"
    # undo with a key: the last label goes, the page is back at that situation
    press(page, "z")
    st = sup(page)
    assert st["labelled"] == 2 and st["situation"]["index"] == done[2][0]["index"]
    assert st["situation"]["label"] is None

    page.reload()
    settle(page)
    assert page.locator("#counter").inner_text() == "2 / 105 labelled"
    assert sup(page)["situation"]["index"] == done[2][0]["index"]
    status = page.locator("#status").inner_text()
    assert status.startswith(f"saved to {examples.resolve()} (2 example(s), 2 of this log)")

    rows = read_examples(examples)
    assert [(e.log, e.cycle, e.stoppage, e.side, e.unum, int(e.action), e.labeller) for e in rows] == [
        (LOG.name, s["time"], s["stoppage"], s["side"], s["unum"], a, "human") for s, a in done[:2]]

    # playing the replay stops at the next unlabelled situation
    press(page, " ")
    page.wait_for_function("window.supervisor.playing === false && window.supervisor.pending === 0",
                           timeout=20_000)
    st = sup(page)
    situations = page.evaluate("window.supervisor.hello.situations")
    start = done[2][0]["frame"]
    stop = next(s for s in situations if s["frame"] > start and st["labels"][s["index"]] == 0)
    assert st["situation"]["index"] == stop["index"]
    assert page.evaluate("window.supervisor.shown") == stop["frame"]

    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "supervisor.png"))
    if os.environ.get("UPDATE_DOCS_IMG") == "1":
        page.screenshot(path=str(REPO / "docs" / "img" / "supervisor.png"))
    assert errors == []
    page.close()

    # Ctrl-C, then a restart on the same file resumes with the two labels
    assert server.stop() == 0
    out = server.output().strip().splitlines()
    assert out[-1] == (f"soccerdecide supervisor: stopped; 2 example(s) in {examples.resolve()} "
                       "(2 of 105 situations labelled)")
    again = Server(folder, tmp_path / "server2.log")
    try:
        page = browser.new_page(viewport={"width": 1720, "height": 900})
        page.goto(again.url + "/")
        settle(page)
        assert page.locator("#counter").inner_text() == "2 / 105 labelled"
        assert sup(page)["labels"][done[0][0]["index"]] == done[0][1]
        page.close()
    finally:
        again.stop()
        lines = again.output().splitlines()
        again.out.close()
    assert lines[1] == (f"soccerdecide supervisor: examples file {examples.resolve()} (2 example(s) read, 2 of these "
                        "situations labelled)")
    assert time.monotonic() - t0 < 60


def test_buttons_with_the_mouse_then_keys_label_once_each(browser, server, folder):  # noqa: F811
    """A clicked button keeps no focus: Enter / Space afterwards do only what the key does."""
    examples = folder / EXAMPLES_NAME
    page = browser.new_page(viewport={"width": 1720, "height": 900})
    page.goto(server.url + "/")
    settle(page)
    page.click("#actions button[data-action='7']")  # BACK_PASS with the mouse
    settle(page)
    suggestion = sup(page)["situation"]["suggestion"]["action"]
    press(page, "Enter")  # accept: one label, not a second click on BACK_PASS
    assert [int(e.action) for e in read_examples(examples)] == [7, suggestion]
    page.click("#undo")
    settle(page)
    press(page, " ")  # play, not a second undo
    page.wait_for_function("window.supervisor.playing === false && window.supervisor.pending === 0",
                           timeout=20_000)
    assert [int(e.action) for e in read_examples(examples)] == [7]
    assert page.locator("#counter").inner_text() == "1 / 105 labelled"
    page.close()


def test_two_tabs_a_stale_tab_labels_nothing_and_shows_the_current_situation(browser, server, folder):  # noqa: F811
    """Issue 20: a label went to the server's current situation, not the one the tab showed. Now the stale
    tab's key is refused (409), the tab says so and shows the current situation; nothing else changes."""
    examples = folder / EXAMPLES_NAME
    a = browser.new_page(viewport={"width": 1400, "height": 900})
    b = browser.new_page(viewport={"width": 1400, "height": 900})
    for page in (a, b):
        page.goto(server.url + "/")
        settle(page)
    assert sup(a)["position"] == sup(b)["position"] == 0
    press(a, "3")  # tab a labels situation 0: the session moves to 1
    assert sup(a)["position"] == 1 and sup(b)["position"] == 0  # b still shows 0
    press(b, "s")  # b's SHOOT would have gone to situation 1
    assert [int(e.action) for e in read_examples(examples)] == [3]
    assert sup(b)["position"] == 1  # b reloaded the state
    assert b.locator("#message").inner_text().startswith("label refused: situation 0 (")
    press(b, "s")  # now b labels what it shows
    press(a, "z")  # a's undo would revert b's label, not its own: refused too
    assert [int(e.action) for e in read_examples(examples)] == [3, 11]
    assert a.locator("#message").inner_text().startswith("undo refused: it would not revert situation 0")
    press(a, "z")  # a, reloaded, undoes what it now sees as the last label
    assert [int(e.action) for e in read_examples(examples)] == [3]
