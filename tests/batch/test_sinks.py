"""A batch's tables as results arrive (jointride.batch.sinks): the CSV stream, Parquet parts."""

from __future__ import annotations

import os

import pandas as pd
import pytest

from jointride import batch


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
