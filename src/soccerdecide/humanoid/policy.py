"""The Booster T1 walking policy of rcsssmj's example client, run with numpy only (no torch).

The checkpoint (`locomotion_nn.pth`, from the RCSSServerMJ repository, `example/nn_client/`) is a
PyTorch zip file: `<root>/data.pkl` is a pickle that rebuilds each tensor with
`torch._utils._rebuild_tensor_v2` over a storage kept as raw little-endian float32 bytes in
`<root>/data/<key>`. A plain `pickle.load` would run whatever a tampered file names, so the loader
here is a restricted `pickle.Unpickler` that resolves only the three globals such a state dict needs
(and only as stand-ins that build numpy arrays), after checking the file's sha256. Written by hand
because no library reads this format without importing torch.

Network (78 -> 512 -> LayerNorm(eps 1e-6) -> ELU -> 256 -> ELU -> 128 -> ELU -> 23, clip +-10) and the
observation / action conventions follow `shared/rcsssmj/README.md` and the example client.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import zipfile
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide.errors import SoccerdecideError

#: sha256 of the example client's `locomotion_nn.pth` (838,426 bytes).
POLICY_SHA256 = "8b26878474038c67e7bcbbfca72b04ba764b87add19b91c295b3ae202fa657b2"
#: Environment variable naming the policy file (the CLI option `--policy PATH` wins over it).
POLICY_ENV = "SOCCERDECIDE_T1_POLICY"
WHERE_FROM = (
    "get it from the RCSSServerMJ repository (example/nn_client/locomotion_nn.pth) and pass "
    f"--policy PATH or set {POLICY_ENV}=PATH"
)

#: Motor (actuator) names in policy order; the perception names are q_hj1 q_hj2 q_laj1 ... q_rlj6.
MOTORS: tuple[str, ...] = (
    "he1", "he2", "lae1", "lae2", "lae3", "lae4", "rae1", "rae2", "rae3", "rae4", "te1",
    "lle1", "lle2", "lle3", "lle4", "lle5", "lle6", "rle1", "rle2", "rle3", "rle4", "rle5", "rle6",
)  # fmt: skip
JOINTS: tuple[str, ...] = (
    "q_hj1", "q_hj2", "q_laj1", "q_laj2", "q_laj3", "q_laj4", "q_raj1", "q_raj2", "q_raj3", "q_raj4",
    "q_tj1", "q_llj1", "q_llj2", "q_llj3", "q_llj4", "q_llj5", "q_llj6",
    "q_rlj1", "q_rlj2", "q_rlj3", "q_rlj4", "q_rlj5", "q_rlj6",
)  # fmt: skip
N_JOINTS = 23
N_OBS = 78
NOMINAL = np.array(
    [0, 0, 0, 1.4, 0, -0.4, 0, -1.4, 0, 0.4, 0, -0.4, 0, 0, 0.8, -0.4, 0, 0.4, 0, 0, -0.8, 0.4, 0],
    dtype=np.float64,
)
FLIP = np.array(
    [1, -1, 1, -1, -1, 1, -1, -1, 1, 1, 1, 1, -1, -1, 1, 1, -1, -1, -1, -1, -1, -1, -1], dtype=np.float64
)
KP = 25.0
KD = 0.6
ACTION_SCALE = 0.5

_EXPECTED_SHAPES: dict[str, tuple[int, ...]] = {
    "fc1.weight": (512, 78), "fc1.bias": (512,),
    "fc2.weight": (256, 512), "fc2.bias": (256,),
    "fc3.weight": (128, 256), "fc3.bias": (128,),
    "fc4.weight": (23, 128), "fc4.bias": (23,),
    "layer_norm.weight": (512,), "layer_norm.bias": (512,),
}  # fmt: skip


class PolicyFileError(SoccerdecideError):
    """The policy file is missing, altered or not a state dict of this network."""


# ----------------------------------------------------------------------------------------------------
# Loading
# ----------------------------------------------------------------------------------------------------


class _FloatStorage:
    """Stand-in for `torch.FloatStorage`: only a marker for the dtype of a persistent storage id."""


def _rebuild_tensor_v2(
    storage: np.ndarray,
    storage_offset: int,
    size: tuple[int, ...],
    stride: tuple[int, ...],
    requires_grad: bool = False,
    backward_hooks: Any = None,
    metadata: Any = None,
) -> np.ndarray:
    """Stand-in for `torch._utils._rebuild_tensor_v2`: a strided view of the storage as a numpy array."""
    del requires_grad, backward_hooks, metadata
    if not isinstance(storage, np.ndarray):
        raise pickle.UnpicklingError("tensor storage is not a float32 storage")
    size = tuple(int(s) for s in size)
    stride = tuple(int(s) for s in stride)
    need = storage_offset + sum((n - 1) * s for n, s in zip(size, stride, strict=True)) + 1 if size else 1
    if storage_offset < 0 or need > storage.size or any(s < 0 for s in stride):
        raise pickle.UnpicklingError("tensor extends beyond its storage")
    item = storage.itemsize
    view = np.lib.stride_tricks.as_strided(
        storage[storage_offset:], shape=size, strides=tuple(s * item for s in stride), writeable=False
    )
    return np.array(view, dtype=np.float64)


_ALLOWED_GLOBALS: dict[tuple[str, str], Any] = {
    ("collections", "OrderedDict"): OrderedDict,
    ("torch._utils", "_rebuild_tensor_v2"): _rebuild_tensor_v2,
    ("torch", "FloatStorage"): _FloatStorage,
}


class _StateDictUnpickler(pickle.Unpickler):
    """Unpickler that resolves only the globals of a float32 state dict; storages come from the zip."""

    def __init__(self, file: Any, archive: zipfile.ZipFile, root: str) -> None:
        super().__init__(file)
        self._archive = archive
        self._root = root

    def find_class(self, module: str, name: str) -> Any:
        try:
            return _ALLOWED_GLOBALS[(module, name)]
        except KeyError:
            raise pickle.UnpicklingError(f"global '{module}.{name}' is not allowed") from None

    def persistent_load(self, pid: Any) -> np.ndarray:
        if not (isinstance(pid, tuple) and len(pid) == 5 and pid[0] == "storage"):
            raise pickle.UnpicklingError(f"unsupported persistent id {pid!r:.60}")
        _, storage_type, key, _location, numel = pid
        if storage_type is not _FloatStorage:
            raise pickle.UnpicklingError("only float32 storages are allowed")
        if not isinstance(key, str) or not key.isdigit():
            raise pickle.UnpicklingError(f"bad storage key {key!r:.30}")
        raw = self._archive.read(f"{self._root}/data/{key}")
        if len(raw) != 4 * int(numel):
            raise pickle.UnpicklingError(f"storage {key} holds {len(raw)} bytes, expected {4 * int(numel)}")
        return np.frombuffer(raw, dtype="<f4")


def resolve_policy_path(path: str | Path | None = None) -> Path:
    """The policy path: the given one, else `$SOCCERDECIDE_T1_POLICY`; one-line error if neither exists."""
    if path is None or str(path) == "":
        env = os.environ.get(POLICY_ENV, "")
        if not env:
            raise PolicyFileError(f"no T1 walking policy given: {WHERE_FROM}")
        path = env
    resolved = Path(path).expanduser()
    if not resolved.is_file():
        raise PolicyFileError(f"{resolved}: T1 walking policy file not found: {WHERE_FROM}")
    return resolved


def load_state_dict(path: str | Path, *, expected_sha256: str | None = POLICY_SHA256) -> dict[str, np.ndarray]:
    """Read a PyTorch zip checkpoint of float32 tensors into numpy arrays, safely.

    `expected_sha256=None` skips the checksum (for other checkpoints of the same format, e.g. in tests).
    Every failure is a `PolicyFileError` with one line naming the file.
    """
    p = Path(path)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise PolicyFileError(f"{p}: T1 walking policy file not found: {WHERE_FROM}") from None
    except OSError as exc:
        raise PolicyFileError(f"{p}: cannot read the policy file ({exc.strerror})") from None
    if expected_sha256 is not None:
        digest = hashlib.sha256(data).hexdigest()
        if digest != expected_sha256:
            raise PolicyFileError(
                f"{p}: sha256 {digest[:16]}... does not match the T1 locomotion policy "
                f"({expected_sha256[:16]}...): the file is altered or another file; {WHERE_FROM}"
            )
    import io

    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
        names = archive.namelist()
    except (zipfile.BadZipFile, EOFError, ValueError) as exc:
        raise PolicyFileError(f"{p}: not a readable PyTorch zip checkpoint ({exc})") from None
    pkl_names = [n for n in names if n.endswith("/data.pkl") and n.count("/") == 1]
    if len(pkl_names) != 1:
        raise PolicyFileError(f"{p}: not a PyTorch zip checkpoint (no single '<root>/data.pkl' inside)")
    root = pkl_names[0].split("/", 1)[0]
    try:
        with archive.open(pkl_names[0]) as fh:
            obj = _StateDictUnpickler(io.BytesIO(fh.read()), archive, root).load()
    except pickle.UnpicklingError as exc:
        raise PolicyFileError(f"{p}: refused to load the checkpoint: {exc}") from None
    except (zipfile.BadZipFile, KeyError, EOFError, ValueError, TypeError, IndexError) as exc:
        raise PolicyFileError(f"{p}: damaged checkpoint ({type(exc).__name__}: {exc})") from None
    if not isinstance(obj, dict) or not all(isinstance(v, np.ndarray) for v in obj.values()):
        raise PolicyFileError(f"{p}: the checkpoint is not a state dict of tensors")
    return dict(obj)


# ----------------------------------------------------------------------------------------------------
# The network
# ----------------------------------------------------------------------------------------------------


def _elu(x: np.ndarray) -> np.ndarray:
    return np.where(x > 0.0, x, np.expm1(np.minimum(x, 0.0)))


@dataclass
class LocomotionNet:
    """The policy network as numpy arrays (float64 for a reproducible, platform-stable forward pass)."""

    weights: dict[str, np.ndarray]

    @classmethod
    def from_state_dict(cls, state: dict[str, np.ndarray], source: str = "state dict") -> LocomotionNet:
        for key, shape in _EXPECTED_SHAPES.items():
            if key not in state:
                raise PolicyFileError(f"{source}: tensor '{key}' missing: not the T1 locomotion network")
            if tuple(state[key].shape) != shape:
                raise PolicyFileError(
                    f"{source}: tensor '{key}' has shape {tuple(state[key].shape)}, expected {shape}"
                )
        return cls({k: np.ascontiguousarray(state[k], dtype=np.float64) for k in _EXPECTED_SHAPES})

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        w = self.weights
        h = w["fc1.weight"] @ obs + w["fc1.bias"]
        mu = h.mean()
        var = ((h - mu) ** 2).mean()
        h = (h - mu) / np.sqrt(var + 1e-6) * w["layer_norm.weight"] + w["layer_norm.bias"]
        h = _elu(h)
        h = _elu(w["fc2.weight"] @ h + w["fc2.bias"])
        h = _elu(w["fc3.weight"] @ h + w["fc3.bias"])
        out = w["fc4.weight"] @ h + w["fc4.bias"]
        return np.clip(out, -10.0, 10.0)


def load_policy(path: str | Path | None = None) -> LocomotionNet:
    """The T1 network from `path` (or `$SOCCERDECIDE_T1_POLICY`), sha256-checked and safely unpickled."""
    p = resolve_policy_path(path)
    return LocomotionNet.from_state_dict(load_state_dict(p), source=str(p))


# ----------------------------------------------------------------------------------------------------
# Observation and action conventions
# ----------------------------------------------------------------------------------------------------


def projected_gravity(quat_wxyz: np.ndarray) -> np.ndarray:
    """R^T (0, 0, -1) for the torso rotation R of a (w, x, y, z) quaternion: gravity in the torso frame."""
    w, x, y, z = (float(v) for v in quat_wxyz)
    n = w * w + x * x + y * y + z * z
    if n <= 0.0:
        return np.array([0.0, 0.0, -1.0])
    s = 2.0 / n
    # Third row of R, negated: R^T e_z = (R[2,0], R[2,1], R[2,2]).
    return -np.array([s * (x * z - w * y), s * (y * z + w * x), 1.0 - s * (x * x + y * y)])


def build_observation(
    q: np.ndarray,
    dq: np.ndarray,
    prev_action: np.ndarray,
    gyro: np.ndarray,
    command: tuple[float, float, float] | np.ndarray,
    quat_wxyz: np.ndarray,
) -> np.ndarray:
    """The 78 inputs: per joint ((flip q - nominal)/4.6, flip dq/110, prev_a/10), gyro/50, command, gravity.

    q (rad), dq (rad/s), gyro (rad/s) in policy joint order; the whole vector is clipped to +-10.
    """
    per_joint = np.empty((N_JOINTS, 3))
    per_joint[:, 0] = (FLIP * q - NOMINAL) / 4.6
    per_joint[:, 1] = FLIP * dq / 110.0
    per_joint[:, 2] = prev_action / 10.0
    obs = np.concatenate(
        [
            per_joint.ravel(),
            np.clip(np.asarray(gyro, dtype=np.float64) / 50.0, -1.0, 1.0),
            np.asarray(command, dtype=np.float64),
            projected_gravity(quat_wxyz),
        ]
    )
    return np.clip(obs, -10.0, 10.0)


def action_targets(action: np.ndarray) -> np.ndarray:
    """Joint target angles (rad, simulator convention) for a raw network output: flip (nominal + a/2)."""
    return FLIP * (NOMINAL + ACTION_SCALE * action)


@dataclass
class WalkingController:
    """Runs the policy once per 20 ms cycle and remembers its previous raw output (an observation input).

    The one-cycle action delay the policy was trained with comes from how the caller applies the
    targets: computed from cycle k's perception, applied during cycle k+1 (rcsssmj `--sync`).
    """

    net: LocomotionNet
    prev_action: np.ndarray = field(default_factory=lambda: np.zeros(N_JOINTS))

    def reset(self) -> None:
        self.prev_action = np.zeros(N_JOINTS)

    def act(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        gyro: np.ndarray,
        quat_wxyz: np.ndarray,
        command: tuple[float, float, float],
    ) -> np.ndarray:
        """Target angles (rad) for the 23 motors, in `MOTORS` order."""
        obs = build_observation(q, dq, self.prev_action, gyro, command, quat_wxyz)
        a = self.net(obs)
        self.prev_action = a
        return action_targets(a)
