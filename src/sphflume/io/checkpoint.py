"""Checkpoints: one uncompressed ``.npz`` per checkpoint, verified on load.

A checkpoint holds named numpy arrays (the solver state, the recorders' :meth:`state`) and a
JSON metadata entry ``__meta__`` with the format version, simulated time, step, package version,
physics hash, the array names/dtypes/shapes and a SHA-256 over the array contents. Loading checks
the hash, so a truncated or corrupted file is rejected with an error naming it, never half-read.

Rotation: ``save_checkpoint(dir/"checkpoint.npz", ...)`` writes the new file under a temporary
name; once it is complete on disk the old ``checkpoint.npz`` is renamed to
``checkpoint.prev.npz`` and the new one takes its place. At every instant at least one complete
checkpoint exists (after the first). :func:`latest_checkpoint` returns the newest one that
verifies. Arrays round-trip bitwise (float64, int64, bool, ...); object arrays are refused
(no pickling).
"""
from __future__ import annotations

import hashlib
import json
import os
import zipfile
from collections.abc import Mapping
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from sphflume import __version__
from sphflume.io.atomic import atomic_write

FORMAT_VERSION = 1
META_KEY = "__meta__"


class CheckpointError(RuntimeError):
    """A checkpoint file is missing, truncated, corrupted or of an unknown format."""


class CheckpointMismatchError(CheckpointError):
    """A valid checkpoint that does not belong to this run (e.g. other physics)."""


def previous_path(path: str | os.PathLike) -> Path:
    """``dir/name.npz`` -> ``dir/name.prev.npz``: where the previous checkpoint is kept."""
    path = Path(path)
    return path.with_name(path.stem + ".prev" + path.suffix)


