"""Cost model: the study's measured runs projected to the paper's resolution (issue #7).

A run's cost is particles x steps x (seconds per particle-step):

- particles: counted exactly at the target spacing from the case's scene (the lattice the
  solver would fill; ``sphflume.scene.breakwater``);
- steps: the simulated time over the mean time step, the mean time step of the case's own run
  at the study's spacing scaled by (dx_target / dx_run)^DT_DX_EXPONENT;
- seconds per particle-step: measured at the target spacing on this machine by a short run of
  one case (``sphflume.flume.timing``) with 1 and with N threads; the cost per particle-step is
  flat in the particle count (README "Cost": within 1.09x from 10k to 160k), so one case's
  figure serves the matrix.

Beyond the threads measured, the speed-up on C cores is given as a range: the measured
efficiency held (S = C e_N, optimistic) and Amdahl's law with the serial fraction the
measurement implies (pessimistic: every loss at N threads counted as serial work). Nothing
beyond the measured thread counts is measured; the table says so.
"""
from __future__ import annotations

import math

import pandas as pd

#: mean time step ~ dx^DT_DX_EXPONENT: the acoustic bound dt = CFL h / (c0 + max viscous
#: term) with h = h_factor dx and c0 = coef sqrt(g d) independent of dx (Monaghan & Kos 1999);
#: measured over the convergence study's 4 dx (30-15 mm, 3 cases): 0.999, 1.003, 1.023
DT_DX_EXPONENT = 1.0

#: the paper's cost (Didier et al., section 3): 143 h on one core of an i7-2630QM for 86,236
#: particles and 40 s simulated
PAPER_HOURS = 143.0
PAPER_PARTICLES = 86236
#: the paper's particle counts across its matrix at dx = 3.97 mm (d = 0.186 ... 0.346 m)
PAPER_PARTICLE_RANGE = (47692, 91742)


def projected_steps(end_time: float, run_mean_dt: float, run_dx: float, target_dx: float,
                    exponent: float = DT_DX_EXPONENT) -> float:
    """Steps to simulate ``end_time`` seconds at ``target_dx``: end_time / (run_mean_dt
    (target_dx / run_dx)^exponent)."""
    if run_mean_dt <= 0 or run_dx <= 0 or target_dx <= 0:
        raise ValueError("mean time step and spacings must be > 0, got "
                         f"{run_mean_dt!r}, {run_dx!r}, {target_dx!r}")
    return end_time / (run_mean_dt * (target_dx / run_dx) ** exponent)


def serial_fraction(speedup: float, threads: int) -> float:
    """Amdahl's serial fraction s from a measured speed-up S on N threads:
    S = 1 / (s + (1 - s) / N)  =>  s = (N / S - 1) / (N - 1), clipped to [0, 1]."""
    if threads < 2:
        raise ValueError(f"a serial fraction needs a speed-up on >= 2 threads, got {threads}")
    return min(1.0, max(0.0, (threads / speedup - 1.0) / (threads - 1.0)))


def amdahl_speedup(cores: int, serial: float) -> float:
    """Amdahl's law: S(C) = 1 / (s + (1 - s) / C)."""
    return 1.0 / (serial + (1.0 - serial) / cores)


def speedup_range(cores: int, speedup: float, threads: int) -> tuple[float, float]:
    """(pessimistic, optimistic) speed-up on ``cores`` from a measured ``speedup`` on
    ``threads``: Amdahl with the implied serial fraction, and the measured efficiency held."""
    efficiency = speedup / threads
    return amdahl_speedup(cores, serial_fraction(speedup, threads)), cores * efficiency


def projection_table(runs: list[dict], timing: dict, target_dx: float, end_time: float,
                     cores: list[int]) -> pd.DataFrame:
    """One row per case: the study's run (dx, particles, steps, mean dt, solver seconds) and
    its projection to ``target_dx`` and ``end_time``.

    ``runs``: dicts with case, d_m, H_m, dx_m, n_fluid, steps, end_time_s, wall_seconds and
    n_fluid_target (the particle count at target_dx). ``timing``: the measurement
    (``sphflume.flume.timing.measure``): ``ns_per_particle_step`` by thread count (str or int
    keys) at target_dx.
    """
    ns = {int(k): float(v) for k, v in timing["ns_per_particle_step"].items()}
    if 1 not in ns:
        raise ValueError("the timing needs a one-thread measurement")
    most = max(ns)
    rows = []
    for r in runs:
        mean_dt = r["end_time_s"] / r["steps"]
        steps = projected_steps(end_time, mean_dt, r["dx_m"], target_dx)
        particle_steps = steps * r["n_fluid_target"]
        row = {"case": r["case"], "d_m": r["d_m"], "H_m": r["H_m"],
               "run_dx_m": r["dx_m"], "run_n_fluid": r["n_fluid"], "run_steps": r["steps"],
               "run_mean_dt_s": mean_dt, "run_solver_seconds": r["wall_seconds"],
               "target_dx_m": target_dx, "target_end_time_s": end_time,
               "n_fluid": r["n_fluid_target"], "steps": steps,
               "particle_steps": particle_steps, "mean_dt_s": end_time / steps}
        for threads, value in sorted(ns.items()):
            row[f"hours_{threads}_threads"] = particle_steps * value * 1e-9 / 3600.0
        if most > 1:
            speedup = ns[1] / ns[most]
            for c in cores:
                low, high = speedup_range(c, speedup, most)
                one = row["hours_1_threads"]
                row[f"hours_{c}_cores_amdahl"] = one / low
                row[f"hours_{c}_cores_efficiency_held"] = one / high
        rows.append(row)
    return pd.DataFrame(rows)


