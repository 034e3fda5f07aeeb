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


def differences(a: Path, b: Path) -> list[str]:
    """Files that exist in only one of two output folders, or differ in a byte."""
    da, db = digests(a), digests(b)
    return sorted(set(da) ^ set(db)) + sorted(k for k in set(da) & set(db) if da[k] != db[k])


def test_the_check_catches_a_non_deterministic_writer(tmp_path):
    """A writer that puts the time or the process into its output, or skips a file, is caught."""
    import time

    from exopin.io import atomic_write

    def run(folder: Path, extra: bool) -> None:
        folder.mkdir()
        atomic_write(folder / "table.csv", b"a,b\n1,2\n")
        atomic_write(folder / "stamp.txt", f"{time.perf_counter_ns()} {os.getpid()}".encode())
        if extra:
            atomic_write(folder / "extra.csv", b"x\n")

    run(tmp_path / "one", extra=False)
    run(tmp_path / "two", extra=True)
    assert differences(tmp_path / "one", tmp_path / "two") == ["extra.csv", "stamp.txt"]
    assert differences(tmp_path / "one", tmp_path / "one") == []


@pytest.mark.slow
def test_two_reproduce_runs_are_byte_identical(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    procs = [_run(tmp_path / "a", "first_run", "1"), _run(tmp_path / "b", "second", "12345")]
    for p in procs:
        _, err = p.communicate(timeout=900)
        assert p.returncode == 0, err.decode()
    a = digests(tmp_path / "a" / "first_run")
    kinds = {Path(k).suffix for k in a}
    assert {".csv", ".urdf", ".png", ".svg", ".md", ".html"} <= kinds
    differ = differences(tmp_path / "a" / "first_run", tmp_path / "b" / "second")
    assert not differ, f"differ between the two runs: {differ}"
    assert sum(k.endswith(".urdf") for k in a) >= 10 and sum(k.endswith(".png") for k in a) == 7
