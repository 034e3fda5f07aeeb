#!/usr/bin/env python3
"""Write examples/swing_log.csv: a synthetic bench log of the standard ExoRoboWalker.

The log is what ``exopin identify`` expects from a bench test: four recordings
of the paper's swing (docs/conventions.md) at 1, 2, 3.5 and 5 rad/s, two periods each,
sampled at 100 Hz, joined into one file (each recording restarts at t = 0, so
time jumps back between them). It has angles and torques only
(``t, q_hip, q_knee, tau_hip, tau_knee``): identify computes the velocities and
accelerations by central differences per recording. Torques are exopin's RNEA
with Je and eq. 2 friction plus Gaussian noise of 1 % of each joint's RMS
torque (seed 20210118). Angles are rounded to 1e-10 rad, torques to 1e-6 N m.

The true parameters (the standard design, docs/conventions.md): m1 = 1.0 kg,
m2 = 1.5 kg, Je = 0.74496 kg m^2, tau_c = 5.342 N m, b = 6.6481 N m s/rad
(N = 160, eq. 1 and eq. 2) at both joints.

Deterministic: the same numbers on every run (up to the last digit of the
platform's libm).

    python tools/make_example_log.py [-o examples/swing_log.csv]
"""

from __future__ import annotations

import argparse
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OMEGAS = (1.0, 2.0, 3.5, 5.0)
PERIODS = 2.0
RATE = 100.0
NOISE = 0.01
SEED = 20210118


def make_log():
    """The example log as a DataFrame."""
    from exopin.leg.design import EXOROBOWALKER
    from exopin.actuators.identify import synthetic_log

    df = synthetic_log(EXOROBOWALKER, OMEGAS, periods=PERIODS, rate=RATE, noise=NOISE, seed=SEED,
                       derivatives=False, restart_time=True)
    df["t"] = df["t"].round(9)
    for c in ("q_hip", "q_knee"):
        df[c] = df[c].round(10)
    for c in ("tau_hip", "tau_knee"):
        df[c] = df[c].round(6)
    return df


def main(argv=None) -> int:
    from exopin.io import write_table

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default=str(ROOT / "examples" / "swing_log.csv"))
    args = ap.parse_args(argv)
    df = make_log()
    write_table(df, args.output)
    print(f"wrote {args.output} ({len(df)} samples)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
