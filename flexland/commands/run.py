"""``flexland run CASE [--model rigid|flexible] [--set key=value ...] --out DIR``."""
from __future__ import annotations


def add_parser(sub):
    p = sub.add_parser("run", help="simulate one case; write result.csv, summary.json, a figure")
    p.add_argument("case", help="case file (TOML) or case name")
    p.add_argument("--model", default="rigid", help="rigid (default) or flexible")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a dotted case key, e.g. drop.touchdown_velocity_m_s=2.5")
    p.add_argument("--out", required=True, help="output directory")
    return p


def main(args) -> int:
    from flexland.api import run_case

    _, summary = run_case(args.case, model=args.model, overrides=args.overrides,
                          out_dir=args.out, progress=False)
    pk = summary["peaks"]
    main = [k for k in ("accel", "strut_force", "stroke", "ground_force") if k in pk]
    parts = [f"{k} {pk[k]['value']:.4g} {pk[k]['unit']} at {pk[k]['time_s'] * 1e3:.1f} ms" for k in main]
    if "peak_accel_g" in summary:
        parts[0] += f" ({summary['peak_accel_g']:.3f} g)"
    if len(main) < len(pk):
        parts.append(f"per-leg peaks in summary.json")
    print(f"{summary['case']} ({summary['model']}): " + "; ".join(parts))
    if "energy" in summary:
        print(f"energy balance error {summary['energy']['relative_error'] * 100:.3f} % of impact energy;"
              f" wall time {summary['wall_time_s']:.3f} s; wrote {args.out}/result.csv, summary.json, channels.png")
    return 0
