"""Tests of the compiled E1926 kernels (:mod:`jointride.standards._kernel`).

Chain of evidence: the sequential numba kernel is checked against the plain-Python
recursion of :func:`jointride.standards.e1926.suspension_rate_reference` (short profiles);
the chunked kernel against the reference directly (thresholds lowered so the
profiles stay short) and against the sequential kernel on profiles just below and
above the real fast-path threshold.

Tolerances
----------
The E1926 comparisons use ``RTOL = 1e-9``: the E1926 state is a *slope* [m/m], so an
elevation offset or grade does not inflate it, and the rounding bound of
:func:`_recursion_error_bound` for the hardest case here (5 % grade, 0.45 M
intervals) is checked to stay well below ``RTOL`` (:func:`test_e1926_rtol_covers_rounding_bound`).

The jerk comparisons cannot use a fixed tolerance: the jerk state holds the
*elevations* (``zs, zu`` ~ z), so on a 5 % grade over 11 km the state reaches
~560 m while the jerk output ``C x + D z + E r`` is ~15 m/s^3, a cancellation of
~1e6 against ``|C| |x|``.  Each jerk comparison uses the bound derived from the
actual matrices and data by :func:`_jerk_rel_tol` (argument in
:func:`_recursion_error_bound`); it is checked to be non-vacuous (below 1e-6) and to
reject the chunked kernel run with an eighth of the warm-up it needs.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hst

from jointride.model.roughness import random_profile
from jointride.standards import _kernel as K
from jointride.standards.e1926 import (
    base_samples,
    initial_state,
    suspension_rate_reference,
    transition_matrices,
)

RTOL = 1e-9
GD0 = 64e-6  # ISO 8608 class B [m^3]
U = 2.0**-53  # unit round-off of float64 [-]


def _gamma(m):
    """Higham's gamma_m = m u / (1 - m u): relative error bound of m roundings. [-]"""
    return m * U / (1.0 - m * U)


def _recursion_error_bound(phi, c, xs, drive, out_abs, w, guess_max=None, m=10):
    """Bound on |computed - computed'| of one output ``y_i = C x_i + ...`` of two runs.

    Error analysis of the linear recursion ``x_{i+1} = PHI x_i + u_i`` (the drive
    ``u_i`` is ``F0 z + F1 r`` for the jerk, ``PR s`` for E1926) and the output
    ``y_i = C x_i + (feedthrough)``, evaluated twice in float64 (the reference loop and
    the kernel: other operation order, fused multiply-adds, ``r`` by a reciprocal):

    * one step rounds each state component by at most ``gamma_10`` times the sum of the
      absolute values of its terms (a 6-term dot product: gamma_6; ``r`` from a
      difference and a division or reciprocal multiply: 3 more; 1 for the input itself
      when a test scales it): ``|rho_i| <= gamma_10 (|PHI| |x_i| + |drive_i|)``,
      componentwise (``drive`` holds ``|F0||z| + |F1||r|``);
    * a rounding made ``j`` steps earlier reaches the output as ``C PHI^j rho``, so the
      accumulated output error is at most ``H . max_i |rho_i|`` with
      ``H = sum_j |C PHI^j|`` (componentwise; the sum is taken to the warm-up ``W``,
      where ``||PHI^W||_2 <= 2^-53``, and the rest bounded geometrically) -- the
      amplification ``~ 1/(1 - rho(PHI))`` of the slowest mode;
    * the output itself is rounded by at most ``gamma_10 max_i out_abs_i`` (``out_abs``
      = ``|C||x| + |D||z| + |E||r|``: the cancellation of large state terms shows here);
    * each of the two runs contributes its own roundings (factor 2);
    * a chunk started ``W`` steps early from a guessed state ``g`` (``guess_max`` =
      ``max ||g||``) adds at most ``sup_m ||C PHI^(W+m)||_2 (max||x|| + max||g||)``.

    ``m`` (default 10) is the number of roundings per state component; the blocked
    numpy path forms each state as one dot product of up to ``BLOCK + 4`` terms
    (its tests pass ``m = BLOCK + 10``).

    Returns the bound on the output difference, in the output's unit.
    """
    h = np.asarray(c, dtype=float).copy()
    hsum = np.zeros(len(h))
    hnorm_sum = 0.0
    hnorm_max = 0.0
    for _ in range(w):
        hsum += np.abs(h)
        nh = float(np.linalg.norm(h))
        hnorm_sum += nh
        hnorm_max = max(hnorm_max, nh)
        h = h @ phi
    pw = float(np.linalg.norm(np.linalg.matrix_power(phi, w), 2))
    assert pw < 0.5, "the model must decay within the warm-up"
    # sum_{j >= W} ||C PHI^j|| <= ||PHI^W|| / (1 - ||PHI^W||) * sum_{j < W} ||C PHI^j||
    hsum = hsum + pw / (1.0 - pw) * hnorm_sum
    g = _gamma(m)
    rho = g * (np.abs(xs) @ np.abs(phi).T + drive).max(axis=0)
    bound = 2.0 * (float(hsum @ rho) + g * float(np.max(out_abs)))
    if guess_max is not None:
        xmax = float(np.sqrt((xs**2).sum(axis=1)).max())
        bound += pw * hnorm_max * (xmax + guess_max)
    return bound


