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


def check_lowpass(args) -> None:
    """--lowpass-hz: 0 (off) or a cut-off between one cycle per simulated record and 0.45 x
    the output sampling rate of the case (after its --set overrides)."""
    import math

    from flexland.case import load_case
    from flexland.errors import UserInputError
    from flexland.validation.campaign_schema import check_cutoff

    if args.lowpass_hz == 0:
        return
    if not math.isfinite(args.lowpass_hz) or args.lowpass_hz < 0:
        raise UserInputError(f"--lowpass-hz {args.lowpass_hz!r}: expected 0 (off) or a finite "
                             "cut-off > 0 in Hz")
    sim = load_case(args.case, args.overrides).simulation
    check_cutoff(f"--lowpass-hz {args.lowpass_hz!r}", args.lowpass_hz, 1.0 / sim.output_step_s,
                 sim.end_time_s, "the simulated output")


def main(args) -> int:
    from flexland.api import compare_case
    from flexland.errors import UserInputError
    from flexland.systems.registry import get_system

    models = tuple(m.strip() for m in args.models.split(",") if m.strip())
    if not models:
        raise UserInputError(f"--models {args.models!r}: expected a comma list of models")
    check_lowpass(args)
    doc = compare_case(args.case, args.out, overrides=args.overrides, models=models,
                       lowpass_hz=args.lowpass_hz or None, mode_convergence=args.mode_convergence)
    spec = get_system(doc["system"])
    for name, m in doc["models"].items():
        print(f"{doc['case']} {name}: " + ", ".join(
            f"{x.label.lower()} {m[x.key] * x.display_scale:.4g} {x.shown_unit}"
            for x in spec.headline if x.in_table))
    vars(args).setdefault("_warnings", []).extend(
        f"{doc['case']} {w}" for w in doc.get("warnings", ()))
    print(f"wrote {args.out}/report.md, comparison.json, comparison.png")
    return 0
