"""In-memory time-series recorder for a run, and its netCDF layout (``forces.nc``).

The run loop appends one sample at a time: a time and a dict of arrays, one entry per series.
Samples go into growable numpy buffers (capacity doubles when full, so appending is amortised
O(1) per value and no Python lists of floats are kept). :meth:`SeriesRecorder.to_dataset`
turns the buffers into an :class:`xarray.Dataset` that follows the contract documented in
``docs/output.md``; :meth:`state` / :meth:`from_state` turn the recorder into plain numpy arrays
for a checkpoint and back, exactly.

Sampling rule (what the run loop should do): output times are ``t_start + k / sampling_rate_hz``;
the first solver step whose time is at or after an output time is recorded, with its own time
and values (no interpolation). :meth:`SeriesRecorder.is_due` answers "record this step?".
One step that passes several output times is recorded once.
"""
from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

SAMPLING_RULE = "value at the first solver step at or after each output time (no interpolation)"

#: entity dimensions a series may have (None = one value per time)
ENTITY_DIMS = ("panel", "probe", "gauge", "block")

#: global attributes the run loop is expected to pass to :meth:`SeriesRecorder.to_dataset`.
EXPECTED_ATTRS = (
    "title", "Conventions", "source", "history", "scene_yaml", "case", "dx_m", "n_fluid",
    "n_wall", "steps", "threads", "wall_seconds", "ns_per_interaction", "ns_per_particle_step",
    "sphflume_version", "git_revision", "physics_hash", "still_water_level_m", "wave_height_m",
    "wave_period_s", "depth_m", "complete",
)

STORAGE_NOTE = ("wall_force, probe_pressure, gauge_elevation and block_force_x/z are stored as "
                "float32 with zlib compression (level 4); time, coordinates and paddle motion "
                "as float64")

#: block coordinates (name -> units, long_name), each of dimension ``block``
BLOCK_COORDS = {
    "block_x": ("m", "x of the block's centre"),
    "block_z": ("m", "z of the block's centre (vertical, from the bottom reference)"),
    "block_width": ("m", "side of the block along its own x axis (bottom and top faces)"),
    "block_height": ("m", "side of the block along its own z axis (left and right faces)"),
    "block_angle": ("degree", "rotation of the block, counter-clockwise"),
}


@dataclass(frozen=True)
class SeriesSpec:
    """One recorded series: its name, entity dimension (or None), dtypes and CF attributes.

    ``dtype`` is the in-memory dtype (float64 for physical values, so checkpoints are exact);
    ``store_dtype`` the dtype written to netCDF.
    """

    name: str
    dim: str | None
    units: str
    long_name: str
    standard_name: str | None = None
    dtype: str = "float64"
    store_dtype: str = "float64"
    attrs: Mapping[str, object] = field(default_factory=dict)

    def __post_init__(self):
        if self.dim is not None and self.dim not in ENTITY_DIMS:
            raise ValueError(f"series {self.name!r}: dim must be one of {ENTITY_DIMS} or None, "
                             f"not {self.dim!r}")


