"""Jenkins' boundary conditions for a flat, frictional wall: Eqs. (19)-(24) and (43)-(46).

Jenkins (J. Appl. Mech. 59, 120, 1992; doi:10.1115/1.2899416) integrates Walton's collision law
over a simple velocity distribution (all fluctuation speeds equal to sqrt(3T), no spin
fluctuations) and obtains the wall traction and the energy budget in two asymptotic limits, quoted
by Louge (Phys. Fluids 6, 2253, 1994; doi:10.1063/1.868176), section III.A and IV.F:

- "large friction / no sliding": every impact sticks, impulse J(2) of Eq. (11);
- "small friction / all sliding": every impact slides, impulse J(1) of Eq. (7).

All quantities are dimensionless: the slip is ``r = g0 / sqrt(3T)`` (Eq. 14), stresses are
normalized by the normal stress N and the energy flux Q and dissipation D by ``N sqrt(3T)``.
The energy balance at the wall is ``Q = g0 S - D`` (Eq. 45), i.e. in these units
``Q / (N sqrt(3T)) = r (S/N) - D / (N sqrt(3T))``; Eqs. (20), (21) and (44) satisfy it exactly,
and Eqs. (22), (23) and (43) satisfy it up to the ``mu / (10 r)`` term (Eq. 46).

Every function broadcasts its arguments and returns an ndarray (numpy scalar for scalar input).
Inputs outside ``0 <= e <= 1``, ``-1 <= beta0 <= 1``, ``mu >= 0`` (``inf`` allowed), ``r >= 0``
raise ``ValueError``.
"""
from __future__ import annotations

import numpy as np

from granwall.theory._arrays import check_beta0, check_e, check_mu, check_r, result

__all__ = [
    "mu0_bar",
    "stress_ratio_no_sliding",
    "flux_no_sliding",
    "stress_ratio_all_sliding",
    "flux_all_sliding",
    "normalized_stress_ratio",
    "dissipation_all_sliding",
    "dissipation_no_sliding",
    "friction_regime",
    "NO_SLIDING",
    "ALL_SLIDING",
]

#: Label of the "large friction / no sliding" limit returned by :func:`friction_regime`.
NO_SLIDING = "no_sliding"
#: Label of the "small friction / all sliding" limit returned by :func:`friction_regime`.
ALL_SLIDING = "all_sliding"


def mu0_bar(e, mu, beta0):
    """Friction parameter of Jenkins' theory, Eq. (19).

    ``mu0_bar = -tan(gamma0) = (7/2) mu (1 + e) / (1 + beta0)``, where gamma0 is the collision angle
    at which sliding stops (Eq. 10).

    Parameters
    ----------
    e : array_like
        Coefficient of normal restitution of the wall, 0..1 [-].
    mu : array_like
        Coefficient of Coulomb friction of the wall, >= 0, ``inf`` allowed [-].
    beta0 : array_like
        Coefficient of tangential restitution of the wall, -1..1 [-].

    Returns
    -------
    ndarray or numpy scalar
        mu0_bar [-], broadcast shape of the inputs. ``inf`` when ``mu = inf`` or ``beta0 = -1``
        with ``mu > 0`` (a smooth sphere, beta0 = -1, never needs friction to stick); ``0`` when
        ``mu = 0``.
    """
    e, mu, beta0 = check_e(e), check_mu(mu), check_beta0(beta0)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = 3.5 * mu * (1.0 + e) / (1.0 + beta0)
    out = np.where(mu == 0.0, 0.0, out)
    return result(out)


def stress_ratio_no_sliding(r, e, beta0):
    """Dynamic friction S/N in the large friction / no sliding limit, Eq. (20).

    ``S/N = (3/7) (1 + beta0) / (1 + e) r``.

    Parameters
    ----------
    r : array_like
        Normalized slip of the contact point, ``g0 / sqrt(3T)`` (Eq. 14), >= 0 [-].
    e, beta0 : array_like
        Normal and tangential restitution of the wall [-].

    Returns
    -------
    ndarray or numpy scalar
        S/N [-].
    """
    r, e, beta0 = check_r(r), check_e(e), check_beta0(beta0)
    return result((3.0 / 7.0) * (1.0 + beta0) / (1.0 + e) * r)


def flux_no_sliding(r, e, beta0):
    """Normalized flux of fluctuation energy in the no-sliding limit, Eq. (21).

    ``Q / (N sqrt(3T)) = 3 / (28 (1 + e)) [2 (1 + beta0)^2 r^2 - (1 - beta0^2)] - (3/8)(1 - e)``.

    Parameters
    ----------
    r : array_like
        Normalized slip ``g0 / sqrt(3T)`` [-].
    e, beta0 : array_like
        Normal and tangential restitution of the wall [-].

    Returns
    -------
    ndarray or numpy scalar
        Q / (N sqrt(3T)) [-]; positive when the wall feeds fluctuation energy to the flow.
    """
    r, e, beta0 = check_r(r), check_e(e), check_beta0(beta0)
    out = (3.0 / (28.0 * (1.0 + e))) * (2.0 * (1.0 + beta0) ** 2 * r**2 - (1.0 - beta0**2)) - (
        3.0 / 8.0
    ) * (1.0 - e)
    return result(out)


