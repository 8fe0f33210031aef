"""Coupling from an elevation series: periodogram, significant components, paddle signal."""
import math

import numpy as np
import pytest
import xarray as xr

from sphflume.waves import linear
from sphflume.waves.coupling import (calibrate_components, decompose, paddle_phase, periodogram,
                                     piston_displacement_amplitude, read_elevation_series,
                                     section_amplitudes, significant_components, uniform_series)
from sphflume.waves.dispersion import wavenumber
from sphflume.waves.paddle import PistonPaddle

D = 0.326
#: bichromatic target: periods 1.3 s and 1.3 * 2/3 s share the period 2.6 s
PERIODS = np.array([1.3, 1.3 * 2.0 / 3.0])
AMPLITUDES = np.array([0.03, 0.02])
PHASES = np.array([0.7, -2.1])


def bichromatic(t):
    t = np.asarray(t, dtype=float)
    return sum(a * np.cos(2 * np.pi * t / T + ph) for a, T, ph in zip(AMPLITUDES, PERIODS, PHASES))


def wrap(angle):
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def test_decomposition_recovers_a_bichromatic_series():
    rng = np.random.default_rng(8)
    t = 3.0 + np.arange(4 * 130) / 50.0  # 10.4 s = 4 common periods at 50 Hz, starting at 3 s
    eta = 0.005 + bichromatic(t) + rng.normal(0.0, 1e-3, t.size)  # mean offset and noise
    parts = decompose(t, eta, energy_fraction=0.99)
    assert parts.frequency.size == 2  # the noise (0.15 % of the energy) is left out
    assert np.allclose(parts.frequency, 1.0 / PERIODS, rtol=1e-12)
    assert np.all(np.abs(parts.amplitude / AMPLITUDES - 1.0) < 0.01)
    assert np.all(np.abs(wrap(parts.phase - PHASES)) < 0.01)  # rad, phases on the record clock
    assert parts.mean == pytest.approx(0.005, abs=2e-4)
    assert parts.duration == pytest.approx(10.4) and parts.time_step == pytest.approx(0.02)
    # the reconstruction reproduces the record (minus the noise) at other times too
    t_later = np.linspace(40.0, 45.0, 301)
    assert np.max(np.abs(parts.elevation(t_later) - bichromatic(t_later))) < 0.01 * 0.05


def test_energy_threshold():
    t = np.arange(520) / 50.0
    eta = bichromatic(t)
    freq, amp, mean, dt = periodogram(t, eta)
    assert dt == pytest.approx(0.02) and abs(mean) < 1e-12
    # the larger line holds 0.03^2 / (0.03^2 + 0.02^2) = 69.2 % of the energy
    keep, kept, n_band = significant_components(freq, amp, energy_fraction=0.6)
    assert keep.size == 1 and freq[keep[0]] == pytest.approx(1 / 1.3)
    assert kept == pytest.approx(0.9 / 1.3, rel=1e-9) and n_band == freq.size
    keep, kept, _ = significant_components(freq, amp, energy_fraction=0.7)
    assert keep.size == 2 and kept == pytest.approx(1.0, rel=1e-9)
    # a band that leaves out the higher component
    keep, _, n_band = significant_components(freq, amp, 0.999, max_frequency=1.0)
    assert keep.size == 1 and n_band < freq.size
    with pytest.raises(ValueError, match="no energy"):
        significant_components(freq, amp, 0.99, min_frequency=5.0, max_frequency=6.0)
    with pytest.raises(ValueError, match="energy_fraction"):
        significant_components(freq, amp, 0.0)


def test_reconstruction_error_bound_with_leakage():
    # periods off the analysis bins: energy leaks into many bins; the kept components still
    # reproduce the record within sqrt(1 - fraction) of its rms (Parseval)
    t = np.arange(700) / 50.0
    eta = 0.03 * np.cos(2 * np.pi * t / 1.23 + 0.4) + 0.01 * np.cos(2 * np.pi * t / 0.71)
    for fraction in (0.9, 0.99, 0.999):
        parts = decompose(t, eta, energy_fraction=fraction)
        residual = eta - parts.mean - parts.elevation(t)
        band_rms = np.sqrt(np.mean((eta - eta.mean()) ** 2))
        assert np.sqrt(np.mean(residual**2)) <= math.sqrt(1 - fraction) * band_rms * 1.02
        assert parts.energy_kept >= fraction


