"""Batch processing: one bad file is recorded and the others continue; atomic outputs."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from jointride import batch
from jointride.errors import FormatError, InputError


def reader(path: str) -> float:
    with open(path, encoding="utf-8") as handle:
        text = handle.read()
    if "bad" in text:
        raise FormatError(path, 1, "unreadable header")
    if "neg" in text:
        raise InputError(f"value={text.strip()!r}: expected > 0")
    return float(text)


def test_one_bad_file_does_not_stop_the_others(tmp_path) -> None:
    paths = []
    for name, text in [("a", "1.5"), ("b", "bad"), ("c", "2.5"), ("d", "neg")]:
        p = tmp_path / f"{name}.txt"
        p.write_text(text, encoding="utf-8")
        paths.append(p)
    paths.insert(2, tmp_path / "missing.txt")
    seen = []
    res = batch.process_files(paths, reader, on_result=seen.append)
    assert [r.ok for r in res.results] == [True, False, False, True, False]
    assert [r.value for r in res.succeeded] == [1.5, 2.5]
    assert len(seen) == 5
    fail = {os.path.basename(r.path): r for r in res.failures}
    assert fail["b.txt"].error_type == "FormatError" and "line 1" in fail["b.txt"].error
    assert fail["missing.txt"].error_type == "FileNotFoundError"
    assert "missing.txt" in fail["missing.txt"].error
    assert fail["d.txt"].error_type == "InputError"
    assert res.exit_code == 1 and not res.ok
    assert res.summary() == "5 files: 2 processed, 3 failed"
    d = res.to_dict()
    assert d["n_failed"] == 3 and len(d["failures"]) == 3
    json.dumps(d)


def test_all_ok_exit_code_zero(tmp_path) -> None:
    p = tmp_path / "a.txt"
    p.write_text("3", encoding="utf-8")
    res = batch.process_files([p], reader)
    assert res.ok and res.exit_code == 0 and res.summary() == "1 file: 1 processed, 0 failed"


def broken(path: str) -> None:
    raise ZeroDivisionError("bug")


def test_any_exception_is_caught_at_the_file_boundary(tmp_path) -> None:
    res = batch.process_files([tmp_path / "x"], broken)
    (fail,) = res.failures
    assert fail.error_type == "ZeroDivisionError" and fail.error == "bug"
    assert res.exit_code == batch.EXIT_INPUT


def test_a_narrower_catch_lets_bugs_propagate(tmp_path) -> None:
    with pytest.raises(ZeroDivisionError):
        batch.process_files([tmp_path / "x"], broken, catch=(FormatError,))


def test_atomic_write_replaces_and_leaves_no_temp(tmp_path) -> None:
    target = tmp_path / "out.json"
    target.write_text("old", encoding="utf-8")
    batch.write_json(
        target, {"iri_m_per_km": float("nan"), "x": np.float64(1.5), "a": np.arange(2)}
    )
    assert json.loads(target.read_text(encoding="utf-8")) == {
        "iri_m_per_km": None,
        "x": 1.5,
        "a": [0, 1],
    }
    assert sorted(os.listdir(tmp_path)) == ["out.json"]


def test_atomic_write_failure_keeps_old_file(tmp_path, monkeypatch) -> None:
    target = tmp_path / "out.csv"
    target.write_text("old", encoding="utf-8")

    def fail(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        batch.write_frame_csv(target, pd.DataFrame({"a_m": [1.0]}))
    assert target.read_text(encoding="utf-8") == "old"
    assert sorted(os.listdir(tmp_path)) == ["out.csv"]


def test_csv_writer(tmp_path) -> None:
    target = tmp_path / "seg.csv"
    batch.write_frame_csv(target, pd.DataFrame({"start_m": [0.0, 100.0], "iri_m_per_km": [1, 2]}))
    back = pd.read_csv(target)
    assert list(back.columns) == ["start_m", "iri_m_per_km"] and len(back) == 2


# --------------------------------------------------------------------------- the driver


def flaky(path: str) -> float:
    """A reader whose failures are of types the batch used to let through."""
    name = os.path.basename(path)
    if name.startswith("overflow"):
        raise OverflowError("(34, 'Numerical result out of range')")
    if name.startswith("memory"):
        raise MemoryError()
    if name.startswith("die"):
        os._exit(3)  # a worker killed mid-file (out-of-memory killer, kill -9)
    return reader(path)


@pytest.fixture
def many(tmp_path):
    paths = []
    for i in range(11):
        p = tmp_path / f"f{i:02d}.txt"
        p.write_text(f"{i + 0.5}", encoding="utf-8")
        paths.append(str(p))
    for name in ("overflow.txt", "memory.txt"):
        (tmp_path / name).write_text("1", encoding="utf-8")
    paths.insert(3, str(tmp_path / "overflow.txt"))
    paths.insert(8, str(tmp_path / "memory.txt"))
    return paths


def _outcomes(results):
    return [(os.path.basename(r.path), r.ok, r.value, r.error_type) for r in results]


def test_workers_give_the_serial_results_in_order(many) -> None:
    serial = batch.process_files(many, flaky)
    assert [r[3] for r in _outcomes(serial.results) if not r[1]] == ["OverflowError",
                                                                       "MemoryError"]
    parallel = batch.process_files(many, flaky, workers=2, chunksize=2)
    assert _outcomes(parallel.results) == _outcomes(serial.results)
    assert parallel.exit_code == serial.exit_code == batch.EXIT_INPUT


def test_a_worker_that_dies_loses_only_its_file(many, tmp_path) -> None:
    die = tmp_path / "die.txt"
    die.write_text("1", encoding="utf-8")
    paths = [*many[:5], str(die), *many[5:]]
    res = batch.process_files(paths, flaky, workers=2, chunksize=3)
    out = {os.path.basename(r.path): r for r in res.results}
    assert not out["die.txt"].ok and "worker process died" in out["die.txt"].error
    expected = batch.process_files(many, flaky)
    assert _outcomes([r for r in res.results if r.path != str(die)]) == _outcomes(
        expected.results)


def test_iter_results_streams(tmp_path) -> None:
    """The first result is out before the second file is started."""
    calls: list[str] = []

    def record(path: str) -> str:
        calls.append(path)
        return path

    it = batch.iter_results(["a", "b", "c"], record)
    assert next(it).value == "a" and calls == ["a"]
    assert [r.value for r in it] == ["b", "c"]


def test_check_input_file_refuses_what_is_not_a_regular_file(tmp_path) -> None:
    (tmp_path / "d").mkdir()
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    for path, needle in [(tmp_path / "d", "is a directory"), (fifo, "not a regular file"),
                         (tmp_path / "nope", "no such file")]:
        with pytest.raises(InputError, match=needle):
            batch.check_input_file(str(path))


def test_skip_marks_files_skipped(many) -> None:
    res = batch.process_files(many[:4], flaky, skip=lambda p: p.endswith("f01.txt"))
    assert [r.skipped for r in res.results] == [False, True, False, False]
    assert res.n_skipped == 1 and "1 skipped" in res.summary()


def test_exit_code_output_failure_wins() -> None:
    res = batch.BatchResult()
    res.add(batch.FileResult("a", False, error="bad", error_type="FormatError"))
    assert res.exit_code == batch.EXIT_INPUT
    res.add_output_failure("out.csv", OSError(28, "No space left on device", "out.csv"))
    assert res.exit_code == batch.EXIT_OUTPUT
    assert res.to_dict()["output_failures"][0]["error"] == "No space left on device: out.csv"


# --------------------------------------------------------------------------- outputs


def test_csv_stream_commits_atomically_and_cleans_leftovers(tmp_path) -> None:
    target = tmp_path / "seg.csv"
    target.write_text("old", encoding="utf-8")
    (tmp_path / ".seg.csv.k1ll3d_x.tmp").write_text("half", encoding="utf-8")  # an old kill
    stream = batch.CsvStream(target)
    stream.write(pd.DataFrame({"source": ["a"], "iri_m_per_km": [1.0]}))
    stream.write(pd.DataFrame({"iri_m_per_km": [2.0], "source": ["b"]}))
    assert target.read_text(encoding="utf-8") == "old"  # nothing visible before commit
    stream.commit()
    back = pd.read_csv(target)
    assert back.to_dict("list") == {"source": ["a", "b"], "iri_m_per_km": [1.0, 2.0]}
    assert sorted(os.listdir(tmp_path)) == ["seg.csv"]
    stream = batch.CsvStream(target)
    stream.write(pd.DataFrame({"a": [1]}))
    stream.abort()
    assert len(pd.read_csv(target)) == 2 and sorted(os.listdir(tmp_path)) == ["seg.csv"]


def test_parquet_sink_parts_manifest_and_resume(tmp_path) -> None:
    pytest.importorskip("pyarrow")
    src = tmp_path / "in"
    src.mkdir()
    files = []
    for i in range(3):
        p = src / f"r{i}.erd"
        p.write_text(str(i), encoding="utf-8")
        files.append(str(p))
    out = tmp_path / "pq"
    sink = batch.ParquetSink(out, ["segments"])
    assert not sink.done(files[0])
    for i, f in enumerate(files):
        sink.write(f, {"segments": pd.DataFrame({"iri_m_per_km": [float(i), i + 0.5]})})
    back = pd.read_parquet(out / "segments")
    assert sorted(back["source"].unique()) == files and len(back) == 6
    assert all(sink.done(f) for f in files)
    # A changed file is not complete any more; a part left half-written by a kill is hidden
    # (dot name) and removed when the sink is opened again.
    os.utime(files[1], ns=(1, 1))
    leftover = out / "segments" / ".part-r1-0000.parquet.abcdef12.tmp"
    leftover.write_bytes(b"PAR1")
    sink = batch.ParquetSink(out, ["segments"])
    assert [sink.done(f) for f in files] == [True, False, True]
    assert not leftover.exists()
    # Other options, or other datasets in the same folder, are not complete.
    assert not batch.ParquetSink(out, ["segments"], options="segment_length=50").done(files[0])
    assert not batch.ParquetSink(out, ["joints"]).done(files[0])


def test_parquet_part_is_never_visible_half_written(tmp_path, monkeypatch) -> None:
    pytest.importorskip("pyarrow")
    f = tmp_path / "a.erd"
    f.write_text("x", encoding="utf-8")
    sink = batch.ParquetSink(tmp_path / "pq", ["segments"])

    def fail(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    import jointride.atomic

    monkeypatch.setattr(jointride.atomic.os, "replace", fail)
    with pytest.raises(OSError, match="No space"):
        sink.write(str(f), {"segments": pd.DataFrame({"x_m": [1.0]})})
    assert os.listdir(tmp_path / "pq" / "segments") == []
    assert not sink.done(str(f))


# --------------------------------------------------------------------------- Dask


class KillOnce:
    """Wraps a job: the first time it meets ``victim`` it kills its worker process.

    The marker file records the kill, so the rerun (on the restarted or the other
    worker) goes through; it is how a worker lost mid-run looks to the scheduler.
    """

    def __init__(self, job, victim: str, marker: str) -> None:
        self.job, self.victim, self.marker = job, victim, marker

    def __call__(self, path: str):
        if os.path.basename(path) == self.victim and not os.path.exists(self.marker):
            with open(self.marker, "w", encoding="utf-8") as handle:
                handle.write(str(os.getpid()))
            os._exit(1)
        return self.job(path)


@pytest.fixture(scope="module")
def cluster(local_dask_cluster):
    """The shared local cluster (tests/conftest.py), this module's helpers sent by value."""
    import sys

    import cloudpickle

    # Workers do not import the test modules: send this module's helpers by value.
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    try:
        yield local_dask_cluster
    finally:
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])


