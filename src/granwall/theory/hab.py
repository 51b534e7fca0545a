"""Hard spheres at a flat wall: Percus-Yevick g11 and the HAB wall distribution g12, Eqs. (34)-(36).

Section IV.C of Louge (Phys. Fluids 6, 2253, 1994; doi:10.1063/1.868176) compares the
center-averaged volume fraction near the wall with the theory of Henderson, Abraham and Barker
(HAB; Mol. Phys. 31, 1291, 1976; doi:10.1080/00268977600101021), who treat the wall as a sphere
of infinite radius in the Percus-Yevick (PY) theory of a binary mixture. Lengths are in sphere
diameters sigma: ``t = r / sigma`` for two spheres, ``zeta = y / sigma - 1/2`` for a sphere whose
center is at height y above the wall (``zeta = 0`` at contact). ``nu`` is the bulk volume
fraction ``nu*``.

How Eq. (34) was checked (the HAB paper itself could not be consulted here):

- at ``zeta = 0`` it reduces to Eq. (35) exactly once ``h11 = -1`` inside the core: the last
  integral is then ``-12 nu (theta1/20 + theta2/30) = -(1/5) nu (3 theta1 + 2 theta2)``, which
  cancels the third term (docs/notes.md). Without ``h11 = -1`` for t < 1 one gets 2.63 instead of
  3.27 at nu = 0.3;
- Eq. (35) is the contact value of Lebowitz's PY mixture solution,
  ``g12 = 1/(1 - nu) + 3 nu d1 d2 / ((1 - nu)^2 (d1 + d2))`` with the wall diameter
  ``d2 -> inf`` at zero wall concentration: ``(1 + 2 nu)/(1 - nu)^2``;
- to first order in nu the exact wall density is ``1 + n V(zeta)``, with V the volume of the
  cap of a unit sphere beyond the contact plane: ``g12 = 1 + 2 nu (1 - zeta)^2 (2 + zeta)`` for
  ``zeta < 1`` and 1 beyond. Eq. (34) expands to ``1 + nu (4 - 6 zeta + 2 zeta^3)``, the same
  polynomial (checked algebraically and numerically in tests/theory/test_theory_hab.py);
- ``g12 -> 1`` far from the wall requires ``int_0^inf t h11 dt = -(10 - 2 nu + nu^2) /
  (20 (1 + 2 nu))`` to cancel the term linear in zeta, and the PY ``h11`` satisfies it;
- the contact value is *not* the exact wall contact theorem ``g12(0) = P / (n k T)`` with a PY
  pressure: at nu = 0.3, Eq. (35) gives 3.265 against 3.816 (virial) and 4.052
  (compressibility). It equals ``(d(beta P)/dn)^(1/2) = S(0)^(-1/2)`` of the PY compressibility
  route, ``(1 + 2 nu)/(1 - nu)^2``, which the tests verify from the integral of h11. This
  underestimate is the known weakness of the PY wall theory, consistent with the paper's remark
  that (35) underpredicts the simulated contact density (Waisman, Henderson and Lebowitz).

The exact g12 becomes negative above nu of about 0.46 (paper, docs/notes.md); it is not clipped.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar

from granwall.theory._arrays import as_float, check_nu, result
from granwall.theory._percus_yevick import solution

__all__ = [
    "NU_CLOSE_PACKED",
    "g11_percus_yevick",
    "g12_wall",
    "g12_contact",
    "second_peak",
    "second_peak_fit",
    "py_contact_value",
    "py_pressure_virial",
    "py_pressure_compressibility",
]

#: pi sqrt(2) / 6, the close-packed (fcc/hcp) volume fraction that bounds Eq. (36).
NU_CLOSE_PACKED = np.pi * np.sqrt(2.0) / 6.0

_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(32)


def g11_percus_yevick(t, nu):
    """Exact Percus-Yevick radial distribution function of hard spheres.

    Wertheim's solution (Phys. Rev. Lett. 10, 321, 1963), inverted exactly: shell by shell
    (Laplace residues at the roots of Wertheim's cubic, as in Throop and Bearman 1965 and
    Smith and Henderson, Mol. Phys. 19, 411, 1970) for ``1 <= t < 3.5``, and by the residues at
    the poles of the full transform (200 conjugate pairs) for ``t >= 3.5``; see
    :mod:`granwall.theory._percus_yevick`. Relative accuracy about 1e-13 (1e-10 above
    ``nu = 0.6``). The solution for each nu is built once and cached (~20 ms); 5000 values of t
    then take ~30 ms.

    Parameters
    ----------
    t : array_like
        Center-to-center distance over the diameter, ``r / sigma`` [-]; any value.
    nu : array_like
        Volume fraction, ``0 < nu < pi sqrt(2)/6`` [-] (the PY solution exists below 1; the
        accuracy was verified up to 0.74). Broadcast against t.

    Returns
    -------
    ndarray or numpy scalar
        g11(t) [-]: 0 for ``t < 1``; at ``t = 1`` the contact value (right limit)
        ``(1 + nu/2)/(1 - nu)^2``; -> 1 as ``t -> inf``. g11 jumps at t = 1 and has
        discontinuous higher derivatives at t = 2, 3, ...
    """
    t = as_float(t, "t")
    nu = check_nu(nu, upper=NU_CLOSE_PACKED)
    t, nu = np.broadcast_arrays(t, nu)
    out = np.empty(t.shape)
    for value in np.unique(nu):
        m = nu == value
        out[m] = solution(float(value)).g(t[m])
    return result(out)


def py_contact_value(nu):
    """PY contact value of g11, ``(1 + nu/2)/(1 - nu)^2`` [-]."""
    nu = as_float(nu, "nu")
    return result((1.0 + nu / 2.0) / (1.0 - nu) ** 2)


def py_pressure_virial(nu):
    """PY virial-route factor ``P/(n k T) = 1 + 4 nu g11(1) = (1 + 2nu + 3nu^2)/(1 - nu)^2``."""
    nu = as_float(nu, "nu")
    return result((1.0 + 2.0 * nu + 3.0 * nu**2) / (1.0 - nu) ** 2)


def py_pressure_compressibility(nu):
    """PY compressibility-route factor ``P/(n k T) = (1 + nu + nu^2)/(1 - nu)^3``.

    Its density derivative gives ``1/S(0) = d(beta P)/dn = (1 + 2 nu)^2/(1 - nu)^4`` with
    ``S(0) = 1 + 24 nu int_0^inf t^2 h11(t) dt``.
    """
    nu = as_float(nu, "nu")
    return result((1.0 + nu + nu**2) / (1.0 - nu) ** 3)


def g12_contact(nu):
    """HAB contact value of the wall-sphere distribution, Eq. (35).

    Parameters
    ----------
    nu : array_like
        Bulk volume fraction nu* [-].

    Returns
    -------
    ndarray or numpy scalar
        ``g12(0) = (1 + 2 nu)/(1 - nu)^2`` [-]; the center-averaged volume fraction at
        ``y = sigma/2`` is ``nu g12(0)``.
    """
    nu = as_float(nu, "nu")
    return result((1.0 + 2.0 * nu) / (1.0 - nu) ** 2)


def _piecewise_quadrature(integrand, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """``int_lo^hi integrand(t, j) dt`` for each j, Gauss-Legendre on pieces split at integers.

    ``integrand(t, j)`` receives nodes ``t`` of shape (m, q) and the row indices ``j`` (m,).
    """
    out = np.zeros(lo.shape)
    if lo.size == 0:
        return out
    for k in range(int(np.floor(lo.min())), int(np.ceil(hi.max()))):
        a = np.maximum(lo, k)
        b = np.minimum(hi, k + 1)
        j = np.flatnonzero(b > a)
        if j.size == 0:
            continue
        half = 0.5 * (b[j] - a[j])
        nodes = (0.5 * (a[j] + b[j]))[:, None] + half[:, None] * _GL_NODES[None, :]
        out[j] += half * (integrand(nodes, j) @ _GL_WEIGHTS)
    return out


def _g12_one_nu(zeta: np.ndarray, nu: float) -> np.ndarray:
    py = solution(nu)
    alpha1 = (1 + 2 * nu) ** 2 / (1 - nu) ** 4
    theta1 = -2 * nu * (1 + nu / 2) * (1 + 2 * nu) / (1 - nu) ** 4
    theta2 = nu * alpha1 / 2
    const = (1 + 2 * nu) / (1 - nu) ** 2 + nu * (3 * theta1 + 2 * theta2) / 5
    slope = 0.6 * nu * (10 - 2 * nu + nu**2) / (1 + 2 * nu) * alpha1

    def first(t, j):  # t [alpha1 (t - zeta) + theta1 + theta2] h11(t)
        return t * (alpha1 * (t - zeta[j, None]) + theta1 + theta2) * py.h(t)

    def second(t, j):  # t (zeta + 1 - t)^3 [theta1 + theta2 (zeta + 1 - t)] h11(t)
        w = zeta[j, None] + 1.0 - t
        return t * w**3 * (theta1 + theta2 * w) * py.h(t)

    i1 = _piecewise_quadrature(first, np.zeros_like(zeta), zeta)
    i2 = _piecewise_quadrature(second, zeta, zeta + 1.0)
    return const - slope * zeta + 12 * nu * (i1 + i2)


def g12_wall(zeta, nu):
    """HAB wall-sphere distribution function g12, Eq. (34).

    ::

        g12(zeta) = (1 + 2nu)/(1 - nu)^2 - (3/5) nu (10 - 2nu + nu^2)/(1 + 2nu) alpha1 zeta
                    + (1/5) nu (3 theta1 + 2 theta2)
                    + 12 nu int_0^zeta t [alpha1 (t - zeta) + theta1 + theta2] h11(t) dt
                    + 12 nu int_zeta^(1+zeta) t (zeta + 1 - t)^3 [theta1 + theta2 (zeta + 1 - t)]
                                                 h11(t) dt

    with ``alpha1 = (1 + 2nu)^2/(1 - nu)^4``, ``theta1 = -2 nu (1 + nu/2)(1 + 2nu)/(1 - nu)^4``,
    ``theta2 = nu alpha1 / 2`` and ``h11 = g11 - 1`` from :func:`g11_percus_yevick`, equal to
    -1 inside the core (docs/notes.md). The integrals are done by 32-point Gauss-Legendre on pieces
    split at the integers, where g11 jumps (t = 1) or has derivative discontinuities; doubling
    the nodes changes g12 by < 1e-12 at nu = 0.3, 7e-12 at 0.5 and 3e-10 at 0.7. See the module
    docstring for how Eq. (34) was checked.

    Parameters
    ----------
    zeta : array_like
        ``y / sigma - 1/2``, distance of the sphere center from its contact position [-].
    nu : array_like
        Bulk volume fraction nu*, ``0 < nu < pi sqrt(2)/6`` [-]; broadcast against zeta.

    Returns
    -------
    ndarray or numpy scalar
        g12 [-]; 0 for ``zeta < 0`` (no sphere center closer than sigma/2 to the wall),
        Eq. (35) at ``zeta = 0``, -> 1 far from the wall. May be negative at large nu.
    """
    zeta = as_float(zeta, "zeta")
    nu = check_nu(nu, upper=NU_CLOSE_PACKED)
    zeta, nu = np.broadcast_arrays(zeta, nu)
    out = np.zeros(zeta.shape)
    out[np.isnan(zeta)] = np.nan
    inside = zeta >= 0.0
    for value in np.unique(nu[inside]):
        m = inside & (nu == value)
        out[m] = _g12_one_nu(zeta[m].astype(np.float64), float(value))
    return result(out)


def _second_peak_one(nu: float, zeta_max: float) -> tuple[float, float]:
    grid = np.linspace(0.0, zeta_max, int(round(zeta_max / 0.01)) + 1)
    values = _g12_one_nu(grid, nu)
    rising = np.flatnonzero((values[1:-1] > values[:-2]) & (values[1:-1] >= values[2:])) + 1
    if rising.size == 0:
        raise ValueError(f"g12 has no local maximum on 0 < zeta < {zeta_max} at nu = {nu}")
    i = int(rising[0])
    sol = minimize_scalar(
        lambda z: -_g12_one_nu(np.array([z]), nu)[0],
        bounds=(grid[i - 1], grid[i + 1]),
        method="bounded",
        options={"xatol": 1e-10},
    )
    return float(sol.x), float(-sol.fun)


def second_peak(nu, zeta_max: float = 2.5):
    """Location and height of the second peak of g12, from Eq. (34) numerically.

    g12 falls from its first peak at the wall (``zeta = 0``); the second peak is its first local
    maximum at ``zeta > 0``. It is bracketed on a grid of step 0.01 on ``[0, zeta_max]`` and
    refined by bounded Brent minimization (location to ~1e-10). For ``0.05 <= nu <= 0.74`` it
    lies in ``1 < zeta < 1.61`` (about the window [0.6, 1.6] of the paper's Eq. 36); a plain
    maximum over a fixed window would instead catch the flank of the first peak at low nu
    (g12(0.6) = 1.025 > g12(zeta_2) = 1.005 at nu = 0.1), or, from nu ~ 0.65, the third peak,
    which the growing PY oscillations make higher (2.99 at zeta = 2.42 against 2.95 at 1.003).

    Parameters
    ----------
    nu : array_like
        Bulk volume fraction nu*, ``0 < nu < pi sqrt(2)/6`` [-].
    zeta_max : float, optional
        End of the search; no local maximum below it raises ``ValueError``.

    Returns
    -------
    zeta2, g2 : ndarray or numpy scalar
        Location zeta_2 [-] and height g12(zeta_2) [-], each of nu's shape.
    """
    nu = check_nu(nu, upper=NU_CLOSE_PACKED)
    flat = nu.ravel()
    loc = np.empty(flat.shape)
    height = np.empty(flat.shape)
    for i, value in enumerate(flat):
        loc[i], height[i] = _second_peak_one(float(value), zeta_max)
    return result(loc.reshape(nu.shape)), result(height.reshape(nu.shape))


def second_peak_fit(nu):
    """The paper's empirical fit of the second peak of g12, Eq. (36).

    ``g12(zeta_2) = 1 + 14.1 nu^3.44`` for ``nu <= 0.50`` (stated range 0.05..0.50) and
    ``0.24 + 4.2 nu`` for ``nu >= 0.55`` (up to pi sqrt(2)/6); between 0.50 and 0.55, where the
    paper gives no fit, the result is NaN. Location ``zeta_2 = 1 + 1.89 (pi sqrt(2)/6 - nu)^3.14``
    for ``0.05 <= nu < pi sqrt(2)/6``.

    Parameters
    ----------
    nu : array_like
        Bulk volume fraction nu* [-].

    Returns
    -------
    zeta2, g2 : ndarray or numpy scalar
        Fitted location and height [-].
    """
    nu = check_nu(nu, upper=NU_CLOSE_PACKED)
    loc = 1.0 + 1.89 * (NU_CLOSE_PACKED - nu) ** 3.14
    height = np.where(
        nu <= 0.50, 1.0 + 14.1 * nu**3.44, np.where(nu >= 0.55, 0.24 + 4.2 * nu, np.nan)
    )
    return result(loc), result(height)
