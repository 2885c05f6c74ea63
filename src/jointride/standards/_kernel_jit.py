"""Compiled (numba) kernels of :mod:`jointride.standards._kernel`: the E1926 and jerk recursions.

Kept apart from :mod:`jointride.standards._kernel` so that importing the library (and running
small work on the exact numpy path) never imports numba.  Every kernel is compiled
lazily, on its first call, for the argument types of that call only (no eager
signatures), and cached on disk (unless the lane count is overridden, see
:func:`_lanes_choice`): next to this file when the install is writable, else in
numba's user cache directory (``NUMBA_CACHE_DIR`` or ``~/.cache/numba``), so a
read-only site-packages still gets a persistent cache.
The algorithms and their error analysis are described in :mod:`jointride.standards._kernel`.

The chunked E1926 kernel exists twice: ``_chunked`` / ``_chunked_one``, its lane loop
written in LLVM IR through numba intrinsics (state in vector registers, the fast one),
and ``_chunked_fb`` / ``_chunked_fb_one``, the same chunks in plain numba with lane
arrays that LLVM vectorises, which ``_kernel._run_chunked`` runs when the IR does not
compile (a numba or llvmlite that changed the intrinsic API).
"""

from __future__ import annotations

import os

import numba
import numpy as np
from llvmlite import ir
from numba import prange
from numba.core import cgutils, types
from numba.extending import intrinsic

from . import _kernel

#: Environment variable that overrides the lane count chosen for the host (benchmarks).
LANES_ENV = "JOINTRIDE_E1926_LANES"
#: Lane counts the kernels are built for: multiples of 4 (the 4 x 4 slope transposes). [-]
LANE_CHOICES = (4, 8, 12, 16, 20, 24, 28, 32)


def host_lanes(name: str, features: str) -> int:
    """Interleaved lanes per thread for a CPU, from its LLVM name and feature string. [-]

    The lane state is four vectors of ``LANES`` doubles carried in registers from step
    to step, next to the slope, the running sum and the products being formed (the
    20 coefficients are broadcast memory operands); it must fit the register file
    without spills.  With AVX-512 (``+avx512f``: 32 zmm registers of 8 doubles) 16
    lanes are 8 registers of state.  With 16 vector registers (AVX/AVX2: ymm of 4
    doubles; SSE2: xmm of 2) 16 lanes are all 16 ymm registers of state, and 8 lanes
    already spill state to the stack inside the step (seen in the generated code);
    4 lanes (4 ymm of state) do not spill and were as fast as 8 and 16 on an AMD
    EPYC (Zen 1, AVX2), whose 256-bit FMAs are two 128-bit halves (docs/performance.md).
    The choice is a function of the CPU name and features only, which numba's disk
    cache keys its machine code on, so a cached kernel always has the host's lanes.

    Parameters
    ----------
    name : str
        LLVM CPU name (``llvmlite.binding.get_host_cpu_name()``), e.g. ``"znver1"``.
    features : str
        LLVM feature string, ``"+avx2,-avx512f,..."``.

    Returns
    -------
    int
        Lane count. [-]
    """
    feats = set(features.split(","))
    if "+avx512f" in feats:
        return 16
    return 4


def _lanes_choice() -> tuple[int, bool]:
    """The lane count of this process and whether its kernels may use the disk cache.

    The host's count (:func:`host_lanes` of the CPU numba compiles for: ``NUMBA_CPU_NAME``
    / ``NUMBA_CPU_FEATURES`` when set, else the host's) unless :data:`LANES_ENV` is set;
    an override that differs from the host's count compiles uncached (the cache keys on
    the CPU, not on this count).

    Returns
    -------
    lanes : int
        Lanes per thread. [-]
    cached : bool
        Whether the kernels may be cached on disk.

    Raises
    ------
    InputError
        For an override that is not one of :data:`LANE_CHOICES`.
    """
    from llvmlite import binding as llb
    from numba.core import config

    name = getattr(config, "CPU_NAME", None) or llb.get_host_cpu_name()
    features = getattr(config, "CPU_FEATURES", None)
    if features is None:
        features = llb.get_host_cpu_features().flatten()
    host = host_lanes(name, features)
    raw = os.environ.get(LANES_ENV, "").strip()
    if not raw:
        return host, True
    try:
        lanes = int(raw)
    except ValueError:
        lanes = -1
    if lanes not in LANE_CHOICES:
        from ..errors import InputError

        raise InputError(f"{LANES_ENV}={raw!r}: expected one of "
                         f"{', '.join(map(str, LANE_CHOICES))} (lanes per thread)")
    return lanes, lanes == host


#: Compile-time constants of the kernels, written here because numba's disk cache
#: tracks this file only; :mod:`jointride.standards._kernel` (which must not import numba)
#: holds the same TILE and fastmath flags, checked below, and reads LANES from here.
LANES, _CACHE = _lanes_choice()
#: Lanes per thread of the chunked jerk kernel (lane arrays, vectorised by LLVM): 16
#: on every CPU (4 ran at 0.65x the speed of 16 on an AMD EPYC, AVX2). [-]
JERK_LANES = 16
TILE = 256
_FM = {"contract"}
if (_kernel.TILE, _kernel._FM) != (TILE, _FM):  # pragma: no cover
    raise ImportError("jointride.standards._kernel and _kernel_jit disagree on TILE/fastmath")


# ---------------------------------------------------------------------------
# sequential kernels: the straightforward recursion
# ---------------------------------------------------------------------------
@numba.njit(cache=_CACHE, fastmath=False)
def _abs_rate_sum_seq(y, k, dx, st, pr, z0):  # pragma: no cover - compiled
    n = y.shape[0] - k
    z1, z2, z3, z4 = z0[0], z0[1], z0[2], z0[3]
    total = 0.0
    inv = 1.0 / (k * dx)
    for i in range(n):
        s = (y[i + k] - y[i]) * inv
        a = st[0, 0] * z1 + st[0, 1] * z2 + st[0, 2] * z3 + st[0, 3] * z4 + pr[0] * s
        b = st[1, 0] * z1 + st[1, 1] * z2 + st[1, 2] * z3 + st[1, 3] * z4 + pr[1] * s
        c = st[2, 0] * z1 + st[2, 1] * z2 + st[2, 2] * z3 + st[2, 3] * z4 + pr[2] * s
        d = st[3, 0] * z1 + st[3, 1] * z2 + st[3, 2] * z3 + st[3, 3] * z4 + pr[3] * s
        z1, z2, z3, z4 = a, b, c, d
        total += abs(z1 - z3)
    return total, n


