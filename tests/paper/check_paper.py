#!/usr/bin/python3
"""Checks that a `make paper` output directory holds every figure and table promised (issue 13):
each figure's section, its PNG (a real image) and its table, and a verdict for each finding.

    /usr/bin/python3 tests/paper/check_paper.py OUT     (exits non-zero, naming what is missing)
"""
import sys
from pathlib import Path

SECTIONS = {
    "Figures 4 and 5": "figure4_5.png",
    "Figure 6": "figure6.png",
    "Figure 13": "figure13.png",
    "Figure 14": "figure14.png",
    "Figure 15": "figure15.png",
    "Figure 17": "figure17.png",
}
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def problems(out: Path):
    report = out / "paper-reproduction.md"
    if not report.is_file():
        return [f"{report} is missing"]
    text = report.read_text()
    found = []
    parts = text.split("\n## ")
    for title, image in SECTIONS.items():
        section = next((p for p in parts if p.startswith(title)), None)
        if section is None:
            found.append(f"no section '{title}'")
            continue
        if f"![]({image})" not in section:
            found.append(f"'{title}' does not show {image}")
        png = out / image
        if not png.is_file() or png.stat().st_size < 2000 or png.read_bytes()[:8] != PNG_MAGIC:
            found.append(f"{png} is missing or not a PNG image")
        rows = [line for line in section.splitlines() if line.startswith("| ")]
        if len(rows) < 3:  # a header and at least two rows of figures
            found.append(f"'{title}' has no table")
        if "nan" in " ".join(rows):
            found.append(f"'{title}' has a missing value (nan) in its table")
        if "reproduced.**" not in section.lower():
            found.append(f"'{title}' has no verdict on the paper's finding")
        if title == "Figure 13":
            found += depth_table_gaps(rows)
    return found


def depth_table_gaps(rows):
    """Figure 13's table: every velocity has a depth for each of the three modes, finished or, for a
    point the step floor stopped, or one through the cube or still moving at the end, its lower
    bound ("≥ ... (stopped / perforated / still at ...)")."""
    gaps = []
    for row in rows[2:]:  # after the header and the alignment row
        cells = [cell.strip() for cell in row.strip().strip("|").split("|")]
        for mode, cell in zip(("off", "delete", "SPH"), cells[1:4]):
            if not cell or (cell.startswith("≥") and not any(w in cell for w in ("stopped", "perforated", "still"))):
                gaps.append(f"Figure 13 has no {mode} depth at {cells[0]} m/s")
    return gaps


if __name__ == "__main__":
    missing = problems(Path(sys.argv[1]))
    for line in missing:
        print("check_paper: " + line, file=sys.stderr)
    sys.exit(1 if missing else 0)
