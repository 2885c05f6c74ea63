"""The SIMD fallback of the chunked E1926 kernel (issue 17, item 1).

When the LLVM-IR lane kernels (``_kernel_jit._chunked`` / ``_chunked_one``, written
through numba's ``intrinsic`` API) do not compile, ``_kernel._run_chunked`` runs the
fallback written in plain numba (``_chunked_fb`` / ``_chunked_fb_one``: lane arrays
that LLVM vectorises), and only if that fails too the sequential kernel.  Here the IR
kernels are made to fail as a future numba would (a ``NumbaError`` at the call, before
any data is touched) and the fallback is checked

* against the sequential kernel (``_abs_rate_sum_seq`` / ``_abs_rate_block_seq``, itself
  checked against the plain-Python E1926 reference in ``test_kernel.py``): totals and
  block sums of 1, 7, 40 and 1000 intervals to 1e-12 relative (both kernels evaluate the
  same recursion; the chunked one may fuse multiply-adds and starts its chunks from a
  warm-up whose neglected term is below 2^-53 of the state, so they differ by ~1e-14;
  block sums of single intervals pass through zero, so their tolerance is 1e-12 of the
  mean block sum), contiguous and as a column of a 2-D array, on 1 and 2 threads;
* for what ran (the fallback, not the sequential kernel) and what the user is told;
* for being SIMD: its machine code has packed double multiplies or FMAs;
* by hypothesis: exact scaling by powers of two, linearity in the amplitude, and
  agreement with the sequential kernel for any length and block.
"""

from __future__ import annotations

import re

import numba
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hst
from numba.core.errors import NumbaError

from jointride.model.roughness import random_profile
from jointride.standards import _kernel as K
from jointride.standards.e1926 import base_samples, initial_state, transition_matrices

DX = 0.3  # [m]; W = 1 229 intervals: 2 groups of 16 chunks of 8 W fit in ~95 km
GD0 = 256e-6  # ISO 8608 class C roughness [m^3]
GRADE = 0.03  # [m/m]: the chunks' quasi-static start [s, 0, s, 0] carries it
RTOL = 1e-12
BLOCKS = (1, 7, 40, 1000)
JIT = K._jit()


class _IRDoesNotCompile(NumbaError):
    """What numba raises when an intrinsic's IR no longer compiles."""


class _Broken:
    """A kernel that fails to compile: raises at the call, before touching any data."""

    def __init__(self, real):
        self._real = real
        self.calls = 0

    def __getattr__(self, name):  # the real dispatcher's cache, overloads (announce_compile)
        return getattr(self._real, name)

    def __call__(self, *args):
        self.calls += 1
        raise _IRDoesNotCompile("Failed in nopython mode pipeline (step: native lowering)\n...")


class _Spy(_Broken):
    """A kernel that runs and counts its calls."""

    def __call__(self, *args):
        self.calls += 1
        return self._real(*args)


@pytest.fixture
def ir_fails(monkeypatch):
    """The LLVM-IR chunked kernels fail to compile; the fallback and sequential kernels
    are watched.  ``_CHUNKED_UNAVAILABLE`` is a fresh list here and restored after."""
    kernels = {name: _Spy(getattr(JIT, name)) for name in
               ("_chunked_fb", "_chunked_fb_one", "_abs_rate_sum_seq", "_abs_rate_block_seq")}
    kernels.update({name: _Broken(getattr(JIT, name)) for name in ("_chunked", "_chunked_one")})
    for name, obj in kernels.items():
        monkeypatch.setattr(JIT, name, obj)
    monkeypatch.setattr(K, "_CHUNKED_UNAVAILABLE", [])
    return kernels


def _intervals(groups: int) -> int:
    """Intervals for ``groups`` lane groups of the fallback, each chunk 8 warm-ups long."""
    st, _ = transition_matrices(DX)
    return groups * JIT.FALLBACK_LANES * K.MIN_CHUNK_WARMUPS * K.warmup_samples(st)


@pytest.fixture(scope="module")
def profiles():
    """A rough profile on a grade, contiguous and as the second column of a 2-D array. [m]"""
    n = _intervals(2) + base_samples(DX) + 4321
    grade = GRADE * DX * np.arange(n)
    both = np.stack([random_profile(n, DX, GD0, rng=seed) + grade for seed in (11, 12)], axis=1)
    column = both[:, 1]
    assert not column.flags.c_contiguous
    return {"contiguous": np.ascontiguousarray(both[:, 0]), "column": column}


