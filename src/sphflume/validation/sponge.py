"""The sponge check's flume and measure (validation/sponge_reflection.py, tests/test_sponge.py):
a flat flume whose gauges lie before a damping zone at its end, and the zone's reflection
coefficient from them."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from sphflume.scene import write_scene
from sphflume.scene.breakwater import flat_flume
from sphflume.validation.waves import run_flume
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


def reflection_run(out_dir, dx: float, height: float, zone_wavelengths: float, strength: float,
                   power: float = 2.0, end_time: float = 24.0, window=(14.0, 24.0),
                   threads=None) -> dict:
    """One flume of the sponge check: :func:`layout`'s flume at ``dx`` with a zone of
    ``zone_wavelengths`` wavelengths at ``strength`` (1/s; 0: a bare end wall) and ``power``,
    the regular wave of ``height`` (m), run to ``end_time`` (s) into ``out_dir`` (scene.yaml,
    forces.nc). Returns the zone's layout, :func:`reflection_metrics` over ``window`` and the
    run's particles, steps and wall seconds."""
    out_dir = Path(out_dir)
    gauges, x_start, length = layout(dx, zone_wavelengths)
    sponges = ([{"name": "sponge", "x_start": x_start, "x_end": length, "strength": strength,
                 "power": power}] if strength > 0 else None)
    scene = flat_flume(DEPTH, height, PERIOD, dx, length=length, end_time=end_time,
                       gauge_x=gauges.tolist(), sponges=sponges, warn=False)
    path = write_scene(scene, out_dir / "scene.yaml")
    job, result, wall = run_flume(path, out_dir / "forces.nc", threads,
                                  label=f"zone {zone_wavelengths:g} L, strength {strength:g}/s: ")
    with xr.open_dataset(result.forces_path, decode_timedelta=False) as ds:
        t, x = ds.time.values, ds.gauge_x.values
        eta = ds.gauge_elevation.values.astype(float)
    return {"zone_wavelengths": zone_wavelengths, "zone_start_m": x_start,
            "flume_length_m": length, "strength_per_s": strength, "power": power,
            **reflection_metrics(t, x, eta, window, height),
            "particles": job.solver.n, "steps": result.steps, "wall_s": wall}