#: the series of the forces.nc contract, by name
CONTRACT_SERIES: dict[str, SeriesSpec] = {s.name: s for s in (
    SeriesSpec("wall_force", "panel", "N m-1",
               "horizontal force per metre of wall, pressure integrated over the panel",
               store_dtype="float32"),
    SeriesSpec("probe_pressure", "probe", "Pa",
               "gauge pressure of the water at the probe (kernel interpolation; 0 where dry)",
               standard_name="sea_water_pressure_due_to_sea_water", store_dtype="float32"),
    SeriesSpec("probe_dry", "probe", "1",
               "dry-probe flag: 1 = no fluid near the probe, pressure reported as 0",
               dtype="int8", store_dtype="int8",
               attrs={"flag_values": np.array([0, 1], dtype=np.int8),
                      "flag_meanings": "wet dry"}),
    SeriesSpec("gauge_elevation", "gauge", "m",
               "free-surface elevation above still water level", store_dtype="float32"),
    SeriesSpec("block_force_x", "block", "N m-1",
               "horizontal force of the water on the block per metre of width, pressure "
               "integrated round its wetted faces (positive towards +x)",
               store_dtype="float32"),
    SeriesSpec("block_force_z", "block", "N m-1",
               "vertical force of the water on the block per metre of width, pressure "
               "integrated round its wetted faces (positive upwards)",
               store_dtype="float32"),
    SeriesSpec("paddle_position", None, "m",
               "horizontal position of the piston paddle relative to its rest position"),
    SeriesSpec("paddle_velocity", None, "m s-1", "horizontal velocity of the piston paddle"),
    SeriesSpec("paddle_gauge_elevation", None, "m",
               "free-surface elevation at the paddle's absorption gauge (moving with the "
               "paddle, attribute paddle_gauge_distance_m in front of its face), less the "
               "reading there after the settle (paddle_gauge_datum_m): what the active "
               "absorption measures"),
    SeriesSpec("paddle_gauge_target", None, "m",
               "the absorption's reference elevation at its gauge: linear wave theory of "
               "the commanded motion there, evanescent near field included"),
    SeriesSpec("fluid_volume", None, "m2",
               "volume of the fluid per metre of width: sum of mass / density over the fluid "
               "particles in the interactions (escaped ones excluded)"),
    SeriesSpec("flume_level", None, "m",
               "flume-mean free-surface elevation above still water: the highest fluid "
               "particle of each column 2 dx wide over the initial fluid (less the paddle's "
               "half stroke), plus dx/2, averaged over the columns; its change from t = 0 is "
               "a change of the fluid's area, which fluid_volume misses where the particles "
               "pack closer than their volumes say"),
    SeriesSpec("escaped_particles", None, "1",
               "number of fluid particles removed so far (left the domain or non-finite), "
               "cumulative", dtype="int64", store_dtype="int64"),
)}


_PY_SCALARS = (float, int, bool)


class _Buffer:
    """A growable (capacity, width) array; rows are samples."""

    __slots__ = ("data", "n", "row_shape")

    def __init__(self, width: int | None, dtype, capacity: int):
        self.row_shape = () if width is None else (width,)
        self.data = np.zeros((capacity,) + self.row_shape, dtype=dtype)
        self.n = 0

    def reserve(self, needed: int) -> None:
        cap = self.data.shape[0]
        if needed <= cap:
            return
        new_cap = max(needed, 2 * cap, 16)
        grown = np.zeros((new_cap,) + self.data.shape[1:], dtype=self.data.dtype)
        grown[: self.n] = self.data[: self.n]
        self.data = grown

    def view(self) -> np.ndarray:
        return self.data[: self.n]


def _as_str_array(values: Iterable[str], what: str) -> np.ndarray:
    out = np.array([str(v) for v in values], dtype=str)
    if out.ndim != 1:
        raise ValueError(f"{what} must be a 1-D sequence of names")
    if len(set(out.tolist())) != len(out):
        raise ValueError(f"{what} must be unique, got {out.tolist()}")
    return out


def _as_float_array(values, n: int, what: str) -> np.ndarray:
    out = np.asarray(values, dtype=np.float64).reshape(-1)
    if out.shape != (n,):
        raise ValueError(f"{what} must have {n} values, got {out.shape[0]}")
    return out


