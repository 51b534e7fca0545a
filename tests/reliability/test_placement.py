"""Placement of the initial array: the same choice and the same bits as the former loops, and
fast where those loops took minutes."""
import math
import time

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from granwall import config, state
from granwall.config import ConfigError


def _old_stacked_layers(n, Lx, Lz, y0, y1):
    """The loop over every candidate that _stacked_layers replaced (verbatim)."""
    height = y1 - y0
    best = None
    max_layers = max(1, int(math.floor(height / 0.5)) + 1)
    for layers in range(1, max_layers + 1):
        per_layer = math.ceil(n / layers)
        for rows in range(2, 2 * int(Lz) + 3, 2):
            cols = math.ceil(per_layer / rows)
            ax, az = Lx / cols, Lz / rows
            dy = height / (layers - 1) if layers > 1 else math.inf
            d_in = min(ax, math.hypot(ax / 2, az), 2 * az)
            h_ab = min(math.hypot(ax / 2, az / 3), 2 * az / 3)
            d_ab = math.hypot(h_ab, dy) if layers > 1 else math.inf
            d_aa = 2 * dy if layers > 2 else math.inf
            dmin = min(d_in, d_ab, d_aa)
            if best is None or dmin > best[0]:
                best = (dmin, layers, rows, cols)
    return best


def _old_sites(layers, rows, cols, Lx, Lz, y0, y1):
    ax, az = Lx / cols, Lz / rows
    dy = (y1 - y0) / (layers - 1) if layers > 1 else 0.0
    sites = []
    for k in range(layers):
        y = y0 + k * dy if layers > 1 else 0.5 * (y0 + y1)
        for j in range(rows):
            for i in range(cols):
                x = (i + 0.5 * (j % 2) + 0.5 * (k % 2)) * ax
                z = (j + (k % 2) / 3.0) * az
                sites.append((x % Lx, y, z % Lz))
    return np.array(sites)


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 3000), Lx=st.floats(3.0, 40.0), Lz=st.floats(3.0, 40.0),
       Ly=st.floats(2.0, 40.0), top=st.sampled_from([0.5, 1.0]))
def test_the_array_chosen_and_its_sites_are_those_of_the_former_loops(n, Lx, Ly, Lz, top):
    y0, y1 = 0.52, Ly - top - 0.02
    best = state._stacked_layers(n, Lx, Lz, y0, y1)
    assert best == _old_stacked_layers(n, Lx, Lz, y0, y1)
    _, layers, rows, cols = best
    if layers * rows * cols <= 20000:
        new = state._lattice_sites(layers, rows, cols, Lx, Lz, y0, y1)
        assert np.array_equal(new, _old_sites(layers, rows, cols, Lx, Lz, y0, y1))


def test_ties_keep_the_first_candidate():
    """A cubic cell has many equal candidates: the first in the loop's order is kept."""
    for n in (8, 64, 118, 500):
        assert state._stacked_layers(n, 6.0, 6.0, 0.52, 5.48) == \
            _old_stacked_layers(n, 6.0, 6.0, 0.52, 5.48)


def test_default_initial_state_is_unchanged():
    cfg = config.load()
    rng = np.random.default_rng(cfg.run.seed)
    c = cfg.cell
    y0, y1 = 0.52, c.Ly - 1.0 - 0.02
    _, layers, rows, cols = _old_stacked_layers(cfg.n_particles(), c.Lx, c.Lz, y0, y1)
    sites = _old_sites(layers, rows, cols, c.Lx, c.Lz, y0, y1)
    old = sites[np.sort(rng.choice(len(sites), size=cfg.n_particles(), replace=False))]
    assert np.array_equal(state.initial_state(cfg).pos, old)


def test_a_large_sparse_cell_is_placed_fast_and_an_impossible_one_fails_at_once():
    # 2e6 candidate arrays (the former loop: 4 s on a quiet core)
    t0 = time.perf_counter()
    pos = state.hexagonal_array(5_700, (3.0, 1.0e3, 1.0e3), np.random.default_rng(1))
    assert len(pos) == 5_700 and time.perf_counter() - t0 < 2.5
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match="cannot be placed"):
        state.hexagonal_array(40, (3.0, 2.0, 3.0), np.random.default_rng(1))
    assert time.perf_counter() - t0 < 1


@pytest.mark.slow
def test_a_huge_sparse_cell_is_placed_in_seconds():
    # 2e8 candidate arrays (the former loop: minutes); 5.7e5 spheres
    t0 = time.perf_counter()
    pos = state.hexagonal_array(570_000, (3.0, 1.0e4, 1.0e4), np.random.default_rng(1))
    assert len(pos) == 570_000 and time.perf_counter() - t0 < 30
