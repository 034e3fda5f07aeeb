"""The design-map figure shows the table: each heat map holds the table's values at its joint and
frequency, and the optimum star sits on the panel's own smallest value."""

from __future__ import annotations

import re

import numpy as np
import pytest
from matplotlib.collections import QuadMesh

XS = np.array([40.0, 90.0, 160.0])
YS = np.array([0.5, 1.0, 2.0, 3.0])  # not square: a transposed panel cannot pass
W = np.array([0.5, 3.5, 9.5])


@pytest.fixture(scope="module")
def table():
    from exopin.analysis.designmap import design_map

    return design_map("ratio", XS, "mass_scale", YS, W, "power_mean_abs", samples=24, progress=False)


def test_heat_maps_hold_the_table_and_the_star_its_minimum(table):
    from exopin.plots.designmap import draw_design_map

    fig = draw_design_map(table)
    seen = 0
    for ax in fig.axes:
        meshes = [c for c in ax.collections if isinstance(c, QuadMesh)]
        if not meshes or not ax.get_title():  # colourbars draw a mesh too
            continue
        m = re.match(r"(\w+), \$\\omega\$ = ([0-9.e+-]+) rad/s", ax.get_title())
        assert m, ax.get_title()
        joint, w = m.group(1), float(m.group(2))
        rows = table[(table["joint"] == joint) & np.isclose(table["omega"], w, rtol=1e-3)]
        want = rows.pivot(index="mass_scale", columns="ratio", values="power_mean_abs").to_numpy()
        z = np.asarray(meshes[0].get_array()).reshape(len(YS), len(XS))
        np.testing.assert_allclose(z, want, rtol=1e-12)
        star = [ln for ln in ax.lines if ln.get_label() == "optimum"]
        assert len(star) == 1
        iy, ix = np.unravel_index(np.nanargmin(want), want.shape)
        assert star[0].get_xdata()[0] == XS[ix] and star[0].get_ydata()[0] == YS[iy]
        seen += 1
    assert seen == 2 * len(W)  # hip and knee at every frequency of this small grid
