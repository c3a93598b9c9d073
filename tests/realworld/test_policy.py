"""The T1 policy without torch: safe checkpoint loader, network, observation and action conventions."""

from __future__ import annotations

import io
import math
import struct
import zipfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from soccerdecide.humanoid import policy as pol
from soccerdecide.humanoid.policy import PolicyFileError


def _unicode(s: str) -> bytes:
    b = s.encode()
    return b"X" + struct.pack("<I", len(b)) + b


def _int(n: int) -> bytes:
    return b"J" + struct.pack("<i", n)


def _tuple(items: list[bytes]) -> bytes:
    return b"(" + b"".join(items) + b"t"


def make_checkpoint(tensors: dict[str, np.ndarray], *, extra_global: tuple[str, str] | None = None,
                    storage_type: tuple[str, str] = ("torch", "FloatStorage")) -> bytes:
    """A PyTorch-format zip checkpoint (protocol-2 pickle + raw float32 storages), assembled by hand."""
    pkl = bytearray(b"\x80\x02ccollections\nOrderedDict\n)R(")
    storages: dict[str, bytes] = {}
    for i, (key, arr) in enumerate(tensors.items()):
        arr = np.ascontiguousarray(arr, dtype="<f4")
        storages[str(i)] = arr.tobytes()
        stride = [int(s // 4) for s in arr.strides] if arr.ndim else []
        pkl += _unicode(key) + b"ctorch._utils\n_rebuild_tensor_v2\n("
        pkl += _tuple([_unicode("storage"), f"c{storage_type[0]}\n{storage_type[1]}\n".encode(), _unicode(str(i)),
                       _unicode("cpu"), _int(arr.size)]) + b"Q"
        pkl += _int(0) + _tuple([_int(s) for s in arr.shape]) + _tuple([_int(s) for s in stride]) + b"\x89"
        pkl += b"ccollections\nOrderedDict\n)R" + b"tR"
    if extra_global is not None:
        pkl += _unicode("evil") + f"c{extra_global[0]}\n{extra_global[1]}\n".encode() + _tuple([_unicode("x")]) + b"R"
    pkl += b"u."
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_STORED) as z:
        z.writestr("ckpt/data.pkl", bytes(pkl))
        z.writestr("ckpt/byteorder", "little")
        for k, raw in storages.items():
            z.writestr(f"ckpt/data/{k}", raw)
        z.writestr("ckpt/version", "3\n")
    return buf.getvalue()


def _random_state(seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {k: rng.normal(0, 0.1, size=shape).astype(np.float32) for k, shape in pol._EXPECTED_SHAPES.items()}


def test_synthetic_checkpoint_round_trips(tmp_path: Path) -> None:
    tensors = _random_state()
    f = tmp_path / "net.pth"
    f.write_bytes(make_checkpoint(tensors))
    state = pol.load_state_dict(f, expected_sha256=None)
    assert list(state) == list(tensors)
    for k, v in tensors.items():
        np.testing.assert_array_equal(state[k], v.astype(np.float64))
    net = pol.LocomotionNet.from_state_dict(state)
    out = net(np.zeros(78))
    assert out.shape == (23,) and np.all(np.abs(out) <= 10.0)


def test_network_matches_a_reference_forward_pass() -> None:
    state = {k: v.astype(np.float64) for k, v in _random_state(1).items()}
    net = pol.LocomotionNet.from_state_dict(state)
    x = np.random.default_rng(2).normal(size=78)
    h = state["fc1.weight"] @ x + state["fc1.bias"]
    h = (h - h.mean()) / np.sqrt(h.var() + 1e-6) * state["layer_norm.weight"] + state["layer_norm.bias"]

    def elu(v):
        return np.where(v > 0, v, np.exp(v) - 1)

    h = elu(h)
    h = elu(state["fc2.weight"] @ h + state["fc2.bias"])
    h = elu(state["fc3.weight"] @ h + state["fc3.bias"])
    np.testing.assert_allclose(net(x), np.clip(state["fc4.weight"] @ h + state["fc4.bias"], -10, 10), rtol=1e-12)


def test_tampered_file_is_refused_by_sha256(tmp_path: Path, policy_path: Path) -> None:
    data = bytearray(policy_path.read_bytes())
    data[len(data) // 2] ^= 0x01
    f = tmp_path / "locomotion_nn.pth"
    f.write_bytes(bytes(data))
    with pytest.raises(PolicyFileError) as err:
        pol.load_policy(f)
    msg = str(err.value)
    assert msg.startswith(f"{f}: sha256 ") and "does not match the T1 locomotion policy (8b26878474038c67...)" in msg
    assert "\n" not in msg and "--policy PATH or set SOCCERDECIDE_T1_POLICY" in msg


def test_wrong_file_is_refused_by_sha256(tmp_path: Path) -> None:
    f = tmp_path / "other.pth"
    f.write_bytes(make_checkpoint(_random_state()))
    with pytest.raises(PolicyFileError, match=r"other\.pth: sha256 .* does not match the T1 locomotion policy"):
        pol.load_policy(f)


@pytest.mark.parametrize("module,name", [("os", "system"), ("builtins", "eval"), ("torch", "load")])
def test_pickle_with_other_globals_is_refused(tmp_path: Path, module: str, name: str) -> None:
    f = tmp_path / "evil.pth"
    f.write_bytes(make_checkpoint({"fc1.bias": np.zeros(3, np.float32)}, extra_global=(module, name)))
    with pytest.raises(PolicyFileError) as err:
        pol.load_state_dict(f, expected_sha256=None)
    assert str(err.value) == f"{f}: refused to load the checkpoint: global '{module}.{name}' is not allowed"


def test_other_storage_types_are_refused(tmp_path: Path) -> None:
    f = tmp_path / "double.pth"
    f.write_bytes(make_checkpoint({"a": np.zeros(2, np.float32)}, storage_type=("torch", "DoubleStorage")))
    with pytest.raises(PolicyFileError, match="global 'torch.DoubleStorage' is not allowed"):
        pol.load_state_dict(f, expected_sha256=None)


def test_truncated_zip_is_refused(tmp_path: Path, policy_path: Path) -> None:
    data = policy_path.read_bytes()
    f = tmp_path / "cut.pth"
    f.write_bytes(data[: len(data) // 3])
    with pytest.raises(PolicyFileError) as err:
        pol.load_state_dict(f, expected_sha256=None)
    assert str(err.value).startswith(f"{f}: not a readable PyTorch zip checkpoint (")
    with pytest.raises(PolicyFileError, match="sha256 .* does not match"):  # and by the checksum first
        pol.load_policy(f)


def test_storage_shorter_than_declared_is_refused(tmp_path: Path) -> None:
    raw = make_checkpoint({"fc1.bias": np.zeros(4, np.float32)})
    # Rewrite the zip with a 2-float storage under the 4-float tensor.
    src = zipfile.ZipFile(io.BytesIO(raw))
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for n in src.namelist():
            z.writestr(n, src.read(n)[:8] if n == "ckpt/data/0" else src.read(n))
    f = tmp_path / "short.pth"
    f.write_bytes(buf.getvalue())
    with pytest.raises(PolicyFileError, match="storage 0 holds 8 bytes, expected 16"):
        pol.load_state_dict(f, expected_sha256=None)


def test_missing_file_says_where_it_comes_from(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(pol.POLICY_ENV, raising=False)
    with pytest.raises(PolicyFileError) as err:
        pol.load_policy(None)
    assert str(err.value) == (
        "no T1 walking policy given: get it from the RCSSServerMJ repository "
        "(example/nn_client/locomotion_nn.pth) and pass --policy PATH or set SOCCERDECIDE_T1_POLICY=PATH"
    )
    missing = tmp_path / "nowhere.pth"
    monkeypatch.setenv(pol.POLICY_ENV, str(missing))
    with pytest.raises(PolicyFileError) as err:
        pol.load_policy(None)
    assert str(err.value).startswith(f"{missing}: T1 walking policy file not found: get it from the RCSSServerMJ")


def test_real_policy_loads_with_its_shapes(policy_path: Path) -> None:
    net = pol.load_policy(policy_path)
    assert net.weights["fc1.weight"].shape == (512, 78)
    out = net(np.zeros(78))
    assert out.shape == (23,) and np.isfinite(out).all()


def test_observation_layout() -> None:
    q = np.arange(23) * 0.01
    dq = np.arange(23) * 0.1
    prev = np.arange(23) * 0.5
    obs = pol.build_observation(q, dq, prev, np.array([10.0, -100.0, 0.5]), (0.4, 0.0, -0.4), np.array([1, 0, 0, 0]))
    assert obs.shape == (78,)
    j = 3  # interleaved triples per joint
    assert obs[3 * j] == pytest.approx((pol.FLIP[j] * q[j] - pol.NOMINAL[j]) / 4.6)
    assert obs[3 * j + 1] == pytest.approx(pol.FLIP[j] * dq[j] / 110.0)
    assert obs[3 * j + 2] == pytest.approx(prev[j] / 10.0)
    np.testing.assert_allclose(obs[69:72], [0.2, -1.0, 0.01])  # gyro / 50, clipped to +-1
    np.testing.assert_allclose(obs[72:75], [0.4, 0.0, -0.4])
    np.testing.assert_allclose(obs[75:78], [0.0, 0.0, -1.0])


def test_action_targets_follow_flip_and_nominal() -> None:
    a = np.linspace(-1, 1, 23)
    np.testing.assert_allclose(pol.action_targets(a), pol.FLIP * (pol.NOMINAL + 0.5 * a))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: sum(x * x for x in v) > 1e-3))
def test_projected_gravity_is_r_transpose_down(q: list[float]) -> None:
    w, x, y, z = q
    expected = Rotation.from_quat([x, y, z, w]).inv().apply([0.0, 0.0, -1.0])
    np.testing.assert_allclose(pol.projected_gravity(np.array(q)), expected, atol=1e-9)
    assert math.isclose(float(np.linalg.norm(pol.projected_gravity(np.array(q)))), 1.0, rel_tol=1e-9)


def test_controller_feeds_back_its_previous_raw_output() -> None:
    net = pol.LocomotionNet.from_state_dict({k: v.astype(np.float64) for k, v in _random_state(3).items()})
    ctl = pol.WalkingController(net)
    args = (np.zeros(23), np.zeros(23), np.zeros(3), np.array([1.0, 0, 0, 0]), (0.4, 0.0, 0.0))
    first = ctl.act(*args)
    a1 = ctl.prev_action.copy()
    np.testing.assert_allclose(first, pol.action_targets(a1))
    ctl.act(*args)
    expected = net(pol.build_observation(args[0], args[1], a1, args[2], args[4], args[3]))
    np.testing.assert_allclose(ctl.prev_action, expected)
    ctl.reset()
    assert not ctl.prev_action.any()
