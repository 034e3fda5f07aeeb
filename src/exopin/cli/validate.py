"""``exopin validate``: the same URDF in MuJoCo (``mj_inverse``) and in Pinocchio."""

from __future__ import annotations


def add_parser(sub, common):
    p = sub.add_parser(
        "validate", help="cross-check the torques against MuJoCo (needs exopin[validate])",
        description="Run the leg's URDF through MuJoCo's mj_inverse (armature = Je, damping = b, "
                    "frictionloss = tau_c) and through Pinocchio along the paper's swing; print the "
                    "largest torque difference per joint and part (inertial, armature, Coriolis, "
                    "gravity, viscous must agree to rounding; Coulomb is a soft constraint in MuJoCo "
                    "and is reported and explained separately). Also runs double_pendulum_simple "
                    "from example-robot-data. Exit status 1 if the exact parts disagree.")
    common.add_design_options(p, urdf_positional=True)
    p.add_argument("--omega", type=common.number("rad/s"), action="append", metavar="W",
                   help="swing frequency [rad/s]; repeat for several "
                        "(default 0.5 1 2 3.5 5 7.5 10)")
    p.add_argument("--samples", type=common.number(integer=True), default=256,
                   help="samples per period n (256)")
    p.add_argument("--no-reference", action="store_true",
                   help="skip example-robot-data's double_pendulum_simple")
    p.add_argument("--tol", type=common.number(), default=1e-8,
                   help="largest accepted relative difference of the exact parts (1e-8)")
    p.add_argument("--solref", type=common.number(), nargs=2, metavar=("TIMECONST", "DAMPRATIO"),
                   help="MuJoCo friction-loss solref of the leg's joints (default MuJoCo's 0.02 1)")
    p.add_argument("--solimp", type=common.number(), nargs=5,
                   metavar=("DMIN", "DMAX", "WIDTH", "MID", "POWER"),
                   help="MuJoCo friction-loss solimp (default MuJoCo's 0.9 0.95 0.001 0.5 2)")
    common.add_output(p, help="CSV of the per-frequency, per-part, per-joint differences")
    p.add_argument("--report", metavar="MD", help="also write the printed report to this file")
    return p


def run(args) -> int:
    import math
    import sys

    import pandas as pd

    from exopin.io import atomic_write, plan_outputs, write_table
    from exopin.crosscheck.mujoco import (
        DEFAULT_OMEGAS,
        ValidationError,
        compare_swing,
        import_mujoco,
        reference_leg,
        report,
    )
    from exopin.cli import Common

    plan_outputs({"output": args.output, "report": args.report}, inputs={"URDF": args.urdf})
    if not (math.isfinite(args.tol) and 0 < args.tol <= 1):
        raise ValidationError(f"tol: must be a finite number in (0, 1], got {args.tol!r}")
    import_mujoco()
    leg = Common.leg_from_args(args)
    omegas = tuple(args.omega) if args.omega else DEFAULT_OMEGAS
    comps = [compare_swing(leg, omegas, args.samples, solref=args.solref, solimp=args.solimp)]
    if not args.no_reference:
        comps.append(compare_swing(reference_leg(), omegas, args.samples))
    text = report(comps, args.tol)
    sys.stdout.write(text)
    if args.report is not None:
        atomic_write(args.report, text)
    if args.output is not None:
        write_table(pd.concat([c.table for c in comps], ignore_index=True), args.output)
    failed = [c for c in comps if not c.passed(args.tol)]
    if failed:
        worst = max(failed, key=lambda c: c.max_exact_rel())
        raise ValidationError(
            f"MuJoCo and Pinocchio disagree on {', '.join(c.name for c in failed)}: largest relative "
            f"difference of the exact parts {worst.max_exact_rel():.3g} > tol {args.tol:g}")
    return 0
