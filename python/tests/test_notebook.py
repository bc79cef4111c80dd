"""The example notebook runs top to bottom, and says what it found."""

import os
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[2]


def test_the_ride_study_notebook_runs(tmp_path):
    nb = nbformat.read(ROOT / "examples/ride-study.ipynb", as_version=4)
    os.environ["TRUCKRIDE_ROOT"] = str(ROOT)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    printed = "".join(
        o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
    )
    assert "seat+driver 100 kg" in printed
    assert "lowest seat a_w" in printed
    assert (tmp_path / "seat-bump.png").stat().st_size > 1000
    assert (tmp_path / "seat-damping.png").stat().st_size > 1000
