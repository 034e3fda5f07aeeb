"""exopin select: feasibility, ranking, electrical power, outputs, and the paper's Fig. 10 order."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import run_exopin

ROOT = Path(__file__).resolve().parents[2]
FIG10 = ROOT / "examples" / "fig10_actuators.toml"
# The paper: the heavy, low-ratio actuator needs less power than the light, high-ratio one
# over 0.7-6 rad/s (hip) and 0.5-9 rad/s (knee).
PAPER_BANDS = {"hip": (0.7, 6.0), "knee": (0.5, 9.0)}


def paper_fig10():
    from exopin.leg.design import EXOROBOWALKER as E

    return {
        "fig10-light": E.scaled(mass=0.5, inertia=0.5).with_ratio(200, keep_inertia=True).renamed("light"),
        "fig10-standard": E.with_ratio(100, keep_inertia=True).renamed("standard"),
        "fig10-heavy": E.scaled(mass=2, inertia=2).with_ratio(50, keep_inertia=True).renamed("heavy"),
    }


@pytest.fixture(scope="module")
def builtin_selection():
    from exopin.actuators.selection import select

    return select(band=(2.0, 5.0), objective="power_mean_abs")


# -- Fig. 10 ------------------------------------------------------------------------------------

@pytest.mark.parametrize("joint", ["hip", "knee"])
@pytest.mark.parametrize("objective", ["power_rms", "power_mean_abs"])
def test_fig10_ranking_over_the_papers_bands(joint, objective):
    """select ranks the three Fig. 10 actuators as their power curves do: N = 100 < heavy N = 50 < light N = 200."""
    from exopin.actuators.selection import select
    from exopin.analysis.sweep import evaluate

    band = PAPER_BANDS[joint]
    sel = select(FIG10, band, objective=objective, joint=joint, n_omega=40)
    assert sel.table["feasible"].all()
    order = list(sel.table["motor"])
    assert order.index("fig10-heavy") < order.index("fig10-light")
    assert order == ["fig10-standard", "fig10-heavy", "fig10-light"]
    # the same numbers from the paper's designs built independently of the catalog
    designs = paper_fig10()
    res = evaluate(list(designs.values()), sel.omegas)
    j = ("hip", "knee").index(joint)
    for motor, d in designs.items():
        want = res.values[objective][res.names.index(d.name), :, j].mean()
        got = sel.table.loc[sel.table["motor"] == motor, "objective"].item()
        assert got == pytest.approx(want, rel=1e-10)


def test_fig10_heavy_beats_light_across_the_band():
    """Pointwise: the heavy actuator needs less power than the light one on (nearly) all of each band."""
    from exopin.analysis.sweep import evaluate

    d = paper_fig10()
    for joint, (lo, hi) in PAPER_BANDS.items():
        w = np.linspace(lo, hi, 60)
        res = evaluate([d["fig10-light"], d["fig10-heavy"]], w)
        for metric in ("power_rms", "power_mean_abs"):
            wins = res.curve("light", metric, joint) > res.curve("heavy", metric, joint)
            assert wins.mean() >= 0.95, (joint, metric, w[~wins])


# -- the builtin catalog -----------------------------------------------------------------------

def test_ranking_is_sorted_and_feasible_first(builtin_selection):
    t = builtin_selection.table
    n_ok = int(t["feasible"].sum())
    assert 0 < n_ok < len(t)
    assert t["feasible"].iloc[:n_ok].all() and not t["feasible"].iloc[n_ok:].any()
    assert list(t["rank"].iloc[:n_ok]) == list(range(1, n_ok + 1))
    assert t["rank"].iloc[n_ok:].isna().all()
    assert np.all(np.diff(t["objective"].iloc[:n_ok]) >= 0)
    assert (t["reasons"].iloc[n_ok:] != "").all() and (t["reasons"].iloc[:n_ok] == "").all()


def test_standard_actuator_row_matches_a_sweep_of_the_preset(builtin_selection):
    from exopin.leg.design import EXOROBOWALKER
    from exopin.analysis.sweep import evaluate

    sel = builtin_selection
    row = sel.table.set_index("design").loc["EC45flat-70W__CSD-20-2A__N160"]
    res = evaluate([EXOROBOWALKER], sel.omegas)
    v = {m: res.values[m][0] for m in res.values}
    assert row["objective"] == pytest.approx(v["power_mean_abs"].mean(axis=0).sum(), rel=1e-10)
    assert row["m1"] == pytest.approx(1.0) and row["m2"] == pytest.approx(1.5)
    assert row["Je"] == pytest.approx(0.74496, rel=1e-12)
    # limits: motor x N (no efficiency, no gear ratings in the shipped catalog)
    assert row["peak_limit"] == pytest.approx(1.690 * 160)
    assert row["rated_limit"] == pytest.approx(0.134 * 160)
    assert row["speed_limit"] == pytest.approx(10000 * 2 * np.pi / 60 / 160)
    assert row["torque_peak_knee"] == pytest.approx(v["torque_peak"][:, 1].max(), rel=1e-12)
    assert row["torque_rms_max_hip"] == pytest.approx(v["torque_rms"][:, 0].max(), rel=1e-12)
    # knee speed: 32.5 deg amplitude at the band's top frequency
    assert row["speed_knee"] == pytest.approx(np.radians(32.5) * 5.0, rel=1e-3)
    # copper loss I^2 R with I = tau / (N Kt), averaged over the band
    copper = 0.573 * (v["torque_rms"] / (160 * 0.0404)) ** 2
    assert row["copper_loss_hip"] == pytest.approx(copper[:, 0].mean(), rel=1e-10)
    assert row["copper_loss"] == pytest.approx(copper.mean(axis=0).sum(), rel=1e-10)
    assert row["electrical_power"] == pytest.approx((v["power_mean"] + copper).mean(axis=0).sum(), rel=1e-10)


def test_failures_say_why(builtin_selection):
    t = builtin_selection.table.set_index("design")
    r = t.loc["EC45flat-70W__CSD-20-2A__N50", "reasons"]
    assert "hip RMS torque" in r and "continuous 6.7 N m" in r and "motor x N" in r
    report = builtin_selection.report(top=5)
    assert "failed:" in report and "EC45flat-70W__CSD-20-2A__N50: hip RMS torque" in report
    assert "placeholder" in report


def test_pareto_front(builtin_selection):
    from exopin.actuators.selection import pareto_mask

    assert list(pareto_mask([3, 1, 2, 2, np.nan], [1, 3, 2, 1.5, 0])) == [True, True, False, True, False]
    t = builtin_selection.table
    front = t[t["pareto"]]
    assert front["feasible"].all() and len(front) >= 2
    ok = t[t["feasible"]]
    for _, r in front.iterrows():  # nothing feasible dominates a front point
        dom = (ok["objective"] <= r["objective"]) & (ok["actuator_mass"] <= r["actuator_mass"]) & \
              ((ok["objective"] < r["objective"]) | (ok["actuator_mass"] < r["actuator_mass"]))
        assert not dom.any()
    assert t.loc[0, "pareto"]  # the best design is on the front


CUSTOM = """
format = 1
[[motor]]
name = "slow"
mass = 0.2
rotor_inertia = 1e-5
rated_torque = 1.0
peak_torque = 3.0
torque_constant = 0.05
resistance = 0.5
max_speed = "200 rpm"
[[motor]]
name = "fast"
mass = 0.2
rotor_inertia = 1e-5
rated_torque = 1.0
peak_torque = 3.0
torque_constant = 0.05
resistance = 0.5
max_speed = "10000 rpm"
[[gear]]
name = "G"
mass = 0.5
inertia = 1e-6
ratios = [100]
peak_torque = "5 N m"
efficiency = 0.5
[gear.friction]
law = "table"
coulomb = [1.0]
viscous = [0.5]
"""


def test_speed_gear_rating_and_efficiency_checks(tmp_path):
    from exopin.actuators.selection import select

    p = tmp_path / "c.toml"
    p.write_text(textwrap.dedent(CUSTOM))
    t = select(p, (2, 5), n_omega=5).table.set_index("motor")
    assert "speed" in t.loc["slow", "reasons"] and "motor speed / N" in t.loc["slow", "reasons"]
    assert "peak torque" in t.loc["fast", "reasons"] and "gear rating" in t.loc["fast", "reasons"]
    assert t.loc["fast", "rated_limit"] == pytest.approx(1.0 * 100 * 0.5)
    assert t.loc["fast", "peak_limit"] == pytest.approx(5.0)
    assert t.loc["fast", "tau_c"] == 1.0 and t.loc["fast", "b"] == 0.5


def test_layout_joint_and_aggregate(tmp_path):
    from exopin.exceptions import DesignError
    from exopin.actuators.selection import Layout, select

    lay = Layout(knee_payload=0.3, ankle_factor=1.0, ankle_payload=0.5)
    assert lay.masses(1.0) == (1.3, 1.5)
    sel = select(FIG10, (1, 3), objective="torque_peak", joint="knee", aggregate="max", layout=lay, n_omega=7)
    t = sel.table.set_index("motor")
    assert t.loc["fig10-heavy", "m1"] == pytest.approx(2.3) and t.loc["fig10-heavy", "m2"] == pytest.approx(2.5)
    assert (t["objective"] == t["torque_peak_knee"]).all()
    assert "knee, max over 1-3 rad/s [N m]" in sel.label
    with pytest.raises(DesignError, match="m2 would be 0"):
        Layout(ankle_factor=0.0)
    with pytest.raises(DesignError, match="objective"):
        select(FIG10, (1, 3), objective="speed")


@pytest.mark.parametrize("band", ["5:2", "2", "a:b", "0:3"])
def test_bad_band(band):
    from exopin.exceptions import ExopinError
    from exopin.actuators.selection import parse_band

    with pytest.raises(ExopinError, match="band"):
        parse_band(band)


@pytest.mark.slow
def test_write_outputs(builtin_selection, tmp_path):
    csv, png = tmp_path / "r.csv", tmp_path / "r.png"
    builtin_selection.write(csv, png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    back = pd.read_csv(csv)
    assert list(back["design"]) == list(builtin_selection.table["design"])
    assert {"rank", "objective", "actuator_mass", "feasible", "reasons", "pareto", "placeholders",
            "copper_loss", "electrical_power"} <= set(back.columns)


@pytest.mark.slow
def test_cli_select(tmp_path, exopin_exe):
    r = run_exopin(exopin_exe, "select", "--band", "2:5", "--objective", "power_mean_abs", "-o",
                   str(tmp_path / "sel.csv"), "-q", cwd=tmp_path)
    assert r.returncode == 0, r.stderr.decode()
    out = r.stdout.decode()
    assert "objective: power_mean_abs, hip + knee, mean over 2-5 rad/s [W]" in out
    assert "failed:" in out and "wrote" in out
    assert (tmp_path / "sel.png").is_file() and (tmp_path / "sel.csv").is_file()


def test_cli_select_in_process(tmp_path, capsys):
    from exopin.cli import main

    f10 = tmp_path / "f10.csv"
    assert main(["select", "--catalog", str(FIG10), "--band", "0.7:6", "--joint", "hip", "--objective",
                 "power_rms", "--no-plot", "-o", str(f10), "-q"]) == 0
    assert list(pd.read_csv(f10)["motor"]) == ["fig10-standard", "fig10-heavy", "fig10-light"]
    assert not f10.with_suffix(".png").exists()
    capsys.readouterr()
    assert main(["select", "--list"]) == 0
    assert "CSD-20-2A" in capsys.readouterr().out
    assert main(["select", "--band", "5:2", "-o", str(tmp_path / "x.csv")]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "band" in err
    assert main(["select", "--catalog", str(tmp_path / "missing.toml"), "-o", str(tmp_path / "x.csv")]) == 1
    assert "missing.toml" in capsys.readouterr().err
    assert not (tmp_path / "x.csv").exists()
