"""Analysis of one simulated case: its ``forces.nc`` -> per-wave maxima table + case summary.

Input: the solver's output file (the netCDF contract: dims ``time``, ``panel``, ``probe``,
``gauge``; ``wall_force`` (panel, time) N/m, ``hydrostatic_force`` (panel) N/m,
``gauge_elevation`` (gauge, time) m, coordinates ``gauge_x`` (m), run metadata as global
attributes). :func:`open_forces` is the single place that opens it, so it can later be
replaced by the package's netCDF reader.

What :func:`analyse_case` computes (DESIGN section 5):

* **Per-wave maxima** (:func:`sphflume.analysis.peaks.wave_maxima`) of the wall force over the
  analysis window, from the raw signal and from the zero-phase low-passed one (cutoff
  ``lowpass_hz``). Each per-wave row is also given minus the still-water hydrostatic force
  F_hs of the panel (``*_minus_hs`` columns): Goda's formulas exclude it.
* **Statistics** of the 1st / 2nd / single maxima and F_max (paper Tables 1-4) for the four
  combinations ``raw`` / ``lowpass`` x ``total`` / ``minus_hydrostatic``. Subtracting a
  constant shifts mean, max and min by F_hs and leaves the standard deviation unchanged.
* **Empirical forces** for the case: Goda (1974) and Goda-Takahashi (1994) with the flume
  mapping of :func:`sphflume.analysis.empirical.flume_goda_inputs` (config geometry), as wave
  force and wave force + 0.5 rho g h'^2.
* **Regimes**: the PROVERBS map (:func:`sphflume.analysis.regimes.proverbs_for_flume`) and the
  regime read from the SPH force (:func:`sphflume.analysis.regimes.regime_from_force`, total
  force, from the raw and from the low-passed means).
* **Reflection**: incident and reflected wave heights from the gauges whose names start with
  ``reflection_prefix`` (default ``"ref"``, which the breakwater builder's ``ref_1..3`` gauges
  match), :func:`sphflume.waves.reflection.separate` over the whole periods of the analysis
  window, at the still-water depth d (the gauges stand on the flat bed before the mound).
* **Mean water level** (``mean_level``): the flume-wide change from the fluid volume and from
  the flume-mean surface (``flume_level``), and per gauge the mean elevation over the window's
  whole periods minus its first reading.
* **Run cost** from the file's attributes: dx, particle counts, steps, threads, wall time,
  ns per interaction, code version, physics hash.

Outputs (:func:`write_case_outputs`): ``per_wave.csv`` (one row per wave and signal),
``summary.json`` (nested, the input of :mod:`sphflume.analysis.tables`) and ``summary.csv``
(the same flattened to ``section.key`` columns, one row).
"""
from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from sphflume.analysis import empirical, peaks, regimes

__all__ = [
    "open_forces",
    "CaseAnalysis",
    "analyse_case",
    "write_case_outputs",
    "flatten",
    "case_inputs_from_config",
    "uniform_series",
    "RUN_ATTRIBUTES",
]

#: global attributes copied into the summary's ``run`` section (numbers where they parse)
RUN_ATTRIBUTES = ("case", "dx_m", "n_fluid", "n_wall", "steps", "threads", "wall_seconds",
                  "ns_per_interaction", "ns_per_particle_step", "sphflume_version", "git_revision", "physics_hash",
                  "still_water_level_m", "wave_height_m", "wave_period_s", "depth_m",
                  "complete")


def open_forces(path):
    """Open a ``forces.nc`` (or ``snapshots.nc``) file into memory as an xarray Dataset.

    The only place the analysis opens solver output. A file that is not netCDF raises an
    OSError naming it (xarray's own message lists its backends over three lines).
    """
    import xarray as xr

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"simulation output not found: {path}")
    try:
        with xr.open_dataset(path, engine="netcdf4", decode_timedelta=False) as ds:
            return ds.load()
    except OSError as exc:
        raise OSError(f"cannot read {path} as netCDF (is it a forces.nc of sphflume run?): "
                      f"{exc}") from exc


