"""Resident memory of this process, from Linux's /proc: what the benchmarks report per particle.

A per-particle figure is the peak resident memory of the measured part above the resident
memory just before it (after the compile or cache-load run and a garbage collection), divided
by the particle count: the interpreter, the libraries and the compiled kernels (about 170-270 MB
here, whatever the size) are a fixed cost, not a cost per particle. The peak is reset before
the measured part by writing 5 to /proc/self/clear_refs (Linux >= 4.0), so an earlier, larger
peak (a compile, the previous size) does not hide in it.
"""
from __future__ import annotations

import gc
import os
import resource


def current_bytes() -> int:
    """Resident memory now (bytes): /proc/self/statm's resident pages."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def peak_bytes() -> int:
    """Peak resident memory since the last :func:`reset_peak` (bytes): VmHWM of
    /proc/self/status; the process's whole-life peak (getrusage) where that is missing."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def reset_peak() -> bool:
    """Collect garbage and reset the peak to the resident memory now; False where the kernel
    does not allow it (then :func:`peak_bytes` is the whole life's peak, an upper bound)."""
    gc.collect()
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        return False
    return True


class PeakAbove:
    """Context: ``with PeakAbove() as m: ...`` then ``m.base`` (bytes before), ``m.peak`` (peak
    during the block, bytes) and ``m.per(n)`` ((peak - base) / n, bytes)."""

    def __enter__(self):
        self.exact = reset_peak()
        self.base = current_bytes()
        return self

    def __exit__(self, *exc):
        self.peak = peak_bytes()
        return False

    def per(self, n: int) -> float:
        return (self.peak - self.base) / n
