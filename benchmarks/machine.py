"""The machine a benchmark ran on, printed with every table: CPU model, vector features,
cores and library versions (speed differs between CPU kinds: AVX2 and AVX-512 hosts get
different E1926 kernels, see docs/performance.md).

Imported by the scripts next to it (``from machine import describe``); it loads numba
and llvmlite only if they are already imported or ``llvm=True``.
"""

from __future__ import annotations

import os
import platform
import sys
from pathlib import Path

#: Vector features worth naming (x86); others are left out of the line.
SIMD_FEATURES = ("sse2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl", "neon")


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``), else ``platform.processor()``."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def vector_features() -> tuple[str, list[str]]:
    """LLVM's name for the host CPU and the vector features it reports."""
    from llvmlite import binding as llb

    flat = llb.get_host_cpu_features().flatten().split(",")
    return llb.get_host_cpu_name(), [f for f in SIMD_FEATURES if f"+{f}" in flat]


def versions() -> str:
    """Python and the numeric libraries loaded (numpy always)."""
    import numpy as np

    parts = [f"Python {platform.python_version()}", f"numpy {np.__version__}"]
    for mod in ("scipy", "pandas", "numba", "llvmlite"):
        if mod in sys.modules:
            parts.append(f"{mod} {getattr(sys.modules[mod], '__version__', '?')}")
    return ", ".join(parts)


def describe(llvm: bool = True) -> str:
    """One line: CPU model, LLVM CPU name and vector features, E1926 lanes, cores, versions.

    Parameters
    ----------
    llvm : bool
        Ask llvmlite for the CPU's name and features (imports llvmlite, ~50 ms).
    """
    line = f"Machine: {cpu_model()}"
    if llvm:
        try:
            name, simd = vector_features()
            from jointride.standards import _kernel_jit

            flat = ",".join(f"+{f}" for f in simd)
            line += (f" (LLVM: {name}; vector features {' '.join(simd) or '-'}; E1926 lanes "
                     f"{_kernel_jit.host_lanes(name, flat)})")
        except Exception as exc:  # noqa: BLE001 - a missing llvmlite must not stop a benchmark
            line += f" (vector features unknown: {type(exc).__name__})"
    line += f", {os.cpu_count()} logical cores, load {os.getloadavg()[0]:.1f}; {versions()}"
    return line
