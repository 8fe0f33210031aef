"""Particle interaction loops: continuity, momentum (pressure, Morris laminar viscosity, SPS,
optional Monaghan artificial viscosity, XSPH), repulsive walls, SPS stress, Shepard filter.

The fluid-fluid loop visits each pair once and adds its terms to both particles, parallel
over strips of cells (fluid_fluid_rates); the other loops are gather loops over the fluid
particles, parallel over particles with ``prange``. No write conflicts; results independent of
the thread count. Fluid arrays are cell-sorted (see neighbours.py): neighbours of particle a
are the particles of the 3 x 3 cells around a's cell.

Formulas (DESIGN.md section 3; paper section 2; SPHysics 2D v2.2 where the paper is silent):
- continuity:  d rho_a/dt = sum_b m_b v_ab . grad_a W_ab                         (paper eq. 10)
- pressure:    -sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab                 (paper eq. 8)
- laminar:     sum_b m_b 4 nu0 (r_ab . grad_a W_ab) / ((rho_a + rho_b)(r^2 + eta^2)) v_ab
               (Morris, Fox & Zhu 1997), eta^2 = 0.01 h^2
- SPS:         sum_b m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad_a W_ab           (Gotoh et al. 2001;
               Dalrymple & Rogers 2006). As in SPHysics 2D the stress tau used in a stage is the
               one computed from the velocity gradient of the previous stage (lagged by one stage),
               so one pass per stage suffices.
- density diffusion (delta-SPH, Molteni & Colagrossi 2009) with the hydrostatic density
               difference removed (Fourtakas et al. 2019, linearised):
               + delta h c0 sum_b V_b psi_ab . grad_a W_ab,
               psi_ab = 2 (rho_b - rho_a - rho0 g (z_a - z_b)/c0^2) (x_b - x_a)/(r^2 + eta^2);
               not in the paper's model (delta = 0 there), it removes the density (pressure)
               noise that the Shepard filter only resets every 30 steps.
               Renormalised form (density_diffusion_form 'renormalized'; Antuono et al. 2010,
               Comput. Phys. Commun. 181, eq. 5): rho_b - rho_a less its linear part,
               psi_ab = 2 (rho_b - rho_a - 1/2 (G_a + G_b).(x_b - x_a)) (x_b - x_a)/(r^2 + eta^2),
               G_a = M_a^-1 sum_b V_b (rho_b - rho_a) grad_a W_ab the renormalised density
               gradient (renormalised_density_gradient), taken from the previous stage as the
               SPS stress is. It vanishes for any linear density field, also where walls or
               the free surface truncate the kernel; the hydrostatic form vanishes only for the
               hydrostatic field, and under waves or at a free surface it diffuses the dynamic
               part (still tank at dx 0.02 m, largest pressure error 5.3 %, 2h below the top
               row, against 2.7 %; but the renormalised form leaves long density waves
               undamped: largest speed 0.040 against 0.016 m/s; docs/scene.md).
- kernel gradient correction (Bonet & Lok 1999; SPHysics 2D KGC; the paper's "kernel
               correction", Panizzo 2004) of the pressure gradient: the summed pressure term of
               particle a is multiplied by M_a^-1, M_a = -sum_b V_b r_ab (x) grad_a W_ab, which
               restores a linear pressure field's gradient where the kernel support is truncated
               (repulsive walls have no pressure particles, the free surface none above).
               With the ghost wall terms it is blended out at the free surface (ours):
               M_eff = (1 - s) M_a + s I, s = min(|gamma_a - Lambda_a| / Lambda(dx/2), 1),
               gamma_a = sum_b V_b grad_a W_ab (zero with full support) and Lambda_a the ghost
               terms' sum of Lambda(psi) n_j (equal to gamma_a where walls alone truncate the
               support; fluid_wall_forces); Lambda(dx/2) is gamma of a flat free surface dx/2
               above a lattice row. At a wall s ~ 0 (corrected: the ghosts carry P_a, so the
               fluid-only M restores the wall-normal gradient); at the free surface s ~ 1: there
               the corrected symmetric term, M_a^-1 amplifying the truncated sum's 2 P_a gamma_a,
               puts the zero of pressure about dx/2 below the water's surface (still tank at dx
               0.02 m: -140 ... -230 Pa against rho0 g (h - z), h from the fluid volume; blended:
               -60 ... -72 Pa in the bulk). SPHysics 2D and the paper correct everywhere
               (SolverParams.kernel_correction_at_surface).
- artificial:  -sum_b m_b Pi_ab grad_a W_ab, Pi_ab = -alpha c_ab mu_ab / rho_ab for v_ab.r_ab < 0
               (Monaghan 1992); off (alpha = 0) in the paper's model.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from sphflume.sph.kernel import (kernel_gradient_factor, kernel_value, wall_end_integral,
                                 wall_line_integral)
from sphflume.sph.neighbours import row_span

SQRT2 = math.sqrt(2.0)
#: smallest det(M_a) for which the kernel gradient correction is applied (full support: 1;
#: a particle on a flat wall or free surface about 0.5; at a corner about 0.25; the fluid part
#: for the particle in a right-angle concave corner of a lattice, dx/2 from both walls: 0.123,
#: so it goes uncorrected: tests/test_wall_balance.py)
CORRECTION_MIN_DET = 0.15
#: trace of the fluid part of M_a below which fluid_wall_forces treats a particle as a drop
SPARSE_TRACE = 0.4
#: smallest det(M_a) for which the density gradient of the renormalised diffusion is
#: renormalised (a particle in a 90-degree corner of fluid, walled or free: about 0.12; a
#: splash of a few particles: near 0)
GRADIENT_MIN_DET = 0.05


@njit(cache=True, parallel=True)
def particle_terms(n, rho, mass, p, tau_xx, tau_xz, tau_zz, p_over_rho2, volume,
                   txx_over_rho2, txz_over_rho2, tzz_over_rho2):
    """Per-particle factors of the pair sums, computed once per stage (no divisions per pair):
    P/rho^2, V = m/rho and tau/rho^2."""
    for a in prange(n):
        inv_rho = 1.0 / rho[a]
        inv_rho2 = inv_rho * inv_rho
        p_over_rho2[a] = p[a] * inv_rho2
        volume[a] = mass[a] * inv_rho
        txx_over_rho2[a] = tau_xx[a] * inv_rho2
        txz_over_rho2[a] = tau_xz[a] * inv_rho2
        tzz_over_rho2[a] = tau_zz[a] * inv_rho2


@njit(cache=True, inline="always")
def _later_cells(cell_start, cx, cz, nx, nz):
    """Cells whose particles a particle of cell (cx, cz) pairs with in the pair loop:
    (row_end, up_start, up_end). Its own cell and the next one of the row are one contiguous
    range ending at row_end; cells cx-1..cx+1 of the next row are [up_start, up_end) (empty
    in the top row)."""
    row = cz * nx
    row_end = cell_start[row + min(cx + 1, nx - 1) + 1]
    if cz + 1 < nz:
        up_start, up_end = row_span(cell_start, row + nx, cx, nx)
    else:
        up_start, up_end = 0, 0
    return row_end, up_start, up_end


@njit(cache=True, inline="always")
def list_close_pairs(pos, a, row_end, up_start, up_end, support2, close):
    """The pair loop's neighbour list of particle a: the candidates after a in its row range
    [a + 1, row_end) and those of the next row [up_start, up_end) within 2h (r^2 <
    support2), written into ``close`` in that order without a branch (each candidate is
    written, and kept by advancing the count); returns their number. Unsigned indices:
    Numba then skips the negative-index wraparound of each access."""
    xa = pos[a, 0]
    za = pos[a, 1]
    n_close = 0
    for part in range(2):
        b_start, b_end = (a + 1, row_end) if part == 0 else (up_start, up_end)
        for b in range(np.uint64(b_start), np.uint64(b_end)):
            rx = xa - pos[b, 0]
            rz = za - pos[b, 1]
            close[n_close] = b
            n_close += rx * rx + rz * rz < support2
    return n_close


#: width in cells of the strips of the pair loop (>= 2, so that the strips of one colour share
#: no particle; fixed, so that the summation order, hence the result, does not depend on the
#: number of threads)
STRIP_CELLS = 2


@njit(cache=True)
def _balanced_strips(strip_particles, first_strip):
    """Contiguous runs of the pair loop's strips of one colour (``strip_particles``: the
    particles of each), one per thread, with about the same number of particles each: thread
    t takes strips first_strip[t] .. first_strip[t + 1] - 1 (len(first_strip) = threads + 1).
    An even split of the strips would give one thread the water in front of the paddle and
    the other the mound and the empty basin behind the wall (at the paper's dx 58 % of the
    particles to the first)."""
    n_threads = first_strip.shape[0] - 1
    n_colour = strip_particles.shape[0]
    total = strip_particles.sum()
    first_strip[0] = 0
    s = 0
    seen = 0
    for t in range(1, n_threads):
        share = (total * t) // n_threads
        while s < n_colour and seen + strip_particles[s] <= share:
            seen += strip_particles[s]
            s += 1
        first_strip[t] = s
    first_strip[n_threads] = n_colour


@njit(cache=True, parallel=True, fastmath=True)
def fluid_fluid_rates(
    n, x, z, u, w, rho, c, mass, p_over_rho2, volume, txx_r2, txz_r2, tzz_r2,
    cell, cell_start, nx, nz,
    h, laminar_viscosity, artificial_alpha, xsph_epsilon, want_gradients,
    diffusion_delta, ref_sound_speed, rest_density, gravity, renormalized,
    diffusion_gradient_x, diffusion_gradient_z,
    drho_dt, ax, az, pax, paz, m_xx_out, m_xz_out, m_zz_out, gamma_x, gamma_z,
    dudx, dudz, dwdx, dwdz, xsph_u, xsph_w, visc_max, raw_grad_x, raw_grad_z, precision,
    sps_cells, n_threads, lagged_damping, damp_u, damp_w, damp_rho,
):
    """Fluid-fluid rates for the first n (active, cell-sorted) fluid particles.

    Writes (overwrites) drho_dt; ax, az (all but the pressure term); the uncorrected pressure
    acceleration pax, paz and the correction matrix M_a (m_xx, m_xz, m_zz), which
    fluid_wall_forces completes with the wall terms; the kernel-sum gradient
    gamma_a = sum_b V_b grad_a W_ab (gamma_x, gamma_z); velocity gradients dudx.. when
    want_gradients (for SPS) and the pair's cell is flagged in ``sps_cells`` (uint8 per cell:
    the SPS region grown by one cell, so that a particle inside it meets all its neighbours;
    elsewhere the gradients are partial and unused); the XSPH velocity correction when
    xsph_epsilon > 0 (xsph_u, xsph_w are not touched otherwise and may be empty); and, for
    the time step of Monaghan & Kos (1999), visc_max[a] = max_b |h v_ab.r_ab / (r^2 + eta^2)|.
    With ``renormalized`` the density diffusion takes the linear part of rho_b - rho_a off
    with diffusion_gradient_x/z (renormalised_density_gradient of the previous stage) and the
    raw density-gradient sums sum_b V_b (rho_b - rho_a) grad_a W_ab go to raw_grad_x/z.
    The per-particle factors come from particle_terms. Kernel gradient (Johnson et al. 1996):
    grad_a W = F r_ab with F = 3/(2 pi h^3) (1/(2h) - 1/r).

    With ``lagged_damping`` the damping terms (laminar and artificial viscosity with their
    time-step bound visc_max, density diffusion) take the velocities and densities
    ``damp_u``, ``damp_w``, ``damp_rho`` (ignored otherwise): in a Verlet leapfrog step the
    solver passes those of t_{n-1} (integrator module docstring: a damping term at t_n grows
    the leapfrog's flip mode, at t_{n-1} it does not). Continuity, pressure, the correction
    sums and the SPS velocity gradients take u, w, rho.

    ``precision``: an array whose dtype (float64 or float32) the pair terms and sums are
    computed in (Numba compiles one version per dtype). Positions and r_ab are always float64
    (a float32 position 4 m from the origin is good to 5e-7 m, 1e-4 of h at dx = 4 mm); in
    float32 the densities are carried as rho - rho0, so that the difference rho_b - rho_a of
    the density diffusion keeps its digits. The float64 version gives the same bits as the
    float64-only code before it.

    Each unordered pair is evaluated once and its terms added to both particles (half the
    kernel evaluations of a gather loop): a particle of cell (cx, cz) meets the later particles
    of its own cell, cell cx+1 of its row and cells cx-1..cx+1 of the next row. Threads own
    vertical strips of STRIP_CELLS cells; strips of even index run in parallel, then the odd
    ones, so that no two threads ever add to the same particle; each of the ``n_threads``
    threads (numba.get_num_threads() of the caller) takes a contiguous run of a colour's
    strips holding about the same number of particles (_balanced_strips).
    """
    real = precision.dtype.type
    support2 = 4.0 * h * h
    eta2 = real(0.01 * h * h)
    four_nu = real(4.0 * laminar_viscosity)
    grad_coef = real(3.0 / (2.0 * math.pi * h * h * h))
    half_inv_h = real(0.5 / h)
    diffusion_coef = real(2.0 * diffusion_delta * h * ref_sound_speed)
    hydrostatic_gradient = real(rest_density * gravity / (ref_sound_speed * ref_sound_speed))
    w_coef = real(3.0 / (2.0 * math.pi * h * h))
    h_r = real(h)
    alpha = real(artificial_alpha)
    epsilon = real(xsph_epsilon)
    one = real(1.0)
    zero = real(0.0)
    # densities are stored as rho - rho_offset: 0 in float64, rho0 in float32
    rho_offset = rest_density if precision.itemsize < 8 else 0.0
    two_offset = real(2.0 * rho_offset)
    # particle-major copies (one or two cache lines per particle instead of one per array:
    # a pair reads 12 (15 with lagged damping) values of b and adds 15 to it)
    pos = np.empty((n, 2))
    # the damping terms' inputs: columns 0-2 (u, w, rho), or with lagged_damping 10-12; the
    # renormalised diffusion's gradients after them
    col_du = 10 if lagged_damping else 0
    col_grad_in = 13 if lagged_damping else 10
    inp = np.empty((n, col_grad_in + (2 if renormalized else 0)), dtype=precision.dtype)
    # a's sums: 16 per particle (two cache lines in float64, one in float32), 17 with XSPH (its
    # two sums after the rest); the raw density gradient of the renormalised diffusion after
    # those
    with_xsph = xsph_epsilon > 0.0
    col_grad = 17 if with_xsph else 15
    acc = np.zeros((n, col_grad + 2 if renormalized else max(col_grad, 16)),
                   dtype=precision.dtype)
    for a in prange(n):
        pos[a, 0] = x[a]
        pos[a, 1] = z[a]
        inp[a, 0] = u[a]
        inp[a, 1] = w[a]
        inp[a, 2] = rho[a] - rho_offset
        inp[a, 3] = c[a]
        inp[a, 4] = mass[a]
        inp[a, 5] = p_over_rho2[a]
        inp[a, 6] = volume[a]
        inp[a, 7] = txx_r2[a]
        inp[a, 8] = txz_r2[a]
        inp[a, 9] = tzz_r2[a]
        if lagged_damping:
            inp[a, 10] = damp_u[a]
            inp[a, 11] = damp_w[a]
            inp[a, 12] = damp_rho[a] - rho_offset
        if renormalized:
            inp[a, col_grad_in] = diffusion_gradient_x[a]
            inp[a, col_grad_in + 1] = diffusion_gradient_z[a]
    n_strips = (nx + STRIP_CELLS - 1) // STRIP_CELLS
    # most candidates a particle can have (own cell + next cell + 3 cells of the next row): the
    # size of the per-strip list of a particle's neighbours within 2h; and the particles of
    # each strip, for the threads' shares
    max_candidates = 1
    strip_particles = np.zeros(n_strips, dtype=np.int64)
    for cz in range(nz):
        for cx in range(nx):
            row_end, up_start, up_end = _later_cells(cell_start, cx, cz, nx, nz)
            count = row_end - cell_start[cz * nx + cx] + up_end - up_start
            max_candidates = max(max_candidates, count)
            strip_particles[cx // STRIP_CELLS] += (cell_start[cz * nx + cx + 1]
                                                   - cell_start[cz * nx + cx])
    first_strip = np.empty(n_threads + 1, dtype=np.int64)
    for colour in range(2):
        _balanced_strips(strip_particles[colour::2], first_strip)
        for t in prange(n_threads):
            close = np.empty(max_candidates, dtype=np.uint64)
            for s in range(first_strip[t], first_strip[t + 1]):
                cx_lo = (2 * s + colour) * STRIP_CELLS
                cx_hi = min(cx_lo + STRIP_CELLS, nx)
                for cz in range(nz):
                    row = cz * nx
                    for cx in range(cx_lo, cx_hi):
                        row_end, up_start, up_end = _later_cells(cell_start, cx, cz, nx, nz)
                        # SPS terms only for pairs met from a cell of the (grown) SPS region
                        cell_sps = want_gradients and sps_cells[row + cx] != 0
                        for a in range(cell_start[row + cx], cell_start[row + cx + 1]):
                            xa = pos[a, 0]
                            za = pos[a, 1]
                            ua = inp[a, 0]
                            wa = inp[a, 1]
                            rhoa = inp[a, 2]
                            ca = inp[a, 3]
                            ma = inp[a, 4]
                            vola = inp[a, 6]
                            pa_term = inp[a, 5]
                            txx_a = inp[a, 7]
                            txz_a = inp[a, 8]
                            tzz_a = inp[a, 9]
                            # a's own sums start from what earlier particles (as b) added
                            s_drho = acc[a, 0]
                            s_ax = acc[a, 1]
                            s_az = acc[a, 2]
                            s_px = acc[a, 3]
                            s_pz = acc[a, 4]
                            s_mxx = acc[a, 5]
                            s_mxz = acc[a, 6]
                            s_mzz = acc[a, 7]
                            vmax = acc[a, 8]
                            g_uxx = acc[a, 9]
                            g_uxz = acc[a, 10]
                            g_wzx = acc[a, 11]
                            g_wzz = acc[a, 12]
                            s_gmx = acc[a, 13]
                            s_gmz = acc[a, 14]
                            s_xu = zero
                            s_xw = zero
                            if xsph_epsilon > 0.0:
                                s_xu = acc[a, 15]
                                s_xw = acc[a, 16]
                            s_grx = zero
                            s_grz = zero
                            grx_a = zero
                            grz_a = zero
                            ua_d = inp[a, col_du]
                            wa_d = inp[a, col_du + 1]
                            rhoa_d = inp[a, col_du + 2]
                            if renormalized:
                                s_grx = acc[a, col_grad]
                                s_grz = acc[a, col_grad + 1]
                                grx_a = inp[a, col_grad_in]
                                grz_a = inp[a, col_grad_in + 1]
                            # pairs (a, b): b after a in its row range, then b in the next row;
                            # first the list of those within 2h, then the pairs. Indices are
                            # unsigned: Numba then skips the negative-index wraparound of each
                            # of the ~30 array accesses per pair (1.15-1.2x faster, same result)
                            n_close = list_close_pairs(pos, a, row_end, up_start, up_end,
                                                       support2, close)
                            for k in range(n_close):
                                b = close[k]
                                rx64 = xa - pos[b, 0]
                                rz64 = za - pos[b, 1]
                                rx = real(rx64)
                                rz = real(rz64)
                                r2 = real(rx64 * rx64 + rz64 * rz64)
                                inv_r = one / math.sqrt(r2)
                                f = grad_coef * (half_inv_h - inv_r)
                                gx = f * rx
                                gz = f * rz
                                vx = ua - inp[b, 0]
                                vz = wa - inp[b, 1]
                                mb = inp[b, 4]
                                rho_sum = two_offset + (rhoa + inp[b, 2])
                                volb = inp[b, 6]
                                # continuity: v_ab . grad_a W is the same seen from b
                                vdotg = vx * gx + vz * gz
                                drho = vdotg
                                # pressure gradient (symmetric form), correction matrices M_a, M_b
                                pab = pa_term + inp[b, 5]
                                s_px -= mb * pab * gx
                                s_pz -= mb * pab * gz
                                acc[b, 3] += ma * pab * gx
                                acc[b, 4] += ma * pab * gz
                                frr_xx = f * rx * rx
                                frr_xz = f * rx * rz
                                frr_zz = f * rz * rz
                                s_mxx -= volb * frr_xx
                                s_mxz -= volb * frr_xz
                                s_mzz -= volb * frr_zz
                                acc[b, 5] -= vola * frr_xx
                                acc[b, 6] -= vola * frr_xz
                                acc[b, 7] -= vola * frr_zz
                                s_gmx += volb * gx
                                s_gmz += volb * gz
                                acc[b, 13] -= vola * gx
                                acc[b, 14] -= vola * gz
                                # Morris laminar viscosity (v_ab antisymmetric), with the
                                # damping velocities
                                dvx = ua_d - inp[b, col_du]
                                dvz = wa_d - inp[b, col_du + 1]
                                vr = dvx * rx + dvz * rz
                                denom = r2 + eta2
                                inv_dr = one / (denom * rho_sum)
                                lam = four_nu * (f * r2) * inv_dr
                                fx = lam * dvx
                                fz = lam * dvz
                                mu = h_r * vr * rho_sum * inv_dr
                                amu = abs(mu)
                                vmax = max(vmax, amu)
                                acc[b, 8] = max(acc[b, 8], amu)
                                if artificial_alpha > 0.0:
                                    # Monaghan (1992): Pi_ab = -alpha c_ab mu_ab / rho_ab for
                                    # approaching pairs (vr < 0), 0 otherwise; written without a
                                    # branch (its sign is random from pair to pair)
                                    pi_ab = -alpha * (ca + inp[b, 3]) * min(mu, zero) \
                                        * denom * inv_dr
                                    fx -= pi_ab * gx
                                    fz -= pi_ab * gz
                                if cell_sps:
                                    # SPS stress divergence with the stresses of the previous stage
                                    sxx = txx_a + inp[b, 7]
                                    sxz = txz_a + inp[b, 8]
                                    szz = tzz_a + inp[b, 9]
                                    fx += sxx * gx + sxz * gz
                                    fz += sxz * gx + szz * gz
                                    gvxx = vx * gx
                                    gvxz = vx * gz
                                    gvzx = vz * gx
                                    gvzz = vz * gz
                                    g_uxx -= volb * gvxx
                                    g_uxz -= volb * gvxz
                                    g_wzx -= volb * gvzx
                                    g_wzz -= volb * gvzz
                                    acc[b, 9] -= vola * gvxx
                                    acc[b, 10] -= vola * gvxz
                                    acc[b, 11] -= vola * gvzx
                                    acc[b, 12] -= vola * gvzz
                                s_ax += mb * fx
                                s_az += mb * fz
                                acc[b, 1] -= ma * fx
                                acc[b, 2] -= ma * fz
                                if diffusion_delta > 0.0:
                                    # delta-SPH, hydrostatic part removed (antisymmetric in a, b;
                                    # r^2 + eta^2 in the denominator: bounded for close pairs)
                                    if renormalized:
                                        # Antuono et al. (2010): less the linear part, from the
                                        # renormalised gradients less the hydrostatic one
                                        # (renormalised_density_gradient; zero for any linear
                                        # field)
                                        drho_ab = inp[b, col_du + 2] - rhoa_d
                                        drho_dyn = drho_ab - hydrostatic_gradient * rz + real(0.5) * (
                                            (grx_a + inp[b, col_grad_in]) * rx
                                            + (grz_a + inp[b, col_grad_in + 1]) * rz)
                                        s_grx += volb * drho_ab * gx
                                        s_grz += volb * drho_ab * gz
                                        acc[b, col_grad] += vola * drho_ab * gx
                                        acc[b, col_grad + 1] += vola * drho_ab * gz
                                    else:
                                        drho_dyn = (inp[b, col_du + 2] - rhoa_d
                                                    - hydrostatic_gradient * rz)
                                    diff = diffusion_coef * f * drho_dyn * r2 / denom
                                    s_drho += mb * drho - volb * diff
                                    acc[b, 0] += ma * drho + vola * diff
                                else:
                                    s_drho += mb * drho
                                    acc[b, 0] += ma * drho
                                if xsph_epsilon > 0.0:
                                    q = math.sqrt(r2) / h_r
                                    wab = real(2.0) * w_coef * (real(0.25) * q * q - q + one) / rho_sum
                                    s_xu -= epsilon * mb * wab * vx
                                    s_xw -= epsilon * mb * wab * vz
                                    acc[b, 15] += epsilon * ma * wab * vx
                                    acc[b, 16] += epsilon * ma * wab * vz
                            acc[a, 0] = s_drho
                            acc[a, 1] = s_ax
                            acc[a, 2] = s_az
                            acc[a, 3] = s_px
                            acc[a, 4] = s_pz
                            acc[a, 5] = s_mxx
                            acc[a, 6] = s_mxz
                            acc[a, 7] = s_mzz
                            acc[a, 8] = vmax
                            acc[a, 9] = g_uxx
                            acc[a, 10] = g_uxz
                            acc[a, 11] = g_wzx
                            acc[a, 12] = g_wzz
                            acc[a, 13] = s_gmx
                            acc[a, 14] = s_gmz
                            if xsph_epsilon > 0.0:
                                acc[a, 15] = s_xu
                                acc[a, 16] = s_xw
                            if renormalized:
                                acc[a, col_grad] = s_grx
                                acc[a, col_grad + 1] = s_grz
    for a in prange(n):
        drho_dt[a] = acc[a, 0]
        ax[a] = acc[a, 1]
        az[a] = acc[a, 2]
        pax[a] = acc[a, 3]
        paz[a] = acc[a, 4]
        m_xx_out[a] = acc[a, 5]
        m_xz_out[a] = acc[a, 6]
        m_zz_out[a] = acc[a, 7]
        visc_max[a] = acc[a, 8]
        dudx[a] = acc[a, 9]
        dudz[a] = acc[a, 10]
        dwdx[a] = acc[a, 11]
        dwdz[a] = acc[a, 12]
        gamma_x[a] = acc[a, 13]
        gamma_z[a] = acc[a, 14]
        if xsph_epsilon > 0.0:
            xsph_u[a] = acc[a, 15]
            xsph_w[a] = acc[a, 16]
        if renormalized:
            raw_grad_x[a] = acc[a, col_grad]
            raw_grad_z[a] = acc[a, col_grad + 1]


@njit(cache=True, inline="always")
def drop_expansion_limit(base_rho, rest_density, inv_span):
    """Largest expansion rate the walls may give a drop: -max(rho_base - rho0, 0) / span.

    rho_base is the density the integrator's update starts from and span the time it adds
    the rate over (predictor-corrector: rho_n and dt/2 or dt; Verlet: rho_n and dt, or
    rho_{n-1} and dt_{n-1} + dt in a leapfrog step), so that the walls take a drop down to
    rest density in this step and not below. A switch at rho0 (the walls' whole expansion
    above it, none below) let the step that crossed rho0 overshoot: a one-row layer in the
    wall's toe corner then went in and out of the rule every step (1000.2 / 1000.0 kg/m^3), a
    two-step forcing that the leapfrog amplified until the particle left the density range
    (dx = 14 mm, Verlet, 5.63-5.66 s).
    """
    return -max(base_rho - rest_density, 0.0) * inv_span


@njit(cache=True, inline="always")
def concave_vertex_weight(psi, psi_other, vertex_spacing, h, ghost_table, end_table):
    """Ghost weight (1/m) of one segment of a right-angle concave vertex for a particle at
    distance ``psi`` from that segment's line and ``psi_other`` from the other's (both > 0):
    the vertex's share of the segment's half-plane, w_v(psi_other) Lambda(psi), less the part
    of that half-plane beyond the segment's end, Lambda(psi) - F(psi, -psi_other), which the
    other segment's half-plane holds too (fluid_wall_forces, 2c; kernel.wall_end_integral)."""
    full = wall_line_integral(psi, h, ghost_table)
    if full == 0.0:
        return 0.0
    lam = wall_end_integral(psi, -psi_other, h, end_table) - full
    if psi_other < vertex_spacing:
        lam += 0.5 * (1.0 + math.cos(math.pi * psi_other / vertex_spacing)) * full
    return lam


@njit(cache=True, parallel=True, fastmath=True)
def fluid_wall_forces(
    n, x, z, u, w, rho, p, c,
    wx, wz, wu, ww, wnx, wnz, wspacing, wghost, wex, wez, wesp, w_order, w_cell_start,
    nx, nz, x_min, z_min,
    cell_size, h, laminar_viscosity, wall_mass, rest_density, ref_sound_speed, beta, gravity,
    z_surface, still_water_depth, barrier_range, ghost_table, end_table, correct_pressure,
    surface_ref, ax, az, pax, paz, m_xx, m_xz, m_zz, gamma_x, gamma_z, drho_dt,
    near_wall, damp_u, damp_w, drop_base_rho, drop_inv_span,
):
    """Wall terms for the n active fluid particles, then the final accelerations ax, az.

    Each wall particle j (normal n_j into the fluid, spacing db_j) acts on a fluid particle at
    normal distance psi > 0 and tangential offset |xi| < db_j with the weight
    phi = 1/2 (1 + cos(pi |xi| / db_j)) (a partition of unity along a straight wall):

    1. Repulsive barrier (Monaghan & Kos 1999; SPHysics 2D v2.2 monaghanBC):
       f = phi A eps (1 - q)/sqrt(q) n_j, q = psi / barrier_range < 1, A = 0.01 c_a^2/(beta^2 h)
       (less c_a u_n/(beta h) when moving away, not below 0), eps = max(eps_z, eps_p) + eps_u:
       eps_z = 0.02 + depth of the wall particle below still water / h_swl (1 near the bottom),
       eps_p = |P_a|/(rho0 g h_swl) (ours: as stiff as the local pressure needs above still
       water, and in tension, where the ghost term below pulls a particle towards the wall:
       a particle lying on the almost-dry berm went through it at CFL 0.4 with P_a^+ here),
       eps_u = min(40 |u_n|/c0, 1) when approaching. SPHysics uses barrier_range = 2h.
    2. Ghost half-plane (ours, after the semi-analytical walls of Kulasegaram et al. 2004):
       the fluid beyond the wall that a truncated kernel misses, mirrored with P_g = P_a and a
       mirrored normal velocity, adds to the pressure term phi (2 P_a/rho_a) Lambda(psi) n_j and
       to continuity -phi 2 rho_a Lambda(psi) u_n, with Lambda(psi) the kernel integrated along
       the wall (kernel.wall_line_integral_table) and u_n = (v_a - v_wall).n_j. On a lattice at
       rest next to a flat wall this cancels the truncation error exactly, so still water is in
       equilibrium at dx/2 from the wall instead of being pushed off it. Only for wall particles
       with wghost = 1 (not the fan particles of convex corners).
    2b. Corner-aware ghost terms (wall_model 'consistent_corners'; off where wesp = 0): the
       ghost term of a straight wall is exact only away from its ends. A segment that ends at a
       convex corner V (unit vector e_j along the segment pointing beyond its end and its
       particle spacing db_e = wesp[j], carried by the first or last particle of the corner's
       fan, normal n_j) truly contributes the kernel renormalisation gradient of its own extent
       only (boundary-integral form, Kulasegaram et al. 2004; Ferrand et al. 2013: grad
       gamma_a = -sum_segments int_segment W n dl, here with this model's ghost lattice).
       With psi = (x_a - V).n_j and xi = (x_a - V).e_j the fan particle adds to the pressure
       term, as in 2, the weight
           E = F(psi, xi) - [psi > 0] Lambda(psi) w(xi),
       F the normal part of the kernel gradient sum of the segment's ghosts, anchored at V
       (kernel.wall_end_integral_table), w(xi) = 1 (xi <= -db_e), 1/2 (1 + cos(pi (xi + db_e)
       / db_e)) (-db_e < xi < 0), 0 (xi >= 0) what the segment's windowed half-plane terms
       already gave; and -2 rho_a E u_n to continuity where psi > 0 (beside the other segment,
       psi <= 0, the ghosts are mirrored about that one and move with the particle along n_j).
       So in front of a segment up to its end the weights sum to F instead of the full
       half-plane (which over-pushes the particles beside a corner); a particle diagonal to
       the corner (beyond both segments' ends, where no window reaches) gets both segments' F;
       a particle beside the other segment gets this segment's F with psi < 0 (the part of the
       corner's solid tangential to the other segment). For a 90-degree corner with faces half
       a spacing off the fluid lattice the weights are those of the exact mirror lattice. E
       vanishes 2h from V, and on a straight wall away from ends nothing changes. Segments
       shorter than 2h are approximate where psi < 0.
    2c. Right-angle concave vertices (a wall particle with ``wesp`` < 0: the boundary module;
       n_1 = (wex, wez), n_2 = sqrt(2) n_j - n_1 its two segments' normals, psi_1, psi_2 the
       particle's distances from their lines): the vertex particle carries the barrier only
       (wghost = 0) and adds, for each segment, the ghost weight
           lam_1 = w_v(psi_2) Lambda(psi_1) + F(psi_1, -psi_2) - Lambda(psi_1),
       w_v(s) = 1/2 (1 + cos(pi s / db_v)) for s < db_v (the vertex's share of segment 1's
       tangential windows, db_v = -wesp) and Lambda - F the part of segment 1's half-plane of
       ghosts that lies beyond its end, in the corner's quadrant: both half-planes hold that
       quadrant, so it is taken off once per segment (for a lattice aligned with both walls the
       two mirror images coincide there). On such a lattice at rest the particle in the corner
       is then balanced; with a half-plane along the bisector instead (the default:
       SolverParams.concave_corner_terms off, the vertex then has wghost = 1 and no ``wesp``)
       it is pushed out of the corner at 178 m/s^2 (still tank, dx = 0.02 m).
    3. Wall viscosity: the Morris term with the wall particle's velocity, mass ``wall_mass``
       and density rho0.
    4. Drops: the wall terms' continuity (2 and 2b together) does not take a sparse particle
       (a drop or a jet a particle or two thick: trace M_a < SPARSE_TRACE = 0.4, M_a the fluid
       part of the correction matrix; 2 in full water, 1.26 beside a flat wall or at the free
       surface, 0.77 in a 90-degree concave corner of still water) below the rest density:
       its net expansion is limited to drop_expansion_limit(drop_base_rho, rho0,
       drop_inv_span), which takes it to rho0 over the integrator's update and no further.
       The ghosts mirror water where a drop has air: a lone drop thrown over a caisson crest
       at 2.6 m/s read as receding from the rear face's ghosts at its convex corner, lost 5 %
       of its density per step, went into tension (ghost pull, barrier push) and out of the
       density range. Only for sparse particles: without the diagonal corner continuity the
       still flume's wall force rose from +3 % to +13 %, and limited for every particle at or
       below rest density, particles at the submerged berm edge of an impact case left the
       density range both ways; with trace M_a < 1, so did the water in the concave corners
       at the paddle's foot and the wall's toe (dx = 14 mm, 7 s).
    Then the kernel gradient correction M_a^-1 is applied to the pressure term (when
    ``correct_pressure`` and det M_a > CORRECTION_MIN_DET) and gravity added. With
    ``surface_ref`` > 0 (= Lambda(dx/2)) M_a is first blended towards the identity by
    s = min(|gamma_a - Lambda_a| / surface_ref, 1), gamma_a = sum_b V_b grad_a W_ab from
    fluid_fluid_rates and Lambda_a = sum_j lam_j n_j the ghost weights of terms 2 and 2b: the
    part of the kernel truncation that the walls do not explain (the free surface); see the
    module docstring. near_wall[a] = 1 where a wall particle (any, the fans of convex corners
    included) is within 2h, else 0 (for the particle shifting).
    The barrier's velocity terms (its strength and eps_u) and the wall viscosity take the fluid
    velocity damp_u, damp_w (u, w, or in a Verlet leapfrog step those of t_{n-1}:
    fluid_fluid_rates); the ghost continuity takes u, w.
    """
    support2 = 4.0 * h * h
    eta2 = 0.01 * h * h
    inv_beta2 = 1.0 / (beta * beta)
    inv_cell = 1.0 / cell_size
    for a in prange(n):
        xa = x[a]
        za = z[a]
        ua = u[a]
        wa = w[a]
        ua_d = damp_u[a]
        wa_d = damp_w[a]
        ca = c[a]
        rhoa = rho[a]
        # clamp: a particle that left the grid during a stage still sees the edge cells
        cx = min(max(int(math.floor((xa - x_min) * inv_cell)), 0), nx - 1)
        cz = min(max(int(math.floor((za - z_min) * inv_cell)), 0), nz - 1)
        eps_p = abs(p[a]) / (rest_density * gravity * still_water_depth)
        ghost_p = 2.0 * p[a] / rhoa
        s_ax = 0.0
        s_az = 0.0
        s_px = pax[a]
        s_pz = paz[a]
        s_drho = 0.0
        s_lx = 0.0
        s_lz = 0.0
        near = 0
        for jz in range(max(cz - 1, 0), min(cz + 2, nz)):
            start, end = row_span(w_cell_start, jz * nx, cx, nx)
            for k in range(start, end):
                j = np.uint64(w_order[k])  # unsigned: no wraparound check per access
                rx = xa - wx[j]
                rz = za - wz[j]
                r2 = rx * rx + rz * rz
                if r2 >= support2:
                    continue
                near = 1
                vx = ua - wu[j]
                vz = wa - ww[j]
                nxj = wnx[j]
                nzj = wnz[j]
                psi = rx * nxj + rz * nzj
                xi = rx * nzj - rz * nxj
                spacing = wspacing[j]
                if psi > 0.0 and abs(xi) < spacing:
                    phi = 0.5 * (1.0 + math.cos(math.pi * abs(xi) / spacing))
                    u_normal = vx * nxj + vz * nzj
                    # the barrier's velocity-dependent strength with the damping velocity
                    u_normal_d = (ua_d - wu[j]) * nxj + (wa_d - ww[j]) * nzj
                    if psi < barrier_range:
                        strength = 0.01 * ca * ca * inv_beta2 / h
                        if u_normal_d > 0.0:
                            strength = max(strength - ca * u_normal_d / (beta * h), 0.0)
                        depth_ratio = (z_surface - wz[j]) / still_water_depth
                        if depth_ratio > 0.98:
                            eps_z = 1.0
                        elif za > z_surface or depth_ratio < 0.0:
                            eps_z = 0.02
                        else:
                            eps_z = 0.02 + depth_ratio
                        eps_u = 0.0
                        if u_normal_d < 0.0:
                            eps_u = min(40.0 * abs(u_normal_d) / ref_sound_speed, 1.0)
                        eps = max(eps_z, eps_p) + eps_u
                        q = max(psi / barrier_range, 1e-3)
                        fac = phi * strength * eps * (1.0 - q) / math.sqrt(q)
                        s_ax += fac * nxj
                        s_az += fac * nzj
                    if wghost[j] > 0.0 and psi < 2.0 * h:
                        lam = phi * wghost[j] * wall_line_integral(psi, h, ghost_table)
                        s_px += ghost_p * lam * nxj
                        s_pz += ghost_p * lam * nzj
                        s_lx += lam * nxj
                        s_lz += lam * nzj
                        s_drho -= 2.0 * rhoa * lam * u_normal
                end_spacing = wesp[j]
                if end_spacing > 0.0:
                    xi_e = rx * wex[j] + rz * wez[j]
                    lam = wall_end_integral(psi, xi_e, h, end_table)
                    if psi > 0.0:
                        if xi_e < 0.0:  # less what the segment's windows already gave
                            full = wall_line_integral(psi, h, ghost_table)
                            if xi_e <= -end_spacing:
                                lam -= full
                            else:
                                lam -= full * 0.5 * (1.0 + math.cos(
                                    math.pi * (xi_e + end_spacing) / end_spacing))
                        s_drho -= 2.0 * rhoa * lam * (vx * nxj + vz * nzj)
                    s_px += ghost_p * lam * nxj
                    s_pz += ghost_p * lam * nzj
                    s_lx += lam * nxj
                    s_lz += lam * nzj
                elif end_spacing < 0.0:  # right-angle concave vertex (2c in the docstring)
                    n1x = wex[j]
                    n1z = wez[j]
                    n2x = SQRT2 * nxj - n1x
                    n2z = SQRT2 * nzj - n1z
                    psi1 = rx * n1x + rz * n1z
                    psi2 = rx * n2x + rz * n2z
                    if psi1 > 0.0 and psi2 > 0.0:
                        vertex_spacing = -end_spacing
                        lam1 = concave_vertex_weight(psi1, psi2, vertex_spacing, h, ghost_table,
                                                     end_table)
                        lam2 = concave_vertex_weight(psi2, psi1, vertex_spacing, h, ghost_table,
                                                     end_table)
                        s_px += ghost_p * (lam1 * n1x + lam2 * n2x)
                        s_pz += ghost_p * (lam1 * n1z + lam2 * n2z)
                        s_lx += lam1 * n1x + lam2 * n2x
                        s_lz += lam1 * n1z + lam2 * n2z
                        s_drho -= 2.0 * rhoa * (lam1 * (vx * n1x + vz * n1z)
                                                + lam2 * (vx * n2x + vz * n2z))
                r = math.sqrt(r2)
                f = kernel_gradient_factor(r, h)
                visc = wall_mass * 4.0 * laminar_viscosity * (f * r2) / (
                    (rhoa + rest_density) * (r2 + eta2))
                s_ax += visc * (ua_d - wu[j])
                s_az += visc * (wa_d - ww[j])
        if correct_pressure:
            mxx = m_xx[a]
            mxz = m_xz[a]
            mzz = m_zz[a]
            if surface_ref > 0.0:
                rx_t = gamma_x[a] - s_lx
                rz_t = gamma_z[a] - s_lz
                blend = min(math.sqrt(rx_t * rx_t + rz_t * rz_t) / surface_ref, 1.0)
                mxx += blend * (1.0 - mxx)
                mxz -= blend * mxz
                mzz += blend * (1.0 - mzz)
            det = mxx * mzz - mxz * mxz
            if det > CORRECTION_MIN_DET:
                inv = 1.0 / det
                cpx = inv * (mzz * s_px - mxz * s_pz)
                cpz = inv * (mxx * s_pz - mxz * s_px)
                s_px = cpx
                s_pz = cpz
        ax[a] += s_ax + s_px
        az[a] += s_az + s_pz - gravity
        # the walls do not put a drop (or a jet a particle or two thick) into tension: trace
        # M_a = 2 in full water, 1.26 beside a flat wall or at the surface, 0.77 in a
        # 90-degree concave corner, 0 alone
        if s_drho < 0.0 and m_xx[a] + m_zz[a] < SPARSE_TRACE:
            s_drho = max(s_drho, drop_expansion_limit(drop_base_rho[a], rest_density,
                                                      drop_inv_span))
        drho_dt[a] += s_drho
        near_wall[a] = near


@njit(cache=True, parallel=True)
def renormalised_density_gradient(n, raw_x, raw_z, m_xx, m_xz, m_zz, hydrostatic_gradient,
                                  out_x, out_z):
    """The gradient term of the renormalised density diffusion, per particle:

        G~_a = <grad rho>^L_a - grad rho_hydrostatic,
        <grad rho>^L_a = M_a^-1 sum_b V_b (rho_b - rho_a) grad_a W_ab

    (Randles & Libersky 1996; Antuono et al. 2010), M_a the fluid particles' correction matrix
    of fluid_fluid_rates, ``raw`` the sum, grad rho_hydrostatic = (0, -rho0 g / c0^2)
    (``hydrostatic_gradient`` = rho0 g / c0^2, which the pair loop takes off with the
    hydrostatic form's term). <grad rho>^L is exact for a linear density field where walls
    or the free surface truncate the kernel. Where det M_a <= GRADIENT_MIN_DET (a particle
    with few neighbours) the raw sum is taken.
    """
    for a in prange(n):
        mxx = m_xx[a]
        mxz = m_xz[a]
        mzz = m_zz[a]
        det = mxx * mzz - mxz * mxz
        gx = raw_x[a]
        gz = raw_z[a]
        if det > GRADIENT_MIN_DET:
            inv = 1.0 / det
            gx, gz = inv * (mzz * gx - mxz * gz), inv * (mxx * gz - mxz * gx)
        out_x[a] = gx
        out_z[a] = gz + hydrostatic_gradient


@njit(cache=True, parallel=True)
def shift_particles(n, x, z, gamma_x, gamma_z, near_wall, coefficient_h2, surface_limit,
                    max_shift):
    """Particle shifting in the interior of the fluid (after Lind et al. 2012).

    dr_a = -D h^2 grad C_a, with C the kernel sum (particle concentration) and its gradient
    grad C_a = gamma_a = sum_b V_b grad_a W_ab of fluid_fluid_rates; ``coefficient_h2`` = D h^2
    (m^2; D per step, dimensionless), each shift capped at ``max_shift`` (m). Applied only
    - away from walls (``near_wall`` = 0: no wall particle within 2h, fluid_wall_forces):
      there the kernel sum is truncated, and a convex corner's fan has no ghost term to tell
      that from the fluid's own gradient, so a shift pushed particles into the corner and out
      under the paddle;
    - away from the free surface (|grad C_a| <= ``surface_limit``, 1/m): there the shift
      carries particles off the surface, which Lind et al. treat with a shift free of its
      normal part, unstable here.
    Moves particles towards lower concentration, so the fluid keeps the particle spacing its
    volumes m/rho say instead of compacting; densities and velocities are carried unchanged
    (shifts are a small fraction of h).
    """
    for a in prange(n):
        if near_wall[a] != 0:
            continue
        gx = gamma_x[a]
        gz = gamma_z[a]
        mag = math.sqrt(gx * gx + gz * gz)
        if mag > surface_limit:
            continue
        dx_ = -coefficient_h2 * gx
        dz_ = -coefficient_h2 * gz
        d = coefficient_h2 * mag
        if d > max_shift:
            dx_ *= max_shift / d
            dz_ *= max_shift / d
        x[a] += dx_
        z[a] += dz_


@njit(cache=True, parallel=True)
def sps_stress(n, x, z, rho, dudx, dudz, dwdx, dwdz, smagorinsky_delta2, isotropic_delta2,
               x_lo, x_hi, z_lo, z_hi, tau_xx, tau_xz, tau_zz):
    """Sub-particle-scale stress tau (Pa) from the velocity gradient (Gotoh et al. 2001; SPHysics).

    S_ij = (d_i u_j + d_j u_i)/2, |S| = sqrt(2 S_ij S_ij), nu_t = (Cs D)^2 |S|,
    tau_ij / rho = 2 nu_t S_ij - 2/3 nu_t S_kk delta_ij - 2/3 C_I D^2 |S|^2 delta_ij.
    ``smagorinsky_delta2`` = (Cs D)^2, ``isotropic_delta2`` = C_I D^2. Particles outside the
    SPS region [x_lo, x_hi] x [z_lo, z_hi] get tau = 0 (infinite bounds: everywhere).
    """
    for a in prange(n):
        if not (x_lo <= x[a] <= x_hi and z_lo <= z[a] <= z_hi):
            tau_xx[a] = 0.0
            tau_xz[a] = 0.0
            tau_zz[a] = 0.0
            continue
        sxx = dudx[a]
        szz = dwdz[a]
        sxz = 0.5 * (dudz[a] + dwdx[a])
        s2 = 2.0 * (sxx * sxx + szz * szz + 2.0 * sxz * sxz)
        s_norm = math.sqrt(s2)
        nu_t = smagorinsky_delta2 * s_norm
        trace = sxx + szz
        iso = -2.0 / 3.0 * (nu_t * trace + isotropic_delta2 * s2)
        rhoa = rho[a]
        tau_xx[a] = rhoa * (2.0 * nu_t * sxx + iso)
        tau_zz[a] = rhoa * (2.0 * nu_t * szz + iso)
        tau_xz[a] = rhoa * (2.0 * nu_t * sxz)


@njit(cache=True, parallel=True)
def shepard_density(n, x, z, rho, mass, cell, cell_start, nx, nz, h,
                    x_lo, x_hi, z_lo, z_hi, out):
    """Shepard (zeroth-order) density filter for particles inside [x_lo,x_hi] x [z_lo,z_hi].

    rho_a = sum_b m_b W_ab / sum_b (m_b/rho_b) W_ab, self included (Colagrossi & Landrini 2003;
    SPHysics 2D densityFilter_Shepard). Particles outside the region keep their density.
    Writes into ``out`` (must not alias rho); returns nothing.
    """
    support2 = 4.0 * h * h
    w0 = kernel_value(0.0, h)
    # the volumes m/rho once per particle, not once per pair (the same divisions, so the same
    # bits; 3.2x faster at 10k particles, one thread)
    volume = np.empty(n)
    for a in prange(n):
        volume[a] = mass[a] / rho[a]
    for a in prange(n):
        xa = x[a]
        za = z[a]
        if xa < x_lo or xa > x_hi or za < z_lo or za > z_hi:
            out[a] = rho[a]
            continue
        num = mass[a] * w0
        den = volume[a] * w0
        ca_cell = cell[a]
        cx = ca_cell % nx
        cz = ca_cell // nx
        for jz in range(max(cz - 1, 0), min(cz + 2, nz)):
            start, end = row_span(cell_start, jz * nx, cx, nx)
            for b in range(start, end):
                if b == a:
                    continue
                rx = xa - x[b]
                rz = za - z[b]
                r2 = rx * rx + rz * rz
                if r2 >= support2:
                    continue
                wab = kernel_value(math.sqrt(r2), h)
                num += mass[b] * wab
                den += volume[b] * wab
        out[a] = num / den


@njit(cache=True, parallel=True)
def acceleration_magnitude_min_dt(n, ax, az, c, visc_max, h):
    """Monaghan & Kos (1999) time-step bounds: (min_a sqrt(h/|f_a|), min_a h/(c_a + visc_max_a)).

    Computed as sqrt(h / sqrt(max_a |f_a|^2)) and h / max_a (c_a + visc_max_a): square root and
    division are correctly rounded, hence monotone, so these are the same numbers to the last
    bit, from two max-reductions without a square root or a division per particle (which LLVM
    vectorises). 1e30 where there is no particle (or no force).
    """
    f2_max = 0.0
    cv_max = 0.0
    for a in prange(n):
        f2_max = max(f2_max, ax[a] * ax[a] + az[a] * az[a])
        cv_max = max(cv_max, c[a] + visc_max[a])
    dt_force = math.sqrt(h / math.sqrt(f2_max)) if f2_max > 0.0 else 1e30
    dt_cv = h / cv_max if cv_max > 0.0 else 1e30
    return dt_force, dt_cv