def _sequential(y, block=0):
    """The sequential kernel's total (``block`` 0) or block sums. [m/m]"""
    st, pr = transition_matrices(DX)
    args = K._prepare(y, DX, st, pr, initial_state(y, DX))
    seq = getattr(JIT._abs_rate_sum_seq, "_real", JIT._abs_rate_sum_seq)
    if block == 0:
        return seq(*args)[0]
    n = len(y) - args[1]
    out = np.zeros(-(-n // block))
    getattr(JIT._abs_rate_block_seq, "_real", JIT._abs_rate_block_seq)(*args, block, out)
    return out


def _fallback(y, threads, block=0):
    """Total or block sums through the public functions (the IR kernels fail). [m/m]"""
    st, pr = transition_matrices(DX)
    z0 = initial_state(y, DX)
    if block == 0:
        return K.abs_rate_sum(y, DX, st, pr, z0, threads=threads, engine="jit")[0]
    return K.abs_rate_block_sums(y, DX, st, pr, z0, block, threads=threads, engine="jit")


def _assert_blocks(got, want):
    np.testing.assert_allclose(got, want, rtol=RTOL, atol=RTOL * float(np.mean(want)))


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("layout", ["contiguous", "column"])
def test_fallback_carries_the_sequential_numbers(ir_fails, profiles, layout, threads, capsys):
    y = profiles[layout]
    st, _ = transition_matrices(DX)
    n = len(y) - base_samples(DX)
    # every one of the threads x FALLBACK_LANES chunks is 8 warm-ups long: the fast path
    assert K.plan_tasks(n, st, threads, JIT.FALLBACK_LANES)[0] == threads
    assert _fallback(y, threads) == pytest.approx(_sequential(y), rel=RTOL)
    for block in BLOCKS:
        got = _fallback(y, threads, block)
        assert got.shape == (-(-n // block),)
        _assert_blocks(got, _sequential(y, block))
    # what ran: the IR kernel was tried once, then the fallback every time, never the
    # sequential kernel
    tried = ir_fails["_chunked" if threads > 1 else "_chunked_one"]
    ran = ir_fails["_chunked_fb" if threads > 1 else "_chunked_fb_one"]
    assert tried.calls == 1
    assert ran.calls == 1 + len(BLOCKS)
    assert ir_fails["_abs_rate_sum_seq"].calls == ir_fails["_abs_rate_block_seq"].calls == 0
    assert len(K._CHUNKED_UNAVAILABLE) == 1
    assert K._CHUNKED_UNAVAILABLE[0].startswith("_IRDoesNotCompile: Failed in nopython mode")
    err = capsys.readouterr().err
    assert err.count("does not compile") == 1, err
    assert (f"using the SIMD fallback E1926 kernel ({JIT.FALLBACK_LANES} lanes a thread, "
            "same results, slower)") in err


def test_fallback_failing_too_leaves_the_sequential_kernel(ir_fails, profiles, monkeypatch,
                                                             capsys):
    for name in ("_chunked_fb", "_chunked_fb_one"):
        ir_fails[name] = _Broken(ir_fails[name]._real)
        monkeypatch.setattr(JIT, name, ir_fails[name])
    y = profiles["contiguous"]
    assert _fallback(y, 1) == _sequential(y)  # the same kernel: the same bits
    np.testing.assert_array_equal(_fallback(y, 1, 40), _sequential(y, 40))
    # each chunked kernel was tried once; later calls go straight to the sequential one
    assert ir_fails["_chunked_one"].calls == ir_fails["_chunked_fb_one"].calls == 1
    assert ir_fails["_abs_rate_sum_seq"].calls == ir_fails["_abs_rate_block_seq"].calls == 1
    assert len(K._CHUNKED_UNAVAILABLE) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2, err
    assert "the chunked E1926 kernel does not compile" in err[0]
    assert "using the SIMD fallback E1926 kernel" in err[0]
    assert "the chunked fallback E1926 kernel does not compile" in err[1]
    assert err[1].endswith("using the sequential kernel (same results, slower)")


@pytest.mark.parametrize("below", [True, False])
def test_one_fallback_group_from_its_own_length(ir_fails, profiles, below):
    # one group of the fallback's 16 lanes needs FALLBACK_ONE_GROUP_WARMUPS warm-ups a
    # lane; just below, the IR kernel's plan has a group but the sequential kernel runs
    st, _ = transition_matrices(DX)
    n = JIT.FALLBACK_LANES * K.FALLBACK_ONE_GROUP_WARMUPS * K.warmup_samples(st) - below
    y = profiles["contiguous"][: n + base_samples(DX)]
    assert K.plan_tasks(n, st, 1)[0] == 1
    got = _fallback(y, 2)
    if below:
        assert got == _sequential(y)  # the same kernel: the same bits
        assert ir_fails["_abs_rate_sum_seq"].calls == 1
    else:
        assert got == pytest.approx(_sequential(y), rel=RTOL)
        assert ir_fails["_abs_rate_sum_seq"].calls == 0
    assert ir_fails["_chunked_fb_one"].calls == (0 if below else 1)
    assert ir_fails["_chunked_fb"].calls == 0  # one group: in the calling thread
    assert len(K._CHUNKED_UNAVAILABLE) == 1  # the fallback is not marked as broken


#: Packed (SIMD) double-precision multiplies and multiply-adds: x86 (SSE2, AVX, AVX-512;
#: AT&T syntax, ``vfmadd231pd %ymm1, %ymm2, %ymm3``) and AArch64 (``fmla v0.2d, ...``).
_PACKED = re.compile(
    r"^\s*(?:v?(?:fn?m(?:add|sub)\d{3}pd|mulpd)\s[^\n]*%[xyz]mm\d"
    r"|f(?:mla|mls|mul)\s+v\d+\.2d)",
    re.MULTILINE,
)


def test_the_fallback_is_simd():
    """The lane loop of ``_lanes_fb`` compiles to packed double arithmetic.

    numba hides the machine code of cached kernels, so the function is compiled here
    again, uncached, from the same Python source with the same options (the same
    globals: ``FALLBACK_LANES``, ``TILE``), which gives the same code.
    """
    opts = {key: v for key, v in JIT._lanes_fb.targetoptions.items()
            if key not in ("cache", "nopython")}
    assert opts["fastmath"] == {"contract"}
    fresh = numba.njit(**opts)(JIT._lanes_fb.py_func)
    st, pr = transition_matrices(DX)
    y = random_profile(_intervals(1) + base_samples(DX), DX, GD0, rng=1)
    y, k, dx, st, pr, z0 = K._prepare(y, DX, st, pr, initial_state(y, DX))
    w = K.warmup_samples(st)
    lanes = JIT.FALLBACK_LANES
    T = (len(y) - k + (lanes - 1) * w) // lanes
    acc = np.zeros(lanes)
    fresh(y, k, 1.0 / (k * dx), st, pr, z0, 0, T, w, 0, np.zeros(1), np.zeros((lanes, 2)),
          np.empty((lanes, 4)), acc)
    assert np.all(acc > 0)
    asm = "\n".join(fresh.inspect_asm().values())
    packed = _PACKED.findall(asm)
    # one step of one vector of lanes is 4 multiplies and 16 multiply-adds (or adds)
    assert len(packed) >= 20, (len(packed), asm[:2000])


# --------------------------------------------------------------------------- properties
_BASE = _intervals(2)


@pytest.fixture(scope="module")
def long_profile():
    """A rough profile longer than every case below. [m]"""
    return random_profile(_BASE + base_samples(DX) + 6000, DX, GD0, rng=21)


@settings(max_examples=20, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(extra=hst.integers(0, 5000), block=hst.integers(1, 3000), threads=hst.sampled_from([1, 2]),
       a=hst.floats(-1e3, 1e3).filter(lambda v: abs(v) > 1e-3), m=hst.integers(-20, 20))
def test_fallback_is_linear_and_sequential_for_any_length(ir_fails, long_profile, extra,
                                                          block, threads, a, m):
    y = long_profile[: _BASE + base_samples(DX) + extra]
    got = _fallback(y, threads, block)
    assert np.all(got >= 0)
    _assert_blocks(got, _sequential(y, block))
    # scaling by a power of two is exact in every operation: the same bits
    np.testing.assert_array_equal(_fallback(2.0**m * y, threads, block), 2.0**m * got)
    _assert_blocks(_fallback(a * y, threads, block), abs(a) * got)
    assert _fallback(a * y, threads) == pytest.approx(abs(a) * got.sum(), rel=RTOL)
    assert ir_fails["_abs_rate_sum_seq"].calls == ir_fails["_abs_rate_block_seq"].calls == 0
