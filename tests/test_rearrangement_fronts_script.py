"""validation/rearrangement_fronts.py: its per-run figures on synthetic still-flume records whose
answers are known, and its argument check."""
import numpy as np
import pytest


@pytest.fixture(scope="module")
def script(validation_script):
    return validation_script("rearrangement_fronts")


def test_front_metrics_on_a_known_record(script):
    t = np.arange(0.0, 8.94, 0.02)
    x = script.GAUGES
    omega = 2 * np.pi / script.PERIOD
    # 2 mm at T everywhere, a 3 mm bump at the ends at t = 1.2 s only, a level falling 1 mm/s
    amplitude = np.where(x < 4.2, 2e-3, 1e-3)
    eta = amplitude[:, None] * np.cos(omega * t[None, :] - 3.0 * x[:, None])
    ends = (x < x.min() + 1.0) | (x > x.max() - 1.0)
    i = int(np.argmin(np.abs(t - 1.2)))
    expected_end = 1e3 * np.abs(eta[ends, i] + 3e-3).max()
    eta[ends, i] += 3e-3
    level = -1e-3 * t
    m = script.front_metrics(t, x, eta, level)
    near = (x >= 0.5 - 1e-9) & (x <= 4.1 + 1e-9)
    assert m["amplitude_at_omega_mm"] == pytest.approx(1e3 * amplitude.mean(), rel=1e-3)
    assert m["amplitude_at_omega_0.5_4.1_mm"] == pytest.approx(2.0, rel=1e-3)
    assert near.sum() == 19
    assert m["level_change_mm"] == pytest.approx(-1e3 * 1e-3 * t[-1])
    assert m["largest_end_elevation_at_1.2s_mm"] == pytest.approx(expected_end, rel=1e-6)
    assert expected_end > 3.0
    # rms of a cosine over whole-ish periods: amplitude / sqrt(2), mean over the gauges
    assert m["rms_elevation_mm"] == pytest.approx(1e3 * amplitude.mean() / np.sqrt(2), rel=0.02)


def test_the_end_wall_lies_on_the_lattice(script):
    for dx in (0.025, 0.02, 0.015, 0.012):
        cells = script.flume_length(dx) / dx
        assert cells == pytest.approx(round(cells), abs=1e-9)
        assert abs(script.flume_length(dx) - script.LENGTH) <= dx / 2


def test_too_short_a_run_is_refused(script, capsys):
    with pytest.raises(SystemExit):
        script.main(["--end-time", "3.0"])
    assert "--end-time: 3 s leaves no two periods after 1 s" in capsys.readouterr().err
