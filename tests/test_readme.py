"""Every shell command of the README runs (issue 17).

The fenced ``bash`` blocks of README.md are parsed line by line and run in order, in
:data:`GROUPS` of blocks, each group in a temporary folder of its own (the main job as a real
process, run once per test run and shared: its output is the suite's ``full_study``, see
``readme_main_job`` in tests/conftest.py; every other single ``exopin`` command through
``exopin.cli.main`` in this process, :func:`conftest.exopin_main`) that holds the files they name (``examples/`` copied from the repository,
``leg.urdf``-style inputs made by earlier commands or by the fixture below). A command fails
the test if it exits non-zero. Left out, each for a stated reason:

- the set-up steps of the first block (``python3.11 -m venv``, ``pip install``,
  ``tools/install_chromium.sh``): they need the network; the rest of those lines runs;
- ``python -m pytest``: this test is part of that run;
- a live server (``--serve``), only where the README's own comment says it is a server.

The Python block ("Python in five lines") runs too.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import exopin_main

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
SETUP = re.compile(r"(^|\s)(python3(\.\d+)? -m venv|\S*pip install|bash tools/install_chromium\.sh)")
PYTEST = re.compile(r"python -m pytest")


def fenced_blocks(text: str, lang: str) -> list[str]:
    """The bodies of the ```lang fenced blocks of a Markdown text."""
    return re.findall(rf"^```{lang}\n(.*?)^```", text, flags=re.S | re.M)


MAIN_JOB = "main-job"
"""The group of the main job (the first bash block)."""
GROUPS = {MAIN_JOB: (0,), "design-and-view": (1, 2, 3, 5, 6, 8, 9), "map": (4,), "engines": (7,),
          "gait": (10,), "identify-and-child": (11, 12)}
"""The README's bash blocks (by index), in groups that each run in a folder of their own (so the
groups can run side by side); a block's commands run in order, later ones reading earlier outputs."""
PROMISED = {MAIN_JOB: ("out/report.html", "out/claims.csv"),
            "design-and-view": ("leg.urdf", "variants/index.csv", "grid_variants/index.csv", "swing.html"),
            "map": ("map.csv", "map_optimum.csv", "map.png"), "engines": ("diff.csv", "validate.md"),
            "gait": (), "identify-and-child": ("id.urdf",)}
"""Files each group's commands promise."""


def readme_commands(text: str | None = None, blocks=None) -> list[tuple[str, str]]:
    """(command, comment) of every line of the README's bash blocks (only ``blocks``, by index, if
    given); comment lines skipped."""
    text = README.read_text(encoding="utf-8") if text is None else text
    out = []
    for i, block in enumerate(fenced_blocks(text, "bash")):
        if blocks is not None and i not in blocks:
            continue
        for line in block.splitlines():
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            words = shlex.shlex(line, posix=True, punctuation_chars=False)
            words.whitespace_split = True
            words.commenters = "#"
            cmd = " ".join(shlex.quote(w) if w != "&&" else w for w in words)
            comment = line.split(" #", 1)[1].strip() if " #" in line else ""
            out.append((cmd, comment))
    return out


def runnable(cmd: str, comment: str) -> tuple[str | None, str]:
    """The part of a README command this test runs (None: none), and why a part is left out."""
    parts = [p.strip() for p in cmd.split("&&")]
    kept, why = [], []
    for p in parts:
        if SETUP.search(p):
            why.append(f"set-up step {p.split()[0]!r} (network)")
        elif PYTEST.search(p):
            why.append("the test suite (this test is part of it)")
        elif "--serve" in p.split():
            if "server" not in comment:
                raise AssertionError(f"README command starts a server but does not say so: {cmd}")
            why.append("a live server")
        else:
            kept.append(p.replace(".venv/bin/", ""))
    return (" && ".join(kept) if kept else None), "; ".join(why)


def test_readme_parsing_finds_the_commands():
    cmds = readme_commands()
    assert len(cmds) >= 20
    assert all(c.split()[0] in ("exopin", "python3.11") for c, _ in cmds), cmds
    # every exopin subcommand the README uses exists
    from exopin.cli import COMMANDS

    used = {c.split()[1] for c, _ in cmds if c.startswith("exopin ")}
    assert used <= set(COMMANDS), used - set(COMMANDS)
    # the set-up line keeps its exopin part; the test-suite line keeps nothing
    first, second = (runnable(*c) for c in cmds[:2])
    assert first[0] == "exopin reproduce -o out --freeswing"
    assert second[0] is None


def test_runnable_refuses_an_unmarked_server():
    with pytest.raises(AssertionError, match="server"):
        runnable("exopin view --serve", "live viewer")
    assert runnable("exopin view --serve", "a server")[0] is None


def _inputs(folder: Path, exe_dir: Path) -> None:
    """The files the README's commands read but do not make."""
    import numpy as np

    from exopin.dynamics.trajectory import PaperSwing
    from exopin.leg.design import EXOROBOWALKER
    from exopin.leg.urdf import write_urdf

    shutil.copytree(ROOT / "examples", folder / "examples")
    for name, d in (("a", EXOROBOWALKER), ("b", EXOROBOWALKER.with_ratio(50)), ("c", EXOROBOWALKER.with_ratio(100)),
                    ("leg", EXOROBOWALKER.with_ratio(50))):  # leg.urdf: for the groups that do not make it
        write_urdf(d, folder / f"{name}.urdf")
    (folder / "grid.toml").write_text("[grid]\nratio = [30, 50]\nthigh = {start = 0.3, stop = 0.5, num = 3}\n")
    s = PaperSwing().sample(4.0, 64)
    rows = ["t,q_hip,q_knee"] + [f"{float(t)!r},{float(a)!r},{float(b)!r}" for t, (a, b) in zip(s.t, s.q)]
    (folder / "recorded.csv").write_text("\n".join(rows) + "\n")
    shutil.copy(ROOT / "examples" / "swing_log.csv", folder / "bench.csv")
    shutil.copy(ROOT / "examples" / "fig10_actuators.toml", folder / "my.toml")
    assert np.isfinite(s.q).all()
    # a ```toml block of the README is the file the text names just before it (e.g. my_device.toml)
    text = README.read_text(encoding="utf-8")
    for m in re.finditer(r"^```toml\n(.*?)^```", text, flags=re.S | re.M):
        names = re.findall(r"([\w.-]+\.toml)", text[max(0, m.start() - 600):m.start()])
        if names and not (folder / names[-1]).exists():
            (folder / names[-1]).write_text(m.group(1), encoding="utf-8")


