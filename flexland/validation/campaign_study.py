"""The loop every per-system diagnosis study shares (``cases/studies/*_diagnose_campaigns.py``):
the command line, campaign by campaign synthesis and diagnosis with a summary written after
each campaign (an interrupted study keeps its rows), ``--collect`` (rows from diagnoses already
written, no computation) and the effect/null confusion counts.

A study script supplies only what is its own: the campaign table, how a campaign is made from
its truth model, how a diagnosis becomes a row, and what its summary adds.
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path
from typing import Callable


def study_parser(doc: str, smoke: tuple, ci: tuple, ci_note: str = "") -> argparse.ArgumentParser:
    """The options every diagnosis study takes; a script may add its own."""
    ap = argparse.ArgumentParser(description=doc.strip().splitlines()[0])
    ap.add_argument("--out", required=True, help="study folder (campaigns/, diagnosis/, summary JSON)")
    ap.add_argument("--workers", type=int, default=2, help="fit processes per diagnosis")
    ap.add_argument("--smoke", action="store_true", help=f"only {', '.join(smoke)}")
    ap.add_argument("--only", nargs="*", help="campaign names")
    ap.add_argument("--reuse", action="store_true", help="diagnose existing campaign folders")
    ap.add_argument("--make-only", action="store_true", help="write the campaigns, no diagnosis")
    ap.add_argument("--collect", action="store_true", help="only gather the rows of the diagnoses "
                    "already written under OUT/diagnosis (campaigns diagnosed in separate calls)")
    ap.add_argument("--ci", action="store_true", help=f"the CI campaigns {', '.join(ci)}" + ci_note)
    return ap


def chosen_names(ap: argparse.ArgumentParser, args, table: dict, ci_table: dict, smoke: tuple) -> list:
    """The campaigns to run; an unknown ``--only`` name ends the command (exit 2) before any work."""
    known = ci_table if args.ci else table
    names = list(args.only or (ci_table if args.ci else smoke if args.smoke else table))
    unknown = [n for n in names if n not in known]
    if unknown:
        ap.error(f"--only {' '.join(unknown)}: expected campaign names of "
                 f"{'the CI table' if args.ci else 'the study'}: {', '.join(known)}")
    if args.workers < 1:
        ap.error(f"--workers {args.workers}: expected an integer >= 1")
    return names


def run_study(names: list, out: Path, *, make_campaign: Callable[[str, Path], Path],
              diagnose_campaign: Callable[[str, Path, Path], dict],
              row: Callable[[str, dict, Path, float | None], dict],
              write_summary: Callable[[list], dict], reuse: bool = False, collect: bool = False,
              make_only: bool = False) -> list:
    """Make (or reuse) and diagnose each campaign in turn: ``OUT/campaigns/<name>`` and
    ``OUT/diagnosis/<name>``; ``row(name, diagnosis, campaign_dir, synthesis_s)`` (``None``
    seconds for collected rows) and ``write_summary(rows)`` after every campaign."""
    out = Path(out)
    (out / "diagnosis").mkdir(parents=True, exist_ok=True)
    if collect:
        missing = [n for n in names if not (out / "diagnosis" / n / "diagnosis.json").is_file()]
        if missing:  # before any row: no summary from part of the asked campaigns
            print(f"--collect: no diagnosis.json under {out / 'diagnosis'} for {', '.join(missing)}: "
                  "expected diagnosed campaigns (diagnose them first or name the others with --only)",
                  file=sys.stderr)
            raise SystemExit(2)
    rows: list = []
    for name in names:
        t0 = time.perf_counter()
        d, dd = out / "campaigns" / name, out / "diagnosis" / name
        if collect:
            rows.append(row(name, json.loads((dd / "diagnosis.json").read_text()), d, None))
            continue
        if not (reuse and (d / "campaign.toml").is_file()):
            d = make_campaign(name, out)
        t_synth = time.perf_counter() - t0
        if make_only:
            continue
        if dd.exists():
            shutil.rmtree(dd)
        rows.append(row(name, diagnose_campaign(name, d, dd), d, t_synth))
        print(json.dumps(rows[-1]), flush=True)
        write_summary(rows)  # after every campaign: a partial study keeps its rows
    if rows:
        print(json.dumps(write_summary(rows)))
    return rows


def confusion_counts(rows: list) -> dict:
    """Effect campaigns (``hidden`` = the cause the truth has) against null campaigns
    (``hidden`` None): named right, named wrong, missed; false alarms on the nulls."""
    effect = [r for r in rows if r["hidden"]]
    null = [r for r in rows if not r["hidden"]]
    return {"correct": sum(r["named"] == r["hidden"] for r in effect), "n_effect": len(effect),
            "wrong_cause": sum(r["named"] not in (None, r["hidden"]) for r in effect),
            "missed": sum(r["named"] is None for r in effect),
            "false_alarms": sum(r["named"] is not None for r in null), "n_null": len(null)}
