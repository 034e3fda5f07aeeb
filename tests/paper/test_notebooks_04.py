"""notebooks/04_actuator_selection.ipynb runs top to bottom in the venv's python3 kernel."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOK = ROOT / "notebooks" / "04_actuator_selection.ipynb"


def test_notebook_is_saved_without_outputs():
    import nbformat

    nb = nbformat.read(NOTEBOOK, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None


def test_notebook_04_runs(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")

    nb = nbformat.read(NOTEBOOK, as_version=4)
    # kernel "python3" is ipykernel's native spec: jupyter_client starts it with sys.executable,
    # i.e. the interpreter running the tests (the venv's); nothing is registered globally
    client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    first = "".join(o.get("text", "") for o in nb.cells[1].outputs if o.output_type == "stream")
    assert first.startswith("python: ")
    assert Path(first.split()[1]).resolve() == Path(sys.executable).resolve()
    for name in ("selection.csv", "selection.png", "identified.urdf", "cli_selection.csv",
                 "cli_identified.urdf"):
        assert (tmp_path / "04_outputs" / name).is_file(), name
