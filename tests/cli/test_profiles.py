"""CLI commands ``iri`` and ``faults`` through click's CliRunner."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from jointride.cli.profiles import faults_command, iri_command
from jointride.io import read_profile, write_csv
from jointride.profile import Profile
from jointride.profiles.synthetic import synthetic_jointed_profile
from jointride.standards import e1926


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("profiles")
    a = synthetic_jointed_profile(120, 0.025, target_iri=1.5, rng=1)
    b = synthetic_jointed_profile(120, 0.025, target_iri=1.8, rng=2)
    prof = Profile(np.c_[a.elevation, b.elevation], 0.025, ["left", "right"])
    good = d / "good.csv"
    write_csv(prof, good)
    bad = d / "bad.csv"
    bad.write_text("distance,elev\n0,abc\n0.025,1\n", encoding="utf-8")
    return {"good": str(good), "bad": str(bad), "dir": d, "left": a.elevation, "right": b.elevation}


def test_iri_json(files) -> None:
    res = CliRunner().invoke(
        iri_command, [files["good"], "--json", "--segment-length", "50m", "--threshold", "3m/km"]
    )
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert doc["units"] == "si" and doc["batch"]["n_failed"] == 0
    (rep,) = doc["files"]
    iri_left = rep["channels"]["left"]["iri_m_per_km"]
    assert iri_left == pytest.approx(e1926.iri(files["left"], 0.025), rel=1e-9)
    assert rep["wheel_paths"]["rule"] == "name"
    segs = [s for s in rep["segments"] if s["channel"] == "left"]
    assert [s["partial"] for s in segs] == [False, False, True]
    assert segs[-1]["length_m"] == pytest.approx(20.0)
    assert "left" in rep["localized_roughness"]
    assert "sigma_j_m_per_s3" in rep["psi"]["left"]


def test_iri_us_units_and_default_segment(files) -> None:
    res = CliRunner().invoke(iri_command, [files["good"], "--json", "--units", "us"])
    assert res.exit_code == 0, res.output
    (rep,) = json.loads(res.stdout)["files"]
    assert rep["segment_length_ft"] == pytest.approx(528.0)  # 0.1 mi
    assert rep["channels"]["left"]["iri_in_per_mi"] == pytest.approx(
        63.36 * e1926.iri(files["left"], 0.025), rel=1e-9
    )


def test_iri_text_csv_plot_and_bad_file(files, tmp_path) -> None:
    out = tmp_path / "seg.csv"
    plots = tmp_path / "plots"
    res = CliRunner().invoke(
        iri_command,
        [
            files["good"],
            files["bad"],
            "--csv",
            str(out),
            "--plot",
            str(plots),
            "--no-psi",
            "--threshold",
            "160in/mi",
        ],
    )
    assert res.exit_code == 1
    assert "IRI left:" in res.stdout and "m/km" in res.stdout
    assert "bad.csv" in res.stderr and "2 files: 1 processed, 1 failed" in res.stderr
    frame = pd.read_csv(out)
    assert {"source", "channel", "start_m", "iri_m_per_km", "partial", "valid"} <= set(
        frame.columns
    )
    names = sorted(p.name for p in plots.iterdir())
    assert names == ["good_continuous.png", "good_profile.png", "good_segments.png"]
    assert all((plots / n).read_bytes()[:4] == b"\x89PNG" for n in names)


def test_iri_json_with_failure(files) -> None:
    res = CliRunner().invoke(iri_command, [files["bad"], files["good"], "--json", "--no-psi"])
    assert res.exit_code == 1
    doc = json.loads(res.stdout)
    assert doc["batch"]["n_failed"] == 1 and len(doc["files"]) == 1
    assert doc["batch"]["failures"][0]["path"] == files["bad"]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--segment-length", "10x"], "--segment-length"),
        (["--segment-length", "100"], "no unit"),
        (["--segment-length", "-5m"], "0.25-100000 m"),
        (["--threshold", "3m"], "--threshold"),
        (["--units", "imperial"], "--units"),
    ],
)
def test_iri_bad_option_values(files, args, needle) -> None:
    res = CliRunner().invoke(iri_command, [files["good"], *args])
    assert res.exit_code == 2
    assert needle in res.output
    assert "Traceback" not in res.output


def test_iri_unknown_channel_is_a_file_failure(files) -> None:
    res = CliRunner().invoke(iri_command, [files["good"], "--channel", "middle", "--no-psi"])
    assert res.exit_code == 1
    assert "middle" in res.stderr


def test_iri_single_channel(files) -> None:
    res = CliRunner().invoke(
        iri_command, [files["good"], "--channel", "right", "--json", "--no-psi"]
    )
    assert res.exit_code == 0, res.output
    (rep,) = json.loads(res.stdout)["files"]
    assert list(rep["channels"]) == ["right"] and rep["mri_m_per_km"] is None


def test_faults_json_csv_plot(files, tmp_path) -> None:
    out = tmp_path / "faults.csv"
    plots = tmp_path / "fp"
    res = CliRunner().invoke(
        faults_command,
        [files["good"], "--slab-length", "4.5m", "--json", "--csv", str(out), "--plot", str(plots)],
    )
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    ch = doc["files"][0]["channels"]["left"]
    assert ch["n_joints"] > 10 and ch["slab_length_m"] == pytest.approx(4.5, rel=0.05)
    assert {"position_m", "fault_mm", "flag"} <= set(ch["joints"][0])
    frame = pd.read_csv(out)
    assert {"source", "channel", "position_m", "fault_mm", "flag"} <= set(frame.columns)
    assert (plots / "good_joints.png").exists()


def test_faults_us_and_bad_file(files) -> None:
    res = CliRunner().invoke(faults_command, [files["good"], files["bad"], "--units", "us"])
    assert res.exit_code == 1
    assert "joints" in res.stdout and " in" in res.stdout and "ft" in res.stdout
    assert "bad.csv" in res.stderr
    res = CliRunner().invoke(faults_command, [files["good"], "--json", "--units", "us"])
    ch = json.loads(res.stdout)["files"][0]["channels"]["left"]
    assert "fault_in" in ch["joints"][0] and "position_ft" in ch["joints"][0]


def test_faults_bad_slab_length(files) -> None:
    res = CliRunner().invoke(faults_command, [files["good"], "--slab-length", "abc"])
    assert res.exit_code == 2 and "--slab-length" in res.output


def test_plot_functions_take_ax_and_label_units(files) -> None:
    from matplotlib.figure import Figure

    from jointride.plotting.measured import plot_continuous, plot_profile, plot_segments
    from jointride.profiles import segments

    y = files["left"]
    dx = 0.025
    fig = Figure()
    axes = fig.subplots(3)
    seg = segments.segment_iri(y, dx, 50.0, channel="left")
    cont = segments.continuous_iri(y, dx, channel="left")
    spots = segments.localized_roughness(cont, 2.0)
    assert plot_profile(np.arange(len(y)) * dx, y, joints=[4.5, 9.0], ax=axes[0]) is axes[0]
    assert plot_segments(seg, threshold=2.0, ax=axes[1]) is axes[1]
    assert plot_continuous(cont, threshold=2.0, spots=spots, ax=axes[2]) is axes[2]
    assert axes[0].get_ylabel() == "Elevation [mm]" and axes[0].get_xlabel() == "Distance [m]"
    assert axes[1].get_ylabel() == "IRI [m/km]"
    ax = plot_continuous(cont, units="us")
    assert ax.get_ylabel() == "IRI [in/mi]" and ax.get_xlabel() == "Distance [ft]"


def test_review_findings_on_bad_inputs(tmp_path) -> None:
    """Infinite values name their line; a dead channel does not lose the file; tiny segments
    and unwritable outputs are refused with one line."""
    from jointride.cli import main
    from jointride.demo import example_profile_path

    example = example_profile_path()

    inf = tmp_path / "inf.erd"
    inf.write_text("ERDFILEV2.00\n1,4,1,1,5,0.25,0\nTITLE   x\nUNITSNAM m\nXUNITS  m\nEND\n"
                   "0.0\n1e400\n0.0\n0.0\n")
    from jointride.errors import FormatError
    from jointride.io import read_profile

    with pytest.raises(FormatError, match="line 8"):
        read_profile(inf)
    y = np.random.default_rng(1).normal(0, 1e-3, 4000).cumsum() * 0.01
    dead = tmp_path / "dead.erd"
    dead.write_text("ERDFILEV2.00\n2,4000,1,1,5,0.025,0\nTITLE   t\nUNITSNAM m       m\n"
                    "XUNITS  m\nEND\n" + "".join(f"{v:.6f} nan\n" for v in y))
    assert main(["faults", str(dead), "--no-model", "--json"]) == 0
    # shorter than E1926's 250 mm base on any file: refused as an option value
    assert main(["iri", example, "--segment-length", "1mm"]) == 2
    assert main(["iri", example, "--csv", str(tmp_path / "no" / "x.csv")]) == 2


# --------------------------------------------------------------------------- batches


@pytest.fixture(scope="module")
def batch_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("batch")
    paths = []
    for i in range(5):
        a = synthetic_jointed_profile(60, 0.025, target_iri=1.5, rng=10 + i)
        b = synthetic_jointed_profile(60, 0.025, target_iri=1.8, rng=20 + i)
        p = d / f"p{i}.csv"
        write_csv(Profile(np.c_[a.elevation, b.elevation], 0.025, ["left", "right"]), p)
        paths.append(str(p))
    (d / "folder").mkdir()
    bad = d / "bad.csv"
    bad.write_text("distance,elev\n0,abc\n0.025,1\n", encoding="utf-8")
    paths[2:2] = [str(bad), str(d / "folder"), str(d / "missing.csv")]
    return paths


@pytest.mark.parametrize("command", [iri_command, faults_command])
def test_workers_give_the_serial_json(batch_files, command) -> None:
    """Same records, same order, same failures and exit status in 1 and 2 processes."""
    extra = ["--no-psi"] if command is iri_command else ["--no-model"]
    runs = [CliRunner().invoke(command, [*batch_files, "--json", *extra, "--workers", w])
            for w in ("1", "2")]
    assert [r.exit_code for r in runs] == [1, 1]
    docs = [json.loads(r.stdout) for r in runs]
    assert docs[0] == docs[1]
    assert [f["error_type"] for f in docs[0]["batch"]["failures"]] == [
        "FormatError", "InputError", "InputError"]
    assert len(docs[0]["files"]) == 5 and docs[0]["batch"]["n_processed"] == 5
    assert "is a directory" in runs[0].stderr and "no such file" in runs[0].stderr


def test_any_exception_in_a_file_is_reported_and_the_others_go_on(batch_files,
                                                                  monkeypatch) -> None:
    from jointride.profiles import reports

    real = reports.roughness_report

    def explode(profile, **kw):
        if "p1" in str(profile.source):
            raise OverflowError("math range error")
        if "p3" in str(profile.source):
            raise MemoryError("Unable to allocate 29.8 GiB")
        return real(profile, **kw)

    monkeypatch.setattr(reports, "roughness_report", explode)
    res = CliRunner().invoke(iri_command, [*batch_files, "--no-psi", "--workers", "1"])
    assert res.exit_code == 1
    assert "p1.csv: OverflowError: math range error" in res.stderr
    assert "p3.csv: MemoryError: Unable to allocate 29.8 GiB" in res.stderr
    printed = [ln.split(":")[0] for ln in res.stdout.splitlines() if not ln.startswith(" ")]
    assert printed == [batch_files[0], batch_files[5], batch_files[7]]  # p0, p2, p4
    assert "8 files: 3 processed, 5 failed" in res.stderr


def test_text_streams_file_by_file(batch_files, monkeypatch) -> None:
    """Each file's lines are printed before the next file is read."""
    from jointride import batch
    from jointride.profiles import reports

    events: list[str] = []
    real = reports.roughness_report
    monkeypatch.setattr(reports, "roughness_report",
                        lambda p, **kw: events.append("compute") or real(p, **kw))
    echo = batch.Progress.echo
    monkeypatch.setattr(batch.Progress, "echo",
                        lambda self, line, err=False: events.append("err" if err else "out")
                        or echo(self, line, err))
    res = CliRunner().invoke(iri_command, [batch_files[0], batch_files[1], "--no-psi",
                                           "--csv", str(batch_files[0]) + ".seg.csv"])
    assert res.exit_code == 0
    assert events == ["compute", "out", "compute", "out"]  # one compact line per file


