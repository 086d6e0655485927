import csv
import sys
from pathlib import Path


REPO = Path(__file__).resolve().parents[2]
CASE = REPO / "cases" / "drop_rig.toml"
STUDIES = REPO / "cases" / "studies"
FLEXLAND = [sys.executable, "-m", "flexland.cli"]


def read_rows(path, drop=("wall_time_s",)):
    """summary.csv rows without the columns that legitimately differ run to run."""
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    return [{k: v for k, v in r.items() if k not in drop} for r in rows]


