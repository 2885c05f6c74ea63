"""ASTM E1926 and jerk recursions: an exact numpy path and compiled (numba) kernels.

The recursion is that of ASTM E1926 clause 8.3 and Sayers (1995, TRR 1501, Eqs. 3-6)::

    s[i] = (y[i+k] - y[i]) / (k dx)          slope over the 250 mm base   [m/m]
    z    = ST z + PR s[i]                     Golden Car, exact over one dx [-]
    r[i] = z1 - z3                            suspension rate               [m/m]

for ``i = 0 .. n-k-1``, starting from the E1926 clause 8.4 initial state ``z0``.

Fast path (long profiles)
-------------------------
One sequential 4-state recursion is latency bound (each step waits for the
previous one).  The fast kernel splits the intervals into ``G`` consecutive
chunks and runs them side by side: ``LANES`` chunks per thread advancing together,
their states held as LLVM vector values in SIMD registers (the loop is written in
LLVM IR, :mod:`jointride.standards._kernel_jit`) so that the CPU overlaps their
dependency chains, and one group of lanes per thread (numba ``prange``).

Chunk ``g > 0`` is *started early*: its recursion begins ``W`` intervals before
the chunk, from the quasi-static state ``[s, 0, s, 0]`` of the local slope ``s``
(the steady state of the model on a constant grade), and its ``|r|`` are only
counted from the chunk start.  The state error left at the chunk start is
``ST^W e`` with ``e`` the deviation of the true state from that guess; ``W`` is
chosen per transition matrix (:func:`warmup_samples`) so that
``||ST^W||_2 <= 2^-53``: the neglected term is below one rounding of the
state, i.e. the chunked recursion carries the same numbers as the sequential
one to floating-point precision.  For the Golden Car this is ~330 m of road for
any ``dx``.  Chunk 0 starts from ``z0`` itself, so the E1926 initial condition is
kept exactly.  If the model does not decay (``W`` would exceed a sane bound) or
the profile is short, the sequential kernel is used.

The arithmetic is compiled with ``fastmath={"contract"}`` only: multiply-adds
may be fused (one rounding instead of two), nothing is reassociated, so the
sums agree with the plain recursion to ~1e-13 relative (tested to 1e-9).

Small work (numpy path)
-----------------------
Below :data:`JIT_MIN_INTERVALS` intervals (a rule that depends on the length
only, so a batch's workers and a serial run give the same bits; a batch of many
files takes the compiled kernels for every file, :mod:`jointride.batch.run`), the
same recursion runs as an exact blocked state-space evaluation in numpy
(:func:`_linear_output`): blocks of :data:`BLOCK` steps, the zero-state outputs and
end state of a block by one matrix product with the Toeplitz matrix of the Markov
parameters ``C PHI^j B`` (only the output row ``C`` that is summed: ``z1 - z3`` for
E1926, the jerk row for the PSI), the block-start states by the recursion
``x_(b+1)L = PHI^L x_bL + (zero-state end state)`` (:func:`_linear_states`), and
their free response added by a second product.  This is the recursion itself with a
different summation order (no truncation, no approximation), so it agrees with the
sequential kernel to rounding (about 1e-15 relative on a 25 km profile); it needs no
compilation and no numba import, which keeps a first call or a cold command on a
file of up to about 50 km fast.  The compiled kernels are compiled for the argument
types of the call only, when first needed, and cached on disk
(:mod:`jointride.standards._kernel_jit`); a one-time compilation is announced on
stderr.  ``JOINTRIDE_JIT=0`` (``1``) forces the numpy path (the compiled kernels).
"""

from __future__ import annotations

import sys
from functools import lru_cache
from typing import Any

import numpy as np

from ..jit import PARALLEL_LOCK, announce_compile, force_compiled, jit_forced

