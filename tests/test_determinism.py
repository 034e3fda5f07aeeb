"""Determinism: two ``exopin reproduce`` runs give byte-identical outputs.

CSVs, URDFs, PNGs, SVGs, the report and the manifest: every byte, file by file. The
figures' metadata is fixed (matplotlib's ``metadata`` without Software/Date/Creator,
``svg.hashsalt``), the CSVs use shortest round-trip floats, and the URDFs are rendered
with ``repr`` numbers; so nothing depends on the time, the process or the folder.
The two runs go to folders of different names, run in parallel, and with different
environments (another working directory, another ``PYTHONHASHSEED``).
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

ARGS = ("reproduce", "--no-sensitivity", "--n-omega", "50", "-q")


def _run(cwd: Path, out: str, seed: str) -> subprocess.Popen:
    env = dict(os.environ)
    env.pop("PYTHONWARNINGS", None)
    env.pop("SOURCE_DATE_EPOCH", None)
    env["MPLBACKEND"] = "Agg"
    env["PYTHONHASHSEED"] = seed
    exe = str(Path(sys.executable).with_name("exopin"))
    return subprocess.Popen([exe, *ARGS, "-o", out], cwd=cwd, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)


def digests(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.slow
def test_two_reproduce_runs_are_byte_identical(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    procs = [_run(tmp_path / "a", "first_run", "1"), _run(tmp_path / "b", "second", "12345")]
    for p in procs:
        _, err = p.communicate(timeout=900)
        assert p.returncode == 0, err.decode()
    a, b = digests(tmp_path / "a" / "first_run"), digests(tmp_path / "b" / "second")
    assert sorted(a) == sorted(b)
    kinds = {Path(k).suffix for k in a}
    assert {".csv", ".urdf", ".png", ".svg", ".md", ".html"} <= kinds
    differ = sorted(k for k in a if a[k] != b[k])
    assert not differ, f"differ between the two runs: {differ}"
    assert sum(k.endswith(".urdf") for k in a) >= 10 and sum(k.endswith(".png") for k in a) == 7
