"""The search grid and the Verlet lists find exactly the pairs of a brute-force search."""
import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from granwall.kernels.grid import (build_disk_pair_list, build_pair_list, list_grid,
                                   minimum_image, minimum_image_branchless,
                                   minimum_image_distance)


def brute_force_pairs(pos, box, cutoff, periodic=(True, False, True)):
    """All pairs closer than cutoff, checking every periodic image explicitly."""
    found = set()
    shifts = [(-1, 0, 1) if p else (0,) for p in periodic]
    for i, j in itertools.combinations(range(len(pos)), 2):
        for s in itertools.product(*shifts):
            d = pos[i] - pos[j] + np.array(s) * box
            if d @ d < cutoff**2:
                found.add((i, j))
                break
    return found


@pytest.mark.parametrize("seed,box,n", [(0, (5.9, 5.9, 5.9), 120), (1, (3.0, 4.0, 3.2), 40),
                                        (2, (7.3, 2.5, 4.1), 90)])
def test_grid_pairs_equal_brute_force(seed, box, n):
    rng = np.random.default_rng(seed)
    box = np.array(box)
    pos = rng.uniform(0, 1, (n, 3)) * box
    # put some spheres right at the periodic faces so that images matter
    pos[:5, 0] = rng.uniform(0, 0.2, 5)
    pos[5:10, 0] = box[0] - rng.uniform(0, 0.2, 5)
    pos[10:15, 2] = rng.uniform(0, 0.1, 5)
    # the search grid finds exactly the overlapping pairs (cut-off 1) and the Verlet list
    # exactly the pairs within 1 + skin
    for cutoff in (1.0, 1.3):
        gshape, table = list_grid(box, cutoff)
        ghead = np.empty(int(np.prod(gshape)), dtype=np.int64)
        pairs = np.zeros((20 * n, 2), dtype=np.int64)
        m = build_pair_list(pos, box, cutoff, gshape, table, ghead, np.empty(n, dtype=np.int64),
                            pairs)
        got = {tuple(sorted(p)) for p in pairs[:m]}
        assert len(got) == m  # no pair twice
        assert got == brute_force_pairs(pos, box, cutoff)


def test_disk_list_equals_brute_force():
    rng = np.random.default_rng(3)
    Lx, Lz = 12.0, 9.5
    hpos = rng.uniform(0, 1, (150, 2)) * [Lx, Lz]
    pairs = np.zeros((3000, 2), dtype=np.int64)
    m = build_disk_pair_list(hpos, Lx, Lz, 1.3, pairs)
    got = {tuple(sorted(p)) for p in pairs[:m]}
    pos3 = np.column_stack([hpos[:, 0], np.zeros(len(hpos)), hpos[:, 1]])
    assert got == brute_force_pairs(pos3, np.array([Lx, 1.0, Lz]), 1.3)
    assert len(got) == m


@given(d=st.floats(-50.0, 50.0, allow_nan=False), L=st.floats(0.5, 40.0))
@settings(max_examples=400, deadline=None)
def test_branchless_minimum_image_is_the_branching_one(d, L):
    """The event engine's branch-free minimum image returns the same double as the branching
    one (d - L, d or d + L computed exactly), except -0.0 for +0.0, whose square is the same;
    so the lists and predicted times it computes are the same bit for bit."""
    _assert_same_image(d, L)


def test_branchless_minimum_image_at_the_edges():
    for L in (5.9, 1.0, 12.0):
        h = 0.5 * L
        for d in (h, -h, np.nextafter(h, 0.0), np.nextafter(h, np.inf), np.nextafter(-h, 0.0),
                  np.nextafter(-h, -np.inf), 0.0, -0.0, L, -L, 0.49 * L):
            _assert_same_image(d, L)


def _assert_same_image(d, L):
    got, want = _mi_both(d, L)
    assert got == want, (d, L)
    assert np.signbit(got) == np.signbit(want) or want == 0.0, (d, L)


@njit
def _mi_both(d, L):
    return minimum_image_branchless(d, L), minimum_image(d, L)


@njit
def _distance_and_image(a, b, L):
    return minimum_image_distance(a - b, L), minimum_image(a - b, L)


@given(a=st.floats(0.0, 1.0, exclude_max=True), b=st.floats(0.0, 1.0, exclude_max=True),
       L=st.floats(0.5, 40.0))
@settings(max_examples=400, deadline=None)
def test_minimum_image_distance_is_the_images_magnitude(a, b, L):
    """For two coordinates in [0, L) (a new list's scan), min(|d|, L - |d|) is exactly the
    magnitude of the minimum image, so the squared distances, and the lists, are the same bits."""
    a, b = a * L, b * L
    got, image = _distance_and_image(a, b, L)
    assert got == abs(image)
    assert got * got == image * image
