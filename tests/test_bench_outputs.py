"""The benchmark's check that the main job of this checkout and of the baseline wrote the same tables."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("exopin_bench", ROOT / "tools" / "bench.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _write(folder: Path, files: dict[str, str]) -> Path:
    folder.mkdir()
    for name, text in files.items():
        (folder / name).write_text(text)
    return folder


def test_same_tables_pass_and_a_changed_cell_fails(bench, tmp_path):
    a = _write(tmp_path / "a", {"fig4.csv": "w,db\n0.1,1.5\n", "freeswing_trends.csv": "R,w\n1,2.0\n"})
    b = _write(tmp_path / "b", {"fig4.csv": "w,db\n0.1,1.5\n", "freeswing_trends.csv": "R,w\n1,2.0000000001\n"})
    same = bench._same_outputs(a, b)
    assert same["differ"] == [] and same["columns_changed"] == {}
    assert 0 < same["freeswing_max_rel_diff"]["freeswing_trends.csv"] < 1e-6
    (b / "fig4.csv").write_text("w,db\n0.1,1.6\n")
    assert bench._same_outputs(a, b)["differ"] == ["fig4.csv"]
    (b / "freeswing_trends.csv").write_text("R,w\n1,2.1\n")
    assert bench._same_outputs(a, b)["differ"] == ["fig4.csv", "freeswing_trends.csv"]


def test_a_column_added_since_the_baseline_is_compared_on_the_common_columns(bench, tmp_path):
    a = _write(tmp_path / "a", {"claims.csv": "id,ours,margin,holds\nx,1.5,0.2,True\n"})
    b = _write(tmp_path / "b", {"claims.csv": "id,ours,holds\nx,1.5,True\n"})
    got = bench._same_outputs(a, b)
    assert got["differ"] == []
    assert got["columns_changed"]["claims.csv"]["only_this"] == ["margin"]
    assert got["columns_changed"]["claims.csv"]["common_cells_differ"] == 0
    (b / "claims.csv").write_text("id,ours,holds\nx,1.5,False\n")
    got = bench._same_outputs(a, b)
    assert got["differ"] == ["claims.csv"] and got["columns_changed"]["claims.csv"]["differ_in"] == ["holds"]