def test_unwritable_outputs_exit_3_and_still_print(batch_files, tmp_path, monkeypatch) -> None:
    from jointride import batch

    good = batch_files[:2]
    blocker = tmp_path / "file"
    blocker.write_text("x", encoding="utf-8")
    res = CliRunner().invoke(iri_command, [*good, "--no-psi", "--plot", str(blocker / "p")])
    assert res.exit_code == batch.EXIT_OUTPUT
    assert res.stdout.count("IRI left:") == 2  # the results are printed
    assert "output" in res.stderr and "2 processed, 0 failed" in res.stderr

    def full(self, frame):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(batch.CsvStream, "write", full)
    out = tmp_path / "seg.csv"
    res = CliRunner().invoke(iri_command, [*good, "--no-psi", "--csv", str(out)])
    assert res.exit_code == batch.EXIT_OUTPUT
    assert res.stdout.count("IRI left:") == 2
    assert f"output {out} not written: OSError: No space left on device" in res.stderr
    assert not out.exists() and list(tmp_path.glob(".seg.csv*")) == []


def test_plot_that_cannot_be_typeset_is_an_output_failure(tmp_path) -> None:
    a = synthetic_jointed_profile(40, 0.025, target_iri=1.5, rng=3)
    p = tmp_path / "odd.csv"
    write_csv(Profile(np.c_[a.elevation, a.elevation], 0.025, ["$^$", "right"]), p)
    res = CliRunner().invoke(iri_command, [str(p), "--no-psi", "--plot", str(tmp_path / "pl")])
    assert res.exit_code == 3, res.output
    assert "IRI right:" in res.stdout
    assert "plot: ValueError" in res.stderr and str(p) in res.stderr


