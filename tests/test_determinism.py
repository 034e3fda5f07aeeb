"""Determinism: two ``exopin reproduce`` runs give byte-identical outputs.

CSVs, URDFs, PNGs, SVGs, the report and the manifest: every byte, file by file. The
figures' metadata is fixed (matplotlib's ``metadata`` without Software/Date/Creator,
``svg.hashsalt``), the CSVs use shortest round-trip floats, and the URDFs are rendered
with ``repr`` numbers; so nothing depends on the time, the process or the folder.
The two runs go to folders of different names, run in parallel, and with different
environments (another working directory, another ``PYTHONHASHSEED``): they are the
``quick_runs`` of tests/conftest.py (``exopin reproduce -o OUTDIR --n-omega 60
--no-sensitivity -q``, two processes of the console script), made once per test run and
shared with tests/paper/test_paper.py.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import pytest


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
def test_two_reproduce_runs_are_byte_identical(quick_runs):
    first, second = quick_runs
    assert (first.name, second.name) == ("first_run", "second")
    a = digests(first)
    kinds = {Path(k).suffix for k in a}
    assert {".csv", ".urdf", ".png", ".svg", ".md", ".html"} <= kinds
    differ = differences(first, second)
    assert not differ, f"differ between the two runs: {differ}"
    assert sum(k.endswith(".urdf") for k in a) >= 10 and sum(k.endswith(".png") for k in a) == 7
