"""The study config and its case matrix: explicit cases from config plus an optional d x H grid.

``validate_config(config)`` checks a study config against ``workflow/schemas/config.schema.yaml``
(also shipped as package data) and across keys, fills the schema's defaults in place and
returns it; every problem is reported at once in a :class:`ConfigError` naming the key
(``analysis.window``, ``cases[3].d``). ``load_config(path)`` reads a YAML file (as Snakemake
reads it: YAML 1.1) and validates it; ``read_config(path)`` only parses it.
``cases_from_config`` resolves the case list.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

from sphflume.schema import InputError, fill_defaults, schema_errors, short_repr

__all__ = ["Case", "ConfigError", "config_schema", "validate_config", "read_config",
           "load_config", "cases_from_config", "grid_case_id"]


class ConfigError(InputError):
    """Invalid study config: ``messages`` lists every problem, each naming the key."""

    what = "config"

    def __init__(self, messages, source: str = "config"):
        super().__init__(messages, source)


@dataclass(frozen=True)
class Case:
    """One flume run: still-water depth ``d`` (m) at the paddle and target wave height ``H`` (m)."""

    id: str
    d: float
    H: float
    series: tuple[str, ...]


def grid_case_id(depth: float, height: float) -> str:
    """Case id of a grid case, e.g. ``d0.326_H0.12`` (strings, never float wildcards)."""
    return f"d{depth:.3f}_H{height:.2f}"


@lru_cache(maxsize=1)
def config_schema() -> dict:
    """The study-config JSON schema (dict); the package's copy links to workflow/schemas/."""
    import yaml

    text = resources.files("sphflume").joinpath("schemas/config.schema.yaml").read_text()
    return yaml.safe_load(text)


def _cases_with_keys(config: dict):
    """(key, Case) for the explicit cases, then the grid; key names where the case comes from."""
    for n, entry in enumerate(config.get("cases", []) or []):
        series = entry.get("series", "extra")
        series = (series,) if isinstance(series, str) else tuple(series)
        yield f"cases[{n}]", Case(entry["id"], float(entry["d"]), float(entry["H"]), series)
    grid = config.get("grid", {}) or {}
    if grid.get("enabled"):
        for i, depth in enumerate(grid.get("d", [])):
            for j, height in enumerate(grid.get("H", [])):
                yield (f"grid.d[{i}], grid.H[{j}]",
                       Case(grid_case_id(depth, height), float(depth), float(height), ("grid",)))


def _resolve_cases(config: dict, errors: list[str]) -> list[Case]:
    cases: dict[str, tuple[str, Case]] = {}
    n_errors = len(errors)
    for key, case in _cases_with_keys(config):
        old = cases.get(case.id)
        if old is not None and (old[1].d, old[1].H) != (case.d, case.H):
            errors.append(
                f"{key}: case id {case.id!r} (d={case.d:g}, H={case.H:g}) is already used by "
                f"{old[0]} with d={old[1].d:g}, H={old[1].H:g} (allowed: unique ids; grid ids "
                f"round d to 3 and H to 2 decimals)")
        elif old is None:
            cases[case.id] = (key, case)
    if not cases and len(errors) == n_errors:
        errors.append("cases: no cases (allowed: a non-empty 'cases' list, or 'grid' with "
                      "enabled: true and non-empty d and H lists)")
    return [case for _, case in cases.values()]


def cases_from_config(config: dict) -> list[Case]:
    """Resolve the case list: explicit ``cases`` first, then the ``grid`` (if enabled).

    Raises ConfigError naming the key when two cases share an id with different parameters
    or when there is no case.
    """
    errors: list[str] = []
    cases = _resolve_cases(config, errors)
    if errors:
        raise ConfigError(errors)
    return cases


def _physics_errors(physics: dict) -> list[str]:
    """The scene schema's problems with the config's ``physics`` overrides, keys named
    ``physics.<field>`` (the scene's defaults are not filled in: unset fields keep them)."""
    from sphflume.scene.loader import scene_schema

    schema = scene_schema()
    wrapper = {"type": "object", "properties": {"physics": schema["properties"]["physics"]},
               "$defs": schema["$defs"]}  # physics.sps_region refers to #/$defs/open_box
    return schema_errors({"physics": physics}, wrapper)


