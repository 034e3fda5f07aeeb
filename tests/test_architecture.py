"""The layout's rules, checked on the sources: no folder imports another folder's private names,
and a folder imports only from the folders before it in the flow (README, "Architecture")."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "exopin"


def _folder(module: str) -> str:
    """``exopin.dynamics.regressor`` -> ``dynamics``; top-level modules are their own folder."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _violations() -> list[str]:
    bad = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC.parent).with_suffix("")
        module = ".".join(p for p in rel.parts if p != "__init__")
        here = _folder(module) if path.parent != SRC else module
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            targets: list[tuple[str, str]] = []
            if isinstance(node, ast.ImportFrom) and node.module and node.module.split(".")[0] == "exopin":
                targets = [(node.module, a.name) for a in node.names]
            elif isinstance(node, ast.Import):
                targets = [(a.name, "") for a in node.names if a.name.split(".")[0] == "exopin"]
            for mod, name in targets:
                if _folder(mod) == here:
                    continue
                if any(_private(p) for p in mod.split(".")) or _private(name):
                    bad.append(f"{path.relative_to(SRC)}:{node.lineno}: {mod} {name}".rstrip())
    return bad


@pytest.mark.slow
def test_scanner_sees_a_private_import(tmp_path):
    """The scan can fail: a private import planted in a copy of the tree is reported."""
    import shutil

    global SRC
    copy = tmp_path / "exopin"
    shutil.copytree(SRC, copy, ignore=shutil.ignore_patterns("__pycache__", "data"))
    (copy / "analysis" / "planted.py").write_text("from exopin.dynamics.regressor import _metric_threads\n")
    old, SRC = SRC, copy
    try:
        assert any("planted.py" in v for v in _violations())
    finally:
        SRC = old


@pytest.mark.slow
def test_no_module_imports_a_private_name_of_another_folder():
    assert _violations() == []


ORDER = ("exceptions", "checks", "io", "leg", "dynamics", "analysis", "actuators", "crosscheck", "plots",
         "viewer", "paper", "gait", "explorer", "cli", "__init__", "__main__")
"""The folders (and top-level modules) in the order of the flow design -> ... -> reports (the explorer
after gait: its second tab carries the gait torques' basis)."""
ALLOWED_BACKWARD = {("dynamics", "exopin.analysis.metrics")}
"""The one backward import: the batched engines reduce through the one metric kernel."""


def _backward_imports() -> list[str]:
    bad = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC)
        here = rel.parts[0] if len(rel.parts) > 1 else rel.stem
        if here not in ORDER:
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            mods = []
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("exopin."):
                mods = [node.module]
            elif isinstance(node, ast.Import):
                mods = [a.name for a in node.names if a.name.startswith("exopin.")]
            for mod in mods:
                there = mod.split(".")[1]
                if there in ORDER and ORDER.index(there) > ORDER.index(here) and (here, mod) not in ALLOWED_BACKWARD:
                    bad.append(f"{rel}:{node.lineno}: {here} imports {mod}")
    return bad


def test_folders_import_only_earlier_stages():
    assert _backward_imports() == []


def _undocumented() -> list[str]:
    """Module-level public functions and classes without a docstring (the CLI's add_parser/run excepted)."""
    out = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC)
        if rel.name.startswith("_") and rel.name != "__init__.py":
            continue  # a private module
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if not isinstance(node, (ast.FunctionDef, ast.ClassDef)) or node.name.startswith("_"):
                continue
            if rel.parts[0] == "cli" and node.name in ("add_parser", "run"):
                continue
            if not ast.get_docstring(node):
                out.append(f"{rel}:{node.lineno} {node.name}")
    return out


def test_every_public_function_and_class_has_a_docstring():
    assert _undocumented() == []
