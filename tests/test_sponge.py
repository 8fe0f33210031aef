"""Damping zones (sponges): the damping kernel, the scene field and its checks, and a flat
flume whose end zone absorbs the wave that a bare end wall reflects."""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from sphflume.flume.build import solver_params
from sphflume.scene import SceneError, scene_from_dict, scene_to_dict
from sphflume.scene.breakwater import flat_flume
from sphflume.sph.integrator import sponge_damping

ZONE = {"name": "beach", "x_start": 3.0, "x_end": 5.0, "strength": 8.0}


def flume_doc(*zones, gauges=(1.0, 2.0)):
    """A flat flume (paddle at 0, end wall at 5 m) as a scene document, with ``zones``."""
    scene = flat_flume(0.326, 0.06, 1.3, 0.04, length=5.0, end_time=1.0, gauge_x=list(gauges),
                       warn=False)
    doc = scene_to_dict(scene)
    doc["sponges"] = [copy.deepcopy(z) for z in zones]
    return doc


def messages(doc):
    with pytest.raises(SceneError) as info:
        scene_from_dict(doc, warn=False)
    return info.value.messages


# --- the kernel -------------------------------------------------------------------------------
def test_velocities_decay_at_the_ramped_rate_exactly():
    dt, strength, power = 0.004, 8.0, 2.0
    x = np.array([2.0, 3.0, 3.5, 4.0, 5.0, 6.0])
    u, w = np.full(6, 0.3), np.full(6, -0.2)
    u_prev, w_prev = u.copy(), w.copy()
    zones = np.array([[3.0, 5.0, strength, power]])
    sponge_damping(6, x, u, w, u_prev, w_prev, zones, dt)
    s = np.clip((x - 3.0) / 2.0, 0.0, 1.0)
    factor = np.exp(-strength * s ** power * dt)
    np.testing.assert_allclose(u, 0.3 * factor, rtol=1e-15)
    np.testing.assert_allclose(w, -0.2 * factor, rtol=1e-15)
    np.testing.assert_allclose(u_prev, 0.3 * factor, rtol=1e-15)  # Verlet's v_{n-1} alike
    assert u[0] == 0.3 and u[1] == 0.3  # before the zone and at its start: untouched
    assert u[4] == u[5] == pytest.approx(0.3 * math.exp(-strength * dt), rel=1e-15)


def test_a_zone_towards_smaller_x_and_overlapping_zones_add_their_rates():
    dt = 0.01
    x = np.array([0.5, 1.0, 1.5, 2.5])
    u = np.ones(4)
    w, u_prev, w_prev = np.zeros(4), np.zeros(4), np.zeros(4)
    # a zone ramping up from x = 2 down to x = 1 (linear), and a uniform one over x > 1.25
    zones = np.array([[2.0, 1.0, 4.0, 1.0], [1.25, 2.0, 3.0, 0.0]])
    sponge_damping(4, x, u, w, u_prev, w_prev, zones, dt)
    rate = np.array([4.0, 4.0, 2.0, 0.0]) + np.array([0.0, 0.0, 3.0, 3.0])
    np.testing.assert_allclose(u, np.exp(-rate * dt), rtol=1e-15)


# --- the scene field --------------------------------------------------------------------------
def test_sponges_resolve_reach_the_solver_and_round_trip():
    scene = scene_from_dict(flume_doc(ZONE, {"x_start": 4.0, "x_end": 4.5, "strength": 2.0,
                                             "power": 0}), warn=False)
    first, second = scene.sponges
    assert (first.name, first.x_start, first.x_end, first.strength, first.power) == (
        "beach", 3.0, 5.0, 8.0, 2.0)
    assert second.name == "sponge1" and second.power == 0.0
    assert first.damping_rate([2.0, 4.0, 6.0]) == pytest.approx([0.0, 2.0, 8.0])
    assert solver_params(scene).sponges == ((3.0, 5.0, 8.0, 2.0), (4.0, 4.5, 2.0, 0.0))
    again = scene_from_dict(scene_to_dict(scene), warn=False)
    assert again.sponges == scene.sponges


def test_scene_without_sponges_dumps_none():
    doc = flume_doc()
    doc.pop("sponges")
    scene = scene_from_dict(doc, warn=False)
    assert scene.sponges == () and "sponges" not in scene_to_dict(scene)
    assert solver_params(scene).sponges == ()