def matrix_totals(table: pd.DataFrame, cores: list[int]) -> dict[str, float]:
    """The whole matrix: core-hours on one thread (the sum), hours one case after the other on
    each measured thread count, and on a cluster with one node of C cores per case (all at
    once: the longest case; range Amdahl .. efficiency held)."""
    out = {"cases": int(len(table))}
    for col in table.columns:
        if col.startswith("hours_") and col.endswith("_threads"):
            out[f"sequential_{col}"] = float(table[col].sum())
    for c in cores:
        amdahl, held = f"hours_{c}_cores_amdahl", f"hours_{c}_cores_efficiency_held"
        if amdahl in table:
            out[f"cluster_{c}_cores_per_case_hours_max"] = float(table[amdahl].max())
            out[f"cluster_{c}_cores_per_case_hours_min"] = float(table[held].max())
    return out


def paper_ratio(ns_one_thread: float) -> float:
    """How many times the paper's cost per particle-step (143 h / (86,236 particles x 40 s /
    3.3e-5 s steps), about 4.9 us on one core) a measured one-thread cost is below it."""
    paper_ns = PAPER_HOURS * 3600.0 / (PAPER_PARTICLES * 40.0 / 3.3e-5) * 1e9
    return paper_ns / ns_one_thread if ns_one_thread > 0 else math.nan


def _hours(h: float) -> str:
    return f"{h:,.1f}" if h < 100 else f"{h:,.0f}"


