"""Seed 000 Table 2 workflow as a case script: calibrate the lander on condition 1 (all legs
together) only, predict conditions 2 (1-2-1) and 3 (2-2) with the fitted values, and write
the comparison. Run: ``python cases/rlv_table2.py [--model rigid|flexible] [--smoke] --out DIR``.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from flexland.analysis.calibration import Parameter, calibrate_and_predict
from flexland.analysis.report import write_calibration_report

HERE = Path(__file__).resolve().parent

# The uncertain parameters the paper does not give, with plausible bounds:
PARAMETERS = [
    Parameter("buffer.orifice_area_compression_m2", 0.6e-4, 2.0e-4, log=True,
              meaning="compression orifice area A_+: sets the oil damping peak"),
    Parameter("buffer.precharge_pressure_pa", 1.0e6, 2.4e6,
              meaning="gas precharge P0: sets the air-spring force and final stroke"),
    Parameter("ground.stiffness_n_m_r", 1e8, 1e10, log=True,
              meaning="cement floor contact stiffness k of eq 6"),
]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", default="rigid")
    ap.add_argument("--smoke", action="store_true", help="short runs, few simulations (tests)")
    ap.add_argument("--out", default="out/rlv_table2")
    ap.add_argument("--max-simulations", type=int, default=40)
    ap.add_argument("--lowpass-hz", type=float, default=200.0,
                    help="sensor low-pass applied to model accel and strut load before peaks "
                         "(the paper does not state its filter; 200 Hz assumed); 0 = raw")
    args = ap.parse_args(argv)
    overrides = {"simulation.end_time_s": 0.08} if args.smoke else {}
    doc = calibrate_and_predict(HERE / "rlv_all_legs.toml",
                                [HERE / "rlv_1_2_1.toml", HERE / "rlv_2_2.toml"],
                                PARAMETERS, model=args.model, overrides=overrides,
                                max_simulations=6 if args.smoke else args.max_simulations,
                                lowpass_hz=args.lowpass_hz or None)
    path = write_calibration_report(args.out, doc)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
