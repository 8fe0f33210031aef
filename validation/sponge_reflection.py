"""How much a damping zone (sponge layer) reflects: a flat flume ending in a sponge.

A flat flume (h = 0.326 m, T = 1.3 s, the study's regular wave; --height and --dx), the
paddle with its active absorption, gauges every 0.2 m from half a wavelength to 1.5
wavelengths, then a gap of a quarter wavelength, then the sponge ramping up (beta = strength
s^power, s from 0 to 1; docs/scene.md "sponges") over --zone-lengths wavelengths to the end
wall. One run per (zone length, strength); strength 0 is the same flume with a bare end wall
(the reference: total reflection). Incident and reflected heights from the gauges (Mansard &
Funke 1980, least squares at omega; waves.reflection.separate) over --window, after the
reflection has come back from the zone and the paddle's absorption has answered it; the
reflection coefficient Kr = H_R / H_I is reported with the incident height against the
target, the run's particles, steps and wall time.

Usage: python validation/sponge_reflection.py [--dx 0.04] [--height 0.08]
                                             [--zone-lengths 1.0] [--strengths 0 1 2 4 8 16]
                                             [--power 2] [--end-time 24] [--window 14 24]
                                             [--threads N] [--out validation/out/sponge]
Writes L<length>_s<strength>/scene.yaml and forces.nc, reflection.csv, summary.json and
sponge_reflection.png (and .pdf) into --out.
"""
from __future__ import annotations

import argparse
import json
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.ticker import NullFormatter

from sphflume.plots import style
from sphflume.validation.sponge import DEPTH, PERIOD, reflection_run


def plot_reflection(table: pd.DataFrame, stem, dx: float, height: float, power: float):
    """Kr against the strength over omega, one line per zone length, the bare end wall's Kr
    dashed; written as ``stem``.png and .pdf."""
    fig, ax = style.figure(1, 1, height=3.8, width=5.6)
    omega = 2.0 * np.pi / PERIOD
    for zone, group in table.groupby("zone_wavelengths"):
        damped = group[group.strength_per_s > 0]
        ax.plot(damped.strength_per_s / omega, damped.reflection_coefficient, "o-",
                label=f"zone {zone:g} wavelength{'s' if zone != 1 else ''}")
        bare = group[group.strength_per_s == 0]
        if len(bare):
            ax.axhline(float(bare.reflection_coefficient.iloc[0]), ls="--", lw=0.8,
                       color=ax.lines[-1].get_color(), label=f"bare end wall ({zone:g} L flume)")
    ax.set_xscale("log")
    ticks = [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0]
    ax.set_xticks(ticks, [f"{v:g}" for v in ticks])
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel(rf"strength $\beta_{{max}}/\omega$ ($\omega$ = {omega:.2f} rad/s)")
    ax.set_ylabel(r"reflection coefficient $K_r = H_R/H_I$")
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=8)
    ax.set_title(f"Sponge at the end of a flat flume: h = {DEPTH:g} m, H = {height:g} m, "
                 f"T = {PERIOD:g} s, dx = {dx * 1e3:g} mm, $s^{{{power:g}}}$ ramp",
                 fontsize=9)
    style.save(fig, stem)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.04)
    ap.add_argument("--height", type=float, default=0.08)
    ap.add_argument("--zone-lengths", type=float, nargs="+", default=[1.0],
                    help="zone lengths in wavelengths")
    ap.add_argument("--strengths", type=float, nargs="+", default=[0.0, 1.0, 2.0, 4.0, 8.0, 16.0],
                    help="largest damping rates, 1/s (0: no sponge, a bare end wall)")
    ap.add_argument("--power", type=float, default=2.0)
    ap.add_argument("--end-time", type=float, default=24.0)
    ap.add_argument("--window", type=float, nargs=2, default=[14.0, 24.0])
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--out", type=Path, default=Path("validation/out/sponge"))
    args = ap.parse_args(argv)
    if not 0.0 <= args.window[0] < args.window[1] <= args.end_time:
        ap.error(f"--window: {args.window} must lie inside [0, --end-time = {args.end_time:g}] "
                 f"with start < end")
    if any(s < 0.0 for s in args.strengths) or any(z <= 0.0 for z in args.zone_lengths):
        ap.error("--strengths must be >= 0 and --zone-lengths > 0")
    args.out.mkdir(parents=True, exist_ok=True)
    warnings.filterwarnings("ignore", message=r".*H/dx = .* the wave is resolved by too few")
    rows = []
    for zone in args.zone_lengths:
        for strength in args.strengths:
            row = reflection_run(args.out / f"L{zone:g}_s{strength:g}", args.dx, args.height,
                                 zone, strength, args.power, args.end_time, args.window,
                                 args.threads)
            rows.append(row)
            print(", ".join(f"{k} {v:.4g}" for k, v in row.items()), flush=True)
    table = pd.DataFrame(rows)
    table.to_csv(args.out / "reflection.csv", index=False, float_format="%.5g")
    summary = {"dx_m": args.dx, "depth_m": DEPTH, "period_s": PERIOD, "height_m": args.height,
               "window_s": args.window, "end_time_s": args.end_time, "runs": rows}
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")

    plot_reflection(table, args.out / "sponge_reflection", args.dx, args.height, args.power)
    print(f"wrote {args.out / 'reflection.csv'}, summary.json, sponge_reflection.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