def _jerk_states(model):
    """State ``x_i`` at the start of every interval, by the loop with unit outputs."""
    from jointride.profiles import jerk

    z, dt, phi, f0, f1, c, d, e, x0, _ = model
    xs = np.empty((len(z) - 1, 4))
    scratch = np.empty(len(z) - 1)
    for k in range(4):
        ck = np.zeros(4)
        ck[k] = 1.0
        jerk._jerk_loop(z, dt, phi, f0, f1, ck, 0.0, 0.0, x0, xs[:, k], scratch)
    return xs


def _jerk_rel_tol(model, start, chunked=True, m=10):
    """Relative tolerance on ``sum_{i>=start} (jp^2 + jm^2)/2`` of kernel vs loop. [-]

    With ``|delta j_i| <= b`` (:func:`_recursion_error_bound`),
    ``|delta S| <= b sum(|jp| + |jm|) + N b^2``; the sum of N positive terms in any
    order adds at most ``gamma_N S`` per run, and squaring/halving ``gamma_2``.
    """
    z, dt, phi, f0, f1, c, d, e, x0, gam = model
    xs = _jerk_states(model)
    zi = np.abs(z[:-1])
    r = np.diff(z) / dt
    drive = zi[:, None] * np.abs(f0) + np.abs(r)[:, None] * np.abs(f1)
    out_abs = np.abs(xs) @ np.abs(c) + abs(d) * zi + abs(e) * np.abs(r)
    guess = None
    if chunked:
        # quasi-static start [z, r, z, r - (ct/mu) z] of the chunks g > 0
        guess = float(np.sqrt(2 * z[:-1] ** 2 + r**2 + (r - gam * z[:-1]) ** 2).max())
    w = K.warmup_samples(phi)
    b = _recursion_error_bound(phi, c, xs, drive, out_abs, w, guess, m)
    jp, jm = _jerk_loop_arrays(model)
    jp, jm = jp[start:], jm[start:]
    n = len(jp)
    s = 0.5 * float(np.sum(jp**2 + jm**2))
    first_order = b * float(np.sum(np.abs(jp) + np.abs(jm))) + n * b * b
    return first_order / s + 2 * _gamma(n) + 2 * _gamma(2)


def _sum_rel_tol(n):
    """Same per-step arithmetic, other summation order: ``2 gamma_N`` (N >= 1 terms). [-]"""
    return 2.0 * _gamma(max(n, 1))


def _setup(y, dx):
    st, pr = transition_matrices(dx)
    return st, pr, initial_state(y, dx)


def _ref_blocks(rate_abs, block):
    return np.add.reduceat(rate_abs, np.arange(0, len(rate_abs), block))


def _assert_blocks(got, want):
    assert got.shape == want.shape
    # relative to the block sums; block=1 values pass through zero, so scale by the mean
    np.testing.assert_allclose(got, want, rtol=RTOL, atol=RTOL * np.mean(np.abs(want)))