def cost_markdown(table: pd.DataFrame, totals: dict, timing: dict, cores: list[int]) -> str:
    """The projection as Markdown: one row per case, the matrix's totals, and how it was made."""
    ns = {int(k): float(v) for k, v in timing["ns_per_particle_step"].items()}
    threads = sorted(ns)
    dx, end = float(table.target_dx_m.iloc[0]), float(table.target_end_time_s.iloc[0])
    head = ["case", "d (m)", "H (m)", "particles", "steps", "particle-steps"]
    head += [f"h, {k} thread{'s' if k > 1 else ''}" for k in threads]
    head += [f"h, {c} cores" for c in cores if f"hours_{c}_cores_amdahl" in table]
    lines = [f"## Cost at dx = {dx * 1e3:g} mm, {end:g} s simulated (projected)", "",
             "| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for r in table.itertuples(index=False):
        row = r._asdict()
        cells = [row["case"], f"{row['d_m']:g}", f"{row['H_m']:g}", f"{row['n_fluid']:,}",
                 f"{row['steps']:.3g}", f"{row['particle_steps']:.3g}"]
        cells += [_hours(row[f"hours_{k}_threads"]) for k in threads]
        cells += [f"{_hours(row[f'hours_{c}_cores_efficiency_held'])}–"
                  f"{_hours(row[f'hours_{c}_cores_amdahl'])}"
                  for c in cores if f"hours_{c}_cores_amdahl" in row]
        lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    spread = timing.get("ns_per_particle_step_range", {})

    def sequential(k):
        total = totals[f"sequential_hours_{k}_threads"]
        text = f"{_hours(total)} h on {k} thread{'s' if k > 1 else ''}"
        low, high = spread.get(str(k), (ns[k], ns[k]))
        if high > low:  # the passes' range of the cost, carried over
            text += f" ({_hours(total * low / ns[k])}–{_hours(total * high / ns[k])})"
        return text

    seq = ", ".join(sequential(k) for k in threads)
    lines.append(f"The whole matrix ({totals['cases']} cases), one case after the other: {seq}"
                 + (" (in brackets: the timing passes' range)" if spread else "") + ".")
    for c in cores:
        key = f"cluster_{c}_cores_per_case_hours_max"
        if key in totals:
            lines.append(f"On a cluster, one node of {c} cores per case, all at once: "
                         f"{_hours(totals[f'cluster_{c}_cores_per_case_hours_min'])}–"
                         f"{_hours(totals[key])} h (the longest case).")
    lines.append("")
    count = {}
    for m in timing.get("marginal", []):
        count[m["threads"]] = count.get(m["threads"], 0) + 1
    steps = {(r["threads"], r.get("length")): r for r in timing.get("runs", [])}

    whole_run = timing.get("whole_run", {})

    def detail(k):
        short, long_ = steps.get((k, "T")), steps.get((k, "2T"))
        if str(k) in whole_run and short and long_:
            return (f" ({long_['n_fluid']:,} fluid particles; **an upper bound**: no difference "
                    f"of the runs of {short['steps']} and {long_['steps']} "
                    f"steps was > 0 on this loaded machine, so the longer runs' whole cost, "
                    f"start and end included)")
        if not (short and long_ and k in count):
            return ""
        spread = timing.get("ns_per_particle_step_range", {}).get(str(k))
        passes = (f"the median of {count[k]} passes, {spread[0]:.0f}–{spread[1]:.0f}"
                  if spread and count[k] > 1 else "one pass")
        return (f" ({short['n_fluid']:,} fluid particles; runs of {short['steps']} and "
                f"{long_['steps']} steps, the difference; {passes})")

    measured = "; ".join(f"{k} thread{'s' if k > 1 else ''}: {ns[k]:.0f} ns per particle-step"
                         + detail(k) for k in threads)
    lines += [
        (f"Numerics: {timing['numerics']}. " if timing.get("numerics") else "")
        + "How: particles counted from each case's scene at this dx; steps from the case's own "
        "run at the study's dx (its mean time step scaled by the dx ratio, "
        f"dt ~ dx^{DT_DX_EXPONENT:g}); seconds per particle-step measured on this machine "
        f"by a short run of {timing.get('case', 'one case')} at this dx ({measured}; the "
        "whole run loop, solver, paddle, probes and output, of a run that is going: its start and "
        "end, which a long run pays once, cancel in the difference).",
    ]
    if len(threads) > 1:
        most = max(threads)
        speedup = ns[1] / ns[most]
        lines.append(
            f"Measured speed-up on {most} threads {speedup:.2f} (parallel efficiency "
            f"{100 * speedup / most:.0f} %"
            + ("; above 100 %: the timing's noise, the solver does not scale better than "
               "linearly" if speedup > most else "")
            + "). More cores are not measured here: their range "
            "runs from the measured efficiency held (first figure) to Amdahl's law with the "
            f"serial fraction {serial_fraction(speedup, most):.3f} that the measurement "
            "implies (second).")
    lines.append(
        f"Particles here {int(table.n_fluid.min()):,}–{int(table.n_fluid.max()):,}; the paper's "
        f"matrix at 3.97 mm had {PAPER_PARTICLE_RANGE[0]:,}–{PAPER_PARTICLE_RANGE[1]:,}.")
    lines.append(
        f"The paper: {PAPER_HOURS:g} h on one core for {PAPER_PARTICLES:,} particles and 40 s "
        f"(about 4.9 us per particle-step); measured here on one thread {paper_ratio(ns[1]):.1f}x "
        "less per particle-step.")
    return "\n".join(lines) + "\n"


def study_runs(summaries: list[dict], config: dict, target_dx: float) -> list[dict]:
    """The rows :func:`projection_table` needs from the study's case summaries (their ``run``
    block) and config (end time; the scene of each case, whose fluid particles are counted at
    ``target_dx``)."""
    # imported here: the scene package pulls in the solver's kernels, which the rest of this
    # module (plain arithmetic on tables) does not need
    from sphflume.scene.breakwater import breakwater_from_config

    end_time = float(config["resolution"]["end_time"])
    rows = []
    for s in summaries:
        case, run = s["case"], s.get("run") or {}
        missing = [k for k in ("dx_m", "n_fluid", "steps", "wall_seconds") if run.get(k) is None]
        if missing:
            raise ValueError(f"case {case.get('id')!r}: its summary's run block lacks "
                             f"{', '.join(missing)} (rerun its analysis)")
        scene = breakwater_from_config(config, case["d_m"], case["H_m"], dx=target_dx,
                                       warn=False)
        rows.append({"case": case["id"], "d_m": case["d_m"], "H_m": case["H_m"],
                     "dx_m": float(run["dx_m"]), "n_fluid": int(run["n_fluid"]),
                     "steps": int(run["steps"]), "end_time_s": end_time,
                     "wall_seconds": float(run["wall_seconds"]),
                     "n_fluid_target": int(scene.fluid_particles().x.size)})
    return rows
