"""Active absorption and drift correction in a closed flume (issue #4, validation test 3).

A flat flume (h = 0.326 m) two wavelengths long, closed by a vertical wall, driven by the
first-order piston (H = 0.06 m, T = 1.3 s) for 22 periods: the 2-period ramp, then 20. Every
wave that reaches the wall comes back; with active absorption the paddle takes it out, so once
the standing pattern is set up the wave energy in the flume stays level; without absorption
the paddle reflects it and goes on adding energy. Two runs, ``absorption: true`` and ``false``
(drift correction on in both).

Energy: twice the potential energy of the surface, E(t) = rho g int eta^2 dx (per metre of
flume width; equal to the total for linear waves averaged over a period), from gauges every
0.1 m, averaged per wave period, in units of one progressive wave's energy over the flume,
E0 = rho g H^2 L / 8. Set-up: the front of the ramped train back at the paddle after 2 L/c_g
plus the ramp, rounded up to a whole period. Criteria (issue #4): with absorption, the mean
energy over the last 3 periods at most 10 % above that over the first 3 periods after set-up,
and the mean paddle position over the last 5 periods within 10 % of the stroke S of its
origin. Without absorption: the same energy ratio, for contrast.

Usage: python validation/absorption.py [--dx 0.03] [--threads 1] [--out validation/out/absorption]
Writes scene_*.yaml, forces_*.nc, energy.csv, summary.json and absorption.png/pdf into --out.
"""
from __future__ import annotations

import argparse
import json
import math
import multiprocessing
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from sphflume.plots import style
from sphflume.scene import write_scene
from sphflume.scene.breakwater import flat_flume
from sphflume.validation.waves import run_flume
from sphflume.waves.dispersion import wavelength
from sphflume.waves.linear import group_velocity
from sphflume.waves.paddle import DEFAULT_DRIFT_PERIODS, PistonPaddle

DEPTH, HEIGHT, PERIOD = 0.326, 0.06, 1.3
RAMP_PERIODS, RUN_PERIODS = 2, 20
ENERGY_GROWTH_LIMIT, DRIFT_LIMIT = 0.10, 0.10
RHO, G = 1000.0, 9.81


def scene_for(dx: float, absorption: bool, drift_periods: float | None = None):
    length = math.ceil(2.0 * float(wavelength(PERIOD, DEPTH)) / dx) * dx
    gauges = np.round(np.arange(0.3, length - 0.1 + 1e-9, 0.1), 6).tolist()
    wave = None if drift_periods is None else {"drift_time": drift_periods * PERIOD}
    return flat_flume(DEPTH, HEIGHT, PERIOD, dx, length=length,
                      end_time=(RAMP_PERIODS + RUN_PERIODS) * PERIOD, absorption=absorption,
                      gauge_x=gauges, wave=wave, warn=False), length


def _run(args):
    path, out, threads = args
    _, result, wall = run_flume(path, out, threads, label=f"{Path(path).stem}: ")
    return str(result.forces_path), wall


