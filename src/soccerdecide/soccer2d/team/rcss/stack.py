"""The real 2D stack on this machine: rcssserver 19, librcsc's log tools and HELIOS-base, prebuilt.

`find_stack()` locates the shared prefix (`shared/rcss2d/real`: `bin/`, `lib/`, `helios-base/`)
and `RealStack` says how to run what is in it:

* `env()`: the environment its binaries need. They find `lib/` through RUNPATH `$ORIGIN/../lib`;
  when a copy of the prefix has lost its symbolic links (`lib/librcsc.so.19` became a 17-byte text
  file naming `librcsc.so.19.0.0`, as a plain file copy does), the loader fails with "file too
  short", so `env()` builds a private folder of real links and puts it first on `LD_LIBRARY_PATH`.
* `namespace_prefix()`: the command that runs a program inside a private network namespace
  (`unshare --net`, plus `--map-root-user` for a user who is not root). rcssserver binds every
  interface, so it is only ever started inside one, where loopback is the only network.
* `check()`: None when all of this works here, else one line saying what is missing and how to get it.

Written by hand: this is glue between our package and three prebuilt C++ programs; no library does it.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from soccerdecide.errors import SoccerdecideError

ENV_VAR = "SOCCERDECIDE_RCSS2D_REAL"
HOW_TO_GET = (f"the real 2D stack is shared/rcss2d/real beside the repository (or set {ENV_VAR}); "
              "it runs inside `unshare --net` as root, or `unshare --net --map-root-user` otherwise")
_REPO = Path(__file__).resolve().parents[5]
_LINK_STUB_MAX = 200  # a flattened symbolic link: a tiny text file holding the target's name


def _candidates() -> list[Path]:
    env = os.environ.get(ENV_VAR)
    if env:
        return [Path(env)]
    rel = Path("shared") / "rcss2d" / "real"
    return [_REPO.parent / rel, _REPO.parent.parent / rel, Path.cwd().parent / rel, Path("/work") / rel]


def find_stack() -> RealStack:
    """The real stack (SOCCERDECIDE_RCSS2D_REAL, else shared/rcss2d/real beside the repository)."""
    for c in _candidates():
        if (c / "bin" / "rcssserver").is_file():
            return RealStack(c.resolve())
    raise SoccerdecideError(f"rcssserver not found ({', '.join(str(c) for c in _candidates())}): {HOW_TO_GET}")


@dataclass(frozen=True)
class RealStack:
    root: Path

    @property
    def rcssserver(self) -> Path:
        return self.root / "bin" / "rcssserver"

    def tool(self, name: str) -> Path:
        """One of librcsc's log tools: rcg2txt, rcgresultprinter, rcgversion, ..."""
        path = self.root / "bin" / name
        if not path.is_file():
            raise SoccerdecideError(f"{name} is not in {self.root / 'bin'}")
        return path

    @property
    def helios_dir(self) -> Path:
        return self.root / "helios-base"

    def helios_player_argv(self, team: str, host: str, port: int, goalie: bool) -> list[str]:
        """One HELIOS-base player, as `start-helios.sh` starts it (run with cwd = helios_dir)."""
        argv = [str(self.helios_dir / "sample_player"), "--player-config", "player.conf",
                "--config_dir", "formations-dt", "-h", host, "-p", str(port), "-t", team]
        return argv + (["-g"] if goalie else [])

    def helios_coach_argv(self, team: str, host: str, port: int) -> list[str]:
        """HELIOS-base's online coach, as its own `start.sh` starts it (cwd = helios_dir; `port`: the
        server's online coach port, 6002). It gives the players their types (`doFirstSubstitute`)."""
        return [str(self.helios_dir / "sample_coach"), "--coach-config", "coach.conf", "-h", host, "-p", str(port),
                "-t", team]

    @cached_property
    def _lib_fix(self) -> Path | None:
        """A folder of real links for a lib/ whose links were flattened into text files, or None."""
        lib = self.root / "lib"
        if not lib.is_dir():
            return None
        stubs: dict[str, str] = {}
        for f in lib.iterdir():
            if f.is_file() and not f.is_symlink() and f.stat().st_size < _LINK_STUB_MAX:
                target = f.read_bytes().strip().decode("ascii", "replace")
                if target and "/" not in target and (lib / target).exists():
                    stubs[f.name] = target
        if not stubs:
            return None
        key = hashlib.sha1(str(lib).encode()).hexdigest()[:12]
        fixed = Path(tempfile.gettempdir()) / f"soccerdecide-rcss2d-lib-{os.getuid()}-{key}"
        if fixed.is_dir():
            return fixed
        staging = Path(tempfile.mkdtemp(prefix=fixed.name + "."))
        for f in lib.iterdir():
            (staging / f.name).symlink_to(lib / stubs.get(f.name, f.name))
        try:
            staging.rename(fixed)  # atomic: concurrent runs agree on one folder
        except OSError:
            shutil.rmtree(staging, ignore_errors=True)
        return fixed

    def env(self, base: dict[str, str] | None = None) -> dict[str, str]:
        """Environment for the stack's binaries (LD_LIBRARY_PATH fixed when lib/ lost its links)."""
        env = dict(os.environ if base is None else base)
        if self._lib_fix is not None:
            env["LD_LIBRARY_PATH"] = os.pathsep.join(
                p for p in (str(self._lib_fix), env.get("LD_LIBRARY_PATH", "")) if p)
        return env

    def check(self) -> str | None:
        """None if the server starts here inside a private network namespace, else the reason."""
        problem = namespace_problem()
        if problem:
            return problem
        with tempfile.TemporaryDirectory(prefix="soccerdecide-rcss-conf-") as conf:
            env = self.env()
            env["RCSS_CONF_DIR"] = conf  # else the server writes its conf files into ~/.rcssserver/
            try:
                out = subprocess.run([str(self.rcssserver), "--version"], env=env, capture_output=True,
                                     text=True, timeout=20, cwd=conf)
            except (OSError, subprocess.TimeoutExpired) as exc:
                return f"{self.rcssserver} does not run: {exc}"
        text = (out.stdout + out.stderr).strip()
        if "rcssserver" not in text:
            return f"{self.rcssserver} does not run: {text.splitlines()[-1] if text else f'exit {out.returncode}'}"
        return None


def namespace_prefix() -> list[str]:
    """`unshare --net` (root) or `unshare --net --map-root-user` (anybody else)."""
    exe = shutil.which("unshare")
    if exe is None:
        raise SoccerdecideError("`unshare` (util-linux) is not installed: the real server runs only inside "
                                "a private network namespace")
    return [exe, "--net"] + ([] if os.geteuid() == 0 else ["--map-root-user"])


def namespace_problem() -> str | None:
    """None if `unshare --net` works here, else one line why not."""
    try:
        prefix = namespace_prefix()
    except SoccerdecideError as exc:
        return str(exc)
    try:
        out = subprocess.run(prefix + ["true"], capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"`{' '.join(prefix)} true` failed: {exc}"
    if out.returncode != 0:
        why = out.stderr.strip().splitlines()[-1] if out.stderr.strip() else f"exit {out.returncode}"
        return f"`{' '.join(prefix)} true` failed ({why}): private network namespaces are not allowed here"
    return None