def test_uniform_resampling_and_window():
    t = np.arange(600) / 50.0 + np.tile([0.0, 3e-5], 300)  # jitter like sphflume's output
    tu, eu = uniform_series(t, bichromatic(t))
    assert tu.size == t.size and tu[0] == t[0] and tu[-1] == pytest.approx(t[-1], abs=1e-12)
    assert np.allclose(np.diff(tu), (t[-1] - t[0]) / (t.size - 1), rtol=1e-9, atol=0)
    assert np.max(np.abs(eu - bichromatic(tu))) < 2e-4
    parts = decompose(t, bichromatic(t), window=(1.0, 11.4))
    assert np.all(np.abs(parts.amplitude / AMPLITUDES - 1) < 0.01)
    assert np.all(np.abs(wrap(parts.phase - PHASES)) < 0.02)
    with pytest.raises(ValueError, match="increase"):
        uniform_series(t[::-1], bichromatic(t))


def test_read_csv_and_netcdf(tmp_path):
    t = np.arange(260) / 25.0
    eta = bichromatic(t)
    csv = tmp_path / "target.csv"
    csv.write_text("# gauge at the coupling section\ntime, elevation\n"
                   + "".join(f"{float(a)!r}, {float(b)!r}\n" for a, b in zip(t, eta)))
    tc, ec = read_elevation_series(csv)
    assert np.array_equal(tc, t) and np.array_equal(ec, eta)
    nc = tmp_path / "forces.nc"
    ds = xr.Dataset({"gauge_elevation": (("gauge", "time"), np.vstack([eta, 2 * eta]))},
                    coords={"time": t, "gauge": ["g0", "g1"]})
    ds.to_netcdf(nc)
    tn, en = read_elevation_series(nc, variable="gauge_elevation", gauge="g1")
    assert np.array_equal(tn, t) and np.allclose(en, 2 * eta)
    # several gauges from one read, in the order asked
    tn, en = read_elevation_series(nc, variable="gauge_elevation", gauge=["g1", "g0"])
    assert np.array_equal(tn, t) and en.shape == (2, t.size)
    assert np.allclose(en, [2 * eta, eta])
    with pytest.raises(ValueError, match="got 'g2'"):
        read_elevation_series(nc, variable="gauge_elevation", gauge=["g0", "g2"])
    with pytest.raises(ValueError, match="gauge dimension"):
        read_elevation_series(nc, variable="gauge_elevation")
    with pytest.raises(ValueError, match="no variable"):
        read_elevation_series(nc, variable="eta")
    with pytest.raises(ValueError, match="missing column"):
        read_elevation_series(csv, variable="eta")


def test_paddle_phase_and_stroke():
    T = 1.3
    k = wavenumber(T, D)
    L = 2 * np.pi / k
    # one wavelength of propagation is a full turn; the stroke follows the transfer function
    assert paddle_phase(0.3, k, x_coupling=L + 0.5, x0=0.5) == pytest.approx(0.3 + 2 * np.pi)
    assert piston_displacement_amplitude(0.06, 1 / T, D) == pytest.approx(
        0.5 * linear.stroke_for_height(0.12, T, D), rel=1e-12)


@pytest.mark.parametrize("x_coupling", [0.1, 2.5])
def test_paddle_motion_reproduces_the_target_at_the_coupling_section(x_coupling):
    # target at x_c -> paddle motion; then, independently, the paddle motion sampled and
    # analysed like a record, each of its components propagated forward to x_c by linear
    # theory (height_for_stroke, elevation) must give the target back
    x0 = 0.1
    paddle = PistonPaddle(component_frequency=1 / PERIODS, component_amplitude=AMPLITUDES,
                          component_phase=PHASES, x_coupling=x_coupling, depth=D, x0=x0,
                          absorption=False)
    assert paddle.reference_period == pytest.approx(1.3)
    assert paddle.ramp_time == pytest.approx(2.6) and paddle.drift_time == pytest.approx(2.6)
    t = 6.0 + np.arange(4 * 260) / 100.0  # after the ramp, 4 common periods
    motion = np.array([paddle.target_displacement(ti) for ti in t])
    freq, amp, _, _ = periodogram(t, motion)
    top = np.sort(np.argsort(-np.abs(amp))[:2])
    predicted = np.zeros_like(t)
    for f, a in zip(freq[top], amp[top]):
        stroke = 2 * abs(a)
        psi = np.angle(a) + np.pi / 2  # X cos(w t + arg A) = X sin(w t + arg A + pi/2)
        height = linear.height_for_stroke(stroke, 1 / f, D)
        predicted += linear.elevation(x_coupling - x0, t, height, 1 / f, D, phase=psi)
    target = bichromatic(t)
    assert np.max(np.abs(predicted - target)) < 0.01 * np.max(np.abs(target))
    # and the paddle's own elevation reference is the target propagated back to the paddle
    eta_paddle = np.array([paddle.target_elevation(ti) for ti in t])
    back = sum(a * np.cos(2 * np.pi * t / T_ + ph + wavenumber(T_, D) * (x_coupling - x0))
               for a, T_, ph in zip(AMPLITUDES, PERIODS, PHASES))
    assert np.max(np.abs(eta_paddle - back)) < 1e-12