def test_parquet_and_resume(batch_files, tmp_path) -> None:
    pytest.importorskip("pyarrow")
    out = tmp_path / "pq"
    good = [batch_files[0], batch_files[1]]
    res = CliRunner().invoke(faults_command, [*good, "--no-model", "--parquet", str(out)])
    assert res.exit_code == 0, res.output
    joints = pd.read_parquet(out / "joints")
    assert sorted(joints["source"].unique()) == sorted(good)
    assert {"channel", "position_m", "fault_mm"} <= set(joints.columns)
    assert len(res.stdout.splitlines()) == 2  # one compact line per file
    res = CliRunner().invoke(faults_command, [*good, batch_files[5], "--no-model",
                                              "--parquet", str(out), "--resume"])
    assert res.exit_code == 0
    assert res.stdout.splitlines()[0].startswith(batch_files[5])
    assert "3 files: 1 processed, 0 failed, 2 skipped (already complete)" in res.stderr


def test_parquet_from_worker_processes_equals_serial(batch_files, tmp_path) -> None:
    """With --workers 2 the workers write the Parquet parts themselves: the same rows (and
    a manifest per file, so --resume skips them) as the serial run written by the parent;
    with --csv beside it the CSV still gets every row."""
    pytest.importorskip("pyarrow")
    good = [batch_files[0], batch_files[1], batch_files[5]]
    runs = {}
    for workers in ("1", "2"):
        out = tmp_path / f"pq{workers}"
        csv = tmp_path / f"seg{workers}.csv"
        res = CliRunner().invoke(iri_command, [*good, "--workers", workers, "--parquet",
                                               str(out), "--csv", str(csv)])
        assert res.exit_code == 0, res.output
        frame = pd.read_parquet(out / "segments").sort_values(["source", "channel", "segment"])
        runs[workers] = (frame.reset_index(drop=True), pd.read_csv(csv))
        assert len(list((out / "_manifest").rglob("*.json"))) == len(good)
    pd.testing.assert_frame_equal(runs["1"][0], runs["2"][0])
    assert len(runs["2"][1]) == len(runs["1"][1]) == len(runs["1"][0])
    res = CliRunner().invoke(iri_command, [*good, "--workers", "2", "--parquet",
                                           str(tmp_path / "pq2"), "--resume"])
    assert "3 skipped (already complete)" in res.stderr


