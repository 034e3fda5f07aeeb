"""Recorded gait: CSV and C3D (written here with ezc3d), averaging, and the bad-input rules."""

from __future__ import annotations

import math

import numpy as np
import pytest

from c3dfiles import write_c3d
from exopin.exceptions import GaitError
from exopin.gait import normative_gait, read_gait, read_gait_c3d, read_gait_csv


def stride_curves(x):
    """A smooth periodic stride (deg) at cycle fractions x: hip, knee, ankle, pelvic tilt."""
    w = 2 * math.pi * x
    return {"hip": 10 + 25 * np.cos(w) + 3 * np.sin(2 * w),
            "knee": 30 - 28 * np.cos(w - 0.8) + 6 * np.cos(3 * w),
            "ankle": 2 + 10 * np.sin(w + 0.3) - 4 * np.sin(2 * w),
            "pelvic_tilt": 12 + 2 * np.cos(2 * w)}


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join("" if (isinstance(v, float) and math.isnan(v)) else repr(float(v)) for v in r) + "\n")


def time_table(T=0.9, strides=3, rate=100.0, noise=0.0, rng=None):
    t = np.arange(int(round(strides * T * rate)) + 1) / rate
    c = stride_curves(t / T)
    if noise:
        for k in c:
            c[k] = c[k] + noise * rng.standard_normal(t.size)
    return t, c


def test_csv_percent_cycle_one_stride(tmp_path):
    x = np.linspace(0, 100, 51)
    c = stride_curves(x / 100)
    p = tmp_path / "g.csv"
    write_csv(p, ["percent", "hip_deg", "knee_deg", "ankle_deg"], zip(x, c["hip"], c["knee"], c["ankle"]))
    g = read_gait_csv(p)
    assert g.joints == ("hip", "knee", "ankle") and len(g.strides) == 1 and g.strides[0].duration is None
    (tr,) = g.trajectories(stride_time=1.1)
    assert tr.period.period == 1.1 and max(tr.residual_rms_deg().values()) < 1e-9
    with pytest.raises(GaitError, match="stature|stride"):
        g.trajectories()


def test_csv_radians_by_option_and_by_header(tmp_path):
    x = np.linspace(0, 1, 41)
    c = stride_curves(x)
    p = tmp_path / "r.csv"
    write_csv(p, ["cycle", "q_hip", "q_knee"], zip(x, np.radians(c["hip"]), np.radians(c["knee"])))
    with pytest.raises(GaitError, match="unit"):
        read_gait_csv(p)
    g = read_gait_csv(p, angle_unit="rad")
    assert g.joints == ("hip", "knee")
    assert np.allclose(g.strides[0].angles_deg[:, 1], c["knee"])
    p2 = tmp_path / "r2.csv"
    write_csv(p2, ["cycle", "hip [rad]", "knee [rad]"], zip(x, np.radians(c["hip"]), np.radians(c["knee"])))
    assert np.allclose(read_gait_csv(p2).strides[0].angles_deg[:, 0], c["hip"])
    with pytest.raises(GaitError, match="says rad"):
        read_gait_csv(p2, angle_unit="deg")


def test_csv_time_with_foot_strikes_strides_averaged_and_apart(tmp_path, rng):
    T = 0.9
    t, c = time_table(T, 3, noise=0.2, rng=rng)
    strike = np.isclose(np.mod(t + 1e-9, T), 0, atol=1e-6).astype(float)
    assert strike.sum() == 4
    p = tmp_path / "t.csv"
    write_csv(p, ["t", "hip_deg", "knee_deg", "ankle_deg", "foot_strike"],
              zip(t, c["hip"], c["knee"], c["ankle"], strike))
    g = read_gait_csv(p)
    assert len(g.strides) == 3 and all(s.duration == pytest.approx(T) for s in g.strides)
    (mean,) = g.trajectories()
    assert mean.period.period == pytest.approx(T) and mean.period.source == "recorded"
    x = np.linspace(0, 1, 51)
    truth = stride_curves(x)
    fit = mean.angles_deg(x)
    for i, j in enumerate(mean.joints):
        assert np.sqrt(np.mean((fit[:, i] - truth[j]) ** 2)) < 0.1
    apart = g.trajectories(average=False)
    assert len(apart) == 3 and apart[1].label.endswith("stride 2")
    # without foot strikes, a stride time cuts the table the same way
    p2 = tmp_path / "t2.csv"
    write_csv(p2, ["time", "hip_deg", "knee_deg"], zip(t, c["hip"], c["knee"]))
    assert len(read_gait_csv(p2, stride_time=T).strides) == 3
    assert len(read_gait_csv(p2).strides) == 1


