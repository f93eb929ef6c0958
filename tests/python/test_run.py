"""Studies from Python give the program's numbers bit for bit, as xarray
datasets over the engine's memory."""

import json

import numpy as np
import pytest

import hps
from conftest import read_table, run_cli, same_double

MOMENTS = ["mean", "var", "std", "skewness", "kurtosis"]


def assert_table_equals(dataset, table, columns, names):
    assert len(table) == dataset.sizes["time"] * dataset.sizes["quantity"]
    for k, t in enumerate(dataset["time"].values):
        for q, name in enumerate(dataset["quantity"].values):
            row = table[(float(t), name)]
            for column, variable in zip(columns, names):
                value = float(dataset[variable].values[k, q])
                assert same_double(value, row[columns.index(column)]), (variable, t, name, value, row)


@pytest.fixture(scope="module")
def gpc_pair(tmp_path_factory, cstr_paper_path):
    folder = tmp_path_factory.mktemp("cli_gpc")
    run_cli("run", cstr_paper_path, "--method", "gpc", "--out", folder)
    return hps.run(cstr_paper_path, method="gpc"), folder


@pytest.fixture(scope="module")
def cstr_paper_path():
    from conftest import SOURCE_DIR
    return str(SOURCE_DIR / "models" / "cstr_paper.toml")


def test_gpc_moments_equal_the_programs_bit_for_bit(gpc_pair):
    result, folder = gpc_pair
    columns = MOMENTS + ["mean_error", "var_error"]
    assert_table_equals(result.moments, read_table(folder / "moments.csv", columns), columns, columns)


def test_gpc_sobol_and_quantiles_equal_the_programs(gpc_pair):
    result, folder = gpc_pair
    sobol = read_table(folder / "sobol.csv", ["first_order", "total"], keys=("time", "quantity", "parameter"))
    ds = result.sobol
    assert list(ds["parameter"].values) == ["k0", "dH"]
    for k, t in enumerate(ds["time"].values):
        for q, name in enumerate(ds["quantity"].values):
            for p, parameter in enumerate(ds["parameter"].values):
                first, total = sobol[(float(t), name, parameter)]
                assert same_double(float(ds["first_order"].values[k, q, p]), first)
                assert same_double(float(ds["total"].values[k, q, p]), total)
    quantiles = read_table(folder / "quantiles.csv", ["value"], keys=("time", "quantity", "level"))
    qs = result.quantiles
    for k, t in enumerate(qs["time"].values):
        for q, name in enumerate(qs["quantity"].values):
            for l, level in enumerate(qs["level"].values):
                assert same_double(float(qs["quantile"].values[k, q, l]), quantiles[(float(t), name, float(level))][0])


def test_summary_is_summary_json_but_for_the_timings(gpc_pair):
    result, folder = gpc_pair
    cli = json.loads((folder / "summary.json").read_text())
    ours = result.summary
    timing = {"wall_seconds", "cpu_seconds", "samples_per_second", "mean_closed_loop_seconds", "threads"}
    assert {k: v for k, v in ours.items() if k not in timing} == {k: v for k, v in cli.items() if k not in timing}


def test_tables_are_views_of_the_results_memory(gpc_pair):
    result, _ = gpc_pair
    mean = result.moments["mean"].values
    assert np.shares_memory(mean, result._native.table("mean"))
    assert not mean.flags.writeable



def test_arrays_keep_the_result_alive(cstr_paper_path):
    import gc
    result = hps.run(cstr_paper_path, method="mc", samples=16)
    expected = result.moments["var"].values.copy()
    table = result.moments["var"].values
    del result
    gc.collect()
    assert table.tobytes() == expected.tobytes()


def test_units_and_scenario_are_attributes(gpc_pair, cstr_paper_path):
    result, _ = gpc_pair
    m = result.moments
    assert list(m["units"].values) == ["kmol/m^3", "K", "kmol/m^3", "kJ/s"]
    assert m["time"].attrs["units"] == "min"
    assert m.attrs["scenario"] == open(cstr_paper_path).read()
    assert m.attrs["method"] == "gpc"


def test_monte_carlo_with_samples_equals_the_program(tmp_path, cstr_paper_path):
    args = dict(method="mc", samples=48, seed=7, sampling="lhs", threads=2)
    run_cli("run", cstr_paper_path, "--method", "mc", "--samples", 48, "--seed", 7, "--sampling", "lhs", "--threads", 2,
            "--dump-samples", "--out", tmp_path)
    result = hps.run(cstr_paper_path, dump_samples=True, **args)
    assert_table_equals(result.moments, read_table(tmp_path / "moments.csv", MOMENTS), MOMENTS, MOMENTS)
    errors = ["mean_se", "var_se", "min", "max"]
    assert_table_equals(result.mc_errors, read_table(tmp_path / "mc_errors.csv", errors), errors, errors)
    samples = read_table(tmp_path / "samples.csv", ["value"], keys=("sample", "time", "quantity"))
    ds = result.samples
    assert ds.sizes["sample"] == 48
    assert list(ds["sample"].values) == list(range(48))
    for s in range(48):
        for k, t in enumerate(ds["time"].values):
            for q, name in enumerate(ds["quantity"].values):
                assert same_double(float(ds["trajectory"].values[s, k, q]), samples[(s, float(t), name)][0])
    # θ per sample: the uncertain ones spread, the others would stay at their values.
    assert ds["k0"].values.std() > 0 and ds["dH"].values.std() > 0


