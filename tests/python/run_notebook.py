"""Executes a notebook (nbclient, Debian's python3 kernel) in a temporary
folder of its own and checks that it wrote its figures."""

import os
import shutil
import sys
import tempfile
from pathlib import Path

import nbclient
import nbformat

notebook = Path(sys.argv[1])
os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")  # ipykernel 6 warns of frozen modules otherwise
# The kernel starts in the temporary folder: a relative module path would be lost.
os.environ["PYTHONPATH"] = os.pathsep.join(str(Path(p).resolve()) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p)
folder = Path(tempfile.mkdtemp(prefix="hps_notebook_"))
try:
    nb = nbformat.read(notebook, as_version=4)
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(folder)}}).execute()
    figures = sorted(p.name for p in folder.glob("*.png"))
    print("wrote", ", ".join(figures))
    assert "cstr_bands.png" in figures and "cstr_netcdf_samples.png" in figures, figures
    assert (folder / "cstr_mc.nc").stat().st_size > 0
finally:
    shutil.rmtree(folder, ignore_errors=True)
