"""Louge's empirical fits of the wall boundary conditions, Eqs. (25)-(29), and their refit.

Louge (Phys. Fluids 6, 2253, 1994; doi:10.1063/1.868176), section III.B, fits a matrix of about 400
simulations with ``0.5 <= e <= 1``, ``0.1 <= mu <= 0.4`` and ``0 <= beta0 <= 0.6``:

- dynamic friction, valid at any slip, Eqs. (25)-(27)::

      S/N = mu [1 - exp(-a r / mu)],
      a   = a1 exp[-a2 (1 - e)] [1 - exp(-a3 mu)] (1 + beta0)^a',
      a'  = a4 [1 - exp(-a5 mu)];

  section III.C-D report that it also holds at low r for larger mu, including ``mu = inf`` where
  its limit is ``S/N = a r`` with ``a = a1 exp[-a2 (1 - e)] (1 + beta0)^a4``;

- flux of fluctuation energy at small slip, Eq. (28)::

      Q / (N sqrt(3T)) = B1 r^2 + B2 r - B3,
      B1 = b1 / (1 + e),  B2 = b2 (1 - e) [1 - exp(-b3 mu)],  B3 = B4 [1 - exp(-B5 mu)],
      B4 = b4 (1 - e)^2 + b5 (1 - e) + b6,  B5 = b7 (1 - e) + b8;

- flux at large slip (the all-sliding plateau), Eq. (29)::

      Q / (N sqrt(3T)) = d1 (1 + e) mu^2 + d2 (1 - e) mu - d3 (1 - e).

The paper's constants are :data:`PAPER`. ``b1 = 0.02`` is kept as printed, although Jenkins' limit
it is compared with is ``3/14 = 0.214`` (docs/notes.md, III.A); the refit tells what the data want.

The refits (:func:`refit_stress_ratio`, :func:`refit_flux`) live in
:mod:`granwall.theory.refit` and are re-exported here.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from granwall.theory._arrays import check_beta0, check_e, check_mu, check_r, result

__all__ = [
    "Constants",
    "PAPER",
    "STRESS_RATIO_CONSTANTS",
    "SMALL_SLIP_FLUX_CONSTANTS",
    "LARGE_SLIP_FLUX_CONSTANTS",
    "initial_slope",
    "stress_ratio",
    "flux_small_slip",
    "flux_large_slip",
    "RefitResult",
    "refit_stress_ratio",
    "refit_flux",
]


@dataclass(frozen=True)
class Constants:
    """The 16 constants of Eqs. (25)-(29) (all dimensionless).

    Immutable; use :meth:`replace` to derive a modified set, e.g.
    ``PAPER.replace(b1=3 / 14)``.
    """

    a1: float
    a2: float
    a3: float
    a4: float
    a5: float
    b1: float
    b2: float
    b3: float
    b4: float
    b5: float
    b6: float
    b7: float
    b8: float
    d1: float
    d2: float
    d3: float

    def replace(self, **changes: float) -> "Constants":
        """A copy with the named constants changed."""
        unknown = set(changes) - set(self.names())
        if unknown:
            raise KeyError(f"unknown constants {sorted(unknown)}; known: {self.names()}")
        return dataclasses.replace(self, **{k: float(v) for k, v in changes.items()})

    def as_dict(self) -> dict[str, float]:
        """``{name: value}`` in the paper's order."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The constants' names in the paper's order."""
        return tuple(f.name for f in dataclasses.fields(cls))


#: The constants printed in section III.B of the paper.
PAPER = Constants(
    a1=0.3537, a2=1.042, a3=4.453, a4=2.068, a5=0.8468,
    b1=0.02, b2=0.3, b3=3.4, b4=1.8, b5=1.1, b6=0.1, b7=4.6, b8=8.6,
    d1=0.522, d2=2.57, d3=1.08,
)  # fmt: skip

#: Names of the constants of each fitted form, in the paper's order.
STRESS_RATIO_CONSTANTS = ("a1", "a2", "a3", "a4", "a5")
SMALL_SLIP_FLUX_CONSTANTS = ("b1", "b2", "b3", "b4", "b5", "b6", "b7", "b8")
LARGE_SLIP_FLUX_CONSTANTS = ("d1", "d2", "d3")


def _one_minus_exp(x):
    """``1 - exp(-x)`` accurately, with ``x = inf`` giving 1."""
    return -np.expm1(-x)