def _cross_checks(config: dict, errors: list[str]) -> None:
    """Checks across keys of a schema-valid config with its defaults filled."""
    end_time = config["resolution"]["end_time"]
    start, end = config["analysis"]["window"]
    window = short_repr(config["analysis"]["window"])
    if not start < end:
        errors.append(f"analysis.window: {window} does not start before it ends "
                      f"(allowed: start < end)")
    if end > end_time:
        errors.append(f"analysis.window: {window} ends after resolution.end_time = "
                      f"{end_time:g} s (allowed: end <= {end_time:g}; the run has no data "
                      f"after it)")
    geometry = config["geometry"]
    low, high = geometry["mound_height"], geometry["wall_crest"]
    if not low < high:
        errors.append(f"geometry.wall_crest: {high:g} m is not above geometry.mound_height = "
                      f"{low:g} m (allowed: wall_crest > mound_height)")
    depths = [(f"cases[{n}].d", c["d"]) for n, c in enumerate(config["cases"])]
    if config["grid"].get("enabled"):
        depths += [(f"grid.d[{n}]", d) for n, d in enumerate(config["grid"]["d"])]
    for key, d in depths:
        if not low < d < high:
            errors.append(f"{key}: {d:g} m is outside the breakwater's range (allowed: "
                          f"geometry.mound_height = {low:g} < d < geometry.wall_crest = "
                          f"{high:g} m; at or below the mound height the wall toe is dry)")
    _resolve_cases(config, errors)
    errors.extend(_physics_errors(config["physics"]))
    cost = config["cost"]
    if 1 not in cost["threads"]:
        errors.append(f"cost.threads: {short_repr(cost['threads'])} has no 1 (allowed: a list "
                      "of thread counts with 1 among them: the projection starts from the "
                      "one-thread cost)")
    low_d = geometry["mound_height"]
    if not low_d < cost["case"]["d"] < high:
        errors.append(f"cost.case.d: {cost['case']['d']:g} m is outside the breakwater's range "
                      f"(allowed: geometry.mound_height = {low_d:g} < d < geometry.wall_crest "
                      f"= {high:g} m)")
    conv = config["convergence"]
    if conv["cases"] and not errors:
        known = {case.id for case in cases_from_config(config)}
        for n, case_id in enumerate(conv["cases"]):
            if case_id not in known:
                errors.append(f"convergence.cases[{n}]: {case_id!r} is not a case id of this "
                              f"config (allowed: {', '.join(sorted(known))})")
    if len(set(conv["dx"])) != len(conv["dx"]):
        errors.append(f"convergence.dx: {short_repr(conv['dx'])} repeats a value (allowed: "
                      "distinct spacings)")
    conv_window = conv.get("window", config["analysis"]["window"])
    conv_end = conv.get("end_time", end_time)
    if "window" in conv and not conv_window[0] < conv_window[1]:
        errors.append(f"convergence.window: {short_repr(conv_window)} does not start before it "
                      f"ends (allowed: start < end)")
    if ("window" in conv or "end_time" in conv) and conv_end < conv_window[1]:
        key = "convergence.end_time" if "end_time" in conv else "resolution.end_time"
        errors.append(f"{key}: {conv_end:g} s ends before the convergence runs' window "
                      f"{short_repr(conv_window)} (allowed: end_time >= {conv_window[1]:g} s)")


def validate_config(config, source: str = "config") -> dict:
    """Check a study config (schema, then across keys), fill its defaults in place, return it.

    Raises :class:`ConfigError` listing every problem, each naming the key.
    """
    if not isinstance(config, dict):
        raise ConfigError([f"(top level): expected a mapping of config keys, got "
                           f"{short_repr(config)}"], source)
    messages = schema_errors(config, config_schema())
    if messages:
        raise ConfigError(messages, source)
    fill_defaults(config, config_schema())
    errors: list[str] = []
    _cross_checks(config, errors)
    if errors:
        raise ConfigError(errors, source)
    return config


def read_config(path, source: str | None = None) -> dict:
    """Parse a study config YAML file (YAML 1.1, as Snakemake reads it), without checks."""
    import yaml

    path = Path(path)
    source = source or str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError([f"cannot read the config file: {exc}"], source) from None
    try:
        config = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError([f"YAML syntax error: {' '.join(str(exc).split())}"],
                          source) from None
    except (ValueError, RecursionError) as exc:  # e.g. an integer of more than 4300 digits
        raise ConfigError([f"YAML: cannot read a value: {exc}"], source) from None
    return {} if config is None else config


def load_config(path, source: str | None = None) -> dict:
    """Read a study config YAML file and validate it (defaults filled): see validate_config."""
    return validate_config(read_config(path, source), source or str(path))
