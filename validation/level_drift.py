"""Does the flume keep its water level under waves? The level drift and the density diffusion.

The paper's breakwater at d = 0.326 m, H = 0.08 m, T = 1.3 s (quasi-standing waves, no
overtopping: the crest is 0.24 m above the still water), run once per density-diffusion
coefficient δ (``physics.density_diffusion``; default 0.1, 0.02, 0) and form
(``physics.density_diffusion_form``: hydrostatic, renormalized; δ = 0 once) with a snapshot
every wave period. From each snapshot (``sphflume.validation.level``):

- the flume-mean level: the mean over 0.3-4.3 m of the highest particle in each column of
  2 dx, as its change from t = 0 (mm). Waves carry no net area along the flume, so a steady
  fall is the fluid's area shrinking; the fluid volume Σ m/ρ is printed beside it;
- in the interior (0.5 < x < 3.4 m; z more than 2h above the bed and 2h below the wave
  troughs, so that no wall or free surface is within the kernel's reach) the mean continuity
  density ρ and summation density Σ m W, both / ρ0: their difference changes only through
  what the continuity equation does not contain, here the density diffusion;
- the bed row: particles less than dx above the bed over 0.5-3.4 m per dx of bed (1 on the
  initial lattice; ``sphflume.validation.level.bed_row_fill``). It rises as the bed row takes
  in particles from the row above.

Reported per run: the level change at the end, its rate fitted over [--fit-from, end] (mm/s),
the interior Σ m W − ρ change, the mean wall force over 5 s from --fit-from and over the last
5 s, wall seconds, escaped particles. No pass/fail criterion: the
measurement behind docs/scene.md (``density_diffusion``).

Usage: python validation/level_drift.py [--dx 0.04] [--end-time 20] [--delta 0.1 0.02 0]
                                        [--forms hydrostatic renormalized]
                                        [--physics KEY=VALUE ...] [--numerics KEY=VALUE ...]
                                        [--threads 1] [--jobs 2]
                                        [--out validation/out/level_drift] [--replot]
Numerics default to config/fast.yaml's (Verlet, CFL 0.3, float32 pairs). Writes scene_*.yaml,
forces_*.nc, snapshots, level.csv, summary.json, level_drift.png/pdf and level_drift_bed.png/pdf
(particles near the bed at the start and the end) into --out.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr
import yaml

from sphflume.plots import style
from sphflume.scene import write_scene
from sphflume.scene.breakwater import composite_breakwater
from sphflume.sph.kernel import SUPPORT
from sphflume.validation.level import bed_row_fill, flume_mean_level, interior, summation_density
from sphflume.validation.waves import add_field_argument, key_values, run_flume

DEPTH, HEIGHT, PERIOD = 0.326, 0.08, 1.3
LEVEL_X = (0.3, 4.3)          # columns for the flume-mean level (paddle face to the berm's end)
INTERIOR_X = (0.5, 3.4)       # before the mound's toe (3.62 m)
#: config/fast.yaml's numerics (Verlet, CFL 0.3, float32 pairs), read from the file itself
FAST_NUMERICS = yaml.safe_load(
    (Path(__file__).resolve().parents[1] / "config" / "fast.yaml").read_text())["resolution"]
RHO0 = 1000.0


FORMS = ("hydrostatic", "renormalized")


def run_key(form: str, delta: float) -> str:
    """A run's name: the diffusion form and δ ("delta0" for δ = 0: no diffusion, no form)."""
    return f"delta{delta:g}" if delta == 0 else f"{form}_delta{delta:g}"


def run_label(form: str, delta: float) -> str:
    return "δ = 0" if delta == 0 else f"{form}, δ = {delta:g}"


def scene_for(dx: float, form: str, delta: float, end_time: float, numerics: dict,
              physics: dict):
    # one snapshot per wave period: every one at the same phase of the wave, whose standing
    # pattern would otherwise alias into the level (sampled every 1 s: a 2.6 s swing of 5 mm)
    snapshots = [float(t) for t in np.arange(0.0, end_time + 1e-9, PERIOD)]
    return composite_breakwater(DEPTH, HEIGHT, PERIOD, dx, end_time=end_time,
                                name=f"level_drift_{run_key(form, delta)}",
                                physics={**physics, "density_diffusion": delta,
                                         "density_diffusion_form": form},
                                numerics=numerics,
                                run={"snapshot_times": snapshots, "snapshot_windows": []},
                                warn=False)


def _run(args):
    path, out, threads = args
    run_flume(path, out, threads, label=f"{Path(path).stem}: ")


