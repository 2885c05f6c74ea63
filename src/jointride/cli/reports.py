"""The ``--xlsx FILE`` and ``--pdf FILE|DIR`` options: ``iri``, ``faults``, ``compare``, ``sweep``.

The library side is :mod:`jointride.export` (the collector of a many-file run's
workbook: :mod:`jointride.export.collect`); this module holds the options and the
check of their paths (before anything runs: a bad path is exit 2).
Failures to write go through the command's output-failure path (exit 3,
results still printed).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import click


def _xlsx_path(ctx: Any, param: Any, value: Any) -> Any:
    if value is None:
        return None
    directory = os.path.dirname(os.path.abspath(value))
    if not os.path.isdir(directory):
        raise click.BadParameter(f"{value!r}: directory {directory!r} does not exist",
                                 ctx=ctx, param=param)
    if not value.lower().endswith(".xlsx"):
        raise click.BadParameter(f"{value!r}: expected a .xlsx file", ctx=ctx, param=param)
    return value


def _pdf_path(ctx: Any, param: Any, value: Any) -> Any:
    if value is None:
        return None
    if value.lower().endswith(".pdf") and not os.path.isdir(value):
        directory = os.path.dirname(os.path.abspath(value))
        if not os.path.isdir(directory):
            raise click.BadParameter(f"{value!r}: directory {directory!r} does not exist",
                                     ctx=ctx, param=param)
    return value


def report_options(one_pdf: bool = False) -> Any:
    """The ``--xlsx`` and ``--pdf`` options of a command.

    Parameters
    ----------
    one_pdf : bool
        The command makes one report (``compare``, ``sweep``): ``--pdf`` is a file.
        Otherwise ``--pdf`` is a directory (one PDF per input file), or a ``.pdf``
        file when there is a single input file.

    Returns
    -------
    callable
        Decorator adding the two options (keywords ``xlsx`` and ``pdf``).
    """
    pdf_help = ("Write a PDF report to this .pdf file." if one_pdf else
                "Write a PDF report per profile: DIR/<name>.pdf, one per input file (a "
                ".pdf file name is accepted with one input file).")

    def decorate(func: Any) -> Any:
        func = click.option("--pdf", "pdf", type=click.Path(), default=None,
                            metavar="FILE" if one_pdf else "DIR|FILE", callback=_pdf_path,
                            help=pdf_help)(func)
        func = click.option("--xlsx", "xlsx", type=click.Path(dir_okay=False), default=None,
                            metavar="FILE", callback=_xlsx_path,
                            help="Write an Excel workbook: a summary sheet, one sheet per "
                            "table (units in the headers), the plots.")(func)
        return func

    return decorate


def pdf_single_file(pdf: str | None) -> None:
    """Check ``--pdf`` of a one-report command (compare, sweep): a ``.pdf`` file.

    Parameters
    ----------
    pdf : str or None
        The option's value.

    Returns
    -------
    None
    """
    if pdf is not None and not pdf.lower().endswith(".pdf"):
        raise click.BadParameter(f"{pdf!r}: expected a .pdf file", param_hint="--pdf")


def pdf_target(pdf: str | None, n_files: int) -> tuple[str, str] | None:
    """Where ``--pdf`` writes: ``("file", path)`` or ``("dir", path)``; checked before running.

    Parameters
    ----------
    pdf : str or None
        The option's value.
    n_files : int
        Input files of the run.

    Returns
    -------
    (str, str) or None
        None without ``--pdf``.
    """
    if pdf is None:
        return None
    if pdf.lower().endswith(".pdf") and not os.path.isdir(pdf):
        if n_files > 1:
            raise click.BadParameter(f"{pdf!r}: {n_files} input files make one PDF each; "
                                     "give a directory", param_hint="--pdf")
        return "file", pdf
    if os.path.exists(pdf) and not os.path.isdir(pdf):
        raise click.BadParameter(f"{pdf!r}: exists and is not a directory",
                                 param_hint="--pdf")
    return "dir", pdf


def pdf_file(target: tuple[str, str], stem: str) -> str:
    """The PDF file of one profile: the ``--pdf`` file, or ``DIR/<stem>.pdf``.

    Parameters
    ----------
    target : (str, str)
        From :func:`pdf_target`.
    stem : str
        The input file's unique stem.

    Returns
    -------
    str
        The path to write.
    """
    kind, path = target
    return path if kind == "file" else str(Path(path) / f"{stem}.pdf")


def write_compare_reports(results: list[Any], units: str, xlsx: str | None,
                          pdf: str | None) -> list[str]:
    """Write the workbook and the PDF of ``jointride compare``; the outputs not written.

    Parameters
    ----------
    results : list of CompareResult
        One per channel (:func:`jointride.profiles.compare.compare_runs`).
    units : {"si", "us"}
        ``--units``.
    xlsx, pdf : str or None
        The ``--xlsx`` and ``--pdf`` files.

    Returns
    -------
    list of str
        One line per output that could not be written (exit 3).
    """
    from ..export.pdf import compare_pdf
    from ..export.xlsx import compare_tables, summary_rows, write_workbook
    from ..plotting.measured import png_bytes
    from ..units import json_ready

    def workbook(path: str) -> None:
        from ..plotting.measured import new_axes
        from ..plotting.runs import plot_correlation, plot_filtered

        images = []
        for res in results:
            for what, plot in (("correlation", plot_correlation),
                               ("filtered", plot_filtered)):
                ax = new_axes()
                plot(res, ax=ax, units=units)
                images.append((f"channel {res.channel}: {what}", png_bytes(ax.figure)))
        doc = json_ready({"channels": [r.to_dict(units=units) for r in results]})
        write_workbook(path, compare_tables(doc), system=units,
                       summary=summary_rows("compare", units), images=images)

    return _write_reports(xlsx, workbook, pdf, lambda: compare_pdf(results, units=units))


def _write_reports(xlsx: str | None, workbook: Any, pdf: str | None, pdf_bytes: Any) -> list[str]:
    """Run ``workbook(xlsx)`` and write ``pdf_bytes()`` to ``pdf`` (atomically), each only
    when asked; one line per output that could not be written (exit 3)."""
    from ..atomic import atomic_write_bytes
    from ..batch.results import _type_name
    from ..errors import InputError

    errors = []
    for path, write in ((xlsx, workbook),
                        (pdf, lambda p: atomic_write_bytes(p, pdf_bytes()))):
        if path is None:
            continue
        try:
            write(path)
        except (OSError, InputError) as exc:
            errors.append(f"{path}: {_type_name(exc)}: {exc}")
    return errors


def write_sweep_reports(shown: Any, figure: Any, units: str, xlsx: str | None,
                        pdf: str | None) -> list[str]:
    """Write the workbook and the PDF of ``jointride sweep``; the outputs not written.

    Parameters
    ----------
    shown : DataFrame
        The sweep table in ``units`` (as ``--json`` prints it).
    figure : matplotlib Figure
        :func:`jointride.plotting.joints.sweep_figure` of it.
    units : {"si", "us"}
        ``--units``.
    xlsx, pdf : str or None
        The ``--xlsx`` and ``--pdf`` files.

    Returns
    -------
    list of str
        One line per output that could not be written (exit 3).
    """
    from ..export.pdf import sweep_pdf
    from ..export.xlsx import summary_rows, sweep_tables, write_workbook
    from ..plotting.measured import png_bytes
    from ..units import json_ready

    rows = json_ready(shown.to_dict(orient="records"))
    return _write_reports(
        xlsx,
        lambda path: write_workbook(path, sweep_tables({"rows": rows}), system=units,
                                    summary=summary_rows("sweep", units),
                                    images=[("sweep", png_bytes(figure))]),
        pdf,
        lambda: sweep_pdf(figure, rows, units=units, title=f"Sweep of {shown.columns[0]}"))


def exit_on_output_errors(errors: list[str]) -> None:
    """Report the outputs not written on stderr and exit 3 (after the results were printed).

    Parameters
    ----------
    errors : list of str
        From :func:`write_compare_reports` / :func:`write_sweep_reports`.

    Returns
    -------
    None
    """
    from ..batch import EXIT_OUTPUT

    for line in errors:
        click.echo(f"jointride: output not written: {line}", err=True)
    if errors:
        raise SystemExit(EXIT_OUTPUT)


__all__ = ["exit_on_output_errors", "pdf_file",
           "pdf_single_file", "pdf_target", "report_options", "write_compare_reports",
           "write_sweep_reports"]