def test_worker_side_parquet_failure_is_reported(tmp_path) -> None:
    """A part the worker cannot write is an output failure of that file, with its cause."""
    from jointride.batch import FileOutput, ParquetSink, WritingParquet

    sink = ParquetSink(tmp_path / "pq", ["segments"])
    (tmp_path / "pq" / "segments").rmdir()
    (tmp_path / "pq" / "segments").write_text("a file where the folder was")

    def job(path):
        return FileOutput(tables={"segments": pd.DataFrame({"iri_m_per_km": [1.0]})})

    out = WritingParquet(job, sink, keep_tables=True)("a.erd")
    assert out.parquet and "segments" in out.parquet, out.parquet
    assert "segments" in out.tables  # kept for the CSV


def test_exit_status_contract_is_in_help_and_kept() -> None:
    from jointride.cli import main

    res = CliRunner().invoke(iri_command, ["--help"])
    assert "Exit status: 0 all files" in " ".join(res.output.split())
    assert main(["faults", "--help"]) == 0
    res = CliRunner().invoke(iri_command, ["x.erd", "--resume"])
    assert res.exit_code == 2 and "--resume needs --parquet" in res.output
    res = CliRunner().invoke(iri_command, ["x.erd", "--workers", "0"])
    assert res.exit_code == 2 and "--workers" in res.output


