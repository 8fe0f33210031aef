"""Speed against error: the same cases at a series of particle spacings (issue #7).

Input: the per-run ``summary.json`` of :mod:`sphflume.analysis.case` (one per case and dx).
Output: one row per (case, dx, quantity) with the run's cost and its error

- against the finest run of the same case (the best estimate this machine affords), and
- against the paper's SPHyCE value (dx = 3.97 mm, 40 s; Tables 1-4) where the paper has one,

and per (case, quantity) the observed order of convergence p, from a least-squares fit of
log |q(dx) - q(dx_finest)| against log dx over the coarser runs (|e| ~ C dx^p); with fewer than
two coarser runs, or errors that do not shrink at every refinement, no order is given (NaN):
a fit through errors that go up and down with dx measures the noise, not an order.

Quantities (N per metre of wall; m for the height):

- ``first_mean``: mean of the per-wave first maxima (or of the single maxima where the waves
  have one), low-passed signal;
- ``second_mean``: mean of the per-wave second maxima, low-passed;
- ``fmax_raw``: largest force over the window, raw signal (what the paper's Tables 2 and 4
  give); ``fmax_lowpass``: the same, low-passed;
- ``incident_height``: incident wave height at the toe (Mansard & Funke 1980 separation).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from sphflume.analysis import paper as paper_tables
from sphflume.analysis.tables import relative_difference, summary_value

QUANTITIES = ("first_mean", "second_mean", "fmax_raw", "fmax_lowpass", "incident_height")
UNITS = {"first_mean": "N/m", "second_mean": "N/m", "fmax_raw": "N/m", "fmax_lowpass": "N/m",
         "incident_height": "m"}


def run_quantities(summary: dict) -> dict[str, float | None]:
    """The QUANTITIES of one run's summary (None where the run has no such value)."""
    low = summary_value(summary, "maxima", "lowpass", "total") or {}
    first = low.get("first") or low.get("single") or {}
    return {
        "first_mean": first.get("mean_N"),
        "second_mean": (low.get("second") or {}).get("mean_N"),
        "fmax_raw": summary_value(summary, "maxima", "raw", "total", "fmax", "max_N"),
        "fmax_lowpass": (low.get("fmax") or {}).get("max_N"),
        "incident_height": summary_value(summary, "reflection", "incident_height_m"),
    }


def paper_quantities(d: float, H: float, paper_dir=None) -> dict[str, float | None]:
    """The paper's SPHyCE values of QUANTITIES for case (d, H) (None where it has none): mean
    first (or single) and second maxima (Tables 1, 3) and the maximum force (Tables 2, 4); the
    target H stands for the incident height."""
    maxima = paper_tables.load_force_maxima(paper_dir)
    fmax = paper_tables.load_fmax_vs_formulas(paper_dir)
    sel = maxima[np.isclose(maxima.d_m, d) & np.isclose(maxima.H_m, H)]
    by_kind = {row.maximum: float(row.mean_N) for row in sel.itertuples()}
    fsel = fmax[np.isclose(fmax.d_m, d) & np.isclose(fmax.H_m, H)]
    return {
        "first_mean": by_kind.get("first", by_kind.get("single")),
        "second_mean": by_kind.get("second"),
        "fmax_raw": float(fsel.fmax_sphyce_N.iloc[0]) if len(fsel) else None,
        "fmax_lowpass": None,
        "incident_height": float(H),
    }


def observed_order(dx, values) -> float:
    """p of |q(dx) - q(dx_min)| ~ C dx^p, least squares in log-log over the runs coarser than
    the finest; NaN with fewer than two of them, a zero error, errors that do not shrink
    strictly from each dx to the next finer one (noise, not convergence), or p <= 0."""
    dx = np.asarray(dx, dtype=float)
    values = np.asarray(values, dtype=float)
    ok = np.isfinite(values)
    dx, values = dx[ok], values[ok]
    if dx.size < 3:
        return math.nan
    finest = int(np.argmin(dx))
    err = np.abs(np.delete(values, finest) - values[finest])
    coarse = np.delete(dx, finest)
    if np.any(err == 0):
        return math.nan
    by_dx = np.argsort(coarse)[::-1]  # coarsest first
    if np.any(np.diff(err[by_dx]) >= 0):
        return math.nan
    p = float(np.polyfit(np.log(coarse), np.log(err), 1)[0])
    return p if p > 0 else math.nan


def convergence_table(summaries: list[dict], paper_dir=None) -> pd.DataFrame:
    """One row per (case, dx, quantity): cost, value, errors vs the finest run and the paper,
    and the case's observed order for that quantity (see the module docstring)."""
    rows = []
    for s in summaries:
        case = summary_value(s, "case", "id")
        d, H = summary_value(s, "case", "d_m"), summary_value(s, "case", "H_m")
        run = s.get("run") or {}
        steps, n_fluid = run.get("steps"), run.get("n_fluid")
        base = {"case": case, "d_m": d, "H_m": H, "dx_m": run.get("dx_m"),
                "n_fluid": n_fluid, "steps": steps,
                "particle_steps": steps * n_fluid if steps and n_fluid else None,
                "threads": run.get("threads"), "wall_seconds": run.get("wall_seconds"),
                "ns_per_interaction": run.get("ns_per_interaction")}
        paper = paper_quantities(d, H, paper_dir)
        for name, value in run_quantities(s).items():
            rows.append({**base, "quantity": name, "unit": UNITS[name], "value": value,
                         "paper_value": paper[name]})
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    df["value"] = df["value"].astype(float)
    df["error_vs_paper"] = [relative_difference(v, p) for v, p in zip(df.value, df.paper_value)]
    df["error_vs_finest"] = math.nan
    df["observed_order"] = math.nan
    for (_, _), group in df.groupby(["case", "quantity"]):
        finest = group.loc[group.dx_m.idxmin(), "value"]
        df.loc[group.index, "error_vs_finest"] = [relative_difference(v, finest) for v in group.value]
        df.loc[group.index, "observed_order"] = observed_order(group.dx_m, group.value)
    return df.sort_values(["case", "quantity", "dx_m"], ascending=[True, True, False],
                          ignore_index=True)