@dataclass
class CaseAnalysis:
    """Result of :func:`analyse_case`: per-wave table (raw and low-passed) and summary dict."""

    per_wave: pd.DataFrame
    summary: dict
    notes: list[str] = field(default_factory=list)


def _number(value):
    """Attribute -> int/float where it parses, else the string (bytes decoded)."""
    if isinstance(value, bytes):
        value = value.decode()
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, str):
        for cast in (int, float):
            try:
                return cast(value)
            except ValueError:
                pass
    return value


def _finite(value):
    """JSON-safe number: NaN / inf -> None."""
    if value is None:
        return None
    if isinstance(value, (np.floating, float)):
        value = float(value)
        return value if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def _clean(obj):
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    return _finite(obj)


def uniform_series(time, values, rate_hz: float | None = None, notes: list | None = None):
    """Return (time, values) on a uniform grid, resampling by linear interpolation if needed.

    The solver records the first step at or after each nominal output time, so its ``time`` is
    uniform only to within one solver step, and a long step may answer two output times with
    one sample (docs/output.md, "Sampling"). The peak analysis needs uniform sampling, so such
    a series is interpolated onto ``t0 + k / rate_hz`` (``rate_hz``: the file's
    ``sampling_rate_hz``; default the median sample spacing).
    """
    time = np.asarray(time, dtype=float)
    values = np.asarray(values, dtype=float)
    dt = np.diff(time)
    if dt.size and np.all(dt > 0):
        step = float(np.median(dt))
        if np.max(np.abs(dt - step)) <= 1e-6 * step + 1e-12:
            return time, values
    else:
        order = np.argsort(time, kind="stable")
        time, keep = np.unique(time[order], return_index=True)
        values = values[order][keep]
        step = float(np.median(np.diff(time)))
    if rate_hz:
        step = 1.0 / float(rate_hz)
    grid = np.arange(time[0], time[-1] + 0.5 * step, step)
    grid = grid[grid <= time[-1]]
    if notes is not None:
        notes.append(f"time axis not uniform (solver-step sampling): resampled to "
                     f"dt = {step:g} s by linear interpolation")
    return grid, np.interp(grid, time, values)


def _select_panel(ds, panel: str | None) -> str:
    names = [str(p) for p in np.atleast_1d(ds["panel"].values)]
    if panel is None:
        if "wall" in names:
            return "wall"
        if len(names) == 1:
            return names[0]
        raise ValueError(f"forces file has panels {names}; give the panel to analyse "
                         "(no 'wall' panel to default to)")
    if panel not in names:
        raise ValueError(f"panel {panel!r} not in the forces file (panels: {names})")
    return panel


def _stats_block(stats: pd.DataFrame, shift: float = 0.0) -> dict:
    """case_statistics rows -> {first|second|single|fmax: {n_waves, mean_N, std_N, max_N, min_N}},
    every force minus ``shift`` (std unchanged)."""
    out = {}
    for row in stats.itertuples(index=False):
        out[row.maximum] = {"n_waves": int(row.n_waves), "mean_N": row.mean_N - shift,
                            "std_N": row.std_N, "max_N": row.max_N - shift,
                            "min_N": row.min_N - shift}
    return out


def _means_for_regime(block: dict) -> tuple[float | None, float | None]:
    if "first" in block and "second" in block:
        return block["first"]["mean_N"], block["second"]["mean_N"]
    if "single" in block:
        return block["single"]["mean_N"], None
    return None, None


