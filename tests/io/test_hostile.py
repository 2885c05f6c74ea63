"""Hostile and unlucky input to the readers: one regression test per reported case.

Time bounds are generous (the cases used to take 25 s to hours; a refusal now reads at
most a few header lines, so even a loaded CI machine is far inside them). Memory bounds
are measured with ``tracemalloc``, which sees numpy's allocations.
"""

from __future__ import annotations

import json
import os
import signal
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from jointride.errors import FormatError, InputError
from jointride.io import blocks as text_module
from jointride.io import read_erd, read_profile, read_text, write_csv, write_erd
from jointride.profile import Profile

HEADER = (
    "ERDFILEV2.00\n"
    "{nchan:7d},{nsamp:7d},     -1,      1,      5,{step:>13},     -1,\n"
    "TITLE   test\n"
    "UNITSNAMmm\n"
    "XUNITS  m\n"
    "{extra}"
    "END\n"
)


def _erd(tmp_path: Path, body: str = "1.0 2.0\n3.0 4.0\n", *, nchan: int = 2, nsamp: int = 2,
         step: str = "0.025", extra: str = "", name: str = "f.erd") -> Path:
    p = tmp_path / name
    text = HEADER.format(nchan=nchan, nsamp=nsamp, step=step, extra=extra) + body
    p.write_bytes(text.encode("latin-1"))
    return p


def _error(call: Callable[[], object], kind: type[Exception] = FormatError,
           seconds: float = 5.0, peak_mb: float = 64.0) -> str:
    """The message of the error ``call()`` raises, within ``seconds`` and ``peak_mb``."""
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(kind) as info:
            call()
    finally:
        elapsed = time.perf_counter() - t0
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    assert elapsed < seconds, f"took {elapsed:.1f} s"
    assert peak < peak_mb * 2**20, f"peak {peak / 2**20:.0f} MB"
    return str(info.value)


def _profile(n: int = 2001, seed: int = 0) -> Profile:
    rng = np.random.default_rng(seed)
    return Profile(np.round(rng.normal(scale=1e-3, size=(n, 2)), 6), 0.25, ["L", "R"])


# --------------------------------------------------------------- declared sizes


@pytest.mark.parametrize("nchan", [30_000_000, 1_000_000])
def test_tiny_erd_declaring_huge_channel_count_is_refused_at_once(tmp_path, nchan) -> None:
    # the reported file: 83 bytes, 30 million (or a million) channels, one short row
    p = _erd(tmp_path, "1 2\n", nchan=nchan, nsamp=1)
    msg = _error(lambda: read_erd(p), seconds=2.0, peak_mb=8.0)
    assert str(p) in msg and "line 2" in msg and f"NCHAN={nchan}" in msg and "fit" in msg


def test_huge_sample_count_is_refused_before_allocating(tmp_path) -> None:
    p = _erd(tmp_path, nsamp=10**15)
    msg = _error(lambda: read_erd(p), seconds=2.0, peak_mb=8.0)
    assert "NSAMP=1000000000000000" in msg and "line 2" in msg


def test_csv_with_huge_column_count_and_blank_lines_is_refused(tmp_path) -> None:
    # 50,000 columns over 100,000 blank lines would be 5e9 values (40 GB) of dropouts
    p = tmp_path / "wide.csv"
    p.write_bytes((",".join(["distance"] + [f"c{i}" for i in range(50_000)]) + "\n").encode()
                  + b"\n" * 100_000 + b"0," * 50_000 + b"0\n")
    msg = _error(lambda: read_text(p), seconds=5.0, peak_mb=64.0)
    assert str(p) in msg and "need more than" in msg


# ------------------------------------------------------------- numeric fields


@pytest.mark.parametrize("step", ["5e-324", "inf", "nan", "1e400", "-inf", "1_0", "1e-9", "1e9"])
def test_bad_step_is_a_format_error_naming_the_field(tmp_path, step) -> None:
    p = _erd(tmp_path, step=step)
    msg = _error(lambda: read_erd(p))
    assert str(p) in msg and "line 2" in msg and f"STEP={step!r}" in msg


@pytest.mark.parametrize("value", ["nan", "inf", "1e400", "-1e400", "NaN", "1_000", "1e300"])
def test_bad_jrstart_is_a_format_error_naming_field_value_and_line(tmp_path, value) -> None:
    p = _erd(tmp_path, extra=f"JRSTART {value}\n")
    msg = _error(lambda: read_erd(p))
    assert f"{p}, line 6" in msg and "JRSTART" in msg and value in msg


