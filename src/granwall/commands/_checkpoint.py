"""A checkpoint (``state.npz``) checked before ``--resume`` uses it: readable, complete, and with
arrays that match its own config (spheres, hemispheres, box). Every problem is a
:class:`~granwall.commands._common.UsageError` naming the file."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ._common import UsageError

#: arrays every checkpoint holds besides the observers' ``obs_*`` and the state's ``state_*``
REQUIRED = ("config", "progress", "phases")
#: the state's arrays, with their trailing shape (None: any length)
STATE_ARRAYS = {"pos": (None, 3), "vel": (None, 3), "spin": (None, 3), "hpos": (None, 2),
                "hvel": (None, 2), "box": (3,)}
ALLOWED_PREFIXES = ("state_", "obs_")


def _bad(path, what: str) -> UsageError:
    return UsageError(f"{path}: {what} (a state.npz written by granwall run; start again "
                      "without --resume)")


def read_checkpoint(path) -> dict:
    """The arrays of ``path`` after the checks of the module docstring."""
    from ..io import read_npz
    from .. import config as config_mod

    path = Path(path)
    try:
        data = read_npz(path)
    except Exception as err:  # noqa: BLE001 - any failure to read is a damaged file
        raise _bad(path, f"not a readable checkpoint ({type(err).__name__}: {err})") from None
    missing = [k for k in REQUIRED if k not in data] + [
        f"state_{k}" for k in STATE_ARRAYS if f"state_{k}" not in data]
    if missing:
        raise _bad(path, f"not a complete checkpoint: no {', '.join(missing)}")
    extra = [k for k in data if k not in REQUIRED and not k.startswith(ALLOWED_PREFIXES)]
    if extra:
        raise _bad(path, f"holds arrays a checkpoint never has: {', '.join(sorted(extra))}")
    try:
        cfg = config_mod.from_dict(json.loads(str(data["config"])))
        json.loads(str(data["progress"]))
        phases = json.loads(str(data["phases"]))
    except (ValueError, TypeError) as err:  # ConfigError is a ValueError
        text = str(err).replace("\n", " ")
        raise _bad(path, f"its stored config or progress is invalid: {text}") from None
    if not isinstance(phases, list) or not all(
            isinstance(p, list) and len(p) == 2 for p in phases):
        raise _bad(path, "its phases are not a list of [name, length]")
    for key, shape in STATE_ARRAYS.items():
        a = data[f"state_{key}"]
        if a.ndim != len(shape) or any(s is not None and s != t for s, t in zip(shape, a.shape)):
            raise _bad(path, f"state_{key} has shape {a.shape}, expected {shape}")
        if a.dtype.kind != "f" or not np.all(np.isfinite(a)):
            raise _bad(path, f"state_{key} holds non-finite or non-float values")
    c = cfg.cell
    n, nh = len(data["state_pos"]), len(data["state_hpos"])
    mismatch = []
    if n != cfg.n_particles() or len(data["state_vel"]) != n or len(data["state_spin"]) != n:
        mismatch.append(f"{n} spheres, the config {cfg.n_particles()}")
    if nh != cfg.n_hemispheres() or len(data["state_hvel"]) != nh:
        mismatch.append(f"{nh} hemispheres, the config {cfg.n_hemispheres()}")
    box = [float(b) for b in data["state_box"]]
    if not all(math.isclose(a, b, rel_tol=0, abs_tol=0) for a, b in zip(box, (c.Lx, c.Ly, c.Lz))):
        mismatch.append(f"box {box}, the config {[c.Lx, c.Ly, c.Lz]}")
    if mismatch:
        raise _bad(path, "its arrays do not match its config: " + "; ".join(mismatch))
    return data