@pytest.mark.parametrize("change, expected", [
    ({"x_end": 3.0}, "sponges[0] (beach): x_start = x_end = 3 m (allowed: x_start != x_end"),
    ({"x_end": 9.0}, "sponges[0] (beach).x_end: 9 m lies outside the domain's x range"),
    ({"x_start": 0.5, "x_end": -0.2}, "sponges[0] (beach): the paddle (x0 = 0 m) lies in the "
                                      "zone"),
    ({"strength": 0.0}, "sponges[0].strength: 0.0 is out of range (allowed: > 0)"),
    ({"power": 9}, "sponges[0].power: 9 is out of range (allowed: <= 8)"),
    ({"width": 1.0}, "sponges[0]: unknown field 'width'"),
])
def test_bad_sponges_name_the_field(change, expected):
    found = messages(flume_doc({**ZONE, **change}))
    assert any(m.startswith(expected) for m in found), found
    assert all("allowed" in m for m in found if m.startswith("sponges")), found


def test_missing_sponge_field_and_a_name_used_twice_are_named():
    zone = {k: v for k, v in ZONE.items() if k != "strength"}
    assert "sponges[0]: missing required field 'strength'" in messages(flume_doc(zone))
    found = messages(flume_doc(ZONE, {**ZONE, "x_start": 4.0}))
    assert any(m.startswith("sponges[1].name: 'beach' is used twice") for m in found), found


def test_a_gauge_in_a_zone_is_noted():
    scene = scene_from_dict(flume_doc(ZONE, gauges=(1.0, 4.0)), warn=False)
    assert any(w.startswith("sponges[0] (beach): gauge 'g1' at x = 4 m lies in the zone")
               for w in scene.warnings), scene.warnings


# --- physics: the zone absorbs what a bare end wall reflects -----------------------------------
def test_an_end_zone_absorbs_the_wave_a_bare_end_wall_reflects(tmp_path):
    # validation/sponge_reflection.py's flume at dx = 0.04 m, shortened to 16 s (window 10-16 s):
    # a bare end wall reflects the wave back to the gauges, a one-wavelength zone at 1.7 omega
    # (8/s) takes most of it. Measured here (2026-12-25): Kr 0.549 with the bare wall (not 1:
    # the coarse flume's propagation loss over about 7 m there and back, and what the paddle's
    # absorption takes of the re-reflection), 0.022 with the zone; the script's 24 s run
    # (window 14-24 s) 0.548 / 0.013 (validation/README.md, "What a sponge reflects")
    from sphflume.validation.sponge import reflection_run

    kr = {strength: reflection_run(tmp_path / f"s{strength:g}", 0.04, 0.08, 1.0, strength,
                                   end_time=16.0, window=(10.0, 16.0))["reflection_coefficient"]
          for strength in (0.0, 8.0)}
    print(f"reflection coefficient: bare end wall {kr[0.0]:.3f}, zone {kr[8.0]:.3f}")
    assert kr[0.0] > 0.4
    assert kr[8.0] < 0.1 and kr[8.0] < 0.2 * kr[0.0]


def test_flat_flume_end_sponge_ends_at_the_wall_and_keeps_the_default_gauges_before_it():
    from sphflume.scene.breakwater import END_SPONGE_STRENGTH_OVER_OMEGA
    from sphflume.waves.dispersion import wavenumber

    scene = flat_flume(0.326, 0.08, 1.3, 0.04, end_sponge=1.0, warn=False)
    (zone,) = scene.sponges
    length = scene.walls[0].vertices[1][0]
    wave_length = 2 * math.pi / float(wavenumber(1.3, 0.326))
    assert zone.x_end == pytest.approx(length)
    assert zone.length == pytest.approx(wave_length, abs=0.02 + 1e-9)
    assert zone.strength == pytest.approx(END_SPONGE_STRENGTH_OVER_OMEGA * 2 * math.pi / 1.3)
    assert scene.gauges and all(g.x < zone.x_start for g in scene.gauges)
    with pytest.raises(ValueError, match=r"end_sponge = 5 wavelengths \(10.1\d m\) is not "
                                         r"shorter than the flume"):
        flat_flume(0.326, 0.08, 1.3, 0.04, end_sponge=5.0, warn=False)


def test_scene_flat_command_writes_the_sponge(tmp_path, capsys):
    from sphflume.cli import main
    from sphflume.scene import load_scene

    out = tmp_path / "flat.yaml"
    assert main(["scene", "flat", "--depth", "0.326", "--H", "0.08", "--T", "1.3", "--dx",
                 "0.04", "--sponge", "1", "-o", str(out)]) == 0
    (zone,) = load_scene(out, warn=False).sponges
    assert zone.name == "end_sponge" and zone.x_end > zone.x_start
    assert "sponge 'end_sponge' 6.08-8.12 m at up to 8.02/s" in capsys.readouterr().out
    assert main(["scene", "flat", "--depth", "0.326", "--H", "0.08", "--T", "1.3", "--dx",
                 "0.04", "--sponge", "-1", "-o", str(tmp_path / "bad.yaml")]) == 2
    assert "end_sponge = -1.0 is out of range (allowed: a finite number > 0)" in (
        capsys.readouterr().err)
