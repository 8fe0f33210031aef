"""Density diffusion (delta-SPH): the renormalised form vanishes for a linear density field, the
hydrostatic form only for the hydrostatic one."""
import numpy as np
import pytest

from sphflume.validation import tanks


def _diffusion_rate(form, slope_x, slope_z):
    """drho/dt of a tank at rest whose density is rho0 + slope_x x + slope_z z (kg/m^4): with
    no velocity, only the density diffusion makes it non-zero."""
    solver = tanks.still_tank(width=0.4, depth=0.2, dx=0.02, density_diffusion=0.1,
                              density_diffusion_form=form)
    n = solver.n_active
    solver.rho[:n] = 1000.0 + slope_x * solver.x[:n] + slope_z * solver.z[:n]
    solver.u[:n] = solver.w[:n] = 0.0
    solver._rates()          # the renormalised gradients of this field (lagged one stage)
    solver._rates()
    return solver, solver.drho_dt[:n].copy()


def _hydrostatic_slope(solver):
    prm = solver.params
    return -prm.rest_density * prm.gravity / prm.ref_sound_speed ** 2   # kg/m^4


def test_renormalised_gradient_is_exact_for_a_linear_field_up_to_walls_and_surface():
    solver, _ = _diffusion_rate("renormalized", 3.0, -12.0)
    n = solver.n_active
    # stored less the hydrostatic gradient (what the pair loop adds back)
    assert np.allclose(solver.diffusion_gradient_x[:n], 3.0, atol=1e-9)
    assert np.allclose(solver.diffusion_gradient_z[:n], -12.0 - _hydrostatic_slope(solver),
                       atol=1e-9)


@pytest.mark.parametrize("slope_x", [0.0, 3.0])
def test_renormalised_diffusion_vanishes_for_any_linear_density(slope_x):
    _, rate = _diffusion_rate("renormalized", slope_x, -12.0)
    # against a density change of 1 kg/m^3 per second: round-off only
    assert np.max(np.abs(rate)) < 1e-8


def test_hydrostatic_form_vanishes_only_for_the_hydrostatic_gradient():
    solver, _ = _diffusion_rate("hydrostatic", 0.0, 0.0)
    slope = _hydrostatic_slope(solver)
    _, at_rest = _diffusion_rate("hydrostatic", 0.0, slope)
    assert np.max(np.abs(at_rest)) < 1e-8
    # a horizontal gradient (a wave's dynamic pressure) is diffused where the kernel is
    # truncated (walls, free surface): not zero there
    _, tilted = _diffusion_rate("hydrostatic", 3.0, slope)
    assert np.max(np.abs(tilted)) > 1e-3


def test_unknown_diffusion_form_is_refused():
    with pytest.raises(ValueError, match="density_diffusion_form must be one of"):
        tanks.still_tank(width=0.4, depth=0.2, dx=0.02, density_diffusion_form="fourier")