# ``LANES``, the interleaved chunks per thread (SIMD lanes x independent chains), is
# chosen for the host's vector width by :func:`jointride.standards._kernel_jit.host_lanes`
# (environment ``JOINTRIDE_E1926_LANES`` overrides it) and read as ``_kernel.LANES``.
#: Intervals per lane processed per tile (slope and rate buffers stay in L1). [-]
TILE = 256
#: Warm-up tolerance on ||ST^W||_2: one unit round-off of float64. [-]
WARMUP_TOL = 2.0**-53
#: Longest warm-up accepted before falling back to the sequential kernel. [-]
MAX_WARMUP = 10_000_000
#: With more than one lane group (threads), each lane must cover at least this many
#: warm-up lengths (overhead <= 1/8; a parallel launch costs more than a short profile). [-]
MIN_CHUNK_WARMUPS = 8
#: One lane group (in the calling thread) runs from this many warm-up lengths per lane:
#: the lanes' extra work is then at most ``(LANES - 1) / LANES`` of the profile, and the
#: 4-lane E1926 kernel was measured 1.1x the sequential one at 4.3 warm-ups (1.5 km at
#: 25 mm), 1.3x at 2 km, 1.6x at 4 km on one AMD EPYC (Zen 1) core (docs/performance.md). [-]
ONE_GROUP_MIN_WARMUPS = 1
#: Below this many intervals the numpy path runs (outside a batch's compiled engine):
#: a cold ``jointride iri`` on one two-channel file is faster without numba up to about
#: this length (2^21 intervals, 52 km at 25 mm; loading numba and the cached kernels
#: costs about 1 s, the numpy path about 40 ns an interval more than the compiled
#: kernels; measured crossover in docs/performance.md). [-]
JIT_MIN_INTERVALS = 1 << 21
#: Steps per block of the numpy path. [-]
BLOCK = 64
_FM = {"contract"}


# ---------------------------------------------------------------------------
# choosing the engine
# ---------------------------------------------------------------------------
def _jit() -> Any:
    """The compiled kernels' module (imports numba on first use)."""
    from . import _kernel_jit

    return _kernel_jit