def _reflection(ds, window, period: float, depth: float, prefix: str, toe_x: float | None,
                notes: list[str]) -> dict:
    base = {"gauges": [], "gauge_x_m": [], "incident_height_m": None,
            "reflected_height_m": None, "reflection_coefficient": None, "method": None,
            "spacing_ok": None, "condition_number": None, "note": ""}
    if "gauge_elevation" not in ds or "gauge" not in ds.dims:
        base["note"] = "no gauge_elevation in the forces file"
        notes.append(base["note"])
        return base
    names = [str(g) for g in np.atleast_1d(ds["gauge"].values)]
    xs = np.asarray(ds["gauge_x"].values, dtype=float) if "gauge_x" in ds else None
    chosen = [i for i, n in enumerate(names) if n.startswith(prefix)]
    if xs is None or len(chosen) < 2:
        base["note"] = (f"fewer than 2 gauges named {prefix!r}* with gauge_x "
                        f"(gauges: {names}): no incident/reflected separation")
        notes.append(base["note"])
        return base
    if toe_x is not None:
        beyond = [names[i] for i in chosen if xs[i] >= toe_x]
        if beyond:
            notes.append(f"reflection gauges {beyond} are not on the flat bed (x >= toe "
                         f"{toe_x} m): the flat-bed separation is approximate")
    t = np.asarray(ds["time"].values, dtype=float)
    eta = np.asarray(ds["gauge_elevation"].transpose("gauge", "time").values, dtype=float)
    start = max(window[0], t[0])
    n_periods = int(math.floor((min(window[1], t[-1]) - start) / period + 1e-9))
    if n_periods < 1:
        base["note"] = "analysis window shorter than one period: no reflection analysis"
        notes.append(base["note"])
        return base
    sel = (t >= start) & (t <= start + n_periods * period)
    rows = eta[chosen][:, sel]
    finite = np.all(np.isfinite(rows), axis=0)
    from sphflume.waves.reflection import GaugeSpacingWarning, separate

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", GaugeSpacingWarning)
        res = separate(rows[:, finite], xs[chosen], t[sel][finite], period, depth)
    spacing_notes = [str(w.message) for w in caught if issubclass(w.category,
                                                                   GaugeSpacingWarning)]
    base.update(gauges=[names[i] for i in chosen], gauge_x_m=[float(xs[i]) for i in chosen],
                incident_height_m=res.incident_height, reflected_height_m=res.reflected_height,
                reflection_coefficient=res.reflection_coefficient, method=res.method,
                spacing_ok=res.spacing_ok, condition_number=res.condition_number,
                residual_rms_m=res.residual_rms, n_periods=n_periods,
                note="; ".join(spacing_notes))
    notes.extend(spacing_notes)
    return base


def _mean_levels(ds, window, period: float, toe_x: float | None) -> dict:
    """Mean water level over the whole periods of the window (issue #9: within 1 mm), m.

    - ``volume_change_m``: the change of the fluid volume (``fluid_volume``: sum of m/rho)
      from t = 0, spread over the still-water surface (``still_water_surface_length_m``):
      the flume-wide mean level change, which no wave motion changes (water gained or lost by
      compression, escapes or the paddle's mean position);
    - ``flume_level_change_m``: the change of the flume-mean surface (``flume_level``: the
      highest particle per column) from t = 0: the fluid's area, which also falls where the
      particles pack closer than their volumes m/rho say (the density diffusion under waves,
      docs/scene.md), while ``volume_change_m`` stays near 0;
    - per gauge, ``change_m``: the mean elevation minus the gauge's first reading (its bias
      cancels), and the largest |change| offshore of the toe (x < toe_x). In front of a
      reflecting wall the local mean level has a second-order pattern of half a wavelength
      (partly standing waves), so a gauge's change is not a conservation check.
    """
    out = {"volume_change_m": None, "flume_level_change_m": None, "gauges": [], "change_m": [],
           "max_abs_offshore_m": None}
    t = np.asarray(ds["time"].values, dtype=float)
    start = max(window[0], t[0])
    n_periods = int(math.floor((min(window[1], t[-1]) - start) / period + 1e-9))
    if n_periods < 1:
        return out
    sel = (t >= start) & (t < start + n_periods * period - 1e-9)  # whole periods, half-open
    length = ds.attrs.get("still_water_surface_length_m")
    if "fluid_volume" in ds and isinstance(length, (int, float, np.floating)) and length > 0:
        volume = np.asarray(ds["fluid_volume"].values, dtype=float)
        out["volume_change_m"] = float((volume[sel].mean() - volume[0]) / float(length))
    if "flume_level" in ds:
        level = np.asarray(ds["flume_level"].values, dtype=float)
        if np.isfinite(level[0]) and np.isfinite(level[sel]).any():
            out["flume_level_change_m"] = float(np.nanmean(level[sel]) - level[0])
    if "gauge_elevation" not in ds or "gauge" not in ds.dims:
        return out
    names = [str(g) for g in np.atleast_1d(ds["gauge"].values)]
    xs = np.asarray(ds["gauge_x"].values, dtype=float) if "gauge_x" in ds else None
    eta = np.asarray(ds["gauge_elevation"].transpose("gauge", "time").values, dtype=float)
    change = np.nanmean(eta[:, sel], axis=1) - eta[:, 0]
    offshore = [abs(float(c)) for c, x in zip(change, xs if xs is not None else [None] * len(
        names)) if x is not None and (toe_x is None or x < toe_x) and np.isfinite(c)]
    out.update(gauges=names, change_m=[float(c) for c in change],
               max_abs_offshore_m=max(offshore) if offshore else None)
    return out


