"""``exopin gait``: torques, power and work of a design along a child's gait cycle."""

from __future__ import annotations


def add_parser(sub, common):
    from exopin.gait.study import DEFAULT_GAIT_SAMPLES

    p = sub.add_parser(
        "gait", help="torques along a child's gait cycle (normative data at five speeds, or a recording)",
        description="Interaction (exoskeleton alone), in-air (exoskeleton + passive leg) and approximate walking "
                    "(exoskeleton + assist x normative moment x body mass) torques, power and work per stride "
                    "along the gait cycle of Schwartz 2008's children (or a recorded CSV / C3D); writes "
                    "OUTDIR/gait.csv, summary.csv, figures and report.md / report.html.")
    common.add_design_options(p, urdf_positional=True)
    g = p.add_argument_group("gait")
    g.add_argument("--speed", default="free",
                   help="speed class (very_slow, slow, free, fast, very_fast), 'all', or a speed in m/s (free)")
    g.add_argument("--gait-file", help="recorded gait: a CSV (t or cycle/percent, hip, knee[, ankle]) or a C3D "
                                       "(Plug-in-Gait angles and Foot Strike events)")
    g.add_argument("--angle-unit", choices=("deg", "rad"), help="unit of a CSV's angles (if its header does not say)")
    g.add_argument("--side", choices=("left", "right"), default="left", help="side of a C3D (left)")
    g.add_argument("--strides", choices=("mean", "each"), default="mean",
                   help="a recording's strides averaged (mean) or each on its own")
    g.add_argument("--subject-stature", type=common.number("m"), help="child's stature [m] (Hof scaling)")
    g.add_argument("--subject-mass", type=common.number("kg"), help="child's body mass [kg] (walking moments)")
    g.add_argument("--leg-length", type=common.number("m"),
                   help="leg length [m] (default: 0.530 x stature: thigh + shank + ankle height)")
    g.add_argument("--stride-time", type=common.number("s"), help="stride period [s] (instead of Hof scaling)")
    g.add_argument("--cadence", type=common.number(), help="cadence [steps/min] (instead of Hof scaling)")
    g.add_argument("--harmonics", type=common.number(integer=True), default=8, help="Fourier harmonics (8)")
    g.add_argument("--hip-reference", choices=("pelvis", "vertical"), default="pelvis",
                   help="hip angle relative to the pelvis (the data's, default) or to the vertical (minus tilt)")
    g.add_argument("--assist", type=common.number(), default=1.0,
                   help="fraction of the human moment the device supplies, 0...1 (1)")
    g.add_argument("--samples", type=common.number(integer=True), default=DEFAULT_GAIT_SAMPLES,
                   help=f"samples per stride ({DEFAULT_GAIT_SAMPLES})")
    g.add_argument("--derivative", choices=("analytic", "backward"), default="analytic",
                   help="analytic derivatives or the paper's backward differences (eqs. 19-20)")
    g.add_argument("--vary", help="sweep one design parameter: NAME=LO:STEP:HI or NAME=V1,V2,... "
                                  "(e.g. ratio=30,50,100,160)")
    p.add_argument("-o", "--output", required=True, metavar="OUTDIR", help="folder to write into")
    add_exo_options(p)
    common.add_quiet(p)
    return p


def run(args) -> int:
    from exopin.gait.study import gait_study, parse_speeds, parse_vary, vary_study
    from exopin.gait.torques import check_assist
    from exopin.io import check_output_dir

    check_output_dir(args.output, create=False)
    check_assist(args.assist)
    speeds = parse_speeds(args.speed)
    vary = parse_vary(args.vary) if args.vary else None
    make_legs = legs_builder(args)
    legs = make_legs(None, None)
    recorded = None
    if args.gait_file:
        from exopin.gait.recorded import read_gait

        recorded = read_gait(args.gait_file, angle_unit=args.angle_unit, side=args.side,
                             hip_reference=args.hip_reference, stride_time=args.stride_time,
                             joints=("hip", "knee", "ankle") if legs_nv(legs) == 3 else ("hip", "knee"))
    progress = False if args.quiet else None
    study = gait_study(legs, speeds=speeds, recorded=recorded, average=args.strides == "mean",
                       stature=args.subject_stature, body_mass=args.subject_mass, leg_length=args.leg_length,
                       stride_time=args.stride_time, cadence=args.cadence, harmonics=args.harmonics,
                       hip_reference=args.hip_reference, assist=args.assist, samples=args.samples,
                       derivative=args.derivative, progress=progress)
    if vary is not None:
        make_legs(*[vary[0], vary[1][0]])  # a bad parameter fails before any work
        study.vary = vary_study(make_legs, vary[0], vary[1], study, progress=progress)
        study.vary_param = vary[0]
    files = study.write(check_output_dir(args.output))
    s = study.summary()
    w = s[s["kind"] == "walking"]
    for _, r in w.iterrows():
        print(f"{r['speed']} {r['joint']}: walking peak {r['torque_peak']:.3g} N m, RMS {r['torque_rms']:.3g} N m, "
              f"work +{r['work_positive']:.3g} / {r['work_negative']:.3g} J per stride")
    print(f"wrote {', '.join(files)} to {args.output}")
    return 0