def measure(snapshots: xr.Dataset, dx: float, h: float) -> pd.DataFrame:
    """Per snapshot: t, level (m), interior continuity and summation densities / rho0."""
    z_lo = SUPPORT * h + 0.25 * dx
    z_hi = DEPTH - 0.5 * HEIGHT - SUPPORT * h
    mass = RHO0 * dx * dx
    rows = []
    for i in range(snapshots.sizes["snapshot"]):
        x = snapshots.x[i].values
        z = snapshots.z[i].values
        rho = snapshots.rho[i].values
        inner = interior(x, z, *INTERIOR_X, z_lo, z_hi)
        sums = summation_density(x, z, mass, h, inner)
        rows.append({"time_s": float(snapshots.time[i]),
                     "level_m": flume_mean_level(x, z, *LEVEL_X, 2.0 * dx),
                     "fluid_volume_m2": float(np.nansum(mass / rho)),
                     "interior_particles": int(inner.size),
                     "interior_density": float(np.mean(rho[inner]) / RHO0),
                     "interior_summation_density": float(np.mean(sums) / RHO0),
                     "bed_row_fill": bed_row_fill(x, z, *INTERIOR_X, 0.0, dx)})
    frame = pd.DataFrame(rows)
    frame["level_change_mm"] = 1000.0 * (frame.level_m - frame.level_m.iloc[0])
    gap = frame.interior_summation_density - frame.interior_density
    frame["packing_excess"] = gap - gap.iloc[0]
    return frame


def summarise(frame: pd.DataFrame, fit_from: float) -> dict:
    late = frame[frame.time_s >= fit_from - 1e-9]
    rate = float(np.polyfit(late.time_s, late.level_change_mm, 1)[0]) if len(late) > 1 \
        else float("nan")
    return {"level_change_end_mm": float(frame.level_change_mm.iloc[-1]),
            "level_rate_mm_per_s": rate,
            "packing_excess_end": float(frame.packing_excess.iloc[-1]),
            "bed_row_fill_end": float(frame.bed_row_fill.iloc[-1]),
            "fluid_volume_change_rel": float(frame.fluid_volume_m2.iloc[-1]
                                             / frame.fluid_volume_m2.iloc[0] - 1.0)}


def plot(frames: dict, dx: float, numerics: dict, out: Path) -> None:
    fig, (ax1, ax2, ax3) = style.figure(1, 3, height=3.6, width=1.25 * style.WIDTH)
    deltas = sorted({delta for _, delta in frames}, reverse=True)
    colours = {delta: style.CYCLE[i % len(style.CYCLE)] for i, delta in enumerate(deltas)}
    for (form, delta), frame in frames.items():
        look = dict(marker="o" if form == FORMS[0] or delta == 0 else "s", ms=3,
                    color=colours[delta], ls="-" if form == FORMS[0] or delta == 0 else "--",
                    label=run_label(form, delta))
        ax1.plot(frame.time_s, frame.level_change_mm, **look)
        ax2.plot(frame.time_s, 100.0 * frame.packing_excess, **look)
        ax3.plot(frame.time_s, frame.bed_row_fill, **look)
    ax1.axhline(0.0, color=style.COLORS["grey"], lw=0.8)
    ax1.set(xlabel="t (s)", ylabel="flume-mean level change (mm)",
            title="level (top particle per 2 dx column)")
    ax2.axhline(0.0, color=style.COLORS["grey"], lw=0.8)
    ax2.set(xlabel="t (s)", ylabel="change of (Σ m W − ρ) / ρ0 (%)",
            title="interior packing ρ does not see")
    ax3.axhline(1.0, color=style.COLORS["grey"], lw=0.8)
    ax3.set(xlabel="t (s)", ylabel="particles per dx of bed, z < dx",
            title=f"bed row, x {INTERIOR_X[0]}-{INTERIOR_X[1]} m")
    ax1.legend()
    style.note(fig, f"Breakwater d = {DEPTH} m, H = {HEIGHT} m, T = {PERIOD} s, dx = {dx} m; "
                    f"numerics {numerics}; validation/level_drift.py")
    style.save(fig, out / "level_drift")


