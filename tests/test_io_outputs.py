"""Issue 12, class 1 (data loss), in the shared mechanism exopin.io.

* a character device or FIFO is written directly: it stays a device node or FIFO;
* a symlink is followed: its target gets the new bytes, the link stays a link;
* temp files carry the writer's PID and are removed only when that process is gone;
* :func:`plan_outputs` refuses two outputs on one file and an output that is an input
  (by resolved path and by inode), before any work;
* no table with NaN/inf is written; manifests are verified by size and hash.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import threading

import numpy as np
import pandas as pd
import pytest

from exopin.exceptions import NonFiniteError, OutputError
from exopin.io import (
    NAME_MAX,
    TMP_PREFIX,
    atomic_write,
    check_output_path,
    file_digest,
    plan_outputs,
    remove_stale_temps,
    table_bytes,
    verify_digest,
    write_table,
)


def _temps(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(TMP_PREFIX))


def _null_device(path):
    """A character device node like /dev/null (1, 3) at ``path``; skip where mknod is not allowed."""
    try:
        os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    except (PermissionError, OSError) as e:
        pytest.skip(f"cannot make a device node here: {e}")
    return path


def test_device_node_is_written_directly(tmp_path):
    dev = _null_device(tmp_path / "null")
    atomic_write(dev, b"x" * 5000)
    assert stat.S_ISCHR(os.stat(dev).st_mode), "the device node was replaced by a file"
    assert _temps(tmp_path) == []
    write_table(pd.DataFrame({"a": [1.0]}), dev)
    assert stat.S_ISCHR(os.stat(dev).st_mode)


def test_fifo_is_written_directly(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()))
    reader.start()
    atomic_write(fifo, b"through the pipe")
    reader.join(10)
    assert not reader.is_alive()
    assert got == [b"through the pipe"]
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert _temps(tmp_path) == []


def test_symlink_is_followed_and_stays_a_link(tmp_path):
    real = tmp_path / "real.urdf"
    real.write_bytes(b"old")
    link = tmp_path / "link.urdf"
    link.symlink_to("real.urdf")
    atomic_write(link, b"new")
    assert link.is_symlink() and os.readlink(link) == "real.urdf"
    assert real.read_bytes() == b"new"
    assert _temps(tmp_path) == []


def test_symlink_into_another_folder(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    target = tmp_path / "b" / "t.csv"
    target.write_bytes(b"old")
    link = tmp_path / "a" / "l.csv"
    link.symlink_to(target)
    atomic_write(link, b"new")
    assert link.is_symlink() and target.read_bytes() == b"new"
    assert _temps(tmp_path / "a") == [] and _temps(tmp_path / "b") == []


def test_dangling_symlink_creates_its_target(tmp_path):
    link = tmp_path / "l.txt"
    link.symlink_to("made.txt")
    atomic_write(link, "hello")
    assert link.is_symlink() and (tmp_path / "made.txt").read_text() == "hello"


def test_symlink_to_a_folder_is_refused(tmp_path):
    (tmp_path / "d").mkdir()
    (tmp_path / "l").symlink_to("d")
    with pytest.raises(OutputError, match="folder"):
        atomic_write(tmp_path / "l", b"x")


def test_temp_file_carries_the_writers_pid(tmp_path, monkeypatch):
    seen = []
    real_replace = os.replace

    def spy(src, dst):
        seen.append(os.path.basename(src))
        return real_replace(src, dst)

    monkeypatch.setattr(os, "replace", spy)
    atomic_write(tmp_path / "x.csv", b"1")
    assert seen and seen[0].startswith(f"{TMP_PREFIX}{os.getpid()}-")


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_stale_temps_of_dead_writers_are_removed_live_ones_kept(tmp_path):
    dead = tmp_path / f"{TMP_PREFIX}{_dead_pid()}-abc.csv"
    dead.write_bytes(b"partial")
    old_style = tmp_path / f"{TMP_PREFIX}abcdef.csv"  # no PID: an older exopin's leftover
    old_style.write_bytes(b"partial")
    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        live = tmp_path / f"{TMP_PREFIX}{child.pid}-xyz.csv"
        live.write_bytes(b"being written")
        mine = tmp_path / f"{TMP_PREFIX}{os.getpid()}-mine.csv"
        mine.write_bytes(b"being written")
        assert remove_stale_temps(tmp_path) == 2
        assert not dead.exists() and not old_style.exists()
        assert live.exists() and mine.exists(), "a running writer's temp file was removed"
    finally:
        child.kill()
        child.wait()
    assert remove_stale_temps(tmp_path) == 1  # the child is gone now
    assert not live.exists() and mine.exists()


def test_a_write_cleans_dead_writers_temps_in_its_folder(tmp_path):
    """Any later run removes a killed writer's leftover where it writes (not only reproduce/variants)."""
    sub = tmp_path / "fresh"
    sub.mkdir()
    dead = sub / f"{TMP_PREFIX}{_dead_pid()}-k.csv"
    dead.write_bytes(b"partial")
    atomic_write(sub / "out.csv", b"1")
    assert not dead.exists()


