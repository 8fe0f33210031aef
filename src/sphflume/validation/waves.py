"""Wave-generation checks in a flat flume: scenes and the metrics the validation scripts use.

- :func:`coupling_flume`: a flat flume whose paddle reproduces an elevation record at a
  coupling section (``validation/coupling_bichromatic.py``).
- :func:`harmonic_flume`: a flat flume with a regular wave and many gauges, first or second
  order generation (``validation/second_order_harmonics.py``).
- :func:`harmonic_amplitudes` (from :mod:`sphflume.waves.coupling`): complex amplitudes of
  given frequencies in gauge records.
- :func:`beat_modulation`: the modulation of that two-wave fit over a whole beat.
- :func:`progressive_amplitude_at` (from :mod:`sphflume.waves.coupling`): one progressive
  wave's amplitude at a point from a gauge cluster around it.
- :func:`bound_and_free`: split the second harmonic along the flume into the part bound to
  the primary wave (wavenumber 2k) and the free part (wavenumber k_2 of 2 omega).
- :func:`wavelength_band`: the gauges 1-2 wavelengths from the paddle (issue #4's band).
- :func:`clean_window`: a window in which the slowest wave of interest has reached the
  farthest gauge and no wave reflected by the end wall has come back to the gauges;
  :func:`reflection_margin`: the time to add to it for the reflected front's lead.

Conventions: eta(t) = mean + Re{sum Z_n exp(i omega_n t)}, so a cos(omega t + phi) has
Z = a exp(i phi); along a flume, a wave travelling +x has Z(x) = A exp(-i k x).
"""
from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np
import yaml

from sphflume.scene.breakwater import flat_flume
from sphflume.waves.coupling import harmonic_amplitudes, progressive_amplitude_at
from sphflume.waves.dispersion import wavenumber
from sphflume.waves.linear import group_velocity
from sphflume.waves.paddle import DEFAULT_DRIFT_PERIODS

__all__ = ["run_flume", "add_field_argument", "key_values", "harmonic_amplitudes",
           "bound_and_free", "beat_modulation", "modulation", "clean_window", "wavelength_band",
           "coupling_flume", "harmonic_flume", "second_harmonic_wavenumbers",
           "reflection_margin", "progressive_amplitude_at", "add_margin_argument"]


def bound_and_free(x, z2, k_bound: float, k_free: float) -> tuple[complex, complex]:
    """(B, F): least-squares fit of the second-harmonic amplitudes z2(x) along the flume by
    B exp(-i k_bound x) + F exp(-i k_free x) (m): the bound harmonic (k_bound = 2k) and the
    free one (k_free from dispersion at 2 omega), both travelling +x."""
    x = np.asarray(x, dtype=float)
    design = np.column_stack([np.exp(-1j * k_bound * x), np.exp(-1j * k_free * x)])
    (bound, free), *_ = np.linalg.lstsq(design, np.asarray(z2, dtype=complex), rcond=None)
    return complex(bound), complex(free)


def beat_modulation(bound, free) -> float:
    """Modulation of |B exp(-i k_b x) + F exp(-i k_f x)| over a whole beat (dimensionless).

    The fitted two-wave model of the second harmonic (:func:`bound_and_free`) swings between
    |B| + |F| and ||B| - |F||; as (max - min) over the larger amplitude: 2 min(|B|, |F|) /
    max(|B|, |F|) (2 |F| / |B| when the free wave is the smaller). Unlike :func:`modulation`
    of the measured amplitudes it is not raised by gauge scatter, and the harmonic's slow
    decay along the flume goes into the fit's residual rather than into the swing.
    """
    b, f = abs(bound), abs(free)
    return float(2.0 * min(b, f) / max(b, f)) if max(b, f) > 0.0 else 0.0


def modulation(amplitude) -> float:
    """Spatial modulation (max - min) / mean of amplitudes along the flume (dimensionless)."""
    amplitude = np.asarray(amplitude, dtype=float)
    return float((amplitude.max() - amplitude.min()) / amplitude.mean())


