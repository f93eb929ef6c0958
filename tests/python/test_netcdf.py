"""The NetCDF file holds the CSVs' numbers and is read by xarray alone."""

import json

import pytest
import xarray as xr

import hps
from conftest import SOURCE_DIR, read_table, run_cli, same_double

CSTR = str(SOURCE_DIR / "models" / "cstr_paper.toml")
MOMENTS = ["mean", "var", "std", "skewness", "kurtosis"]


def assert_equal_to_csv(ds, table, columns):
    assert len(table) == ds.sizes["time"] * ds.sizes["quantity"]
    for k, t in enumerate(ds["time"].values):
        for q, name in enumerate(ds["quantity"].values):
            row = table[(float(t), str(name))]
            for i, c in enumerate(columns):
                assert same_double(float(ds[c].values[k, q]), row[i]), (c, t, name)


@pytest.fixture(scope="module")
def mc_files(tmp_path_factory):
    csv = tmp_path_factory.mktemp("csv")
    nc = tmp_path_factory.mktemp("nc")
    common = ["--method", "mc", "--samples", 40, "--seed", 3, "--dump-samples"]
    run_cli("run", CSTR, *common, "--out", csv)
    run_cli("run", CSTR, *common, "--format", "netcdf", "--out", nc)
    return csv, nc


def test_monte_carlo_file_holds_the_csvs_numbers(mc_files):
    csv, nc = mc_files
    assert not (nc / "moments.csv").exists() and (nc / "summary.json").exists()
    with xr.open_dataset(nc / "result.nc") as ds:
        assert_equal_to_csv(ds, read_table(csv / "moments.csv", MOMENTS), MOMENTS)
        errors = ["mean_se", "var_se", "min", "max"]
        assert_equal_to_csv(ds, read_table(csv / "mc_errors.csv", errors), errors)
        samples = read_table(csv / "samples.csv", ["value"], keys=("sample", "time", "quantity"))
        assert ds["trajectory"].dims == ("sample", "time", "quantity")
        assert len(samples) == ds["trajectory"].size
        for s in ds["sample"].values:
            for k, t in enumerate(ds["time"].values):
                for q, name in enumerate(ds["quantity"].values):
                    value = float(ds["trajectory"].values[s, k, q])
                    assert same_double(value, samples[(int(s), float(t), str(name))][0])
        # θ per sample as coordinates of the trajectories.
        assert "k0" in ds["trajectory"].coords and "dH" in ds["trajectory"].coords
        assert ds.attrs["method"] == "mc" and ds.attrs["seed"] == 3 and ds.attrs["samples"] == 40
        assert ds.attrs["scenario"] == open(CSTR).read()
        assert json.loads(ds.attrs["summary"])["samples"] == 40
        assert ds.attrs["hps_version"] == hps.__version__
        assert list(ds["units"].values) == ["kmol/m^3", "K", "kmol/m^3", "kJ/s"]
        assert "units" in ds.coords  # as in hps's own datasets


def test_trajectories_are_chunked_by_samples_and_compressed(mc_files):
    _, nc = mc_files
    netCDF4 = pytest.importorskip("netCDF4")
    with netCDF4.Dataset(nc / "result.nc") as f:
        v = f.variables["trajectory"]
        assert v.chunking() == [40, 121, 4]
        assert v.filters()["zlib"] and v.filters()["complevel"] == 1


def test_gpc_file_holds_moments_errors_sobol_and_quantiles(tmp_path):
    run_cli("run", CSTR, "--out", tmp_path / "csv", "--surrogate-samples", 2000)
    run_cli("run", CSTR, "--out", tmp_path / "nc", "--surrogate-samples", 2000, "--format", "netcdf")
    csv = tmp_path / "csv"
    with xr.open_dataset(tmp_path / "nc" / "result.nc") as ds:
        columns = MOMENTS + ["mean_error", "var_error"]
        assert_equal_to_csv(ds, read_table(csv / "moments.csv", columns), columns)
        sobol = read_table(csv / "sobol.csv", ["first_order", "total"], keys=("time", "quantity", "parameter"))
        for k, t in enumerate(ds["time"].values):
            for q, name in enumerate(ds["quantity"].values):
                for p, parameter in enumerate(ds["parameter"].values):
                    first, total = sobol[(float(t), str(name), str(parameter))]
                    assert same_double(float(ds["first_order"].values[k, q, p]), first)
                    assert same_double(float(ds["total"].values[k, q, p]), total)
        quantiles = read_table(csv / "quantiles.csv", ["value"], keys=("time", "quantity", "level"))
        assert len(quantiles) == ds["quantile"].size
        for k, t in enumerate(ds["time"].values):
            for q, name in enumerate(ds["quantity"].values):
                for l, level in enumerate(ds["level"].values):
                    assert same_double(float(ds["quantile"].values[k, q, l]),
                                       quantiles[(float(t), str(name), float(level))][0])
        # gPC's nodes: their θ and weights.
        assert ds.sizes["sample"] == 36
        assert abs(float(ds["weight"].sum()) - 1.0) < 1e-12


def test_python_writes_the_programs_file(tmp_path):
    result = hps.run(CSTR, method="mc", samples=40, seed=3, dump_samples=True)
    result.to_netcdf(tmp_path / "py.nc")
    run_cli("run", CSTR, "--method", "mc", "--samples", 40, "--seed", 3, "--dump-samples", "--format", "netcdf",
            "--out", tmp_path / "cli")
    with xr.open_dataset(tmp_path / "py.nc") as a, xr.open_dataset(tmp_path / "cli" / "result.nc") as b:
        for name in ("mean", "var", "mean_se", "trajectory", "k0"):
            assert a[name].values.tobytes() == b[name].values.tobytes()
        # And the same as the dataset Python makes itself.
        ours = result.dataset()
        for name in ("mean", "std", "var_se", "trajectory", "dH"):
            assert a[name].values.tobytes() == ours[name].values.tobytes(), name


def test_merged_shards_write_the_file_of_one_process(tmp_path):
    common = ["--method", "mc", "--samples", 48, "--block-samples", 8, "--dump-samples"]
    run_cli("run", CSTR, *common, "--format", "netcdf", "--out", tmp_path / "one")
    for i in range(2):
        run_cli("run", CSTR, *common, "--shard", f"{i}/2", "--out", tmp_path / f"shard{i}")
    run_cli("merge", tmp_path / "merged", tmp_path / "shard0", tmp_path / "shard1", "--format", "netcdf")
    with xr.open_dataset(tmp_path / "one" / "result.nc") as a, xr.open_dataset(tmp_path / "merged" / "result.nc") as b:
        for name in ("mean", "var", "skewness", "mean_se", "min", "max", "trajectory", "k0", "dH", "sample"):
            assert a[name].values.tobytes() == b[name].values.tobytes(), name
