"""NetCDF against CSV for a Monte Carlo study's kept samples: file size and
write time of the same Result (BENCHMARKS.md, "Python module and NetCDF").

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_netcdf.py [samples]
"""

import os
import sys
import tempfile
import time
from pathlib import Path

import xarray as xr

import hps

root = Path(__file__).resolve().parents[1]
samples = int(sys.argv[1]) if len(sys.argv) > 1 else 30000
start = time.perf_counter()
result = hps.run(root / "models" / "cstr_paper.toml", method="mc", samples=samples, dump_samples=True)
print(f"study: {samples} samples in {time.perf_counter() - start:.1f} s")
with tempfile.TemporaryDirectory() as folder:
    folder = Path(folder)
    timings = {}
    for fmt in ("csv", "netcdf"):
        start = time.perf_counter()
        result.write(folder / fmt, format=fmt)
        timings[fmt] = time.perf_counter() - start
    csv_bytes = (folder / "csv" / "samples.csv").stat().st_size
    csv_all = sum(p.stat().st_size for p in (folder / "csv").glob("*.csv"))
    nc_bytes = (folder / "netcdf" / "result.nc").stat().st_size
    with xr.open_dataset(folder / "netcdf" / "result.nc") as ds:
        assert (ds["mean"].values == result.moments["mean"].values).all()
        start = time.perf_counter()
        ds["trajectory"].load()
        read = time.perf_counter() - start
    print(f"samples.csv {csv_bytes / 1e6:.1f} MB (all CSVs {csv_all / 1e6:.1f} MB), written with the other CSVs in "
          f"{timings['csv']:.2f} s")
    print(f"result.nc   {nc_bytes / 1e6:.1f} MB, written in {timings['netcdf']:.2f} s; "
          f"xarray reads the trajectories in {read:.2f} s")
    print(f"ratio: {csv_bytes / nc_bytes:.1f}x smaller, {timings['csv'] / timings['netcdf']:.1f}x faster")
