"""Run every benchmark module, write DIR/benchmarks.json and DIR/benchmarks.md."""
from __future__ import annotations

import argparse
import importlib
import inspect
import json
import os
import platform
import sys
import time
import traceback
from importlib import metadata
from pathlib import Path

PACKAGES = ("flexland", "exudyn", "numpy", "scipy", "gmsh", "meshio", "scikit-fem", "matplotlib",
            "dask", "distributed", "xarray", "pypardiso")


def machine_info() -> dict:
    return {"platform": platform.platform(), "python": platform.python_version(),
            "cpu_count": os.cpu_count(), "processor": platform.processor() or platform.machine(),
            "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


def versions() -> dict:
    out = {}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    return out


def limit_violation(fig: dict) -> str | None:
    lim = fig.get("limit")
    if fig.get("kind") != "accuracy" or not lim:
        return None
    v = fig.get("value")
    if v is None:
        return None if fig.get("skipped") else f"{fig['name']}: no value"
    if "max" in lim and not v <= lim["max"]:
        return f"{fig['name']} = {v:g} > {lim['max']:g}"
    if "min" in lim and not v >= lim["min"]:
        return f"{fig['name']} = {v:g} < {lim['min']:g}"
    return None


def discover(only: list[str] | None):
    here = Path(__file__).parent
    names = sorted(p.stem for p in here.glob("bench_*.py"))
    return [n for n in names if not only or any(o in n for o in only)]


def to_markdown(doc: dict) -> str:
    lines = [f"# flexland benchmarks ({'smoke' if doc['smoke'] else 'full'} run, "
             f"{doc['machine']['date_utc']})", "",
             f"Machine: {doc['machine']['platform']}, {doc['machine']['cpu_count']} cores; "
             f"python {doc['machine']['python']}", "",
             "| benchmark | figure | value | unit | target | definition |",
             "|---|---|---|---|---|---|"]
    for f in doc["figures"]:
        v = f.get("value")
        vs = "skipped" if v is None else (f"{v:.4g}" if isinstance(v, (int, float)) else str(v))
        lines.append(f"| {f.get('benchmark', '')} | {f['name']} | {vs} | {f.get('unit', '')} | "
                     f"{f.get('target') or ''} | {f.get('definition', '')} |")
    if doc["failures"]:
        lines += ["", "## Failures", ""] + [f"- {x}" for x in doc["failures"]]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks")
    ap.add_argument("--smoke", action="store_true", help="short mode (CI): every benchmark runs")
    ap.add_argument("--out", required=True)
    ap.add_argument("--only", action="append", help="substring of benchmark module names")
    ap.add_argument("--smoke-for", action="append", default=[],
                    help="in a full run, run benchmarks matching this substring in smoke mode")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    doc = {"machine": machine_info(), "versions": versions(), "smoke": args.smoke,
           "figures": [], "failures": [], "durations_s": {}}
    for name in discover(args.only):
        t0 = time.perf_counter()
        print(f"[benchmarks] {name} ...", file=sys.stderr, flush=True)
        try:
            module = importlib.import_module(f"benchmarks.{name}")
            kwargs = {"out_dir": out} if "out_dir" in inspect.signature(module.run).parameters else {}
            smoke = args.smoke or any(s in name for s in args.smoke_for)
            figures = module.run(smoke, **kwargs)
            if smoke and not args.smoke:
                for f in figures:
                    f["mode"] = "smoke"
        except Exception as exc:  # a broken benchmark is a failure of the suite, not a crash
            doc["failures"].append(f"{name}: {type(exc).__name__}: {exc}")
            traceback.print_exc()
            figures = []
        for f in figures:
            f.setdefault("benchmark", name)
            bad = limit_violation(f)
            if bad:
                doc["failures"].append(bad)
        doc["figures"].extend(figures)
        doc["durations_s"][name] = round(time.perf_counter() - t0, 2)
        print(f"[benchmarks] {name}: {len(figures)} figures in {doc['durations_s'][name]} s",
              file=sys.stderr, flush=True)
    (out / "benchmarks.json").write_text(json.dumps(doc, indent=2, default=str))
    (out / "benchmarks.md").write_text(to_markdown(doc))
    for f in doc["failures"]:
        print(f"[benchmarks] FAILED: {f}", file=sys.stderr)
    return 1 if doc["failures"] else 0


if __name__ == "__main__":
    raise SystemExit(main())