def initial_slope(e, mu, beta0, constants: Constants = PAPER):
    """Slope ``a = d(S/N)/dr`` at ``r = 0`` of the fit, Eqs. (26)-(27).

    ``a = a1 exp[-a2 (1 - e)] [1 - exp(-a3 mu)] (1 + beta0)^a'``, ``a' = a4 [1 - exp(-a5 mu)]``.

    Parameters
    ----------
    e, mu, beta0 : array_like
        Wall collision properties [-]; ``mu = inf`` allowed.
    constants : Constants, optional
        Fit constants (default: the paper's).

    Returns
    -------
    ndarray or numpy scalar
        a [-].
    """
    e, mu, beta0 = check_e(e), check_mu(mu), check_beta0(beta0)
    c = constants
    exponent = c.a4 * _one_minus_exp(c.a5 * mu)
    with np.errstate(divide="ignore"):  # (1 + beta0)^a' at beta0 = -1
        a = c.a1 * np.exp(-c.a2 * (1.0 - e)) * _one_minus_exp(c.a3 * mu) * (1.0 + beta0) ** exponent
    return result(a)


def stress_ratio(r, e, mu, beta0, constants: Constants = PAPER):
    """Dynamic friction coefficient S/N from the empirical fit, Eqs. (25)-(27).

    ``S/N = mu [1 - exp(-a r / mu)]`` with ``a`` from :func:`initial_slope`.

    Parameters
    ----------
    r : array_like
        Normalized slip ``g0 / sqrt(3T)`` (Eq. 14), >= 0 [-].
    e, mu, beta0 : array_like
        Wall collision properties [-]. ``mu = inf`` gives the limit ``S/N = a r`` with
        ``a = a1 exp[-a2 (1 - e)] (1 + beta0)^a4``; ``mu = 0`` gives 0.
    constants : Constants, optional
        Fit constants (default :data:`PAPER`); the refit's ``result.constants`` fits here.

    Returns
    -------
    ndarray or numpy scalar
        S/N [-], broadcast shape of the inputs.
    """
    r, mu = check_r(r), check_mu(mu)
    a = np.asarray(initial_slope(e, mu, beta0, constants))
    with np.errstate(divide="ignore", invalid="ignore"):
        finite = -mu * np.expm1(-a * r / mu)
    out = np.where(np.isinf(mu), a * r, finite)
    out = np.where(mu == 0.0, 0.0, out)
    return result(out)


def flux_small_slip(r, e, mu, constants: Constants = PAPER):
    """Normalized flux of fluctuation energy at small slip, Eq. (28).

    ``Q / (N sqrt(3T)) = B1 r^2 + B2 r - B3``; see the module docstring for B1..B5. The fit
    ignores ``beta0`` (the simulations showed no significant dependence on it).

    Parameters
    ----------
    r : array_like
        Normalized slip ``g0 / sqrt(3T)`` [-].
    e, mu : array_like
        Normal restitution and friction of the wall [-]; ``mu = inf`` gives
        ``B2 = b2 (1 - e)`` and ``B3 = B4``.
    constants : Constants, optional
        Fit constants (default :data:`PAPER`, with ``b1 = 0.02`` as printed).

    Returns
    -------
    ndarray or numpy scalar
        Q / (N sqrt(3T)) [-].
    """
    r, e, mu = check_r(r), check_e(e), check_mu(mu)
    c = constants
    one_minus_e = 1.0 - e
    b1_coef = c.b1 / (1.0 + e)
    b2_coef = c.b2 * one_minus_e * _one_minus_exp(c.b3 * mu)
    b4_coef = c.b4 * one_minus_e**2 + c.b5 * one_minus_e + c.b6
    b5_coef = c.b7 * one_minus_e + c.b8
    b3_coef = b4_coef * _one_minus_exp(b5_coef * mu)
    return result(b1_coef * r**2 + b2_coef * r - b3_coef)


def flux_large_slip(e, mu, constants: Constants = PAPER):
    """Normalized flux of fluctuation energy at large slip (all-sliding plateau), Eq. (29).

    ``Q / (N sqrt(3T)) = d1 (1 + e) mu^2 + d2 (1 - e) mu - d3 (1 - e)``. Jenkins' Eq. (23) is the
    same form with ``d1 = 21/16``, ``d2 = 0``, ``d3 = 3/8``.

    Parameters
    ----------
    e, mu : array_like
        Normal restitution and friction of the wall [-]. ``mu = inf`` gives ``inf``: no plateau
        exists at high friction, where large slip cannot be reached (section III.D).
    constants : Constants, optional
        Fit constants (default :data:`PAPER`).

    Returns
    -------
    ndarray or numpy scalar
        Q / (N sqrt(3T)) [-].
    """
    e, mu = check_e(e), check_mu(mu)
    c = constants
    with np.errstate(invalid="ignore"):
        out = c.d1 * (1.0 + e) * mu**2 + c.d2 * (1.0 - e) * mu - c.d3 * (1.0 - e)
    return result(np.where(np.isinf(mu), np.inf, out))


_REFIT_NAMES = ("RefitResult", "refit_stress_ratio", "refit_flux")


def __getattr__(name: str):
    # The refits (granwall.theory.refit) import the forms above; resolving their names lazily
    # (PEP 562) keeps the import graph acyclic whichever module is imported first.
    if name in _REFIT_NAMES:
        from granwall.theory import refit

        return getattr(refit, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_REFIT_NAMES))