def test_dask_cluster_gives_the_serial_results(many, cluster) -> None:
    serial = batch.process_files(many, flaky)
    remote = batch.process_files(many, flaky, scheduler=cluster.scheduler_address, chunksize=2)
    assert _outcomes(remote.results) == _outcomes(serial.results)
    assert remote.exit_code == batch.EXIT_INPUT


@pytest.fixture(scope="module")
def erd_files(tmp_path_factory):
    from jointride.io import write_profile
    from jointride.profile import Profile
    from jointride.profiles.synthetic import synthetic_jointed_profile

    d = tmp_path_factory.mktemp("erd")
    paths = []
    for i in range(6):
        a = synthetic_jointed_profile(100, 0.025, target_iri=1.5, rng=i)
        b = synthetic_jointed_profile(100, 0.025, target_iri=1.8, rng=100 + i)
        p = d / f"r{i}.erd"
        write_profile(Profile(np.c_[a.elevation, b.elevation], 0.025, ["left", "right"]), p)
        paths.append(str(p))
    bad = d / "bad.erd"
    bad.write_text("ERDFILEV2.00\n1,4,1,1,5,5e-324,0\n", encoding="utf-8")
    paths.insert(2, str(bad))
    return paths


def _iri_job(**kw):
    from jointride.cli.profiles import IriJob

    args = dict(file_units=(), segment_length=50.0, channels=(), fill=None,
                continuous_window=7.62, threshold=None, psi=False, psi_speed=22.2, units="si",
                plot=False, text="compact", record=False, tables=True)
    args.update(kw)
    return IriJob(**args)


