"""Fuzz the model-file readers (frbcs, c45, mlp, through the decision engine): any edit of a valid
file is a working model or one ModelFileError line naming the file; non-finite numbers, `true`
where an integer belongs and an MLP with a zero scale are refused."""

from __future__ import annotations

import copy
import json
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from soccerdecide.engine.engine import DecisionEngine
from soccerdecide.errors import ModelFileError, SoccerdecideError
from soccerdecide.learn.baselines import MLPBaseline
from soccerdecide.learn.c45.classifier import C45Classifier
from soccerdecide.learn.c45.export import save_model as save_c45
from soccerdecide.learn.fuzzy import FuzzyRuleClassifier
from soccerdecide.learn.fuzzy.export import save_model as save_frbcs
from soccerdecide.modelfile import write_model_file

N_FEATURES = 3


@pytest.fixture(scope="module")
def models(tmp_path_factory) -> dict[str, dict]:
    """One small valid model file of each kind, as JSON documents."""
    rng = np.random.default_rng(0)
    X = rng.uniform(0, 1, (120, N_FEATURES))
    y = (X[:, 0] + X[:, 1] > 1).astype(int) + (X[:, 2] > 0.7)
    d = tmp_path_factory.mktemp("models")
    names = [f"f{i}" for i in range(N_FEATURES)]
    save_frbcs(FuzzyRuleClassifier(rules_per_class=5, weight_passes=1).fit(X, y), d / "frbcs.json",
               feature_names=names, class_names=["a", "b", "c"])
    save_c45(C45Classifier().fit(X, y), d / "c45.json")
    mlp = MLPBaseline(hidden_layer_sizes=(4,), max_iter=50, random_state=0).fit(X, y)
    write_model_file(d / "mlp.json", "mlp", mlp.to_payload(), kind_version=1, feature_names=names,
                     label_names=["a", "b", "c"])
    return {k: json.loads((d / f"{k}.json").read_text()) for k in ("frbcs", "c45", "mlp")}


def paths_of(doc, prefix=()):
    """Every (path, value) in a JSON document."""
    yield prefix, doc
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from paths_of(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from paths_of(v, (*prefix, i))


def set_at(doc, path, value):
    cur = doc
    for k in path[:-1]:
        cur = cur[k]
    cur[path[-1]] = value


_replacements = st.one_of(st.none(), st.booleans(), st.integers(-3, 10**6), st.floats(allow_nan=False,
                          allow_infinity=False), st.text(max_size=5), st.just([]), st.just({}),
                          st.lists(st.integers(-2, 20), max_size=4))


def load(doc: dict, path: Path):
    path.write_text(json.dumps(doc))
    try:
        engine = DecisionEngine.load(path)
    except ModelFileError as exc:
        assert "\n" not in str(exc) and str(exc).startswith(str(path)), str(exc)
        return None
    return engine


@settings(max_examples=int(os.environ.get("FUZZ_EXAMPLES", "150")), deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(["frbcs", "c45", "mlp"]), picks=st.lists(st.tuples(st.integers(0, 10**6), _replacements),
                                                                     min_size=1, max_size=3))
def test_edited_model_files_load_or_fail_in_one_line(models, tmp_path_factory, kind, picks):
    doc = copy.deepcopy(models[kind])
    for index, value in picks:
        spots = [p for p, _ in paths_of(doc) if p]
        set_at(doc, spots[index % len(spots)], value)
    engine = load(doc, tmp_path_factory.mktemp("m") / "m.json")
    if engine is not None and len(engine.feature_names) == N_FEATURES:  # a model that loads also decides
        try:
            code = engine.decide(np.array([0.2, 0.9, 0.5]))
        except SoccerdecideError:
            return
        assert 0 <= code < len(engine.label_names)


def test_the_three_refusals_of_the_issue(models, tmp_path):
    mlp = copy.deepcopy(models["mlp"])
    mlp["model"]["scale"][1] = 0.0
    with pytest.raises(ModelFileError, match=r"scale\[1\] is 0: every input is divided by its scale"):
        DecisionEngine.load(_write(tmp_path / "zero.json", mlp))
    for kind, path in (("frbcs", ("model", "rules", 0, "if", 0, 0)), ("c45", ("model", "pruned_tree", 0, "class")),
                       ("mlp", ("model", "layers", 0, "W", 0, 0)), ("frbcs", ("kind_version",)),
                       ("c45", ("model", "params", "min_objs"))):
        doc = copy.deepcopy(models[kind])
        set_at(doc, path, True)
        with pytest.raises(ModelFileError):
            DecisionEngine.load(_write(tmp_path / f"{kind}-true.json", doc))
    for kind in ("frbcs", "c45", "mlp"):
        text = json.dumps(models[kind])
        for bad in ("NaN", "Infinity", "-Infinity", "1e999"):
            first_float = next(p for p, v in paths_of(models[kind]) if isinstance(v, float))
            doc = copy.deepcopy(models[kind])
            set_at(doc, first_float, "__X__")
            path = tmp_path / f"{kind}-nf.json"
            path.write_text(json.dumps(doc).replace('"__X__"', bad))
            with pytest.raises(ModelFileError, match="not a valid model file .JSON error: (non-finite|number)"):
                DecisionEngine.load(path)
        assert DecisionEngine.load(_write(tmp_path / f"{kind}.json", json.loads(text)))


def _write(path: Path, doc: dict) -> Path:
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("kind", ["frbcs", "c45", "mlp"])
def test_a_file_whose_classes_outnumber_its_label_names_is_refused_on_load(models, tmp_path, kind):
    """Found by the fuzzer: an MLP file with `label_names: []` loaded and then decided class 1 of no labels."""
    doc = copy.deepcopy(models[kind])
    doc["label_names"] = doc["label_names"][:1]
    path = tmp_path / "m.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(ModelFileError, match=r"m\.json: .*label.names"):
        DecisionEngine.load(path)
