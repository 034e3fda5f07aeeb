"""``exopin swing``: torques and power over one period at one frequency."""

from __future__ import annotations


def add_parser(sub, common):
    p = sub.add_parser("swing", help="joint torques and power over one period",
                       description="Torques (RNEA with armature + friction), the ideal reference and "
                                   "mechanical power over one period, one row per sample.")
    common.add_design_options(p, urdf_positional=True)
    p.add_argument("--omega", type=common.number("rad/s"), help="leg-oscillation frequency [rad/s] "
                   "(required unless --trajectory gives it)")
    p.add_argument("--trajectory", help="CSV of one period: t, q_hip, q_knee [s, rad]")
    p.add_argument("--rule", choices=("spectral", "spline", "backward"), default="spectral",
                   help="derivative rule of a --trajectory CSV (spectral)")
    common.add_trajectory_options(p)
    p.add_argument("--parts", action="store_true", help="add the torque parts as columns")
    common.add_output(p, help="CSV to write (default: standard output)")
    return p


def run(args) -> int:
    import sys

    from ..exceptions import TrajectoryError
    from ..io import check_output_path, table_bytes, write_table
    from ..sweep import swing_frame
    from ..trajectory import SampledTrajectory, check_omega

    from . import Common

    if args.output is not None:
        check_output_path(args.output)
    leg = Common.leg_from_args(args)
    if args.trajectory:
        traj = SampledTrajectory.from_csv(args.trajectory, rule=args.rule)
        omega = check_omega(args.omega) if args.omega is not None else None
        samples = traj.sample(omega)
    else:
        if args.omega is None:
            raise TrajectoryError("omega: required (a finite number in (0, 10000] rad/s), e.g. --omega 4")
        samples = Common.trajectory_from_args(args).sample(args.omega, args.samples, args.derivative)
    if samples.q.shape[1] == 2:
        leg.require_leg()
    df = swing_frame(leg, samples, parts=args.parts)
    if args.output is None:
        sys.stdout.write(table_bytes(df).decode())
    else:
        write_table(df, args.output)
    return 0