def _drive(files, job, out, **kw):
    from jointride.cli.profiles import _drive as drive

    args = dict(command="iri", units="si", as_json=False, csv_out=None, parquet_dir=str(out),
                plot_dir=None, datasets=("segments",), workers=1, scheduler=None,
                resume=False, quiet=True)
    args.update(kw)
    with pytest.raises(SystemExit) as exc:
        drive(tuple(files), job, **args)
    return exc.value.code


def _leftovers(folder):
    return [os.path.join(r, f) for r, _, fs in os.walk(folder) for f in fs if f.endswith(".tmp")]


def test_dask_worker_killed_mid_run_loses_no_result(erd_files, cluster, tmp_path,
                                                    capsys) -> None:
    assert _drive(erd_files, _iri_job(), tmp_path / "serial") == batch.EXIT_INPUT
    serial_out = capsys.readouterr()
    marker = tmp_path / "killed"
    job = KillOnce(_iri_job(), "r3.erd", str(marker))
    code = _drive(erd_files, job, tmp_path / "dask", scheduler=cluster.scheduler_address)
    dask_out = capsys.readouterr()
    assert marker.exists()  # a worker really died holding r3.erd
    assert code == batch.EXIT_INPUT
    assert dask_out.out == serial_out.out  # same lines, same order
    assert "bad.erd: " in dask_out.err and "7 files: 6 processed, 1 failed" in dask_out.err
    a = pd.read_parquet(tmp_path / "serial" / "segments").sort_values(["source", "channel",
                                                                        "start_m"])
    b = pd.read_parquet(tmp_path / "dask" / "segments").sort_values(["source", "channel",
                                                                      "start_m"])
    pd.testing.assert_frame_equal(a.reset_index(drop=True), b.reset_index(drop=True))
    assert _leftovers(tmp_path) == []