@pytest.mark.parametrize("field", ["nan", "inf", "1e400"])
def test_non_finite_unknown_line2_field_is_refused(tmp_path, field) -> None:
    p = tmp_path / "f.erd"
    p.write_text(f"ERDFILEV2.00\n2, 2, {field}, 1, 5, 0.025, -1,\nUNITSNAMmm\nXUNITS  m\nEND\n"
                 "1 2\n3 4\n")
    msg = _error(lambda: read_erd(p))
    assert "line 2" in msg and "field 3" in msg and field in msg


@pytest.mark.parametrize("count", ["1_000", "1e3", "99999999999999999999999"])
def test_counts_must_be_plain_integers(tmp_path, count) -> None:
    p = tmp_path / "f.erd"
    p.write_text(f"ERDFILEV2.00\n2, {count}, -1, 1, 5, 0.025, -1,\nUNITSNAMmm\nXUNITS  m\n"
                 "END\n1 2\n3 4\n")
    assert "NSAMP=" in _error(lambda: read_erd(p))


def test_distance_column_overflow_and_tiny_interval_are_refused(tmp_path) -> None:
    p = tmp_path / "d.csv"
    p.write_text("distance,y\n-1e308,1\n1e308,2\n")
    assert "out of range" in _error(lambda: read_text(p))
    p.write_text("distance,y\n0,1\n5e-324,2\n")
    assert "sample interval" in _error(lambda: read_text(p))


# -------------------------------------------------------------- non-regular files


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs POSIX FIFOs")
def test_fifo_is_refused_by_name_without_blocking(tmp_path) -> None:
    fifo = tmp_path / "pipe.erd"
    os.mkfifo(fifo)
    old = signal.signal(signal.SIGALRM, lambda *a: pytest.fail("the reader blocked"))
    signal.alarm(10)
    try:
        for reader in (read_erd, read_text, read_profile):
            msg = _error(lambda r=reader: r(fifo), InputError)
            assert str(fifo) in msg
            if reader is not read_profile:
                assert "FIFO" in msg
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_device_and_directory_are_refused_by_name(tmp_path) -> None:
    assert "character device" in _error(lambda: read_erd("/dev/zero"), InputError)
    assert "character device" in _error(lambda: read_text("/dev/zero"), InputError)
    msg = _error(lambda: read_text(tmp_path), InputError)
    assert str(tmp_path) in msg and "directory" in msg
    msg = _error(lambda: read_erd(tmp_path / "missing.erd"), InputError)
    assert "missing.erd" in msg


# ----------------------------------------------------------- pathological lines


@pytest.mark.parametrize("line", [b"0" * 6_000_000, b"0 " * 3_000_000, b"\0" * 6_000_000])
def test_six_megabyte_line_is_refused_fast_with_bounded_memory(tmp_path, line) -> None:
    p = _erd(tmp_path, "")
    p.write_bytes(p.read_bytes() + b"1 2\n" + line + b"\n")
    msg = _error(lambda: read_erd(p), seconds=10.0, peak_mb=64.0)
    assert f"{p}, line 8" in msg


@pytest.mark.parametrize("line", [b"0," * 3_000_000, b"0" * 6_000_000])
def test_six_megabyte_csv_line_is_refused_fast_with_bounded_memory(tmp_path, line) -> None:
    p = tmp_path / "z.csv"
    p.write_bytes(b"distance,y\n0,1\n" + line + b"\n1,2\n")
    msg = _error(lambda: read_text(p), seconds=10.0, peak_mb=64.0)
    assert f"{p}, line 3" in msg


def test_huge_first_line_is_refused_as_a_header(tmp_path) -> None:
    p = tmp_path / "h.csv"
    p.write_bytes(b"0," * 3_000_000 + b"\n")
    msg = _error(lambda: read_text(p), seconds=10.0, peak_mb=64.0)
    assert f"{p}, line 1" in msg and "columns" in msg


@pytest.mark.parametrize("suffix", [".erd", ".csv"])
def test_huge_sparse_file_is_refused_without_reading_it_whole(tmp_path, suffix) -> None:
    # a valid file followed by 20 GB of zero bytes (a hole: no disk space is used)
    if suffix == ".erd":
        p = _erd(tmp_path, "1 2\n3 4\n")
    else:
        p = tmp_path / "s.csv"
        p.write_text("distance,y\n0,1\n1,2\n")
    with open(p, "r+b") as fh:
        fh.truncate(20 * 2**30)
    if p.stat().st_blocks * 512 > 2**30:  # pragma: no cover - no sparse files here
        pytest.skip("the file system does not keep sparse files")
    reader = read_erd if suffix == ".erd" else read_text
    msg = _error(lambda: reader(p), seconds=10.0, peak_mb=64.0)
    assert str(p) in msg and "line" in msg


