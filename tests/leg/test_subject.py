"""exopin.leg.subject: segment values from the tables, measured values, user tables, validation."""

from __future__ import annotations

import math

import pytest

from exopin.exceptions import DesignError
from exopin.leg.subject import Subject, builtin_table, read_table

# de Leva 1996, Table 4, typed here from the paper (male / female): length [mm] at stature [mm],
# mass [%], CoM [% from proximal], radius of gyration [%] sagittal, transverse
DE_LEVA = {
    "de_leva_male": (1741.0, {"thigh": (422.2, 14.16, 40.95, 32.9, 32.9), "shank": (434.0, 4.33, 44.59, 25.5, 24.9),
                              "foot": (258.1, 1.37, 44.15, 25.7, 24.5)}),
    "de_leva_female": (1735.0, {"thigh": (368.5, 14.78, 36.12, 36.9, 36.4), "shank": (432.3, 4.81, 44.16, 27.1, 26.7),
                                "foot": (228.3, 1.29, 40.14, 29.9, 27.9)}),
}


@pytest.mark.parametrize("table", sorted(DE_LEVA))
@pytest.mark.parametrize("gyration", ["transverse", "sagittal"])
def test_de_leva_segments_scale_with_stature_and_mass(table, gyration, rng):
    h0, rows = DE_LEVA[table]
    for _ in range(20):
        H, M = float(rng.uniform(0.5, 2.5)), float(rng.uniform(5, 200))
        s = Subject(H, M, table=table, gyration=gyration)
        for seg, (length, mass, com, r_sag, r_tr) in rows.items():
            got = s.segment(seg)
            r = (r_tr if gyration == "transverse" else r_sag) / 100
            assert got.length == pytest.approx(length / h0 * H, rel=1e-12)
            assert got.mass == pytest.approx(mass / 100 * M, rel=1e-12)
            assert got.com == pytest.approx(com / 100 * got.length, rel=1e-12)
            assert got.inertia == pytest.approx(got.mass * (r * got.length) ** 2, rel=1e-12)


def test_transverse_is_the_default_column():
    """Sagittal-plane rotation is about the medio-lateral (transverse) axis: de Leva's transverse radii."""
    s = Subject(1.741, 73.0)
    assert s.shank.gyration == pytest.approx(0.249 * s.shank.length, rel=1e-12)
    assert Subject(1.741, 73.0, gyration="sagittal").shank.gyration == pytest.approx(0.255 * s.shank.length)


def test_winter_table():
    s = Subject(1.0, 10.0, table="winter")
    assert s.thigh.mass == pytest.approx(1.0) and s.thigh.length == pytest.approx(0.245)
    assert s.shank.com == pytest.approx(0.433 * 0.246)
    assert s.foot.inertia == pytest.approx(0.145 * (0.475 * 0.152) ** 2)


def test_measured_values_override_and_no_note():
    s = Subject(1.2, 25.0, lengths={"thigh": 0.3, "shank": 0.28, "foot": 0.18}.items(),
                masses={"thigh": 2.5, "shank": 1.1, "foot": 0.3}.items())
    assert (s.thigh.length, s.thigh.mass) == (0.3, 2.5)
    assert s.note == ""
    assert "approximation" in Subject(1.15, 21).note


def test_round_trip():
    s = Subject(1.15, 21.0, table="de_leva_female", lengths=(("thigh", 0.3),))
    assert Subject.from_dict(s.to_dict()) == s


@pytest.mark.parametrize("kw, word", [({"stature": 0.49}, "subject_stature"), ({"stature": 2.6}, "subject_stature"),
                                      ({"mass": 4.9}, "subject_mass"), ({"mass": 201}, "subject_mass"),
                                      ({"stature": float("nan")}, "subject_stature"), ({"table": "nope"}, "table"),
                                      ({"gyration": "x"}, "gyration"), ({"lengths": (("arm", 0.3),)}, "segment"),
                                      ({"masses": (("foot", -1.0),)}, "foot mass")])
def test_bad_subject(kw, word):
    base = {"stature": 1.2, "mass": 25.0}
    base.update(kw)
    with pytest.raises(DesignError) as e:
        Subject(**base)
    assert word in str(e.value) and "\n" not in str(e.value)


def _write_csv(path, rows):
    path.write_text("segment,mass,length,com,gyration\n" + "".join(f"{r}\n" for r in rows))
    return path


def test_user_tables(tmp_path):
    rows = ["thigh,0.12,0.23,0.41,0.32", "shank,0.05,0.24,0.44,0.25", "foot,0.015,0.15,0.44,0.25"]
    csv_t = read_table(_write_csv(tmp_path / "kids.csv", rows))
    assert csv_t.shank.mass == 0.05
    toml = tmp_path / "kids.toml"
    toml.write_text('name = "kids"\nadult = false\n' + "".join(
        f"[{r.split(',')[0]}]\nmass = {r.split(',')[1]}\nlength = {r.split(',')[2]}\ncom = {r.split(',')[3]}\n"
        f"gyration = {r.split(',')[4]}\n" for r in rows))
    t = read_table(toml)
    assert t.foot.com == 0.44 and not t.adult
    s = Subject(1.1, 20, table=str(toml))
    assert s.note == "" and s.thigh.mass == pytest.approx(0.12 * 20)


def test_bad_user_tables(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("segment,mass,length,com\nthigh,0.1,0.2,0.4\n")
    with pytest.raises(DesignError, match="no column 'gyration'"):
        read_table(p)
    _write_csv(p, ["thigh,0.12,0.23,0.41,0.32", "shank,-0.05,0.24,0.44,0.25", "foot,0.015,0.15,0.44,0.25"])
    with pytest.raises(DesignError, match="shank mass"):
        read_table(p)
    _write_csv(p, ["thigh,0.12,0.23,0.41,0.32", "foot,0.015,0.15,0.44,0.25"])
    with pytest.raises(DesignError, match="segment 'shank'"):
        read_table(p)
    with pytest.raises(DesignError, match="does not exist"):
        read_table(tmp_path / "none.csv")


def test_builtin_names():
    for n in ("de_leva_male", "de_leva_female", "winter"):
        t = builtin_table(n)
        assert all(0 < getattr(t.row(s), c) <= 1 for s in ("thigh", "shank", "foot")
                   for c in ("mass", "length", "com", "gyration"))
    assert math.isclose(Subject(1.15, 21).leg_length, sum(s.length for s in Subject(1.15, 21).segments[:2])
                        + 0.039 * 1.15)
