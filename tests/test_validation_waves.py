"""Metrics and scenes of the wave-generation validation scripts (no SPH run here)."""
import numpy as np
import pytest

from sphflume.validation.waves import (bound_and_free, clean_window, coupling_flume,
                                       harmonic_amplitudes, harmonic_flume, modulation,
                                       second_harmonic_wavenumbers)
from sphflume.waves.linear import group_velocity

T, D = 1.3, 0.326


def test_harmonic_amplitudes_of_a_two_harmonic_record():
    t = 5.0 + np.arange(130) / 50.0  # two periods
    w = 2 * np.pi / T
    eta = 0.004 + 0.05 * np.cos(w * t + 0.3) + 0.012 * np.cos(2 * w * t - 1.1)
    z = harmonic_amplitudes(t, np.vstack([eta, 2 * eta]), [1 / T, 2 / T])
    assert z.shape == (2, 2)
    assert z[0] == pytest.approx([0.05 * np.exp(0.3j), 0.012 * np.exp(-1.1j)], abs=1e-12)
    assert z[1] == pytest.approx(2 * z[0], abs=1e-12)


def test_bound_and_free_separation_and_modulation():
    k_b, k_f = second_harmonic_wavenumbers(T, D)
    assert k_b == pytest.approx(6.2112, abs=1e-3) and k_f == pytest.approx(9.563, abs=2e-3)
    x = np.linspace(0.5, 2.0, 16)
    bound, free = 0.015 * np.exp(0.2j), 0.002 * np.exp(2.0j)
    z2 = bound * np.exp(-1j * k_b * x) + free * np.exp(-1j * k_f * x)
    b, f = bound_and_free(x, z2, k_b, k_f)
    assert b == pytest.approx(bound, abs=1e-12) and f == pytest.approx(free, abs=1e-12)
    # the beat of the two: |z2| swings between 0.013 and 0.017 over a beat length 2 pi/(kf-kb)
    x_long = np.linspace(0.0, 2 * np.pi / (k_f - k_b), 400)
    amp = np.abs(bound * np.exp(-1j * k_b * x_long) + free * np.exp(-1j * k_f * x_long))
    assert modulation(amp) == pytest.approx(0.004 / 0.015, rel=0.02)


def test_clean_window_and_flume_lengths(tmp_path):
    cg1, cg2 = group_velocity(T, D), group_velocity(T * 2 / 3, D)
    t0, t1, t_refl = clean_window([T, T * 2 / 3], D, 1.0, 4.0, 2.6, duration=2.6)
    assert t0 == pytest.approx(2.6 + 1.0 / cg2 + T / 4) and t1 == pytest.approx(t0 + 2.6)
    assert t_refl == pytest.approx(1.3 + 7.0 / cg1)
    record = tmp_path / "r.csv"
    t = np.arange(260) / 50.0
    record.write_text("time,elevation\n" + "".join(
        f"{a!r},{0.04 * float(np.cos(2 * np.pi * a / T))!r}\n" for a in t.tolist()))
    scene = coupling_flume(record, [T, T * 2 / 3], 1.0, t1, 0.03, warn=False)
    length = scene.walls[0].vertices[1][0]
    # just long enough: the reflection comes back to x_c after the end of the window
    assert clean_window([T, T * 2 / 3], D, 1.0, length, 2.6, duration=2.6)[2] >= t1
    assert clean_window([T, T * 2 / 3], D, 1.0, length - 0.06, 2.6, duration=2.6)[2] < t1
    assert scene.paddle.wave.type == "series" and [g.x for g in scene.gauges] == [1.0]
    flume = harmonic_flume(0.12, T, D, 0.03, 2, np.linspace(0.5, 2.0, 16), 8.0, ramp_time=T,
                           warn=False)
    assert flume.paddle.wave.order == 2 and flume.paddle.wave.ramp_time == T
    assert clean_window([T], D, 2.0, flume.walls[0].vertices[1][0], T)[2] >= 8.0


def test_reflection_margin_lengthens_the_flume_by_the_reflected_fronts_lead(tmp_path):
    from sphflume.validation.waves import reflection_margin
    assert reflection_margin(2.6, 1.3, 3.0) == pytest.approx(1.3 + 3.9)
    assert reflection_margin(1.3, 1.3, 0.0) == pytest.approx(0.65)
    record = tmp_path / "r.csv"
    t = np.arange(260) / 50.0
    record.write_text("time,elevation\n" + "".join(
        f"{a!r},{0.04 * float(np.cos(2 * np.pi * a / T))!r}\n" for a in t.tolist()))
    margin = reflection_margin(2.6, T)
    plain = coupling_flume(record, [T], 1.0, 6.0, 0.03, warn=False)
    longer = coupling_flume(record, [T], 1.0, 6.0, 0.03, margin_time=margin, warn=False)
    # the reflection is back at x_c a margin later: the flume longer by c_g * margin / 2
    t_plain = clean_window([T], D, 1.0, plain.walls[0].vertices[1][0], 2.6)[2]
    t_longer = clean_window([T], D, 1.0, longer.walls[0].vertices[1][0], 2.6)[2]
    assert t_plain >= 6.0 and t_longer >= 6.0 + margin
    assert t_longer - t_plain == pytest.approx(margin, abs=2 * 0.03 / group_velocity(T, D))
    flume = harmonic_flume(0.12, T, D, 0.03, 1, [0.5, 2.0], 8.0, ramp_time=T,
                           margin_time=reflection_margin(T, T), warn=False)
    assert clean_window([T], D, 2.0, flume.walls[0].vertices[1][0], T)[2] >= 8.0 + 4.55