# ----------------------------------------------------------------- streaming


def test_streaming_reads_chunks_and_counts_lines_across_them(tmp_path, monkeypatch) -> None:
    prof = _profile(5000)
    write_erd(prof, tmp_path / "a.erd", digits=6)
    whole = read_erd(tmp_path / "a.erd")
    monkeypatch.setattr(text_module, "STREAM_BYTES", 4096)
    chunked = read_erd(tmp_path / "a.erd")
    np.testing.assert_array_equal(chunked.elevation, whole.elevation)
    lines = (tmp_path / "a.erd").read_text().splitlines(keepends=True)
    lines[4321] = "1.0 nAn\n"
    (tmp_path / "b.erd").write_text("".join(lines))
    msg = _error(lambda: read_erd(tmp_path / "b.erd"))
    assert "line 4322: non-numeric value 'nAn'" in msg


def test_memory_is_the_values_plus_one_chunk(tmp_path, monkeypatch) -> None:
    """Peak memory of a read: the values (twice, while the chunks are joined) + one chunk."""
    n = 400_000
    prof = _profile(n)
    write_erd(prof, tmp_path / "big.erd", digits=6)
    size = (tmp_path / "big.erd").stat().st_size
    monkeypatch.setattr(text_module, "STREAM_BYTES", 1 << 20)
    tracemalloc.start()
    got = read_erd(tmp_path / "big.erd")
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    values = got.elevation.nbytes
    # 2 x values (parts + the joined array) + a 1 MiB chunk + 4 MiB for the rest
    assert peak < 2 * values + (5 << 20), (peak, values, size)
    assert peak < 4 * size  # far below a copy of the file plus pandas' buffers


def _legacy_csv(profile: Profile, path) -> None:
    """A CSV in the earlier layout: metadata in ``#`` comment lines, no sidecar (still read)."""
    from jointride.io.sidecar import sidecar_path

    write_csv(profile, path)
    side = Path(sidecar_path(path))
    doc = json.loads(side.read_text())
    side.unlink()
    body = Path(path).read_text()
    Path(path).write_text("# jointride profile\n# jointride: " + json.dumps(doc["jointride"])
                          + "\n# metadata: " + json.dumps(doc["metadata"]) + "\n" + body)


# ------------------------------------------------------------------ line numbers


def test_bad_token_is_reported_at_its_own_line(tmp_path) -> None:
    write_csv(_profile(600), tmp_path / "a.csv")
    lines = (tmp_path / "a.csv").read_text().splitlines(keepends=True)
    cells = lines[499].split(",")
    cells[1] = "nAn"
    lines[499] = ",".join(cells)
    (tmp_path / "b.csv").write_text("".join(lines))
    msg = _error(lambda: read_text(tmp_path / "b.csv"))
    assert msg.startswith(f"{tmp_path / 'b.csv'}, line 500: non-numeric value 'nAn'")


@pytest.mark.parametrize("token", ["1_0", "0x10", "infinity", "+nan", "1e"])
def test_tokens_float_accepts_but_the_format_does_not_are_named(tmp_path, token) -> None:
    p = _erd(tmp_path, f"1 2\n3 {token}\n")
    msg = _error(lambda: read_erd(p))
    assert f"{p}, line 8" in msg and ("non-numeric" in msg or "infinite" in msg)


# ---------------------------------------------------------------- truncation


def test_erd_last_value_cut_mid_number_is_refused(tmp_path) -> None:
    p = _erd(tmp_path, "-1.016 -2.031\n-1.016 -1.", nsamp=2)
    msg = _error(lambda: read_erd(p))
    assert f"{p}, line 8" in msg and "truncated" in msg


def test_csv_cut_mid_number_is_refused(tmp_path) -> None:
    prof = Profile(np.zeros((2001, 1)), 0.25, ["y"])  # 500 m
    write_csv(prof, tmp_path / "a.csv")
    raw = (tmp_path / "a.csv").read_bytes()
    cut = raw.rindex(b"380.75") + 5  # inside the distance 380.95 -> "380.9"
    (tmp_path / "cut.csv").write_bytes(raw[:cut])
    msg = _error(lambda: read_text(tmp_path / "cut.csv"))
    assert "truncated" in msg and "line" in msg