def test_hip_to_vertical_needs_and_uses_tilt(tmp_path):
    x = np.linspace(0, 1, 51)
    c = stride_curves(x)
    p = tmp_path / "v.csv"
    write_csv(p, ["cycle", "hip_deg", "knee_deg", "pelvic_tilt_deg"], zip(x, c["hip"], c["knee"], c["pelvic_tilt"]))
    g = read_gait_csv(p, hip_reference="vertical")
    assert np.allclose(g.strides[0].angles_deg[:, 0], c["hip"] - c["pelvic_tilt"])
    p2 = tmp_path / "nv.csv"
    write_csv(p2, ["cycle", "hip_deg", "knee_deg"], zip(x, c["hip"], c["knee"]))
    with pytest.raises(GaitError, match="pelvic tilt"):
        read_gait_csv(p2, hip_reference="vertical")


def _c3d(tmp_path, name="walk.c3d", side="L", strikes=(0.2, 1.1, 2.0, 2.9), offs=(0.73, 1.63, 2.53), T=0.9,
         rate=100.0, labels=("HipAngles", "KneeAngles", "AnkleAngles", "PelvisAngles"), prefix="", first_frame=0,
         nan_at=None, scale=1.0):
    n = 330
    t = (first_frame + np.arange(n)) / rate
    c = stride_curves((t - strikes[0]) / T)
    key = {"HipAngles": "hip", "KneeAngles": "knee", "AnkleAngles": "ankle", "PelvisAngles": "pelvic_tilt"}
    angles = {f"{prefix}{side}{lab}": scale * c[key[lab]] for lab in labels}
    if nan_at is not None:
        angles[f"{prefix}{side}KneeAngles"][nan_at] = np.nan
    ctx = "Left" if side == "L" else "Right"
    events = [("Foot Strike", ctx, s) for s in strikes] + [("Foot Off", ctx, o) for o in offs]
    events += [("Foot Strike", "Right" if side == "L" else "Left", 0.65)]
    p = tmp_path / name
    write_c3d(p, rate, angles, events, first_frame=first_frame)
    return p


def test_c3d_plug_in_gait_angles_and_events(tmp_path):
    p = _c3d(tmp_path, prefix="Child01:")
    g = read_gait_c3d(p)
    assert g.joints == ("hip", "knee", "ankle") and len(g.strides) == 3
    assert all(s.duration == pytest.approx(0.9, abs=1e-6) for s in g.strides)
    assert g.foot_off == pytest.approx(0.53 / 0.9, abs=1e-6)
    (tr,) = g.trajectories()
    x = np.linspace(0, 1, 51)
    truth = stride_curves(x)
    for i, j in enumerate(tr.joints):
        assert np.max(np.abs(tr.angles_deg(x)[:, i] - truth[j])) < 0.05
    assert len(g.trajectories(average=False)) == 3
    v = read_gait(p, hip_reference="vertical")
    assert np.allclose(v.strides[0].angles_deg[:, 0], g.strides[0].angles_deg[:, 0] - 12 - 2 * np.cos(
        4 * math.pi * g.strides[0].cycle), atol=1e-3)


def test_c3d_right_side_and_first_frame(tmp_path):
    p = _c3d(tmp_path, side="R", first_frame=20, strikes=(0.25, 1.15, 2.05, 2.95))
    g = read_gait_c3d(p, side="right", joints=("hip", "knee"))
    assert g.joints == ("hip", "knee") and len(g.strides) == 3
    with pytest.raises(GaitError, match="LHipAngles"):
        read_gait_c3d(p, side="left")


# ---- bad input: one line, a GaitError naming the problem --------------------------------------------------------

def _one_line(exc):
    msg = str(exc.value)
    assert "\n" not in msg and len(msg) < 300
    return msg


def _cycle_csv(tmp_path, header=("cycle", "hip_deg", "knee_deg", "ankle_deg"), edit=None, x=None):
    x = np.linspace(0, 1, 51) if x is None else x
    c = stride_curves(np.clip(x, 0, 1))
    cols = [x] + [c[h.split("_deg")[0].split(" ")[0]] for h in header[1:]]
    rows = [list(r) for r in zip(*cols)]
    if edit:
        edit(rows)
    p = tmp_path / "bad.csv"
    write_csv(p, header, rows)
    return p


@pytest.mark.parametrize("case, edit, match", [
    ("nan", lambda rows: rows[7].__setitem__(2, float("nan")), "NaN"),
    ("non-monotonic", lambda rows: rows.__setitem__(slice(10, 12), [rows[11], rows[10]]), "increase"),
    ("beyond 180", lambda rows: rows[5].__setitem__(1, 250.0), "180"),
])
def test_bad_csv(tmp_path, case, edit, match):
    with pytest.raises(GaitError, match=match) as e:
        read_gait_csv(_cycle_csv(tmp_path, edit=edit))
    _one_line(e)