def blas_threads(path: str) -> list[int]:
    """Threads of every BLAS/OpenMP library loaded in the process that runs the file."""
    import scipy.linalg  # noqa: F401  (loads scipy's own BLAS after the worker started)
    from threadpoolctl import threadpool_info

    return sorted({info["num_threads"] for info in threadpool_info()})


def test_workers_do_not_oversubscribe_blas(many) -> None:
    pytest.importorskip("threadpoolctl")
    res = batch.process_files(many[:4], blas_threads, workers=2, chunksize=1)
    assert all(r.ok for r in res.results), res.failures
    assert {tuple(r.value) for r in res.results} == {(1,)}


def test_progress_bar_counts_files_and_samples(capsys) -> None:
    class Value:
        n_samples = 1000

    with batch.Progress(2, enabled=True) as bar:
        for name in ("a", "b"):
            bar.update(batch.run_one(lambda p: Value(), name))
            bar.echo(f"done {name}")
    out = capsys.readouterr()
    assert "done a\n" in out.out and "done b\n" in out.out
    assert "2/2" in out.err and "samples/s" in out.err
    with batch.Progress(2) as bar:  # stderr is not a terminal under pytest: no bar
        bar.update(batch.run_one(lambda p: Value(), "a"))
    assert capsys.readouterr().err == ""


