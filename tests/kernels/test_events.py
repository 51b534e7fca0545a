"""Event times of the exact engine against brute-force stepping of the trajectories."""
import math

import numpy as np
import pytest

from granwall.kernels.events import (_ROUNDOFF_C, hemisphere_time, hemisphere_time_flat, pair_time,
                                     pair_time_branchless)

DT = 2e-4        # brute-force step [sigma/sqrt(T0)]
HORIZON = 4.0    # brute-force search window


def _brute_first_contact(d, w, a, horizon=HORIZON, dt=DT):
    """First time on a fine grid, refined by bisection, where |d + w t + a t^2 e_x| < 1.

    d, w: (k, 3); a: (k,). Returns (k,) times (inf where none within the horizon).
    """
    t = np.arange(0.0, horizon, dt)
    X = d[:, :1] + w[:, :1] * t + a[:, None] * t**2
    Y = d[:, 1:2] + w[:, 1:2] * t
    Z = d[:, 2:3] + w[:, 2:3] * t
    inside = X**2 + Y**2 + Z**2 < 1.0
    out = np.full(len(d), np.inf)
    for k in np.nonzero(inside.any(axis=1))[0]:
        j = int(np.argmax(inside[k]))
        if j == 0:
            out[k] = 0.0
            continue
        lo, hi = t[j - 1], t[j]
        for _ in range(60):
            m = 0.5 * (lo + hi)
            p = d[k] + w[k] * m + np.array([a[k] * m * m, 0, 0])
            if p @ p < 1.0:
                hi = m
            else:
                lo = m
        out[k] = hi
    return out


def _dip(d, w, a, t0, t1, n=20001):
    """Smallest |d(t)|^2 - 1 on [t0, t1] (how deep a contact the grid may have stepped over)."""
    t = np.linspace(t0, t1, n)
    p = d[None, :] + w[None, :] * t[:, None]
    p[:, 0] += a * t**2
    return float(np.min(np.sum(p * p, axis=1) - 1.0))


def _random_cases(rng, k, gravity):
    """Pairs 1..2.5 apart, velocities aimed roughly at each other, some grazing."""
    d = rng.normal(size=(k, 3))
    d *= (rng.uniform(1.0, 2.5, size=k) / np.linalg.norm(d, axis=1))[:, None]
    w = -d * rng.uniform(0.0, 1.5, size=(k, 1)) + rng.normal(scale=0.8, size=(k, 3))
    a = rng.uniform(-gravity, gravity, size=k) / 2 if gravity else np.zeros(k)
    return d, w, a


def _check(pred, brute, d, w, a):
    for k in range(len(pred)):
        if math.isfinite(brute[k]):
            assert pred[k] == pytest.approx(brute[k], abs=1e-9), (k, d[k], w[k], a[k])
        elif math.isfinite(pred[k]) and pred[k] < HORIZON:
            # the grid stepped over a grazing sliver: the contact must really be there
            p = d[k] + w[k] * pred[k] + np.array([a[k] * pred[k] ** 2, 0, 0])
            assert abs(p @ p - 1.0) < 1e-9
            assert _dip(d[k], w[k], a[k], 0.0, pred[k] + DT) > -1e-5


def test_pair_time_matches_brute_force():
    rng = np.random.default_rng(1)
    d, w, a = _random_cases(rng, 400, 0.0)
    pred = np.array([pair_time(*d[k], *w[k]) for k in range(len(d))])
    brute = _brute_first_contact(d, w, a)
    assert np.isfinite(brute).sum() > 100
    _check(pred, brute, d, w, a)


def test_branchless_pair_time_equals_pair_time():
    """The engine's inner loop uses the branch-free form: it must equal pair_time bit for bit,
    on approaching, receding, grazing, overlapping and deeply overlapping pairs."""
    rng = np.random.default_rng(7)
    d, w, _ = _random_cases(rng, 2000, 0.0)
    # separations spanning deep overlap (|d| = 0.8) to far apart, and a few exact contacts
    d = d * rng.uniform(0.8, 2.5, size=(len(d), 1)) / np.linalg.norm(d, axis=1, keepdims=True)
    d[:20] /= np.linalg.norm(d[:20], axis=1, keepdims=True)
    w[20:30] = 0.0
    got = np.array([pair_time_branchless(*d[k], *w[k]) for k in range(len(d))])
    want = np.array([pair_time(*d[k], *w[k]) for k in range(len(d))])
    assert np.isfinite(want).sum() > 300 and (want == 0.0).sum() > 50
    assert np.array_equal(got, want)