@numba.njit(cache=_CACHE, fastmath=False)
def _abs_rate_block_seq(y, k, dx, st, pr, z0, block, out):  # pragma: no cover - compiled
    n = y.shape[0] - k
    z1, z2, z3, z4 = z0[0], z0[1], z0[2], z0[3]
    inv = 1.0 / (k * dx)
    acc = 0.0
    j = 0
    b = 0
    for i in range(n):
        s = (y[i + k] - y[i]) * inv
        a1 = st[0, 0] * z1 + st[0, 1] * z2 + st[0, 2] * z3 + st[0, 3] * z4 + pr[0] * s
        a2 = st[1, 0] * z1 + st[1, 1] * z2 + st[1, 2] * z3 + st[1, 3] * z4 + pr[1] * s
        a3 = st[2, 0] * z1 + st[2, 1] * z2 + st[2, 2] * z3 + st[2, 3] * z4 + pr[2] * s
        a4 = st[3, 0] * z1 + st[3, 1] * z2 + st[3, 2] * z3 + st[3, 3] * z4 + pr[3] * s
        z1, z2, z3, z4 = a1, a2, a3, a4
        acc += abs(z1 - z3)
        j += 1
        if j == block:
            out[b] = acc
            b += 1
            acc = 0.0
            j = 0
    if j > 0:
        out[b] = acc


# ---------------------------------------------------------------------------
# chunked kernels
# ---------------------------------------------------------------------------
# The lane recursion is written directly in LLVM IR (numba intrinsics) with the state
# of all LANES lanes as four LLVM vector values <LANES x double>: SSA values carried
# by the loop's phi nodes, which the register allocator keeps in vector registers (one
# ymm per state for LANES = 4 on AVX2, two zmm for LANES = 16 on AVX-512: host_lanes),
# so the dependency chain of a step is the FMAs alone, not a store and a reload
# through L1 as with lane arrays.  The arithmetic per lane is that of the sequential
# kernel, operation for operation and in the same order (fmul/fadd with the "contract"
# flag only, as ``fastmath={"contract"}``: fused multiply-adds allowed, no
# reassociation). The slopes of a tile are computed and transposed to (TILE, LANES) by
# 4 x 4 register transposes (contiguous and 2-column views by vector loads, other
# strides by scalar loads), the same subtraction and product as the sequential kernel.

_F8 = ir.DoubleType()
_I64 = ir.IntType(64)
_I32 = ir.IntType(32)
_VD = ir.VectorType(_F8, LANES)
_VI = ir.VectorType(_I64, LANES)
_V4 = ir.VectorType(_F8, 4)
_CONTRACT = ("contract",)
#: Block sizes below this use the per-lane block loop on stored rates (a block ends in
#: most steps: leaving the register loop at each block end would cost more). [-]
_SMALL_BLOCK = 64


def _ptr(context, builder, ty, val):  # pragma: no cover - compile time
    return context.make_array(ty)(context, builder, val).data


def _vload(builder, p, off, vty=_VD):  # pragma: no cover - compile time
    return builder.load(builder.bitcast(builder.gep(p, [off]), vty.as_pointer()), align=8)


def _vstore(builder, v, p, off, vty=_VD):  # pragma: no cover - compile time
    builder.store(v, builder.bitcast(builder.gep(p, [off]), vty.as_pointer()), align=8)


def _splat(builder, x, vty=_VD):  # pragma: no cover - compile time
    n = vty.count
    u = builder.insert_element(ir.Constant(vty, ir.Undefined), x, _I64(0))
    return builder.shuffle_vector(u, u, ir.Constant(ir.VectorType(_I32, n), [0] * n))


def _coefficients(context, builder, ty, cf):  # pragma: no cover - compile time
    """The 20 coefficients ``ST`` (row-major) and ``PR`` of ``cf``, each splat to a vector."""
    cp = _ptr(context, builder, ty, cf)
    return [_splat(builder, builder.load(builder.gep(cp, [_I64(i)]))) for i in range(20)]


def _ir_step(builder, c, z, s):  # pragma: no cover - compile time
    """One E1926 step of all lanes: new state ``ST z + PR s`` and ``|z1 - z3|`` of it."""
    new = []
    for r in range(4):
        a = builder.fmul(c[4 * r], z[0], flags=_CONTRACT)
        for q in range(1, 4):
            a = builder.fadd(a, builder.fmul(c[4 * r + q], z[q], flags=_CONTRACT),
                             flags=_CONTRACT)
        new.append(builder.fadd(a, builder.fmul(c[16 + r], s, flags=_CONTRACT),
                                flags=_CONTRACT))
    fabs = cgutils.get_or_insert_function(
        builder.module, ir.FunctionType(_VD, [_VD]), f"llvm.fabs.v{LANES}f64"
    )
    rate = builder.call(fabs, [builder.fsub(new[0], new[2], flags=_CONTRACT)])
    return new, rate


def _tile_codegen(mode):  # pragma: no cover - compile time
    """Code of the tile loops; ``mode``: "sum", "store" or "blocks" (see :func:`_tile_sum`)."""

    def codegen(context, builder, sig, args):
        tys = sig.args
        sp = _ptr(context, builder, tys[0], args[0])
        lo, hi = args[1], args[2]
        zp = _ptr(context, builder, tys[3], args[3])
        c = _coefficients(context, builder, tys[4], args[4])
        z0 = [_vload(builder, zp, _I64(r * LANES)) for r in range(4)]
        extra = {}
        if mode == "store":
            rp = _ptr(context, builder, tys[5], args[5])
        else:
            ap = _ptr(context, builder, tys[5], args[5])
            mask = _vload(builder, _ptr(context, builder, tys[-1], args[-1]), _I64(0))
            extra["acc"] = _vload(builder, ap, _I64(0))
            if mode == "blocks":
                lp = _ptr(context, builder, tys[6], args[6])
                extra["left"] = _vload(builder, lp, _I64(0), _VI)
        pre = builder.block
        head = builder.append_basic_block("lanes.head")
        body = builder.append_basic_block("lanes.body")
        done = builder.append_basic_block("lanes.done")
        builder.branch(head)
        builder.position_at_end(head)
        t = builder.phi(_I64)
        t.add_incoming(lo, pre)
        z = [builder.phi(_VD) for _ in range(4)]
        for ph, v in zip(z, z0, strict=True):
            ph.add_incoming(v, pre)
        ex = {}
        for key, v in extra.items():
            ex[key] = builder.phi(v.type)
            ex[key].add_incoming(v, pre)
        builder.cbranch(builder.icmp_signed("<", t, hi), body, done)
        builder.position_at_end(body)
        off = builder.mul(t, _I64(LANES))
        new, rate = _ir_step(builder, c, z, _vload(builder, sp, off))
        nex = {}
        if mode == "store":
            _vstore(builder, rate, rp, off)
        else:
            # acc + mask * rate: fused to one rounding; mask is exactly 0 or 1
            nex["acc"] = builder.fadd(ex["acc"], builder.fmul(mask, rate, flags=_CONTRACT),
                                      flags=_CONTRACT)
        t1 = builder.add(t, _I64(1))
        if mode == "blocks":
            nex["left"] = builder.sub(ex["left"], ir.Constant(_VI, [1] * LANES))
            hit = builder.icmp_signed("==", nex["left"], ir.Constant(_VI, [0] * LANES))
            word = builder.bitcast(hit, ir.IntType(LANES))
            anyhit = builder.icmp_unsigned("!=", word, ir.IntType(LANES)(0))
            last = builder.block
            stop = builder.append_basic_block("lanes.blockend")
            builder.cbranch(anyhit, stop, head)
            builder.position_at_end(stop)
            builder.branch(done)
        else:
            last = builder.block
            builder.branch(head)
        t.add_incoming(t1, last)
        for ph, v in zip(z, new, strict=True):
            ph.add_incoming(v, last)
        for key in ex:
            ex[key].add_incoming(nex[key], last)
        builder.position_at_end(done)
        if mode == "blocks":
            # leaving at the loop test or after a step that ended a block
            def merge(a, b):
                ph = builder.phi(a.type)
                ph.add_incoming(a, head)
                ph.add_incoming(b, stop)
                return ph

            t_out = merge(t, t1)
            z_out = [merge(a, b) for a, b in zip(z, new, strict=True)]
            ex_out = {key: merge(ex[key], nex[key]) for key in ex}
        else:
            t_out, z_out, ex_out = t, z, ex
        for r in range(4):
            _vstore(builder, z_out[r], zp, _I64(r * LANES))
        if "acc" in ex_out:
            _vstore(builder, ex_out["acc"], ap, _I64(0))
        if "left" in ex_out:
            _vstore(builder, ex_out["left"], lp, _I64(0), _VI)
        return t_out

    return codegen


