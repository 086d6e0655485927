"""``flexland synth CASE --cause ID --param k=v ... [--seed S] [--runs N] --out DIR``."""
from __future__ import annotations


def add_parser(sub):
    p = sub.add_parser("synth", help="make a synthetic measured campaign with a hidden effect")
    p.add_argument("case", help="case file (TOML) or the name of a case in cases/")
    p.add_argument("--cause", action="append", default=[], metavar="ID",
                   help="hidden cause id (repeatable; 'none' for nominal physics)")
    p.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                   help="hidden parameter: a cause parameter (e.g. orifice_force_scale=1.6) or "
                        "any dotted case key")
    p.add_argument("--variant", default=None, help="model variant not in the catalog, e.g. "
                   "rate_dependent_gas")
    p.add_argument("--variant-param", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--gain-error", action="append", default=[], metavar="CHANNEL=FACTOR",
                   help="gauge gain error of one channel (a sensor artefact)")
    p.add_argument("--noise", type=float, default=0.01, help="noise sigma / channel range")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--out", required=True, help="output campaign directory")
    return p


def _pairs(items, flag: str) -> dict:
    from flexland.case import parse_override
    from flexland.errors import UserInputError

    out = {}
    for text in items:
        key, value = parse_override(text)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise UserInputError(f"{flag} {text!r}: expected KEY=NUMBER")
        out[key] = float(value)
    return out


def main(args) -> int:
    from flexland.validation.synth import SensorModel, synth_campaign

    sensor = SensorModel(noise_rel=args.noise, gain_errors=_pairs(args.gain_error, "--gain-error"))
    out = synth_campaign(args.case, args.out, causes=args.cause,
                         params=_pairs(args.param, "--param"), seed=args.seed, n_runs=args.runs,
                         sensor=sensor, variant=args.variant,
                         variant_params=_pairs(args.variant_param, "--variant-param") or None)
    print(f"wrote {out}/campaign.toml, {args.runs} runs (hidden truth in truth.json)")
    return 0
