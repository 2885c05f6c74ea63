"""Benchmark: time and size of the reports (workbook, PDF) against profile length.

For each length a two-channel unjointed profile at 25 mm (synthetic, 2 m/km) is built;
:func:`jointride.profiles.reports.roughness_report` runs once (not timed), then:

* ``pdf``: :func:`jointride.export.pdf.iri_pdf` of the report (US units: one page per
  mile), bytes and pages;
* ``xlsx``: :func:`jointride.export.xlsx.write_workbook` of its tables
  (:func:`jointride.export.xlsx.iri_tables` of the JSON record) with the three plots
  ``jointride iri --plot`` draws, embedded.

It prints seconds, output size and (PDF) pages per length, and the report's own time
for scale.

Usage::

    .venv/bin/python benchmarks/bench_reports.py [--miles 1,4,10,20] [--json]

Timings depend on the machine's load: re-run on a quiet machine before quoting.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

import numpy as np
from machine import describe  # noqa: E402  (benchmarks/machine.py)


def _pages(pdf: bytes) -> int:
    import pypdfium2 as pdfium  # the dev extra

    doc = pdfium.PdfDocument(pdf)
    try:
        return len(doc)
    finally:
        doc.close()


def one(miles: float) -> dict[str, float]:
    from jointride.batch import json_ready
    from jointride.cli.profiles import _iri_plots
    from jointride.export.pdf import iri_pdf
    from jointride.export.xlsx import iri_tables, summary_rows, write_workbook
    from jointride.profile import Profile
    from jointride.profiles.reports import roughness_report
    from jointride.profiles.synthetic import synthetic_unjointed_profile
    from jointride.units import MI

    sp = synthetic_unjointed_profile(miles * MI, 0.025, target_iri=2.0, rng=1)
    prof = Profile(np.c_[sp.elevation, np.roll(sp.elevation, 11)], 0.025, ["left", "right"])
    t0 = time.perf_counter()
    rep = roughness_report(prof, segment_length=0.1 * MI, threshold=3.0)
    t_report = time.perf_counter() - t0
    t0 = time.perf_counter()
    pdf = iri_pdf(prof, rep, units="us", threshold=3.0)
    t_pdf = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "r.xlsx")
        t0 = time.perf_counter()
        rec = json_ready(rep.to_dict(units="us"))
        pngs = _iri_plots(prof, rep, "us", 3.0)
        write_workbook(out, iri_tables([rec]), system="us", summary=summary_rows("iri", "us"),
                       images=[(k, v) for k, v in pngs.items()])
        t_xlsx = time.perf_counter() - t0
        size_xlsx = os.path.getsize(out)
    return {"miles": miles, "samples": float(len(sp.elevation)), "report_s": t_report,
            "pdf_s": t_pdf, "pdf_bytes": float(len(pdf)), "pdf_pages": float(_pages(pdf)),
            "xlsx_s": t_xlsx, "xlsx_bytes": float(size_xlsx)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--miles", default="1,4,10,20")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    if not getattr(args, 'json', False):
        print(describe(), flush=True)
    rows = [one(float(m)) for m in args.miles.split(",")]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"{'length [mi]':>11} {'report [s]':>10} {'pdf [s]':>8} {'pdf [kB]':>9} "
          f"{'pages':>6} {'xlsx [s]':>9} {'xlsx [kB]':>10}")
    for r in rows:
        print(f"{r['miles']:>11.0f} {r['report_s']:>10.2f} {r['pdf_s']:>8.2f} "
              f"{r['pdf_bytes'] / 1e3:>9.0f} {r['pdf_pages']:>6.0f} {r['xlsx_s']:>9.2f} "
              f"{r['xlsx_bytes'] / 1e3:>10.0f}")


if __name__ == "__main__":
    main()
