"""Prediction table and the ``granwall theory`` entry point."""
import json

import numpy as np
import pytest

from granwall.theory import fits, hab, jenkins, kinetic
from granwall.commands.theory import main_theory
from granwall.theory.table import COLUMNS, format_prediction_table, prediction_table


def test_rows_hold_every_prediction():
    r = [0.5, 1.0, 2.0]
    rows = prediction_table(0.9, 0.3, 0.0, r, nu=0.3)
    assert len(rows) == 3
    assert list(rows[0]) == list(COLUMNS)
    for row, ri in zip(rows, r):
        assert row["r"] == ri
        assert row["mu0_bar"] == pytest.approx(1.995)
        assert row["regime"] == "no_sliding"
        assert row["S_over_N_no_sliding"] == jenkins.stress_ratio_no_sliding(ri, 0.9, 0.0)
        assert row["S_over_N_fit"] == fits.stress_ratio(ri, 0.9, 0.3, 0.0)
        assert row["R_no_sliding"] == pytest.approx(1.5 * ri)
        assert row["R_all_sliding"] == pytest.approx(row["mu0_bar"])
        assert row["Q_over_N_sqrt3T_fit_small_slip"] == fits.flux_small_slip(ri, 0.9, 0.3)
        assert row["Q_over_N_sqrt3T_fit_large_slip"] == fits.flux_large_slip(0.9, 0.3)
        assert row["D_over_N_sqrt3T_all_sliding"] == jenkins.dissipation_all_sliding(ri, 0.9, 0.3)
        assert row["g12_contact"] == hab.g12_contact(0.3)
        assert row["collision_flux"] == kinetic.collision_flux(0.3, hab.g12_contact(0.3))
        n_over = 0.5 * 0.3 * hab.g12_contact(0.3) * 1.9
        assert row["normal_stress_over_rho_p_T"] == pytest.approx(n_over)
        assert all(isinstance(v, (float, str)) for v in row.values())


def test_without_nu_and_scalar_r():
    rows = prediction_table(0.7, np.inf, 0.5, 1.0)
    assert len(rows) == 1 and "g12_contact" not in rows[0]
    assert rows[0]["S_over_N_fit"] == pytest.approx(fits.stress_ratio(1.0, 0.7, np.inf, 0.5))


def test_format():
    text = format_prediction_table(prediction_table(0.9, 0.3, 0.0, np.linspace(0.1, 3, 4), nu=0.3))
    lines = text.splitlines()
    assert lines[0].startswith("e ") and "= 0.9" in lines[0]
    assert any(line.startswith("mu0_bar (19)") and line.endswith("1.995") for line in lines)
    header = lines[-5]
    assert header.split()[0] == "r" and "S/N fit(25)" in header
    assert len({len(line) for line in lines[-5:]}) == 1  # aligned
    assert format_prediction_table([]) == ""


def test_main_theory_text(capsys):
    argv = ["--e", "0.9", "--mu", "0.3", "--beta0", "0", "--nu", "0.3", "--r", "0.1:3:5"]
    assert main_theory(argv) == 0
    out = capsys.readouterr().out
    assert "g12(0) (35)" in out and len(out.splitlines()) > 5


def test_main_theory_json(capsys):
    assert main_theory(["--mu", "inf", "--r", "0.5,1", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [row["r"] for row in rows] == [0.5, 1.0]
    assert rows[0]["mu"] is None and rows[0]["S_over_N_all_sliding"] is None  # inf -> null


def test_main_theory_errors(capsys):
    with pytest.raises(SystemExit) as exc:
        main_theory(["--r", "1:2:x"])
    assert exc.value.code == 2
    with pytest.raises(SystemExit) as exc:
        main_theory(["--e", "1.5"])
    assert exc.value.code == 2
    assert "restitution" in capsys.readouterr().err
