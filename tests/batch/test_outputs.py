"""Whole output files of a batch (jointride.batch.outputs): atomic, no temporary left."""

from __future__ import annotations

import json
import os

import numpy as np
import pandas as pd
import pytest

from jointride import batch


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
