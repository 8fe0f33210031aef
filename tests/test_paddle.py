"""Piston paddle motion: target signal, ramp, active absorption, drift correction, checkpoints."""
import math

import numpy as np
import pytest

from sphflume.waves.dispersion import wavenumber
from sphflume.waves.linear import piston_near_field, piston_transfer
from sphflume.waves.paddle import PistonPaddle

H, T, D = 0.12, 1.3, 0.326


def run(paddle, eta_of_t, t_end, dt=1e-3):
    """Integrate the paddle with eta_measured = eta_of_t(t); returns t, x, u arrays."""
    n = int(round(t_end / dt))
    ts, xs, us = np.empty(n), np.empty(n), np.empty(n)
    t = paddle.time
    for i in range(n):
        eta = eta_of_t(t)
        ts[i], xs[i], us[i] = t, paddle.displacement, paddle.velocity(t, eta)
        paddle.update(t, dt, eta)
        t = paddle.time
    return ts, xs, us


def test_stroke_and_target_signal():
    p = PistonPaddle(height=H, period=T, depth=D)
    assert p.stroke == pytest.approx(H / piston_transfer(T, D), rel=1e-13)
    assert p.stroke == pytest.approx(0.12083, abs=1e-5)
    assert p.ramp_time == pytest.approx(2 * T) and p.drift_time == pytest.approx(2 * T)
    t = 5.0 * T + 0.3  # after the ramp
    omega = 2 * math.pi / T
    assert p.target_displacement(t) == pytest.approx(0.5 * p.stroke * math.sin(omega * t))
    assert p.target_velocity(t) == pytest.approx(0.5 * p.stroke * omega * math.cos(omega * t))
    assert p.target_elevation(t) == pytest.approx(0.5 * H * math.cos(omega * t))
    # the ramp starts from rest and the velocity is the exact derivative (ramp included)
    assert p.target_displacement(0.0) == 0.0 and p.target_velocity(0.0) == 0.0
    for tt in (0.4, 1.3, 2.5):
        eps = 1e-6
        fd = (p.target_displacement(tt + eps) - p.target_displacement(tt - eps)) / (2 * eps)
        assert p.target_velocity(tt) == pytest.approx(fd, rel=1e-6, abs=1e-9)
    half = PistonPaddle(height=H, period=T, depth=D, ramp_time=2.0)
    assert half.target_elevation(1.0) == pytest.approx(0.5 * 0.5 * H * math.cos(omega * 1.0))


@pytest.mark.parametrize("absorption", [False, True])
def test_follows_target_without_error(absorption):
    # no absorption: eta is ignored; absorption with eta_measured = eta_target: no correction
    p = PistonPaddle(height=H, period=T, depth=D, absorption=absorption)
    eta = (lambda t: 0.05) if not absorption else p.target_elevation
    ts, xs, us = run(p, eta, 6 * T)
    target_x = np.array([p.target_displacement(t) for t in ts])
    target_u = np.array([p.target_velocity(t) for t in ts])
    assert np.max(np.abs(xs - target_x)) < 1e-15
    assert np.max(np.abs(us - target_u)) < 1e-15
    assert p.offset == 0.0


def test_absorption_velocity_formula():
    p = PistonPaddle(height=H, period=T, depth=D, drift_correction=False)
    t = 3.3
    error = 0.01
    u = p.velocity(t, p.target_elevation(t) + error)
    assert u == pytest.approx(p.target_velocity(t) - math.sqrt(9.81 / D) * error, rel=1e-13)
    q = PistonPaddle(height=H, period=T, depth=D, absorption_gain="transfer_function",
                     drift_correction=False)
    omega = 2 * math.pi / T
    assert q.gain == pytest.approx(omega / piston_transfer(T, D), rel=1e-13)
    assert q.gain < p.gain  # 4.87 vs 5.49 1/s at kh = 1.01