def wavelength_band(x, wavelength: float, first: float = 1.0, last: float = 2.0) -> np.ndarray:
    """Mask of the gauge positions x (m) between ``first`` and ``last`` wavelengths from the
    paddle, ends included (issue #4 judges the generated height 1-2 wavelengths out)."""
    x = np.asarray(x, dtype=float)
    tol = 1e-9 * max(wavelength, 1.0)
    return (x >= first * wavelength - tol) & (x <= last * wavelength + tol)


def clean_window(periods, depth: float, x_far: float, flume_length: float, ramp_time: float,
                 slow_speed: float | None = None, duration: float | None = None,
                 g: float = 9.81) -> tuple[float, float, float]:
    """(t_start, t_end, t_reflected) s for records at gauges up to x_far (m) from the paddle.

    t_start: the end of the ramp plus the travel of the slowest component to x_far at
    ``slow_speed`` (default: the smallest group velocity of ``periods``), plus a quarter of
    the longest period; t_end = t_start + ``duration`` (default: the longest period).
    t_reflected: when the front of the fastest component (group velocity, starting at half
    the ramp) reflected by the end wall at ``flume_length`` is back at x_far. The window is
    clean when t_end <= t_reflected.
    """
    periods = np.atleast_1d(np.asarray(periods, dtype=float))
    cg = np.atleast_1d(group_velocity(periods, depth, g))
    slow = float(cg.min()) if slow_speed is None else float(slow_speed)
    t_start = ramp_time + x_far / slow + 0.25 * float(periods.max())
    t_end = t_start + (float(periods.max()) if duration is None else float(duration))
    t_reflected = 0.5 * ramp_time + (2.0 * flume_length - x_far) / float(cg.max())
    return t_start, t_end, t_reflected


def reflection_margin(ramp_time: float, period: float, periods_of_spread: float = 3.0) -> float:
    """Time (s) to keep between a window's end and :func:`clean_window`'s ``t_reflected``.

    ``t_reflected`` follows the reflected train's front at the group velocity from half the
    ramp, where its envelope is half grown. Its first part leaves with the ramp's start (half
    the ramp earlier), and dispersion spreads a front ahead of the group velocity: over a
    distance X the envelope of a step-started train rises over about sqrt(|omega''| X / c_g)
    (a Fresnel integral; omega'' = dc_g/dk), 2.4 m or 2.0 s for T = 1.3 s, h = 0.326 m after
    9 m, which the ramp's smoothing shortens. So: half the ramp plus ``periods_of_spread``
    periods. Measured on the second-order check's 16 gauges (d = 0.326 m, T = 1.3 s): with no
    margin the first harmonic swings 0.045-0.060 m along the far gauges, a partial standing
    wave from the end wall (validation/README.md).
    """
    return 0.5 * float(ramp_time) + float(periods_of_spread) * float(period)


def _length_for(t_end, x_far, cg_fast, ramp_time, dx) -> float:
    """Shortest flume (multiple of dx) whose end-wall reflection reaches x_far after t_end."""
    return math.ceil((cg_fast * (t_end - 0.5 * ramp_time) + x_far) / 2.0 / dx) * dx


def coupling_flume(record_file, periods, x_coupling: float, t_end: float, dx: float,
                   depth: float = 0.326, height: float = 0.1, ramp_time: float | None = None,
                   energy_fraction: float = 0.999, extra_gauges=(), margin_time: float = 0.0,
                   **kwargs):
    """Flat flume driven by ``record_file`` at ``x_coupling``, just long enough that the
    end-wall reflection of the fastest of ``periods`` reaches x_c after ``t_end`` +
    ``margin_time`` (s; :func:`reflection_margin`).

    ``height`` and max(periods) size the bed behind the paddle (one stroke + 4 h); gauges at
    x_c and ``extra_gauges``. Returns the resolved scene.
    """
    period = float(max(periods))
    ramp = 2.0 * period if ramp_time is None else float(ramp_time)
    cg_fast = float(np.max(group_velocity(np.asarray(periods, float), depth)))
    length = _length_for(t_end + margin_time, max([x_coupling, *extra_gauges]), cg_fast, ramp,
                         dx)
    gauges = sorted({float(x_coupling), *map(float, extra_gauges)})
    return flat_flume(depth, height, period, dx, length=length, end_time=t_end,
                      gauge_x=gauges,
                      wave={"type": "series", "file": str(record_file),
                            "x_coupling": float(x_coupling), "energy_fraction": energy_fraction,
                            "ramp_time": ramp, "drift_time": DEFAULT_DRIFT_PERIODS * period},
                      **kwargs)