def test_hemisphere_time_without_gravity_is_the_masked_pair_time():
    """Without gravity hemisphere_time (and hemisphere_time_flat, which the engine inlines) take
    the branch-free pair time: they must equal the branching definition (pair_time, and inf
    beyond a round-off overlap) bit for bit, round-off overlaps (which collide now) and deeper
    ones (left to separate: inf) included."""
    rng = np.random.default_rng(11)
    d, w, _ = _random_cases(rng, 2000, 0.0)
    d = d * rng.uniform(0.8, 2.5, size=(len(d), 1)) / np.linalg.norm(d, axis=1, keepdims=True)
    d[:20] /= np.linalg.norm(d[:20], axis=1, keepdims=True)           # touching
    d[20:40] *= (1.0 - rng.uniform(0.0, 2e-9, size=(20, 1)))          # within round-off
    w[40:50] = 0.0
    got = np.array([hemisphere_time(*d[k], *w[k], 0.0) for k in range(len(d))])
    c = [x * x + y * y + z * z - 1.0 for x, y, z in d]   # as hemisphere_time has it
    want = np.array([math.inf if c[k] < _ROUNDOFF_C else pair_time(*d[k], *w[k])
                     for k in range(len(d))])
    assert np.isfinite(want).sum() > 300 and (want == 0.0).sum() > 10
    assert np.isinf(want[np.linalg.norm(d, axis=1) < 0.99]).all()
    assert np.array_equal(got, want)
    flat = np.array([hemisphere_time_flat(*d[k], *w[k]) for k in range(len(d))])
    assert np.array_equal(flat, want)


@pytest.mark.parametrize("gravity", [0.0, 0.3, 2.0, 10.0])
def test_hemisphere_time_matches_brute_force(gravity):
    """The quartic of a sphere-hemisphere contact under gravity along x: never a missed root."""
    rng = np.random.default_rng(2 + int(10 * gravity))
    d, w, a = _random_cases(rng, 400, gravity)
    d[:, 1] = -np.abs(d[:, 1])  # the sphere is below the plane of the hemisphere centres
    pred = np.array([hemisphere_time(*d[k], *w[k], a[k]) for k in range(len(d))])
    brute = _brute_first_contact(d, w, a)
    assert np.isfinite(brute).sum() > 100
    _check(pred, brute, d, w, a)


def test_hemisphere_time_curved_paths():
    """Trajectories that pass by, curve round and come back: only gravity makes them collide."""
    # moving away along +x, decelerated by gravity -x, returns after the turning point
    d, w, a = np.array([1.2, -0.3, 0.1]), np.array([1.0, 0.0, 0.0]), -0.5
    t = hemisphere_time(*d, *w, a)
    brute = _brute_first_contact(d[None], w[None], np.array([a]), horizon=8.0)[0]
    assert math.isfinite(t) and t == pytest.approx(brute, abs=1e-9)
    assert pair_time(*d, *w) == math.inf
    # misses on the way in, hits on the way back
    d, w, a = np.array([-2.0, -0.6, 0.0]), np.array([2.0, 0.0, 0.0]), -0.8
    t = hemisphere_time(*d, *w, a)
    brute = _brute_first_contact(d[None], w[None], np.array([a]), horizon=8.0)[0]
    assert t == pytest.approx(brute, abs=1e-9)


def test_overlap_conventions():
    # overlapping and approaching: now; overlapping and receding: not while linear
    assert pair_time(0.95, 0, 0, -1.0, 0, 0) == 0.0
    assert pair_time(0.85, 0, 0, -1.0, 0, 0) == math.inf  # deep: left to separate
    assert pair_time(0.95, 0, 0, 1.0, 0, 0) == math.inf
    # sphere-hemisphere: a round-off overlap that approaches collides now
    assert hemisphere_time(0.0, -(1 - 1e-11), 0, 0.0, 1.0, 0, 0.5) == 0.0
    # a round-off overlap receding, turned back by gravity before it leaves: at the turning point
    t = hemisphere_time(1 - 1e-11, 0.0, 0.0, 1e-6, 0.0, 0.0, -0.5)
    assert t == pytest.approx(1e-6, rel=1e-6)
    # a real overlap is left to separate (even if approaching), then meets at its entry root
    assert hemisphere_time(0.0, -0.9, 0, 0.0, 1.0, 0, 0.0) == math.inf
    t = hemisphere_time(0.95, 0.0, 0.0, 1.0, 0.0, 0.0, -0.5)
    assert t == pytest.approx(1.0 + math.sqrt(1.0 - 0.1), rel=1e-12)  # 0.95 + t - t^2/2 = 1
    t = hemisphere_time(0.95, 0.0, 0.0, -0.2, 0.0, 0.0, -0.5)
    assert t == math.inf  # sinks through and leaves on the far side


def test_bisection_root_lies_at_contact():
    """The quartic root is polished to round-off: the pair touches or overlaps by < 1e-12."""
    rng = np.random.default_rng(7)
    d, w, a = _random_cases(rng, 300, 5.0)
    for k in range(len(d)):
        t = hemisphere_time(*d[k], *w[k], a[k])
        if 0.0 < t < math.inf:
            p = d[k] + w[k] * t + np.array([a[k] * t * t, 0, 0])
            assert -1e-12 < 1.0 - math.sqrt(p @ p) < 1e-12
