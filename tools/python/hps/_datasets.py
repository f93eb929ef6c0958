"""A study's numbers as xarray datasets, with the names of the NetCDF file
`hps run --format netcdf` writes (docs/python.md, "NetCDF layout")."""

import json

import numpy as np

from . import _hps


def _xarray():
    # xarray (with pandas) takes seconds to import: only results that are
    # looked at as datasets pay for it.
    import xarray
    return xarray


class Result:
    """A finished study. Its tables are xarray datasets over the engine's
    memory where the engine holds them as one block (moments, errors):
    ``result.moments["mean"].values`` is the Result's own array (read-only),
    no copy."""

    def __init__(self, native, scenario):
        self._native = native
        self.scenario = scenario

    @property
    def method(self):
        return self._native.method

    @property
    def folder(self):
        """Where its files were written (run(..., out=...)), or None."""
        return self._native.folder or None

    @property
    def summary(self):
        """The summary.json document as a dict."""
        return json.loads(self._native.summary_json())

    def _coords(self):
        n = self._native
        return {
            "time": ("time", n.times, {"units": n.time_unit}),
            "quantity": ("quantity", np.array(n.quantities, dtype=object)),
            "units": ("quantity", np.array(n.units, dtype=object)),
        }

    def _attrs(self):
        n = self._native
        return {
            "hps_version": _hps.__version__,
            "method": n.method,
            "seed": n.seed,
            "scenario": n.scenario_text,
            "scenario_source": n.scenario_source,
        }

    def _table(self, name):
        return (("time", "quantity"), self._native.table(name))

    @property
    def moments(self):
        """(time, quantity): mean, var, std, skewness, kurtosis, and
        mean_error, var_error: gPC's estimated errors, or Monte Carlo's
        standard errors."""
        n = self._native
        data = {name: self._table(name) for name in ("mean", "var")}
        data["std"] = (("time", "quantity"), np.sqrt(n.table("var")))
        data["skewness"] = self._table("skewness")
        data["kurtosis"] = self._table("kurtosis")
        if n.has_table("mean_error"):
            data["mean_error"] = self._table("mean_error")
            data["var_error"] = self._table("var_error")
        elif n.has_table("mean_se"):
            data["mean_error"] = self._table("mean_se")
            data["var_error"] = self._table("var_se")
        return _xarray().Dataset(data, coords=self._coords(), attrs=self._attrs())

    @property
    def mc_errors(self):
        """Monte Carlo (time, quantity): mean_se, var_se, min, max (mc_errors.csv)."""
        n = self._native
        if not n.has_table("mean_se"):
            raise ValueError("a gPC study has no Monte Carlo standard errors (see moments' mean_error, var_error)")
        return _xarray().Dataset({name: self._table(name) for name in ("mean_se", "var_se", "min", "max")},
                          coords=self._coords(), attrs=self._attrs())

    @property
    def sobol(self):
        """(time, quantity, parameter): first_order, total; a Monte Carlo
        study with sobol=True adds the bounds of their bootstrap intervals,
        first_order_low, first_order_high, total_low, total_high."""
        n = self._native
        if not n.parameters or not n.has_sobol:
            raise ValueError("Sobol indices come from a gPC study or a Monte Carlo study with sobol=True")
        dims = ("time", "quantity", "parameter")
        kinds = ["first_order", "total"]
        if n.has_sobol_intervals:
            kinds += ["first_order_low", "first_order_high", "total_low", "total_high"]
        return _xarray().Dataset({k: (dims, n.sobol(k)) for k in kinds},
                                 coords={**self._coords(), "parameter": list(n.parameters)}, attrs=self._attrs())

    @property
    def quantiles(self):
        """gPC (time, quantity, level): the surrogate's quantiles."""
        n = self._native
        return _xarray().Dataset({"quantile": (("time", "quantity", "level"), n.quantiles())},
                          coords={**self._coords(), "level": list(n.quantile_levels)}, attrs=self._attrs())

    @property
    def samples(self):
        """(sample, time, quantity): each kept sample's trajectory (Monte
        Carlo with dump_samples=True; gPC: its nodes), with each sample's θ
        as coordinates (one per model parameter) and, for gPC, its weight."""
        n = self._native
        coords = {**self._coords(), "sample": ("sample", n.sample_index())}
        theta = n.sample_theta()
        for j, name in enumerate(n.theta_names):
            coords[name] = ("sample", theta[:, j])
        data = {}
        if n.has_trajectories:
            data["trajectory"] = (("sample", "time", "quantity"), n.sample_values())
        if n.method == "gpc":
            data["weight"] = ("sample", n.sample_weight())
        return _xarray().Dataset(data, coords=coords, attrs=self._attrs())

    def dataset(self):
        """Everything in one dataset, as the NetCDF file holds it."""
        n = self._native
        parts = [self.moments.drop_vars(["mean_error", "var_error"], errors="ignore")]
        if n.has_table("mean_error"):
            parts.append(_xarray().Dataset({k: self._table(k) for k in ("mean_error", "var_error")}))
        if n.has_table("mean_se"):
            parts.append(self.mc_errors)
        if n.parameters and n.has_sobol:
            parts.append(self.sobol[["first_order", "total"]])
        if n.quantile_levels:
            parts.append(self.quantiles)
        if n.sample_count:
            parts.append(self.samples)
        ds = _xarray().merge(parts, combine_attrs="override")
        ds.attrs = self._attrs()
        return ds

    def write(self, folder, format="csv"):
        """Writes the files `hps run --out FOLDER --format FORMAT` writes."""
        self._native.write(str(folder), format)

    def to_netcdf(self, path):
        """Writes one NetCDF-4 file, the one `hps run --format netcdf` writes."""
        self._native.to_netcdf(str(path))

    def __repr__(self):
        n = self._native
        return f"<hps.Result {n.method} of {n.scenario_source}: {len(n.times)} instants, quantities {', '.join(n.quantities)}>"


class Comparison:
    """A gPC study beside a Monte Carlo one of the same scenario."""

    def __init__(self, gpc, mc, gaps):
        self.gpc = gpc
        self.mc = mc
        self.gaps = gaps  # per quantity: largest |gPC - MC| of mean and variance, MC standard errors

    def __repr__(self):
        return f"<hps.Comparison gPC vs Monte Carlo: {len(self.gaps)} quantities>"