def test_harmonic_flume_with_a_sponge_ends_a_zone_after_the_gauges_whatever_the_run():
    from sphflume.waves.dispersion import wavenumber
    wave_length = 2 * np.pi / float(wavenumber(T, D))
    gauges = np.linspace(0.5, 2.0, 16)
    short, long_ = (harmonic_flume(0.12, T, D, 0.03, 2, gauges, t_end, ramp_time=T,
                                   sponge_wavelengths=1.0, warn=False) for t_end in (8.0, 20.0))
    for flume in (short, long_):
        (zone,) = flume.sponges
        length = flume.walls[0].vertices[1][0]
        assert zone.x_end == pytest.approx(length)
        assert zone.length == pytest.approx(wave_length, abs=0.015 + 1e-9)
        assert zone.x_start - gauges.max() == pytest.approx(0.25 * wave_length, abs=0.03)
    # the end wall's reflection no longer sizes the flume
    assert short.walls[0].vertices[1][0] == long_.walls[0].vertices[1][0]


def test_progressive_amplitude_at_recovers_the_wave_at_the_cluster_centre():
    from sphflume.validation.waves import progressive_amplitude_at
    from sphflume.waves.dispersion import wavenumber
    k = float(wavenumber(T * 2 / 3, D))
    x = 1.0 + np.array([-0.1, -0.05, 0.0, 0.05, 0.1])
    amplitude = 0.025 * np.exp(-2.1j)
    z = amplitude * np.exp(-1j * k * (x - 1.0))
    assert progressive_amplitude_at(x, z, k, 1.0) == pytest.approx(amplitude, abs=1e-15)
    # a wave fitted at another point: its phase moves by k times the distance
    assert progressive_amplitude_at(x, z, k, 1.2) == pytest.approx(
        amplitude * np.exp(-1j * k * 0.2), abs=1e-15)
    # independent noise on each gauge: the fit's error is the mean of the five, 1/sqrt(5) of
    # one gauge's (2,000 draws of 1 mm rms noise)
    rng = np.random.default_rng(3)
    noise = 1e-3 * (rng.standard_normal((2000, 5)) + 1j * rng.standard_normal((2000, 5)))
    errors = [abs(progressive_amplitude_at(x, z + n, k, 1.0) - amplitude) for n in noise]
    single = np.abs(noise[:, 2])
    assert np.sqrt(np.mean(np.square(errors))) == pytest.approx(
        np.sqrt(np.mean(single ** 2)) / np.sqrt(5), rel=0.05)


def test_wavelength_band_takes_the_gauges_one_to_two_wavelengths_out():
    # the regular-wave check's band: 1-2 L from the paddle, L = 2.0232 m at T = 1.3 s, h = 0.326 m
    from sphflume.validation.waves import wavelength_band
    from sphflume.waves.dispersion import wavenumber
    L = 2 * np.pi / wavenumber(1.3, 0.326)
    assert L == pytest.approx(2.0232, abs=1e-4)
    x = np.round(np.arange(0.5, 4.1 + 1e-9, 0.1), 6)
    band = wavelength_band(x, L)
    assert x[band].min() == pytest.approx(2.1) and x[band].max() == pytest.approx(4.0)
    assert band.sum() == 20
    # the ends count: a gauge exactly at 1 L and 2 L is inside
    assert wavelength_band([L, 2 * L, 0.99 * L, 2.01 * L], L).tolist() == [True, True, False, False]


def test_beat_modulation_of_the_fit_resists_gauge_scatter():
    from sphflume.validation.waves import beat_modulation

    k_b, k_f = second_harmonic_wavenumbers(T, D)
    bound, free = 0.013 * np.exp(0.4j), 0.0005 * np.exp(-1.0j)
    # over a whole beat the measured swing and the fitted one agree
    x_long = np.linspace(0.0, 2 * np.pi / (k_f - k_b), 400)
    amp = np.abs(bound * np.exp(-1j * k_b * x_long) + free * np.exp(-1j * k_f * x_long))
    assert beat_modulation(bound, free) == pytest.approx(modulation(amp), rel=0.01)
    assert beat_modulation(free, bound) == beat_modulation(bound, free)
    assert beat_modulation(0.0, 0.0) == 0.0
    # on the 16 gauges, +-1 mm of scatter triples the measured swing; the fit keeps its free
    # wave within 0.5 mm, so its beat stays near the true 0.077
    x = np.linspace(0.5, 2.0, 16)
    rng = np.random.default_rng(3)
    z2 = (bound * np.exp(-1j * k_b * x) + free * np.exp(-1j * k_f * x)
          + 0.001 * np.exp(2j * np.pi * rng.random(x.size)))
    b, f = bound_and_free(x, z2, k_b, k_f)
    assert modulation(np.abs(z2)) > 2.0 * beat_modulation(bound, free)
    assert abs(beat_modulation(b, f) - beat_modulation(bound, free)) < 0.08


def test_margin_argument_refuses_a_negative_margin(capsys):
    import argparse

    from sphflume.validation.waves import add_margin_argument
    ap = argparse.ArgumentParser()
    add_margin_argument(ap)
    assert ap.parse_args([]).margin_periods == 3.0
    assert ap.parse_args(["--margin-periods", "0"]).margin_periods == 0.0
    with pytest.raises(SystemExit):
        ap.parse_args(["--margin-periods", "-1"])
    assert "--margin-periods" in capsys.readouterr().err
