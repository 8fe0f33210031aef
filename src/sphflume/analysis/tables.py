"""The paper's Tables 1-4 (and a regimes and a reflection table) from the case summaries.

Input: the ``summary.json`` of each case (:mod:`sphflume.analysis.case`); the paper's values
from ``resources/paper/*.csv`` (:mod:`sphflume.analysis.paper`). Cases are matched with the
paper by series and by (d, H) within 1e-6 m, not by id. Relative differences are
``ours / paper - 1``.

Which force each table uses (also written in each table's Markdown header):

* Tables 1 and 3 (1st / 2nd / single maxima: mean, std, max, min): the **total** wall force
  (hydrostatic part included, as the paper's SPHyCE forces), from the **raw** signal, with the
  low-passed means beside them.
* Tables 2 and 4 (F_max vs formulas): F_max of the **raw total** force against the paper's
  SPHyCE F_max, and two like-with-like SPH vs formula pairs: SPH total vs formula + still-water
  hydrostatic force, and SPH minus hydrostatic vs the formula's wave force. The "paper formula"
  columns use the formula the paper applied to the case (Goda 1974 or Goda-Takahashi 1994);
  both of ours are always listed.

Every table carries dx, the particle count and the wall time of the run each row comes from,
and level_change_mm: how far the flume-mean water level over the analysis window is from
t = 0 (the fluid's area lost by packing closer than its volumes; docs/output.md).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from sphflume.analysis import paper as paper_tables

__all__ = [
    "load_summaries",
    "force_maxima_table",
    "fmax_formula_table",
    "regimes_table",
    "reflection_table",
    "to_markdown",
    "write_table",
    "write_all_tables",
    "TABLES",
]

#: table stem -> (title, which force it uses)
TABLES = {
    "table1_force_maxima_depth": (
        "Table 1: 1st and 2nd force maxima per wave, H = 0.12 m, d varies",
        "total wall force (hydrostatic included), raw signal; lowpass_mean_N is the mean of "
        "the zero-phase low-passed signal's maxima, over lowpass_n_waves waves (a wave can "
        "classify differently in the two signals: a row with n_waves 0 can have a low-passed "
        "mean)"),
    "table2_fmax_formulas_depth": (
        "Table 2: maximum force, SPH vs Goda (1974) / Goda-Takahashi (1994), d varies",
        "SPH F_max of the raw total force; like-with-like pairs: SPH total vs formula + "
        "hydrostatic, SPH minus hydrostatic vs formula wave force"),
    "table3_force_maxima_height": (
        "Table 3: 1st and 2nd force maxima per wave, d = 0.326 m, H varies",
        "total wall force (hydrostatic included), raw signal; lowpass_mean_N is the mean of "
        "the zero-phase low-passed signal's maxima, over lowpass_n_waves waves (a wave can "
        "classify differently in the two signals: a row with n_waves 0 can have a low-passed "
        "mean)"),
    "table4_fmax_formulas_height": (
        "Table 4: maximum force, SPH vs Goda (1974) / Goda-Takahashi (1994), H varies",
        "SPH F_max of the raw total force; like-with-like pairs: SPH total vs formula + "
        "hydrostatic, SPH minus hydrostatic vs formula wave force"),
    "table_regimes": (
        "Loading regimes: PROVERBS map, SPH force signal, paper",
        "signal regimes from the total force (raw and low-passed means of the maxima)"),
    "table_reflection": (
        "Incident and reflected wave heights at the reflection gauges",
        "Mansard & Funke (1980) / Goda & Suzuki (1976) separation of the gauge records"),
}

_SERIES_TABLES = {"depth": ("table1_force_maxima_depth", "table2_fmax_formulas_depth"),
                  "height": ("table3_force_maxima_height", "table4_fmax_formulas_height")}


def load_summaries(paths) -> list[dict]:
    """Read case ``summary.json`` files (paths that do not exist raise FileNotFoundError)."""
    out = []
    for path in paths:
        with open(path) as fh:
            out.append(json.load(fh))
    return out


def summary_value(d: dict | None, *keys):
    """d[k1][k2]... of a nested summary, None where a key is missing."""
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def _num(v) -> float:
    return float("nan") if v is None else float(v)


def relative_difference(ours, paper) -> float:
    """ours / paper - 1; NaN where either is missing or not finite, or paper is 0."""
    ours, paper = _num(ours), _num(paper)
    if not (math.isfinite(ours) and math.isfinite(paper)) or paper == 0:
        return float("nan")
    return ours / paper - 1.0


def _run_columns(s: dict) -> dict:
    """Resolution and cost of the run, and the flume-mean level change over the window (mm;
    the fluid's area lost or gained, which biases the wall's mean load: docs/output.md)."""
    run = s.get("run", {}) or {}
    level = summary_value(s, "mean_level", "flume_level_change_m")
    return {"dx_m": run.get("dx_m"), "n_particles": run.get("n_particles"),
            "n_fluid": run.get("n_fluid"), "wall_seconds": run.get("wall_seconds"),
            "threads": run.get("threads"),
            "level_change_mm": None if level is None else 1000.0 * float(level)}


def _in_series(s: dict, series: str) -> bool:
    return series in (summary_value(s, "case", "series") or [])


def _paper_rows(df: pd.DataFrame, series: str, d: float, H: float) -> pd.DataFrame:
    return df[(df["series"] == series) & np.isclose(df["d_m"], d, atol=1e-6)
              & np.isclose(df["H_m"], H, atol=1e-6)]


def _sorted(summaries: list[dict], series: str) -> list[dict]:
    key = "d_m" if series == "depth" else "H_m"
    return sorted((s for s in summaries if _in_series(s, series)),
                  key=lambda s: (summary_value(s, "case", key), summary_value(s, "case", "id")))


def force_maxima_table(summaries: list[dict], series: str, *, signal: str = "raw",
                       force: str = "total", paper_dir=None) -> pd.DataFrame:
    """Tables 1 (series ``depth``) and 3 (``height``): per case and maximum (first, second,
    single) our mean/std/max/min, the paper's, and relative differences (ours/paper - 1).

    ``signal``: raw or lowpass; ``force``: total or minus_hydrostatic (the paper's are total).
    """
    paper = paper_tables.load_force_maxima(paper_dir)
    other = "lowpass" if signal == "raw" else "raw"
    rows = []
    for s in _sorted(summaries, series):
        c = s["case"]
        block = summary_value(s, "maxima", signal, force) or {}
        alt = summary_value(s, "maxima", other, force) or {}
        prow = _paper_rows(paper, series, c["d_m"], c["H_m"]).set_index("maximum")
        # a case without a wave in its window (no water reached the wall) keeps a row, with
        # n_waves 0 and no values
        names = [m for m in ("first", "second", "single") if m in block or m in prow.index] \
            or ["first"]
        for m in names:
            ours = block.get(m, {})
            row = {"case": c["id"], "d_m": c["d_m"], "H_m": c["H_m"], "maximum": m,
                   "n_waves": ours.get("n_waves", 0)}
            for stat in ("mean_N", "std_N", "max_N", "min_N"):
                row[f"ours_{stat}"] = ours.get(stat)
            for stat in ("mean_N", "std_N", "max_N", "min_N"):
                row[f"paper_{stat}"] = prow.loc[m, stat] if m in prow.index else None
            for stat in ("mean_N", "max_N", "min_N"):
                row[f"rel_diff_{stat[:-2]}"] = relative_difference(row[f"ours_{stat}"], row[f"paper_{stat}"])
            row[f"{other}_mean_N"] = summary_value(alt, m, "mean_N")
            row[f"{other}_n_waves"] = summary_value(alt, m, "n_waves") or 0
            row.update(_run_columns(s))
            rows.append(row)
    return pd.DataFrame(rows)


def fmax_formula_table(summaries: list[dict], series: str, *, paper_dir=None) -> pd.DataFrame:
    """Tables 2 (``depth``) and 4 (``height``): F_max of SPH and of the formulas, ours and the
    paper's, with relative differences (see the module docstring for the pairs)."""
    paper = paper_tables.load_fmax_vs_formulas(paper_dir)
    rows = []
    for s in _sorted(summaries, series):
        c = s["case"]
        prow = _paper_rows(paper, series, c["d_m"], c["H_m"])
        p = prow.iloc[0] if len(prow) else None
        emp = s.get("empirical", {}) or {}
        formula = None if p is None else p["formula"]
        key = {"goda1974": "goda", "goda_takahashi1994": "takahashi"}.get(formula)
        fmax_raw = summary_value(s, "maxima", "raw", "total", "fmax", "max_N")
        fmax_dyn = summary_value(s, "maxima", "raw", "minus_hydrostatic", "fmax", "max_N")
        row = {
            "case": c["id"], "d_m": c["d_m"], "H_m": c["H_m"],
            "sph_fmax_N": fmax_raw,
            "sph_fmax_lowpass_N": summary_value(s, "maxima", "lowpass", "total", "fmax", "max_N"),
            "sph_fmax_minus_hs_N": fmax_dyn,
            "hydrostatic_N": s.get("hydrostatic_force_N"),
            "paper_sph_fmax_N": None if p is None else p["fmax_sphyce_N"],
            "rel_diff_sph": relative_difference(fmax_raw, None if p is None else p["fmax_sphyce_N"]),
            "goda_wave_N": summary_value(emp, "goda", "wave_force_N"),
            "goda_total_N": summary_value(emp, "goda", "total_force_N"),
            "takahashi_wave_N": summary_value(emp, "takahashi", "wave_force_N"),
            "takahashi_total_N": summary_value(emp, "takahashi", "total_force_N"),
            "paper_formula": formula,
            "paper_formula_N": None if p is None or pd.isna(p["fmax_formula_N"])
            else p["fmax_formula_N"],
        }
        ours_formula = None if key is None else summary_value(emp, key, "wave_force_N")
        row["ours_formula_wave_N"] = ours_formula
        row["rel_diff_formula"] = relative_difference(ours_formula, row["paper_formula_N"])
        total = None if key is None else summary_value(emp, key, "total_force_N")
        row["sph_total_over_formula_total"] = relative_difference(fmax_raw, total) + 1.0
        row["sph_dyn_over_formula_wave"] = relative_difference(fmax_dyn, ours_formula) + 1.0
        row.update(_run_columns(s))
        rows.append(row)
    return pd.DataFrame(rows)


def regimes_table(summaries: list[dict], *, paper_dir=None) -> pd.DataFrame:
    """Per case: PROVERBS map numbers and regime, the regimes from the SPH signal, and the
    paper's regime for the case (``;``-joined when the paper names it in both series)."""
    paper = paper_tables.load_regimes(paper_dir)
    rows = []
    for s in sorted(summaries, key=lambda s: (summary_value(s, "case", "d_m"), summary_value(s, "case", "H_m"))):
        c, r = s["case"], s.get("regime", {}) or {}
        match = paper[np.isclose(paper["d_m"], c["d_m"], atol=1e-6)
                      & np.isclose(paper["H_m"], c["H_m"], atol=1e-6)]
        paper_regime = ";".join(dict.fromkeys(v for v in match["regime_sph"] if v)) or None
        rows.append({
            "case": c["id"], "d_m": c["d_m"], "H_m": c["H_m"],
            "series": "+".join(c.get("series", [])),
            "h_b_star": r.get("h_b_star"), "H_s_star": r.get("H_s_star"),
            "B_star": r.get("B_star"), "map_regime": r.get("map"),
            "signal_regime_raw": r.get("signal_raw"),
            "signal_regime_lowpass": r.get("signal_lowpass"),
            "paper_regime": paper_regime,
            "signal_agrees_with_paper": None if paper_regime is None or r.get("signal_raw")
            is None else r.get("signal_raw") in paper_regime.split(";"),
            "map_agrees_with_signal": None if r.get("signal_raw") is None
            else r.get("map") == r.get("signal_raw"),
        })
    return pd.DataFrame(rows)


def reflection_table(summaries: list[dict]) -> pd.DataFrame:
    """Per case: target H, incident and reflected heights, Kr, method, gauges, spacing check."""
    rows = []
    for s in sorted(summaries, key=lambda s: (summary_value(s, "case", "d_m"), summary_value(s, "case", "H_m"))):
        c, r = s["case"], s.get("reflection", {}) or {}
        hi = r.get("incident_height_m")
        rows.append({
            "case": c["id"], "d_m": c["d_m"], "H_m": c["H_m"],
            "incident_height_m": hi, "reflected_height_m": r.get("reflected_height_m"),
            "Kr": r.get("reflection_coefficient"),
            "incident_over_target": relative_difference(hi, c["H_m"]) + 1.0,
            "method": r.get("method"), "gauges": ";".join(r.get("gauges", []) or []),
            "spacing_ok": r.get("spacing_ok"), "note": r.get("note") or "",
        })
    return pd.DataFrame(rows)


def _fmt(v) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (float, np.floating)):
        a = abs(float(v))
        if a != 0 and (a < 1e-3 or a >= 1e6):
            return f"{v:.3e}"
        return f"{v:.4g}" if a < 10 else f"{v:.1f}"
    return str(v)


