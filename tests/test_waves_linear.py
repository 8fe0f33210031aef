"""Linear wave theory for the piston wavemaker (DESIGN section 4)."""
import math

import numpy as np
import pytest
from scipy.integrate import trapezoid

from sphflume.waves import linear
from sphflume.waves.dispersion import wavelength, wavenumber


def test_design_example_wavelength_and_transfer():
    # DESIGN section 4: h = 0.326 m, T = 1.3 s -> L = 2.023 m, H/S = 0.993
    assert wavelength(1.3, 0.326) == pytest.approx(2.023, abs=5e-4)
    assert linear.piston_transfer(1.3, 0.326) == pytest.approx(0.993, abs=5e-4)


def test_transfer_function_formula_and_limits():
    kh = 1.0124212659792433
    expected = 2 * (math.cosh(2 * kh) - 1) / (math.sinh(2 * kh) + 2 * kh)
    assert linear.piston_transfer_kh(kh) == pytest.approx(expected, rel=1e-14)
    # shallow water: H/S -> kh; deep water: H/S -> 2 (Dean & Dalrymple 1991, fig. 6.5)
    assert linear.piston_transfer_kh(1e-3) == pytest.approx(1e-3, rel=1e-5)
    assert linear.piston_transfer_kh(30.0) == pytest.approx(2.0, rel=1e-12)
    arr = linear.piston_transfer_kh(np.array([0.1, 1.0, 3.0]))
    assert arr.shape == (3,) and np.all(np.diff(arr) > 0)


def test_stroke_for_height_round_trip():
    stroke = linear.stroke_for_height(0.12, 1.3, 0.326)
    assert stroke == pytest.approx(0.12 / 0.99315, rel=1e-4)
    assert stroke == pytest.approx(0.1208, abs=1e-4)
    assert linear.height_for_stroke(stroke, 1.3, 0.326) == pytest.approx(0.12, rel=1e-13)


def test_celerity_and_group_velocity():
    c = linear.celerity(1.3, 0.326)
    assert c == pytest.approx(2.0231878556594247 / 1.3, rel=1e-12)
    cg = linear.group_velocity(1.3, 0.326)
    kh = wavenumber(1.3, 0.326) * 0.326
    assert cg == pytest.approx(0.5 * c * (1 + 2 * kh / math.sinh(2 * kh)), rel=1e-12)
    assert 0.5 * c < cg < c
    # shallow-water limit: c_g -> c -> sqrt(g h)
    assert linear.group_velocity(200.0, 0.1) == pytest.approx(math.sqrt(9.81 * 0.1), rel=1e-3)


def test_kinematics_match_continuity_and_surface_condition():
    H, T, h = 0.1, 1.3, 0.326
    k = wavenumber(T, h)
    omega = 2 * math.pi / T
    x, t = 0.37, 0.81
    # the surface vertical velocity is d(eta)/dt (linear kinematic condition)
    eps = 1e-6
    deta_dt = (linear.elevation(x, t + eps, H, T, h) - linear.elevation(x, t - eps, H, T, h)) / (2 * eps)
    assert linear.vertical_velocity(x, 0.0, t, H, T, h) == pytest.approx(deta_dt, rel=1e-6)
    # continuity du/dx + dw/dz = 0 at mid depth
    z = -0.15
    du_dx = (linear.horizontal_velocity(x + eps, z, t, H, T, h)
             - linear.horizontal_velocity(x - eps, z, t, H, T, h)) / (2 * eps)
    dw_dz = (linear.vertical_velocity(x, z + eps, t, H, T, h)
             - linear.vertical_velocity(x, z - eps, t, H, T, h)) / (2 * eps)
    assert du_dx + dw_dz == pytest.approx(0.0, abs=1e-6)
    # no flow through the bed; u at the surface = omega a / tanh(kh) in phase with eta
    assert linear.vertical_velocity(x, -h, t, H, T, h) == pytest.approx(0.0, abs=1e-15)
    assert linear.horizontal_velocity(0.0, 0.0, 0.0, H, T, h) == pytest.approx(
        0.5 * H * omega / math.tanh(k * h), rel=1e-12)


def test_breaking_limits():
    assert linear.mccowan_limit_height(0.2) == pytest.approx(0.156)
    h_max = linear.miche_limit_height(1.3, 0.326)
    L = wavelength(1.3, 0.326)
    k = 2 * math.pi / L
    assert h_max == pytest.approx(0.142 * math.tanh(k * 0.326) * L, rel=1e-12)
    assert h_max == pytest.approx(0.2203, abs=1e-4)


@pytest.mark.parametrize("period", [1.3, 0.8667])
def test_evanescent_wavenumbers_solve_the_dispersion_relation(period):
    h, g = 0.326, 9.81
    k = linear.evanescent_wavenumbers(period, h, n_modes=8)
    omega = 2 * math.pi / period
    assert np.allclose(-g * k * np.tan(k * h), omega**2, rtol=1e-10)
    n = np.arange(1, 9)
    assert np.all((k * h > (n - 0.5) * np.pi) & (k * h < n * np.pi))


@pytest.mark.parametrize("period", [1.3, 0.8667])
def test_piston_mode_elevation_stores_the_volume_its_face_flux_delivers(period):
    # Independent of the closed form: project the uniform piston velocity U cos(omega t) onto
    # the vertical eigenfunction cos(k_n (h + z)) by quadrature; mode n's horizontal flux
    # through the face, int u_n dz, must fill the mode's hump, d/dt int_0^inf eta_n dx =
    # omega X m_n / k_n (with U = omega X): that gives m_n.
    h = 0.326
    z = np.linspace(-h, 0.0, 20001)
    for kn in linear.evanescent_wavenumbers(period, h, n_modes=4):
        f = np.cos(kn * (h + z))
        b = trapezoid(f, z) / trapezoid(f * f, z)          # u_n(0, z) = U b f(z)
        flux = b * trapezoid(f, z)                         # per unit U
        m_n = flux * kn                                   # omega X m_n / k_n = U flux
        assert linear.piston_mode_transfer_kh(kn * h) == pytest.approx(m_n, rel=1e-6)


def test_piston_near_field_is_in_quadrature_and_decays():
    # the near field is positive (water heaped in phase with the displacement), larger for the
    # shorter wave (larger kh), and a depth from the face down to the first mode's
    # exp(-k_1 h) (k_1 h = 2.54 here) of it
    e_long = linear.piston_near_field(1.3, 0.326, 0.0)
    e_short = linear.piston_near_field(0.8667, 0.326, 0.0)
    assert 0 < e_long < e_short
    k1 = linear.evanescent_wavenumbers(0.8667, 0.326, n_modes=1)[0]
    m1 = linear.piston_mode_transfer_kh(k1 * 0.326)
    assert linear.piston_near_field(0.8667, 0.326, 0.326) == pytest.approx(
        m1 * math.exp(-k1 * 0.326), rel=0.01)
    assert linear.piston_near_field(0.8667, 0.326, 0.326) < 0.1 * e_short
    assert linear.piston_near_field(0.8667, 0.326, 0.05) == pytest.approx(
        0.1394 * linear.piston_transfer(0.8667, 0.326), rel=2e-3)