def __getattr__(name: str) -> Any:
    # the compiled kernels stay reachable as ``_kernel._chunked`` etc.
    if name == "LANES":
        return _jit().LANES
    if name.startswith("_") and not name.startswith("__"):
        jit = _jit()
        if hasattr(jit, name):
            return getattr(jit, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _use_jit(n: int, engine: str, probe: Any = None) -> bool:
    """Compiled kernels or the numpy path for ``n`` intervals.

    ``engine``: ``"jit"``, ``"numpy"`` or ``"auto"`` (environment ``JOINTRIDE_JIT``
    ``0``/``1`` overrides ``auto``).  ``auto`` compiles for long profiles
    (``n >= JIT_MIN_INTERVALS``) and uses the numpy path below: loading numba and
    the kernels from the disk cache costs more than the numpy path on one short
    profile.  The choice depends on ``n`` only, never on what this process has
    loaded before, so a file gives the same bits in a batch's worker process as in
    a serial run (the two paths agree to rounding, ~1e-13, not to the bit).
    ``probe`` is accepted for the callers' convenience and not used.
    """
    if engine not in ("auto", "jit", "numpy"):
        raise ValueError(f"engine={engine!r}: expected 'auto', 'jit' or 'numpy'")
    if engine != "auto":
        return engine == "jit"
    forced = jit_forced()
    if forced is not None:
        return forced
    return n >= JIT_MIN_INTERVALS


def compile_kernels(elevation: Any, dx: float, jerk_models: list[tuple]) -> None:
    """Compile (or load from the disk cache) the E1926 and jerk kernels. [-]

    Runs the sequential and chunked E1926 kernels (totals and block sums) on each
    column of ``elevation`` (a strided and a contiguous one: both layouts of real
    calls) and the jerk kernels on each model of ``jerk_models``
    (:func:`jointride.profiles.jerk._jerk_setup` tuples, one per column), with the
    compiled engine forced.  :func:`jointride.batch.warm_up` calls it.

    Parameters
    ----------
    elevation : ndarray (n, 2)
        Two profile channels. [m]
    dx : float
        Sample interval. [m]
    jerk_models : list of tuple
        The jerk simulation's inputs, one per channel.
    """
    from . import e1926

    with force_compiled():
        st, pr = e1926.transition_matrices(dx)
        for y, model in zip((elevation[:, 0], np.ascontiguousarray(elevation[:, 1])),
                            jerk_models, strict=True):
            z0 = e1926.initial_state(y, dx)
            abs_rate_sum(y, dx, st, pr, z0, fast=False, engine="jit")
            abs_rate_block_sums(y, dx, st, pr, z0, 40, fast=False, engine="jit")
            yk, k, dxf, stc, prc, z0c = _prepare(y, dx, st, pr, z0)
            jit = _jit()
            out = np.zeros(-(-(len(yk) - k) // 40))
            base = (yk, k, dxf, stc, prc, z0c)
            for pool in (True, False):  # the pool kernel and the one-group kernel
                _run_chunked(base, 1, 8, 0, np.zeros(1), parallel=pool)
                _run_chunked(base, 1, 8, 40, out, parallel=pool)
            jerk_square_sum(*model, start=1, fast=False, engine="jit")
            z, dtf, phi, f0, f1, c, d, e, x0, gam = model
            with PARALLEL_LOCK:
                jit._jerk_chunked(z, dtf, phi, f0, f1, c, d, e, x0, gam, 1, 1, 8)


# ---------------------------------------------------------------------------
# exact numpy path: blocked evaluation of x_(i+1) = PHI x_i + B u_i
# ---------------------------------------------------------------------------
def _dot(a, b):
    """Small matrix product without BLAS (einsum's own loops; no thread pool)."""
    return np.einsum("ij,jk->ik", a, b)


@lru_cache(maxsize=32)
def _block_operators(phi_bytes: bytes, b_bytes: bytes, m: int, L: int):
    phi = np.frombuffer(phi_bytes).reshape(4, 4)
    b = np.frombuffer(b_bytes).reshape(4, m)
    pw = np.empty((L + 1, 4, 4))  # PHI^t, t = 0 .. L
    pw[0] = np.eye(4)
    for t in range(L):
        pw[t + 1] = _dot(phi, pw[t])
    g = np.einsum("tij,jk->tik", pw[:L], b)  # PHI^t B, t = 0 .. L-1
    # zero-state response: x(t+1) = sum_{j <= t} PHI^(t-j) B u_j, t = 0 .. L-1
    toe4 = np.zeros((L, 4, L, m))
    for t in range(L):
        toe4[t, :, : t + 1, :] = np.transpose(g[t::-1], (1, 0, 2))
    toe = toe4.reshape(L * 4, L * m).T.copy()
    # free response inside a block: x(t+1) += PHI^(t+1) x_start, as one product
    free = np.transpose(pw[1:], (2, 0, 1)).reshape(4, L * 4).copy()
    for arr in (pw, toe, free):
        arr.setflags(write=False)
    return pw, toe, free


def _linear_states(phi, b, u, x0, L: int = BLOCK):
    """States ``x_1 .. x_n`` of ``x_(i+1) = PHI x_i + B u_i`` from ``x_0``, exactly. [state]

    ``u`` is ``(n, m)``; returns ``(n, 4)``.  Blocks of ``L`` steps: the zero-state
    response inside each block is one product with the block-Toeplitz matrix of
    ``PHI^j B``; the block-start states follow the recursion with ``PHI^L`` (solved
    the same way when there are many blocks).  Only the summation order differs from
    the step-by-step recursion.
    """
    n, m = u.shape
    if n == 0:
        return np.empty((0, 4))
    pw, toe, free = _block_operators(
        np.ascontiguousarray(phi, dtype=np.float64).tobytes(),
        np.ascontiguousarray(b, dtype=np.float64).tobytes(),
        m,
        L,
    )
    nb = -(-n // L)
    up = np.zeros((nb * L, m))
    up[:n] = u
    zs = up.reshape(nb, L * m) @ toe  # (nb, L*4): zero-state response
    x = np.asarray(x0, dtype=np.float64)
    last = zs[:, (L - 1) * 4 :]  # zero-state response at the end of each block
    starts = np.empty((nb, 4))
    starts[0] = x
    if nb > 1:
        if nb > 2 * L:
            # the block starts obey the same kind of recursion, with PHI^L and B = I:
            # x_(b+1)L = PHI^L x_bL + last[b]; solved by the same blocked method
            starts[1:] = _linear_states(pw[L], np.eye(4), last[:-1], x, L)
        else:
            pl = pw[L]
            p00, p01, p02, p03 = pl[0]
            p10, p11, p12, p13 = pl[1]
            p20, p21, p22, p23 = pl[2]
            p30, p31, p32, p33 = pl[3]
            x1, x2, x3, x4 = (float(v) for v in x)
            rows = last.tolist()
            for blk in range(nb - 1):
                e1, e2, e3, e4 = rows[blk]
                x1, x2, x3, x4 = (
                    p00 * x1 + p01 * x2 + p02 * x3 + p03 * x4 + e1,
                    p10 * x1 + p11 * x2 + p12 * x3 + p13 * x4 + e2,
                    p20 * x1 + p21 * x2 + p22 * x3 + p23 * x4 + e3,
                    p30 * x1 + p31 * x2 + p32 * x3 + p33 * x4 + e4,
                )
                starts[blk + 1] = (x1, x2, x3, x4)
    zs += starts @ free
    return zs.reshape(nb * L, 4)[:n]


@lru_cache(maxsize=32)
def _output_operators(phi_bytes: bytes, b_bytes: bytes, c_bytes: bytes, m: int, L: int):
    """Block operators of the output ``C x`` only (see :func:`_linear_output`)."""
    phi = np.frombuffer(phi_bytes).reshape(4, 4)
    b = np.frombuffer(b_bytes).reshape(4, m)
    c = np.frombuffer(c_bytes)
    pw = np.empty((L + 1, 4, 4))  # PHI^t, t = 0 .. L
    pw[0] = np.eye(4)
    for t in range(L):
        pw[t + 1] = _dot(phi, pw[t])
    g = np.einsum("tij,jk->tik", pw[:L], b)  # PHI^t B, t = 0 .. L-1       (L, 4, m)
    h = np.einsum("i,tik->tk", c, g)  # Markov parameters C PHI^t B          (L, m)
    # a block's zero-state outputs y_t = sum_{j<=t} h[t-j] u_j (toe) and its zero-state end
    # state x_L = sum_j PHI^(L-1-j) B u_j (ends), each one product per block
    toe = np.zeros((L, m, L))
    ends = np.zeros((L, m, 4))
    for j in range(L):
        toe[j, :, j:] = h[: L - j].T
        ends[j] = g[L - 1 - j].T
    toe = np.asfortranarray(toe.reshape(L * m, L))  # column-major: the faster GEMM
    ends = np.asfortranarray(ends.reshape(L * m, 4))
    free = np.einsum("i,tij->jt", c, pw[1:])  # free output C PHI^(t+1) x_start  (4, L)
    phi_l = pw[L].copy()
    for arr in (toe, ends, free, phi_l):
        arr.setflags(write=False)
    return phi_l, toe, ends, free


def _linear_output(phi, b, c, u, x0, L: int = BLOCK):
    """Outputs ``C x_1 .. C x_n`` of ``x_(i+1) = PHI x_i + B u_i`` from ``x_0``, exactly. [output]

    The same recursion as :func:`_linear_states`, evaluated for one output row ``C``
    only: per block of ``L`` steps, one matrix product with ``T`` (the lower-triangular
    Toeplitz matrix of the Markov parameters ``C PHI^j B``) gives the zero-state outputs
    and one with ``G`` (rows ``PHI^(L-1-j) B``) the zero-state end state; the block
    start states follow ``x_(b+1)L = PHI^L x_bL + x_L`` (:func:`_linear_states`, with
    ``B = I``), and their free response ``C PHI^(t+1) x_bL`` is added by one more product.
    ``L + 8`` multiply-adds a step instead of the ``4 L + 16`` of all four states; the
    terms are the recursion's own, only summed in another order (no truncation), so it
    agrees with the step-by-step recursion to rounding (tests/standards/test_kernel.py).

    Parameters
    ----------
    phi : ndarray (4, 4)
        Transition matrix of one step. [-]
    b : ndarray (4, m)
        Input matrix of one step. [-]
    c : ndarray (4,)
        Output row. [-]
    u : ndarray (n, m)
        Inputs per step.
    x0 : ndarray (4,)
        Initial state.
    L : int
        Steps per block. [-]

    Returns
    -------
    ndarray (n,)
        ``C x_(i+1)``, the output after step ``i``.
    """
    n, m = u.shape
    if n == 0:
        return np.empty(0)
    phi_l, toe, ends_op, free = _output_operators(
        np.ascontiguousarray(phi, dtype=np.float64).tobytes(),
        np.ascontiguousarray(b, dtype=np.float64).tobytes(),
        np.ascontiguousarray(c, dtype=np.float64).tobytes(),
        m,
        L,
    )
    nb = -(-n // L)
    full = n // L
    # the complete blocks are a view of u; only the last, partial one is padded
    u = np.ascontiguousarray(u)
    head = u[: full * L].reshape(full, L * m)
    out = np.empty((nb, L))  # zero-state outputs, then the outputs
    ends = np.empty((nb, 4))  # zero-state end state of each block
    if full:
        np.matmul(head, toe, out=out[:full])
        np.matmul(head, ends_op, out=ends[:full])
    if full < nb:
        tail = np.zeros((1, L * m))
        tail[0, : (n - full * L) * m] = u[full * L :].ravel()
        out[full:] = tail @ toe
        ends[full:] = tail @ ends_op
    x = np.asarray(x0, dtype=np.float64)
    starts = np.empty((nb, 4))
    starts[0] = x
    if nb > 1:
        starts[1:] = _linear_states(phi_l, np.eye(4), ends[:-1], x, L)
    for a in range(0, nb, _FREE_ROWS):  # the free response, a slab at a time (memory)
        out[a : a + _FREE_ROWS] += starts[a : a + _FREE_ROWS] @ free
    return out.reshape(nb * L)[:n]


#: Blocks whose free response :func:`_linear_output` adds at a time. [-]
_FREE_ROWS = 4096


def _rate_abs_numpy(y, k, dx, st, pr, z0):
    """``|z1 - z3|`` after each interval by :func:`_linear_output`. [m/m]"""
    s = (y[k:] - y[:-k]) * (1.0 / (k * dx))
    r = _linear_output(st, pr.reshape(4, 1), _RATE_ROW, s.reshape(-1, 1), z0)
    return np.abs(r, out=r)


#: The suspension rate ``z1 - z3`` as an output row of the Golden Car's state. [-]
_RATE_ROW = np.array([1.0, 0.0, -1.0, 0.0])


def _jerk_sq_numpy(z, dt, phi, f0, f1, c, d, e, x0, start):
    """``sum_{i >= start} (jp^2 + jm^2) / 2`` by :func:`_linear_output`. [m^2/s^6]

    The jerk at both ends of each step is formed and squared a slab of
    :data:`_FREE_ROWS` blocks at a time (two profile-length arrays live at most: the
    rates and the outputs ``C x``, besides the GEMM's input)."""
    n = z.shape[0] - 1
    if start >= n:
        return 0.0
    r = np.subtract(z[1:], z[:-1])
    r /= dt
    u = np.empty((n, 2))  # the inputs (z[i], r[i]) of each step
    u[:, 0] = z[:-1]
    u[:, 1] = r
    cx = _linear_output(phi, np.stack([f0, f1], axis=1), c, u, x0)  # C x after each step
    del u
    prev = float(np.dot(c, x0)) if start == 0 else float(cx[start - 1])
    slab = _FREE_ROWS * BLOCK
    total = 0.0
    for a in range(start, n, slab):
        b = min(a + slab, n)
        er = e * r[a:b]
        jp = np.empty(b - a)  # C x at the start of each step, then the jerk there
        jp[0] = prev
        jp[1:] = cx[a : b - 1]
        jp += d * z[a:b]
        jp += er
        nxt = float(cx[b - 1])  # C x at the start of the next slab's first step
        jm = cx[a:b]  # the jerk at the end of each step (this slab of cx is not used again)
        jm += d * z[a + 1 : b + 1]
        jm += er
        prev = nxt
        np.multiply(jp, jp, out=jp)
        np.multiply(jm, jm, out=jm)
        total += float(np.sum(jp) + np.sum(jm))
    return 0.5 * total


# ---------------------------------------------------------------------------
# planning
# ---------------------------------------------------------------------------
@lru_cache(maxsize=64)
def _warmup_cached(st_bytes: bytes, tol: float) -> int:
    st = np.frombuffer(st_bytes, dtype=np.float64).reshape(4, 4)
    # powers ST^(2^j) until the norm is below tol
    pw = [st.copy()]
    while np.linalg.norm(pw[-1], 2) > tol:
        if 2 ** len(pw) > MAX_WARMUP:
            return -1
        pw.append(pw[-1] @ pw[-1])
    # binary descent: largest n with ||ST^n|| > tol
    n = 0
    p = np.eye(4)
    for j in range(len(pw) - 1, -1, -1):
        q = p @ pw[j]
        if np.linalg.norm(q, 2) > tol:
            p = q
            n += 2**j
    w = n + 1
    # safety margin against non-monotone transients; verify a few multiples
    w = int(np.ceil(1.05 * w)) + 64
    pw_w = np.linalg.matrix_power(st, w)
    if np.linalg.norm(pw_w, 2) > tol:
        return -1
    return w


def warmup_samples(st, tol: float = WARMUP_TOL) -> int:
    """Warm-up length W: the smallest convenient n with ``||ST^n||_2 <= tol``. [intervals]

    A chunk started ``W`` intervals early from a wrong state carries an error of at
    most ``||ST^W||_2`` times that state error at the chunk start (the free response
    of the Golden Car dies out, Sayers 1995).  Returns -1 if the model does not decay
    within :data:`MAX_WARMUP` intervals (e.g. an undamped custom vehicle).

    Parameters
    ----------
    st : ndarray (4, 4)
        State transition matrix of one interval
        (:func:`jointride.standards.e1926.transition_matrices`).
    tol : float
        Largest norm of ``ST^W`` accepted. [-]

    Returns
    -------
    int
        W [intervals], or -1.
    """
    st = np.ascontiguousarray(st, dtype=np.float64)
    return _warmup_cached(st.tobytes(), float(tol))


def plan_tasks(n_intervals: int, st, threads: int | None = None,
               lanes: int | None = None, one_group: int | None = None) -> tuple[int, int]:
    """Number of lane groups (threads) and warm-up for the fast path; ``(0, W)`` = sequential.

    Several groups need every one of the ``ntask * LANES`` chunks to be at least
    :data:`MIN_CHUNK_WARMUPS` warm-up lengths long; one group (the calling thread), at
    least ``one_group`` (:data:`ONE_GROUP_MIN_WARMUPS`) warm-up lengths.

    Parameters
    ----------
    n_intervals : int
        Intervals of the profile.
    st : ndarray (4, 4)
        State transition matrix of one interval.
    threads : int, optional
        Lane groups wanted; default ``numba.get_num_threads()``.
    lanes : int, optional
        Lanes per group; default ``LANES`` (the E1926 kernel's; the jerk kernel passes
        ``JERK_LANES``).
    one_group : int, optional
        Warm-up lengths per lane from which one group runs; default
        :data:`ONE_GROUP_MIN_WARMUPS` (the jerk kernel, which always launches the thread
        pool, passes :data:`MIN_CHUNK_WARMUPS`).

    Returns
    -------
    (int, int)
        Lane groups (0: sequential) and the warm-up length W. [intervals]
    """
    w = warmup_samples(st)
    if w < 0:
        return 0, w
    if threads is None:
        import numba

        threads = numba.get_num_threads()
    per = _jit().LANES if lanes is None else int(lanes)
    ntask = min(int(threads), n_intervals // (per * MIN_CHUNK_WARMUPS * w))
    one = ONE_GROUP_MIN_WARMUPS if one_group is None else int(one_group)
    if ntask <= 0 and threads >= 1 and n_intervals >= per * one * w:
        ntask = 1
    return max(ntask, 0), w


def _prepare(y, dx, st, pr, z0):
    from .e1926 import base_samples

    y = np.asarray(y, dtype=np.float64)  # no copy for float64 input, views stay strided
    if y.ndim != 1:
        raise ValueError(f"y: expected a 1-D array, got shape {y.shape}")
    k = base_samples(dx)
    st = np.ascontiguousarray(st, dtype=np.float64)
    pr = np.ascontiguousarray(pr, dtype=np.float64)
    z0 = np.ascontiguousarray(z0, dtype=np.float64)
    return y, k, float(dx), st, pr, z0


def abs_rate_sum(
    y, dx, st, pr, z0, *, threads: int | None = None, fast: bool = True, engine: str = "auto"
):
    """Sum of ``|z1 - z3|`` over the profile and the number of intervals it covers.

    Parameters
    ----------
    y : ndarray (N,)
        Elevations, float64, C-contiguous or a strided view (not copied). [m]
    dx : float
        Sample interval. [m]
    st, pr : ndarray (4, 4), (4,)
        Transition matrix and input vector over one interval
        (:func:`jointride.standards.e1926.transition_matrices`). [-]
    z0 : ndarray (4,)
        Initial state (ASTM E1926 clause 8.4, :func:`jointride.standards.e1926.initial_state`). [-]
    threads : int, optional
        Lane groups for the fast path; default ``numba.get_num_threads()``.
    fast : bool
        ``False`` forces the sequential kernel (compiled engine).
    engine : {"auto", "jit", "numpy"}
        Compiled kernels, the exact numpy path, or the choice described in the module
        docstring (``auto``).

    Returns
    -------
    total : float
        Sum of the absolute suspension rate over ``count`` intervals. [m/m]
    count : int
        ``N - k`` intervals. [-]  IRI [m/km] is ``1000 * total / count``.
    """
    y, k, dx, st, pr, z0 = _prepare(y, dx, st, pr, z0)
    n = y.shape[0] - k
    seq_args = (y, k, dx, st, pr, z0)
    if not _use_jit(n, engine, lambda: (_jit()._abs_rate_sum_seq, seq_args)):
        return float(np.sum(_rate_abs_numpy(*seq_args))), n
    jit = _jit()
    ntask, w = plan_tasks(n, st, threads) if fast and n > 0 else (0, 0)
    if ntask == 0:
        announce_compile(jit._abs_rate_sum_seq, "E1926", seq_args)
        return jit._abs_rate_sum_seq(*seq_args)
    total = _run_chunked(seq_args, ntask, w, 0, np.zeros(1))
    return (total, n) if total is not None else jit._abs_rate_sum_seq(*seq_args)


def abs_rate_block_sums(
    y,
    dx,
    st,
    pr,
    z0,
    block,
    *,
    threads: int | None = None,
    fast: bool = True,
    engine: str = "auto",
):
    """Sums of ``|z1 - z3|`` over consecutive blocks of ``block`` intervals. [m/m]

    Block ``b`` covers intervals ``b*block .. (b+1)*block - 1`` (interval ``i`` is the
    one whose slope is ``(y[i+k] - y[i]) / (k dx)``); the last block may be partial;
    ``len = ceil((N - k) / block)``.  The mean IRI of block ``b`` is
    ``1000 * sums[b] / (intervals in b)`` [m/km]; ``block=1`` gives ``|z1 - z3|`` itself.

    Parameters
    ----------
    y, dx, st, pr, z0
        As in :func:`abs_rate_sum`: profile [m], sample interval [m], transition
        matrices, initial state.
    block : int
        Intervals per block.
    threads, fast, engine
        As in :func:`abs_rate_sum`.

    Returns
    -------
    ndarray
        The sums per block. [m/m]
    """
    y, k, dx, st, pr, z0 = _prepare(y, dx, st, pr, z0)
    block = int(block)
    if block < 1:
        raise ValueError(f"block={block!r}: expected an integer >= 1")
    n = max(y.shape[0] - k, 0)
    out = np.zeros(-(-n // block))
    seq_args = (y, k, dx, st, pr, z0, block, out)
    if not _use_jit(n, engine, lambda: (_jit()._abs_rate_block_seq, seq_args)):
        if n > 0:
            rate = _rate_abs_numpy(y, k, dx, st, pr, z0)
            out[:] = rate if block == 1 else np.add.reduceat(rate, np.arange(0, n, block))
        return out
    jit = _jit()
    ntask, w = plan_tasks(n, st, threads) if fast and n > 0 else (0, 0)
    if ntask == 0:
        announce_compile(jit._abs_rate_block_seq, "E1926 block", seq_args)
        jit._abs_rate_block_seq(*seq_args)
    elif _run_chunked((y, k, dx, st, pr, z0), ntask, w, block, out) is None:
        jit._abs_rate_block_seq(*seq_args)
    return out


#: One lane group of the SIMD fallback kernel runs from this many warm-up lengths per lane
#: (its 16 lanes: 22 km at 25 mm); measured on one AMD EPYC (Zen 1) core: 0.62x the
#: sequential kernel at 1, 0.86-0.88x at 2, 1.04-1.05x at 4, 1.05-1.15x at 8
#: (docs/performance.md). [-]
FALLBACK_ONE_GROUP_WARMUPS = 4
#: Why the chunked E1926 kernels could not be compiled on this install, in the order of
#: :func:`_chunked_kernels`: with one entry the LLVM-IR kernels failed and the SIMD
#: fallback runs in their place, with two the sequential kernel runs.
_CHUNKED_UNAVAILABLE: list[str] = []


def _chunked_kernels(jit: Any) -> tuple:
    """The chunked E1926 kernels, preferred first: ``(name, lanes, pool kernel, one-group kernel)``.

    The LLVM-IR lane kernel (``LANES`` lanes, state in vector registers), then the SIMD
    fallback in plain numba (``FALLBACK_LANES`` lanes, lane arrays vectorised by LLVM).
    """
    return (("E1926", jit.LANES, jit._chunked, jit._chunked_one),
            ("fallback E1926", jit.FALLBACK_LANES, jit._chunked_fb, jit._chunked_fb_one))


def _run_chunked(base: tuple, ntask: int, w: int, block: int, out: Any,
                 parallel: bool | None = None) -> Any:
    """Run the chunked E1926 kernel on ``ntask`` lane groups (announcing a first
    compilation); None when no chunked kernel can be compiled here (or the fallback's
    wider lane groups do not fit the profile), so that the caller runs the sequential
    kernel instead.

    ``base`` is ``(y, k, dx, st, pr, z0)``; ``block`` 0 gives the total (returned), else
    the block sums go to ``out``. One group runs in this thread (``_chunked_one``), more
    on the thread pool (``_chunked``, under :data:`PARALLEL_LOCK`); ``parallel=True``
    takes the pool kernel for any ``ntask`` (the warm-up compiles both).

    The chunked kernels are written in LLVM IR through numba's ``intrinsic`` API, which a
    future numba or llvmlite could change: a failure to compile them (a ``NumbaError``,
    raised before any data is touched) costs speed, never a result. The SIMD fallback
    (:func:`jointride.standards._kernel_jit._chunked_fb`, plain numba) then runs, with
    the same chunks and warm-up (the lane groups planned again for its lanes,
    :func:`plan_tasks` with :data:`FALLBACK_ONE_GROUP_WARMUPS`), and if it fails too,
    the sequential kernel. Each failure is reported once on stderr with the kernel that now runs.
    Kernels do not raise at run time (no bounds checks), so nothing else is caught here.
    """
    from contextlib import nullcontext

    from numba.core.errors import NumbaError

    jit = _jit()
    kernels = _chunked_kernels(jit)
    n = base[0].shape[0] - base[1]
    while len(_CHUNKED_UNAVAILABLE) < len(kernels):
        name, lanes, pooled, one = kernels[len(_CHUNKED_UNAVAILABLE)]
        if lanes != jit.LANES:  # the plan was made for the IR kernel's lanes
            ntask = plan_tasks(n, base[3], ntask, lanes, FALLBACK_ONE_GROUP_WARMUPS)[0]
            if ntask < 1:
                return None
        pool = ntask > 1 if parallel is None else parallel
        if pool:
            disp, what, args = pooled, f"parallel {name}", (*base, ntask, w, block, out)
        else:
            disp, what, args = one, f"chunked {name}", (*base, w, block, out)
        announce_compile(disp, what, args)
        try:
            with PARALLEL_LOCK if pool else nullcontext():
                return disp(*args)
        except NumbaError as exc:
            _CHUNKED_UNAVAILABLE.append(f"{type(exc).__name__}: {exc}".splitlines()[0])
            nxt = len(_CHUNKED_UNAVAILABLE)
            now = (f"the SIMD {kernels[nxt][0]} kernel ({kernels[nxt][1]} lanes a thread, "
                   "same results, slower)" if nxt < len(kernels)
                   else "the sequential kernel (same results, slower)")
            print(f"jointride: the {what} kernel does not compile with this numba "
                  f"({_CHUNKED_UNAVAILABLE[-1][:200]}); using {now}",
                  file=sys.stderr, flush=True)
    return None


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



def jerk_square_sum(
    z,
    dt: float,
    phi,
    f0,
    f1,
    c,
    d: float,
    e: float,
    x0,
    gam: float,
    *,
    start: int = 0,
    threads: int | None = None,
    fast: bool = True,
    engine: str = "auto",
) -> tuple[float, int]:
    """Sum over intervals ``i >= start`` of ``(jp[i]^2 + jm[i]^2) / 2`` and their count.

    The quarter-car jerk simulation of :func:`jointride.profiles.jerk.jerk_history` without
    the history: ``jp, jm`` are the one-sided jerks at the start and end of each
    interval (``ride._jerk_loop``), so ``total / count`` is the time-mean of jerk^2
    (trapezoidal per interval, the ``JerkHistory.mean_square``). [m^2/s^6]

    Parameters
    ----------
    z : ndarray (N,)
        Profile, float64 (a strided view is not copied). [m]
    dt : float
        Time step ``dx / v``. [s]
    phi, f0, f1 : ndarray (4, 4), (4,), (4,)
        First-order-hold discretisation (``ride._foh_matrices``).
    c, d, e : ndarray (4,), float, float
        Jerk output ``C x + D z + E dz/dt`` (``ride.jerk_output``).
    x0 : ndarray (4,)
        Initial state ``[zs, zs_dot, zu, w]``.
    gam : float
        ``ct / mu`` of the vehicle, for the quasi-static warm-up start of chunks
        ``g > 0``. [1/s]
    start : int
        First counted interval (negative values count as 0).
    threads : int, optional
        Lane groups for the fast path; default ``numba.get_num_threads()``.
    fast : bool
        ``False`` forces the sequential kernel.  The fast path is used when each of the
        ``threads x JERK_LANES`` chunks covers ``MIN_CHUNK_WARMUPS`` warm-ups of ``PHI``.
    engine : {"auto", "jit", "numpy"}
        As :func:`abs_rate_sum`.

    Returns
    -------
    total : float
        ``sum (jp^2 + jm^2) / 2`` over the counted intervals. [m^2/s^6]
    count : int
        ``max(N - 1 - start, 0)`` intervals; the mean square is ``total / count``.
    """
    z = np.asarray(z, dtype=np.float64)
    if z.ndim != 1:
        raise ValueError(f"z: expected a 1-D array, got shape {z.shape}")
    n = z.shape[0] - 1
    start = max(int(start), 0)
    count = max(n - start, 0)
    phi = np.ascontiguousarray(phi, dtype=np.float64)
    f0 = np.ascontiguousarray(f0, dtype=np.float64)
    f1 = np.ascontiguousarray(f1, dtype=np.float64)
    c = np.ascontiguousarray(c, dtype=np.float64)
    x0 = np.ascontiguousarray(x0, dtype=np.float64)
    args = (z, float(dt), phi, f0, f1, c, float(d), float(e), x0)
    if not _use_jit(n, engine, lambda: (_jit()._jerk_sq_seq, (*args, start))):
        return _jerk_sq_numpy(*args, start), count
    jit = _jit()
    ntask, w = (plan_tasks(n, phi, threads, _jit().JERK_LANES, MIN_CHUNK_WARMUPS)
                if fast and count > 0 else (0, 0))
    if ntask == 0:
        announce_compile(jit._jerk_sq_seq, "jerk", (*args, start))
        return jit._jerk_sq_seq(*args, start), count
    cargs = (*args, float(gam), start, ntask, w)
    announce_compile(jit._jerk_chunked, "parallel jerk", cargs)
    with PARALLEL_LOCK:
        return jit._jerk_chunked(*cargs), count