def test_constant_offset_without_drift_correction_drifts():
    p = PistonPaddle(height=H, period=T, depth=D, drift_correction=False)
    bias = 0.002
    run(p, lambda t: p.target_elevation(t) + bias, 20 * T)
    # plain integral of -G * bias: grows linearly without bound
    assert p.offset == pytest.approx(-math.sqrt(9.81 / D) * bias * 20 * T, rel=1e-2)


def test_constant_offset_is_corrected_by_drift_term():
    p = PistonPaddle(height=H, period=T, depth=D)
    bias = 0.002
    tau = p.drift_time
    ts, xs, us = run(p, lambda t: p.target_elevation(t) + bias, 12 * tau, dt=2e-3)
    offset = xs - np.array([p.target_displacement(t) for t in ts])
    # analytic response to a step: D(t) = -G E t exp(-t/tau), peak G E tau / e at t = tau
    g_e = math.sqrt(9.81 / D) * bias
    assert np.min(offset) == pytest.approx(-g_e * tau / math.e, rel=2e-3)
    assert ts[np.argmin(offset)] == pytest.approx(tau, rel=1e-2)
    assert abs(offset[-1]) < 1e-3 * g_e * tau  # back at the origin
    # mean position over the last 10 periods stays within 1 % of the stroke
    last = ts > ts[-1] - 10 * T
    assert abs(np.mean(xs[last])) < 0.01 * p.stroke


def test_absorbs_a_reflected_wave_in_shallow_water_sense():
    # a reflected wave eta_R arriving at the paddle: the correction velocity is -G eta_R,
    # i.e. the long-wave particle velocity of a wave travelling towards -x (drift slow: 10 T)
    p = PistonPaddle(height=H, period=T, depth=D, drift_time=10 * T)
    omega = 2 * math.pi / T
    a_r = 0.01

    def eta(t):
        return p.target_elevation(t) + a_r * math.cos(omega * t + 0.7)

    ts, xs, us = run(p, eta, 30 * T, dt=1e-3)
    correction = us - np.array([p.target_velocity(t) for t in ts])
    last = ts > ts[-1] - 5 * T
    expected = -math.sqrt(9.81 / D) * a_r * np.cos(omega * ts[last] + 0.7)
    amp = np.sqrt(2 * np.mean(correction[last] ** 2))
    assert amp == pytest.approx(math.sqrt(9.81 / D) * a_r, rel=0.02)
    assert np.max(np.abs(correction[last] - expected)) < 0.05 * math.sqrt(9.81 / D) * a_r


def test_default_drift_filter_frequency_response():
    # with the default drift time tau the correction velocity is -G e [i w tau/(1 + i w tau)]^2
    # (high-passed error, leaky integral): at the wave period, tau = 2 T, amplitude
    # (4 pi)^2/(1 + (4 pi)^2) = 0.9937 and a phase lead of 2 atan(1/(4 pi)) = 9.1 degrees
    p = PistonPaddle(height=H, period=T, depth=D)
    assert p.drift_time == pytest.approx(2 * T)
    omega = 2 * math.pi / T
    a_r = 0.01

    def eta(t):
        return p.target_elevation(t) + a_r * math.cos(omega * t)

    ts, xs, us = run(p, eta, 30 * T, dt=1e-3)
    correction = us - np.array([p.target_velocity(t) for t in ts])
    last = ts > ts[-1] - 5 * T
    # fit the correction to A cos(w t) + B sin(w t) over the last 5 periods
    basis = np.column_stack([np.cos(omega * ts[last]), np.sin(omega * ts[last])])
    (a_cos, b_sin), *_ = np.linalg.lstsq(basis, correction[last], rcond=None)
    response = complex(a_cos, -b_sin) / (-math.sqrt(9.81 / D) * a_r)
    wt = omega * p.drift_time
    expected = (1j * wt / (1 + 1j * wt)) ** 2
    assert abs(response) == pytest.approx(abs(expected), abs=2e-3)
    assert math.degrees(np.angle(response)) == pytest.approx(math.degrees(np.angle(expected)),
                                                              abs=0.3)
    assert math.degrees(np.angle(expected)) == pytest.approx(9.1, abs=0.05)


