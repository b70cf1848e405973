"""Shared bits of the Python examples: where to write, and matplotlib if any."""

from __future__ import annotations

import csv
import sys
from pathlib import Path
from typing import Dict, Sequence

ROOT = Path(__file__).resolve().parents[2]


def outdir(default: str) -> Path:
    """The output folder: argv[1], else out/python/<default> under the checkout."""
    d = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "python" / default
    d.mkdir(parents=True, exist_ok=True)
    return d


def pyplot():
    """matplotlib.pyplot with a file backend, or None when it is not installed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        return plt
    except ImportError:
        return None


def write_csv(path: Path, columns: Dict[str, Sequence]) -> None:
    """Columns of equal length as a CSV with a header `name[unit]`."""
    names = list(columns)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*(columns[n] for n in names)):
            w.writerow([f"{v:.10g}" if isinstance(v, float) else v for v in row])
    print(f"wrote {path}")