def plot_bed(snapshots: dict, frames: dict, dx: float, out: Path) -> None:
    """Particles near the bed (x 1-2 m, z < 4 dx) at t = 0 and at the last snapshot, one row
    per run, coloured by pressure, with the run's final bed-row fill from ``frames``: the bed
    row filling up."""
    keys = list(snapshots)
    fig, axes = style.figure(len(keys) + 1, 1, height=1.3 * (len(keys) + 1), sharex=True,
                             squeeze=False)
    panels = [(keys[0], 0, "t = 0")] + [(k, -1, None) for k in keys]
    for ax, (key, i, title) in zip(axes[:, 0], panels):
        snaps = snapshots[key]
        x, z, p = (snaps[v][i].values for v in ("x", "z", "p"))
        near = (x > 1.0) & (x < 2.0) & (z < 4.0 * dx)
        dots = ax.scatter(x[near], z[near], c=p[near], s=12, cmap="viridis", vmin=0.0,
                          vmax=RHO0 * 9.81 * DEPTH)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.axhline(dx, color=style.COLORS["grey"], lw=0.6, ls=":")
        ax.set(ylim=(-0.2 * dx, 4.0 * dx), ylabel="z (m)",
               title=title or f"{run_label(*key)}, t = {float(snaps.time[i]):.1f} s "
                              f"(bed row {frames[key].bed_row_fill.iloc[-1]:.2f} per dx)")
        ax.set_aspect("equal")
    axes[-1, 0].set_xlabel("x (m)")
    fig.colorbar(dots, ax=axes[:, 0], label="p (Pa)", shrink=0.8)
    style.note(fig, f"dx = {dx} m; dotted: z = dx, the bed row's top; validation/level_drift.py")
    style.save(fig, out / "level_drift_bed")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.04)
    ap.add_argument("--end-time", type=float, default=20.0)
    ap.add_argument("--delta", type=float, nargs="+", default=[0.1, 0.02, 0.0])
    ap.add_argument("--forms", nargs="+", choices=FORMS, default=list(FORMS),
                    help="density diffusion forms (physics.density_diffusion_form)")
    add_field_argument(ap, "numerics", "a numerics field of the scene (replaces the fast "
                                       "defaults)")
    add_field_argument(ap, "physics", "a physics field of the scene besides density_diffusion "
                                      "(e.g. density_diffusion_form=renormalized)")
    ap.add_argument("--fit-from", type=float, default=5.0,
                    help="start of the level-rate fit, s (after the lattice's first relaxation)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2, help="runs at once")
    ap.add_argument("--out", default="validation/out/level_drift")
    ap.add_argument("--replot", action="store_true", help="measure and plot existing runs")
    args = ap.parse_args(argv)
    if not args.dx > 0 or not args.end_time > args.fit_from:
        ap.error(f"need --dx > 0 and --end-time > --fit-from ({args.fit_from}), got "
                 f"--dx {args.dx}, --end-time {args.end_time}")
    if any(d < 0 for d in args.delta):
        ap.error(f"--delta values must be >= 0, got {args.delta}")
    numerics = key_values(ap, "--numerics", args.numerics) or dict(FAST_NUMERICS)
    physics = key_values(ap, "--physics", args.physics)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    runs = {}  # key -> (form, delta); delta = 0 once, whatever the forms
    for form in args.forms:
        for delta in args.delta:
            runs.setdefault(run_key(form, delta), (form, delta))
    tasks = []
    for key, (form, delta) in runs.items():
        scene = scene_for(args.dx, form, delta, args.end_time, numerics, physics)
        path = out / f"scene_{key}.yaml"
        write_scene(scene, path)
        tasks.append((str(path), str(out / f"forces_{key}.nc"), args.threads))
    if not args.replot:  # wall time and escapes are read back from each forces.nc below
        with multiprocessing.get_context("spawn").Pool(min(args.jobs, len(tasks))) as pool:
            pool.map(_run, tasks)
    h = scene.numerics.h_factor * args.dx  # the same for every delta
    frames, summary = {}, {"dx_m": args.dx, "end_time_s": args.end_time, "numerics": numerics,
                           "physics": physics,
                           "fit_from_s": args.fit_from, "runs": {}}
    rows, bed = [], {}
    for key, (form, delta) in runs.items():
        snaps = xr.open_dataset(out / f"forces_{key}_snapshots.nc")
        frame = measure(snaps, args.dx, h)
        bed[(form, delta)] = snaps[["x", "z", "p"]].isel(snapshot=[0, -1]).load()
        snaps.close()
        frames[(form, delta)] = frame
        run = summarise(frame, args.fit_from)
        forces = xr.open_dataset(out / f"forces_{key}.nc")
        force = forces.wall_force.sel(panel="wall")
        early = force.sel(time=slice(args.fit_from, args.fit_from + 5.0)).mean().item()
        late = force.sel(time=slice(args.end_time - 5.0, args.end_time)).mean().item()
        run.update(mean_wall_force_early_N_per_m=float(early),
                   mean_wall_force_late_N_per_m=float(late),
                   wall_seconds=float(forces.attrs.get("wall_seconds", np.nan)),
                   escaped=int(forces.attrs.get("escaped_total", -1)),
                   particles=int(forces.attrs.get("n_fluid", 0)))
        forces.close()
        summary["runs"][key] = dict(density_diffusion_form=form, density_diffusion=delta,
                                    **run)
        rows.append(frame.assign(density_diffusion_form=form, density_diffusion=delta))
        print(f"{run_label(form, delta)}: level {run['level_change_end_mm']:+.1f} mm at "
              f"{frame.time_s.iloc[-1]:.1f} s ({run['level_rate_mm_per_s']:+.3f} mm/s from "
              f"{args.fit_from:g} s), interior packing excess "
              f"{100 * run['packing_excess_end']:+.2f} %, bed row "
              f"{run['bed_row_fill_end']:.2f} per dx, fluid volume "
              f"{100 * run['fluid_volume_change_rel']:+.3f} %, mean wall force "
              f"{run['mean_wall_force_early_N_per_m']:.1f} N/m over {args.fit_from:g}-"
              f"{args.fit_from + 5:g} s, {run['mean_wall_force_late_N_per_m']:.1f} N/m over the "
              f"last 5 s, {run['particles']} particles, "
              f"{run['escaped']} escaped, {run['wall_seconds']:.0f} s", flush=True)
    pd.concat(rows).to_csv(out / "level.csv", index=False, float_format="%.6g")
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    plot(frames, args.dx, numerics, out)
    plot_bed(bed, frames, args.dx, out)
    print(f"wrote {out}/level.csv, summary.json, level_drift.png/pdf, level_drift_bed.png/pdf")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