# --------------------------------------------------------------------------- sequential
@pytest.mark.parametrize("dx", [0.005, 0.025, 0.1, 0.3])
def test_sequential_matches_reference(dx):
    y = random_profile(12_001, dx, GD0, rng=11)
    st, pr, z0 = _setup(y, dx)
    rate = np.abs(suspension_rate_reference(y, dx))
    total, count = K.abs_rate_sum(y, dx, st, pr, z0, fast=False, engine="jit")
    assert count == len(rate) == len(y) - base_samples(dx)
    assert total == pytest.approx(rate.sum(), rel=RTOL)
    for block in (1, 7, 4000):
        got = K.abs_rate_block_sums(y, dx, st, pr, z0, block, fast=False, engine="jit")
        assert len(got) == -(-len(rate) // block)
        _assert_blocks(got, _ref_blocks(rate, block))


def test_initial_state_is_used():
    """The E1926 11 m initial state matters for the first block, and is honoured."""
    dx = 0.025
    y = random_profile(4000, dx, GD0, rng=2) + 0.02 * np.arange(4000) * dx
    st, pr, z0 = _setup(y, dx)
    rate = np.abs(suspension_rate_reference(y, dx))
    got = K.abs_rate_block_sums(y, dx, st, pr, z0, 40)
    _assert_blocks(got, _ref_blocks(rate, 40))
    zero = K.abs_rate_block_sums(y, dx, st, pr, np.zeros(4), 40)
    assert abs(zero[0] - got[0]) > 1e-3 * got[0]


@pytest.mark.parametrize("engine", ["numpy", "jit"])
def test_strided_view_not_copied_and_equal(engine):
    dx = 0.025
    y = random_profile(20_000, dx, GD0, rng=4)
    two = np.stack([3.0 * y, y], axis=1)  # column 1 is a strided view
    col = two[:, 1]
    assert not col.flags.c_contiguous
    st, pr, z0 = _setup(y, dx)
    a = K.abs_rate_sum(y, dx, st, pr, z0, engine=engine)
    b = K.abs_rate_sum(col, dx, st, pr, z0, engine=engine)
    assert a == b
    np.testing.assert_array_equal(
        K.abs_rate_block_sums(col, dx, st, pr, z0, 7, engine=engine),
        K.abs_rate_block_sums(y, dx, st, pr, z0, 7, engine=engine),
    )


def test_bad_block():
    y = np.zeros(100)
    st, pr, z0 = _setup(y, 0.025)
    with pytest.raises(ValueError, match="block"):
        K.abs_rate_block_sums(y, 0.025, st, pr, z0, 0)


# --------------------------------------------------------------------------- numpy path
@pytest.mark.parametrize("dx", [0.005, 0.025, 0.3])
def test_numpy_path_matches_reference(dx):
    """The blocked numpy evaluation against the Python recursion (5 % grade, with tail)."""
    n = 3 * K.BLOCK * K.BLOCK + 37  # three levels of blocks, a partial last block
    y = random_profile(n, dx, GD0, rng=3) + 0.05 * np.arange(n) * dx
    st, pr, z0 = _setup(y, dx)
    rate = np.abs(suspension_rate_reference(y, dx))
    total, count = K.abs_rate_sum(y, dx, st, pr, z0, engine="numpy")
    assert count == len(rate)
    assert total == pytest.approx(rate.sum(), rel=RTOL)
    for block in (1, 7, 4000):
        got = K.abs_rate_block_sums(y, dx, st, pr, z0, block, engine="numpy")
        _assert_blocks(got, _ref_blocks(rate, block))


@pytest.mark.parametrize("n", [1, 2, K.BLOCK, K.BLOCK + 1])
def test_numpy_states_short(n):
    """A few steps: the blocked states equal the step-by-step recursion."""
    st, pr = transition_matrices(0.1)
    u = np.linspace(-1.0, 2.0, n).reshape(-1, 1)
    x = np.array([0.1, -0.2, 0.3, 0.05])
    want = []
    for ui in u[:, 0]:
        x = st @ x + pr * ui
        want.append(x)
    got = K._linear_states(st, pr.reshape(4, 1), u, np.array([0.1, -0.2, 0.3, 0.05]))
    # a few dozen roundings of O(1) values: 1e-13 absolute is > 100 eps
    np.testing.assert_allclose(got, np.array(want), rtol=0, atol=1e-13)


def test_engine_choice(monkeypatch):
    assert not K._use_jit(1000, "numpy")
    assert K._use_jit(1000, "jit")
    assert K._use_jit(K.JIT_MIN_INTERVALS, "auto") or "JOINTRIDE_JIT" in __import__("os").environ
    monkeypatch.setenv("JOINTRIDE_JIT", "0")
    assert not K._use_jit(10 * K.JIT_MIN_INTERVALS, "auto")
    monkeypatch.setenv("JOINTRIDE_JIT", "1")
    assert K._use_jit(10, "auto")
    with pytest.raises(ValueError, match="engine"):
        K._use_jit(10, "fortran")


def test_small_call_imports_no_numba():
    """IRI of a short profile in a fresh process runs without importing numba or scipy.linalg."""
    import subprocess
    import sys

    code = (
        "import sys, numpy as np\n"
        "import jointride\n"
        "y = np.sin(np.arange(4000) * 0.01) * 1e-3\n"
        "v = jointride.iri(y, 0.025)\n"
        "assert v > 0\n"
        "heavy = ('numba', 'scipy.linalg', 'pandas', 'pint')\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
    )
    env = {k: v for k, v in __import__("os").environ.items() if k != "JOINTRIDE_JIT"}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
    )
    assert out.stdout.strip() == "[]"


