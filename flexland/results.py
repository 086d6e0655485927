"""Result: named time channels with units and meanings; saved as CSV + JSON sidecar.

A channel is a single signal (``accel``) or a member of a *family* declared with a count
(``strut_force[1..4]``, stored as columns ``strut_force_1`` ... ``strut_force_4``). Code
above the engines asks a Result for a family's members (:meth:`Result.family`) and never
builds or parses the suffixes itself: :func:`member_name` is the one place that does.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from flexland.errors import UserInputError

SIDECAR_FORMAT = "flexland.result/1"
ENERGY_ERROR = "energy_error"  # every system's energy-balance channel: total minus initial [J]


def member_name(family: str, index: int) -> str:
    """Column name of member ``index`` (1-based) of ``family``."""
    return f"{family}_{index}"


@dataclass(frozen=True)
class ChannelSpec:
    """A declared channel: SI unit, one-line meaning, and for a family its member count.

    ``free_fall_g``: the channel's value before touchdown in units of gravity (an
    accelerometer in free fall reads -1 g; forces and strokes read 0), used when a record
    is extended to before touchdown. ``peak``: summary.json lists its peak. ``measured``:
    a drop test instruments it (campaign data may hold it). ``display``: (axis label,
    scale from SI) for figures. ``models``: the models that write it (empty: all);
    ``when``: a dotted bool case key that must be true for it to be written."""

    name: str
    unit: str
    meaning: str
    count: int = 0
    free_fall_g: float = 0.0
    peak: bool = False
    measured: bool = False
    display: tuple = ()
    models: tuple = ()  # models that write it (empty: every model)
    when: str = ""  # written only under this case condition (e.g. "sea.enabled"), else always

    def members(self) -> tuple:
        if self.count <= 0:
            return (self.name,)
        return tuple(member_name(self.name, i) for i in range(1, self.count + 1))

    def label(self) -> str:
        return f"{self.name}[1..{self.count}]" if self.count else self.name


@dataclass
class Result:
    time_s: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    meta: dict = field(default_factory=dict)
    specs: dict = field(default_factory=dict)  # member name -> ChannelSpec (when declared)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.channels[name]

    def family(self, name: str) -> list[str]:
        """Channels of family ``name`` present in this result, or ``[name]`` if it is a
        single channel; ``[]`` when neither exists."""
        members = [n for n, s in self.specs.items() if s.name == name and s.count > 0]
        if members:
            return [n for n in members if n in self.channels]
        return [name] if name in self.channels else []

    def meaning(self, name: str) -> str:
        s = self.specs.get(name)
        return s.meaning if s is not None else ""

    # -- files ------------------------------------------------------------------------
    def save_csv(self, path: str | Path) -> None:
        names = list(self.channels)
        data = np.column_stack([self.time_s] + [self.channels[n] for n in names])
        header = ",".join(["time"] + names)
        tmp = Path(str(path) + ".partial")
        np.savetxt(tmp, data, delimiter=",", header=header, comments="", fmt="%.9g")
        tmp.replace(path)  # never leave a half-written result under the final name

    def sidecar(self, case_hash: str = "") -> dict:
        chans = {}
        for n in self.channels:
            s = self.specs.get(n)
            chans[n] = {"unit": self.units.get(n, ""), "meaning": s.meaning if s else "",
                        "family": (s.name if s is not None and s.count > 0 else None)}
        meta = {k: v for k, v in self.meta.items() if k != "dense"}
        return {"format": SIDECAR_FORMAT, "time_unit": "s", "channels": chans,
                "case_sha256": case_hash, "engine": meta}

    def save(self, out_dir: str | Path, case_hash: str = "") -> None:
        """``result.csv`` (column ``time`` then channels) + ``result.json`` (units,
        meanings, families, engine metadata, case hash)."""
        out = Path(out_dir)
        self.save_csv(out / "result.csv")
        write_json(out / "result.json", self.sidecar(case_hash))

    @classmethod
    def load_csv(cls, path: str | Path, units: dict[str, str] | None = None) -> "Result":
        with open(path) as fh:
            header = fh.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        chans = {n: data[:, i + 1] for i, n in enumerate(header[1:])}
        return cls(data[:, 0], chans, dict(units or {}))

    @classmethod
    def load(cls, out_dir: str | Path) -> "Result":
        """A saved result with its units, meanings and families (from ``result.json``)."""
        out = Path(out_dir)
        check_complete(out)
        side = out / "result.json"
        try:
            doc = json.loads(side.read_text())
            chans = doc["channels"]
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise UserInputError(f"{side}: not a flexland result sidecar ({exc})") from None
        res = cls.load_csv(out / "result.csv", {n: c.get("unit", "") for n, c in chans.items()})
        counts: dict = {}
        for c in chans.values():
            if c.get("family"):
                counts[c["family"]] = counts.get(c["family"], 0) + 1
        for n, c in chans.items():
            fam = c.get("family")
            res.specs[n] = ChannelSpec(fam or n, c.get("unit", ""), c.get("meaning", ""),
                                       counts.get(fam, 0) if fam else 0)
        res.meta = dict(doc.get("engine", {}))
        return res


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


def check_output_dir(path: str | Path, what: str = "--out") -> Path:
    """Validate an output folder *before* computing: it must be a directory or creatable, and
    writable. One-line ``UserInputError`` otherwise (an existing file, a path under a file,
    a read-only or special location). Creates the folder."""
    import os

    if not isinstance(path, (str, os.PathLike)) or not str(path).strip():
        raise UserInputError(f"{what} {str(path)!r}: expected a folder path (not empty)")
    out = Path(path)
    for parent in [out, *out.parents]:
        if parent.exists():
            if not parent.is_dir():
                raise UserInputError(f"{what} {str(path)!r}: {parent} is not a directory: "
                                     "expected a folder path")
            break
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserInputError(f"{what} {str(path)!r}: cannot create the folder ({exc.strerror}): "
                             "expected a writable folder path") from None
    probe = out / ".flexland-write-test"
    try:
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise UserInputError(f"{what} {str(path)!r}: not writable ({exc.strerror}): "
                             "expected a writable folder path") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise UserInputError(f"{what} {str(path)!r}: not writable: expected a writable folder path")
    return out


# --------------------------------------------------------------------------- output folders
MANIFEST = "manifest.json"
MANIFEST_FORMAT = "flexland.output/1"
_NOT_LISTED = (MANIFEST, ".lock", ".flexland-write-test")


def read_manifest(folder: str | Path) -> dict | None:
    """The folder's manifest, None when it has none; an unreadable or malformed one reads as
    ``{"status": "damaged"}`` (never trusted as complete)."""
    path = Path(folder) / MANIFEST
    if not path.exists():
        return None
    try:
        doc = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, ValueError, RecursionError):
        return {"status": "damaged"}
    return doc if isinstance(doc, dict) else {"status": "damaged"}


def check_complete(folder: str | Path) -> None:
    """Readers call this before using an output folder: a manifest that is not ``status:
    complete`` (a run killed, failed or still running; a damaged manifest) is one-line bad
    input. Folders without a manifest (written by hand or by older versions) are read."""
    doc = read_manifest(folder)
    if doc is not None and doc.get("status") != "complete":
        raise UserInputError(f"{folder}: holds an incomplete flexland output ({MANIFEST} status "
                             f"{doc.get('status')!r}: the run was killed, failed or is still "
                             "running): rerun the command that writes it")


def energy_warning(energy: dict | None, tolerance: float) -> str | None:
    """The warning for a summary's ``energy`` block whose relative error exceeds the
    system's ``tolerance`` (None when within it or when there is no impact energy)."""
    rel = (energy or {}).get("relative_error")
    if rel is None or not rel > tolerance:
        return None
    ratio = (energy or {}).get("output_step_over_step") or 1.0
    check = ("simulation.step_s" if ratio < 1.5 else
             f"simulation.step_s; the dissipated energy is integrated on the output samples, "
             f"{ratio:.3g} solver steps apart: set simulation.output_step_s = step_s to tell "
             "sampling error from solver error")
    return (f"energy-balance error {100 * rel:.3g} % of the impact energy exceeds the system's "
            f"tolerance {100 * tolerance:.3g} %: do not trust this result before a step-size "
            f"check ({check})")


