"""The paper's constants refitted to a table of simulations (``granwall refit TABLE``,
:mod:`granwall.commands.refit`).

Reads a results table (``results.parquet`` / ``results.csv`` of a sweep, or ``series.csv``),
fits Eqs. (25)-(27) (a1..a5) and Eqs. (28)-(29) (b1..b8, d1..d3) with
:mod:`granwall.theory.fits`, prints the constants with their standard errors beside the paper's,
and saves a figure of the data against both fits. Constants the table does not see are marked
"not fitted"; constants that the free fit found degenerate at its solution (e.g. only ``a4 a5``
determined when ``a5 mu << 1``) are marked "held", kept at the paper's value, and the reason is
printed under the table (:mod:`granwall.theory.refit`).
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np

from .config import ConfigError

#: table columns read as the wall properties the fits need
PROPERTY_COLUMNS = {"e": "wall.e", "mu": "wall.mu", "beta0": "wall.beta0"}


def load_table(path):
    """A results table as a DataFrame with the columns ``e``, ``mu``, ``beta0`` the fits need."""
    import pandas as pd
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"{p}: no such table (a results.csv or results.parquet)")
    if p.suffix == ".parquet":
        df = pd.read_parquet(p)
    elif p.suffix in (".csv", ".txt"):
        df = pd.read_csv(p)
    else:
        raise ConfigError(f"{p}: expected a .csv or .parquet table")
    df = df.copy()  # a wide sweep table is fragmented: adding columns to it would warn
    for short, dotted in PROPERTY_COLUMNS.items():
        if short not in df.columns:
            if dotted not in df.columns:
                raise ConfigError(f"{p}: the table needs a column {dotted!r} (or {short!r})")
            df[short] = df[dotted]
    for col in ("r", "S_over_N", "Q_over_N_sqrt3T", "e", "mu", "beta0"):
        if col not in df.columns:
            raise ConfigError(f"{p}: the table has no column {col!r}")
        df[col] = pd.to_numeric(df[col], errors="coerce").astype(float)
    return df


def refit_table(df, r_split: Optional[float] = None, weighted: bool = True):
    """``(stress, flux)`` :class:`~granwall.theory.refit.RefitResult` of a table.

    ``weighted=False`` ignores the ``_err`` columns (plain least squares).
    """
    from .theory.refit import refit_flux, refit_stress_ratio
    table = df if weighted else df.drop(columns=[c for c in ("S_over_N_err",
                                                             "Q_over_N_sqrt3T_err")
                                                 if c in df.columns])
    stress = refit_stress_ratio(table)
    flux = refit_flux(table, r_split=r_split)
    return stress, flux


def report(stress, flux, n_rows: int) -> str:
    """Constants, standard errors and the paper's values, one line each."""
    from .theory import fits
    lines = [f"refit of {n_rows} points",
             f"{'':4}{'refit':>12}  {'std. error':>10}  {'paper':>8}  {'pull':>7}"]
    for title, res, names in (
            ("Eqs. (25)-(27), S/N", stress, fits.STRESS_RATIO_CONSTANTS),
            ("Eq. (28), flux at small slip", flux, fits.SMALL_SLIP_FLUX_CONSTANTS),
            ("Eq. (29), flux at large slip", flux, fits.LARGE_SLIP_FLUX_CONSTANTS)):
        lines.append(f"-- {title}")
        for name in names:
            paper = getattr(fits.PAPER, name)
            if name in res.free:
                val, err = getattr(res.constants, name), res.stderr[name]
                pull = (val - paper) / err if err > 0 else float("nan")
                lines.append(f"{name:4}{val:12.5g}  {err:10.3g}  {paper:8.4g}  {pull:7.2f}")
            elif name in res.held:
                lines.append(f"{name:4}{'(held)':>12}  {'':10}  {paper:8.4g}  "
                             "degenerate, see below")
            else:
                lines.append(f"{name:4}{'(not fitted)':>12}  {'':10}  {paper:8.4g}")
    for title, res in (("S/N", stress),) + tuple(
            (f"flux, {k.replace('_', ' ')}", p) for k, p in flux.parts.items()):
        lines.append(f"{title}: chi2/dof = {res.chi2:.4g}/{res.dof} = {res.chi2_dof:.3g} "
                     f"({'weighted' if res.weighted else 'unweighted'}, {int(res.used.sum())} "
                     "rows)")
    held = {**stress.held, **flux.held}
    if held:
        lines.append("held at the start value (degenerate at the solution of the free fit, "
                     "granwall.theory.refit):")
        lines.extend(f"  {name}: {why}" for name, why in held.items())
    return "\n".join(lines)


def plot(df, stress, flux, path) -> Path:
    """Two panels: S/N collapsed on Eq. (25), and the flux against Eqs. (28)-(29)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .theory import fits
    from .theory.refit import LARGE_SLIP

    r, e, mu, b0 = (df[k].to_numpy(float) for k in ("r", "e", "mu", "beta0"))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.4))
    x = np.linspace(0, 6, 200)
    ax1.plot(x, -np.expm1(-x), "k-", lw=1, label=r"Eq. (25): $1 - e^{-x}$")
    for consts, style, label in ((stress.constants, "o", "refit"), (fits.PAPER, "x", "paper")):
        a = np.asarray(fits.initial_slope(e, mu, b0, constants=consts))
        ax1.plot(a * r / mu, df["S_over_N"] / mu, style, ms=3.5, mfc="none",
                 label=f"data, $a$ of the {label}")
    ax1.set_xlabel(r"$a\,r/\mu$")
    ax1.set_ylabel(r"$(S/N)/\mu$")
    ax1.set_title("dynamic friction, Eqs. (25)-(27)")
    ax1.legend(fontsize=8)

    q = df["Q_over_N_sqrt3T"].to_numpy(float)
    large = np.asarray(flux.regime) == LARGE_SLIP
    for consts, style, label in ((flux.constants, "o", "refit"), (fits.PAPER, "x", "paper")):
        pred = np.where(large, np.asarray(fits.flux_large_slip(e, np.where(large, mu, 0.1),
                                                               constants=consts)),
                        np.asarray(fits.flux_small_slip(r, e, mu, constants=consts)))
        ax2.plot(q[~large], pred[~large], style, ms=3.5, mfc="none",
                 label=f"{label}, Eq. (28)")
        ax2.plot(q[large], pred[large], style, ms=3.5, label=f"{label}, Eq. (29)")
    lim = [np.nanmin(q), np.nanmax(q)]
    ax2.plot(lim, lim, "k-", lw=1)
    ax2.set_xlabel(r"simulated $Q/(N\sqrt{3T})$")
    ax2.set_ylabel("fit")
    ax2.set_title("energy flux, Eqs. (28)-(29)")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