# --------------------------------------------------------------------------- warm-up
@pytest.mark.parametrize("dx", [0.005, 0.025, 0.1, 0.3])
def test_warmup_bounds_free_response(dx):
    """||ST^n||_2 <= 2^-53 for n = W and beyond: a wrong chunk start is forgotten."""
    st, pr = transition_matrices(dx)
    w = K.warmup_samples(st)
    assert 0 < w * dx < 450.0  # the Golden Car forgets within a few hundred metres
    p = np.linalg.matrix_power(st, w)
    step = np.linalg.matrix_power(st, max(w // 8, 1))
    for _ in range(24):  # W .. 4W
        assert np.linalg.norm(p, 2) <= K.WARMUP_TOL
        p = p @ step
    # the same bound seen through the recursion: two starts, same input, W steps
    y = random_profile(w + 2 * base_samples(dx) + 10, dx, 1024e-6, rng=1)
    k = base_samples(dx)
    s = (y[k:] - y[:-k]) / (k * dx)
    za = np.array([0.3, -2.0, 0.1, 5.0])
    zb = np.zeros(4)
    for si in s[:w]:
        za = st @ za + pr * si
        zb = st @ zb + pr * si
    assert np.linalg.norm(za - zb) <= 4 * K.WARMUP_TOL * np.linalg.norm([0.3, -2.0, 0.1, 5.0])


def test_undamped_vehicle_falls_back():
    from jointride.model.vehicle import PRESETS

    car = PRESETS["golden-car"].replace(c=0.0)
    st, _ = transition_matrices(0.025, car)
    assert K.warmup_samples(st) == -1
    assert K.plan_tasks(10**9, st)[0] == 0


@pytest.mark.parametrize("dx", [0.025, 0.3])
@pytest.mark.parametrize("threads", [1, 2])
def test_chunked_matches_reference_directly(monkeypatch, dx, threads):
    """Fast path against the Python reference; one warm-up per chunk to keep n small."""
    monkeypatch.setattr(K, "MIN_CHUNK_WARMUPS", 1)
    st, pr = transition_matrices(dx)
    w = K.warmup_samples(st)
    n = threads * K.LANES * w + base_samples(dx) + 13  # fast path, with a tail
    y = random_profile(n, dx, GD0, rng=7) + 0.05 * np.arange(n) * dx  # 5 % grade
    z0 = initial_state(y, dx)
    assert K.plan_tasks(n - base_samples(dx), st, threads)[0] == threads
    rate = np.abs(suspension_rate_reference(y, dx))
    total, count = K.abs_rate_sum(y, dx, st, pr, z0, threads=threads, engine="jit")
    assert count == len(rate)
    assert total == pytest.approx(rate.sum(), rel=RTOL)
    for block in (1, 7, 4000):
        got = K.abs_rate_block_sums(y, dx, st, pr, z0, block, threads=threads, engine="jit")
        _assert_blocks(got, _ref_blocks(rate, block))


@pytest.mark.parametrize("columns", [2, 3])
def test_chunked_column_views_equal_contiguous(monkeypatch, columns):
    """The chunked kernel reads every stride (contiguous, every 2nd, any other) and gives
    the same bits: the slopes are the same subtraction and product whatever the loads.

    Also block sizes on both sides of the small-block switch of the compiled kernel
    (``_SMALL_BLOCK``: per-lane loop on stored rates below, register sums with a stop at
    each block end from it on), against the Python reference (tolerance as above).
    """
    monkeypatch.setattr(K, "MIN_CHUNK_WARMUPS", 1)
    dx = 0.3
    st, pr = transition_matrices(dx)
    w = K.warmup_samples(st)
    k = base_samples(dx)
    n = 2 * K.LANES * w + k + 13
    y = random_profile(n, dx, GD0, rng=9)
    z0 = initial_state(y, dx)
    many = np.empty((n, columns))
    many[:] = -1.0
    many[:, columns - 1] = y
    col = many[:, columns - 1]  # the last column: no read past the end of the buffer
    assert col.strides == (8 * columns,)
    assert K.plan_tasks(n - k, st, 2)[0] == 2
    a = K.abs_rate_sum(y, dx, st, pr, z0, threads=2, engine="jit")
    b = K.abs_rate_sum(col, dx, st, pr, z0, threads=2, engine="jit")
    assert a == b
    rate = np.abs(suspension_rate_reference(y, dx))
    small = K._jit()._SMALL_BLOCK
    for block in (1, 2, small - 1, small, 401):
        got = K.abs_rate_block_sums(col, dx, st, pr, z0, block, threads=2, engine="jit")
        np.testing.assert_array_equal(
            got, K.abs_rate_block_sums(y, dx, st, pr, z0, block, threads=2, engine="jit")
        )
        _assert_blocks(got, _ref_blocks(rate, block))


def test_one_lane_group_in_thread_equals_thread_pool():
    """``_chunked_one`` (one lane group, no thread pool) gives the bits of ``_chunked`` with
    one task: the same lanes and the same arithmetic, only the dispatch differs."""
    dx = 0.3
    st, pr = transition_matrices(dx)
    w = K.warmup_samples(st)
    n = 3 * K.LANES * w + 29
    y = random_profile(n, dx, GD0, rng=12)
    args = K._prepare(y, dx, st, pr, initial_state(y, dx))
    jit = K._jit()
    assert jit._chunked_one(*args, w, 0, np.zeros(1)) == jit._chunked(*args, 1, w, 0, np.zeros(1))
    nint = n - args[1]
    for block in (1, 7, 401):
        a = np.zeros(-(-nint // block))
        b = np.zeros_like(a)
        jit._chunked_one(*args, w, block, a)
        jit._chunked(*args, 1, w, block, b)
        np.testing.assert_array_equal(a, b)
        assert a.sum() > 0


@pytest.mark.parametrize("dx", [0.025, 0.3])
def test_e1926_rtol_covers_rounding_bound(dx):
    """RTOL is >= 5x the rounding bound of the hardest E1926 comparison (5 % grade).

    The bound of :func:`_recursion_error_bound` for ``r = z1 - z3`` (``C = [1, 0, -1, 0]``)
    on the profile of :func:`test_chunked_matches_reference_directly`, 2 threads; the
    relative bound on ``sum |r|`` is ``b N / sum|r| + 2 gamma_N``.
    """
    st, pr = transition_matrices(dx)
    w = K.warmup_samples(st)
    k = base_samples(dx)
    n = 2 * K.LANES * w + k + 13
    y = random_profile(n, dx, GD0, rng=7) + 0.05 * np.arange(n) * dx
    z0 = initial_state(y, dx)
    s = (y[k:] - y[:-k]) / (k * dx)
    # states by the same recursion (x <- ST x + PR s), through the compiled jerk loop
    from jointride.profiles import jerk

    xs = np.empty((len(s), 4))
    scratch = np.empty(len(s))
    drive_in = np.append(s, 0.0)
    for j in range(4):
        cj = np.zeros(4)
        cj[j] = 1.0
        jerk._jerk_loop(drive_in, 1.0, st, pr, np.zeros(4), cj, 0.0, 0.0, z0, xs[:, j], scratch)
    c = np.array([1.0, 0.0, -1.0, 0.0])
    drive = np.abs(s)[:, None] * np.abs(pr)
    out_abs = np.abs(xs) @ np.abs(c)
    b = _recursion_error_bound(st, c, xs, drive, out_abs, w, np.sqrt(2.0) * np.abs(s).max())
    rate = np.abs(xs[1:] @ c)
    tol = b * len(s) / rate.sum() + _sum_rel_tol(len(s))
    assert 0 < tol < RTOL / 5  # 1.2e-10 (dx = 25 mm), 3e-11 (0.3 m)


@pytest.mark.parametrize("dx", [0.005, 0.025, 0.3])
def test_chunked_around_threshold(dx):
    """Just below (sequential) and above (one lane group) the real thresholds, below two
    groups (still one) and above (two), vs sequential."""
    st, pr = transition_matrices(dx)
    w = K.warmup_samples(st)
    k = base_samples(dx)
    n_one = K.LANES * K.ONE_GROUP_MIN_WARMUPS * w + k
    n_thr = K.LANES * K.MIN_CHUNK_WARMUPS * w + k
    sizes = ((n_one - 1, 0), (n_one + 5, 1), (2 * n_thr - k - 1, 1), (2 * n_thr + 999, 2))
    if dx < 0.01:  # 9 M samples per lane group: keep the suite quick
        sizes = sizes[1:2]
    rng = np.random.default_rng(5)
    for n, tasks in sizes:
        # a random walk (Brownian profile, ~ ISO 8608 w = 2) is cheap to generate
        y = np.cumsum(rng.standard_normal(n)) * np.sqrt(GD0 * dx) * 2.0
        z0 = initial_state(y, dx)
        assert K.plan_tasks(n - k, st, 2)[0] == tasks
        want, cnt = K.abs_rate_sum(y, dx, st, pr, z0, fast=False, engine="jit")
        got, cnt2 = K.abs_rate_sum(y, dx, st, pr, z0, threads=2, engine="jit")
        assert cnt == cnt2
        assert got == pytest.approx(want, rel=RTOL)
        for block in (1, 7, 4000):
            a = K.abs_rate_block_sums(y, dx, st, pr, z0, block, threads=2, engine="jit")
            b = K.abs_rate_block_sums(y, dx, st, pr, z0, block, fast=False, engine="jit")
            _assert_blocks(a, b)
            assert a.sum() == pytest.approx(want, rel=RTOL)


def test_block_larger_than_profile():
    dx = 0.3
    st, pr = transition_matrices(dx)
    n = 2 * K.LANES * K.MIN_CHUNK_WARMUPS * K.warmup_samples(st) + 50
    y = random_profile(n, dx, GD0, rng=3)
    z0 = initial_state(y, dx)
    total, _ = K.abs_rate_sum(y, dx, st, pr, z0)
    out = K.abs_rate_block_sums(y, dx, st, pr, z0, 10 * n)
    assert out.shape == (1,)
    assert out[0] == pytest.approx(total, rel=1e-12)


# --------------------------------------------------------------------------- properties
_SETTINGS = settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)


@_SETTINGS
@given(
    seed=hst.integers(0, 2**16),
    offset=hst.floats(-50.0, 50.0),
    grade=hst.floats(-0.2, 0.2),
    dx=hst.sampled_from([0.005, 0.025, 0.3]),
    engine=hst.sampled_from(["numpy", "jit"]),
)
def test_offset_and_grade_do_not_cost_precision(seed, offset, grade, dx, engine):
    n = 6000
    y = random_profile(n, dx, 256e-6, rng=seed)
    st, pr = transition_matrices(dx)
    kw = {"engine": engine}
    base = K.abs_rate_block_sums(y, dx, st, pr, initial_state(y, dx), 500, **kw)
    # an offset leaves every slope unchanged (up to the rounding of y + offset)
    yo = y + offset
    got = K.abs_rate_block_sums(yo, dx, st, pr, initial_state(yo, dx), 500, **kw)
    _assert_blocks(got, base)
    # a grade adds a constant slope; [g, 0, g, 0] is the model's steady state on it, so
    # the rate is unchanged as long as the initial state carries the grade as well
    yg = y + grade * np.arange(n) * dx
    got = K.abs_rate_block_sums(yg, dx, st, pr, initial_state(yg, dx), 500, **kw)
    _assert_blocks(got, base)


@_SETTINGS
@given(
    seed=hst.integers(0, 2**16),
    a=hst.floats(-1e3, 1e3).filter(lambda v: abs(v) > 1e-6),
    engine=hst.sampled_from(["numpy", "jit"]),
)
def test_linear_in_profile_and_non_negative(seed, a, engine):
    dx = 0.025
    y = random_profile(5000, dx, GD0, rng=seed)
    st, pr = transition_matrices(dx)
    base = K.abs_rate_block_sums(y, dx, st, pr, initial_state(y, dx), 7, engine=engine)
    assert np.all(base >= 0)
    ya = a * y
    got = K.abs_rate_block_sums(ya, dx, st, pr, initial_state(ya, dx), 7, engine=engine)
    _assert_blocks(got, abs(a) * base)
    total, _ = K.abs_rate_sum(ya, dx, st, pr, initial_state(ya, dx), engine=engine)
    assert total == pytest.approx(abs(a) * base.sum(), rel=RTOL)


# --------------------------------------------------------------------------- jerk (PSI)
# jerk_square_sum against jerk._jerk_loop, the sequential jerk simulation of
# jerk.jerk_history (first-order hold, jerk = C x + D z + E dz/dt).
JERK_SPEED = 80.0 / 3.6  # [m/s]


def _jerk_model(z, dx, vehicle):
    from jointride.profiles import jerk

    return jerk._jerk_setup(z, dx, JERK_SPEED, vehicle)


def _jerk_loop_arrays(model):
    """One-sided jerks ``jp, jm`` of every interval from the sequential history loop."""
    from jointride.profiles import jerk

    z, dt, phi, f0, f1, c, d, e, x0, _ = model
    jp = np.empty(len(z) - 1)
    jm = np.empty(len(z) - 1)
    jerk._jerk_loop(z, dt, phi, f0, f1, c, d, e, x0, jp, jm)
    return jp, jm


def _jerk_loop_sum(model, start=0):
    """Sum of (jp^2 + jm^2)/2 over intervals >= start from the sequential history loop."""
    jp, jm = _jerk_loop_arrays(model)
    return float(np.sum(0.5 * (jp[start:] ** 2 + jm[start:] ** 2))), len(jp[start:])


def _jerk_sum(model, **kw):
    return K.jerk_square_sum(*model, **kw)


def _brownian(n, dx, seed, grade=0.0, offset=0.0):
    rng = np.random.default_rng(seed)
    y = np.cumsum(rng.standard_normal(n)) * np.sqrt(GD0 * dx) * 2.0
    return y + grade * np.arange(n) * dx + offset


@pytest.mark.parametrize("vehicle", ["golden-car", "liu-wang"])
@pytest.mark.parametrize("dx", [0.005, 0.025, 0.1, 0.3])
def test_jerk_sequential_matches_loop(dx, vehicle):
    y = random_profile(12_001, dx, GD0, rng=11)
    model = _jerk_model(y, dx, vehicle)
    for start in (0, 1, 777, 11_999, 12_000, 20_000):
        want, cnt = _jerk_loop_sum(model, start)
        got, cnt2 = _jerk_sum(model, start=start, fast=False, engine="jit")
        assert cnt2 == cnt
        # the same operations in the same order per step; only the summation differs
        assert got == pytest.approx(want, rel=_sum_rel_tol(cnt), abs=0.0)
    assert _jerk_sum(model, start=0, fast=False, engine="jit")[0] > 0.0


@pytest.mark.parametrize("vehicle", ["golden-car", "liu-wang"])
@pytest.mark.parametrize("dx", [0.025, 0.3])
def test_jerk_numpy_path_matches_loop(dx, vehicle):
    """Blocked numpy evaluation against the loop, 5 % grade, the derived tolerance."""
    n = 3 * K.BLOCK * K.BLOCK + 21
    y = random_profile(n, dx, GD0, rng=7) + 0.05 * np.arange(n) * dx
    model = _jerk_model(y, dx, vehicle)
    for start in (0, 1000, n - 5):
        want, cnt = _jerk_loop_sum(model, start)
        got, cnt2 = _jerk_sum(model, start=start, engine="numpy")
        assert cnt2 == cnt
        tol = _jerk_rel_tol(model, start, chunked=False, m=K.BLOCK + 10)
        assert tol < 1e-6
        assert got == pytest.approx(want, rel=tol, abs=0.0)


@pytest.mark.parametrize("dx", [0.025, 0.3])
def test_jerk_warmup_decays(dx):
    """PHI (first-order hold over dt = dx/v) forgets a wrong start like the E1926 ST."""
    for vehicle in ("golden-car", "liu-wang"):
        phi = _jerk_model(np.zeros(3), dx, vehicle)[2]
        w = K.warmup_samples(phi)
        assert 0 < w * dx < 450.0
        assert np.linalg.norm(np.linalg.matrix_power(phi, w), 2) <= K.WARMUP_TOL


@pytest.mark.parametrize("vehicle", ["golden-car", "liu-wang"])
@pytest.mark.parametrize("dx", [0.025, 0.3])
@pytest.mark.parametrize("threads", [1, 2])
def test_jerk_chunked_matches_loop_directly(monkeypatch, dx, threads, vehicle):
    """Fast path against the sequential loop; one warm-up per chunk to keep n small.

    The 5 % grade makes the state (elevations, up to ~560 m) large against the jerk
    (~15-50 m/s^3): the tolerance is the rounding bound of :func:`_jerk_rel_tol` for
    this very profile, 1e-8 .. 2e-7 here, while the differences seen are 1e-13 .. 1e-9
    (the largest for the 4 intervals of the tail, where no averaging helps).
    """
    monkeypatch.setattr(K, "MIN_CHUNK_WARMUPS", 1)
    phi = _jerk_model(np.zeros(3), dx, vehicle)[2]
    w = K.warmup_samples(phi)
    n = threads * K.LANES * w + 14  # n - 1 intervals: fast path, with a tail
    y = random_profile(n, dx, GD0, rng=7) + 0.05 * np.arange(n) * dx  # 5 % grade
    model = _jerk_model(y, dx, vehicle)
    assert K.plan_tasks(n - 1, phi, threads)[0] == threads
    # start: none, inside chunk 0, inside a later chunk's warm-up, in the tail
    for start in (0, w // 2, 3 * w + 5, n // 2 + 11, n - 5):
        want, cnt = _jerk_loop_sum(model, start)
        got, cnt2 = _jerk_sum(model, start=start, threads=threads, engine="jit")
        assert cnt2 == cnt
        tol = _jerk_rel_tol(model, start)
        assert tol < 1e-6  # not vacuous
        assert got == pytest.approx(want, rel=tol, abs=0.0)


@pytest.mark.parametrize("dx", [0.025, 0.3])
def test_jerk_tolerance_rejects_short_warmup(monkeypatch, dx):
    """The derived tolerance has teeth: an eighth of the warm-up fails it.

    With ``W/8`` the chunk-start error left is ~1e-6 of the sum; the bound (1e-8 ..
    5e-8 here) rejects it.  (``W/4`` leaves ~1.6e-9, within the worst-case bound:
    the bound is ~10-100x the differences rounding actually produces.)
    """
    monkeypatch.setattr(K, "MIN_CHUNK_WARMUPS", 1)
    vehicle = "liu-wang"
    phi = _jerk_model(np.zeros(3), dx, vehicle)[2]
    w = K.warmup_samples(phi)
    n = 2 * K.LANES * w + 14
    y = random_profile(n, dx, GD0, rng=7) + 0.05 * np.arange(n) * dx
    model = _jerk_model(y, dx, vehicle)
    want, _ = _jerk_loop_sum(model, 0)
    tol = _jerk_rel_tol(model, 0)
    bad = K._jerk_chunked(*model, 0, 2, w // 8)
    assert abs(bad - want) > tol * want
    good = K._jerk_chunked(*model, 0, 2, w)
    assert abs(good - want) <= tol * want


@pytest.mark.parametrize("vehicle", ["golden-car", "liu-wang"])
@pytest.mark.parametrize("dx", [0.025, 0.1, 0.3])
def test_jerk_chunked_around_threshold(dx, vehicle):
    """Just below (sequential) and above (chunked, 1 and 2 tasks) the real threshold."""
    phi = _jerk_model(np.zeros(3), dx, vehicle)[2]
    w = K.warmup_samples(phi)
    n_thr = K.LANES * K.MIN_CHUNK_WARMUPS * w + 1
    sizes = ((n_thr - 1, 0), (n_thr + 5, 1), (2 * n_thr + 999, 2))
    if dx < 0.05:  # 1.8 M samples per lane group: keep the suite quick
        sizes = sizes[1:2]
    for n, tasks in sizes:
        y = _brownian(n, dx, 5, grade=0.01)
        model = _jerk_model(y, dx, vehicle)
        assert K.plan_tasks(n - 1, phi, 2, one_group=K.MIN_CHUNK_WARMUPS)[0] == tasks
        for start in (0, n // 3):
            want, cnt = _jerk_loop_sum(model, start)
            got, cnt2 = _jerk_sum(model, start=start, threads=2, engine="jit")
            assert cnt2 == cnt
            tol = _jerk_rel_tol(model, start, chunked=tasks > 0)
            assert tol < 1e-6
            assert got == pytest.approx(want, rel=tol, abs=0.0)
            seq, _ = _jerk_sum(model, start=start, fast=False, engine="jit")
            assert seq == pytest.approx(want, rel=_sum_rel_tol(cnt), abs=0.0)


def test_jerk_undamped_vehicle_falls_back():
    from jointride.model.vehicle import PRESETS

    car = PRESETS["golden-car"].replace(c=0.0)
    phi = _jerk_model(np.zeros(3), 0.025, car)[2]
    assert K.plan_tasks(10**9, phi)[0] == 0
    y = random_profile(5000, 0.025, GD0, rng=1)
    model = _jerk_model(y, 0.025, car)
    want, cnt = _jerk_loop_sum(model)
    # sequential kernel: same per-step arithmetic as the loop, other summation order
    assert _jerk_sum(model, engine="jit")[0] == pytest.approx(want, rel=_sum_rel_tol(cnt))


@_SETTINGS
@given(
    seed=hst.integers(0, 2**16),
    a=hst.floats(-1e3, 1e3).filter(lambda v: abs(v) > 1e-6),
    vehicle=hst.sampled_from(["golden-car", "liu-wang"]),
)
def test_jerk_mean_square_scales_with_a_squared(seed, a, vehicle):
    """Linear model: scaling the profile by a scales the mean-square jerk by a^2."""
    dx = 0.3
    phi = _jerk_model(np.zeros(3), dx, vehicle)[2]
    n = K.LANES * K.MIN_CHUNK_WARMUPS * K.warmup_samples(phi) + 101  # chunked, 1 task
    y = _brownian(n, dx, seed)
    assert K.plan_tasks(n - 1, phi, 1)[0] == 1
    base, cnt = _jerk_sum(_jerk_model(y, dx, vehicle), start=50, threads=1, engine="jit")
    got, cnt2 = _jerk_sum(_jerk_model(a * y, dx, vehicle), start=50, threads=1, engine="jit")
    assert cnt == cnt2 == n - 51
    assert base > 0.0
    # each run is within its rounding bound of the exact value for its input
    tol = _jerk_rel_tol(_jerk_model(y, dx, vehicle), 50) + _jerk_rel_tol(
        _jerk_model(a * y, dx, vehicle), 50
    )
    assert tol < 1e-6
    assert got / cnt2 == pytest.approx(a * a * base / cnt, rel=tol)


def test_compilation_is_announced_once(tmp_path):
    """A real one-time compilation (empty numba cache) says so on stderr, once."""
    import os
    import subprocess
    import sys

    code = (
        "import numpy as np\n"
        "from jointride.standards import _kernel as K\n"
        "from jointride.standards.e1926 import transition_matrices, initial_state\n"
        "y = np.linspace(0.0, 0.01, 200)\n"
        "st, pr = transition_matrices(0.025)\n"
        "for _ in range(2):\n"
        "    K.abs_rate_sum(y, 0.025, st, pr, initial_state(y, 0.025), fast=False, engine='jit')\n"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    first = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env=env, check=True)
    assert first.stderr.count("jointride: compiling the E1926 kernel") == 1
    assert str(tmp_path) in first.stderr
    again = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env=env, check=True)
    assert "compiling" not in again.stderr  # loaded from the cache: nothing to say


@pytest.mark.parametrize("force", ["", "1"])
def test_small_file_parser_choice(tmp_path, force):
    """A short ERD file is read without numba unless the compiled parser is forced; same values."""
    import os
    import subprocess
    import sys

    from jointride import Profile, read_profile, write_profile

    path = tmp_path / "short.erd"
    y = np.stack([random_profile(2001, 0.025, GD0, rng=1), random_profile(2001, 0.025, GD0, rng=2)],
                 axis=1)
    write_profile(Profile(y, 0.025, ["left", "right"]), path)
    code = (
        "import sys, numpy as np\n"
        "from jointride import read_profile\n"
        f"p = read_profile({str(path)!r})\n"
        "np.save(sys.argv[1], p.elevation)\n"
        "print('jointride.io._fastparse' in sys.modules, 'numba' in sys.modules)\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "JOINTRIDE_JIT"}
    if force:
        env["JOINTRIDE_JIT"] = force
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "v.npy")],
                         capture_output=True, text=True, env=env, check=True)
    assert out.stdout.split() == (["True", "True"] if force else ["False", "False"])
    # both parsers give exactly float(token): compare bit for bit with this process's read
    np.testing.assert_array_equal(np.load(tmp_path / "v.npy"), read_profile(path).elevation)


@pytest.mark.parametrize("threads", [1, 2])
def test_chunked_kernel_that_does_not_compile_falls_back(monkeypatch, capsys, threads):
    """If numba cannot compile the chunked kernels (LLVM IR through its ``intrinsic``
    API, which a future numba could change), the sequential kernel runs in their place:
    the same bits as ``fast=False``, one line on stderr, and no exception for the user."""
    from numba.core.errors import NumbaError

    monkeypatch.setattr(K, "MIN_CHUNK_WARMUPS", 1)
    monkeypatch.setattr(K, "_CHUNKED_UNAVAILABLE", [])
    jit = K._jit()

    def broken(*args):
        raise NumbaError("intrinsic lowering failed (simulated)")

    monkeypatch.setattr(jit, "_chunked", broken)
    monkeypatch.setattr(jit, "_chunked_one", broken)
    monkeypatch.setattr(K, "announce_compile", lambda *a, **k: None)
    dx = 0.025
    st, pr = transition_matrices(dx)
    n = threads * K.LANES * K.warmup_samples(st) + base_samples(dx) + 13
    y = random_profile(n, dx, GD0, rng=11)
    z0 = initial_state(y, dx)
    assert K.plan_tasks(n - base_samples(dx), st, threads)[0] == threads  # the chunked path
    got = K.abs_rate_sum(y, dx, st, pr, z0, threads=threads, engine="jit")
    want = K.abs_rate_sum(y, dx, st, pr, z0, fast=False, engine="jit")
    assert got == want
    blocks = K.abs_rate_block_sums(y, dx, st, pr, z0, 400, threads=threads, engine="jit")
    assert np.array_equal(blocks, K.abs_rate_block_sums(y, dx, st, pr, z0, 400, fast=False,
                                                        engine="jit"))
    err = capsys.readouterr().err
    assert err.count("does not compile with this numba") == 1, err


@settings(max_examples=40, deadline=None)
@given(n=hst.sampled_from([1, 2, K.BLOCK - 1, K.BLOCK, K.BLOCK + 1, 3 * K.BLOCK + 5,
                          2 * K.BLOCK * K.BLOCK + 3 * K.BLOCK + 7]),
       dx=hst.sampled_from([0.025, 0.1, 0.3]), two_inputs=hst.booleans(),
       seed=hst.integers(0, 2**32 - 1))
def test_numpy_output_row_equals_the_recursion(n, dx, two_inputs, seed):
    """The output-row path (``_linear_output``) against the step-by-step recursion in
    plain Python, for lengths below, at and above one block and past the recursive
    block-start solution (more than 2 L blocks): ``C x_(i+1)`` for ``C = [1, 0, -1, 0]``
    (the suspension rate of E1926) and a random row."""
    rng = np.random.default_rng(seed)
    stm, prv = transition_matrices(dx)
    b = np.stack([prv, rng.normal(size=4) * 0.01], axis=1) if two_inputs else prv.reshape(4, 1)
    u = rng.normal(size=(n, b.shape[1]))
    x0 = rng.normal(size=4)
    for c in (np.array([1.0, 0.0, -1.0, 0.0]), rng.normal(size=4)):
        want = np.empty(n)
        x = x0.copy()
        for i in range(n):
            x = stm @ x + b @ u[i]
            want[i] = c @ x
        got = K._linear_output(stm, b, c, u, x0)
        # O(1) states, inputs and gains: each output is a sum of terms that the two orders
        # round differently, a few hundred roundings of O(1) at most here
        scale = np.abs(c).sum() * (1.0 + np.abs(want).max())
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale)
