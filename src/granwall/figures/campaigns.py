"""Running the figure campaigns (``campaigns/NAME.toml``) with the sweep machinery.

Results of campaign NAME live in ``RESULTS/NAME`` (full runs) or ``RESULTS/NAME.quick``
(``--quick``: short runs, three or five values of each series). A campaign whose points are all
done is reused as it is; one part-way is continued (the sweep skips done points).
"""
from __future__ import annotations

import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from .. import sweep
from ..config import ConfigError, apply_overrides
from ..series import is_done

DEFAULT_RESULTS = Path("runs") / "figures"


@dataclass(frozen=True)
class QuickSettings:
    """Run lengths of a preview (bottom-wall collisions per particle) and values per series."""

    settle: float = 10.0
    steady: float = 5.0
    measure: float = 5.0
    values: int = 3
    histogram_impacts: int = 50_000
    max_Ly: Optional[float] = None   # cap on L_y/sigma (test fixtures only: keeps them fast)


QUICK = QuickSettings()


def campaign_dir() -> Path:
    env = os.environ.get("GRANWALL_CAMPAIGNS")
    if env:
        return Path(env)
    here = Path(__file__).resolve()
    for parent in here.parents:
        if (parent / "campaigns").is_dir():
            return parent / "campaigns"
    return Path("campaigns")


def campaign_path(name: str) -> Path:
    p = campaign_dir() / f"{name}.toml"
    if not p.is_file():
        raise ConfigError(f"campaign {name!r}: no file {p}")
    return p


def folder(results, name: str, quick: bool) -> Path:
    return Path(results) / (f"{name}.quick" if quick else name)


def _subset(values: list, n: int) -> list:
    """``n`` values of a series spread over it, keeping both ends and, for a series that turns
    back (hysteresis), its turning point."""
    if len(values) <= n:
        return list(values)
    turn = max(range(len(values)), key=lambda k: values[k])
    if 0 < turn < len(values) - 1:   # up then down: ends, the top and one value on each side
        picks = {0, turn, len(values) - 1, turn // 2, (turn + len(values) - 1) // 2}
    else:
        picks = {round(k * (len(values) - 1) / (n - 1)) for k in range(n)}
    return [values[k] for k in sorted(picks)]


def quick_matrix(m: sweep.Matrix, q: QuickSettings = QUICK) -> sweep.Matrix:
    base = apply_overrides(m.base, [f"run.settle={q.settle}", f"run.steady={q.steady}",
                                    f"run.measure={q.measure}",
                                    f"measure.histogram_impacts={q.histogram_impacts}"])
    axes = dict(m.axes)
    if q.max_Ly is not None:
        if "cell.Ly" in axes:
            axes["cell.Ly"] = [min(float(v), q.max_Ly) for v in axes["cell.Ly"]]
        Ly = base.get("cell", {}).get("Ly")
        if Ly is not None and Ly > q.max_Ly:
            base = apply_overrides(base, [f"cell.Ly={q.max_Ly}"])
    if m.series:
        axes[m.series] = _subset(list(axes[m.series]), q.values)
    return sweep.Matrix(base=base, axes=axes, zip=m.zip, series=m.series, down=m.down, source="")


def load(name: str, quick: bool = False, overrides: Optional[list] = None,
         settings: QuickSettings = QUICK) -> sweep.Matrix:
    m = sweep.load_matrix(campaign_path(name))
    if quick:
        m = quick_matrix(m, settings)
    if overrides:
        m = sweep.matrix_from_dict({"base": apply_overrides(m.base, overrides), "axes": m.axes,
                                    "zip": m.zip, "down": m.down,
                                    **({"series": m.series} if m.series else {})})
        m.source = ""
    return m


def complete(m: sweep.Matrix, out: Path) -> bool:
    try:
        specs = sweep.plan(m, out)
    except ConfigError:
        return False
    return (out / "results.csv").is_file() and all(is_done(s.folder) for s in specs)


def ensure(name: str, results=DEFAULT_RESULTS, *, quick: bool = False,
           overrides: Optional[list] = None, settings: QuickSettings = QUICK,
           workers: Optional[int] = None, serial: Optional[bool] = None,
           progress_bar: bool = True) -> Path:
    """Run campaign ``name`` unless its results are complete; returns its folder."""
    m = load(name, quick, overrides, settings)
    out = folder(results, name, quick)
    if complete(m, out):
        return out
    serial = quick if serial is None else serial
    try:
        rep = sweep.run_sweep(m, out, workers=workers, serial=serial, progress_bar=progress_bar)
    except ConfigError:
        if not quick:
            raise
        shutil.rmtree(out)        # a preview made with other settings: start it again
        rep = sweep.run_sweep(m, out, workers=workers, serial=serial, progress_bar=progress_bar)
    if not rep.ok:
        raise RuntimeError(f"campaign {name}: {len(rep.failed)} points failed: {rep.failed[:3]}")
    return out
