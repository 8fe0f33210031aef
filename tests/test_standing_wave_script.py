"""validation/standing_wave.py: its scene and its tables on a synthetic standing wave whose wall
force is known and on synthetic still-water probes."""
import math

import numpy as np
import pytest
import xarray as xr

from sphflume.scene import load_scene
from sphflume.waves.dispersion import wavenumber


@pytest.fixture(scope="module")
def script(validation_script):
    return validation_script("standing_wave")


def test_the_scene_has_both_panels_on_the_end_wall(script, tmp_path):
    dx = 0.04
    scene = load_scene(script.write_case(tmp_path, dx), warn=False)
    face, one_dx = scene.force_panels
    length = round(script.LENGTH / dx) * dx
    assert (face.name, one_dx.name) == script.PANELS
    assert face.start[0] == pytest.approx(length) and face.normal == pytest.approx((-1.0, 0.0))
    assert one_dx.offset == dx and face.offset == 0.0
    gauges = sorted(length - g.x for g in scene.gauges)
    assert gauges == pytest.approx(sorted((2 * dx,) + script.WALL_GAUGES))
    assert scene.run.end_time == script.END_TIME
    still = load_scene(script.write_case(tmp_path / "still", dx, still=True), warn=False)
    assert still.run.end_time == script.STILL_END_TIME
    # the same panels (its wall is lower: the flume's crest follows H)
    assert [(p.name, p.start, p.offset) for p in still.force_panels] == [
        (p.name, p.start, p.offset) for p in scene.force_panels]


def test_the_table_reads_a_known_wall_force_against_linear_theory(script, tmp_path):
    # a partial standing wave (incident A, reflected B, s the distance from the wall), its
    # amplitude at the wall a = |A + B|, and wall forces hydrostatic + ratio x theory x
    # cos(omega t) (+ a second harmonic the fit must ignore)
    dx, incident, reflected = 0.02, 0.026 * np.exp(0.4j), 0.024 * np.exp(0.9j)
    a = abs(incident + reflected)
    k = float(wavenumber(script.PERIOD, script.DEPTH))
    omega = 2 * math.pi / script.PERIOD
    t = np.arange(0.0, script.END_TIME + 1e-9, 1e-3)
    length = round(script.LENGTH / dx) * dx
    s = np.array((2 * dx,) + script.WALL_GAUGES)
    z_gauges = incident * np.exp(1j * k * s) + reflected * np.exp(-1j * k * s)
    eta = np.real(z_gauges[:, None] * np.exp(1j * omega * t)[None, :])
    theory = 1000.0 * 9.81 * a * math.tanh(k * script.DEPTH) / k
    hydro = 0.5 * 1000.0 * 9.81 * script.DEPTH ** 2
    ratios = {"wall": 0.93, "wall_1dx": 1.04}
    force = np.array([hydro + r * theory * np.cos(omega * t) + 20.0 * np.cos(2 * omega * t)
                      for r in ratios.values()])
    where = tmp_path / "dx0.02"
    where.mkdir()
    xr.Dataset(
        {"gauge_elevation": (("gauge", "time"), eta), "gauge_x": ("gauge", length - s),
         "wall_force": (("panel", "time"), force),
         "hydrostatic_force": ("panel", [hydro, hydro])},
        coords={"time": t, "panel": list(ratios)},
        attrs={"n_fluid": 1, "steps": 1, "wall_seconds": 1.0}).to_netcdf(where / "forces.nc")
    rows = {r["panel"]: r for r in script.case_rows(where, dx)}
    for panel, ratio in ratios.items():
        assert rows[panel]["eta_wall_m"] == pytest.approx(a, rel=1e-6)
        assert rows[panel]["force_amplitude_vs_theory"] == pytest.approx(ratio, rel=1e-6)
        assert rows[panel]["mean_force_vs_hydrostatic_pct"] == pytest.approx(0.0, abs=1e-6)


def test_the_still_table_reads_probe_deficits_against_hydrostatics(script, tmp_path):
    # probes 100 Pa under rho0 g (h - z) everywhere on the face, exact at 1 dx; the wall force
    # 2 % low on the face
    z = np.linspace(0.01, 0.49, 25)
    t = np.arange(0.0, script.STILL_END_TIME + 1e-9, 0.01)
    hydro_p = 1000.0 * 9.81 * (script.DEPTH - z)
    pressure = np.concatenate([hydro_p - 100.0, hydro_p])[:, None] * np.ones_like(t)[None, :]
    hydro = 0.5 * 1000.0 * 9.81 * script.DEPTH ** 2
    force = np.array([0.98 * hydro, hydro])[:, None] * np.ones_like(t)[None, :]
    where = tmp_path / "still_dx0.02"
    where.mkdir()
    xr.Dataset(
        {"probe_pressure": (("probe", "time"), pressure),
         "probe_z": ("probe", np.concatenate([z, z])),
         "probe_panel": ("probe", ["wall"] * 25 + ["wall_1dx"] * 25),
         "gauge_elevation": (("gauge", "time"), np.full((2, t.size), 0.001)),
         "wall_force": (("panel", "time"), force),
         "hydrostatic_force": ("panel", [hydro, hydro])},
        coords={"time": t, "panel": list(script.PANELS)}).to_netcdf(where / "forces.nc")
    face, one_dx = script.still_rows(where, 0.02)
    assert face["mean_force_vs_hydrostatic_pct"] == pytest.approx(-2.0, abs=1e-9)
    assert one_dx["mean_force_vs_hydrostatic_pct"] == pytest.approx(0.0, abs=1e-9)
    assert face["lowest_probe_z_m"] == pytest.approx(0.01)
    assert face["lowest_probe_vs_hydrostatic_Pa"] == pytest.approx(-100.0, abs=1e-6)
    assert face["mid_depth_probe_vs_hydrostatic_Pa"] == pytest.approx(-100.0, abs=1e-6)
    assert one_dx["lowest_probe_vs_hydrostatic_Pa"] == pytest.approx(0.0, abs=1e-6)
    assert face["mean_elevation_m"] == pytest.approx(0.001)
