"""Configuration: defaults, overrides, and one clear message per bad field before any work."""
import math

import pytest

from granwall import config
from granwall.config import ConfigError


def test_defaults_are_the_fig2_case():
    cfg = config.load()
    assert (cfg.wall.e, cfg.wall.mu, cfg.wall.beta0) == (0.9, 0.3, 0.0)
    assert cfg.particle_material() == (0.9, 0.3, 0.0)
    assert (cfg.cell.Lx, cfg.cell.Ly, cfg.cell.Lz) == (5.9, 5.9, 5.9)
    assert cfg.cell.volume_fraction == 0.30 and cfg.cell.thermostat_fraction == 0.57
    assert cfg.n_particles() == 118 and cfg.n_hemispheres() == 25
    assert (cfg.run.settle, cfg.run.measure, cfg.run.engine) == (80, 40, "event")


def test_toml_file_and_overrides(tmp_path):
    f = tmp_path / "case.toml"
    f.write_text("[wall]\nmu = inf\ne = 0.7\n[particles]\nmu = 0.1\n[run]\nseed = 4\n")
    cfg = config.load(f, ["wall.beta0=0.4", "cell.Ly=11.7"], seed=9)
    assert math.isinf(cfg.wall.mu) and cfg.wall.e == 0.7 and cfg.wall.beta0 == 0.4
    assert cfg.particle_material() == (0.7, 0.1, 0.4)
    assert cfg.cell.Ly == 11.7 and cfg.run.seed == 9
    assert cfg.to_dict()["wall"]["mu"] == "inf"
    assert config.from_dict(cfg.to_dict()) == cfg  # a written config reads back


@pytest.mark.parametrize("override,field,words", [
    ("wall.e=1.2", "wall.e", "0 <= e <= 1"),
    ("wall.beta0=-1.5", "wall.beta0", "-1"),
    ("wall.mu=-0.1", "wall.mu", "mu >= 0"),
    ("particles.e=-0.1", "particles.e", "0 <= e <= 1"),
    ("cell.Lx=2", "cell.Lx", ">= 3 sigma"),
    ("cell.volume_fraction=0.7", "cell.volume_fraction", "0 < nu <= 0.55"),
    ("run.settle=-1", "run.settle", ">= 0"),
    ("run.measure=0", "run.measure", "> 0"),
    ("wall.colour=1", "wall.colour", "unknown key"),
    ("run.engine='warp'", "run.engine", "timestep"),
])
def test_bad_input_names_field_and_range(override, field, words):
    with pytest.raises(ConfigError) as err:
        config.load(overrides=[override])
    msg = str(err.value)
    assert field in msg and words in msg


def test_volume_fraction_that_cannot_be_placed():
    from granwall.state import initial_state
    cfg = config.load(overrides=["cell.volume_fraction=0.55", "cell.Ly=2", "cell.Lx=3",
                                 "cell.Lz=3"])
    with pytest.raises(ConfigError, match="cell.volume_fraction"):
        initial_state(cfg)


def test_missing_file_and_bad_toml(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        config.load(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[wall\n")
    with pytest.raises(ConfigError, match="not valid TOML"):
        config.load(bad)


def test_too_few_realizations_for_the_batches():
    with pytest.raises(ConfigError, match="run.batches"):
        config.load(overrides=["run.measure=1", "run.batches=10"])