class SeriesRecorder:
    """Collects the time series of one run (see module docstring and docs/output.md).

    Parameters
    ----------
    sampling_rate_hz:
        Output rate (Hz) of every series; all series share the ``time`` dimension.
    panels, hydrostatic_force:
        Force-panel names and each panel's still-water hydrostatic force (N/m).
    probe_x, probe_z, probe_panel, probe_name:
        Pressure-probe positions (m), the panel each probe belongs to ("" for a free probe)
        and optional names. Probes are indexed 0..n-1 in this order.
    gauges, gauge_x:
        Free-surface gauge names and x positions (m).
    blocks, block_coords, block_hydrostatic_force:
        Block names, their coordinates (a dict with the keys of :data:`BLOCK_COORDS`, one
        value per block) and each block's still-water force, shape (n_block, 2): x, z (N/m).
    series:
        Names of the series recorded (each append must give exactly these). Default: every
        contract series whose entity dimension is non-empty (paddle and escaped-particle series
        always). Pass e.g. a list without the paddle series for a scene with no paddle.
    extra_series:
        Additional :class:`SeriesSpec` beyond the contract (recorded in addition to ``series``).
    t_start:
        Time (s) of the first output time.
    initial_capacity:
        Samples reserved up front (the buffers grow by doubling after that).
    """

    def __init__(self, sampling_rate_hz: float, *, panels: Sequence[str] = (),
                 hydrostatic_force: Sequence[float] | None = None,
                 probe_x: Sequence[float] = (), probe_z: Sequence[float] = (),
                 probe_panel: Sequence[str] | None = None,
                 probe_name: Sequence[str] | None = None,
                 gauges: Sequence[str] = (), gauge_x: Sequence[float] = (),
                 blocks: Sequence[str] = (), block_coords: Mapping[str, Sequence[float]] | None = None,
                 block_hydrostatic_force=None,
                 series: Iterable[str] | None = None,
                 extra_series: Iterable[SeriesSpec] = (),
                 t_start: float = 0.0, initial_capacity: int = 4096):
        rate = float(sampling_rate_hz)
        if not (math.isfinite(rate) and rate > 0):
            raise ValueError(f"sampling_rate_hz must be a positive number, got {sampling_rate_hz}")
        self.sampling_rate_hz = rate
        self.t_start = float(t_start)

        self.panels = _as_str_array(panels, "panel names")
        n_panel = len(self.panels)
        self.hydrostatic_force = (np.zeros(n_panel) if hydrostatic_force is None else
                                  _as_float_array(hydrostatic_force, n_panel, "hydrostatic_force"))
        self.probe_x = np.asarray(probe_x, dtype=np.float64).reshape(-1)
        n_probe = len(self.probe_x)
        self.probe_z = _as_float_array(probe_z, n_probe, "probe_z")
        self.probe_panel = (np.full(n_probe, "", dtype=str) if probe_panel is None
                            else np.array([str(p) for p in probe_panel], dtype=str))
        if self.probe_panel.shape != (n_probe,):
            raise ValueError(f"probe_panel must have {n_probe} entries, "
                             f"got {self.probe_panel.shape[0]}")
        unknown = set(self.probe_panel.tolist()) - set(self.panels.tolist()) - {""}
        if unknown:
            raise ValueError(f"probe_panel names panels that do not exist: {sorted(unknown)}")
        self.probe_name = (None if probe_name is None
                           else _as_str_array(probe_name, "probe names"))
        if self.probe_name is not None and self.probe_name.shape != (n_probe,):
            raise ValueError(f"probe_name must have {n_probe} entries")
        self.gauges = _as_str_array(gauges, "gauge names")
        self.gauge_x = _as_float_array(gauge_x, len(self.gauges), "gauge_x")
        self.blocks = _as_str_array(blocks, "block names")
        n_block = len(self.blocks)
        coords = block_coords or {}
        unknown = set(coords) - set(BLOCK_COORDS)
        if unknown:
            raise ValueError(f"unknown block coordinates {sorted(unknown)}; known: "
                             f"{sorted(BLOCK_COORDS)}")
        self.block_coords = {k: _as_float_array(coords.get(k, np.zeros(n_block)), n_block, k)
                             for k in BLOCK_COORDS}
        self.block_hydrostatic_force = (
            np.zeros((n_block, 2)) if block_hydrostatic_force is None else
            _as_float_array(block_hydrostatic_force, 2 * n_block,
                            "block_hydrostatic_force").reshape(n_block, 2))
        self._sizes = {"panel": n_panel, "probe": n_probe, "gauge": len(self.gauges),
                       "block": n_block}

        specs = dict(CONTRACT_SERIES)
        for spec in extra_series:
            if spec.name in specs:
                raise ValueError(f"extra series {spec.name!r} clashes with a contract series")
            specs[spec.name] = spec
        if series is None:
            chosen = [n for n, s in CONTRACT_SERIES.items()
                      if s.dim is None or self._sizes[s.dim] > 0]
        else:
            chosen = list(series)
            unknown = [n for n in chosen if n not in specs]
            if unknown:
                raise ValueError(f"unknown series {unknown}; known: {sorted(specs)}")
        chosen += [s.name for s in extra_series if s.name not in chosen]
        for name in chosen:
            dim = specs[name].dim
            if dim is not None and self._sizes[dim] == 0:
                raise ValueError(f"series {name!r} needs at least one {dim}")
        self.specs: dict[str, SeriesSpec] = {n: specs[n] for n in chosen}

        cap = max(int(initial_capacity), 1)
        self._capacity = cap
        self._names = frozenset(self.specs)
        self._time = _Buffer(None, np.float64, cap)
        self._buffers = {n: _Buffer(None if s.dim is None else self._sizes[s.dim], s.dtype, cap)
                         for n, s in self.specs.items()}
        self._next_index = 0  # index k of the next output time t_start + k / rate

    # ------------------------------------------------------------------ sampling
    @property
    def n_samples(self) -> int:
        return self._time.n

    @property
    def next_output_time(self) -> float:
        """The next output time (s); the first step at or after it should be recorded."""
        return self.t_start + self._next_index / self.sampling_rate_hz

    def is_due(self, time: float) -> bool:
        """True if a solver step at ``time`` should be recorded."""
        # relative tolerance so that t_start + k/rate computed by the solver counts as "at"
        return time >= self.next_output_time - 1e-9 / self.sampling_rate_hz

    def append(self, time: float, values: Mapping[str, object]) -> None:
        """Record one sample: ``values`` maps every recorded series name to its value(s).

        Entity series take an array of the entity count; scalar series a number. Times must
        increase strictly. The next output time moves past ``time``.
        """
        t = float(time)
        n = self._time.n
        if n and not t > self._time.data[n - 1]:
            raise ValueError(f"sample times must increase: got t={t!r} s after "
                             f"t={self._time.data[n - 1]!r} s")
        if not math.isfinite(t):
            raise ValueError(f"sample time must be finite, got {t!r}")
        if values.keys() != self._names:
            missing = sorted(self._names - set(values))
            extra = sorted(set(values) - self._names)
            raise KeyError(f"append at t={t} s: missing series {missing}, unexpected {extra}; "
                           f"expected exactly {sorted(self._names)}")
        if n == self._capacity:
            self._grow(2 * n)
        # Fill row n of every buffer; the sample only counts once all succeeded, so a bad value
        # leaves the recorder as it was (row n is scratch until the counters move).
        for name, buf in self._buffers.items():
            v = values[name]
            want = buf.row_shape
            if type(v) is np.ndarray:
                shape = v.shape
            elif not want and type(v) in _PY_SCALARS:
                shape = ()
            else:
                v = np.asarray(v)
                shape = v.shape
            if shape != want:
                if v.size == (want[0] if want else 1) and (want or v.ndim <= 1):
                    v = v.reshape(want)
                else:
                    raise ValueError(f"append at t={t} s: {name!r} must have shape {want}, "
                                     f"got {shape}")
            buf.data[n] = v
        self._time.data[n] = t
        n += 1
        self._time.n = n
        for buf in self._buffers.values():
            buf.n = n
        self._next_index = max(self._next_index,
                               math.floor((t - self.t_start) * self.sampling_rate_hz + 1e-9) + 1)

    def _grow(self, needed: int) -> None:
        if needed <= self._capacity:
            return
        cap = max(needed, 2 * self._capacity, 16)
        self._time.reserve(cap)
        for buf in self._buffers.values():
            buf.reserve(cap)
        self._capacity = cap

    # ------------------------------------------------------------------ access
    @property
    def time(self) -> np.ndarray:
        """Sample times (s), a read-only view."""
        v = self._time.view()
        v.flags.writeable = False
        return v

    def series(self, name: str) -> np.ndarray:
        """Recorded values of ``name``, shape (time,) or (time, entity); a read-only view."""
        try:
            v = self._buffers[name].view()
        except KeyError:
            raise KeyError(f"no series {name!r}; recorded: {sorted(self._buffers)}") from None
        v.flags.writeable = False
        return v

    # ------------------------------------------------------------------ checkpoint state
    def state(self, prefix: str = "series.") -> dict[str, np.ndarray]:
        """Everything needed to rebuild this recorder, as numpy arrays (no pickling needed).

        Keys start with ``prefix`` so the dict can be merged with the solver's arrays into one
        checkpoint. Arrays are copies trimmed to the recorded samples.
        """
        config = {
            "format": 1,
            "sampling_rate_hz": self.sampling_rate_hz,
            "t_start": self.t_start,
            "next_index": self._next_index,
            "series": list(self.specs),
            "extra_series": [
                {"name": s.name, "dim": s.dim, "units": s.units, "long_name": s.long_name,
                 "standard_name": s.standard_name, "dtype": s.dtype,
                 "store_dtype": s.store_dtype}
                for s in self.specs.values() if s.name not in CONTRACT_SERIES],
        }
        out = {
            prefix + "config_json": np.array(json.dumps(config)),
            prefix + "panels": self.panels.copy(),
            prefix + "hydrostatic_force": self.hydrostatic_force.copy(),
            prefix + "probe_x": self.probe_x.copy(),
            prefix + "probe_z": self.probe_z.copy(),
            prefix + "probe_panel": self.probe_panel.copy(),
            prefix + "gauges": self.gauges.copy(),
            prefix + "gauge_x": self.gauge_x.copy(),
            prefix + "time": self._time.view().copy(),
        }
        if self._sizes["block"]:  # only with blocks (checkpoints without stay as they were)
            out[prefix + "blocks"] = self.blocks.copy()
            out[prefix + "block_hydrostatic_force"] = self.block_hydrostatic_force.copy()
            for k, v in self.block_coords.items():
                out[prefix + k] = v.copy()
        if self.probe_name is not None:
            out[prefix + "probe_name"] = self.probe_name.copy()
        for name, buf in self._buffers.items():
            out[prefix + "data." + name] = buf.view().copy()
        return out

    @classmethod
    def from_state(cls, arrays: Mapping[str, np.ndarray], prefix: str = "series.",
                   initial_capacity: int = 4096) -> "SeriesRecorder":
        """Rebuild a recorder from :meth:`state` (extra keys in ``arrays`` are ignored)."""
        try:
            config = json.loads(str(arrays[prefix + "config_json"][()]))
        except KeyError:
            raise KeyError(f"no recorder state under prefix {prefix!r} "
                           f"(missing {prefix}config_json)") from None
        if config.get("format") != 1:
            raise ValueError(f"unsupported recorder state format {config.get('format')!r}")
        extra = [SeriesSpec(**e) for e in config["extra_series"]]
        rec = cls(
            config["sampling_rate_hz"], t_start=config["t_start"],
            panels=arrays[prefix + "panels"].tolist(),
            hydrostatic_force=arrays[prefix + "hydrostatic_force"],
            probe_x=arrays[prefix + "probe_x"], probe_z=arrays[prefix + "probe_z"],
            probe_panel=arrays[prefix + "probe_panel"].tolist(),
            probe_name=(arrays[prefix + "probe_name"].tolist()
                        if prefix + "probe_name" in arrays else None),
            gauges=arrays[prefix + "gauges"].tolist(), gauge_x=arrays[prefix + "gauge_x"],
            blocks=(arrays[prefix + "blocks"].tolist() if prefix + "blocks" in arrays else ()),
            block_coords={k: arrays[prefix + k] for k in BLOCK_COORDS if prefix + k in arrays},
            block_hydrostatic_force=arrays.get(prefix + "block_hydrostatic_force"),
            series=[n for n in config["series"] if n in CONTRACT_SERIES], extra_series=extra,
            initial_capacity=max(initial_capacity, len(arrays[prefix + "time"])),
        )
        times = np.asarray(arrays[prefix + "time"], dtype=np.float64)
        n = len(times)
        rec._grow(n)
        rec._time.data[:n] = times
        rec._time.n = n
        for name, buf in rec._buffers.items():
            data = np.asarray(arrays[prefix + "data." + name])
            if data.shape[0] != n:
                raise ValueError(f"recorder state: series {name!r} has {data.shape[0]} samples, "
                                 f"time has {n}")
            buf.data[:n] = data
            buf.n = n
        rec._next_index = int(config["next_index"])
        return rec

    # ------------------------------------------------------------------ dataset
    def to_dataset(self, metadata: Mapping[str, object] | None = None) -> xr.Dataset:
        """The recorded series as an xarray Dataset following the forces.nc contract.

        ``metadata`` becomes the global attributes (see :data:`EXPECTED_ATTRS`; missing ones
        are not invented; ``Conventions``, ``sampling_rate_hz``, ``sampling`` and ``storage``
        are always set here, ``complete`` defaults to "false"). Values must be str, int, float or bool (bools are written as
        "true"/"false"). Entities with no members (e.g. no gauges) have no dimension.
        """
        n_time = self.n_samples
        coords: dict[str, object] = {
            "time": ("time", self._time.view().copy(),
                     {"units": "s", "long_name": "simulated time", "standard_name": "time",
                      "axis": "T", "sampling": SAMPLING_RULE}),
        }
        if self._sizes["panel"]:
            coords["panel"] = ("panel", self.panels.astype(object),
                               {"long_name": "force panel name", "units": "1"})
        if self._sizes["probe"]:
            coords["probe"] = ("probe", np.arange(self._sizes["probe"], dtype=np.int32),
                               {"long_name": "pressure probe index", "units": "1"})
            coords["probe_x"] = ("probe", self.probe_x.copy(),
                                 {"units": "m", "long_name": "probe x position "
                                  "(horizontal, the scene's x)"})
            coords["probe_z"] = ("probe", self.probe_z.copy(),
                                 {"units": "m", "long_name": "probe z position "
                                  "(vertical, from the bottom reference)"})
            coords["probe_panel"] = ("probe", self.probe_panel.astype(object),
                                     {"long_name": "force panel the probe belongs to "
                                      "(empty for a free probe)", "units": "1"})
            if self.probe_name is not None:
                coords["probe_name"] = ("probe", self.probe_name.astype(object),
                                        {"long_name": "probe name", "units": "1"})
        if self._sizes["gauge"]:
            coords["gauge"] = ("gauge", self.gauges.astype(object),
                               {"long_name": "free-surface gauge name", "units": "1"})
            coords["gauge_x"] = ("gauge", self.gauge_x.copy(),
                                 {"units": "m", "long_name": "gauge x position "
                                  "(the scene's x)"})

        if self._sizes["block"]:
            coords["block"] = ("block", self.blocks.astype(object),
                               {"long_name": "block name", "units": "1"})
            for k, (units, long_name) in BLOCK_COORDS.items():
                coords[k] = ("block", self.block_coords[k].copy(),
                             {"units": units, "long_name": long_name})

        data_vars: dict[str, xr.Variable] = {}
        if self._sizes["panel"]:
            data_vars["hydrostatic_force"] = xr.Variable(
                "panel", self.hydrostatic_force.copy(),
                {"units": "N m-1", "long_name": "still-water hydrostatic force on the panel "
                 "(per metre of wall)"})
        if self._sizes["block"]:
            for axis, k in (("x", 0), ("z", 1)):
                data_vars[f"block_hydrostatic_force_{axis}"] = xr.Variable(
                    "block", self.block_hydrostatic_force[:, k].copy(),
                    {"units": "N m-1", "long_name": f"still-water hydrostatic force on the "
                     f"block, {axis} component (per metre of width)"})
        for name, spec in self.specs.items():
            values = self._buffers[name].view()
            attrs = {"units": spec.units, "long_name": spec.long_name}
            if spec.standard_name:
                attrs["standard_name"] = spec.standard_name
            attrs.update(spec.attrs)
            if spec.dim is None:
                var = xr.Variable("time", values.copy(), attrs)
            else:
                var = xr.Variable((spec.dim, "time"), np.ascontiguousarray(values.T), attrs)
            var.encoding.update(_encoding(spec, var.shape, n_time))
            data_vars[name] = var

        ds = xr.Dataset(data_vars, coords=coords)
        ds["time"].encoding.update({"dtype": "float64", "_FillValue": None})
        for c in ("probe_x", "probe_z", "gauge_x", *BLOCK_COORDS,
                  "block_hydrostatic_force_x", "block_hydrostatic_force_z"):
            if c in ds:
                ds[c].encoding["_FillValue"] = None
        if "hydrostatic_force" in ds:
            ds["hydrostatic_force"].encoding["_FillValue"] = None
        attrs = {}
        for key, value in (metadata or {}).items():
            attrs[str(key)] = _attr_value(key, value)
        attrs["Conventions"] = "CF-1.8"  # the layout written here, whatever was passed
        attrs["sampling_rate_hz"] = self.sampling_rate_hz
        attrs["sampling"] = SAMPLING_RULE
        attrs["storage"] = STORAGE_NOTE
        attrs.setdefault("complete", "false")
        ds.attrs = attrs
        return ds


def _encoding(spec: SeriesSpec, shape: tuple[int, ...], n_time: int) -> dict:
    enc: dict[str, object] = {"dtype": spec.store_dtype, "_FillValue": None}
    if spec.store_dtype != spec.dtype or spec.dim is not None:
        enc.update(zlib=True, complevel=4, shuffle=True)
    if n_time > 0 and all(s > 0 for s in shape):
        if spec.dim is None:
            enc["chunksizes"] = (min(n_time, 65536),)
        else:
            # about 1 MiB of float32 per chunk: up to 32 entities x a long stretch of time
            width = min(shape[0], 32)
            enc["chunksizes"] = (width, min(n_time, max(1024, (1 << 18) // width)))
    else:  # an empty dimension: let the library choose the layout, no filters
        for key in ("zlib", "complevel", "shuffle"):
            enc.pop(key, None)
    return enc


def _attr_value(key, value):
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (str, int, float, np.integer, np.floating)):
        return value
    if value is None:
        return ""
    raise TypeError(f"global attribute {key!r} must be str, int, float or bool, "
                    f"got {type(value).__name__}")
