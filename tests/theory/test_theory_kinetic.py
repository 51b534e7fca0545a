"""Collision integral and 2-D transition relations, Eqs. (37)-(42)."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from granwall.theory import hab
from granwall.theory import kinetic as K


def test_normal_stress_isotropic_hand_worked():
    # (1/2) rho_p nu g12(0) (1 + e) T = 0.5 * 2500 * 0.3 * 3.2653061 * 1.9 * 0.01
    #   = 1250 * 0.3 = 375; * 3.2653061 = 1224.4898; * 1.9 = 2326.5306; * 0.01 = 23.265306 Pa
    g0 = hab.g12_contact(0.3)
    n = K.normal_stress_isotropic(2500.0, 0.3, g0, 0.9, 0.01)
    assert n == pytest.approx(23.265306, rel=1e-7)


def test_eq37_reduces_to_eq38_for_isotropic_velocities():
    # <C_y^- C_y^-> = T/2 for an isotropic distribution (NOTES.md)
    args = (2.0, np.array([0.1, 0.4]), np.array([1.5, 5.0]), 0.7)
    np.testing.assert_allclose(
        K.normal_stress(*args, 0.5 * 3.0), K.normal_stress_isotropic(*args, 3.0)
    )


def test_relative_normal_stress_is_contact_fraction():
    # if Eq. (37) holds, eta = nu* g12(0) (Fig. 28)
    nu, g0, e, cy2 = 0.35, hab.g12_contact(0.35), 0.8, 0.4
    n = K.normal_stress(1.7, nu, g0, e, cy2)
    assert K.relative_normal_stress(n, 1.7, e, cy2) == pytest.approx(nu * g0)


def test_collision_flux_prefactor_from_kinetic_theory():
    # one-sided flux of centres through a plane, Maxwellian of variance T = 1 per component:
    # int_{c<0} |c| exp(-c^2/2)/sqrt(2 pi) dc = 1/sqrt(2 pi); number density n = 6 nu / pi
    one_sided, _ = quad(lambda c: -c * np.exp(-c * c / 2) / np.sqrt(2 * np.pi), -np.inf, 0.0)
    assert one_sided == pytest.approx(1 / np.sqrt(2 * np.pi), rel=1e-10)
    assert K.COLLISION_FLUX_PREFACTOR == pytest.approx((6 / np.pi) * one_sided, rel=1e-10)
    assert K.COLLISION_FLUX_PREFACTOR == pytest.approx(0.7619236, rel=1e-7)
    # nu = 0.3 with Eq. (35): 0.7619236 * 0.3 * 3.2653061 = 0.746374
    assert K.collision_flux(0.3, hab.g12_contact(0.3)) == pytest.approx(0.746374, rel=1e-6)


def test_disk_relations_hand_worked():
    # Eq. (42) at 0.5: (16 - 3.5) / (16 * 0.25) = 3.125; Eq. (41): 0.5 (1 + 2*0.5*3.125) = 2.0625
    assert K.disk_contact_value(0.5) == pytest.approx(3.125, rel=1e-15)
    assert K.disk_pressure(1.0, 0.5, 1.0) == pytest.approx(2.0625, rel=1e-15)
    assert K.disk_contact_value(0.0) == 1.0


def test_wall_layer_transition_fraction():
    nu = K.wall_layer_transition_fraction()
    assert nu == pytest.approx(0.665, abs=5e-4)  # the paper's value; computed 0.66509
    # it solves Eqs. (40)-(41): N_Delta / (rho_p nu_Delta T_Delta) = 6.9
    assert K.disk_pressure(1.0, nu, 1.0) / K.NU_HEXAGONAL == pytest.approx(6.9, rel=1e-12)
    assert K.NU_HEXAGONAL == pytest.approx(0.9068997, rel=1e-7)
    # a larger transition pressure needs a denser layer
    assert K.wall_layer_transition_fraction(8.0) > nu
    with pytest.raises(ValueError):
        K.wall_layer_transition_fraction(-1.0)


def test_maxwellians_of_the_histograms_are_normalised():
    """Eq. (33): phi integrates to one over the dimensionless velocity space; the flux-weighted
    one over the incoming half (u_y < 0), with mean incoming u_y = -sqrt(pi/6) (-1.25 sqrt(T))."""
    from granwall.theory.kinetic import flux_maxwellian, maxwellian

    u = np.linspace(-3.0, 3.0, 241)
    du = u[1] - u[0]
    X, Y, Z = np.meshgrid(u, u, u, indexing="ij")
    assert maxwellian(X, Y, Z).sum() * du**3 == pytest.approx(1.0, rel=1e-6)
    f = np.where(Y < 0, flux_maxwellian(X, Y, Z), 0.0)
    assert f.sum() * du**3 == pytest.approx(1.0, rel=1e-3)
    assert (f * Y).sum() / f.sum() == pytest.approx(-math.sqrt(math.pi / 6.0), rel=1e-3)
