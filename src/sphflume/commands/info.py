"""`sphflume info`: versions, Numba threads and cache location (for bug reports and run logs)."""
from __future__ import annotations

import json
import os
import platform


def register(sub) -> None:
    p = sub.add_parser("info", help="print versions, thread count and Numba cache directory")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def collect() -> dict:
    import numba
    import numpy

    from sphflume import __version__
    from sphflume.provenance import git_revision

    return {
        "sphflume": __version__,
        "git_revision": git_revision(),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "numba": numba.__version__,
        "numba_threads": numba.config.NUMBA_NUM_THREADS,
        "numba_cache_dir": os.environ.get("NUMBA_CACHE_DIR", ""),
        "machine": platform.machine(),
        "cpu": _cpu_model() or platform.processor(),
        "cpus": os.cpu_count(),
    }


def _cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo ('' where there is none)."""
    try:
        with open("/proc/cpuinfo") as f:
            return next((line.split(":", 1)[1].strip() for line in f
                         if line.startswith("model name")), "")
    except OSError:
        return ""


def run(args) -> int:
    info = collect()
    if args.json:
        print(json.dumps(info))
    else:
        for key, value in info.items():
            print(f"{key:16s} {value}")
    return 0
