"""Fitted wall conditions in the flow's slip s = u_s/sqrt(3T), for a model that has no spin.

For each material (wall and particle e, mu, beta0, cell) of a table from
:func:`granwall.continuum.bc.bc_table`, weighted least squares (``scipy.optimize.curve_fit``
with the rows' standard errors, ``absolute_sigma=True``) of

- the dynamic friction, two candidate forms:
  ``"exp"``: ``S/N = m [1 - exp(-a s / m)]`` (the shape of Eq. 25 with the plateau m free), and
  ``"rational"``: ``S/N = a s / (1 + a s / m)``;
- the energy flux, three candidates:
  ``"linear"``: ``Q/(N sqrt(3T)) = c1 s - c0`` (enough for three points),
  ``"quadratic"``: ``Q/(N sqrt(3T)) = c2 s^2 + c1 s - c0`` (the shape of Eq. 28), and
  ``"saturating"``: ``Q/(N sqrt(3T)) = q_inf [1 - exp(-b s)] - c0`` (Eq. 28 at small s, a
  plateau like Eq. 29 at large s);
- the contact slip that the spin makes, ``g0_x / u_s = 1 - A exp(-B s)`` (rolling, g0_x < u_s,
  at small slip; sliding, g0_x -> u_s, at large slip): the paper's open question, measured and
  fitted.

Of the candidates the one with the lower Akaike criterion ``chi2 + 2 k`` is marked ``chosen``;
every fit reports its constants with standard errors (scaled by sqrt(chi2/dof) where that
exceeds one, so they are not flattered by a poor fit) and chi2/dof. A material with fewer
points than constants + 1 is not fitted.
"""
from __future__ import annotations

import math
import warnings
from collections import defaultdict

import numpy as np
from scipy.optimize import curve_fit

__all__ = ["FORMS", "fit_table", "evaluate", "MATERIAL_KEYS"]

MATERIAL_KEYS = ("wall.e", "wall.mu", "wall.beta0", "particles.e", "particles.mu",
                 "particles.beta0", "cell.Ly", "cell.volume_fraction")


def _exp(s, a, m):
    return m * (1.0 - np.exp(-a * s / m))


def _rational(s, a, m):
    return a * s / (1.0 + a * s / m)


def _quadratic(s, c0, c1, c2):
    return c2 * s * s + c1 * s - c0


def _linear(s, c0, c1):
    return c1 * s - c0


def _saturating(s, c0, q_inf, b):
    return q_inf * (1.0 - np.exp(-b * s)) - c0


def _spin(s, A, B):
    return 1.0 - A * np.exp(-B * s)


#: target -> {form name: (function, constant names, starting values)}
FORMS = {
    "S_over_N": {"exp": (_exp, ("a", "m"), (0.5, 0.3)),
                 "rational": (_rational, ("a", "m"), (0.5, 0.3))},
    "Q_over_N_sqrt3T": {"linear": (_linear, ("c0", "c1"), (0.1, 0.0)),
                        "quadratic": (_quadratic, ("c0", "c1", "c2"), (0.1, 0.0, 0.01)),
                        "saturating": (_saturating, ("c0", "q_inf", "b"), (0.1, 0.1, 0.5))},
    "contact_slip_ratio": {"spin": (_spin, ("A", "B"), (0.5, 0.5))},
}


def evaluate(fit: dict, s):
    """The fitted form of one fit record (from :func:`fit_table`) at s = u_s/sqrt(3T)."""
    fn = FORMS[fit["target"]][fit["form"]][0]
    return fn(np.asarray(s, dtype=float), *[fit["constants"][n] for n in fit["names"]])


def _fit_one(target, form, s, y, err):
    fn, names, p0 = FORMS[target][form]
    k = len(names)
    ok = np.isfinite(s) & np.isfinite(y) & np.isfinite(err) & (err > 0)
    s, y, err = s[ok], y[ok], err[ok]
    if len(s) < k + 1:
        return None
    start = list(p0)
    if target == "S_over_N":
        start[1] = max(float(np.max(y)) * 1.05, 1e-3)
    try:
        with warnings.catch_warnings():
            # an undetermined covariance (dof = 1 fits) shows as inf errors in the record
            warnings.simplefilter("ignore")
            popt, pcov = curve_fit(fn, s, y, p0=start, sigma=err, absolute_sigma=True,
                                   maxfev=20000)
    except (RuntimeError, ValueError):
        return None
    chi2 = float(np.sum(((fn(s, *popt) - y) / err) ** 2))
    dof = len(s) - k
    perr = np.sqrt(np.clip(np.diag(pcov), 0.0, None)) * max(1.0, math.sqrt(chi2 / dof))
    return {"target": target, "form": form, "names": list(names),
            "constants": dict(zip(names, map(float, popt))),
            "errors": dict(zip(names, map(float, perr))),
            "chi2": chi2, "dof": dof, "chi2_dof": chi2 / dof, "aic": chi2 + 2 * k,
            "n_points": int(len(s)), "s_range": [float(s.min()), float(s.max())]}


def fit_table(rows: list[dict]) -> list[dict]:
    """Fits of every target and form for every material of ``rows`` (see module docstring)."""
    groups = defaultdict(list)
    for row in rows:
        groups[tuple(row.get(k, math.nan) for k in MATERIAL_KEYS)].append(row)
    out = []
    for key, members in groups.items():
        s = np.array([r["u_s_over_sqrt3T"] for r in members])
        for target, forms in FORMS.items():
            y = np.array([r[target] for r in members])
            err = np.array([r[target + "_err"] for r in members])
            fits = [f for f in (_fit_one(target, form, s, y, err) for form in forms) if f]
            if fits:
                best = min(fits, key=lambda f: f["aic"])
                for f in fits:
                    f["chosen"] = f is best
                    f["material"] = dict(zip(MATERIAL_KEYS, key))
                out.extend(fits)
    return out
