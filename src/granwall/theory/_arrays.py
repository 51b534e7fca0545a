"""Input checks and array conventions shared by the closed forms of :mod:`granwall.theory`.

Every public function of the theory library takes ``array_like`` arguments, broadcasts them with
numpy's rules and returns an ``ndarray`` of the broadcast shape, or a numpy scalar when every
argument is a scalar. Collision properties outside the physical ranges of the paper's model
(``0 <= e <= 1``, ``-1 <= beta0 <= 1``, ``mu >= 0``; docs/notes.md, section II.B) are rejected with a
``ValueError`` because energy can increase there. NaN passes through unchecked.
"""
from __future__ import annotations

import numpy as np


def as_float(x, name: str) -> np.ndarray:
    """``x`` as a float64 array (no copy when possible)."""
    try:
        return np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be a real number or an array of them, got {x!r}") from exc


def result(x: np.ndarray):
    """Return a numpy scalar for a 0-d array, the array itself otherwise."""
    x = np.asarray(x)
    return x[()] if x.ndim == 0 else x


def check_e(e) -> np.ndarray:
    e = as_float(e, "e")
    if np.any((e < 0.0) | (e > 1.0)):
        raise ValueError(f"normal restitution e must lie in [0, 1], got {e}")
    return e


def check_beta0(beta0) -> np.ndarray:
    beta0 = as_float(beta0, "beta0")
    if np.any((beta0 < -1.0) | (beta0 > 1.0)):
        raise ValueError(f"tangential restitution beta0 must lie in [-1, 1], got {beta0}")
    return beta0


def check_mu(mu) -> np.ndarray:
    mu = as_float(mu, "mu")
    if np.any(mu < 0.0):
        raise ValueError(f"friction coefficient mu must be >= 0 (inf allowed), got {mu}")
    return mu


def check_r(r) -> np.ndarray:
    r = as_float(r, "r")
    if np.any(r < 0.0):
        raise ValueError(f"normalized slip r = g0/sqrt(3T) must be >= 0, got {r}")
    return r


def check_nu(nu, upper: float = 1.0) -> np.ndarray:
    nu = as_float(nu, "nu")
    if np.any((nu <= 0.0) | (nu >= upper)):
        raise ValueError(f"volume fraction nu must lie in (0, {upper:.6g}), got {nu}")
    return nu