def test_series_paddle_velocity_checkpoint_and_guards():
    kw = dict(component_frequency=1 / PERIODS, component_amplitude=AMPLITUDES,
              component_phase=PHASES, x_coupling=1.0, depth=D)
    p = PistonPaddle(**kw)
    for tt in (0.5, 2.0, 7.3):
        eps = 1e-6
        fd = (p.target_displacement(tt + eps) - p.target_displacement(tt - eps)) / (2 * eps)
        assert p.target_velocity(tt) == pytest.approx(fd, rel=1e-6, abs=1e-9)
    assert p.max_displacement == pytest.approx(
        float(np.sum(piston_displacement_amplitude(AMPLITUDES, 1 / PERIODS, D))), rel=1e-12)
    # transfer-function gain at the peak component
    q = PistonPaddle(**kw, absorption_gain="transfer_function")
    assert q.gain == pytest.approx(2 * np.pi / 1.3 / linear.piston_transfer(1.3, D), rel=1e-12)
    p.update(0.0, 1e-3, 0.002)
    state = p.to_dict()
    import json
    r = PistonPaddle.from_dict(json.loads(json.dumps(state)))  # checkpoint meta is JSON
    assert r == p and r.position == p.position
    with pytest.raises(ValueError, match="no height or period"):
        PistonPaddle(**kw, height=0.1)
    with pytest.raises(ValueError, match="equal length"):
        PistonPaddle(depth=D, component_frequency=[0.5, 0.6], component_amplitude=[0.01],
                     component_phase=[0.0])


def test_calibration_divides_out_what_the_flume_does_to_each_component():
    # a "flume" that damps and delays each component by its own factor: after one pass the
    # corrected drive gives the target exactly (the flume is linear per component)
    t_rec = np.arange(260) / 50.0
    periods = (1.3, 1.3 * 2 / 3)
    wanted = decompose(t_rec, 0.04 * np.cos(2 * np.pi * t_rec / periods[0] + 0.7)
                       + 0.025 * np.cos(2 * np.pi * t_rec / periods[1] - 2.1))
    response = np.array([0.85 * np.exp(-0.3j), 0.7 * np.exp(0.2j)])

    def flume(drive, t):
        z = drive.amplitude * np.exp(1j * drive.phase) * response
        return np.real(np.exp(2j * np.pi * np.multiply.outer(t, drive.frequency)) @ z) + 0.003

    t = np.arange(2.0, 9.0, 0.001)
    first = calibrate_components(wanted, t, flume(wanted, t), window=(4.0, 8.0))
    assert first.amplitude == pytest.approx(wanted.amplitude / np.abs(response), rel=1e-9)
    assert first.phase == pytest.approx(wanted.phase - np.angle(response), abs=1e-9)
    assert np.max(np.abs(flume(first, t) - 0.003 - wanted.elevation(t))) < 1e-9
    # a second pass from the corrected drive changes nothing
    again = calibrate_components(first, t, flume(first, t), target=wanted)
    assert again.amplitude == pytest.approx(first.amplitude, rel=1e-9)
    with pytest.raises(ValueError, match="same frequencies"):
        calibrate_components(wanted, t, flume(wanted, t),
                             target=decompose(t_rec, np.cos(2 * np.pi * t_rec)))


def progressive_records(t, x, z_at_section, x_section):
    """Records eta(x_j, t) of waves travelling +x with complex amplitudes z_at_section at
    x_section (the bichromatic PERIODS, linear dispersion in D)."""
    k = np.array([wavenumber(T, D) for T in PERIODS])
    z = np.asarray(z_at_section)[None, :] * np.exp(-1j * np.outer(np.asarray(x) - x_section, k))
    return np.real(z @ np.exp(2j * np.pi * np.outer(1.0 / PERIODS, t)))


