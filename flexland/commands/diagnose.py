"""``flexland diagnose CAMPAIGN_DIR --out DIR [--workers N] [--cause ID ...]``."""
from __future__ import annotations

MAX_WORKERS = 256  # local processes; far beyond any core count this tool meets


def add_parser(sub):
    p = sub.add_parser("diagnose", help="name the physical cause of a model/measurement misfit")
    p.add_argument("campaign", help="campaign directory (campaign.toml + CSV files)")
    p.add_argument("--out", required=True, help="output directory (diagnosis.json, report.md)")
    p.add_argument("--workers", type=int, default=2, help="parallel fit processes (default 2)")
    p.add_argument("--cause", action="append", default=None, metavar="ID",
                   help="restrict the candidates to these cause ids (repeatable)")
    p.add_argument("--iso", action="store_true",
                   help="add ISO/TS 18571 ratings of the held-out runs to the report (10 kHz "
                        "resampling and DTW: ~2 s per channel and run, plus a one-off JIT compile)")
    p.add_argument("--no-iso", action="store_true", help="no ISO/TS 18571 ratings (the default)")
    return p


def main(args) -> int:
    from flexland.errors import UserInputError
    from flexland.validation.causes import ALL_IDS
    from flexland.validation.diagnose import diagnose

    for c in args.cause or []:
        if c not in ALL_IDS:
            raise UserInputError(f"--cause {c!r}: expected one of {', '.join(ALL_IDS)}")
    if not 1 <= args.workers <= MAX_WORKERS:
        raise UserInputError(f"--workers {args.workers}: expected an integer in [1, {MAX_WORKERS}]")
    doc = diagnose(args.campaign, args.out, workers=args.workers, causes=args.cause,
                   iso=bool(args.iso and not args.no_iso))
    b, x = doc["baseline"], doc["extended"]
    err = "validate" if b["validate_error"] is not None else "calibrate"
    print(f"cause: {doc['cause'] or 'null'}; {err} error {b[err + '_error']:.4f} -> {x[err + '_error']:.4f} "
          f"(gain {100 * doc['gain']:.1f} %); wrote {args.out}/diagnosis.json, report.md")
    return 0
