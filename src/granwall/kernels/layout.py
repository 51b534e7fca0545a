"""Layouts of the flat arrays that the engines, the state and the observers share.

Plain integer constants only (numba reads them as compile-time constants), importable by any
kernel: this module imports nothing. Everything here is a contract between layers:

- the state's clock, counters and time-step controller sums (:class:`granwall.state.State`);
- the bottom-wall impact record that both engines write and every observer reads;
- the material and flow block: the first ``N_MATERIAL`` entries of every engine's float
  parameter array, so that no engine packs the same physics a second way.
"""

# ---- State.clock ---------------------------------------------------------------------------
#: simulated time, sphere time step dt, hemisphere time step (the overlap integrator's two dt)
C_TIME, C_DT, C_DT_HEMI = 0, 1, 2
N_CLOCK = 3

# ---- State.counters (int64): collisions by kind, and steps or events -------------------------
(K_SS, K_BOTTOM, K_TOP, K_HEMI, K_HH, K_STEPS, K_SLIDING) = range(7)
N_COUNTERS = 7

# ---- State.adapt: running sums of the overlap integrator's time-step controller (II.A) -------
# overlap sum and count of contacts made in the step, particle collisions, the hemispheres' sum
# and count, and the overlap total and count since the measured phase began (``mean_overlap``)
A_SUM, A_COUNT, A_PCOLL, A_HSUM, A_HCOUNT, A_TOTAL, A_TOTAL_COUNT = range(7)
N_ADAPT = 7

# ---- a bottom-wall impact record (one row per impact, float64) -------------------------------
# time, position, velocity c and spin omega before, after, impulse J on the sphere, 1 if it slid
(I_TIME, I_X, I_Y, I_Z, I_C0X, I_C0Y, I_C0Z, I_W0X, I_W0Y, I_W0Z, I_C1X, I_C1Y, I_C1Z,
 I_W1X, I_W1Y, I_W1Z, I_JX, I_JY, I_JZ, I_SLID) = range(20)
N_IMPACT_COLS = 20

# ---- the material and flow block of the engines' float parameters ----------------------------
# U/sqrt(T0) of the top wall, gravity phi sigma/T0 along x, the wall's (e, mu, beta0) (bottom and
# flat top), the spheres' (e^p, mu^p, beta0^p) (sphere-sphere and sphere-hemisphere collisions)
(M_U, M_G, M_WALL_E, M_WALL_MU, M_WALL_BETA0, M_PART_E, M_PART_MU, M_PART_BETA0) = range(8)
N_MATERIAL = 8