def test_memory_is_flat_in_the_number_of_files(tmp_path, monkeypatch) -> None:
    """200 files through text, CSV and Parquet output: nothing per file is kept.

    Each file's report pickles to about 45 kB (2 channels x 1,200 samples, segments,
    continuous IRI); the old batch kept all of them.  What may grow is CliRunner's
    captured stdout (one line, about 110 bytes, per file); 3 kB per file leaves room for
    allocator noise and is 15x below what keeping the reports would cost.
    """
    import tracemalloc

    from jointride import batch

    a = synthetic_jointed_profile(30, 0.025, target_iri=1.5, rng=5)
    prof = Profile(np.c_[a.elevation, a.elevation[::-1]], 0.025, ["left", "right"])
    paths = []
    for i in range(200):
        p = tmp_path / f"m{i:03d}.csv"
        write_csv(prof, p)
        paths.append(str(p))
    seen: dict[int, int] = {}
    real = batch.run_one

    def traced(func, path, catch=batch.FILE_ERRORS):
        res = real(func, path, catch)
        seen[len(seen)] = tracemalloc.get_traced_memory()[0]
        return res

    monkeypatch.setattr(batch.backends, "run_one", traced)  # what the serial back-end runs
    tracemalloc.start()
    try:
        res = CliRunner().invoke(iri_command, [*paths, "--no-psi", "--workers", "1", "--csv",
                                               str(tmp_path / "s.csv"), "--parquet",
                                               str(tmp_path / "pq")])
    finally:
        tracemalloc.stop()
    assert res.exit_code == 0, res.output
    growth = (seen[199] - seen[49]) / 150
    print(f"memory growth: {growth:.0f} bytes per file")
    assert growth < 3000, f"{growth:.0f} bytes kept per file"
    assert len(pd.read_csv(tmp_path / "s.csv")) == 200 * 4 * 1  # 4 tables x 1 segment


def test_resume_reruns_files_when_the_options_change(batch_files, tmp_path) -> None:
    pytest.importorskip("pyarrow")
    out = tmp_path / "pq"
    args = [batch_files[0], "--no-psi", "--parquet", str(out), "--resume"]
    assert CliRunner().invoke(iri_command, [*args, "--segment-length", "20m"]).exit_code == 0
    assert len(pd.read_parquet(out / "segments").query("channel == 'left'")) == 3  # 60 m / 20 m
    res = CliRunner().invoke(iri_command, [*args, "--segment-length", "30m"])
    assert res.stdout.startswith(batch_files[0])  # run again
    assert len(pd.read_parquet(out / "segments").query("channel == 'left'")) == 2
    res = CliRunner().invoke(iri_command, [*args, "--segment-length", "30m"])
    assert res.stdout == "" and res.exit_code == 0  # complete: skipped
    assert "1 file: 0 processed, 0 failed, 1 skipped (already complete)" in res.stderr


def test_interrupt_leaves_no_partial_output_and_exits_130(batch_files, tmp_path,
                                                          monkeypatch) -> None:
    pytest.importorskip("pyarrow")
    from jointride.cli import main
    from jointride.profiles import reports

    real = reports.roughness_report

    def interrupt(profile, **kw):
        if "p1" in str(profile.source):
            raise KeyboardInterrupt
        return real(profile, **kw)

    monkeypatch.setattr(reports, "roughness_report", interrupt)
    out, pq = tmp_path / "seg.csv", tmp_path / "pq"
    code = main(["iri", batch_files[0], batch_files[1], batch_files[5], "--no-psi",
                 "--workers", "1", "--csv", str(out), "--parquet", str(pq)])
    assert code == 130
    assert not out.exists() and [p.name for p in tmp_path.iterdir()] == ["pq"]
    parts = list((pq / "segments").iterdir())
    assert len(parts) == 1 and parts[0].name.startswith("part-p0-")  # the one complete file


def test_faults_computes_each_channels_iri_once(files, monkeypatch) -> None:
    """The quality checks and the model explanation share one E1926 pass per channel."""
    calls: list[np.ndarray] = []
    real = e1926.iri

    def counting(elevation, *args, **kwargs):
        calls.append(np.array(elevation, dtype=float, copy=True))
        return real(elevation, *args, **kwargs)

    monkeypatch.setattr(e1926, "iri", counting)
    res = CliRunner().invoke(faults_command, [files["good"], "--json", "--workers", "1"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)["files"][0]
    prof = read_profile(files["good"])
    for name in ("left", "right"):
        y = np.asarray(prof.channel(name), dtype=float)  # as the command reads it
        # the IRI of the channel as measured: once (the explanation's "after smoothing"
        # IRI is of another profile, the one with the steps removed)
        assert sum(c.shape == y.shape and np.array_equal(c, y) for c in calls) == 1
        model = doc["channels"][name]["model"]
        assert model["iri_measured_m_per_km"] == pytest.approx(real(y, 0.025), rel=1e-12)
