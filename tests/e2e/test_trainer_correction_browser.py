"""The Trainer's correction mode end to end: the real server, the page in headless Chromium.

Load a model, let it drive, take over with the keyboard and correct for a while, hand back, Retrain,
and check that the retrained engine is the one used afterwards (its proposals are logged).
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from soccerdecide.data.critical import critical_mask
from soccerdecide.data.io import read_dataset
from soccerdecide.engine.humanoid import DOMAIN, load_humanoid_engine
from soccerdecide.humanoid.collect import CollectConfig, collect
from soccerdecide.humanoid.corrections import read_training_rows
from soccerdecide.humanoid.features import FEATURE_NAMES
from soccerdecide.humanoid.skills import SKILL_NAMES
from soccerdecide.learn.kinds import make_learner, save_model

from .test_trainer_browser import browser, server, state, wait_for  # noqa: F401 (fixtures)

pytestmark = [pytest.mark.slow, pytest.mark.e2e]


def _model_into(folder) -> None:
    collect(CollectConfig(rows=3000, seed=1), folder / "base.csv")
    ds = read_dataset(folder / "base.csv")
    mask = critical_mask(ds.y, ds.meta["episode"], 10)
    model = make_learner("c45", 0, 6)
    model.fit(ds.X[mask], ds.y[mask])
    save_model("c45", model, folder / "model.json", feature_names=list(FEATURE_NAMES),
               label_names=list(SKILL_NAMES), domain=DOMAIN)


def test_load_a_model_let_it_drive_correct_retrain_and_the_new_engine_is_used(browser, server):  # noqa: F811
    _model_into(server["data"])
    page = browser.new_page(viewport={"width": 1560, "height": 1100})
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.goto(server["url"] + "/")
    wait_for(page, "window.trainer.hello !== null && window.trainer.state !== null")
    page.fill("#operator", "Cy")
    page.click("#connect")
    wait_for(page, "window.trainer.state.connected === true")

    # load the model (and the data it learned from)
    page.fill("#engine-file", "model.json")
    page.fill("#engine-data", "base.csv")
    page.click("#engine-load")
    wait_for(page, "window.trainer.state.engine && window.trainer.state.engine.round === 1")
    tree_before = page.locator("#engine-text").inner_text()
    assert tree_before.strip()

    # the engine drives: the world runs, nothing is logged
    page.click("#drop-random")
    wait_for(page, "window.trainer.state.logging.episode === 0")
    page.click("#engine-drive")
    wait_for(page, "window.trainer.state.engine.driver === 'engine' && window.trainer.state.cycle > 60")
    assert state(page)["logging"]["rows"] == 0
    assert "the engine drives" in page.locator("#engine-info").inner_text()

    # take over with the keyboard, correct for a while, hand back with G
    page.keyboard.press("q")
    wait_for(page, "window.trainer.state.engine.driver === 'person'")
    time.sleep(0.6)
    page.keyboard.press("w")
    time.sleep(0.6)
    page.keyboard.press("g")
    wait_for(page, "window.trainer.state.engine.driver === 'engine'")
    rows_round1 = state(page)["logging"]["rows"]
    assert rows_round1 >= 30, rows_round1

    # Retrain: the new engine is loaded in place and its tree shown
    page.click("#retrain")
    wait_for(page, "window.trainer.state.engine.round === 2", timeout_ms=60_000)
    wait_for(page, "document.getElementById('engine-text').textContent.length > 0")
    snap = state(page)
    new_model = snap["engine"]["model"]
    assert new_model.startswith("models/") and new_model.endswith("-round2.json")
    assert (server["data"] / new_model).is_file()
    assert "retrained" in page.locator("#message").inner_text()
    c0 = snap["cycle"]
    wait_for(page, f"window.trainer.state.cycle > {c0 + 25}")  # the world kept running: the new engine drives

    # correct the new engine; its proposals are the ones logged
    page.keyboard.press("e")
    wait_for(page, "window.trainer.state.engine.driver === 'person'")
    time.sleep(0.5)
    page.keyboard.press(" ")
    wait_for(page, "window.trainer.state.engine.driver === null")
    file = state(page)["logging"]["file"]
    page.click("#disconnect")
    wait_for(page, "window.trainer.state.connected === false")
    ds = read_training_rows(server["data"] / file)
    rnd = ds.meta["round"]
    assert set(rnd.tolist()) == {1, 2} and int(np.sum(rnd == 1)) == rows_round1
    assert set(ds.meta["source"].tolist()) == {"correction"}
    for r, path in ((1, server["data"] / "model.json"), (2, server["data"] / new_model)):
        engine = load_humanoid_engine(path)
        idx = np.flatnonzero(rnd == r)
        assert idx.size > 0
        assert np.array_equal(ds.meta["engine_skill"][idx], [engine.decide(ds.X[i]) for i in idx])
    assert errors == []
    page.close()