def stress_ratio_all_sliding(mu):
    """Dynamic friction S/N in the small friction / all sliding limit, Eq. (22): ``S/N = mu``.

    Parameters
    ----------
    mu : array_like
        Coefficient of friction of the wall, >= 0 [-].

    Returns
    -------
    ndarray or numpy scalar
        S/N [-] (a float copy of ``mu``).

    Notes
    -----
    Eq. (22) is the ``r -> inf`` limit. In Jenkins' delta-distribution model the all-sliding
    value is ``mu [1 - 1/(10 r^2)]`` (docs/notes.md, III.A), which with Eq. (43) satisfies
    ``Q = g0 S - D`` exactly.
    """
    mu = check_mu(mu)
    return result(np.array(mu, dtype=np.float64, copy=True))


def flux_all_sliding(e, mu):
    """Normalized flux of fluctuation energy in the all-sliding limit, Eq. (23).

    ``Q / (N sqrt(3T)) = (3/8) [(7/2)(1 + e) mu^2 - (1 - e)]``, independent of r (the large-slip
    plateau, Eq. 46).

    Parameters
    ----------
    e : array_like
        Normal restitution of the wall [-].
    mu : array_like
        Coefficient of friction of the wall [-]; ``inf`` gives ``inf`` (the limit does not apply
        there: an infinitely rough wall never lets spheres slide).

    Returns
    -------
    ndarray or numpy scalar
        Q / (N sqrt(3T)) [-].
    """
    e, mu = check_e(e), check_mu(mu)
    with np.errstate(invalid="ignore"):
        out = (3.0 / 8.0) * (3.5 * (1.0 + e) * mu**2 - (1.0 - e))
    return result(np.where(np.isinf(mu), np.inf, out))


def normalized_stress_ratio(S_over_N, e, beta0):
    """Jenkins' normalized stress ratio R, Eq. (24).

    ``R = (7/2) (1 + e) / (1 + beta0) S/N``, so that ``R = 3r/2`` in the no-sliding limit
    (Eq. 20) and ``R = mu0_bar`` in the all-sliding limit (Eqs. 19, 22).

    Parameters
    ----------
    S_over_N : array_like
        Dynamic friction coefficient S/N [-].
    e, beta0 : array_like
        Normal and tangential restitution of the wall [-]; ``beta0 = -1`` gives ``inf`` for
        ``S/N > 0``.

    Returns
    -------
    ndarray or numpy scalar
        R [-].
    """
    e, beta0 = check_e(e), check_beta0(beta0)
    s = np.asarray(S_over_N, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = 3.5 * (1.0 + e) / (1.0 + beta0) * s
    return result(out)


def dissipation_all_sliding(r, e, mu):
    """Normalized dissipation at the wall in the all-sliding limit, Eq. (43).

    ``D / (N sqrt(3T)) = mu [r - (21/16)(1 + e) mu + 1/(10 r)] + (3/8)(1 - e)``; the ``o(1/r^3)``
    remainder (``O(1/r^3)`` per docs/notes.md) is dropped.

    Parameters
    ----------
    r : array_like
        Normalized slip ``g0 / sqrt(3T)`` [-]; an asymptotic form for large r (``r = 0`` gives
        ``inf`` for ``mu > 0``).
    e, mu : array_like
        Normal restitution and friction coefficient of the wall [-]. ``mu = inf`` gives ``-inf``
        (the limit does not apply to an infinitely rough wall).

    Returns
    -------
    ndarray or numpy scalar
        D / (N sqrt(3T)) [-].
    """
    r, e, mu = check_r(r), check_e(e), check_mu(mu)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        out = mu * (r - (21.0 / 16.0) * (1.0 + e) * mu + 1.0 / (10.0 * r)) + (3.0 / 8.0) * (1.0 - e)
    return result(out)


def dissipation_no_sliding(r, e, beta0):
    """Normalized dissipation at the wall in the no-sliding limit, Eq. (44).

    ``D / (N sqrt(3T)) = (3/28) (1 - beta0^2) / (1 + e) (2 r^2 + 1) + (3/8)(1 - e)``.

    Parameters
    ----------
    r : array_like
        Normalized slip ``g0 / sqrt(3T)`` [-].
    e, beta0 : array_like
        Normal and tangential restitution of the wall [-].

    Returns
    -------
    ndarray or numpy scalar
        D / (N sqrt(3T)) [-]; zero for elastic (e = 1), perfectly smooth or rough (|beta0| = 1)
        walls.
    """
    r, e, beta0 = check_r(r), check_e(e), check_beta0(beta0)
    out = (3.0 / 28.0) * (1.0 - beta0**2) / (1.0 + e) * (2.0 * r**2 + 1.0) + (3.0 / 8.0) * (1.0 - e)
    return result(out)


def friction_regime(e, mu, beta0):
    """Which of Jenkins' two limits applies to a wall, from ``mu0_bar`` of Eq. (19).

    The paper's criteria "mu > mu/mu0_bar" and "mu < mu/mu0_bar" (section III.A) are garbled; as
    in docs/notes.md they are read as ``mu0_bar > 1`` (large friction / no sliding) and
    ``mu0_bar < 1`` (small friction / all sliding). The boundary case ``mu0_bar = 1`` is labelled
    all sliding. ``mu = inf`` is always no sliding.

    Parameters
    ----------
    e, mu, beta0 : array_like
        Wall collision properties [-].

    Returns
    -------
    str or ndarray of str
        ``"no_sliding"`` or ``"all_sliding"`` (:data:`NO_SLIDING`, :data:`ALL_SLIDING`): a plain
        ``str`` when every argument is a scalar, otherwise an array of the broadcast shape with
        dtype ``<U11``.
    """
    m = np.asarray(mu0_bar(e, mu, beta0))
    out = np.where(m > 1.0, NO_SLIDING, ALL_SLIDING)
    return str(out[()]) if out.ndim == 0 else out