def analyse_case(forces_nc, period: float, window, lowpass_hz: float | None, *,
                 geometry: dict, d: float | None = None, H: float | None = None,
                 case: str | None = None, series=(), panel: str | None = None,
                 settings: peaks.PeakSettings | None = None, reflection_prefix: str = "ref",
                 rho: float = empirical.DEFAULT_RHO, g: float = empirical.DEFAULT_G,
                 allow_incomplete: bool = False) -> CaseAnalysis:
    """Analyse one case's ``forces.nc`` (see the module docstring).

    Parameters
    ----------
    forces_nc : path of the solver output.
    period : wave period T (s); window : (start, end) of the analysis window (s);
    lowpass_hz : cutoff of the zero-phase low-pass (Hz), None for raw only.
    geometry : the config ``geometry`` block (mound_height, wall_crest, berm_width, slope,
        toe_x), m.
    d, H : still-water depth at the paddle and target wave height (m); default from the file's
        ``depth_m`` / ``wave_height_m`` attributes. When both are given and differ from the
        attributes by more than 1e-6 m, a ValueError names the field.
    case, series : case id and the paper series it belongs to (copied into the summary).
    allow_incomplete : analyse a file whose ``complete`` attribute is not "true".
    """
    notes: list[str] = []
    ds = open_forces(forces_nc)
    attrs = {k: _number(v) for k, v in ds.attrs.items()}
    complete = str(attrs.get("complete", "")).lower() == "true"
    if not complete and not allow_incomplete:
        raise ValueError(f"{forces_nc}: attribute complete = {attrs.get('complete')!r}, not "
                         "'true' (the run did not finish); rerun it or pass "
                         "allow_incomplete=True")
    if "wall_force" not in ds:
        raise ValueError(f"{forces_nc}: no variable 'wall_force' (panel, time)")
    for name, given, key in (("d", d, "depth_m"), ("H", H, "wave_height_m")):
        if given is not None and key in attrs and isinstance(attrs[key], (int, float)) \
                and abs(float(attrs[key]) - given) > 1e-6:
            raise ValueError(f"{name} = {given} m from the config differs from the forces "
                             f"file's {key} = {attrs[key]} m ({forces_nc})")
    d = float(attrs["depth_m"]) if d is None else float(d)
    H = float(attrs["wave_height_m"]) if H is None else float(H)
    window = (float(window[0]), float(window[1]))
    if not window[1] > window[0]:
        raise ValueError(f"analysis.window must have end > start, got {list(window)}")

    panel = _select_panel(ds, panel)
    time = np.asarray(ds["time"].values, dtype=float)
    force = np.asarray(ds["wall_force"].sel(panel=panel).values, dtype=float)
    if not np.all(np.isfinite(force)):
        raise ValueError(f"{forces_nc}: wall_force of panel {panel!r} has non-finite values")
    if window[0] >= time[-1] or window[1] <= time[0]:
        raise ValueError(f"analysis.window {list(window)} s lies outside the simulated time "
                         f"[{time[0]:g}, {time[-1]:g}] s of {forces_nc}")
    if window[1] > time[-1] + 1e-9:
        notes.append(f"analysis window end {window[1]:g} s is past the last sample "
                     f"{time[-1]:g} s: statistics over [{window[0]:g}, {time[-1]:g}] s")
    rate = attrs.get("sampling_rate_hz")
    time, force = uniform_series(time, force, rate if isinstance(rate, (int, float)) else None,
                                 notes)
    f_hs = float(ds["hydrostatic_force"].sel(panel=panel).values) \
        if "hydrostatic_force" in ds else None
    if f_hs is None:
        mound = float(geometry["mound_height"])
        f_hs = empirical.hydrostatic_force(max(d - mound, 0.0), rho, g)
        notes.append("no hydrostatic_force in the file: 0.5 rho g dp^2 from the geometry used")

    signals = {"raw": None}
    if lowpass_hz is not None:
        signals["lowpass"] = float(lowpass_hz)
    tables, maxima = [], {}
    t_start = None
    for name, cutoff in signals.items():
        pw = peaks.wave_maxima(time, force, period, window, lowpass_hz=cutoff,
                               settings=settings, t_start=t_start)
        # the low-passed signal uses the raw signal's wave boundaries, so wave n is the same
        # wave in both tables
        t_start = float(pw["t_start"].iloc[0]) if len(pw) and t_start is None else t_start
        stats = peaks.case_statistics(pw)
        maxima[name] = {"total": _stats_block(stats),
                        "minus_hydrostatic": _stats_block(stats, f_hs)}
        pw = pw.copy()
        for col in ("F_first", "F_second", "F_max"):
            pw[f"{col}_minus_hs"] = pw[col] - f_hs
        pw.insert(0, "signal", name)
        tables.append(pw)
    per_wave = pd.concat(tables, ignore_index=True)
    per_wave.insert(0, "case", case or attrs.get("case", ""))
    if not len(per_wave):
        notes.append("no whole wave in the analysis window")

    # empirical formulas for the case (flume mapping; wave force excludes hydrostatics)
    emp = {"mapping": "h = d, d = h' = d - mound_height, hc = wall_crest - d, "
                      "B_M = berm_width, hb = h"}
    try:
        kw = empirical.flume_goda_inputs(d, H, period, geometry)
        B_M = kw.pop("B_M")
        f_hs_formula = empirical.hydrostatic_force(kw["h_prime"], rho, g)
        for method, result in (("goda", empirical.goda(rho=rho, g=g, **kw)),
                               ("takahashi", empirical.takahashi(B_M=B_M, rho=rho, g=g, **kw))):
            emp[method] = {"wave_force_N": result.horizontal_force,
                           "total_force_N": result.horizontal_force + f_hs_formula,
                           "p1_Pa": result.p1, "alpha2": result.alpha2,
                           "alpha_I": result.alpha_I, "L_m": result.L}
        emp["hydrostatic_force_N"] = f_hs_formula
    except ValueError as exc:
        emp["error"] = str(exc)
        notes.append(f"empirical formulas not applicable: {exc}")

    # regimes
    mound = float(geometry["mound_height"])
    cls = regimes.proverbs_for_flume(d, H, period, geometry, g=g)
    regime = {"map": cls.regime, "map_structure": cls.structure, "map_waves": cls.waves,
              "map_berm": cls.berm, "map_note": cls.note, "h_b_star": cls.h_b_star,
              "H_s_star": cls.H_s_star, "B_star": cls.B_star}
    for name in maxima:
        first, second = _means_for_regime(maxima[name]["total"])
        regime[f"signal_{name}"] = None if first is None else regimes.regime_from_force(
            first, second, depth_at_wall=d - mound, wave_height=H, rho=rho, g=g)

    reflection = _reflection(ds, window, period, d, reflection_prefix, geometry.get("toe_x"),
                             notes)
    mean_level = _mean_levels(ds, window, period, geometry.get("toe_x"))
    run = {k: attrs.get(k) for k in RUN_ATTRIBUTES}
    n_fluid, n_wall = run.get("n_fluid"), run.get("n_wall")
    run["n_particles"] = (n_fluid + n_wall) if isinstance(n_fluid, int) and \
        isinstance(n_wall, int) else None
    run["complete"] = complete
    sampling = float(np.median(np.diff(time)))
    summary = {
        "case": {"id": case or attrs.get("case", ""), "d_m": d, "H_m": H, "T_s": period,
                 "series": list(series), "panel": panel},
        "analysis": {"window_s": list(window), "lowpass_hz": lowpass_hz,
                     "force_sampling_hz": 1.0 / sampling, "n_waves": int(
                         (per_wave["signal"] == "raw").sum()),
                     "peak_settings": vars(settings or peaks.PeakSettings()),
                     "reflection_prefix": reflection_prefix},
        "hydrostatic_force_N": f_hs,
        "maxima": maxima,
        "empirical": emp,
        "regime": regime,
        "reflection": reflection,
        "mean_level": mean_level,
        "run": run,
        "notes": notes,
        "source": str(forces_nc),
    }
    return CaseAnalysis(per_wave=per_wave, summary=_clean(summary), notes=notes)


