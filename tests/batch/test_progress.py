"""The progress of a batch on stderr (jointride.batch.progress)."""

from __future__ import annotations

from jointride import batch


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
