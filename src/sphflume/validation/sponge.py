"""The sponge check's flume and measure (validation/sponge_reflection.py, tests/test_sponge.py):
a flat flume whose gauges lie before a damping zone at its end, and the zone's reflection
coefficient from them."""
from __future__ import annotations

import numpy as np

from sphflume.waves.dispersion import wavenumber
from sphflume.waves.reflection import separate

DEPTH, PERIOD = 0.326, 1.3


def layout(dx: float, zone_wavelengths: float, period: float = PERIOD, depth: float = DEPTH):
    """(gauge x, zone start, flume length), m: gauges every 0.2 m over 0.5-1.5 wavelengths, the
    zone a quarter wavelength after the last one (on a multiple of dx), the flume's end (also
    a multiple of dx, so that the end wall lies on a lattice cell boundary)
    ``zone_wavelengths`` wavelengths after that."""
    wave_length = 2.0 * np.pi / float(wavenumber(period, depth))
    gauges = np.round(np.arange(0.5 * wave_length, 1.5 * wave_length + 1e-9, 0.2), 6)
    x_start = round((gauges[-1] + 0.25 * wave_length) / dx) * dx
    length = x_start + round(zone_wavelengths * wave_length / dx) * dx
    return gauges, float(x_start), float(length)


def reflection_metrics(t, x, eta, window, height, period=PERIOD, depth=DEPTH):
    """Incident and reflected heights (m), Kr = H_R / H_I and the incident height over
    ``height`` from the gauge records ``eta`` (gauges, t; m) over ``window`` (s): Mansard &
    Funke (1980) least squares at omega (waves.reflection.separate)."""
    t = np.asarray(t, dtype=float)
    inside = (t >= window[0]) & (t <= window[1])
    result = separate(np.asarray(eta)[:, inside], x, t[inside], period, depth)
    return {"incident_height_m": result.incident_height,
            "reflected_height_m": result.reflected_height,
            "reflection_coefficient": result.reflection_coefficient,
            "incident_over_target": result.incident_height / height}