@intrinsic
def _tile_sum(typingctx, sbuf, lo, hi, zs, cf, acc, mask):  # pragma: no cover - compile time
    """Steps ``lo .. hi-1`` of all lanes on slopes ``sbuf[t]``: ``acc += mask * |z1 - z3|``.

    ``zs`` (4, LANES) holds the states (read at entry, written at exit), ``cf`` the 20
    coefficients (``ST`` row-major, then ``PR``).  Returns ``hi``.
    """
    return types.int64(sbuf, types.int64, types.int64, zs, cf, acc, mask), _tile_codegen("sum")


@intrinsic
def _tile_store(typingctx, sbuf, lo, hi, zs, cf, rbuf):  # pragma: no cover - compile time
    """As :func:`_tile_sum`, storing ``|z1 - z3|`` of step ``t`` in ``rbuf[t]``."""
    return types.int64(sbuf, types.int64, types.int64, zs, cf, rbuf), _tile_codegen("store")


@intrinsic
def _tile_blocks(typingctx, sbuf, lo, hi, zs, cf, part, left, mask):  # pragma: no cover
    """As :func:`_tile_sum` into ``part``, counting ``left`` (int64) down by one per step;
    stops after the first step where a lane's ``left`` reaches 0 and returns the next step."""
    return (types.int64(sbuf, types.int64, types.int64, zs, cf, part, left, mask),
            _tile_codegen("blocks"))


