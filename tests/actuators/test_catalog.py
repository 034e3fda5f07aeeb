"""The actuator catalog: the paper's facts carry over, units parse, bad entries give one clear line."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FIG10 = ROOT / "examples" / "fig10_actuators.toml"

GOOD_MOTOR = """
[[motor]]
name = "M1"
mass = "200 g"
rotor_inertia = "100 g cm^2"
rated_torque = "0.1 N m"
peak_torque = "1 N m"
torque_constant = "40 mN m/A"
resistance = "0.5 ohm"
max_speed = "8000 rpm"
"""
GOOD_GEAR = """
[[gear]]
name = "G1"
mass = 0.3
inertia = 1e-5
ratios = [50, 100]
[gear.friction]
law = "eq2"
c0 = 2.67
c1 = 0.0167
b2 = 0.0003
b1 = -0.0064
b0 = -0.0079
"""


def write(tmp_path: Path, text: str, name: str = "cat.toml") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text), encoding="utf-8")
    return p


def load(tmp_path: Path, text: str):
    from exopin.actuators.catalog import read_catalog

    return read_catalog(write(tmp_path, text))


# -- the shipped catalog -------------------------------------------------------------------

def test_builtin_catalog_carries_the_papers_facts():
    from exopin.actuators.catalog import builtin_catalog
    from exopin.leg.design import J_FLANGE, J_HD, J_MOTOR
    from exopin.leg.friction import CSD20

    cat = builtin_catalog()
    ec45 = cat.motor("EC45flat-70W")
    csd = cat.gear("CSD-20-2A")
    assert ec45.rotor_inertia == pytest.approx(J_MOTOR, rel=1e-12)  # "181 g cm^2"
    assert csd.inertia == pytest.approx(J_HD, rel=1e-12)
    assert csd.adapter_inertia == pytest.approx(J_FLANGE, rel=1e-12)
    assert csd.ratios == (50.0, 80.0, 100.0, 120.0, 160.0)
    law = csd.friction.poly
    assert (law.c0, law.c1, law.b2, law.b1, law.b0) == (CSD20.c0, CSD20.c1, CSD20.b2, CSD20.b1, CSD20.b0)
    assert not csd.friction.placeholder
    assert ec45.max_speed == pytest.approx(10000 * 2 * math.pi / 60)
    assert ec45.rated_torque == pytest.approx(0.134) and ec45.torque_constant == pytest.approx(0.0404)


def test_the_exorobowalker_actuator_is_the_standard_design():
    """EC 45 flat 70 W + CSD-20 at N = 160: Je = 0.74496 (eq. 1), eq. 2 friction, 1.0 kg."""
    from exopin.actuators.catalog import Combination, builtin_catalog
    from exopin.leg.design import EXOROBOWALKER
    from exopin.actuators.selection import Layout

    cat = builtin_catalog()
    c = Combination(cat.motor("EC45flat-70W"), cat.gear("CSD-20-2A"), 160.0)
    assert c.je == pytest.approx(0.74496, rel=1e-12)
    assert c.coulomb == pytest.approx(EXOROBOWALKER.coulomb[0], rel=1e-12)
    assert c.viscous == pytest.approx(EXOROBOWALKER.viscous[0], rel=1e-12)
    assert c.mass == pytest.approx(1.0, rel=1e-12)
    d = Layout().design(c)
    assert d.summary() == pytest.approx(EXOROBOWALKER.summary(), rel=1e-12)


def test_builtin_placeholders_are_marked():
    from exopin.actuators.catalog import builtin_catalog

    cat = builtin_catalog()
    for c in cat.combinations():
        if c.gear.friction.law == "eq2" and c.gear.name != "CSD-20-2A":
            assert "gear.friction" in c.placeholders, c.name
        if c.motor.name.endswith("-like"):
            assert "motor.*" in c.placeholders
        assert c.gear.illustrative or c.gear.name == "CSD-20-2A"
        assert "illustrative" in c.gear.family or c.gear.name == "CSD-20-2A"
    assert cat.gear("planetary1-like").friction.placeholder


def test_combinations_respect_the_motor_gear_lists():
    from exopin.actuators.catalog import builtin_catalog

    names = {c.name for c in builtin_catalog().combinations()}
    assert "qdd90-like__planetary1-like__N9" in names
    assert not any(n.startswith("qdd90-like__CSD") for n in names)
    assert "EC45flat-70W__CSD-20-2A__N160" in names


def test_fig10_example_catalog_builds_the_papers_three_actuators():
    from exopin.actuators.catalog import read_catalog
    from exopin.leg.design import EXOROBOWALKER as E
    from exopin.actuators.selection import Layout

    cat = read_catalog(FIG10)
    want = {
        "fig10-light": E.scaled(mass=0.5, inertia=0.5).with_ratio(200, keep_inertia=True),
        "fig10-standard": E.with_ratio(100, keep_inertia=True),
        "fig10-heavy": E.scaled(mass=2, inertia=2).with_ratio(50, keep_inertia=True),
    }
    combos = cat.combinations()
    assert len(combos) == 3
    for c in combos:
        got = Layout().design(c).summary()
        assert got == pytest.approx(want[c.motor.name].summary(), rel=1e-12), c.motor.name


# -- units -------------------------------------------------------------------------------------

@pytest.mark.parametrize("text, kind, value", [
    ("181 g cm^2", "inertia", 1.81e-5), ("1.81e-5 kg m^2", "inertia", 1.81e-5), ("1.5 kg cm2", "inertia", 1.5e-4),
    ("134 mN m", "torque", 0.134), ("13.4 Ncm", "torque", 0.134), ("2 N*m", "torque", 2.0),
    ("40.4 mNm/A", "torque_constant", 0.0404), ("573 mohm", "resistance", 0.573),
    ("0.573 \u03a9", "resistance", 0.573), ("60 rpm", "speed", 2 * math.pi), ("141 g", "mass", 0.141),
    ("85 %", "fraction", 0.85), (3, "mass", 3.0),
])
def test_quantities_parse_with_units(text, kind, value):
    from exopin.actuators.catalog import _Where, parse_quantity

    assert parse_quantity(text, kind, where=_Where("f", "motor", "M"), fld="x") == pytest.approx(value, rel=1e-12)


def test_user_catalog_merges_with_the_builtin(tmp_path):
    from exopin.actuators.catalog import load_catalog

    p = write(tmp_path, "format = 1\n" + GOOD_MOTOR.replace('max_speed = "8000 rpm"',
                                                          'max_speed = "8000 rpm"\ngears = ["CSD-20-2A"]'))
    cat = load_catalog(["builtin", p])
    assert "M1" in {m.name for m in cat.motors}
    names = {c.name for c in cat.combinations()}
    assert "M1__CSD-20-2A__N50" in names and len(cat.sources) == 2


def test_table_friction_law_per_ratio(tmp_path):
    cat = load(tmp_path, GOOD_MOTOR + """
    [[gear]]
    name = "T1"
    mass = 0.1
    inertia = 0
    ratios = [6, 9]
    efficiency = ["90 %", 0.85]
    peak_torque = ["20 N m", "25 N m"]
    [gear.friction]
    law = "table"
    placeholder = true
    coulomb = ["0.3 N m", 0.4]
    viscous = [0.01, 0.02]
    """)
    c6, c9 = cat.combinations()
    assert (c6.coulomb, c6.viscous, c9.coulomb, c9.viscous) == (0.3, 0.01, 0.4, 0.02)
    assert c9.efficiency == 0.85
    assert c9.peak_limit == pytest.approx(min(1.0 * 9 * 0.85, 25.0))
    assert c6.rated_limit == pytest.approx(0.1 * 6 * 0.9)
    assert "gear.friction" in c6.placeholders


# -- bad entries: one line naming the entry and the field ------------------------------------

BAD = [
    ("negative mass", GOOD_MOTOR.replace('mass = "200 g"', 'mass = "-0.2 kg"'), ("motor 'M1'", "mass", "> 0")),
    ("missing field", GOOD_MOTOR.replace('rated_torque = "0.1 N m"\n', ""), ("motor 'M1'", "rated_torque",
                                                                             "missing field")),
    ("unknown unit", GOOD_MOTOR.replace('"100 g cm^2"', '"100 g cm^3"'), ("motor 'M1'", "rotor_inertia",
                                                                         "unknown unit 'g cm^3'")),
    ("unit of another kind", GOOD_MOTOR.replace('"8000 rpm"', '"8000 N m"'), ("motor 'M1'", "max_speed",
                                                                             "unknown unit")),
    ("typo", GOOD_MOTOR.replace("peak_torque", "peak_torq"), ("motor 'M1'", "peak_torq", "unknown field")),
    ("peak below rated", GOOD_MOTOR.replace('peak_torque = "1 N m"', 'peak_torque = "0.05 N m"'),
     ("motor 'M1'", "peak_torque", ">= rated_torque")),
    ("not a number", GOOD_MOTOR.replace('"0.5 ohm"', '"half an ohm"'), ("motor 'M1'", "resistance", "number")),
    ("boolean", GOOD_MOTOR.replace('"0.5 ohm"', "true"), ("motor 'M1'", "resistance", "number")),
    ("bad name", GOOD_MOTOR.replace('name = "M1"', 'name = "my motor!"'), ("motor #1", "name")),
    ("no name", GOOD_MOTOR.replace('name = "M1"\n', ""), ("motor #1", "name", "missing")),
    ("negative gear inertia", GOOD_GEAR.replace("inertia = 1e-5", "inertia = -1e-5"), ("gear 'G1'", "inertia")),
    ("ratio where b(N) <= 0", GOOD_GEAR.replace("[50, 100]", "[20, 100]"), ("gear 'G1'", "ratios", "N = 20")),
    ("missing friction", GOOD_GEAR.split("[gear.friction]")[0], ("gear 'G1'", "friction", "missing")),
    ("unknown law", GOOD_GEAR.replace('law = "eq2"', 'law = "stribeck"'), ("gear 'G1'", "friction.law")),
    ("missing coefficient", GOOD_GEAR.replace("b0 = -0.0079\n", ""), ("gear 'G1'", "friction.b0", "missing")),
    ("table length", GOOD_GEAR.replace('law = "eq2"', 'law = "table"\ncoulomb = [1]\nviscous = [1, 2]')
     .replace("c0 = 2.67\nc1 = 0.0167\nb2 = 0.0003\nb1 = -0.0064\nb0 = -0.0079\n", ""),
     ("gear 'G1'", "friction.coulomb", "one value per ratio")),
    ("efficiency above 1", GOOD_GEAR.replace("ratios = [50, 100]", "ratios = [50, 100]\nefficiency = 1.2"),
     ("gear 'G1'", "efficiency")),
    ("placeholder typo", GOOD_GEAR.replace("ratios = [50, 100]", 'ratios = [50, 100]\nplaceholder = ["mas"]'),
     ("gear 'G1'", "placeholder", "'mas'")),
    ("duplicate ratio", GOOD_GEAR.replace("[50, 100]", "[50, 50]"), ("gear 'G1'", "ratios", "twice")),
    ("top-level typo", "motors = []\n", ("motors", "unknown top-level key")),
    ("format", "format = 2\n", ("format",)),
]


@pytest.mark.parametrize("label, text, needles", BAD, ids=[b[0] for b in BAD])
def test_bad_entries_name_the_entry_and_field(tmp_path, label, text, needles):
    from exopin.exceptions import CatalogError

    with pytest.raises(CatalogError) as exc:
        load(tmp_path, text)
    msg = str(exc.value)
    assert "\n" not in msg
    assert "cat.toml" in msg
    for n in needles:
        assert n in msg, (label, msg)


def test_duplicate_names_across_files(tmp_path):
    from exopin.actuators.catalog import load_catalog
    from exopin.exceptions import CatalogError

    a = write(tmp_path, GOOD_MOTOR, "a.toml")
    b = write(tmp_path, GOOD_MOTOR, "b.toml")
    with pytest.raises(CatalogError, match=r"b.toml.*motor 'M1': name: already defined in .*a.toml"):
        load_catalog([a, b])


def test_motor_names_an_unknown_gear(tmp_path):
    from exopin.exceptions import CatalogError

    cat = load(tmp_path, GOOD_MOTOR.replace('max_speed = "8000 rpm"', 'max_speed = "8000 rpm"\ngears = ["G9"]')
               + GOOD_GEAR)
    with pytest.raises(CatalogError, match=r"motor 'M1': gears: unknown gear 'G9'"):
        cat.combinations()


def test_unreadable_files(tmp_path):
    from exopin.actuators.catalog import read_catalog
    from exopin.exceptions import CatalogError

    with pytest.raises(CatalogError, match="does not exist"):
        read_catalog(tmp_path / "none.toml")
    with pytest.raises(CatalogError, match="not valid TOML"):
        read_catalog(write(tmp_path, "[[motor]\nname = 1"))


def test_cli_reports_a_bad_entry_in_one_line(tmp_path, capsys):
    from exopin.cli import main

    bad = write(tmp_path, GOOD_MOTOR.replace('mass = "200 g"', 'mass = "-1 kg"') + GOOD_GEAR)
    assert main(["select", "--catalog", str(bad), "-o", str(tmp_path / "s.csv")]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert err.startswith("exopin select: error: catalog") and "motor 'M1'" in err and "mass" in err
    assert not (tmp_path / "s.csv").exists()