def harmonic_flume(height: float, period: float, depth: float, dx: float, order: int,
                   gauge_x, t_end: float, ramp_time: float | None = None,
                   margin_time: float = 0.0, sponge_wavelengths: float | None = None,
                   **kwargs):
    """Flat flume with a regular wave of ``order`` 1 or 2 and gauges at ``gauge_x``, just
    long enough that the end-wall reflection (the group starting at half the ramp) reaches the
    farthest gauge after ``t_end`` + ``margin_time`` (s). With ``sponge_wavelengths`` the
    flume ends instead in a damping zone that many wavelengths long, a quarter wavelength after
    the farthest gauge (flat_flume's end_sponge; it reflects 1-2 % of the wave at one
    wavelength, validation/README.md), whatever ``t_end``."""
    ramp = 2.0 * period if ramp_time is None else float(ramp_time)
    if sponge_wavelengths is None:
        cg = float(group_velocity(period, depth))
        length = _length_for(t_end + margin_time, max(gauge_x), cg, ramp, dx)
    else:
        wave_length = 2.0 * math.pi / float(wavenumber(period, depth))
        length = math.ceil((max(gauge_x) + (0.25 + sponge_wavelengths) * wave_length) / dx) * dx
        kwargs["end_sponge"] = sponge_wavelengths
    return flat_flume(depth, height, period, dx, length=length, end_time=t_end,
                      gauge_x=list(gauge_x), wave={"order": int(order), "ramp_time": ramp},
                      **kwargs)


def second_harmonic_wavenumbers(period: float, depth: float, g: float = 9.81):
    """(2k, k_2): the bound second harmonic's wavenumber (twice the primary's) and the free
    one's, from linear dispersion at the period T/2 (rad/m)."""
    return 2.0 * float(wavenumber(period, depth, g)), float(wavenumber(0.5 * period, depth, g))


def run_flume(scene_path, forces_path, threads=None, label: str = ""):
    """Run a scene file as ``sphflume run`` does (settle, then run), progress on stderr; prints
    the fluid particle count after ``label``. Returns (job, result, wall seconds of settle+run)."""
    from sphflume.flume.run import FlumeRun

    job = FlumeRun(scene_path, forces_path, threads=threads, progress=True,
                   log=lambda m: print(m, file=sys.stderr, flush=True))
    print(f"{label}{job.solver.n} fluid particles", flush=True)
    start = time.perf_counter()
    job.settle()
    result = job.run()
    return job, result, time.perf_counter() - start


def _non_negative(text: str) -> float:
    """argparse type: a float >= 0."""
    value = float(text)
    if not value >= 0.0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


def add_margin_argument(parser, default: float = 3.0) -> None:
    """The validation scripts' ``--margin-periods`` option (:func:`reflection_margin`'s
    ``periods_of_spread``, >= 0; a negative value is a parser error naming it)."""
    parser.add_argument("--margin-periods", type=_non_negative, default=default,
                        help="longest periods (beyond half the ramp) by which the end-wall "
                             "reflection comes back after the window (0: the front at c_g "
                             "just at the window's end, as before 2026-12-24)")


def add_field_argument(parser, section: str, help_text: str) -> None:
    """The validation scripts' repeatable ``--numerics`` / ``--physics KEY=VALUE`` option (a
    field of that scene section; read with :func:`key_values`)."""
    parser.add_argument(f"--{section}", action="append", default=[], metavar="KEY=VALUE",
                        help=help_text)


def key_values(parser, option: str, items) -> dict:
    """KEY=VALUE strings of a command-line option (values parsed as YAML) as a dict; a bad item
    is a parser error naming the option (the validation scripts' --physics / --numerics)."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            parser.error(f"{option} expects KEY=VALUE, got {item!r}")
        out[key.strip()] = yaml.safe_load(value)
    return out