def test_check_output_path_refuses_too_long_names(tmp_path):
    with pytest.raises(OutputError, match="too long"):
        check_output_path(tmp_path / ("a" * (NAME_MAX + 1)))
    check_output_path(tmp_path / ("a" * NAME_MAX))


@pytest.mark.parametrize("bad", [None, 3, b"x.csv", 1.5])
def test_check_output_path_refuses_non_paths(bad):
    with pytest.raises(OutputError, match="path"):
        check_output_path(bad)


# -- plan_outputs -----------------------------------------------------------------------------


def test_plan_outputs_accepts_distinct_paths(tmp_path):
    plan = plan_outputs({"output": tmp_path / "a.csv", "plot": tmp_path / "a.png", "none": None},
                        inputs={"URDF": tmp_path / "leg.urdf"})
    assert set(plan) == {"output", "plot"}


def test_plan_outputs_refuses_the_same_path_twice(tmp_path):
    with pytest.raises(OutputError, match="same file"):
        plan_outputs({"output": tmp_path / "m.png", "plot": tmp_path / "m.png"})
    (tmp_path / "sub").mkdir()
    with pytest.raises(OutputError, match="same file"):
        plan_outputs({"output": tmp_path / "m.png", "plot": str(tmp_path / "sub" / ".." / "m.png")})


def test_plan_outputs_refuses_a_symlink_to_another_output(tmp_path):
    (tmp_path / "l.csv").symlink_to("t.csv")
    with pytest.raises(OutputError, match="same file"):
        plan_outputs({"output": tmp_path / "t.csv", "table": tmp_path / "l.csv"})


def test_plan_outputs_refuses_an_input(tmp_path):
    src = tmp_path / "a.urdf"
    src.write_text("<robot/>")
    with pytest.raises(OutputError, match="input"):
        plan_outputs({"output": src}, inputs={"URDF": src})
    (tmp_path / "link.urdf").symlink_to("a.urdf")
    with pytest.raises(OutputError, match="input"):
        plan_outputs({"output": tmp_path / "link.urdf"}, inputs={"URDF": src})
    os.link(src, tmp_path / "hard.urdf")
    with pytest.raises(OutputError, match="input"):
        plan_outputs({"output": tmp_path / "hard.urdf"}, inputs={"URDF": src})
    assert src.read_text() == "<robot/>"


def test_plan_outputs_allows_a_device_twice(tmp_path):
    dev = _null_device(tmp_path / "null")
    plan_outputs({"output": dev, "table": dev})


def test_plan_outputs_refuses_an_input_file_as_output_folder(tmp_path):
    f = tmp_path / "grid.toml"
    f.write_text("")
    with pytest.raises(OutputError, match="input"):
        plan_outputs({}, inputs={"grid": f}, folders={"output": f})


# -- nothing non-finite is written ------------------------------------------------------------


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_no_table_with_nan_or_inf_is_written(tmp_path, bad):
    df = pd.DataFrame({"omega": [1.0, 2.0], "magnitude_db": [0.5, bad]})
    with pytest.raises(NonFiniteError, match="magnitude_db"):
        write_table(df, tmp_path / "t.csv")
    assert not (tmp_path / "t.csv").exists() and _temps(tmp_path) == []
    with pytest.raises(NonFiniteError):
        table_bytes(df)


def test_allow_nan_keeps_empty_cells_but_never_inf(tmp_path):
    ok = pd.DataFrame({"omega_min": [1.0, np.nan]})
    assert table_bytes(ok, allow_nan=True).splitlines()[1] == b"1.0"
    with pytest.raises(NonFiniteError):
        table_bytes(pd.DataFrame({"x": [np.inf]}), allow_nan=True)


# -- manifests are verified by size and hash --------------------------------------------------


def test_verify_digest_catches_truncation_and_change(tmp_path):
    p = tmp_path / "fig.png"
    p.write_bytes(b"0123456789" * 100)
    rec = file_digest(p)
    assert verify_digest(p, rec)
    p.write_bytes(b"0123456789" * 50)
    assert not verify_digest(p, rec)
    p.write_bytes(b"9123456789" + b"0123456789" * 99)  # same size, other bytes
    assert not verify_digest(p, rec)
    assert not verify_digest(tmp_path / "missing.png", rec)
    assert not verify_digest(p, None) and not verify_digest(p, "junk")