def flatten(summary: dict, prefix: str = "") -> dict:
    """Nested summary -> one flat dict with ``a.b.c`` keys (lists joined by ';')."""
    out = {}
    for key, value in summary.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        elif isinstance(value, list):
            out[name] = ";".join(str(v) for v in value)
        else:
            out[name] = value
    return out


def write_case_outputs(result: CaseAnalysis, outdir) -> dict[str, Path]:
    """Write ``per_wave.csv``, ``summary.json`` and ``summary.csv`` into ``outdir``."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = {"per_wave": outdir / "per_wave.csv", "summary_json": outdir / "summary.json",
             "summary_csv": outdir / "summary.csv"}
    result.per_wave.to_csv(paths["per_wave"], index=False)
    paths["summary_json"].write_text(json.dumps(result.summary, indent=2) + "\n")
    pd.DataFrame([flatten(result.summary)]).to_csv(paths["summary_csv"], index=False)
    return paths


def case_inputs_from_config(config: dict, case_id: str) -> dict:
    """Keyword arguments of :func:`analyse_case` for ``case_id`` of a study config.

    No validation here: pass a config checked by :func:`sphflume.study.load_config` (or
    ``validate_config``), which fills the schema's defaults (``sphflume analyse`` does). Keys
    still missing fall back to the paper's geometry and T = 1.3 s
    (:data:`sphflume.scene.breakwater.PAPER_GEOMETRY`) and the schema's analysis defaults.
    """
    from sphflume.scene.breakwater import PAPER_GEOMETRY
    from sphflume.study import cases_from_config

    cases = {c.id: c for c in cases_from_config(config)}
    if case_id not in cases:
        raise ValueError(f"case {case_id!r} is not in the config (cases: {sorted(cases)})")
    c = cases[case_id]
    analysis = config.get("analysis", {}) or {}
    geometry = dict(PAPER_GEOMETRY)
    geometry.update(config.get("geometry", {}) or {})
    return {"period": float((config.get("waves", {}) or {}).get("period", 1.3)),
            "window": tuple(analysis.get("window", (8.0, 20.0))),
            "lowpass_hz": analysis.get("lowpass_hz", 10.0),
            "geometry": geometry, "d": c.d, "H": c.H, "case": c.id, "series": c.series}
