"""Optional parts of soccerdecide and the pip extras that install them.

`pip install soccerdecide` gives the learners (FRBCS, C4.5, MLP), the data layer and the command
line; the extras add the rest. A command that needs a missing extra fails with one line naming
it (the CLI maps the ModuleNotFoundError of a known top-level module to its extra).
"""

from __future__ import annotations

# extra -> what it adds (for messages and docs)
EXTRAS: dict[str, str] = {
    "sim": "the Gymnasium env of the humanoid world",
    "web": "the Trainer and the supervisor (browser apps)",
    "plots": "plots, renders and figures",
    "mujoco": "the real humanoid world (rcsssmj, MuJoCo)",
    "cluster": "running experiments on a Dask cluster",
}

# top-level module -> the extra that installs it
MODULE_EXTRA: dict[str, str] = {
    "gymnasium": "sim",
    "fastapi": "web",
    "uvicorn": "web",
    "starlette": "web",
    "matplotlib": "plots",
    "rcsssmj": "mujoco",
    "mujoco": "mujoco",
    "dask": "cluster",
    "distributed": "cluster",
}


def missing_extra_message(module: str | None, command: str | None = None) -> str | None:
    """One line for a ModuleNotFoundError of `module`, or None when it is not an optional part."""
    top = (module or "").split(".")[0]
    extra = MODULE_EXTRA.get(top)
    if extra is None:
        return None
    what = f"`soccerdecide {command}`" if command else "this command"
    return (f"{what} needs {top}, which the '{extra}' extra installs ({EXTRAS[extra]}): "
            f"pip install 'soccerdecide[{extra}]'")
