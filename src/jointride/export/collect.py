"""The records and plots of a many-file run, gathered for one workbook (``--xlsx``).

The command line and the web app both collect a run's ``--json`` records and its
plots here and write them with :func:`jointride.export.xlsx.write_workbook`.
"""

from __future__ import annotations

from typing import Any

#: Files of a run whose plots are embedded in the workbook (each adds ~3 PNGs); beyond
#: this many input files the workbook holds the tables only (--plot DIR writes them all).
XLSX_PLOT_FILES = 20



class WorkbookCollector:
    """The records and plots of a many-file run, gathered for one workbook.

    Parameters
    ----------
    command : {"iri", "faults"}
        Selects the table builder (:func:`jointride.export.xlsx.iri_tables` ...).
    units : {"si", "us"}
        ``--units`` of the run (the records are in it).
    """

    def __init__(self, command: str, units: str) -> None:
        self.command = command
        self.units = units
        self.records: list[dict[str, Any]] = []
        self.images: list[tuple[str, bytes]] = []
        self._plotted = 0

    def add(self, path: str, record: dict[str, Any] | None, pngs: dict[str, bytes]) -> None:
        """Keep one file's JSON record and its plots (PNG data by name).

        Parameters
        ----------
        path : str
            The input file.
        record : dict or None
            Its JSON record (as ``--json`` prints it).
        pngs : dict of str to bytes
            Plots by name.

        Returns
        -------
        None
        """
        if record is not None:
            from ..units import json_ready

            self.records.append(json_ready(record))
        if pngs and self._plotted < XLSX_PLOT_FILES:  # bounded, also with --plot DIR
            self._plotted += 1
            self.images += [(f"{path}: {name}", data) for name, data in pngs.items()]

    def write(self, target: str, batch: dict[str, Any]) -> None:
        """Write the workbook of everything collected (atomically).

        Parameters
        ----------
        target : str
            The ``.xlsx`` file.
        batch : dict
            :meth:`jointride.batch.BatchResult.to_dict` of the run (summary sheet).

        Returns
        -------
        None
        """
        from ..export.xlsx import faults_tables, iri_tables, summary_rows, write_workbook

        build = iri_tables if self.command == "iri" else faults_tables
        extra = []
        if batch.get("n_files", 0) > XLSX_PLOT_FILES:
            extra.append(("plots", f"embedded for at most {XLSX_PLOT_FILES} input files "
                          "(all of them as PNG files: --plot DIR)", ""))
        write_workbook(target, build(self.records), system=self.units,
                       summary=summary_rows(self.command, self.units, batch, extra),
                       images=self.images)



__all__ = ["XLSX_PLOT_FILES", "WorkbookCollector"]
