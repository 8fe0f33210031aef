"""Reliability in the wall's toe corner (issue #3 guards, #7 fast numerics): the broken-wave
case d = 0.206 m, H = 0.12 m at dx = 14 mm with config/fast.yaml's numerics (Verlet, CFL
0.3, float32 pairs), 8 s, one thread, under the Verlet variants that decide whether a
particle in the corner between the berm and the wall leaves the density range.

In a trough the water over the almost-dry berm is one particle row thick; the row's last
particle sits in the corner with the wall beside it and the berm below it. Until 2026-12-24
the walls' limit on a drop's expansion (sph/equations.py, drop_expansion_limit) was a switch
at rest density: that particle went in and out of it every step, and the leapfrog grew the
two-step forcing until the particle left the density range at 5.66 s. This script runs, for
an Euler step every 10 and every 40 steps, with the damping terms lagged to t_{n-1} and at
t_n, the run at CFL 0.3 and its noise twin at 0.3001, and tabulates steps, wall time and
every escape (time, particle, position, as the run logged it); it fails (exit 1) if a run
lost a particle to the density range:

    python validation/toe_corner.py --run [--jobs 2] [--end-time 8]
    python validation/toe_corner.py            # tabulate what --out holds

Writes, under --out (default validation/out/toe_corner), one directory per run (scene.yaml,
forces.nc, run.log) and toe_corner.csv / toe_corner.md.
"""
from __future__ import annotations

import argparse
import re
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))
from time_step import escaped, scene_and_run  # noqa: E402  (the same scene, run, escapes)

CASE = (0.206, 0.12)
DX = 0.014
#: (Euler step every N steps, damping terms lagged, CFL)
VARIANTS = tuple((every, lagged, cfl) for every in (10, 40) for lagged in (True, False)
                 for cfl in (0.3, 0.3001))
#: the solver's escape line: "t = 5.66858 s, step 24265: 1 fluid particle(s) left ...: #4236
#: at (4.348, 0.1961); ..."
ESCAPE_LINE = re.compile(r"t = ([0-9.]+) s, step \d+: \d+ fluid particle\(s\) (left [^:]+): (.*?); "
                         r"\d+ escaped in all")


def run_dir(out: Path, every: int, lagged: bool, cfl: float) -> Path:
    return out / f"euler{every}_{'lagged' if lagged else 'tn'}_cfl{cfl:g}"


def run_one(out: Path, every: int, lagged: bool, cfl: float, end_time: float) -> Path:
    """Scene and run of one variant through the command line (as a user would)."""
    where = run_dir(out, every, lagged, cfl)
    where.mkdir(parents=True, exist_ok=True)
    if (where / "forces.nc").exists():
        return where
    scene_and_run(where, *CASE, DX, end_time,
                  dict(integrator="verlet", cfl=cfl, pair_precision="float32",
                       verlet_euler_every=every, verlet_lagged_damping=lagged))
    return where


def escapes(where: Path) -> str:
    """The run's escapes as logged: 'time s: reason: particles' joined by ' | '."""
    text = (where / "run.log").read_text() if (where / "run.log").exists() else ""
    return " | ".join(f"{m.group(1)} s: {m.group(2)}: {m.group(3)}"
                      for m in ESCAPE_LINE.finditer(text))


def table(out: Path) -> pd.DataFrame:
    rows = []
    for every, lagged, cfl in VARIANTS:
        where = run_dir(out, every, lagged, cfl)
        if not (where / "forces.nc").exists():
            continue
        with xr.open_dataset(where / "forces.nc", decode_timedelta=False) as ds:
            steps, wall = int(ds.attrs["steps"]), float(ds.attrs["wall_seconds"])
            end = float(ds.time.values[-1])
        n_escaped, kinds = escaped(where)
        rows.append({"euler_every": every, "lagged_damping": lagged, "cfl": cfl,
                     "end_time_s": end, "steps": steps, "wall_seconds": round(wall, 1),
                     "escaped": n_escaped, "escaped_kinds": kinds, "escapes": escapes(where)})
    return pd.DataFrame(rows)


def markdown(df: pd.DataFrame) -> str:
    d, H = CASE
    lines = [f"Toe corner: d = {d:g} m, H = {H:g} m, dx = {DX * 1000:g} mm, Verlet, float32 "
             "pairs, one thread (validation/toe_corner.py)", "",
             "| Euler every | damping | CFL | simulated (s) | steps | wall (s) | escaped | "
             "escapes (time: reason: particle at position) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in df.itertuples():
        lines.append(f"| {r.euler_every} | {'t_n-1' if r.lagged_damping else 't_n'} | "
                     f"{r.cfl:g} | {r.end_time_s:g} | {r.steps:,} | {r.wall_seconds:g} | "
                     f"{r.escaped} | {r.escapes or '–'} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", action="store_true", help="run the missing variants first")
    ap.add_argument("--jobs", type=int, default=2, help="runs side by side (one thread each)")
    ap.add_argument("--end-time", type=float, default=8.0, help="simulated time, s")
    ap.add_argument("--out", type=Path, default=Path("validation/out/toe_corner"))
    args = ap.parse_args(argv)
    if args.run:
        with ThreadPoolExecutor(args.jobs) as pool:
            list(pool.map(lambda v: run_one(args.out, *v, args.end_time), VARIANTS))
    df = table(args.out)
    if df.empty:
        print(f"no runs under {args.out}: run with --run first", file=sys.stderr)
        return 1
    df.to_csv(args.out / "toe_corner.csv", index=False)
    (args.out / "toe_corner.md").write_text(markdown(df))
    print(markdown(df))
    # the check: no particle out of the density range (a splash over the rear tank's end wall
    # is counted, not a failure of the numerics)
    lost = df[df.escaped_kinds.str.contains("density")]
    if not lost.empty:
        print(f"FAIL: {len(lost)} of {len(df)} runs lost particles to the density range",
              file=sys.stderr)
        return 1
    print(f"ok: none of {len(df)} runs lost a particle to the density range")
    return 0


if __name__ == "__main__":
    sys.exit(main())
