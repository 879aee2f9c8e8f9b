"""What the figure scripts share: the paths, running the release binary headless, reading its CSV output."""
import csv
import subprocess
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

__all__ = ["BIN", "FIG", "ROOT", "plt", "read_csv", "run"]

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / "target" / "release" / "gyrolab"
FIG = ROOT / "docs" / "figures"


def read_csv(path):
    """A CSV file as columns by header name: floats where every value is a number, else the texts (the trim's
    `trimmed` and `reason`)."""
    with open(path) as f:
        rows = list(csv.DictReader(f))

    def column(k):
        try:
            return [float(r[k]) for r in rows]
        except ValueError:
            return [r[k] for r in rows]

    return {k: column(k) for k in rows[0]}


def run(*args):
    """Runs `gyrolab --headless ARGS...` from the repository root."""
    subprocess.run([str(BIN), "--headless", *args], check=True, cwd=ROOT)