def test_bad_csv_fewer_than_one_cycle(tmp_path):
    with pytest.raises(GaitError, match="fewer than one cycle") as e:
        read_gait_csv(_cycle_csv(tmp_path, x=np.linspace(0, 0.6, 31)))
    _one_line(e)
    t, c = time_table(0.9, 1)
    p = tmp_path / "short.csv"
    write_csv(p, ["t", "hip_deg", "knee_deg"], zip(t[:60], c["hip"][:60], c["knee"][:60]))
    with pytest.raises(GaitError, match="fewer than one cycle"):
        read_gait_csv(p, stride_time=0.9)
    strike = np.zeros(60)
    strike[0] = 1
    write_csv(p, ["t", "hip_deg", "knee_deg", "foot_strike"], zip(t[:60], c["hip"][:60], c["knee"][:60], strike))
    with pytest.raises(GaitError, match="fewer than one cycle"):
        read_gait_csv(p)


def test_bad_csv_non_monotonic_time(tmp_path):
    t, c = time_table(0.9, 2)
    t = t.copy()
    t[40] = t[38]
    p = tmp_path / "nm.csv"
    write_csv(p, ["t", "hip_deg", "knee_deg"], zip(t, c["hip"], c["knee"]))
    with pytest.raises(GaitError, match="increase") as e:
        read_gait_csv(p)
    _one_line(e)


def test_bad_csv_missing_joints(tmp_path):
    with pytest.raises(GaitError, match="no knee") as e:
        read_gait_csv(_cycle_csv(tmp_path, header=("cycle", "hip_deg", "ankle_deg")))
    _one_line(e)
    with pytest.raises(GaitError, match="no ankle"):
        read_gait_csv(_cycle_csv(tmp_path, header=("cycle", "hip_deg", "knee_deg")), joints=("hip", "knee", "ankle"))
    with pytest.raises(GaitError, match="time column"):
        read_gait_csv(_cycle_csv(tmp_path, header=("frame", "hip_deg", "knee_deg")))
    with pytest.raises(GaitError, match="does not exist"):
        read_gait_csv(tmp_path / "none.csv")


def test_bad_c3d(tmp_path):
    p = _c3d(tmp_path, labels=("HipAngles", "AnkleAngles"))
    with pytest.raises(GaitError, match="LKneeAngles") as e:
        read_gait_c3d(p)
    _one_line(e)
    n = 200
    q = stride_curves(np.arange(n) / 90.0)
    p2 = tmp_path / "noev.c3d"
    write_c3d(p2, 100.0, {"LHipAngles": q["hip"], "LKneeAngles": q["knee"]})
    with pytest.raises(GaitError, match="events") as e:
        read_gait_c3d(p2)
    _one_line(e)
    p3 = tmp_path / "onestrike.c3d"
    write_c3d(p3, 100.0, {"LHipAngles": q["hip"], "LKneeAngles": q["knee"]}, [("Foot Strike", "Left", 0.3),
                                                                            ("Foot Off", "Left", 0.8)])
    with pytest.raises(GaitError, match="fewer than one cycle"):
        read_gait_c3d(p3)
    p4 = tmp_path / "rightonly.c3d"
    write_c3d(p4, 100.0, {"LHipAngles": q["hip"], "LKneeAngles": q["knee"]}, [("Foot Strike", "Right", 0.3),
                                                                            ("Foot Strike", "Right", 1.2)])
    with pytest.raises(GaitError, match="Left Foot Strike"):
        read_gait_c3d(p4)
    with pytest.raises(GaitError, match="NaN"):
        read_gait_c3d(_c3d(tmp_path, name="gap.c3d", nan_at=150))
    with pytest.raises(GaitError, match="180"):
        read_gait_c3d(_c3d(tmp_path, name="rad.c3d", scale=10.0))
    bad = tmp_path / "junk.c3d"
    bad.write_bytes(b"not a c3d")
    with pytest.raises(GaitError, match="C3D") as e:
        read_gait_c3d(bad)
    _one_line(e)


def test_speed_class_from_the_data_is_consistent_with_a_recorded_copy(tmp_path):
    """The normative free stride written as a percent CSV reads back as the same curves."""
    g = normative_gait("free")
    p = tmp_path / "free.csv"
    write_csv(p, ["percent", "hip_deg", "knee_deg", "ankle_deg"],
              zip(100 * g.cycle, g.angles["hip"].mean, g.angles["knee"].mean, g.angles["ankle"].mean))
    (tr,) = read_gait_csv(p).trajectories(stride_time=0.88)
    assert np.allclose(tr.data_deg[:, 2], g.angles["ankle"].mean)
