"""Render the report images of docs/reports.md (run in a folder holding example_jcp.erd)."""
import subprocess
import sys

import numpy as np
import pypdfium2 as pdfium
from PIL import Image

out = sys.argv[1]
run = [sys.executable, "-m", "jointride.cli", "faults", "example_jcp.erd", "--section-length",
       "0.1mi", "-q", "--workers", "1", "--xlsx", "faults.xlsx", "--pdf", "faults.pdf"]
subprocess.run(run, check=True, stdout=subprocess.DEVNULL)
doc = pdfium.PdfDocument("faults.pdf")
doc[0].render(scale=1.4).to_pil().save(f"{out}/report-faults-page1.png")
subprocess.run(["soffice", "--headless", "--convert-to", "pdf", "--outdir", "x", "faults.xlsx"],
               check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
img = pdfium.PdfDocument("x/faults.pdf")[0].render(scale=3.0).to_pil().convert("RGB")
a = np.asarray(img.convert("L")) < 250
rows, cols = np.where(a)
box = (max(cols.min() - 20, 0), max(rows.min() - 20, 0), cols.max() + 20, rows.max() + 20)
img.crop(box).save(f"{out}/report-workbook-results.png")