def test_readme_groups_cover_every_bash_block_once():
    """A new bash block of the README must join a group (or it would never run)."""
    count = len(fenced_blocks(README.read_text(encoding="utf-8"), "bash"))
    assert sorted(i for g in GROUPS.values() for i in g) == list(range(count))
    assert set(PROMISED) == set(GROUPS)


def run_group(group: str, folder: Path, exe_dir: Path) -> dict:
    """Run the README commands of ``group`` in ``folder`` (filled by :func:`_inputs` first), as the
    test does: ``{"ran": commands run, "failures": [...], "left_out": [...]}``."""
    _inputs(folder, exe_dir)
    env = dict(os.environ)
    env.pop("PYTHONWARNINGS", None)
    env["PATH"] = f"{exe_dir}{os.pathsep}{env.get('PATH', '')}"
    env["MPLBACKEND"] = "Agg"
    failures, ran, left_out = [], 0, []
    for cmd, comment in readme_commands(blocks=GROUPS[group]):
        part, why = runnable(cmd, comment)
        if why:
            left_out.append(f"{cmd} -> {why}")
        if part is None:
            continue
        words = shlex.split(part)
        if group != MAIN_JOB and words[0] == "exopin" and "&&" not in words:
            r = exopin_main(words[1:], folder)  # in this process: no Python start-up per command
        else:  # the main job as a real process, as a user runs it
            r = subprocess.run(["bash", "-c", part], cwd=folder, env=env, capture_output=True, timeout=900,
                               stdin=subprocess.DEVNULL)
        ran += 1
        if r.returncode != 0:
            failures.append(f"{part}\n  exit {r.returncode}: {r.stderr.decode(errors='replace').strip()[-800:]}")
    return {"ran": ran, "failures": failures, "left_out": left_out}


@pytest.mark.slow
@pytest.mark.parametrize("group", list(GROUPS))
def test_every_readme_command_runs(group, tmp_path, exopin_exe, request):
    """Each group's commands in a folder of its own; the main job's is the suite's shared run of it
    (``readme_main_job`` of tests/conftest.py, which runs it through :func:`run_group` too, once per
    test run: its output is also the suite's ``full_study``)."""
    if group == MAIN_JOB:
        job = request.getfixturevalue("readme_main_job")
        folder, result = job.folder, job.result
    else:
        folder, result = tmp_path, run_group(group, tmp_path, Path(exopin_exe).parent)
    assert not result["failures"], "README commands that fail:\n" + "\n".join(result["failures"])
    assert result["ran"] >= len(GROUPS[group])
    for name in PROMISED[group]:  # what the commands promise exists
        assert (folder / name).is_file(), name


@pytest.mark.slow
def test_readme_python_block_runs(tmp_path):
    """Each Python block, in a fresh interpreter, in a folder with the files the blocks read
    (leg.urdf, leg.xml: made through ``exopin.cli.main`` in this process)."""
    blocks = fenced_blocks(README.read_text(encoding="utf-8"), "python")
    assert blocks
    for args in (("urdf", "-o", "leg.urdf"), ("mjcf", "-o", "leg.xml")):
        r = exopin_main(args, tmp_path)
        assert r.returncode == 0, r.stderr.decode()
    for code in blocks:
        r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, timeout=300,
                           env={**os.environ, "MPLBACKEND": "Agg"})
        assert r.returncode == 0, r.stderr.decode()


def test_every_public_name_is_in_the_readme():
    """Each name of ``exopin``'s public API is mentioned in the README."""
    import exopin

    text = README.read_text(encoding="utf-8")
    missing = [n for n in exopin.__all__ if not n.startswith("_") and not re.search(rf"\b{re.escape(n)}\b", text)]
    assert missing == []