def test_checkpoint_round_trip_continues_identically():
    def eta(t):
        return 0.003 + 0.01 * math.sin(3.0 * t)

    a = PistonPaddle(height=H, period=T, depth=D, x0=0.25)
    run(a, eta, 5.0)
    state = a.to_dict()
    assert set(state) >= {"time", "offset", "error_mean", "height", "period", "depth"}
    b = PistonPaddle.from_dict(dict(state))
    assert b == a
    _, xa, ua = run(a, eta, 2.0)
    _, xb, ub = run(b, eta, 2.0)
    assert np.array_equal(xa, xb) and np.array_equal(ua, ub)
    assert a.position == b.position == pytest.approx(0.25 + a.displacement)
    with pytest.raises(ValueError, match="unknown keys"):
        PistonPaddle.from_dict({**state, "bogus": 1})


def test_update_guards():
    p = PistonPaddle(height=H, period=T, depth=D)
    p.update(0.0, 1e-3, 0.0)
    with pytest.raises(ValueError, match="paddle state is at"):
        p.update(0.0, 1e-3, 0.0)
    with pytest.raises(ValueError, match="dt must be"):
        p.update(p.time, -1.0, 0.0)
    with pytest.raises(ValueError, match="eta_measured"):
        p.update(p.time, 1e-3, float("nan"))
    with pytest.raises(ValueError, match="absorption_gain"):
        PistonPaddle(height=H, period=T, depth=D, absorption_gain="magic")
    with pytest.raises(ValueError, match="depth"):
        PistonPaddle(height=H, period=T, depth=-1.0)


@pytest.mark.parametrize("series", [False, True])
def test_absorption_reference_is_linear_theory_at_its_gauge(series):
    # The absorption compares the elevation measured x_g in front of the face with linear
    # theory there: the progressive wave, late by k x_g, plus the evanescent near field in
    # phase with the displacement. Fed exactly that, the paddle follows its target.
    x_g = 0.05
    if series:
        f, a, ph = (1 / 1.3, 1 / 0.8667), (0.04, 0.025), (0.7, -2.1)
        kw = dict(component_frequency=f, component_amplitude=a, component_phase=ph,
                  x_coupling=1.0)
        parts = [(1 / fi, ai, phi + wavenumber(1 / fi, D) * 1.0) for fi, ai, phi in zip(f, a, ph)]
    else:
        kw = dict(height=H, period=T)
        parts = [(T, 0.5 * H, 0.0)]

    def linear_theory(t):
        out = 0.0
        for period, amp, psi in parts:
            x_amp = amp / piston_transfer(period, D)
            out += amp * math.cos(2 * math.pi * t / period + psi - wavenumber(period, D) * x_g)
            out += x_amp * piston_near_field(period, D, x_g) * math.sin(
                2 * math.pi * t / period + psi)
        return out

    p = PistonPaddle(depth=D, gauge_distance=x_g, ramp_time=0.0, **kw)
    ts, xs, _ = run(p, linear_theory, 3.0)
    assert np.max(np.abs(xs - [p.target_displacement(t) for t in ts])) < 1e-12
    # the former reference (the progressive wave at the face) reads the same water as a
    # reflected wave and moves the paddle off its target
    q = PistonPaddle(depth=D, ramp_time=0.0, **kw)
    ts, xs, _ = run(q, linear_theory, 3.0)
    assert np.max(np.abs(xs - [q.target_displacement(t) for t in ts])) > 2e-3
    state = p.to_dict()
    assert state["gauge_distance"] == x_g and PistonPaddle.from_dict(state) == p
    with pytest.raises(ValueError, match="gauge_distance"):
        PistonPaddle(depth=D, gauge_distance=-1.0, **kw)
