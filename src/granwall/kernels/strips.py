"""Strip sums of one realization for the mass and center averages (II.E).

The volume fraction of a unit sphere centred at y below the plane ``level`` is h^2 (3 - 2h),
h = clip(level - y + 1/2, 0, 1) (a spherical cap); its fraction in a strip is the difference at
the strip's two levels, and the fractions of a sphere telescope to exactly one.

A sphere whose centre lies within sigma/2 of a wall (y < 1/2 or y > Ly - 1/2) is in the middle
of an impact that the overlap integrator resolves in one step, a pause of about dt that a hard
sphere does not make; it is left out of the realization, and the others are weighted N / N_in so
that the realization still holds the solid volume N pi sigma^3 / 6 (see
``granwall.measure.profiles``; the reference numpy version is ``profiles.accumulate_mass``).
"""
import numpy as np
from numba import njit

N_Q = 19  # 1, c (3), c_a c_b (6: xx yy zz xy xz yz), omega (3), omega_a omega_b (6)


@njit(cache=True)
def strip_of(v, edges):
    """Index k with edges[k] <= v < edges[k+1], clipped to 0 .. n-1 (bisection)."""
    n = edges.shape[0] - 1
    if v < edges[1]:
        return 0
    if v >= edges[n - 1]:
        return n - 1
    lo, hi = 1, n - 1  # edges[lo] <= v < edges[hi]
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if edges[mid] <= v:
            lo = mid
        else:
            hi = mid
    return lo


@njit(cache=True)
def _below(level, y):
    """Volume fraction of a unit sphere at y below ``level``: the kernel twin of
    ``measure.segments.fraction_below`` (tests/measure/test_strip_geometry.py compares them)."""
    h = level - y + 0.5
    if h <= 0.0:
        return 0.0
    if h >= 1.0:
        return 1.0
    return h * h * (3.0 - 2.0 * h)


@njit(cache=True)
def accumulate_strips(pos, vel, spin, edges, mass, center):
    """Add one realization to the per-strip sums of both averages.

    Parameters
    ----------
    pos, vel, spin : (N, 3) float64
        Centres [sigma], velocities, spins.
    edges : (n + 1,) float64
        Strip edges, edges[0] = 0, edges[n] = Ly.
    mass, center : (n, 19) float64
        Sums, incremented in place: mass[k] += s f_ik q_i over the strips k that sphere i
        intersects (f_ik its volume fraction there), center[k] += s q_i for the strip of its
        centre; only spheres with 1/2 <= y <= Ly - 1/2, with s = N / (their number).

    Returns
    -------
    int
        The number of spheres used, N_in.
    """
    n_sph = pos.shape[0]
    y_top = edges[edges.shape[0] - 1] - 0.5
    n_in = 0
    for i in range(n_sph):
        if 0.5 <= pos[i, 1] <= y_top:
            n_in += 1
    if n_in == 0:
        return 0
    scale = n_sph / n_in
    q = np.empty(N_Q)
    for i in range(n_sph):
        y = pos[i, 1]
        if not (0.5 <= y <= y_top):
            continue
        q[0] = 1.0
        for a in range(3):
            q[1 + a] = vel[i, a]
            q[10 + a] = spin[i, a]
        q[4] = vel[i, 0] * vel[i, 0]
        q[5] = vel[i, 1] * vel[i, 1]
        q[6] = vel[i, 2] * vel[i, 2]
        q[7] = vel[i, 0] * vel[i, 1]
        q[8] = vel[i, 0] * vel[i, 2]
        q[9] = vel[i, 1] * vel[i, 2]
        q[13] = spin[i, 0] * spin[i, 0]
        q[14] = spin[i, 1] * spin[i, 1]
        q[15] = spin[i, 2] * spin[i, 2]
        q[16] = spin[i, 0] * spin[i, 1]
        q[17] = spin[i, 0] * spin[i, 2]
        q[18] = spin[i, 1] * spin[i, 2]
        kc = strip_of(y, edges)
        for c in range(N_Q):
            center[kc, c] += scale * q[c]
        lo = strip_of(y - 0.5, edges)
        hi = strip_of(y + 0.5, edges)
        f_prev = 0.0
        for k in range(lo, hi + 1):
            f_up = 1.0 if k == hi else _below(edges[k + 1], y)
            w = scale * (f_up - f_prev)
            f_prev = f_up
            if w != 0.0:
                for c in range(N_Q):
                    mass[k, c] += w * q[c]
    return n_in