def test_section_amplitudes_carries_a_gauge_cluster_to_the_section():
    t = np.arange(0.0, 5.2, 0.01)  # two common periods
    z0 = AMPLITUDES * np.exp(1j * PHASES)
    x = 1.0 + np.array([-0.1, -0.05, 0.0, 0.05, 0.1])
    eta = progressive_records(t, x, z0, 1.0)
    z = section_amplitudes(t, eta, 1.0 / PERIODS, gauge_x=x, x_section=1.0, depth=D)
    assert np.allclose(z, z0, rtol=1e-9, atol=1e-12)
    # the same cluster read at another section: each component's phase moves by -k dx
    k = np.array([wavenumber(T, D) for T in PERIODS])
    z_far = section_amplitudes(t, eta, 1.0 / PERIODS, gauge_x=x, x_section=1.2, depth=D)
    assert np.allclose(z_far, z0 * np.exp(-0.2j * k), rtol=1e-9, atol=1e-12)
    # one gauge with no position: its own amplitudes; a window selects the samples
    z_one = section_amplitudes(t, eta[2], 1.0 / PERIODS, window=(0.0, 2.6))
    assert np.allclose(z_one, z0, rtol=1e-9, atol=1e-12)
    # independent noise on five gauges: the cluster's error is below one gauge's on average
    rng = np.random.default_rng(3)
    err_one, err_cluster = [], []
    for _ in range(40):
        noisy = eta + rng.normal(0.0, 0.004, eta.shape)
        err_one.append(np.abs(section_amplitudes(t, noisy[2], 1.0 / PERIODS) - z0))
        err_cluster.append(np.abs(section_amplitudes(t, noisy, 1.0 / PERIODS, gauge_x=x,
                                                     x_section=1.0, depth=D) - z0))
    ratio = np.sqrt(np.mean(np.square(err_cluster)) / np.mean(np.square(err_one)))
    assert 0.3 < ratio < 0.6  # sqrt(1/5) = 0.45 for independent noise
    with pytest.raises(ValueError, match="gauge positions"):
        section_amplitudes(t, eta, 1.0 / PERIODS)
    with pytest.raises(ValueError, match="section x_section and the depth"):
        section_amplitudes(t, eta, 1.0 / PERIODS, gauge_x=x)
    with pytest.raises(ValueError, match="4 gauge positions for 5 records"):
        section_amplitudes(t, eta, 1.0 / PERIODS, gauge_x=x[:4], x_section=1.0, depth=D)


def test_scene_calibrate_command_fits_a_gauge_cluster(tmp_path, capsys):
    from sphflume.cli import main
    from sphflume.scene import load_scene, write_scene
    from sphflume.validation.waves import coupling_flume

    record = tmp_path / "target.csv"
    t_rec = np.arange(260) / 50.0
    record.write_text("time,elevation\n" + "".join(
        f"{a!r},{b!r}\n" for a, b in zip(t_rec.tolist(), bichromatic(t_rec).tolist())))
    cluster = [0.9, 0.95, 1.05, 1.1]
    scene = coupling_flume(record, PERIODS, 1.0, 7.0, 0.05, depth=D, extra_gauges=cluster,
                           warn=False)
    scene_path = write_scene(scene, tmp_path / "scene.yaml")
    names = [g.name for g in scene.gauges]
    xs = np.array([g.x for g in scene.gauges])
    assert np.allclose(xs, [0.9, 0.95, 1.0, 1.05, 1.1])
    # the "run": each component damped and delayed at x_c, travelling +x through the cluster
    response = np.array([0.8 * np.exp(-0.2j), 0.6 * np.exp(0.1j)])
    c = scene.paddle.wave.components
    z = np.array(c.amplitude) * np.exp(1j * np.array(c.phase))
    t = np.arange(0.0, 7.0, 0.001)
    eta = progressive_records(t, xs, z * response, 1.0)
    forces = tmp_path / "forces.nc"
    xr.Dataset({"gauge_elevation": (("gauge", "time"), eta)},
               coords={"time": t, "gauge": names}).to_netcdf(forces)
    out = tmp_path / "calibrated.yaml"
    argv = ["scene", "calibrate", str(scene_path), str(forces), "--gauge", *names,
            "--window", "4", "6.6", "-o", str(out)]
    assert main(argv) == 0
    assert "5 gauges at x = 0.9-1.1 m" in capsys.readouterr().out
    new = load_scene(out, warn=False).paddle.wave.components
    z_new = np.array(new.amplitude) * np.exp(1j * np.array(new.phase))
    assert np.allclose(z_new, z / response, rtol=1e-9, atol=1e-12)
    # one gauge off the section (1.1 m): its phase is carried back to x_c, same drive
    one = ["scene", "calibrate", str(scene_path), str(forces), "--gauge", names[-1],
           "--window", "4", "6.6", "-o", str(tmp_path / "one.yaml")]
    assert main(one) == 0
    new = load_scene(tmp_path / "one.yaml", warn=False).paddle.wave.components
    assert np.allclose(np.array(new.amplitude) * np.exp(1j * np.array(new.phase)), z / response,
                       rtol=1e-9, atol=1e-12)
    capsys.readouterr()
    assert main(argv[:4] + ["--gauge", names[0], names[0]] + argv[9:]) == 2
    assert "named twice" in capsys.readouterr().err
    # --near selects the gauges by their distance from x_coupling: the same five
    near = ["scene", "calibrate", str(scene_path), str(forces), "--near", "0.1",
            "--window", "4", "6.6", "-o", str(tmp_path / "near.yaml")]
    assert main(near) == 0
    assert "5 gauges at x = 0.9-1.1 m" in capsys.readouterr().out
    assert load_scene(tmp_path / "near.yaml", warn=False).paddle.wave.components == \
        load_scene(out, warn=False).paddle.wave.components
    near[5] = "0.01"  # only the gauge at x_c: the drive of its own amplitudes
    assert main(near) == 0
    assert "1 gauge at x = 1 m" in capsys.readouterr().out
    assert main(near[:4] + ["--near", "-1"] + near[6:]) == 2
    assert "must be >= 0" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # --gauge and --near exclude each other
        main(argv[:-2] + ["--near", "0.1", "-o", str(out)])