def test_cli_on_a_dask_cluster_reports_a_bad_file_like_a_local_run(erd_files, cluster) -> None:
    from click.testing import CliRunner

    from jointride.cli.profiles import iri_command

    args = [*erd_files, "--no-psi", "--json"]
    local = CliRunner().invoke(iri_command, [*args, "--workers", "1"])
    remote = CliRunner().invoke(iri_command, [*args, "--scheduler", cluster.scheduler_address])
    assert remote.exit_code == local.exit_code == batch.EXIT_INPUT
    assert json.loads(remote.stdout) == json.loads(local.stdout)
    assert remote.stderr == local.stderr
    (fail,) = json.loads(remote.stdout)["batch"]["failures"]
    assert fail["path"].endswith("bad.erd")


@pytest.mark.parametrize("address", ["foo", "tcp://host", "http://h:1", "tcp://h:1 x", ""])
def test_connect_refuses_a_malformed_address(address) -> None:
    with pytest.raises(InputError, match="expected an address tcp://host:port"):
        batch.connect(address)


def test_cluster_reads_relative_paths_from_the_callers_folder(erd_files, cluster,
                                                              monkeypatch) -> None:
    """Dask workers have their own working directory; the records still name the file as
    it was given."""
    from click.testing import CliRunner

    from jointride.cli.profiles import iri_command

    monkeypatch.chdir(os.path.dirname(erd_files[0]))
    names = [os.path.basename(p) for p in erd_files[:2]]
    local = CliRunner().invoke(iri_command, [*names, "--no-psi", "--json", "--workers", "1"])
    remote = CliRunner().invoke(iri_command, [*names, "--no-psi", "--json", "--scheduler",
                                              cluster.scheduler_address])
    assert remote.exit_code == local.exit_code == 0, remote.output
    assert json.loads(remote.stdout) == json.loads(local.stdout)
    assert [f["source"] for f in json.loads(remote.stdout)["files"]] == names


def blas_only_threads(path: str) -> list[int]:
    """Threads of the BLAS libraries (not OpenMP) loaded in this process."""
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_info

    return sorted({i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"})


def test_in_process_batch_caps_blas_only_while_a_file_runs(many) -> None:
    pytest.importorskip("threadpoolctl")
    before = blas_only_threads("")
    if max(before) == 1:
        pytest.skip("BLAS runs on one thread here anyway: nothing to cap")
    (res,) = batch.process_files(many[:1], blas_only_threads).results
    assert res.value == [1]
    assert blas_only_threads("") == before  # restored after the file


def test_numpy_allocation_failure_is_reported_as_memory_error() -> None:
    res = batch.run_one(lambda p: np.empty((2**30, 2**20)), "huge.erd")  # 8 PiB
    assert not res.ok and res.error_type == "MemoryError"
    assert "Unable to allocate" in res.error


def _engine_of(path: str) -> object:
    from jointride import jit

    return jit.jit_forced()


def test_a_batch_runs_every_file_on_the_compiled_kernels_wherever_it_runs(tmp_path) -> None:
    """From COMPILED_MIN_FILES files on, the same engine in this process and in workers
    (so the bits do not depend on the number of workers); below it, the automatic one."""
    from jointride import batch

    paths = [str(tmp_path / f"f{i}") for i in range(batch.COMPILED_MIN_FILES)]
    for p in paths:
        Path(p).write_text("x")
    for workers in (1, 2):
        got = {r.value for r in batch.iter_results(paths, _engine_of, workers=workers)}
        assert got == {True}
    few = [r.value for r in batch.iter_results(paths[:2], _engine_of, workers=1)]
    assert few == [None, None]
