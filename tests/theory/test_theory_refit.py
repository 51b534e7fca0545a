"""Refits of Eqs. (25)-(29) on synthetic tables generated from the paper's constants plus noise.

The synthetic matrix mimics the paper's (section III.B): e in {0.5, 0.7, 0.9, 1}, mu in
{0.1, 0.2, 0.3, 0.4, inf}, beta0 in {0, 0.3, 0.6}, 8 slips each: 480 rows. Noise is Gaussian
with a fixed seed. Over 40 seeds (measured while writing these tests) the pulls
(fit - paper)/stderr of every constant had mean within 0.26 of 0 and standard deviation 0.79-1.15,
i.e. the reported standard errors are right; the largest |pull| in 440 draws was 3.85.
"""
import warnings

import numpy as np
import pytest

from granwall.theory import fits as F
from granwall.theory import refit as R
from granwall.theory import jenkins as J
from granwall.theory.refit import LARGE_SLIP, SMALL_SLIP, large_slip_rows


def _grid(r=np.linspace(0.1, 3.0, 8), e=(0.5, 0.7, 0.9, 1.0), mu=(0.1, 0.2, 0.3, 0.4, np.inf),
          beta0=(0.0, 0.3, 0.6)):  # fmt: skip
    ee, mm, bb, rr = np.meshgrid(e, mu, beta0, r, indexing="ij")
    return {"e": ee.ravel(), "mu": mm.ravel(), "beta0": bb.ravel(), "r": rr.ravel()}


def stress_table(seed, weighted=True, sigma=None, constants=F.PAPER, **grid):
    """Errors 2% + 0.002 of S/N, or a constant ``sigma``."""
    rng = np.random.default_rng(seed)
    t = _grid(**grid)
    y = F.stress_ratio(t["r"], t["e"], t["mu"], t["beta0"], constants=constants)
    err = 0.02 * y + 0.002 if sigma is None else np.full(y.size, sigma)
    t["S_over_N"] = y + rng.normal(size=y.size) * err
    if weighted:
        t["S_over_N_err"] = err
    return t


def flux_table(seed, weighted=True, constants=F.PAPER, sigma=0.01, **grid):
    rng = np.random.default_rng(seed)
    grid.setdefault("r", np.linspace(0.1, 4.0, 8))
    t = _grid(**grid)
    large = large_slip_rows(t)
    finite_mu = np.where(np.isinf(t["mu"]), 0.0, t["mu"])
    y = np.where(
        large,
        F.flux_large_slip(t["e"], finite_mu, constants=constants),
        F.flux_small_slip(t["r"], t["e"], t["mu"], constants=constants),
    )
    err = np.full(y.size, sigma)
    t["Q_over_N_sqrt3T"] = y + rng.normal(size=y.size) * err
    if weighted:
        t["Q_over_N_sqrt3T_err"] = err
    return t


def _assert_pulls_below(res, limit=3.0):
    pulls = res.pulls()
    assert pulls, "nothing was fitted"
    bad = {k: round(v, 2) for k, v in pulls.items() if abs(v) >= limit}
    assert not bad, f"constants off by >= {limit} sigma: {bad}\n{res.summary()}"


class TestStressRatio:
    def test_recovers_paper_constants_weighted(self):
        res = R.refit_stress_ratio(stress_table(seed=0))
        assert res.free == ("a1", "a3", "a2", "a4", "a5") and res.fixed == ()
        assert res.held == {}  # well determined at the solution: nothing held
        assert res.weighted
        _assert_pulls_below(res)  # seed 0: pulls -1.09, -0.02, -0.22, 0.21, 1.39
        assert abs(res.chi2_dof - 1) < 3 * np.sqrt(2 / res.dof)
        # stderr of a1 is ~0.5% with this noise
        assert res.stderr["a1"] / res.constants.a1 < 0.01
        assert res.covariance.shape == (5, 5)
        assert res.residuals.shape == (480,) and np.all(np.isfinite(res.residuals))
        # the fitted constants plug back into the forms
        r = np.linspace(0.1, 3, 5)
        np.testing.assert_allclose(
            F.stress_ratio(r, 0.9, 0.3, 0.0, constants=res.constants),
            F.stress_ratio(r, 0.9, 0.3, 0.0),
            rtol=0.02,
        )

    def test_recovers_paper_constants_unweighted(self):
        t = stress_table(seed=1, weighted=False, sigma=0.005)
        res = R.refit_stress_ratio(t)
        assert not res.weighted
        _assert_pulls_below(res)  # seed 1: pulls 0.49, -1.71, 0.98, -0.51, 1.40
        # unweighted: chi2/dof estimates the noise variance; this seed's noise has a sample
        # variance of 0.83 * 0.005^2 (a 2.6-sigma low draw), which the fit reproduces
        noise = t["S_over_N"] - F.stress_ratio(t["r"], t["e"], t["mu"], t["beta0"])
        assert res.chi2_dof == pytest.approx(np.mean(noise**2), rel=0.02)
        assert abs(res.chi2_dof / 0.005**2 - 1) < 4 * np.sqrt(2 / res.dof)

    def test_standard_errors_have_unit_pulls(self):
        # 40 seeds: the sample std of unit-normal pulls is 1 +- 0.11, the mean 0 +- 0.16
        pulls = np.array([list(R.refit_stress_ratio(stress_table(s)).pulls().values())
                          for s in range(40)])  # fmt: skip
        assert np.all(np.abs(pulls.mean(axis=0)) < 0.5)
        assert np.all((pulls.std(axis=0) > 0.65) & (pulls.std(axis=0) < 1.35))

    def test_degenerate_table_keeps_paper_values(self):
        # one e, beta0 = 0 only: a2 (only a1 exp(-a2(1-e)) is seen), a4 and a5 (ln(1+beta0) = 0)
        # cannot be determined and keep the paper's values
        res = R.refit_stress_ratio(stress_table(seed=2, e=(0.9,), beta0=(0.0,)))
        assert res.free == ("a1", "a3")
        assert res.fixed == ("a2", "a4", "a5")
        for k in res.fixed:
            assert getattr(res.constants, k) == getattr(F.PAPER, k)
        _assert_pulls_below(res)

    def test_infinite_friction_only(self):
        # mu = inf: 1 - exp(-a3 mu) = 1 and a' = a4, so a3 and a5 are undetermined
        res = R.refit_stress_ratio(stress_table(seed=3, mu=(np.inf,)))
        assert res.free == ("a1", "a2", "a4")
        _assert_pulls_below(res)

    def test_explicit_free(self):
        res = R.refit_stress_ratio(stress_table(seed=4), free=["a1"])
        assert res.free == ("a1",) and res.dof == 479
        with pytest.raises(KeyError):
            R.refit_stress_ratio(stress_table(seed=4), free=["b1"])

    def test_nan_rows_ignored_and_bad_errors_unweighted(self):
        t = stress_table(seed=5)
        t["S_over_N"][:10] = np.nan
        t["S_over_N_err"][20] = 0.0
        with pytest.warns(RuntimeWarning, match="unweighted"):
            res = R.refit_stress_ratio(t)
        assert not res.weighted
        assert np.all(np.isnan(res.residuals[:10])) and res.used.sum() == 470

    def test_dataframe_input(self):
        pd = pytest.importorskip("pandas")
        res = R.refit_stress_ratio(pd.DataFrame(stress_table(seed=0)))
        ref = R.refit_stress_ratio(stress_table(seed=0))
        assert res.constants == ref.constants

    def test_missing_column(self):
        t = stress_table(seed=0)
        del t["beta0"]
        with pytest.raises(KeyError, match="beta0"):
            R.refit_stress_ratio(t)


