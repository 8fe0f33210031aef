"""Second-order generation check: the spatial modulation of the second harmonic along a flat
flume with first-order and with Madsen (1971) second-order piston motion (issue #8).

A first-order piston adds to the Stokes bound second harmonic (wavenumber 2k) a free one
(wavenumber k_2 of 2 omega); they beat along the flume, so the second-harmonic amplitude
|Z_2(x)| swings with the beat length 2 pi/(k_2 - 2k) (1.87 m at h = 0.326 m, T = 1.3 s).
Madsen's correction removes the free harmonic. Two runs (order 1, order 2) of the same flume
(d = 0.326 m, H = 0.12 m, T = 1.3 s); gauges every 0.1 m from 0.5 m to 2.0 m; each record is
analysed at omega and 2 omega over two periods (--window-periods) after the free harmonic
(group velocity 0.52 m/s) has reached the farthest gauge and before the end-wall reflection is
back (with --sponge the flume ends in a damping zone instead, and the window may be as long as
wanted). Reported:
the modulation (max - min)/mean of |Z_2| over the gauges, and the bound and free amplitudes
fitted to Z_2(x) (least squares, both waves travelling +x), and that fit's modulation over a
whole beat, 2 |F| / |B| (``beat_modulation``). Acceptance: the modulation with order 2 is at
most half that with order 1; judged on the measured max - min (the exit code) and on the
fitted beat (``fitted_modulation_ratio``), which gauge scatter of +-1 mm and the harmonic's
decay along the flume do not inflate, and on the modulation of |Z_2| / |Z_1|^2
(``normalised_modulation_ratio``), from which the primary's decay is divided out. The flume
is long enough that the end-wall reflection, dispersed front included, is back after the
window (``--margin-periods``); the first harmonic's own modulation along the gauges is
reported as the check that it is (0.06-0.07 with the margin, 0.29 without, 2026-12-24).

Usage: python validation/second_order_harmonics.py [--dx 0.03] [--threads N]
                                                     [--margin-periods 3]
                                                     [--sponge WAVELENGTHS]
                                                     [--window-periods 2]
                                                     [--numerics KEY=VALUE ...]
                                                     [--physics KEY=VALUE ...]
                                                     [--out validation/out/second_order]
Writes scene_order{1,2}.yaml, forces_order{1,2}.nc, harmonics.csv, summary.json and
second_order.png into --out, and prints the numbers.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from sphflume.plots import style
from sphflume.scene import write_scene
from sphflume.validation.waves import (add_field_argument, add_margin_argument,
                                       beat_modulation, bound_and_free, clean_window,
                                       harmonic_amplitudes, harmonic_flume, key_values,
                                       modulation, reflection_margin, run_flume,
                                       second_harmonic_wavenumbers)
from sphflume.waves.linear import group_velocity, piston_transfer_kh
from sphflume.waves.second_order import (madsen_second_order_amplitude,
                                         stokes_second_harmonic_amplitude)

DEPTH, HEIGHT, PERIOD = 0.326, 0.12, 1.3
GAUGES = np.round(np.arange(0.5, 2.0 + 1e-9, 0.1), 6)
RAMP = PERIOD  # one period: the free harmonic (0.52 m/s) needs the time


def theory_first_order(x):
    """|Z_2(x)| of linear wavemaker theory to second order for a first-order piston: the bound
    harmonic a_2 e^{-i 2k x} and the free one -m1(k_2 h) X_2 e^{-i k_2 x} (the opposite of
    what Madsen's correction generates)."""
    k_b, k_f = second_harmonic_wavenumbers(PERIOD, DEPTH)
    a2 = stokes_second_harmonic_amplitude(HEIGHT, PERIOD, DEPTH)
    free = piston_transfer_kh(k_f * DEPTH) * madsen_second_order_amplitude(HEIGHT, PERIOD, DEPTH)
    return np.abs(a2 * np.exp(-1j * k_b * x) - free * np.exp(-1j * k_f * x)), a2, free


def run_order(order, dx, t_end, threads, out, margin_time=0.0, numerics=None, physics=None,
              sponge=None):
    scene = harmonic_flume(HEIGHT, PERIOD, DEPTH, dx, order, GAUGES.tolist(), t_end,
                           ramp_time=RAMP, margin_time=margin_time, warn=False,
                           numerics=numerics or None, physics=physics or None,
                           sponge_wavelengths=sponge)
    path = write_scene(scene, out / f"scene_order{order}.yaml")
    _, result, wall = run_flume(path, out / f"forces_order{order}.nc", threads,
                                label=f"order {order}: flume "
                                      f"{scene.walls[0].vertices[1][0]:.3f} m, ")
    return result, wall, scene


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.03)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--out", type=Path, default=Path("validation/out/second_order"))
    add_margin_argument(ap)
    ap.add_argument("--sponge", type=float, default=None, metavar="WAVELENGTHS",
                    help="end the flume in a damping zone this many wavelengths long a quarter "
                         "wavelength after the last gauge instead of keeping the end wall's "
                         "reflection out of the window by length (--margin-periods unused)")
    ap.add_argument("--window-periods", type=float, default=2.0,
                    help="length of the analysis window in periods (default 2)")
    add_field_argument(ap, "numerics", "a numerics field of the scene (YAML value), e.g. "
                                       "lattice_jitter=0.02; repeatable")
    add_field_argument(ap, "physics", "a physics field of the scene (YAML value); repeatable")
    args = ap.parse_args(argv)
    numerics = key_values(ap, "--numerics", args.numerics)
    physics = key_values(ap, "--physics", args.physics)
    if not (args.sponge is None or args.sponge > 0.0) or not args.window_periods > 0.0:
        ap.error(f"--sponge {args.sponge} / --window-periods {args.window_periods}: both "
                 f"must be > 0")
    margin = 0.0 if args.sponge else reflection_margin(RAMP, PERIOD, args.margin_periods)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    slow = float(group_velocity(0.5 * PERIOD, DEPTH))
    t0, t1, _ = clean_window([PERIOD], DEPTH, GAUGES.max(), 1.0, RAMP, slow_speed=slow,
                             duration=args.window_periods * PERIOD)
    print(f"window {t0:.3f}-{t1:.3f} s, gauges {GAUGES.min():g}-{GAUGES.max():g} m, "
          f"dx = {args.dx:g} m, numerics {numerics or 'scene defaults'}, physics "
          f"{physics or 'scene defaults'}", flush=True)
    k_b, k_f = second_harmonic_wavenumbers(PERIOD, DEPTH)
    rows, summary = {}, {"dx_m": args.dx, "window_s": [t0, t1], "gauges_m": GAUGES.tolist(),
                         "margin_time_s": margin, "numerics": numerics, "physics": physics,
                         "sponge_wavelengths": args.sponge,
                         "window_periods": args.window_periods, "runs": {}}
    for order in (1, 2):
        result, wall, scene = run_order(order, args.dx, t1, args.threads, out, margin,
                                        numerics, physics, args.sponge)
        ds = xr.open_dataset(result.forces_path, decode_timedelta=False)
        t = ds.time.values
        inside = (t >= t0) & (t < t1)
        z = harmonic_amplitudes(t[inside], ds.gauge_elevation.values[:, inside],
                                [1 / PERIOD, 2 / PERIOD])
        bound, free = bound_and_free(GAUGES, z[:, 1], k_b, k_f)
        m = modulation(np.abs(z[:, 1]))
        m_fit = beat_modulation(bound, free)
        rows[order] = z
        m_first = modulation(np.abs(z[:, 0]))
        summary["runs"][order] = {
            "modulation": m, "fitted_modulation": m_fit,
            # the primary's own swing along the gauges: a reflection in the window shows here
            "first_harmonic_modulation": m_first,
            # |Z2| / |Z1|^2: the bound harmonic follows the local primary squared (Stokes), so
            # this ratio's swing is the free harmonic's beat less the primary's decay
            "normalised_modulation": modulation(np.abs(z[:, 1]) / np.abs(z[:, 0]) ** 2),
            "bound_amplitude_m": abs(bound), "free_amplitude_m": abs(free),
            "first_harmonic_mean_m": float(np.abs(z[:, 0]).mean()),
            "second_harmonic_mean_m": float(np.abs(z[:, 1]).mean()),
            "wall_seconds": wall, "steps": result.steps,
            "flume_length_m": scene.walls[0].vertices[1][0]}
        print(f"order {order}: |Z1| mean {np.abs(z[:, 0]).mean() * 1e3:.2f} mm (modulation "
              f"{m_first:.3f}), |Z2| "
              f"{np.abs(z[:, 1]).min() * 1e3:.2f}-{np.abs(z[:, 1]).max() * 1e3:.2f} mm, "
              f"modulation {m:.3f}; fit: bound {abs(bound) * 1e3:.2f} mm, free "
              f"{abs(free) * 1e3:.2f} mm, beat modulation {m_fit:.3f}; wall {wall:.0f} s",
              flush=True)
    ratio = summary["runs"][2]["modulation"] / summary["runs"][1]["modulation"]
    theory, a2, free_theory = theory_first_order(GAUGES)
    fitted_ratio = (summary["runs"][2]["fitted_modulation"]
                    / summary["runs"][1]["fitted_modulation"])
    normalised_ratio = (summary["runs"][2]["normalised_modulation"]
                        / summary["runs"][1]["normalised_modulation"])
    summary.update(modulation_ratio=ratio, passed=bool(ratio <= 0.5),
                   normalised_modulation_ratio=normalised_ratio,
                   fitted_modulation_ratio=fitted_ratio,
                   passed_fitted=bool(fitted_ratio <= 0.5),
                   theory={"bound_amplitude_m": a2, "free_amplitude_first_order_m": free_theory,
                           "modulation_first_order": modulation(theory),
                           "fitted_modulation_first_order": beat_modulation(a2, free_theory)})
    print(f"modulation order 2 / order 1 = {ratio:.3f} ({'PASS' if ratio <= 0.5 else 'FAIL'}: "
          f"<= 0.5); theory: bound a2 = {a2 * 1e3:.2f} mm, free (order 1) "
          f"{free_theory * 1e3:.2f} mm, modulation {modulation(theory):.3f} (order 1), 0 "
          f"(order 2)")
    print(f"fitted beat modulation order 2 / order 1 = {fitted_ratio:.3f} "
          f"({'PASS' if fitted_ratio <= 0.5 else 'FAIL'}: <= 0.5)")
    print(f"modulation of |Z2| / |Z1|^2, order 2 / order 1 = {normalised_ratio:.3f} "
          f"({'PASS' if normalised_ratio <= 0.5 else 'FAIL'}: <= 0.5)")
    lines = ["x_m,Z1_order1_m,Z2_order1_m,Z1_order2_m,Z2_order2_m,Z2_theory_order1_m"]
    for i, x in enumerate(GAUGES):
        lines.append(f"{x:.3f},{abs(rows[1][i, 0]):.6g},{abs(rows[1][i, 1]):.6g},"
                     f"{abs(rows[2][i, 0]):.6g},{abs(rows[2][i, 1]):.6g},{theory[i]:.6g}")
    (out / "harmonics.csv").write_text("\n".join(lines) + "\n")
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")

    fig, ax = style.figure(height=2.8)
    xs = np.linspace(GAUGES.min(), GAUGES.max(), 200)
    ax.plot(xs, 1e3 * theory_first_order(xs)[0], color=style.COLORS["black"], ls="--",
            label="theory, first order")
    ax.axhline(1e3 * a2, color=style.COLORS["grey"], ls=":", label="theory, second order "
               "(bound only)")
    ax.plot(GAUGES, 1e3 * np.abs(rows[1][:, 1]), "o-", color=style.OURS_ALT,
            label=f"SPH, first order (modulation {summary['runs'][1]['modulation']:.2f})")
    ax.plot(GAUGES, 1e3 * np.abs(rows[2][:, 1]), "s-", color=style.OURS,
            label=f"SPH, second order (modulation {summary['runs'][2]['modulation']:.2f})")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("second-harmonic amplitude (mm)")
    ax.set_title(f"d = {DEPTH:g} m, H = {HEIGHT:g} m, T = {PERIOD:g} s, dx = {args.dx:g} m: "
                 f"modulation ratio {ratio:.2f}")
    ax.legend(loc="best")
    style.save(fig, out / "second_order")
    return 0 if ratio <= 0.5 else 1


if __name__ == "__main__":
    sys.exit(main())
