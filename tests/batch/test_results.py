"""The exit codes and results of a batch (jointride.batch.results)."""

from __future__ import annotations

from jointride import batch


def test_exit_code_output_failure_wins() -> None:
    res = batch.BatchResult()
    res.add(batch.FileResult("a", False, error="bad", error_type="FormatError"))
    assert res.exit_code == batch.EXIT_INPUT
    res.add_output_failure("out.csv", OSError(28, "No space left on device", "out.csv"))
    assert res.exit_code == batch.EXIT_OUTPUT
    assert res.to_dict()["output_failures"][0]["error"] == "No space left on device: out.csv"
