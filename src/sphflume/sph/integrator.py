"""Time integration: predictor-corrector (Monaghan 1989, the paper's and SPHysics 2D's
default) and Verlet (Verlet 1967, as in SPHysics 2D and DualSPHysics), one rate evaluation
per step instead of two.

Predictor-corrector, with rates R(y) and step dt:
    predictor   y_half = y_n + dt/2 R(y_n)
    corrector   y_tilde = y_n + dt/2 R(y_half)
    final       y_{n+1} = 2 y_tilde - y_n = y_n + dt R(y_half)
Positions advance with the (XSPH-corrected) velocity of the stage.

Verlet (verlet_step), with F = (du/dt, dw/dt), D = drho/dt at t_n:
    r_{n+1} = r_n + dt v_n + dt^2/2 F_n
    v_{n+1} = v_{n-1} + (dt_{n-1} + dt_n) F_n,   rho_{n+1} = rho_{n-1} + (dt_{n-1} + dt_n) D_n
and, every N steps (SPHysics 2D, DualSPHysics: N = 40; ours 10, below) and after any change
of state that the n-1 values do not know (start, Shepard filter, resume), an Euler step
v_{n+1} = v_n + dt F_n, rho_{n+1} = rho_n + dt D_n that keeps the odd and even steps from
decoupling. SPHysics 2D and DualSPHysics write 2 dt for dt_{n-1} + dt_n; the sum (ours) keeps
a step that is shortened to land on an output or end time from throwing the velocity back to
v_{n-1}.

The Euler step every N = 10 steps (ours; verlet_euler_every) instead of 40: the leapfrog
y_{n+1} = y_{n-1} + 2 dt R(y_n) of a damping rate R = -k y has a second root near -(1 + k dt),
a mode that flips sign every step and grows by 1 + k dt per step; an Euler step leaves only a
trace of it. Damping is everywhere in the rates (density diffusion, viscosity, the wall
barrier's strength that depends on the normal velocity), and for a particle of a thin layer
with few neighbours beside a wall nothing else holds the mode back: on the almost-dry berm
(d = 0.206 m, H = 0.12 m, dx = 20 mm, CFL 0.3) such particles flipped density and vertical
velocity every step with a growth of about 1.2 per step and left the density range, which
stopped the run (two of two twins); with N = 10 three twins ran 16 s without losing a particle.
N = 5 was no better (the Euler step amplifies an undamped oscillation by sqrt(1 + (w dt)^2)).

Lagged damping (Solver._rates(lagged=True); numerics.verlet_lagged_damping, default on):
in a leapfrog step the damping terms (laminar and artificial viscosity, density diffusion, the
barrier's velocity terms) take the velocities and densities of t_{n-1}, the rest of the rates
those of t_n. For R = -k y that is y_{n+1} = (1 - 2 k dt) y_{n-1}, both roots at
+-sqrt(1 - 2 k dt): the flip mode decays instead of growing (the lagged diffusion and
friction terms of leapfrog ocean and atmosphere models; Durran 2010, Numerical Methods for
Fluid Dynamics, 2nd ed., Springer). The damping is then first-order in time
(t_{n-1} for t_n), as it is in the Euler step. The SPS stresses are already those of the
previous step's velocity gradients. The Euler steps take the rates of t_n throughout.
Measured on the almost-dry berm (d = 0.206 m, H = 0.12 m, CFL 0.3, float32, 16 s): with the
Euler step every 40 steps the run that stopped at 13.2 s ran to the end (1 and 0 particles
lost, two twins); at dx = 14 mm with every 10 the convergence study's one escape in the wall's
toe corner (5.67 s) did not happen in two twins (8 s); README "Time step and integrator".
"""
from __future__ import annotations

import math

from numba import njit, prange


