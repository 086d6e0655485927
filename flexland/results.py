"""Result: named time channels with units, saved as CSV + JSON summary."""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class Result:
    time_s: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    meta: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.channels[name]

    def save_csv(self, path: str | Path) -> None:
        names = list(self.channels)
        data = np.column_stack([self.time_s] + [self.channels[n] for n in names])
        header = ",".join(["time"] + names)
        tmp = Path(str(path) + ".partial")
        np.savetxt(tmp, data, delimiter=",", header=header, comments="", fmt="%.9g")
        tmp.replace(path)  # never leave a half-written result under the final name

    @classmethod
    def load_csv(cls, path: str | Path, units: dict[str, str] | None = None) -> "Result":
        with open(path) as fh:
            header = fh.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        chans = {n: data[:, i + 1] for i, n in enumerate(header[1:])}
        return cls(data[:, 0], chans, dict(units or {}))


def write_json(path: str | Path, obj) -> None:
    tmp = Path(str(path) + ".partial")
    tmp.write_text(json.dumps(obj, indent=2, default=_jsonable))
    tmp.replace(path)


def _jsonable(x):
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"not JSON serialisable: {type(x)}")