def arrays_digest(arrays: Mapping[str, np.ndarray]) -> str:
    """SHA-256 (hex) over the names, dtypes, shapes and bytes of ``arrays``, in name order."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        a = np.ascontiguousarray(arrays[name])
        h.update(name.encode())
        h.update(b"\0" + a.dtype.str.encode() + b"\0" + repr(a.shape).encode() + b"\0")
        if a.size:
            h.update(a.reshape(-1).view(np.uint8))
    return h.hexdigest()


def _check_arrays(path: Path, arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    out = {}
    for name, value in arrays.items():
        if not isinstance(name, str) or not name or name == META_KEY or "/" in name:
            raise ValueError(f"checkpoint {path}: bad array name {name!r}")
        a = np.asarray(value)
        if a.dtype.hasobject:
            raise TypeError(f"checkpoint {path}: array {name!r} has object dtype; "
                            "only plain numeric, bool and fixed-width string arrays are stored")
        out[name] = a
    return out


def save_checkpoint(path: str | os.PathLike, arrays: Mapping[str, np.ndarray],
                    meta: Mapping[str, object]) -> Path:
    """Write a checkpoint to ``path`` (``.npz``), keeping the previous one as ``*.prev.npz``.

    ``meta`` must contain ``time`` (s) and ``step``; it may add any JSON-serialisable entries.
    ``format_version``, ``sphflume_version``, ``created_utc`` and (unless given)
    ``physics_hash`` are filled in. Returns the path.
    """
    path = Path(path)
    if path.suffix != ".npz":
        raise ValueError(f"checkpoint path must end in .npz, got {path}")
    for key in ("time", "step"):
        if key not in meta:
            raise ValueError(f"checkpoint {path}: meta needs {key!r}")
    arrays = _check_arrays(path, arrays)
    full_meta = dict(meta)
    full_meta["time"] = float(meta["time"])
    full_meta["step"] = int(meta["step"])
    full_meta["format_version"] = FORMAT_VERSION
    full_meta["sphflume_version"] = __version__
    full_meta["created_utc"] = datetime.now(timezone.utc).isoformat(timespec="seconds")
    if "physics_hash" not in full_meta:
        from sphflume.provenance import physics_hash
        full_meta["physics_hash"] = physics_hash()
    full_meta["arrays"] = {n: {"dtype": a.dtype.str, "shape": list(a.shape)}
                           for n, a in sorted(arrays.items())}
    full_meta["sha256"] = arrays_digest(arrays)
    try:
        meta_text = json.dumps(full_meta, sort_keys=True)
    except TypeError as exc:
        raise TypeError(f"checkpoint {path}: meta must be JSON-serialisable ({exc})") from None

    def write(tmp: Path) -> None:
        with open(tmp, "wb") as fh:  # a file object, so numpy does not append ".npz"
            np.savez(fh, **arrays, **{META_KEY: np.array(meta_text)})

    def keep_previous() -> None:
        if path.exists():
            os.replace(path, previous_path(path))

    atomic_write(path, write, before_replace=keep_previous)
    return path


def load_checkpoint(path: str | os.PathLike, *, physics_hash: str | None = None,
                    scene_hash: str | None = None) -> tuple[dict[str, np.ndarray], dict]:
    """Read and verify a checkpoint; returns ``(arrays, meta)``.

    Raises :class:`CheckpointError` (naming the file) if it is missing, unreadable, truncated,
    of another format version, or if its contents do not match the stored SHA-256; and
    :class:`CheckpointMismatchError` if ``physics_hash`` or ``scene_hash`` is given and differs
    from the file's (a file without a ``scene_hash`` entry differs from any).
    """
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    try:
        with np.load(path, allow_pickle=False) as npz:
            names = list(npz.files)
            if META_KEY not in names:
                raise CheckpointError(f"checkpoint {path} has no {META_KEY} entry "
                                      "(not a sphflume checkpoint, or truncated)")
            meta = json.loads(str(npz[META_KEY][()]))
            arrays = {n: npz[n] for n in names if n != META_KEY}
    except CheckpointError:
        raise
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile,
            zipfile.LargeZipFile) as exc:
        raise CheckpointError(f"checkpoint {path} is unreadable (truncated or corrupted?): "
                              f"{type(exc).__name__}: {exc}") from exc
    except Exception as exc:  # zlib/struct errors from a damaged archive
        raise CheckpointError(f"checkpoint {path} is unreadable: "
                              f"{type(exc).__name__}: {exc}") from exc
    if meta.get("format_version") != FORMAT_VERSION:
        raise CheckpointError(f"checkpoint {path} has format version "
                              f"{meta.get('format_version')!r}; this sphflume reads "
                              f"{FORMAT_VERSION}")
    if sorted(arrays) != sorted(meta.get("arrays", {})):
        raise CheckpointError(f"checkpoint {path}: stored arrays {sorted(arrays)} differ from "
                              f"its metadata {sorted(meta.get('arrays', {}))}")
    digest = arrays_digest(arrays)
    if digest != meta.get("sha256"):
        raise CheckpointError(f"checkpoint {path} is corrupted: SHA-256 of its arrays is "
                              f"{digest}, metadata says {meta.get('sha256')}")
    if physics_hash is not None and meta.get("physics_hash") != physics_hash:
        raise CheckpointMismatchError(
            f"checkpoint {path} was written by other physics (physics_hash "
            f"{meta.get('physics_hash')!r}, this code {physics_hash!r}); not resuming from it")
    if scene_hash is not None and meta.get("scene_hash") != scene_hash:
        raise CheckpointMismatchError(
            f"checkpoint {path} was written for another scene (scene_hash "
            f"{meta.get('scene_hash')!r}, this scene {scene_hash!r}); not resuming from it")
    return arrays, meta


def latest_checkpoint(directory: str | os.PathLike, name: str = "checkpoint.npz", *,
                      physics_hash: str | None = None, scene_hash: str | None = None
                      ) -> Path | None:
    """The newest valid checkpoint among ``directory/name`` and its ``.prev`` twin, or None.

    Each candidate is fully verified (:func:`load_checkpoint`); invalid ones are skipped
    (a warning says why). "Newest" means the larger simulated time, then step.
    """
    found = load_latest_checkpoint(directory, name, physics_hash=physics_hash,
                                   scene_hash=scene_hash)
    return None if found is None else found[0]


def load_latest_checkpoint(directory: str | os.PathLike, name: str = "checkpoint.npz", *,
                           physics_hash: str | None = None, scene_hash: str | None = None,
                           skipped=None) -> tuple[Path, dict[str, np.ndarray], dict] | None:
    """Like :func:`latest_checkpoint`, but returns ``(path, arrays, meta)`` (one read).

    ``skipped``: called with the message for each candidate skipped (default: a warning)."""
    import warnings

    if skipped is None:
        def skipped(message):
            warnings.warn(message, RuntimeWarning, stacklevel=3)
    current = Path(directory) / name
    best = None
    for candidate in (current, previous_path(current)):
        if not candidate.exists():
            continue
        try:
            arrays, meta = load_checkpoint(candidate, physics_hash=physics_hash,
                                           scene_hash=scene_hash)
        except CheckpointError as exc:
            skipped(f"skipping checkpoint: {exc}")
            continue
        key = (meta["time"], meta["step"])
        if best is None or key > best[0]:
            best = (key, candidate, arrays, meta)
    return None if best is None else best[1:]