@njit(cache=True, parallel=True)
def advance(n, dt, x0, z0, u0, w0, rho0, adv_u, adv_w, ax, az, drho_dt, x, z, u, w, rho):
    """y = y0 + dt * rate for the first n particles; positions with velocity (adv_u, adv_w).

    The output arrays may alias adv_u/adv_w (each element is read before it is written).
    """
    for i in prange(n):
        vx = adv_u[i]
        vz = adv_w[i]
        x[i] = x0[i] + dt * vx
        z[i] = z0[i] + dt * vz
        u[i] = u0[i] + dt * ax[i]
        w[i] = w0[i] + dt * az[i]
        rho[i] = rho0[i] + dt * drho_dt[i]


@njit(cache=True, parallel=True)
def verlet_step(n, dt, dt_previous, euler, x, z, u, w, rho, u_previous, w_previous,
                rho_previous, adv_u, adv_w, ax, az, drho_dt):
    """One Verlet step for the first n particles (module docstring): positions with velocity
    (adv_u, adv_w), which may alias u, w; the n-1 values are replaced by the n values.
    ``euler``: an Euler step for velocity and density instead of the leapfrog."""
    span = dt_previous + dt
    half_dt2 = 0.5 * dt * dt
    for i in prange(n):
        x[i] += dt * adv_u[i] + half_dt2 * ax[i]
        z[i] += dt * adv_w[i] + half_dt2 * az[i]
        un = u[i]
        wn = w[i]
        rhon = rho[i]
        if euler:
            u[i] = un + dt * ax[i]
            w[i] = wn + dt * az[i]
            rho[i] = rhon + dt * drho_dt[i]
        else:
            u[i] = u_previous[i] + span * ax[i]
            w[i] = w_previous[i] + span * az[i]
            rho[i] = rho_previous[i] + span * drho_dt[i]
        u_previous[i] = un
        w_previous[i] = wn
        rho_previous[i] = rhon


@njit(cache=True, parallel=True)
def add_arrays(n, a, b, out):
    """out = a + b for the first n elements (velocity plus XSPH correction)."""
    for i in prange(n):
        out[i] = a[i] + b[i]


@njit(cache=True, parallel=True)
def state_flags(n, x, z, u, w, rho, lo, hi):
    """(how many densities lie outside [lo, hi], how many particles have a non-finite state or
    a density <= 0) over the first n particles: the guard's fast path, one parallel pass
    (the solver looks for which only when either count is not 0)."""
    outside = 0
    bad = 0
    for i in prange(n):
        r = rho[i]
        if r < lo or r > hi:
            outside += 1
        if not (math.isfinite(x[i]) and math.isfinite(z[i]) and math.isfinite(u[i])
                and math.isfinite(w[i]) and math.isfinite(r) and r > 0.0):
            bad += 1
    return outside, bad


@njit(cache=True, parallel=True)
def sponge_damping(n, x, u, w, u_previous, w_previous, zones, dt):
    """Damping zones (sponge layers): dv/dt = -beta(x) v integrated exactly over the step,
    v <- v exp(-beta(x) dt), after the step's update (Carmigniani & Violeau 2018, Ocean
    Engineering 163, 169-182: the damping force -rho beta u of a sponge layer).

    ``zones`` (k, 4): x_start, x_end, strength beta_max (1/s), power p per zone; in each
    beta = beta_max s^p with s = (x - x_start) / (x_end - x_start) clipped to [0, 1], and the
    rates of overlapping zones add. Verlet's v_{n-1} (``u_previous``, ``w_previous``) is damped
    with v_n, so that the leapfrog's odd and even steps decay alike (as Solver.settle does).
    """
    k = zones.shape[0]
    for i in prange(n):
        rate = 0.0
        for j in range(k):
            s = (x[i] - zones[j, 0]) / (zones[j, 1] - zones[j, 0])
            if s > 0.0:
                rate += zones[j, 2] * min(s, 1.0) ** zones[j, 3]
        if rate > 0.0:
            f = math.exp(-rate * dt)
            u[i] *= f
            w[i] *= f
            u_previous[i] *= f
            w_previous[i] *= f
