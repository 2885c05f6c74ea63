"""Lanes per thread of the E1926 kernel (chosen from the host CPU) and the checks of
``iri`` fused into the kernel's pass."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from jointride import iri
from jointride.errors import InputError
from jointride.model.roughness import random_profile
from jointride.standards import _kernel as K
from jointride.standards import e1926
from jointride.standards.e1926 import base_samples, transition_matrices

GD0 = 64e-6  # ISO 8608 class B roughness [m^3]


@pytest.mark.parametrize(
    "name, features, lanes",
    [
        ("skylake-avx512", "+64bit,+avx,+avx2,+fma,+avx512f,+avx512dq", 16),
        ("znver4", "+avx2,+avx512f,+avx512vl", 16),
        ("znver1", "+64bit,+avx,+avx2,+fma,-avx512f,-avx512vl", 4),
        ("haswell", "+avx,+avx2,+fma,-avx512f", 4),
        ("x86-64", "+64bit,+sse2,-avx,-avx2,-avx512f", 4),
    ],
)
def test_host_lanes_follow_the_register_file(name, features, lanes):
    # 32 zmm registers (AVX-512): 16 lanes = 8 registers of state; 16 vector
    # registers (AVX2, SSE2): 4 lanes, which do not spill the state
    assert K._jit().host_lanes(name, features) == lanes


def _run(code: str, lanes: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, JOINTRIDE_E1926_LANES=lanes)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, timeout=600)


def test_lanes_override_is_checked():
    out = _run("from jointride.standards import _kernel as K; K.LANES", "6")
    assert out.returncode != 0
    assert "JOINTRIDE_E1926_LANES='6'" in out.stderr and "expected one of 4, 8" in out.stderr


def test_lanes_override_gives_the_sequential_numbers():
    """With 8 lanes (not this host's choice unless AVX-512 gives 16) the chunked kernel,
    rebuilt uncached, carries the sequential recursion's sums to 1e-12 relative."""
    code = """
import numpy as np
from jointride.model.roughness import random_profile
from jointride.standards import _kernel as K
from jointride.standards.e1926 import initial_state, transition_matrices, base_samples
dx = 0.025
st, pr = transition_matrices(dx)
w = K.warmup_samples(st)
n = K.LANES * K.MIN_CHUNK_WARMUPS * w + base_samples(dx) + 37
y = random_profile(n, dx, 64e-6, rng=5)
z0 = initial_state(y, dx)
assert K.plan_tasks(n - base_samples(dx), st, 1)[0] == 1
got = K.abs_rate_sum(y, dx, st, pr, z0, threads=1, engine="jit")[0]
want = K.abs_rate_sum(y, dx, st, pr, z0, fast=False, engine="jit")[0]
print(K.LANES, abs(got / want - 1))
"""
    out = _run(code, "8")
    assert out.returncode == 0, out.stderr
    lanes, rel = out.stdout.split()
    assert int(lanes) == 8
    assert float(rel) <= 1e-12


def _long_profile(dx: float) -> np.ndarray:
    st, _ = transition_matrices(dx)
    n = 2 * K.LANES * K.MIN_CHUNK_WARMUPS * K.warmup_samples(st) + base_samples(dx) + 13
    return random_profile(n, dx, GD0, rng=21)


@pytest.fixture
def compiled():
    """The compiled kernels for every length (a batch's engine): the profiles of these
    tests are shorter than :data:`K.JIT_MIN_INTERVALS`, where ``auto`` takes numpy."""
    from jointride.jit import compiled_engine

    with compiled_engine():
        yield


def test_fused_checks_skip_the_scan_and_change_no_bit(monkeypatch, compiled):
    dx = 0.025
    y = _long_profile(dx)
    checked = iri(y.astype(">f8"), dx)  # not native float64: scanned first
    scans = []
    real = e1926.check_profile
    monkeypatch.setattr(e1926, "check_profile", lambda *a, **k: scans.append(1) or real(*a, **k))
    assert iri(y, dx) == checked
    assert scans == []  # a finite profile is not scanned before or after the kernel


@pytest.mark.parametrize("value, message", [(np.nan, "dropouts"), (np.inf, "finite values"),
                                            (-np.inf, "finite values")])
def test_fused_checks_name_the_first_bad_sample(value, message, compiled):
    """A refused sample anywhere, including the warm-up of a chunk (counted by the chunk
    before), a chunk's first interval, the tail and the last sample (which enters only
    the last interval), is reported by its position."""
    dx = 0.025
    y = _long_profile(dx)
    k = base_samples(dx)
    n = len(y) - k
    st, _ = transition_matrices(dx)
    ntask, w = K.plan_tasks(n, st)
    assert ntask >= 1
    groups = ntask * K.LANES
    step = (n + (groups - 1) * w) // groups - w
    where = [0, 1, k, step, step + w - 1, step + w, (groups - 1) * step + 5, n - 1,
             len(y) - 2, len(y) - 1, len(y) // 3]
    for p in where:
        bad = y.copy()
        bad[p] = value
        bad[p + 1:p + 3] = value  # only the first one is named
        if p + 1 >= len(y):
            bad = y.copy()
            bad[p] = value
        with pytest.raises(InputError, match=rf"elevation\[{p}\]=.*{message}"):
            iri(bad, dx)


@pytest.mark.parametrize("threads", [1, 2])
def test_chunked_jerk_kernel_with_its_own_lanes(threads):
    """The jerk kernel keeps ``JERK_LANES`` (16) lanes whatever the E1926 count: its
    chunked path runs and gives the sequential kernel's sum to 1e-9 relative."""
    from jointride.profiles.jerk import _jerk_setup

    dx = 0.025
    jit = K._jit()
    y = random_profile(10, dx, GD0, rng=3)
    model = _jerk_setup(y, dx, 80.0 / 3.6, "liu-wang")
    phi = model[2]
    w = K.warmup_samples(phi)
    n = threads * jit.JERK_LANES * K.MIN_CHUNK_WARMUPS * w + 14
    y = random_profile(n, dx, GD0, rng=4)
    model = _jerk_setup(y, dx, 80.0 / 3.6, "liu-wang")
    assert K.plan_tasks(n - 1, phi, threads, jit.JERK_LANES, K.MIN_CHUNK_WARMUPS)[0] == threads
    assert K.plan_tasks(n - 1, phi, threads, jit.JERK_LANES + 1, K.MIN_CHUNK_WARMUPS)[0] < threads
    got, cnt = K.jerk_square_sum(*model, start=7, threads=threads, engine="jit")
    want, cnt2 = K.jerk_square_sum(*model, start=7, fast=False, engine="jit")
    assert cnt == cnt2 == n - 1 - 7
    assert got == pytest.approx(want, rel=1e-9, abs=0.0)
    assert got != want  # a different summation: the chunked path ran
