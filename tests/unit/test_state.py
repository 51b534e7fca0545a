"""The initial state of II.D: placement, velocities, the thermostat's exact T0 and U."""
import numpy as np
import pytest

from granwall import config
from granwall.state import State, initial_state


@pytest.mark.parametrize("overrides", [[], ["cell.volume_fraction=0.45"],
                                       ["cell.Ly=22.3", "flow.shear=2.5"],
                                       ["cell.Lx=4.8", "cell.Ly=4.8", "cell.Lz=5.3"]])
def test_initial_state(overrides):
    cfg = config.load(overrides=overrides)
    s = initial_state(cfg)
    assert s.n == cfg.n_particles() and s.n_hemispheres == cfg.n_hemispheres()
    # no overlaps, all inside the cell
    d = s.pos[:, None, :] - s.pos[None, :, :]
    for a in (0, 2):
        d[..., a] -= s.box[a] * np.round(d[..., a] / s.box[a])
    r = np.sqrt((d**2).sum(-1)) + np.eye(s.n) * 10
    assert r.min() >= 1.0
    assert s.pos[:, 1].min() >= 0.5 and s.pos[:, 1].max() <= cfg.cell.Ly - 1.0  # below hemispheres
    # hemispheres: 2-D Maxwellian with mean (U, 0) and temperature T0 = 1 exactly
    U = cfg.flow.shear
    np.testing.assert_allclose(s.hvel.mean(axis=0), [U, 0.0], atol=1e-12)
    C = s.hvel - s.hvel.mean(axis=0)
    assert np.mean(np.sum(C**2, axis=1)) / 2 == pytest.approx(1.0, rel=1e-12)
    hd = s.hpos[:, None, :] - s.hpos[None, :, :]
    hd[..., 0] -= s.box[0] * np.round(hd[..., 0] / s.box[0])
    hd[..., 1] -= s.box[2] * np.round(hd[..., 1] / s.box[2])
    assert (np.sqrt((hd**2).sum(-1)) + np.eye(s.n_hemispheres) * 10).min() >= 1.0
    # streamwise velocity follows the mean shear rate
    slope = np.polyfit(s.pos[:, 1], s.vel[:, 0], 1)[0]
    assert slope == pytest.approx(U / cfg.cell.Ly, abs=0.1)


def test_reproducible_from_seed_and_snapshot_roundtrip():
    cfg = config.load()
    a, b = initial_state(cfg), initial_state(cfg)
    for k, v in a.snapshot().items():
        np.testing.assert_array_equal(v, b.snapshot()[k])
    c = initial_state(config.load(seed=2))
    assert not np.array_equal(a.pos, c.pos)
    d = State.from_snapshot(a.snapshot())
    np.testing.assert_array_equal(d.vel, a.vel)


def test_sorting_spheres_by_cell_only_renumbers_them():
    """The engines renumber large systems by grid cell (cache locality); rows move together."""
    from granwall.engines.timestep import TimeStepping
    cfg = config.load(overrides=["cell.Lx=16", "cell.Ly=16", "cell.Lz=16"])
    s = initial_state(cfg)
    s.spin[:] = np.random.default_rng(0).normal(size=s.spin.shape)
    before = {tuple(np.r_[p, v, w]) for p, v, w in zip(s.pos, s.vel, s.spin)}
    eng = TimeStepping(cfg, s)
    s.renumber_by_cell(eng._gshape)
    after = {tuple(np.r_[p, v, w]) for p, v, w in zip(s.pos, s.vel, s.spin)}
    assert before == after and s.n > 2000
    cells = np.floor(s.pos / s.box * eng._gshape).astype(int)
    key = (cells[:, 0] * eng._gshape[1] + cells[:, 1]) * eng._gshape[2] + cells[:, 2]
    assert np.all(np.diff(key) >= 0)
    eng.advance(s.n)  # and the engine runs on the renumbered state
