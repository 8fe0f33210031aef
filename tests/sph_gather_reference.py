"""The gather form of the fluid-fluid rates (each particle sums over all its neighbours), as
sphflume had it before the symmetric pair loop of sph/equations.py: kept as the independent
reference that the pair loop must reproduce to round-off (tests/test_sph_pairs.py)."""
import math

from numba import njit, prange

from sphflume.sph.neighbours import row_span


@njit(cache=True, parallel=True, fastmath=True)
def gather_fluid_fluid_rates(
    n, x, z, u, w, rho, c, mass, p_over_rho2, volume, txx_r2, txz_r2, tzz_r2,
    cell, cell_start, nx, nz,
    h, laminar_viscosity, artificial_alpha, xsph_epsilon, want_gradients,
    diffusion_delta, ref_sound_speed, rest_density, gravity,
    drho_dt, ax, az, pax, paz, m_xx_out, m_xz_out, m_zz_out, gamma_x, gamma_z,
    dudx, dudz, dwdx, dwdz, xsph_u, xsph_w, visc_max,
):
    """Fluid-fluid rates for the first n (active, cell-sorted) fluid particles.

    Writes (overwrites) drho_dt; ax, az (all but the pressure term); the uncorrected pressure
    acceleration pax, paz and the correction matrix M_a (m_xx, m_xz, m_zz), which
    fluid_wall_forces completes with the wall terms; velocity gradients dudx.. when
    want_gradients (for SPS); the XSPH velocity correction when xsph_epsilon > 0; and, for the
    time step of Monaghan & Kos (1999), visc_max[a] = max_b |h v_ab.r_ab / (r^2 + eta^2)|.
    The per-particle factors come from particle_terms. Kernel gradient (Johnson et al. 1996):
    grad_a W = F r_ab with F = 3/(2 pi h^3) (1/(2h) - 1/r).
    """
    support2 = 4.0 * h * h
    eta2 = 0.01 * h * h
    four_nu = 4.0 * laminar_viscosity
    grad_coef = 3.0 / (2.0 * math.pi * h * h * h)
    half_inv_h = 0.5 / h
    diffusion_coef = 2.0 * diffusion_delta * h * ref_sound_speed
    hydrostatic_gradient = rest_density * gravity / (ref_sound_speed * ref_sound_speed)
    w_coef = 3.0 / (2.0 * math.pi * h * h)
    for a in prange(n):
        xa = x[a]
        za = z[a]
        ua = u[a]
        wa = w[a]
        rhoa = rho[a]
        pa_term = p_over_rho2[a]
        txx_a = txx_r2[a]
        txz_a = txz_r2[a]
        tzz_a = tzz_r2[a]
        ca = c[a]
        ca_cell = cell[a]
        cx = ca_cell % nx
        cz = ca_cell // nx
        s_drho = 0.0
        s_ax = 0.0
        s_az = 0.0
        g_uxx = 0.0
        g_uxz = 0.0
        g_wzx = 0.0
        g_wzz = 0.0
        s_xu = 0.0
        s_xw = 0.0
        vmax = 0.0
        s_px = 0.0
        s_pz = 0.0
        m_xx = 0.0
        m_xz = 0.0
        m_zz = 0.0
        g_x = 0.0
        g_z = 0.0
        for jz in range(max(cz - 1, 0), min(cz + 2, nz)):
            start, end = row_span(cell_start, jz * nx, cx, nx)
            for b in range(start, end):
                rx = xa - x[b]
                rz = za - z[b]
                r2 = rx * rx + rz * rz
                if r2 >= support2 or b == a:
                    continue
                inv_r = 1.0 / math.sqrt(r2)
                f = grad_coef * (half_inv_h - inv_r)
                gx = f * rx
                gz = f * rz
                vx = ua - u[b]
                vz = wa - w[b]
                mb = mass[b]
                rhob = rho[b]
                volb = volume[b]
                vdotg = vx * gx + vz * gz
                s_drho += mb * vdotg
                # pressure gradient (symmetric form) and the correction matrix M_a
                pab = pa_term + p_over_rho2[b]
                s_px -= mb * pab * gx
                s_pz -= mb * pab * gz
                vf = volb * f
                m_xx -= vf * rx * rx
                m_xz -= vf * rx * rz
                m_zz -= vf * rz * rz
                g_x += volb * gx
                g_z += volb * gz
                # Morris laminar viscosity and the viscous time-step term
                vr = vx * rx + vz * rz
                denom = r2 + eta2
                rho_sum = rhoa + rhob
                inv_dr = 1.0 / (denom * rho_sum)
                lam = mb * four_nu * (f * r2) * inv_dr
                s_ax += lam * vx
                s_az += lam * vz
                mu = h * vr * rho_sum * inv_dr
                vmax = max(vmax, abs(mu))
                if artificial_alpha > 0.0 and vr < 0.0:
                    # Monaghan (1992): -m_b Pi_ab grad W, Pi_ab = -alpha c_ab mu_ab / rho_ab
                    pi_ab = -artificial_alpha * (ca + c[b]) * mu * denom * inv_dr
                    s_ax -= mb * pi_ab * gx
                    s_az -= mb * pi_ab * gz
                if diffusion_delta > 0.0:
                    # delta-SPH density diffusion, hydrostatic part removed
                    # (r^2 + eta^2 in the denominator: bounded for close pairs)
                    drho_dyn = rhob - rhoa - hydrostatic_gradient * rz
                    s_drho -= diffusion_coef * volb * f * drho_dyn * r2 / denom
                if want_gradients:
                    # SPS stress divergence with the stresses of the previous stage
                    sxx = txx_a + txx_r2[b]
                    sxz = txz_a + txz_r2[b]
                    szz = tzz_a + tzz_r2[b]
                    s_ax += mb * (sxx * gx + sxz * gz)
                    s_az += mb * (sxz * gx + szz * gz)
                    g_uxx -= volb * vx * gx
                    g_uxz -= volb * vx * gz
                    g_wzx -= volb * vz * gx
                    g_wzz -= volb * vz * gz
                if xsph_epsilon > 0.0:
                    q = math.sqrt(r2) / h
                    wab = w_coef * (0.25 * q * q - q + 1.0)
                    fac = 2.0 * mb * wab / rho_sum
                    s_xu -= fac * vx
                    s_xw -= fac * vz
        drho_dt[a] = s_drho
        ax[a] = s_ax
        az[a] = s_az
        pax[a] = s_px
        paz[a] = s_pz
        m_xx_out[a] = m_xx
        m_xz_out[a] = m_xz
        m_zz_out[a] = m_zz
        gamma_x[a] = g_x
        gamma_z[a] = g_z
        visc_max[a] = vmax
        if want_gradients:
            dudx[a] = g_uxx
            dudz[a] = g_uxz
            dwdx[a] = g_wzx
            dwdz[a] = g_wzz
        if xsph_epsilon > 0.0:
            xsph_u[a] = xsph_epsilon * s_xu
            xsph_w[a] = xsph_epsilon * s_xw
