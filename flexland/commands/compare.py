"""``flexland compare CASE --out DIR``: rigid and flexible runs, report.md, comparison.json."""
from __future__ import annotations


def add_parser(sub):
    p = sub.add_parser("compare", help="run rigid and flexible models; write a comparison report")
    p.add_argument("case", help="case file (TOML) or case name")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--models", default="rigid,flexible",
                   help="comma-separated models to compare (default rigid,flexible)")
    p.add_argument("--lowpass-hz", type=float, default=200.0,
                   help="also tabulate peaks after this sensor low-pass (0 = off; default 200)")
    p.add_argument("--mode-convergence", action="store_true",
                   help="flexible landers: add the CB mode-count convergence table (5 more runs)")
    p.add_argument("--out", required=True, help="output directory")
    return p


def main(args) -> int:
    from flexland.api import compare_case
    from flexland.errors import UserInputError

    models = tuple(m.strip() for m in args.models.split(",") if m.strip())
    bad = [m for m in models if m not in ("rigid", "flexible")]
    if bad or not models:
        raise UserInputError(f"--models {args.models!r}: expected a comma list of rigid, flexible")
    if args.lowpass_hz < 0:
        raise UserInputError(f"--lowpass-hz {args.lowpass_hz:g}: expected >= 0")
    doc = compare_case(args.case, args.out, overrides=args.overrides, models=models,
                       lowpass_hz=args.lowpass_hz or None, mode_convergence=args.mode_convergence)
    for name, m in doc["models"].items():
        print(f"{doc['case']} {name}: peak accel {m['peak_accel_g']:.3f} g, peak strut "
              f"{m['peak_strut_force_n']:.4g} N, max stroke {m['max_stroke_m'] * 1e3:.1f} mm")
    print(f"wrote {args.out}/report.md, comparison.json, comparison.png")
    return 0
