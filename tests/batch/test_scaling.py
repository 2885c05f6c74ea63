"""How a batch scales: the default worker count, the shrinking tasks, the pipelined writes."""

from __future__ import annotations

import itertools
import math
import os
import threading
import time

import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride import batch
from jointride.batch.backends import (
    FILE_S_FIXED,
    FILE_S_PER_MB,
    WORKER_PRELOAD,
    _guided_chunks,
    run_chunk,
)

# --- the default worker count -------------------------------------------------------

#: A 1 km two-channel ERD file at 25 mm, elevations in mm with 3 decimals (the files of
#: benchmarks/bench_batch.py): 40,001 rows of about 22 bytes. [bytes]
KM_FILE = 880_000


def test_estimate_is_the_documented_linear_cost() -> None:
    # 0.005 s + 0.045 s/MB x 0.88 MB = 0.0446 s, by hand
    assert batch.estimate_file_seconds(KM_FILE) == pytest.approx(0.0446, abs=1e-12)
    assert batch.estimate_file_seconds(0) == pytest.approx(FILE_S_FIXED)
    assert batch.estimate_file_seconds(10_000_000) == pytest.approx(FILE_S_FIXED
                                                                     + 10 * FILE_S_PER_MB)


@pytest.mark.parametrize(("n_files", "expected"), [(1, 1), (2, 1), (4, 1), (8, 1), (40, 2),
                                                   (200, 2)])
def test_few_files_stay_in_this_process_many_use_both_cores(n_files: int,
                                                            expected: int) -> None:
    # 4 files: 0.178 s here; 2 workers: 2 x 0.35 s (start-up, margin 2) + 2 x 0.0446 s
    # = 0.789 s.  40 files: 1.784 s here against 0.7 + 20 x 0.0446 = 1.592 s.
    assert batch.pick_workers([KM_FILE] * n_files, cores=2) == expected


def test_break_even_is_where_the_pool_saves_its_start_up() -> None:
    # two files of t seconds each: 2t in this process, start + t on two workers
    # (margin 1), so two workers exactly when t > start
    start = 0.5
    below = int((start - 0.01 - FILE_S_FIXED) / FILE_S_PER_MB * 1e6)
    above = int((start + 0.01 - FILE_S_FIXED) / FILE_S_PER_MB * 1e6)
    assert batch.pick_workers([below] * 2, cores=2, start_s=start, margin=1.0) == 1
    assert batch.pick_workers([above] * 2, cores=2, start_s=start, margin=1.0) == 2


def test_the_largest_share_decides_not_the_mean() -> None:
    # 3 equal files on up to 4 cores, no start-up: 2 workers take ceil(3/2) = 2 files'
    # time, 3 workers one file's; never more workers than files
    assert batch.pick_workers([KM_FILE] * 3, cores=4, start_s=0.0) == 3
    assert batch.pick_workers([KM_FILE] * 3, cores=2, start_s=0.0) == 2
    assert batch.pick_workers([], cores=4) == 1
    assert batch.pick_workers([KM_FILE] * 100, cores=1) == 1


@settings(max_examples=200, deadline=None)
@given(sizes=st.lists(st.integers(0, 50_000_000), max_size=60), cores=st.integers(1, 16),
       start=st.floats(0.0, 5.0), more=st.floats(0.0, 5.0))
def test_pick_workers_bounds_and_monotone_in_start_up(sizes: list[int], cores: int,
                                                      start: float, more: float) -> None:
    n = batch.pick_workers(sizes, cores, start_s=start)
    assert 1 <= n <= max(1, min(cores, len(sizes)))
    # a dearer pool never gets more workers
    assert batch.pick_workers(sizes, cores, start_s=start + more) <= n
    # and the time chosen is never worse than this process's (the estimate's own terms)
    times = [FILE_S_FIXED + FILE_S_PER_MB * b / 1e6 for b in sizes]
    if n > 1:
        share = math.ceil(len(sizes) / n) * sum(times) / len(sizes)
        assert 2.0 * start + share < sum(times)