def legs_nv(legs) -> int:
    from exopin.leg.model import as_leg

    return as_leg(legs.exo).nv


EXO_PARAMS = ("knee_position", "ankle_position", "thigh_bar", "shank_bar", "ankle_ratio")
"""Design parameters of the human + exoskeleton leg (exopin.leg.exo) that --vary accepts besides the paper's."""


def _exo_available() -> bool:
    import importlib.util

    return importlib.util.find_spec("exopin.leg.exo") is not None


def add_exo_options(p) -> None:
    """Options of the human + exoskeleton leg, unless the design options already have them."""
    have = p._option_string_actions
    g = p.add_argument_group("the child in the device (exopin.leg.exo; needs --subject-stature and --subject-mass)")
    from exopin.cli import number

    if "--ankle-joint" not in have:
        g.add_argument("--ankle-joint", choices=("actuated", "passive", "none"), default="actuated",
                       help="the device's ankle: actuated (default), passive (free) or none (locked, 2 joints)")
    if "--ankle-ratio" not in have:
        g.add_argument("--ankle-ratio", type=number(), help="gear ratio of the device's ankle actuator (the design's, "
                                                           "160; --ratio sets hip and knee only)")
    if "--knee-position" not in have:
        g.add_argument("--knee-position", type=number(), help="knee actuator along the thigh from the hip, 0...1 (1)")
    if "--ankle-position" not in have:
        g.add_argument("--ankle-position", type=number(), help="ankle actuator along the shank from the knee, 0...1 (1)")
    if "--thigh-bar" not in have:
        g.add_argument("--thigh-bar", type=number(), help="thigh bar mass per length [kg/m] (0)")
    if "--shank-bar" not in have:
        g.add_argument("--shank-bar", type=number(), help="shank bar mass per length [kg/m] (0)")
    if "--segment-table" not in have:
        g.add_argument("--segment-table", default="de_leva_male",
                       help="segment table: de_leva_male (default), de_leva_female, winter, or a TOML/CSV file")


def legs_builder(args):
    """``make_legs(param, value)``: the models of the design the options describe, one parameter changed.

    With the child's stature and mass (and exopin.leg.exo available) the leg is the human + exoskeleton
    leg: interaction on the device alone, in-air on device + child; otherwise the paper's leg.
    """
    from exopin.cli import Common
    from exopin.exceptions import DesignError
    from exopin.gait.study import GaitLegs
    from exopin.leg.model import load_model
    from exopin.leg.variants import PARAMETERS, apply_params

    if args.urdf is not None:
        if Common.design_params(args):
            raise DesignError("design options: give either a URDF file or design options, not both")
        leg = load_model(args.urdf)

        def from_urdf(param, value):
            if param is not None:
                raise DesignError("vary: a URDF file has no design parameters to vary; use the design options")
            return GaitLegs(leg, None, leg.name, ("a URDF file: the interaction and in-air torques are its own "
                                                  "model's (no separate human segments)",))
        return from_urdf
    base = Common.design_from_args(args)
    human = args.subject_stature is not None and args.subject_mass is not None and _exo_available()
    known = tuple(PARAMETERS) + (EXO_PARAMS if human else ())

    def check(param):
        if param is not None and param not in known:
            raise DesignError(f"vary: {param!r} is not a design parameter; known: {', '.join(known)}")

    if not human:
        def make(param, value):
            check(param)
            d = base if param is None else apply_params(base, {param: value})
            return GaitLegs(load_model(d), None, d.name,
                            ("the paper's leg (no human segments; give --subject-stature and --subject-mass for the "
                             "child's leg in the device)",))
        return make

    from exopin.leg.exo import ExoDesign
    from exopin.leg.subject import Subject

    subject = Subject(stature=args.subject_stature, mass=args.subject_mass, table=args.segment_table, name="child")
    exo_kw = {k: getattr(args, k) for k in EXO_PARAMS if getattr(args, k, None) is not None}
    ankle = getattr(args, "ankle_joint", None) or "actuated"

    def make(param, value):
        from dataclasses import replace

        check(param)
        leg, kw = base, dict(exo_kw)
        if param in EXO_PARAMS:
            kw[param] = value
        elif param is not None:
            leg = apply_params(base, {param: value})
        n_ankle = kw.pop("ankle_ratio", None)
        if n_ankle is not None:
            from exopin.checks import check_number

            n_ankle = check_number(n_ankle, param="ankle_ratio", unit="", low=0.0, high=10000.0, error=DesignError)
            leg = replace(leg, ankle=replace(leg.ankle, ratio=n_ankle, je=None))
        d = ExoDesign(leg=leg, subject=subject, body="both", ankle_joint=ankle, **kw)
        notes = [n for n in (d.note,) if n]
        notes.append(f"the device on the child: joints {', '.join(d.joint_names)} (ankle {ankle}); thigh "
                     f"{d.leg.thigh:.3g} m and shank {d.leg.shank:.3g} m (the child's); knee actuator at "
                     f"{d.knee_position:g} of the thigh, ankle actuator at {d.ankle_position:g} of the shank; "
                     f"in-air: device + the child's thigh, shank and foot ({subject.segment_table.name})")
        legs = GaitLegs(load_model(d.with_(body="exo")), load_model(d), d.name, tuple(notes), subject.leg_length)
        return legs
    return make