def _slopes_codegen(context, builder, sig, args):  # pragma: no cover - compile time
    y, b0, step, n4, k, inv, sbuf = args
    ya = context.make_array(sig.args[0])(context, builder, y)
    yp = ya.data
    sp = _ptr(context, builder, sig.args[6], sbuf)
    stride = cgutils.unpack_tuple(builder, ya.strides, 1)[0]  # [B]
    ybytes = builder.bitcast(yp, ir.IntType(8).as_pointer())
    iv = _splat(builder, inv, _V4)
    fin = builder.append_basic_block("slopes.end")

    def shuffle(a, b, ix):
        return builder.shuffle_vector(a, b, ir.Constant(ir.VectorType(_I32, 4), ix))

    def emit(kind):
        # kind 1: contiguous; 2: every second element; 0: any stride, scalar loads
        pre = builder.block
        head = builder.append_basic_block("slopes.head")
        body = builder.append_basic_block("slopes.body")
        builder.branch(head)
        builder.position_at_end(head)
        t = builder.phi(_I64)
        t.add_incoming(_I64(0), pre)
        builder.cbranch(builder.icmp_signed("<", t, n4), body, fin)
        builder.position_at_end(body)

        def four(idx):  # y[idx .. idx+3]
            if kind == 1:
                return _vload(builder, yp, idx, _V4)
            if kind == 2:
                e0 = builder.mul(idx, _I64(2))
                v1 = _vload(builder, yp, e0, _V4)
                v2 = _vload(builder, yp, builder.add(e0, _I64(3)), _V4)
                return shuffle(v1, v2, [0, 2, 5, 7])  # elements 0, 2, 4, 6: no over-read
            v = ir.Constant(_V4, ir.Undefined)
            for e in range(4):
                off = builder.mul(builder.add(idx, _I64(e)), stride)
                q = builder.bitcast(builder.gep(ybytes, [off]), _F8.as_pointer())
                v = builder.insert_element(v, builder.load(q, align=8), _I64(e))
            return v

        for grp in range(LANES // 4):
            rows = []
            for r in range(4):
                idx = builder.add(builder.add(b0, builder.mul(step, _I64(4 * grp + r))), t)
                d = builder.fsub(four(builder.add(idx, k)), four(idx))
                rows.append(builder.fmul(d, iv))
            a = shuffle(rows[0], rows[1], [0, 4, 2, 6])
            b = shuffle(rows[0], rows[1], [1, 5, 3, 7])
            c = shuffle(rows[2], rows[3], [0, 4, 2, 6])
            d = shuffle(rows[2], rows[3], [1, 5, 3, 7])
            cols = [shuffle(a, c, [0, 1, 4, 5]), shuffle(b, d, [0, 1, 4, 5]),
                    shuffle(a, c, [2, 3, 6, 7]), shuffle(b, d, [2, 3, 6, 7])]
            for e in range(4):
                off = builder.add(builder.mul(builder.add(t, _I64(e)), _I64(LANES)),
                                  _I64(4 * grp))
                _vstore(builder, cols[e], sp, off, _V4)
        t1 = builder.add(t, _I64(4))
        last = builder.block
        builder.branch(head)
        t.add_incoming(t1, last)

    blocks = [builder.append_basic_block(f"slopes.{n}") for n in ("c", "n", "2", "s")]
    builder.cbranch(builder.icmp_signed("==", stride, _I64(8)), blocks[0], blocks[1])
    builder.position_at_end(blocks[1])
    builder.cbranch(builder.icmp_signed("==", stride, _I64(16)), blocks[2], blocks[3])
    for blk, kind in ((blocks[0], 1), (blocks[2], 2), (blocks[3], 0)):
        builder.position_at_end(blk)
        emit(kind)
    builder.position_at_end(fin)
    return context.get_dummy_value()


@intrinsic
def _slopes(typingctx, y, b0, step, n4, k, inv, sbuf):  # pragma: no cover - compile time
    """``sbuf[t, j] = (y[b + t + k] - y[b + t]) * inv``, ``b = b0 + j step``, ``t < n4``.

    ``n4`` a multiple of 4; ``y`` a 1-D float64 array of any stride.
    """
    i8 = types.int64
    return types.void(y, i8, i8, i8, i8, types.float64, sbuf), _slopes_codegen


def _rates_out_codegen(context, builder, sig, args):  # pragma: no cover - compile time
    rbuf, n4, out, b0, step = args
    rp = _ptr(context, builder, sig.args[0], rbuf)
    op = _ptr(context, builder, sig.args[2], out)
    pre = builder.block
    head = builder.append_basic_block("rates.head")
    body = builder.append_basic_block("rates.body")
    fin = builder.append_basic_block("rates.end")
    builder.branch(head)
    builder.position_at_end(head)
    t = builder.phi(_I64)
    t.add_incoming(_I64(0), pre)
    builder.cbranch(builder.icmp_signed("<", t, n4), body, fin)
    builder.position_at_end(body)

    def shuffle(a, b, ix):
        return builder.shuffle_vector(a, b, ir.Constant(ir.VectorType(_I32, 4), ix))

    for grp in range(LANES // 4):
        # rows: steps t .. t+3 of lanes 4 grp .. 4 grp + 3; transposed: 4 steps per lane
        rows = [
            _vload(builder, rp,
                   builder.add(builder.mul(builder.add(t, _I64(e)), _I64(LANES)), _I64(4 * grp)),
                   _V4)
            for e in range(4)
        ]
        a = shuffle(rows[0], rows[1], [0, 4, 2, 6])
        b = shuffle(rows[0], rows[1], [1, 5, 3, 7])
        c = shuffle(rows[2], rows[3], [0, 4, 2, 6])
        d = shuffle(rows[2], rows[3], [1, 5, 3, 7])
        cols = [shuffle(a, c, [0, 1, 4, 5]), shuffle(b, d, [0, 1, 4, 5]),
                shuffle(a, c, [2, 3, 6, 7]), shuffle(b, d, [2, 3, 6, 7])]
        for r in range(4):
            off = builder.add(builder.add(b0, builder.mul(step, _I64(4 * grp + r))), t)
            _vstore(builder, cols[r], op, off, _V4)
    t1 = builder.add(t, _I64(4))
    last = builder.block
    builder.branch(head)
    t.add_incoming(t1, last)
    builder.position_at_end(fin)
    return context.get_dummy_value()


@intrinsic
def _rates_out(typingctx, rbuf, n4, out, b0, step):  # pragma: no cover - compile time
    """``out[b0 + j step + t] = rbuf[t, j]`` for ``t < n4`` (a multiple of 4), all lanes.

    ``out`` must be C-contiguous (the block sums array of the caller).
    """
    if not (isinstance(out, types.Array) and out.layout == "C"):
        return None
    i8 = types.int64
    return types.void(rbuf, i8, out, i8, i8), _rates_out_codegen


@numba.njit(cache=_CACHE, fastmath=_FM)
def _lanes(y, k, inv, st, pr, z0, g0, T, W, block, out, stash, zend, acc):  # pragma: no cover
    """Run lanes ``g0 .. g0+LANES-1``; lane ``g`` simulates ``T`` intervals from ``g (T-W)``.

    ``block == 0``: total mode, ``acc[g]`` gets the lane's sum.  ``block > 0``: block
    sums of fully owned blocks go to ``out``, the lane's first and last block to
    ``stash[g]`` (merged serially by the caller).  ``zend[g]`` gets the final state.
    """
    cf = np.empty(20)
    for r in range(4):
        for q in range(4):
            cf[4 * r + q] = st[r, q]
        cf[16 + r] = pr[r]
    step = T - W
    sbuf = np.empty((TILE, LANES))
    rbuf = np.empty((TILE, LANES))
    zs = np.empty((4, LANES))
    sacc = np.zeros(LANES)  # lane sums (total mode) or current block partial sums
    mask = np.zeros(LANES)  # 1.0 for the lanes counted in the current step, else 0.0
    lstart = np.empty(LANES, dtype=np.int64)  # first counted local step
    left = np.empty(LANES, dtype=np.int64)  # steps to the end of the current block
    cb = np.empty(LANES, dtype=np.int64)  # current block
    fb = np.empty(LANES, dtype=np.int64)
    lb = np.empty(LANES, dtype=np.int64)
    small = block < _SMALL_BLOCK
    for j in range(LANES):
        g = g0 + j
        q = g * step
        if g == 0:
            for r in range(4):
                zs[r, j] = z0[r]
            mask[j] = 1.0
            lstart[j] = 0
        else:
            sl = (y[q + k] - y[q]) * inv
            zs[0, j] = sl
            zs[1, j] = 0.0
            zs[2, j] = sl
            zs[3, j] = 0.0
            lstart[j] = W
        if block > 0:
            a = q + lstart[j]
            cb[j] = a // block
            fb[j] = a // block
            lb[j] = (q + T - 1) // block
            # the register loop counts every step (uncounted ones add 0); the small-block
            # loop counts from lstart
            left[j] = (0 if small else lstart[j]) + block - a % block
            stash[g, 0] = 0.0
            stash[g, 1] = 0.0
    for t0 in range(0, T, TILE):
        tl = min(TILE, T - t0)
        n4 = tl & ~3
        _slopes(y, g0 * step + t0, step, n4, k, inv, sbuf)
        for j in range(LANES):
            base = (g0 + j) * step + t0
            for t in range(n4, tl):
                sbuf[t, j] = (y[base + t + k] - y[base + t]) * inv
        # lanes g > 0 are counted from local step W on: split the tile there
        split = W - t0 if t0 <= W < t0 + tl else 0
        if block > 0 and small:
            _tile_store(sbuf, 0, tl, zs, cf, rbuf)
            if block == 1 and t0 >= W:
                _rates_out(rbuf, n4, out, g0 * step + t0, step)
            for j in range(LANES):
                g = g0 + j
                ts = max(lstart[j] - t0, 0)
                if ts >= tl:
                    continue
                if block == 1:  # one interval per block, owned by this lane: no stash
                    if t0 >= W:  # every lane counted from the tile start: transposed above
                        ts = n4
                    o = (g0 + j) * step + t0
                    for t in range(ts, tl):
                        out[o + t] = rbuf[t, j]
                    continue
                bb = cb[j]
                lf = left[j]
                part = sacc[j]
                for t in range(ts, tl):
                    part += rbuf[t, j]
                    lf -= 1
                    if lf == 0:
                        if bb == fb[j]:
                            stash[g, 0] += part
                        elif bb == lb[j]:
                            stash[g, 1] += part
                        else:
                            out[bb] = part
                        bb += 1
                        part = 0.0
                        lf = block
                cb[j] = bb
                left[j] = lf
                sacc[j] = part
            continue
        for phase in range(2):
            lo = 0 if phase == 0 else split
            hi = split if phase == 0 else tl
            if phase == 1 and t0 + split >= W:
                mask[:] = 1.0
            if block == 0:
                _tile_sum(sbuf, lo, hi, zs, cf, sacc, mask)
                continue
            t = lo
            while t < hi:
                t = _tile_blocks(sbuf, t, hi, zs, cf, sacc, left, mask)
                for j in range(LANES):
                    if left[j] == 0:  # block cb[j] of lane j is complete
                        g = g0 + j
                        bb = cb[j]
                        if bb == fb[j]:
                            stash[g, 0] += sacc[j]
                        elif bb == lb[j]:
                            stash[g, 1] += sacc[j]
                        else:
                            out[bb] = sacc[j]
                        cb[j] = bb + 1
                        sacc[j] = 0.0
                        left[j] = block
    for j in range(LANES):
        g = g0 + j
        for r in range(4):
            zend[g, r] = zs[r, j]
        if block == 0:
            acc[g] = sacc[j]
        elif block > 1 and left[j] != block:
            # pending partial block at the lane end: always the lane's last block
            if cb[j] == fb[j]:
                stash[g, 0] += sacc[j]
            else:
                stash[g, 1] += sacc[j]


@numba.njit(cache=_CACHE, fastmath=_FM)
def _chunked_finish(y, k, st, pr, inv, G, T, W, block, out, stash, zend, acc):  # pragma: no cover
    """After the lanes: lane sums, shared blocks merged serially, the tail; total [m/m]."""
    n = y.shape[0] - k
    total = 0.0
    for g in range(G):
        total += acc[g]
    if block > 0:
        step = T - W
        for g in range(G):
            q = g * step
            a = q + (W if g > 0 else 0)
            out[a // block] += stash[g, 0]
            b_last = (q + T - 1) // block
            if b_last != a // block:
                out[b_last] += stash[g, 1]
    # tail (< G intervals) continues the last lane from its exact final state
    z1, z2, z3, z4 = zend[G - 1, 0], zend[G - 1, 1], zend[G - 1, 2], zend[G - 1, 3]
    for i in range((G - 1) * (T - W) + T, n):
        s = (y[i + k] - y[i]) * inv
        a1 = st[0, 0] * z1 + st[0, 1] * z2 + st[0, 2] * z3 + st[0, 3] * z4 + pr[0] * s
        a2 = st[1, 0] * z1 + st[1, 1] * z2 + st[1, 2] * z3 + st[1, 3] * z4 + pr[1] * s
        a3 = st[2, 0] * z1 + st[2, 1] * z2 + st[2, 2] * z3 + st[2, 3] * z4 + pr[2] * s
        a4 = st[3, 0] * z1 + st[3, 1] * z2 + st[3, 2] * z3 + st[3, 3] * z4 + pr[3] * s
        z1, z2, z3, z4 = a1, a2, a3, a4
        r = abs(z1 - z3)
        total += r
        if block > 0:
            out[i // block] += r
    return total


@numba.njit(cache=_CACHE, parallel=True, fastmath=_FM)
def _chunked(y, k, dx, st, pr, z0, ntask, W, block, out):  # pragma: no cover - compiled
    """Chunked recursion over ``ntask * LANES`` lanes; returns the total sum [m/m]."""
    n = y.shape[0] - k
    G = ntask * LANES
    T = (n + (G - 1) * W) // G
    inv = 1.0 / (k * dx)
    stash = np.zeros((G, 2))
    zend = np.empty((G, 4))
    acc = np.zeros(G)
    for task in prange(ntask):
        _lanes(y, k, inv, st, pr, z0, task * LANES, T, W, block, out, stash, zend, acc)
    return _chunked_finish(y, k, st, pr, inv, G, T, W, block, out, stash, zend, acc)


@numba.njit(cache=_CACHE, fastmath=_FM)
def _chunked_one(y, k, dx, st, pr, z0, W, block, out):  # pragma: no cover - compiled
    """``_chunked`` with one lane group, in the calling thread (no thread-pool dispatch:
    on a busy machine waking the pool cost ~20 ms a call); the same numbers."""
    n = y.shape[0] - k
    G = LANES
    T = (n + (G - 1) * W) // G
    inv = 1.0 / (k * dx)
    stash = np.zeros((G, 2))
    zend = np.empty((G, 4))
    acc = np.zeros(G)
    _lanes(y, k, inv, st, pr, z0, 0, T, W, block, out, stash, zend, acc)
    return _chunked_finish(y, k, st, pr, inv, G, T, W, block, out, stash, zend, acc)


# ---------------------------------------------------------------------------
# the SIMD fallback of the chunked kernels: lane arrays in plain numba
# ---------------------------------------------------------------------------
# Runs when the LLVM-IR kernels above do not compile (a numba or llvmlite that changed
# the intrinsic API): no intrinsic, no hand-written IR, only numba itself.  The same
# chunks, warm-up and finish as ``_chunked`` (``_chunked_finish`` is shared), with
# FALLBACK_LANES lanes per thread whose state lives in small arrays updated by a loop
# over the lanes that LLVM vectorises (as the jerk kernel's ``_jerk_lanes``): the
# state goes through L1 at each step instead of staying in registers, so this is
# slower than the IR kernel but still SIMD.  Per lane the arithmetic is the
# sequential kernel's, operation for operation in the same order (``contract`` only).

#: Lanes per thread of the fallback kernel: 16 on every CPU (see docs/performance.md). [-]
FALLBACK_LANES = 16


@numba.njit(cache=_CACHE, fastmath=_FM)
def _lanes_fb(y, k, inv, st, pr, z0, g0, T, W, block, out, stash, zend, acc):  # pragma: no cover
    """:func:`_lanes` with lane arrays: lanes ``g0 .. g0+FALLBACK_LANES-1``, same outputs.

    Lane ``g`` simulates ``T`` intervals from ``q = g (T-W)`` and counts them from local
    step ``W`` on (``g > 0``, started from ``[s, 0, s, 0]``) or from 0 (``g = 0``, from
    ``z0``).  ``block == 0``: ``acc[g]`` gets the lane's sum; ``block > 0``: the sums of
    the blocks owned by the lane go to ``out``, those of its first and last block to
    ``stash[g]`` (``block == 1``: every block is owned, written to ``out``).  ``zend[g]``
    gets the final state.

    The lane arrays of the step loop are rows of one array ``wk`` indexed ``r L + j``
    (``L`` a constant): LLVM then sees that they do not overlap and vectorises the loop
    over the lanes without a run-time overlap test at every step.  Block sums run the
    totals' loop in segments that end after a step in which some lane ends a block;
    that lane's sum is then stored and restarted from 0 (the summation order of
    ``_abs_rate_block_seq``).  ``block == 1`` stores the rates and copies them out.
    """
    L = FALLBACK_LANES
    s00, s01, s02, s03 = st[0, 0], st[0, 1], st[0, 2], st[0, 3]
    s10, s11, s12, s13 = st[1, 0], st[1, 1], st[1, 2], st[1, 3]
    s20, s21, s22, s23 = st[2, 0], st[2, 1], st[2, 2], st[2, 3]
    s30, s31, s32, s33 = st[3, 0], st[3, 1], st[3, 2], st[3, 3]
    p0, p1, p2, p3 = pr[0], pr[1], pr[2], pr[3]
    step = T - W
    sbuf = np.empty((TILE, L))  # slopes of the tile
    rbuf = np.empty((TILE, L))  # block == 1: rates of the tile
    # rows of wk: the state z1 .. z4, the lane sums (block 0) or running block sums, and
    # the mask (1.0 for the lanes counted in the current step, else 0.0)
    wk = np.zeros(6 * L)
    lstart = np.empty(L, dtype=np.int64)  # first counted local step
    nend = np.empty(L, dtype=np.int64)  # local step of the lane's next block end
    fb = np.empty(L, dtype=np.int64)  # first and last block of the lane
    lb = np.empty(L, dtype=np.int64)
    for j in range(L):
        g = g0 + j
        q = g * step
        if g == 0:
            for r in range(4):
                wk[r * L + j] = z0[r]
            wk[5 * L + j] = 1.0
            lstart[j] = 0
        else:
            sl = (y[q + k] - y[q]) * inv
            wk[j] = sl
            wk[L + j] = 0.0
            wk[2 * L + j] = sl
            wk[3 * L + j] = 0.0
            lstart[j] = W
        if block > 0:
            nend[j] = block - 1 - q % block  # interval i ends its block if (i+1) % block == 0
            fb[j] = (q + lstart[j]) // block
            lb[j] = (q + T - 1) // block
            stash[g, 0] = 0.0
            stash[g, 1] = 0.0
    for t0 in range(0, T, TILE):
        tl = min(TILE, T - t0)
        for j in range(L):
            base = (g0 + j) * step + t0
            for t in range(tl):
                sbuf[t, j] = (y[base + t + k] - y[base + t]) * inv
        # lanes g > 0 are counted from local step W on: split the tile there
        split = W - t0 if t0 <= W < t0 + tl else 0
        for phase in range(2):
            lo = 0 if phase == 0 else split
            hi = split if phase == 0 else tl
            if phase == 1 and t0 + split >= W:
                for j in range(L):
                    wk[5 * L + j] = 1.0
            if block == 1:
                for t in range(lo, hi):
                    for j in range(L):
                        a = wk[j]
                        b = wk[L + j]
                        c = wk[2 * L + j]
                        d = wk[3 * L + j]
                        s = sbuf[t, j]
                        n1 = s00 * a + s01 * b + s02 * c + s03 * d + p0 * s
                        n2 = s10 * a + s11 * b + s12 * c + s13 * d + p1 * s
                        n3 = s20 * a + s21 * b + s22 * c + s23 * d + p2 * s
                        n4 = s30 * a + s31 * b + s32 * c + s33 * d + p3 * s
                        wk[j] = n1
                        wk[L + j] = n2
                        wk[2 * L + j] = n3
                        wk[3 * L + j] = n4
                        rbuf[t, j] = abs(n1 - n3)
                continue
            t = lo
            while t < hi:
                stop = hi  # steps t .. stop-1, no lane ending a block before stop-1
                if block > 1:
                    for j in range(L):
                        stop = min(stop, nend[j] - t0 + 1)
                for tt in range(t, stop):
                    for j in range(L):
                        a = wk[j]
                        b = wk[L + j]
                        c = wk[2 * L + j]
                        d = wk[3 * L + j]
                        s = sbuf[tt, j]
                        n1 = s00 * a + s01 * b + s02 * c + s03 * d + p0 * s
                        n2 = s10 * a + s11 * b + s12 * c + s13 * d + p1 * s
                        n3 = s20 * a + s21 * b + s22 * c + s23 * d + p2 * s
                        n4 = s30 * a + s31 * b + s32 * c + s33 * d + p3 * s
                        wk[j] = n1
                        wk[L + j] = n2
                        wk[2 * L + j] = n3
                        wk[3 * L + j] = n4
                        wk[4 * L + j] += wk[5 * L + j] * abs(n1 - n3)
                if block > 1:
                    for j in range(L):
                        if nend[j] == t0 + stop - 1:  # lane j ended a block at stop - 1
                            if nend[j] >= lstart[j]:  # not wholly in the warm-up
                                g = g0 + j
                                bb = (g * step + nend[j]) // block
                                if bb == fb[j]:
                                    stash[g, 0] += wk[4 * L + j]
                                elif bb == lb[j]:
                                    stash[g, 1] += wk[4 * L + j]
                                else:
                                    out[bb] = wk[4 * L + j]
                            wk[4 * L + j] = 0.0
                            nend[j] += block
                t = stop
        if block == 1:  # one interval per block, owned by its lane from lstart on
            for j in range(L):
                o = (g0 + j) * step + t0
                for t in range(max(lstart[j] - t0, 0), tl):
                    out[o + t] = rbuf[t, j]
    for j in range(L):
        g = g0 + j
        for r in range(4):
            zend[g, r] = wk[r * L + j]
        if block == 0:
            acc[g] = wk[4 * L + j]
        elif block > 1 and (g * step + T) % block != 0:
            # pending partial block at the lane end: always the lane's last block
            if lb[j] == fb[j]:
                stash[g, 0] += wk[4 * L + j]
            else:
                stash[g, 1] += wk[4 * L + j]


@numba.njit(cache=_CACHE, parallel=True, fastmath=_FM)
def _chunked_fb(y, k, dx, st, pr, z0, ntask, W, block, out):  # pragma: no cover - compiled
    """:func:`_chunked` on ``ntask * FALLBACK_LANES`` lanes of :func:`_lanes_fb`. [m/m]"""
    n = y.shape[0] - k
    G = ntask * FALLBACK_LANES
    T = (n + (G - 1) * W) // G
    inv = 1.0 / (k * dx)
    stash = np.zeros((G, 2))
    zend = np.empty((G, 4))
    acc = np.zeros(G)
    for task in prange(ntask):
        _lanes_fb(y, k, inv, st, pr, z0, task * FALLBACK_LANES, T, W, block, out, stash, zend,
                  acc)
    return _chunked_finish(y, k, st, pr, inv, G, T, W, block, out, stash, zend, acc)


@numba.njit(cache=_CACHE, fastmath=_FM)
def _chunked_fb_one(y, k, dx, st, pr, z0, W, block, out):  # pragma: no cover - compiled
    """:func:`_chunked_fb` with one lane group, in the calling thread. [m/m]"""
    n = y.shape[0] - k
    G = FALLBACK_LANES
    T = (n + (G - 1) * W) // G
    inv = 1.0 / (k * dx)
    stash = np.zeros((G, 2))
    zend = np.empty((G, 4))
    acc = np.zeros(G)
    _lanes_fb(y, k, inv, st, pr, z0, 0, T, W, block, out, stash, zend, acc)
    return _chunked_finish(y, k, st, pr, inv, G, T, W, block, out, stash, zend, acc)


# ---------------------------------------------------------------------------
# sprung-mass jerk (PSI): sum of the trapezoidal jerk^2 per interval
# ---------------------------------------------------------------------------
# The quarter car of :func:`jointride.profiles.jerk.jerk_history`, first-order hold
# (the profile is linear within each step ``dt``), state ``x = [zs, zs_dot, zu, w]``::
#
#     r     = (z[i+1] - z[i]) / dt
#     jp[i] = C x + D z[i]   + E r           jerk at the start of interval i
#     x     = PHI x + F0 z[i] + F1 r          exact over one step
#     jm[i] = C x + D z[i+1] + E r           jerk at its end
#
# and the kernels return ``sum 0.5 (jp^2 + jm^2)`` over intervals ``i >= start``
# (time-mean of jerk^2 = that sum / count).  The chunked kernel uses the warm-up of
# the IRI kernel with ``PHI`` as the transition matrix; a chunk ``g > 0`` starts
# ``W`` steps early from the quasi-static guess ``[z, r, z, r - (ct/mu) z]`` (the
# state on a constant grade of rate ``r``, as ``jerk_history``'s initial state).
# Inside the lanes ``r = (z[i+1] - z[i]) * (1/dt)``: a vector division per sample
# made the kernel 2.4x slower (Zen 1); the product differs from the quotient by at
# most one rounding of ``r``, i.e. ~1e-16 relative in the jerk.


@numba.njit(cache=_CACHE, fastmath=False, inline="always")
def _jerk_step(z, i, dt, phi, f0, f1, c, d, e, x1, x2, x3, x4):  # pragma: no cover - compiled
    """One step of ``ride._jerk_loop`` (same operations, same order): jp, jm, new state."""
    zi = z[i]
    r = (z[i + 1] - zi) / dt
    jp = c[0] * x1 + c[1] * x2 + c[2] * x3 + c[3] * x4 + d * zi + e * r
    a = phi[0, 0] * x1 + phi[0, 1] * x2 + phi[0, 2] * x3 + phi[0, 3] * x4 + f0[0] * zi + f1[0] * r
    b = phi[1, 0] * x1 + phi[1, 1] * x2 + phi[1, 2] * x3 + phi[1, 3] * x4 + f0[1] * zi + f1[1] * r
    g = phi[2, 0] * x1 + phi[2, 1] * x2 + phi[2, 2] * x3 + phi[2, 3] * x4 + f0[2] * zi + f1[2] * r
    h = phi[3, 0] * x1 + phi[3, 1] * x2 + phi[3, 2] * x3 + phi[3, 3] * x4 + f0[3] * zi + f1[3] * r
    jm = c[0] * a + c[1] * b + c[2] * g + c[3] * h + d * z[i + 1] + e * r
    return jp, jm, a, b, g, h


@numba.njit(cache=_CACHE, fastmath=False)
def _jerk_sq_seq(z, dt, phi, f0, f1, c, d, e, x0, start):  # pragma: no cover - compiled
    """Sequential: same arithmetic as ``ride._jerk_loop``, no history kept."""
    x1, x2, x3, x4 = x0[0], x0[1], x0[2], x0[3]
    total = 0.0
    part = 0.0
    cnt = 0
    for i in range(z.shape[0] - 1):
        jp, jm, x1, x2, x3, x4 = _jerk_step(z, i, dt, phi, f0, f1, c, d, e, x1, x2, x3, x4)
        if i >= start:
            part += jp * jp + jm * jm
            cnt += 1
            if cnt % TILE == 0:  # two-level sum: partial sums of TILE intervals
                total += part
                part = 0.0
    return 0.5 * (total + part)


@numba.njit(cache=_CACHE, fastmath=_FM)
def _jerk_lanes(
    z, dt, phi, f0, f1, c, d, e, x0, gam, start, g0, T, W, zend, acc
):  # pragma: no cover - compiled
    """Run lanes ``g0 .. g0+JERK_LANES-1``; lane ``g`` simulates ``T`` steps from ``g (T-W)``.

    Lane ``g`` counts its local steps from ``max(W if g else 0, start - g (T-W))``;
    ``acc[g]`` gets its sum of ``jp^2 + jm^2`` (partial sums per tile, then per lane),
    ``zend[g]`` its final state.
    """
    p00, p01, p02, p03 = phi[0, 0], phi[0, 1], phi[0, 2], phi[0, 3]
    p10, p11, p12, p13 = phi[1, 0], phi[1, 1], phi[1, 2], phi[1, 3]
    p20, p21, p22, p23 = phi[2, 0], phi[2, 1], phi[2, 2], phi[2, 3]
    p30, p31, p32, p33 = phi[3, 0], phi[3, 1], phi[3, 2], phi[3, 3]
    q0, q1, q2, q3 = f0[0], f0[1], f0[2], f0[3]
    h0, h1, h2, h3 = f1[0], f1[1], f1[2], f1[3]
    c0, c1, c2, c3 = c[0], c[1], c[2], c[3]
    step = T - W
    idt = 1.0 / dt
    zbuf = np.empty((TILE + 1, JERK_LANES))
    rbuf = np.empty((TILE, JERK_LANES))
    mbuf = np.empty((TILE, JERK_LANES))
    x1 = np.empty(JERK_LANES)
    x2 = np.empty(JERK_LANES)
    x3 = np.empty(JERK_LANES)
    x4 = np.empty(JERK_LANES)
    sacc = np.zeros(JERK_LANES)
    tacc = np.zeros(JERK_LANES)
    cx = np.empty(JERK_LANES)  # C x + D z at the start of the step (jp without E r)
    ls = np.empty(JERK_LANES, dtype=np.int64)  # first counted local step
    for j in range(JERK_LANES):
        g = g0 + j
        q = g * step
        if g == 0:
            x1[j] = x0[0]
            x2[j] = x0[1]
            x3[j] = x0[2]
            x4[j] = x0[3]
            own = 0
        else:
            zq = z[q]
            rq = (z[q + 1] - zq) / dt
            x1[j] = zq
            x2[j] = rq
            x3[j] = zq
            x4[j] = rq - gam * zq
            own = W
        cx[j] = c0 * x1[j] + c1 * x2[j] + c2 * x3[j] + c3 * x4[j] + d * z[q]
        ls[j] = max(own, start - q)
    for t0 in range(0, T, TILE):
        tl = min(TILE, T - t0)
        for j in range(JERK_LANES):
            base = (g0 + j) * step + t0
            for t in range(tl):
                zi = z[base + t]
                zbuf[t, j] = zi
                rbuf[t, j] = (z[base + t + 1] - zi) * idt
            zbuf[tl, j] = z[base + tl]
        masked = False
        for j in range(JERK_LANES):
            if ls[j] > t0:
                masked = True
        tacc[:] = 0.0
        if masked:
            # warm-up / skipped steps: weight 0 before a lane's first counted step
            for j in range(JERK_LANES):
                for t in range(tl):
                    mbuf[t, j] = 1.0 if t0 + t >= ls[j] else 0.0
            for t in range(tl):
                for j in range(JERK_LANES):
                    a = x1[j]
                    b = x2[j]
                    g_ = x3[j]
                    h = x4[j]
                    zi = zbuf[t, j]
                    zn = zbuf[t + 1, j]
                    r = rbuf[t, j]
                    jp = cx[j] + e * r
                    na = p00 * a + p01 * b + p02 * g_ + p03 * h + q0 * zi + h0 * r
                    nb = p10 * a + p11 * b + p12 * g_ + p13 * h + q1 * zi + h1 * r
                    nc = p20 * a + p21 * b + p22 * g_ + p23 * h + q2 * zi + h2 * r
                    nd = p30 * a + p31 * b + p32 * g_ + p33 * h + q3 * zi + h3 * r
                    cn = c0 * na + c1 * nb + c2 * nc + c3 * nd + d * zn
                    jm = cn + e * r
                    x1[j] = na
                    x2[j] = nb
                    x3[j] = nc
                    x4[j] = nd
                    cx[j] = cn
                    tacc[j] += mbuf[t, j] * (jp * jp + jm * jm)
        else:
            for t in range(tl):
                for j in range(JERK_LANES):
                    a = x1[j]
                    b = x2[j]
                    g_ = x3[j]
                    h = x4[j]
                    zi = zbuf[t, j]
                    zn = zbuf[t + 1, j]
                    r = rbuf[t, j]
                    jp = cx[j] + e * r
                    na = p00 * a + p01 * b + p02 * g_ + p03 * h + q0 * zi + h0 * r
                    nb = p10 * a + p11 * b + p12 * g_ + p13 * h + q1 * zi + h1 * r
                    nc = p20 * a + p21 * b + p22 * g_ + p23 * h + q2 * zi + h2 * r
                    nd = p30 * a + p31 * b + p32 * g_ + p33 * h + q3 * zi + h3 * r
                    cn = c0 * na + c1 * nb + c2 * nc + c3 * nd + d * zn
                    jm = cn + e * r
                    x1[j] = na
                    x2[j] = nb
                    x3[j] = nc
                    x4[j] = nd
                    cx[j] = cn
                    tacc[j] += jp * jp + jm * jm
        for j in range(JERK_LANES):
            sacc[j] += tacc[j]
    for j in range(JERK_LANES):
        g = g0 + j
        zend[g, 0] = x1[j]
        zend[g, 1] = x2[j]
        zend[g, 2] = x3[j]
        zend[g, 3] = x4[j]
        acc[g] = sacc[j]


@numba.njit(cache=_CACHE, parallel=True, fastmath=_FM)
def _jerk_chunked(z, dt, phi, f0, f1, c, d, e, x0, gam, start, ntask, W):  # pragma: no cover
    """Chunked jerk simulation over ``ntask * JERK_LANES`` lanes; sum of 0.5 (jp^2 + jm^2)."""
    n = z.shape[0] - 1
    G = ntask * JERK_LANES
    T = (n + (G - 1) * W) // G
    zend = np.empty((G, 4))
    acc = np.zeros(G)
    for task in prange(ntask):
        _jerk_lanes(z, dt, phi, f0, f1, c, d, e, x0, gam, start, task * JERK_LANES, T, W, zend, acc)
    total = 0.0
    for g in range(G):
        total += acc[g]
    # tail (< G steps) continues the last lane from its exact final state
    x1, x2, x3, x4 = zend[G - 1, 0], zend[G - 1, 1], zend[G - 1, 2], zend[G - 1, 3]
    part = 0.0
    for i in range((G - 1) * (T - W) + T, n):
        jp, jm, x1, x2, x3, x4 = _jerk_step(z, i, dt, phi, f0, f1, c, d, e, x1, x2, x3, x4)
        if i >= start:
            part += jp * jp + jm * jm
    return 0.5 * (total + part)


# ---------------------------------------------------------------------------
# the jerk history of ride.jerk_history (one value per interval, kept)
# ---------------------------------------------------------------------------
@numba.njit(cache=_CACHE)
def _jerk_loop(z, dt, phi, f0, f1, c, d, e, x0, jp, jm):  # pragma: no cover - compiled
    x = x0.copy()
    xn = np.empty(4)
    for i in range(z.shape[0] - 1):
        r = (z[i + 1] - z[i]) / dt
        jp[i] = c[0] * x[0] + c[1] * x[1] + c[2] * x[2] + c[3] * x[3] + d * z[i] + e * r
        for row in range(4):
            xn[row] = (
                phi[row, 0] * x[0]
                + phi[row, 1] * x[1]
                + phi[row, 2] * x[2]
                + phi[row, 3] * x[3]
                + f0[row] * z[i]
                + f1[row] * r
            )
        for row in range(4):
            x[row] = xn[row]
        jm[i] = c[0] * x[0] + c[1] * x[1] + c[2] * x[2] + c[3] * x[3] + d * z[i + 1] + e * r
