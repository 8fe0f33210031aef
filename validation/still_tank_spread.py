"""How much issue #3's still-tank check moves with the set-up (honest numbers for its 3 %):
the still tank of ``tests/test_sph_core.py`` (1.0 x 0.4 m, dx = 0.02 m, 0.5 s settle, run,
then 0.5 s of metrics; ``sphflume.validation.tanks``) over six set-ups that differ only in
the tank's width (0.96 / 0.98 / 1.0 / 1.04 m) and the run time before the metrics (1.6 /
2.0 / 2.2 / 2.4 s), for each wall model in MODELS. The water settles into a slightly
different particle arrangement in each, and the check reads one probe line: the spread of
its maximum relative pressure error over the six is the check's noise.

    python validation/still_tank_spread.py --run --jobs 2   # 24 runs of ~65 s, one thread each
    python validation/still_tank_spread.py                   # tabulate and plot what --out holds

Writes, under --out (default validation/out/still_tank_spread): one JSON per run,
still_tank_spread.csv / .md (one row per model and set-up, then the medians) and
still_tank_spread.png / .pdf.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd

HERE = Path(__file__).resolve().parent

#: (width m, run time s) of the set-ups; (1.0, 2.0) is the test's
SETUPS = ((1.0, 2.0), (1.0, 1.6), (1.0, 2.4), (0.96, 2.0), (1.04, 2.0), (0.98, 2.2))
#: wall models (SolverParams fields): the default and the wall options of docs/scene.md
MODELS = {
    "default": {},
    "barrier_range_0.3": dict(barrier_range_dx=0.3),
    "ghost_row_sum": dict(ghost_row_sum=True),
    "all_three": dict(barrier_range_dx=0.3, ghost_row_sum=True, wall_corner_terms=True,
                      concave_corner_terms=True),
    # the initial lattice jittered (numerics.lattice_jitter; 2026-12-25), three seeds
    "jitter_0.02": dict(lattice_jitter=0.02),
    "jitter_0.02_seed1": dict(lattice_jitter=0.02, lattice_seed=1),
    "jitter_0.02_seed2": dict(lattice_jitter=0.02, lattice_seed=2),
}
PRESSURE_TARGET = 0.03   # issue #3: within 3 % below the top two rows
SPEED_TARGET = 0.02      # issue #3: max speed under 2 % of sqrt(g h)


def run_one(model: str, width: float, run_time: float, path: Path) -> None:
    """One still tank; its metrics as JSON at ``path``."""
    from sphflume.validation import tanks
    _, _, m = tanks.settled_still_tank_metrics(width=width, run_time=run_time, **MODELS[model])
    path.write_text(json.dumps({
        "model": model, "width_m": width, "run_time_s": run_time,
        "max_pressure_error": m.max_pressure_error,
        "max_pressure_error_plain": m.max_pressure_error_plain,
        "max_speed_m_per_s": m.max_speed, "speed_ratio": m.max_speed / m.reference_speed,
        "zero_pressure_level_m": m.zero_pressure_level, "escaped": m.escaped,
        "crossed_walls": m.crossed_walls}))


def run_all(out: Path, jobs: int, models=None) -> None:
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    todo = [(model, w, t) for model in (models or MODELS) for w, t in SETUPS]

    def launch(item):
        model, w, t = item
        path = out / f"{model}_w{w:g}_t{t:g}.json"
        subprocess.run([sys.executable, __file__, "--one", model, str(w), str(t), str(path)],
                       check=True, env=env)
        print(f"{model} width {w:g} m, run {t:g} s: done", flush=True)

    with ThreadPoolExecutor(jobs) as pool:
        list(pool.map(launch, todo))


def tabulate(out: Path) -> pd.DataFrame:
    rows = [json.loads(p.read_text()) for p in sorted(out.glob("*.json"))]
    if not rows:
        raise SystemExit(f"no runs under {out}: run with --run first")
    df = pd.DataFrame(rows).sort_values(["model", "width_m", "run_time_s"])
    df["pressure_ok"] = df.max_pressure_error <= PRESSURE_TARGET
    df["speed_ok"] = df.speed_ratio < SPEED_TARGET
    df.to_csv(out / "still_tank_spread.csv", index=False, float_format="%.5g")
    lines = ["| model | width (m) | run (s) | pressure error | plain Shepard | max speed / sqrt(gh) |",
             "|---|---|---|---|---|---|"]
    for r in df.itertuples():
        lines.append(f"| {r.model} | {r.width_m:g} | {r.run_time_s:g} | "
                     f"{100 * r.max_pressure_error:.1f} % | {100 * r.max_pressure_error_plain:.1f} % "
                     f"| {100 * r.speed_ratio:.2f} % |")
    lines += ["", "| model | median pressure error (range) | set-ups within 3 % | median speed "
              "ratio (range) | set-ups under 2 % | set-ups meeting both |",
              "|---|---|---|---|---|---|"]
    for model, g in df.groupby("model"):
        e, s = 100 * g.max_pressure_error, 100 * g.speed_ratio
        lines.append(f"| {model} | {e.median():.1f} % ({e.min():.1f}–{e.max():.1f}) | "
                     f"{int(g.pressure_ok.sum())} of {len(g)} | {s.median():.2f} % "
                     f"({s.min():.2f}–{s.max():.2f}) | {int(g.speed_ok.sum())} of {len(g)} | "
                     f"{int((g.pressure_ok & g.speed_ok).sum())} of {len(g)} |")
    (out / "still_tank_spread.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return df


def plot(df: pd.DataFrame, out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for k, (model, g) in enumerate(df.groupby("model")):
        label = [f"{w:g} m, {t:g} s" for w, t in zip(g.width_m, g.run_time_s)]
        ax.scatter(100 * g.max_pressure_error, 100 * g.speed_ratio, label=model, s=40,
                   marker="osD^v<>p"[k % 8])
        for xv, yv, text in zip(100 * g.max_pressure_error, 100 * g.speed_ratio, label):
            ax.annotate(text, (xv, yv), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.axvline(100 * PRESSURE_TARGET, color="0.5", ls="--", lw=0.8)
    ax.axhline(100 * SPEED_TARGET, color="0.5", ls="--", lw=0.8)
    ax.set_xlabel("max relative pressure error below the top two rows (%)")
    ax.set_ylabel("largest particle speed / sqrt(g h) (%)")
    ax.set_title("Still tank 1.0 x 0.4 m, dx = 0.02 m: six set-ups per wall model\n"
                 "(dashed: issue #3's targets; points: tank width, run time)", fontsize=9)
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(out / f"still_tank_spread.{ext}", dpi=150)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", action="store_true", help="run the tanks (else tabulate)")
    ap.add_argument("--jobs", type=int, default=2, help="runs side by side (one thread each)")
    ap.add_argument("--out", type=Path, default=HERE / "out" / "still_tank_spread")
    ap.add_argument("--models", nargs="+", choices=sorted(MODELS), default=None,
                    help="with --run: only these models (default: all)")
    ap.add_argument("--one", nargs=4, metavar=("MODEL", "WIDTH", "RUN_TIME", "JSON"),
                    help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one:
        model, width, run_time, path = args.one
        run_one(model, float(width), float(run_time), Path(path))
        return
    if args.run:
        run_all(args.out, args.jobs, args.models)
    df = tabulate(args.out)
    plot(df, args.out)


if __name__ == "__main__":
    main()