def wave_energy(ds, length: float) -> tuple[np.ndarray, np.ndarray]:
    """(period centres s, E / E0 per wave period) from the gauges (module docstring)."""
    t = ds.time.values
    x = ds.gauge_x.values
    eta = ds.gauge_elevation.values
    eta = eta - eta[:, t < 0.05].mean(axis=1, keepdims=True)  # each gauge's still level
    energy = RHO * G * np.trapezoid(eta**2, x, axis=0)
    e0 = RHO * G * HEIGHT**2 * length / 8.0
    n = int(t[-1] // PERIOD)
    centres, values = [], []
    for k in range(n):
        sel = (t >= k * PERIOD) & (t < (k + 1) * PERIOD)
        centres.append((k + 0.5) * PERIOD)
        values.append(energy[sel].mean() / e0)
    return np.array(centres), np.array(values)


def plot(table, first: int, length: float, dx: float, stroke: float, drift_periods: float, out):
    """Energy per period (top) and the paddle's mean position per period (bottom)."""
    fig, (ax, bx) = style.figure(2, 1, height=4.6, sharex=True)
    periods = np.asarray(table["period_centre_s"]) / PERIOD
    for tag, color in (("absorbing", style.OURS), ("reflecting", style.OURS_ALT)):
        label = f"absorption {'on' if tag == 'absorbing' else 'off'}"
        ax.plot(periods, table[f"energy_{tag}"], "o-", ms=3, color=color, label=label)
        bx.plot(periods, 1e3 * np.asarray(table[f"paddle_mean_{tag}_m"]), "o-", ms=3,
                color=color, label=label)
    ax.axvspan(first, first + 3, color="0.9", label="after set-up (reference)")
    ax.set_ylabel("wave energy in the flume / E0")
    ax.set_title(f"Closed flume {length:.2f} m, H = {HEIGHT} m, T = {PERIOD} s, dx = {dx:g} m, "
                 f"drift time {drift_periods:g} T")
    ax.legend(fontsize=7)
    for sign in (-1, 1):
        bx.axhline(sign * DRIFT_LIMIT * stroke * 1e3, color="0.5", ls=":", lw=0.8)
    bx.set_ylabel("paddle mean position (mm)")
    bx.set_xlabel("time / T")
    bx.legend(fontsize=7, title=f"dotted: ±{DRIFT_LIMIT:.0%} of the stroke", title_fontsize=7)
    style.save(fig, out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.03)
    ap.add_argument("--threads", type=int, default=1, help="threads per run (two runs at once)")
    ap.add_argument("--out", type=Path, default=Path("validation/out/absorption"))
    ap.add_argument("--drift-periods", type=float, default=None,
                    help="drift-correction time constant in periods "
                         f"(default: the paddle's, {DEFAULT_DRIFT_PERIODS:g})")
    ap.add_argument("--replot", action="store_true",
                    help="analyse the forces files already in --out instead of running")
    args = ap.parse_args(argv)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    jobs, length = [], None
    for absorption in (True, False):
        scene, length = scene_for(args.dx, absorption, args.drift_periods)
        tag = "absorbing" if absorption else "reflecting"
        jobs.append((str(write_scene(scene, out / f"scene_{tag}.yaml")),
                     str(out / f"forces_{tag}.nc"), args.threads))
    if args.replot:
        results = [(out_path, math.nan) for _, out_path, _ in jobs]
    else:
        with multiprocessing.get_context("spawn").Pool(2) as pool:
            results = pool.map(_run, jobs)
    set_up = RAMP_PERIODS * PERIOD + 2.0 * length / float(group_velocity(PERIOD, DEPTH))
    first = math.ceil(set_up / PERIOD)
    summary = {"dx_m": args.dx, "flume_length_m": length, "set_up_period": first,
               "drift_periods": args.drift_periods or DEFAULT_DRIFT_PERIODS, "runs": {}}
    table = {}
    stroke = PistonPaddle(height=HEIGHT, period=PERIOD, depth=DEPTH).stroke
    for (path, wall), tag in zip(results, ("absorbing", "reflecting")):
        ds = xr.open_dataset(path, decode_timedelta=False)
        centres, energy = wave_energy(ds, length)
        table[f"energy_{tag}"] = energy
        early = float(energy[first:first + 3].mean())
        late = float(energy[-3:].mean())
        t = ds.time.values
        paddle = ds.paddle_position.values
        last = t >= t[-1] - 5 * PERIOD
        mean_position = float(paddle[last].mean())
        table[f"paddle_mean_{tag}_m"] = [
            float(paddle[(t >= k * PERIOD) & (t < (k + 1) * PERIOD)].mean())
            for k in range(len(centres))]
        summary["runs"][tag] = {
            "energy_after_set_up": early, "energy_last_3_periods": late,
            "energy_growth": late / early - 1.0, "paddle_mean_position_m": mean_position,
            "paddle_stroke_m": stroke, "paddle_drift_over_stroke": abs(mean_position) / stroke,
            "wall_seconds": wall}
        table["period_centre_s"] = centres
    a = summary["runs"]["absorbing"]
    summary["passed"] = bool(a["energy_growth"] <= ENERGY_GROWTH_LIMIT
                             and a["paddle_drift_over_stroke"] <= DRIFT_LIMIT)
    pd.DataFrame(table).to_csv(out / "energy.csv", index=False, float_format="%.5g")
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    plot(table, first, length, args.dx, a["paddle_stroke_m"], summary["drift_periods"],
         out / "absorption")
    for tag, r in summary["runs"].items():
        print(f"{tag}: energy {r['energy_after_set_up']:.3f} -> {r['energy_last_3_periods']:.3f} "
              f"E0 ({100 * r['energy_growth']:+.1f} %), paddle mean {1e3 * r['paddle_mean_position_m']:+.1f} mm "
              f"= {100 * r['paddle_drift_over_stroke']:.1f} % of the stroke; wall {r['wall_seconds']:.0f} s")
    print("PASS" if summary["passed"] else "FAIL")
    return 0 if summary["passed"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