def test_auto_workers_reads_the_sizes_and_counts_a_missing_file_as_empty(tmp_path) -> None:
    paths = []
    for i in range(200):
        p = tmp_path / f"r{i}.erd"
        with open(p, "wb") as handle:  # a sparse file of the size of a 1 km ERD file
            handle.truncate(KM_FILE)
        paths.append(str(p))
    assert batch.auto_workers(paths[:4], cores=2) == 1
    assert batch.auto_workers(paths, cores=2) == 2
    assert batch.auto_workers(paths, cores=1) == 1
    assert batch.auto_workers([str(tmp_path / "missing.erd")] * 4, cores=2) == 1


# --- tasks ------------------------------------------------------------------------------

@settings(max_examples=200, deadline=None)
@given(n=st.integers(0, 3000), workers=st.integers(1, 8))
def test_guided_tasks_cover_the_files_in_order_and_shrink_to_one(n: int, workers: int) -> None:
    paths = [f"f{i}" for i in range(n)]
    chunks = _guided_chunks(paths, workers)
    assert [p for c in chunks for p in c] == paths
    sizes = [len(c) for c in chunks]
    assert all(1 <= s <= 16 for s in sizes)
    assert sizes == sorted(sizes, reverse=True)
    if n:
        assert sizes[-1] == 1
        # a task is at most a quarter of the files left per worker (rounded up)
        left = n
        for s in sizes:
            assert s == max(1, min(16, -(-left // (4 * workers))))
            left -= s


def test_guided_tasks_of_200_files_on_two_workers() -> None:
    sizes = [len(c) for c in _guided_chunks([str(i) for i in range(200)], 2)]
    assert sizes[:6] == [16, 16, 16, 16, 16, 15]  # 200/8 -> 16 (cap) ... 120/8 = 15
    assert sizes[-4:] == [1, 1, 1, 1]
    assert sum(sizes) == 200


def test_the_fork_server_preloads_only_importable_project_libraries() -> None:
    import importlib.util

    for name in WORKER_PRELOAD:
        assert importlib.util.find_spec(name) is not None, name
    assert "matplotlib" not in WORKER_PRELOAD  # plots are imported by the jobs that draw


# --- pipelined Parquet writes -------------------------------------------------------------

@pytest.fixture(autouse=True)
def _threads_left_alone(monkeypatch):
    """run_chunk caps the threads of the process it runs in (a worker's): not this one's,
    whose numba and BLAS other tests use (a numba thread count set here would clash with
    the threads numba launched)."""
    from jointride.batch import backends

    monkeypatch.setattr(backends, "_cap_threads", lambda: None)


class Job:
    """A per-file job with one table; ``bad`` files raise, ``odd`` ones give a table
    pyarrow cannot convert (a column of mixed objects)."""

    def __call__(self, path: str) -> batch.FileOutput:
        name = os.path.basename(path)
        if name.startswith("bad"):
            raise ValueError(f"{name}: not a profile")
        col: list = ["x", 1.5] if name.startswith("odd") else [1.0, 2.0]
        return batch.FileOutput(n_samples=2, tables={"segments": pd.DataFrame(
            {"iri_m_per_km": col})})


def _listing(directory) -> dict[str, bytes]:
    out = {}
    for root, _, files in os.walk(directory):
        for f in files:
            p = os.path.join(root, f)
            with open(p, "rb") as handle:
                out[os.path.relpath(p, directory)] = handle.read()
    return out


def test_pipelined_writes_give_the_results_and_parts_of_the_plain_loop(tmp_path) -> None:
    paths = [str(tmp_path / n) for n in ("a.erd", "bad1.erd", "b.erd", "odd.erd", "c.erd")]
    runs = {}
    for how in ("plain", "pipelined"):
        sink = batch.ParquetSink(tmp_path / how, ["segments"], options="o")
        job = batch.WritingParquet(Job(), sink, keep_tables=False)
        if how == "plain":
            res = [batch.run_one(job, p) for p in paths]
        else:
            res = run_chunk(job, paths)  # has stages(): pipelined
        runs[how] = (res, _listing(tmp_path / how))
    (plain, plain_files), (piped, piped_files) = runs["plain"], runs["pipelined"]
    assert [(r.path, r.ok, r.error, r.error_type, r.samples) for r in piped] == \
        [(r.path, r.ok, r.error, r.error_type, r.samples) for r in plain]
    assert [r.value.parquet for r in piped if r.ok] == ["", "", ""]
    assert [r.value.tables for r in piped if r.ok] == [{}, {}, {}]
    assert piped[1].error_type == "ValueError" and not piped[3].ok  # compute, store errors
    assert piped_files.keys() == plain_files.keys()
    assert len([k for k in piped_files if k.endswith(".parquet")]) == 3
    for k in piped_files:  # same parts; manifest entries equal but for nothing
        assert piped_files[k] == plain_files[k], k


def test_pipelined_store_overlaps_the_next_file_and_ends_before_return(tmp_path) -> None:
    events: list[tuple[str, str, float]] = []
    lock = threading.Lock()

    class Slow:
        def __call__(self, path: str) -> batch.FileOutput:
            with lock:
                events.append(("compute", path, time.perf_counter()))
            time.sleep(0.05)
            return batch.FileOutput(tables={"segments": pd.DataFrame({"v": [1.0]})})

    class Sink(batch.ParquetSink):
        def write(self, path: str, tables: dict) -> None:
            time.sleep(0.05)
            super().write(path, tables)
            with lock:
                events.append(("stored", path, time.perf_counter()))

    paths = [str(tmp_path / f"f{i}.erd") for i in range(4)]
    job = batch.WritingParquet(Slow(), Sink(tmp_path / "pq", ["segments"]), keep_tables=False)
    t0 = time.perf_counter()
    res = run_chunk(job, paths)
    elapsed = time.perf_counter() - t0
    assert all(r.ok and r.value.parquet == "" for r in res)
    assert sorted(p for e, p, _ in events if e == "stored") == paths  # all stored on return
    # 4 x 50 ms of compute and 4 x 50 ms of writing: ~250 ms pipelined, 400 ms in a row
    assert elapsed < 0.37
    # each file is stored after it was computed, and file k+1's compute began before
    # file k was stored
    at = {(e, p): t for e, p, t in events}
    for a, b in itertools.pairwise(paths):
        assert at[("compute", a)] < at[("stored", a)]
        assert at[("compute", b)] < at[("stored", a)]


def test_a_single_file_task_is_not_pipelined(tmp_path) -> None:
    calls: list[str] = []

    class Counting(batch.WritingParquet):
        def stages(self):  # type: ignore[override]
            calls.append("stages")
            return super().stages()

    sink = batch.ParquetSink(tmp_path / "pq", ["segments"])
    res = run_chunk(Counting(Job(), sink, keep_tables=True), [str(tmp_path / "a.erd")])
    assert res[0].ok and res[0].value.parquet == "" and "segments" in res[0].value.tables
    assert calls == []


def test_jobs_name_the_modules_their_workers_need() -> None:
    from jointride.batch.backends import job_preload
    from jointride.batch.run import _Compiled
    from jointride.jobs import record_job

    p = {"elevation_unit": None, "distance_unit": None, "units": "si",
         "segment_length": 100.0, "channels": (), "fill": "none",
         "continuous_window": 7.62, "threshold": None, "with_psi": True, "psi_speed": 22.2}
    text_only = record_job("iri", p)
    with_tables = record_job("iri", p, tables=True)
    assert job_preload(text_only) == ("jointride.jobs",)
    assert job_preload(with_tables) == ("jointride.jobs", "pandas")
    sink_job = batch.WritingParquet(with_tables, None, keep_tables=False)  # type: ignore[arg-type]
    assert job_preload(_Compiled(sink_job)) == ("jointride.batch._preload_jit", "pandas",
                                                "pyarrow.parquet", "jointride.jobs", "pandas")
    assert job_preload(len) == ()

    class Odd:
        preload = "pandas"  # not a tuple: ignored

    assert job_preload(Odd()) == ()


def test_the_preload_module_compiles_and_runs_no_kernel() -> None:
    # imported in a fresh interpreter: numba's CPU target is set up, no dispatcher has
    # compiled anything and numba's thread pool was never launched (it must not exist
    # before the fork)
    import subprocess
    import sys

    code = ("import jointride.batch._preload, jointride.batch._preload_jit, sys\n"
            "from numba.np.ufunc import parallel\n"
            "from jointride.io import _fastparse\n"
            "compiled = [n for n in dir(_fastparse) if hasattr(getattr(_fastparse, n), "
            "'signatures') and getattr(_fastparse, n).signatures]\n"
            "print(parallel._is_initialized, compiled, 'numba.np.arraymath' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={**os.environ, "NUMBA_DISABLE_JIT": "0"}).stdout
    assert out.split() == ["False", "[]", "True"]