def test_one_thread_and_two_give_the_same_bits(cstr_paper_path):
    a = hps.run(cstr_paper_path, method="mc", samples=40, threads=1)
    b = hps.run(cstr_paper_path, method="mc", samples=40, threads=2)
    assert (a.moments["mean"].values.tobytes() == b.moments["mean"].values.tobytes())


def test_options_on_a_changed_scenario_are_the_programs_on_the_changed_file(tmp_path, cstr_paper_path):
    s = hps.load(cstr_paper_path)
    with pytest.raises(hps.ScenarioError, match="study.gpc.points: too few nodes for order 5"):
        s["study.gpc.points"] = [4, 4]
    s.update({"study.gpc.points": [4, 4], "study.gpc.order": 3})
    changed = tmp_path / "changed.toml"
    changed.write_text(s.text)
    run_cli("run", changed, "--out", tmp_path / "out", "--surrogate-samples", 0)
    result = hps.run(s, surrogate_samples=0)
    assert result.summary["samples"] == 16
    columns = MOMENTS + ["mean_error", "var_error"]
    assert_table_equals(result.moments, read_table(tmp_path / "out" / "moments.csv", columns), columns, columns)


def test_an_option_the_method_does_not_use_is_refused_by_its_keyword(cstr_paper_path):
    with pytest.raises(ValueError, match=r"samples \(study.mc.samples\): a Monte Carlo setting, which a gPC"):
        hps.run(cstr_paper_path, method="gpc", samples=100)
    with pytest.raises(ValueError, match=r"kinks \(study.gpc.algorithm = kinks\): a gPC setting"):
        hps.run(cstr_paper_path, method="mc", samples=20, kinks=True)


def test_out_writes_the_programs_files(tmp_path, cstr_paper_path):
    result = hps.run(cstr_paper_path, method="mc", samples=32, out=tmp_path / "py")
    run_cli("run", cstr_paper_path, "--method", "mc", "--samples", 32, "--out", tmp_path / "cli")
    assert result.folder == str(tmp_path / "py")
    for name in ("moments.csv", "mc_errors.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    assert not (tmp_path / "py" / "checkpoint.hpsstate").exists()


def test_progress_callback_sees_every_sample(cstr_paper_path):
    seen = []
    hps.run(cstr_paper_path, method="mc", samples=24, progress=lambda done, total, failed: seen.append((done, total)))
    assert seen[-1] == (24, 24)
    assert all(total == 24 for _, total in seen)


def test_simulate_is_one_closed_loop(cstr_paper_path):
    ds = hps.simulate(cstr_paper_path, theta={"k0": 7.0e10})
    assert ds.sizes["time"] == 121
    assert float(ds["theta"].sel(parameter="k0")) == 7.0e10
    assert ds.attrs["failed"] == 0
    # The MPC steers the deviations to zero.
    assert abs(float(ds["value"].sel(quantity="CA").values[-1])) < abs(float(ds["value"].sel(quantity="CA").values[0]))


def test_compare_runs_both_methods(cstr_paper_path, tmp_path):
    c = hps.compare(cstr_paper_path, mc_samples=64, surrogate_samples=0, out=tmp_path)
    assert (tmp_path / "gpc" / "moments.csv").exists() and (tmp_path / "mc" / "mc_errors.csv").exists()
    assert c.gpc.method == "gpc" and c.mc.method == "mc"
    assert c.mc.summary["samples"] == 64
    assert [g["quantity"] for g in c.gaps] == ["CA", "T", "u1", "u2"]


def test_progress_true_draws_a_tqdm_bar(cstr_paper_path, capsys):
    pytest.importorskip("tqdm")
    hps.run(cstr_paper_path, method="mc", samples=16, progress=True)
    assert "16/16" in capsys.readouterr().err


def test_out_with_netcdf_writes_result_nc(tmp_path, cstr_paper_path):
    import xarray as xr
    result = hps.run(cstr_paper_path, method="mc", samples=16, out=tmp_path, format="netcdf")
    assert not (tmp_path / "moments.csv").exists()
    with xr.open_dataset(tmp_path / "result.nc") as ds:
        assert ds["var"].values.tobytes() == result.moments["var"].values.tobytes()


def test_scenario_from_text_runs_like_its_file(cstr_paper_path):
    text = open(cstr_paper_path).read()
    a = hps.run(hps.loads(text, source=cstr_paper_path), method="mc", samples=16)
    b = hps.run(cstr_paper_path, method="mc", samples=16)
    assert a.moments["mean"].values.tobytes() == b.moments["mean"].values.tobytes()


def test_monte_carlo_sobol_indices_carry_the_programs_intervals(tmp_path, cstr_paper_path):
    folder = tmp_path / "cli_sobol"
    run_cli("run", cstr_paper_path, "--method", "mc", "--samples", "30", "--sobol", "--out", folder)
    sobol = hps.run(cstr_paper_path, method="mc", samples=30, sobol=True).sobol
    kinds = ["first_order", "total", "first_order_low", "first_order_high", "total_low", "total_high"]
    table = read_table(folder / "sobol.csv", kinds, keys=("time", "quantity", "parameter"))
    assert len(table) == sobol.sizes["time"] * sobol.sizes["quantity"] * sobol.sizes["parameter"]
    for (t, q, p), row in table.items():
        for kind, value in zip(kinds, row):
            assert same_double(float(sobol[kind].sel(time=t, quantity=q, parameter=p)), value), (kind, t, q, p)