def test_csv_cut_at_a_line_end_is_refused_by_its_sample_count(tmp_path) -> None:
    write_csv(_profile(2001), tmp_path / "s.csv")  # the sidecar gives the count
    raw = (tmp_path / "s.csv").read_bytes()
    (tmp_path / "s.csv").write_bytes(raw[:raw.index(b"\n", len(raw) // 2) + 1])
    msg = _error(lambda: read_text(tmp_path / "s.csv"))
    assert "truncated data" in msg and "sidecar" in msg and "n_samples=2001" in msg
    _legacy_csv(_profile(2001), tmp_path / "a.csv")  # the '# jointride:' line gives it
    raw = (tmp_path / "a.csv").read_bytes()
    cut = raw.index(b"\n", len(raw) // 2) + 1
    (tmp_path / "cut.csv").write_bytes(raw[:cut])
    msg = _error(lambda: read_text(tmp_path / "cut.csv"))
    assert "truncated data" in msg and "n_samples=2001" in msg


def test_last_line_without_line_end_is_refused(tmp_path) -> None:
    p = tmp_path / "t.txt"
    p.write_text("distance y\n0 1\n1 2\n2 3")
    msg = _error(lambda: read_text(p))
    assert f"{p}, line 4" in msg and "truncated" in msg and "line end" in msg
    p.write_text("distance y\n0 1\n1 2\n2 3\n\n  \n")  # trailing blank lines are fine
    assert read_text(p).n_samples == 3
    p.write_text("distance y\r\n0 1\r\n1 2\r\n2 3\r")  # a CRLF file cut before its LF
    assert "truncated" in _error(lambda: read_text(p))


def test_lone_cr_line_ends_are_refused_with_a_hint(tmp_path) -> None:
    p = _erd(tmp_path)
    p.write_bytes(p.read_bytes().replace(b"\n", b"\r"))
    assert "lone carriage returns" in _error(lambda: read_erd(p))
    q = tmp_path / "mac.csv"
    q.write_bytes(b"distance,y\r0,1\r1,2\r")
    assert "lone carriage returns" in _error(lambda: read_text(q))


def test_erd_row_count_short_of_header(tmp_path) -> None:
    p = _erd(tmp_path, "1 2\n3 4\n", nsamp=3)
    assert "truncated data" in _error(lambda: read_erd(p))


# -------------------------------------------------------------------- BOM


@pytest.mark.parametrize("header", [True, False])
def test_utf8_bom_is_stripped(tmp_path, header) -> None:
    p = tmp_path / "excel.csv"
    body = "0,1.5\n0.25,2.5\n0.5,3.5\n"
    text = ("distance,left\n" if header else "") + body
    p.write_bytes(b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode())
    prof = read_text(p) if header else read_text(p, distance_column=0)
    assert prof.n_samples == 3  # the first sample is not lost
    assert prof.elevation[:, 0].tolist() == [1.5, 2.5, 3.5]
    if header:
        assert prof.channels == ["left"]


def test_utf8_bom_in_erd_and_utf16_refused(tmp_path) -> None:
    p = _erd(tmp_path)
    p.write_bytes(b"\xef\xbb\xbf" + p.read_bytes())
    assert read_erd(p).elevation.tolist() == [[1e-3, 2e-3], [3e-3, 4e-3]]
    q = tmp_path / "u16.csv"
    q.write_bytes("distance,y\n0,1\n1,2\n".encode("utf-16"))
    assert "UTF-16" in _error(lambda: read_text(q))


# --------------------------------------------------------------- duplicate names


def test_duplicate_channels_in_jointride_line_are_named(tmp_path) -> None:
    _legacy_csv(_profile(50), tmp_path / "a.csv")
    text = (tmp_path / "a.csv").read_text().replace('"channels": ["L", "R"]',
                                                    '"channels": ["L", "L"]')
    (tmp_path / "b.csv").write_text(text)
    msg = _error(lambda: read_text(tmp_path / "b.csv"))
    assert f"{tmp_path / 'b.csv'}, line 2" in msg and "duplicate" in msg and "'L'" in msg


def test_duplicate_header_names_are_named(tmp_path) -> None:
    p = tmp_path / "d.csv"
    p.write_text("distance,lwp,rwp,lwp\n0,1,2,3\n1,1,2,3\n")
    msg = _error(lambda: read_text(p))
    assert f"{p}, line 1" in msg and "'lwp'" in msg and "'rwp'" not in msg


def test_profile_refuses_duplicate_channels() -> None:
    with pytest.raises(InputError, match="duplicate"):
        Profile(np.zeros((3, 2)), 0.25, ["a", "a"])


# ------------------------------------------------------------ '# jointride:' line


@pytest.mark.parametrize(
    "field, value",
    [("start_m", "NaN"), ("start_m", "Infinity"), ("start_m", '"x"'), ("spacing_m", "1e400"),
     ("elevation_unit", '"parsec"'), ("elevation_unit", "5"), ("n_samples", '"3"'),
     ("n_samples", "-1"), ("channels", '"L"')],
)
def test_bad_jointride_fields_are_format_errors(tmp_path, field, value) -> None:
    _legacy_csv(_profile(50), tmp_path / "a.csv")
    lines = (tmp_path / "a.csv").read_text().splitlines(keepends=True)
    own = json.loads(lines[1][len("# jointride: "):])
    own[field] = "__X__"
    lines[1] = "# jointride: " + json.dumps(own).replace('"__X__"', value) + "\n"
    (tmp_path / "b.csv").write_text("".join(lines))
    msg = _error(lambda: read_text(tmp_path / "b.csv"))
    assert f"{tmp_path / 'b.csv'}, line 2" in msg and field in msg


def test_deeply_nested_metadata_json_is_a_format_error(tmp_path) -> None:
    p = tmp_path / "n.csv"
    p.write_text("# metadata: " + "[" * 100_000 + "\ndistance,y\n0,1\n1,2\n")
    assert "JSON" in _error(lambda: read_text(p))


# --------------------------------------------------------------- Profile API


def test_profile_honours_a_mask_and_refuses_booleans() -> None:
    y = np.ma.masked_array([1.0, 2.0, 3.0], mask=[False, True, False])
    assert np.isnan(Profile(y, 0.25, ["y"]).elevation[1, 0])
    for bad in (True, np.bool_(True), "0.25", None):
        with pytest.raises(InputError, match="spacing"):
            Profile(np.zeros(3), bad, ["y"])  # type: ignore[arg-type]
    with pytest.raises(InputError, match="start"):
        Profile(np.zeros(3), 0.25, ["y"], start=float("nan"))
    with pytest.raises(InputError, match="inf"):
        Profile(np.array([0.0, np.inf]), 0.25, ["y"])


def test_error_messages_name_the_file_for_bad_arguments(tmp_path) -> None:
    p = tmp_path / "a.csv"
    p.write_text("distance,y\n0,1\n1,2\n")
    q = tmp_path / "b.txt"
    q.write_text("1\n2\n3\n")
    for bad in (True, "0.25", float("nan"), 1e-300):
        _error(lambda b=bad: read_text(q, spacing=b), InputError)
    assert str(p) in _error(lambda: read_text(p, columns=["nope"]), InputError)
    assert str(p) in _error(lambda: read_text(p, distance_column=7), InputError)


if sys.platform == "win32":  # pragma: no cover
    pytestmark = pytest.mark.skip(reason="POSIX file kinds")


def test_value_overflowing_in_metres_is_refused_at_its_line(tmp_path) -> None:
    # 1e306 km is 1e309 m: beyond float64 only after the unit conversion
    p = _erd(tmp_path, "1 2\n3 1e306\n")
    p.write_text(p.read_text().replace("UNITSNAMmm", "UNITSNAMkm"))
    msg = _error(lambda: read_erd(p))
    assert f"{p}, line 8" in msg and "column 2" in msg and "out of range" in msg


def test_text_value_overflowing_in_metres_is_refused(tmp_path) -> None:
    p = tmp_path / "km.csv"
    p.write_text("distance,y\n0,1\n1,1e306\n")
    msg = _error(lambda: read_text(p, elevation_unit="km"))
    assert f"{p}, line 3" in msg and "out of range" in msg
    q = tmp_path / "dkm.csv"
    q.write_text("distance,y\n0,1\n1e306,1\n")
    msg = _error(lambda: read_text(q, distance_unit="km"))
    assert f"{q}, line 3" in msg and "out of range" in msg


def test_read_profile_names_the_kind_of_a_path_that_is_not_a_file(tmp_path) -> None:
    """The API as the batch: a FIFO (which would block), a device, a directory, by kind."""
    import os

    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    cases = {str(fifo): "FIFO", "/dev/zero": "character device", str(tmp_path): "directory",
             str(tmp_path / "none.erd"): "no such file"}
    for path, kind in cases.items():
        msg = _error(lambda p=path: read_profile(p), InputError)
        assert path in msg and kind in msg
