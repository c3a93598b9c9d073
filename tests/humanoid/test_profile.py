"""Profiles: shipped files valid, measured values present, one-line errors for bad files."""

from __future__ import annotations

import json

import pytest

from soccerdecide.cli import main
from soccerdecide.humanoid.profile import PROFILE_FIELDS, ProfileError, load_profile, shipped_profiles


def test_shipped_profiles_load():
    assert shipped_profiles() == ["nao2012", "t1"]
    t1 = load_profile("t1")
    # Calibrated in the mujoco world (issue 6); within the README's measured ranges (+-10 %).
    assert t1.source.startswith("calibrated: world mujoco")
    assert 0.35 <= t1.forward_m_s <= 0.42 and 0.19 <= t1.backward_m_s <= 0.23
    assert 0.11 <= t1.left_m_s <= 0.15 and 0.11 <= t1.right_m_s <= 0.15
    assert 0.35 <= t1.turn_left_rad_s <= 0.42 and 0.33 <= t1.turn_right_rad_s <= 0.42
    assert (t1.fov_deg, t1.period_cycles) == (120.0, 2)
    nao = load_profile("nao2012")
    assert 0.5 <= nao.forward_m_s <= 0.7 and nao.fov_deg == 120.0


def _doc() -> dict:
    return load_profile("t1").to_dict()


def _write(tmp_path, doc) -> str:
    p = tmp_path / "p.json"
    p.write_text(json.dumps(doc) if not isinstance(doc, str) else doc)
    return str(p)


def test_roundtrip(tmp_path):
    assert load_profile(_write(tmp_path, _doc())) == load_profile("t1")


def test_missing_field(tmp_path):
    doc = _doc()
    del doc["speeds"]["forward_m_s"]
    path = _write(tmp_path, doc)
    with pytest.raises(ProfileError) as exc:
        load_profile(path)
    assert str(exc.value) == f"{path}: missing field 'speeds.forward_m_s'"


def test_missing_group(tmp_path):
    doc = _doc()
    del doc["vision"]
    path = _write(tmp_path, doc)
    with pytest.raises(ProfileError, match=r": missing field 'vision'$"):
        load_profile(path)


@pytest.mark.parametrize("group,name,value,rng", [
    ("speeds", "forward_m_s", -0.1, "[0.01, 3] m/s"),
    ("vision", "fov_deg", 400, "[1, 360] deg"),
    ("falls", "switch_fall_prob", 1.5, "[0, 1] 1"),
])
def test_out_of_range(tmp_path, group, name, value, rng):
    doc = _doc()
    doc[group][name] = value
    path = _write(tmp_path, doc)
    with pytest.raises(ProfileError) as exc:
        load_profile(path)
    assert str(exc.value) == f"{path}: field '{group}.{name}' = {value!r} is out of range {rng}"


def test_wrong_type_unknown_and_bad_json(tmp_path):
    doc = _doc()
    doc["ramps"]["ramp_up_s"] = "fast"
    path = _write(tmp_path, doc)
    with pytest.raises(ProfileError, match=r"field 'ramps.ramp_up_s' must be a finite number, got 'fast'$"):
        load_profile(path)
    doc = _doc()
    doc["speeds"]["jump_m_s"] = 1.0
    with pytest.raises(ProfileError, match=r"unknown field 'speeds.jump_m_s'$"):
        load_profile(_write(tmp_path, doc))
    with pytest.raises(ProfileError, match=r"not valid JSON \(line 1, column 2"):
        load_profile(_write(tmp_path, "{nope"))
    with pytest.raises(ProfileError, match=r"^nowhere/p.json: profile file not found$"):
        load_profile("nowhere/p.json")
    with pytest.raises(ProfileError, match=r"^unknown profile 'x9' \(shipped: nao2012, t1; or give a path"):
        load_profile("x9")


def test_every_field_documented():
    assert all(f.description and f.unit for f in PROFILE_FIELDS)
    assert len({f.name for f in PROFILE_FIELDS}) == len(PROFILE_FIELDS)


def test_cli_bad_profile_is_one_line(tmp_path, capsys):
    doc = _doc()
    doc["ball"]["radius_m"] = 0.0
    path = _write(tmp_path, doc)
    code = main(["humanoid", "collect", "--rows", "10", "--profile", path, "-o", str(tmp_path / "d.parquet")])
    err = capsys.readouterr().err
    assert code == 2
    assert err == f"soccerdecide: error: {path}: field 'ball.radius_m' = 0.0 is out of range [0.01, 0.5] m\n"
    assert not (tmp_path / "d.parquet").exists()