def test_scene_calibrate_command_writes_the_corrected_components(tmp_path, capsys):
    from sphflume.cli import main
    from sphflume.scene import load_scene, write_scene
    from sphflume.validation.waves import coupling_flume

    record = tmp_path / "target.csv"
    t_rec = np.arange(260) / 50.0
    record.write_text("time,elevation\n" + "".join(
        f"{a!r},{b!r}\n" for a, b in zip(t_rec.tolist(), bichromatic(t_rec).tolist())))
    scene = coupling_flume(record, PERIODS, 1.0, 7.0, 0.05, depth=D, warn=False)
    scene_path = write_scene(scene, tmp_path / "scene.yaml")
    # the "run": each component damped and delayed by its own factor at the gauge g0
    response = np.array([0.8 * np.exp(-0.2j), 0.6 * np.exp(0.1j)])
    c = scene.paddle.wave.components
    z = np.array(c.amplitude) * np.exp(1j * np.array(c.phase))
    t = np.arange(0.0, 7.0, 0.001)
    eta = np.real(np.exp(2j * np.pi * np.multiply.outer(t, c.frequency)) @ (z * response))
    forces = tmp_path / "forces.nc"
    xr.Dataset({"gauge_elevation": (("gauge", "time"), eta[None, :])},
               coords={"time": t, "gauge": ["g0"]}).to_netcdf(forces)
    out = tmp_path / "calibrated.yaml"
    argv = ["scene", "calibrate", str(scene_path), str(forces), "--gauge", "g0",
            "--window", "4", "6.6", "-o", str(out)]
    assert main(argv) == 0
    new = load_scene(out, warn=False).paddle.wave.components
    z_new = np.array(new.amplitude) * np.exp(1j * np.array(new.phase))
    assert np.allclose(z_new, z / response, rtol=1e-9, atol=1e-12)
    assert "1.250x" in capsys.readouterr().out  # the 1.3 s component: 1 / 0.8
    # input errors name the field and what is allowed
    assert main(argv[:4] + ["--gauge", "nope"] + argv[6:]) == 2
    assert "'nope' is not a gauge" in capsys.readouterr().err
    assert main(argv[:6] + ["--window", "6", "4"] + argv[9:]) == 2
    assert "not after start" in capsys.readouterr().err
    # a target with other components (here one instead of two) is refused by name
    mono = tmp_path / "mono.csv"
    mono.write_text("time,elevation\n" + "".join(
        f"{a!r},{float(0.03 * np.cos(2 * np.pi * a / 1.3))!r}\n" for a in t_rec.tolist()))
    other = write_scene(coupling_flume(mono, PERIODS[:1], 1.0, 7.0, 0.05, depth=D, warn=False),
                        tmp_path / "mono.yaml")
    assert main(argv + ["--target", str(other)]) == 2
    assert "frequency differs" in capsys.readouterr().err
