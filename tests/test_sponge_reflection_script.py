"""validation/sponge_reflection.py and its helpers (validation.sponge): the flume's layout,
the reflection measure on a synthetic partial standing wave whose answer is known, and the
script's argument checks."""
import numpy as np
import pytest

from sphflume.validation.sponge import DEPTH, PERIOD, layout, reflection_metrics
from sphflume.waves.dispersion import wavenumber


@pytest.fixture(scope="module")
def script(validation_script):
    return validation_script("sponge_reflection")


def test_layout_puts_the_gauges_before_the_zone_and_the_walls_on_the_lattice():
    k = float(wavenumber(PERIOD, DEPTH))
    wave_length = 2 * np.pi / k
    for dx, zone in ((0.04, 1.0), (0.02, 0.5), (0.015, 2.0)):
        gauges, x_start, length = layout(dx, zone)
        assert gauges[0] == pytest.approx(0.5 * wave_length, abs=1e-6)
        assert gauges[-1] <= 1.5 * wave_length + 1e-9 and np.allclose(np.diff(gauges), 0.2)
        assert x_start - gauges[-1] == pytest.approx(0.25 * wave_length, abs=dx / 2 + 1e-9)
        assert length - x_start == pytest.approx(zone * wave_length, abs=dx / 2 + 1e-9)
        for x in (x_start, length):
            assert x / dx == pytest.approx(round(x / dx), abs=1e-9)


def test_reflection_metrics_recover_a_known_partial_standing_wave():
    k = float(wavenumber(PERIOD, DEPTH))
    omega = 2 * np.pi / PERIOD
    gauges, _, _ = layout(0.04, 1.0)
    t = np.arange(0.0, 24.0, 0.01)
    a_i, a_r = 0.035, 0.0042  # Kr = 0.12
    eta = (a_i * np.cos(omega * t[None, :] - k * gauges[:, None])
           + a_r * np.cos(omega * t[None, :] + k * gauges[:, None] + 0.7))
    m = reflection_metrics(t, gauges, eta, (14.0, 24.0), 0.08)
    assert m["incident_height_m"] == pytest.approx(2 * a_i, rel=1e-3)
    assert m["reflected_height_m"] == pytest.approx(2 * a_r, rel=1e-2)
    assert m["reflection_coefficient"] == pytest.approx(0.12, rel=1e-2)
    assert m["incident_over_target"] == pytest.approx(2 * a_i / 0.08, rel=1e-3)


@pytest.mark.parametrize("argv, message", [
    (["--window", "20", "30"], "--window: [20.0, 30.0] must lie inside [0, --end-time = 24]"),
    (["--strengths", "-1"], "--strengths must be >= 0 and --zone-lengths > 0"),
    (["--zone-lengths", "0"], "--strengths must be >= 0 and --zone-lengths > 0"),
])
def test_bad_arguments_are_refused(script, capsys, argv, message):
    with pytest.raises(SystemExit):
        script.main(argv)
    assert message in capsys.readouterr().err