class OutputFolder:
    """One command's output folder, written so a result cannot be mistaken (issue 17).

    :meth:`begin` (before any work) writes ``manifest.json`` with ``status: running``;
    :meth:`finish` (after the last file) deletes what the previous run of the same command
    listed and this run did not rewrite (``clear``) and writes ``status: complete`` with the files, their sizes
    and any warnings, last. A killed run leaves ``running``; readers refuse it
    (:func:`check_complete`). :meth:`abort` (bad input, nothing computed) puts the folder
    back as it was; :meth:`fail` marks it ``failed``."""

    def __init__(self, path: str | Path, command: str, argv: list, clear: bool = True):
        self.path, self.command, self.argv, self.clear = Path(path), command, list(argv), clear
        self._existed = self.path.exists()
        self._old_text: bytes | None = None
        self._superseded: list[str] = []
        self._before: dict = {}

    def begin(self) -> OutputFolder:
        import os

        check_output_dir(self.path)
        man = self.path / MANIFEST
        if man.exists():
            self._old_text = man.read_bytes()
            old = read_manifest(self.path) or {}
            listed = []  # what the last run wrote, and what a killed run was about to clear
            for key in (("files", "superseded") if old.get("command") == self.command else ()):
                v = old.get(key, [])
                listed += [f for f in (v if isinstance(v, (dict, list)) else [])
                           if isinstance(f, str)]
            self._superseded = sorted(set(listed))
        self._before = {f: _sig(st) for f, st in self._files().items()}
        self._write({"status": "running", "started_utc": _utc(), "pid": os.getpid(),
                     "superseded": self._superseded})
        return self

    def abort(self, reason: str = "bad input") -> None:
        """Bad input: put the folder back as it was, unless files were already written (then
        it is marked ``failed``: never an old ``complete`` over new files)."""
        man = self.path / MANIFEST
        if any(self._before.get(f) != _sig(st) for f, st in self._files().items()):
            self.fail(reason)
            return
        try:
            if self._old_text is not None:
                _atomic_bytes(man, self._old_text)
            else:
                man.unlink(missing_ok=True)
                if not self._existed and not any(self.path.iterdir()):
                    self.path.rmdir()
        except OSError:
            pass

    def fail(self, reason: str, log: str | Path | None = None) -> None:
        try:
            self._write({"status": "failed", "reason": reason, "log": str(log or ""),
                         "finished_utc": _utc(), "superseded": self._superseded})
        except OSError:
            pass

    def finish(self, warnings=()) -> dict:
        files = self._files()
        fresh = {f for f, st in files.items() if self._before.get(f) != _sig(st)}  # new/rewritten
        if self.clear:
            for f in self._superseded:
                if f not in fresh and (self.path / f).is_file():
                    (self.path / f).unlink()
            files = {f: st for f, st in files.items() if f in fresh}  # this run's files
        doc = {"status": "complete", "finished_utc": _utc(),
               "files": {f: st.st_size for f, st in sorted(files.items())},
               "warnings": list(warnings)}
        self._write(doc)
        return doc

    def _files(self) -> dict:
        out = {}
        for p in self.path.rglob("*"):
            rel = p.relative_to(self.path).as_posix()
            if (p.is_file() and rel not in _NOT_LISTED and not p.name.startswith(".")
                    and not p.name.endswith((".partial", ".tmp"))):
                out[rel] = p.stat()
        return out

    def _write(self, doc: dict) -> None:
        head = {"format": MANIFEST_FORMAT, "command": self.command, "argv": self.argv}
        _atomic_bytes(self.path / MANIFEST, json.dumps({**head, **doc}, indent=1).encode())


def _sig(st) -> tuple:
    """What tells a rewritten file from an untouched one (atomic replaces change the inode)."""
    return (st.st_mtime_ns, st.st_size, st.st_ino)


def _atomic_bytes(path: Path, data: bytes) -> None:
    import os

    tmp = path.with_name(f".{path.name}.partial")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def _utc() -> str:
    import time

    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