class TestFlux:
    def test_recovers_paper_constants(self):
        res = R.refit_flux(flux_table(seed=0))
        assert set(res.free) == set(F.SMALL_SLIP_FLUX_CONSTANTS + F.LARGE_SLIP_FLUX_CONSTANTS)
        assert res.held == {}
        _assert_pulls_below(res)  # seed 0: largest |pull| 1.09 (b4)
        assert abs(res.chi2_dof - 1) < 3 * np.sqrt(2 / res.dof)
        assert set(res.parts) == {SMALL_SLIP, LARGE_SLIP}
        assert res.parts[LARGE_SLIP].free == ("d1", "d3", "d2")
        assert res.covariance.shape == (11, 11)
        # block diagonal: the two regimes are fitted independently
        assert np.all(res.covariance[:8, 8:] == 0)

    def test_regime_split_default(self):
        t = flux_table(seed=0)
        res = R.refit_flux(t)
        m0 = J.mu0_bar(t["e"], np.where(np.isinf(t["mu"]), 0, t["mu"]), t["beta0"])
        expect = np.isfinite(t["mu"]) & (t["r"] >= np.sqrt(1 + m0**2))
        np.testing.assert_array_equal(res.regime == LARGE_SLIP, expect)
        assert np.all(res.regime[np.isinf(t["mu"])] == SMALL_SLIP)

    def test_split_by_threshold_and_sliding_fraction(self):
        t = flux_table(seed=0)
        by_r = large_slip_rows(t, r_split=2.0)
        assert np.array_equal(by_r, np.isfinite(t["mu"]) & (t["r"] >= 2.0))
        t["sliding_fraction"] = np.where(t["r"] > 3.0, 0.99, 0.5)
        assert np.array_equal(large_slip_rows(t), np.isfinite(t["mu"]) & (t["r"] > 3.0))

    def test_standard_errors_have_unit_pulls(self):
        pulls = np.array([list(R.refit_flux(flux_table(s)).pulls().values()) for s in range(40)])
        assert np.all(np.abs(pulls.mean(axis=0)) < 0.5)
        assert np.all((pulls.std(axis=0) > 0.65) & (pulls.std(axis=0) < 1.35))

    def test_small_slip_only(self):
        # mu = inf only: no plateau, d1..d3 keep the paper's values; exp(-b3 mu), exp(-B5 mu) = 0
        # so b3, b7, b8 drop out; B4 is quadratic in (1 - e) with 4 values of e: b4, b5, b6 fitted
        res = R.refit_flux(flux_table(seed=6, mu=(np.inf,)))
        assert set(res.parts) == {SMALL_SLIP}
        assert set(res.free) == {"b1", "b2", "b4", "b5", "b6"}
        assert {"b3", "b7", "b8", "d1", "d2", "d3"} <= set(res.fixed)
        assert res.constants.d1 == F.PAPER.d1
        _assert_pulls_below(res)

    def test_jenkins_b1_is_found_when_data_want_it(self):
        # data built with Jenkins' b1 = 3/14 instead of the printed 0.02: the refit moves b1
        true = F.PAPER.replace(b1=3 / 14)
        t = _grid(r=np.linspace(0.1, 1.5, 8), mu=(0.3, 0.4, np.inf))
        rng = np.random.default_rng(7)
        t["Q_over_N_sqrt3T"] = F.flux_small_slip(t["r"], t["e"], t["mu"], constants=true)
        t["Q_over_N_sqrt3T"] += 0.01 * rng.normal(size=t["r"].size)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            res = R.refit_flux(t, r_split=np.inf)
        assert abs(res.constants.b1 - 3 / 14) < 3 * res.stderr["b1"]
        assert abs(res.pulls()["b1"]) > 20  # far from the paper's 0.02