def to_markdown(df: pd.DataFrame, title: str | None = None, note: str | None = None) -> str:
    """A GitHub-flavoured Markdown table (no extra dependency)."""
    lines = []
    if title:
        lines += [f"## {title}", ""]
    if note:
        lines += [note, ""]
    if df.empty:
        lines.append("(no cases of this series in the run)")
        return "\n".join(lines) + "\n"
    cols = list(df.columns)
    lines.append("| " + " | ".join(cols) + " |")
    lines.append("|" + "|".join("---" for _ in cols) + "|")
    for row in df.itertuples(index=False):
        lines.append("| " + " | ".join(_fmt(v) for v in row) + " |")
    return "\n".join(lines) + "\n"


def write_table(df: pd.DataFrame, stem, title: str, note: str) -> tuple[Path, Path]:
    """Write ``stem.csv`` and ``stem.md`` (the Markdown says which force the table uses)."""
    csv, md = Path(f"{stem}.csv"), Path(f"{stem}.md")
    csv.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(csv, index=False)
    md.write_text(to_markdown(df, title, f"Force used: {note}. Relative differences are "
                                         "ours / paper - 1."))
    return csv, md


def write_all_tables(summaries: list[dict], outdir, *, paper_dir=None) -> dict[str, tuple]:
    """Write every table of :data:`TABLES` into ``outdir``; returns stem -> (csv, md)."""
    outdir = Path(outdir)
    frames = {}
    for series, (t_max, t_fmax) in _SERIES_TABLES.items():
        frames[t_max] = force_maxima_table(summaries, series, paper_dir=paper_dir)
        frames[t_fmax] = fmax_formula_table(summaries, series, paper_dir=paper_dir)
    frames["table_regimes"] = regimes_table(summaries, paper_dir=paper_dir)
    frames["table_reflection"] = reflection_table(summaries)
    out = {}
    for stem, df in frames.items():
        title, note = TABLES[stem]
        out[stem] = write_table(df, outdir / stem, title, note)
    return out
