"""Studies from Python: hps.run, hps.simulate, hps.compare."""

import numpy as np

from . import _hps
from ._datasets import Comparison, Result
from ._scenario import as_scenario


def _option_text(name, value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple, np.ndarray)):
        return " ".join(_option_text(name, v) for v in value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _progress_callback(progress, unit="sample"):
    """None/False: none; True: a tqdm bar counting `unit`s where tqdm is
    installed (else none); a callable: called with (done, total, failed)."""
    if progress is None or progress is False:
        return None, None
    if callable(progress):
        return progress, None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, None
    bar = tqdm(unit=unit)

    def update(done, total, failed):
        bar.total = total
        bar.n = done
        bar.set_postfix(failed=failed, refresh=False)
        bar.refresh()

    return update, bar


def run(scenario, progress=None, **options):
    """Runs a study of a Scenario (or a scenario file's path) and returns its
    Result. Keyword arguments are `hps run`'s options with _ for -:
    method, samples, seed, sampling, order, points, grid, level, tolerance,
    max_runs, kinks, points_along, points_across, threads, solver,
    dump_samples, surrogate_samples, block_samples, out, resume,
    checkpoint_seconds, format. Their checks and defaults are the program's,
    and so are the numbers, bit for bit. With out=FOLDER the program's files
    are written there too, and a checkpoint while the study runs: Ctrl-C
    (KeyboardInterrupt) stops the study within about a second and keeps it,
    and resume=True continues it."""
    s = as_scenario(scenario)
    named = [(name, _option_text(name, value)) for name, value in options.items()]
    callback, bar = _progress_callback(progress)
    try:
        native = _hps.run(s._native, named, None if callback is None else (lambda p: callback(*p)))
    finally:
        if bar is not None:
            bar.close()
    return Result(native, s)


def simulate(scenario, theta=None, solver=None):
    """One closed loop at the nominal parameters (or those of `theta`, a dict
    of name to value), as `hps simulate`: a dataset of the states
    (deviation coordinates) and inputs over time."""
    s = as_scenario(scenario)
    import xarray as xr
    r = _hps.simulate(s._native, dict(theta or {}), solver or "")
    values = np.vstack([r["states"], r["inputs"]]).T
    ds = xr.Dataset({"value": (("time", "quantity"), values)},
                    coords={"time": r["times"], "quantity": s.quantities,
                            "parameter": s.parameters, "theta": ("parameter", r["theta"])},
                    attrs={"failed": int(r["failed"]), "failure": r["failure"], "solves": r["solves"],
                           "scenario": s.text, "scenario_source": s.source})
    return ds


def compare(scenario, mc_samples=None, progress=None, **options):
    """A gPC study and a Monte Carlo one (mc_samples, default the
    scenario's) with the same other options, as `hps compare`; returns a
    Comparison with both Results and the moments' largest gaps."""
    options.pop("method", None)
    out = options.pop("out", None)
    gpc_options, mc_options = dict(options), dict(options)
    if out is not None:  # as `hps compare --out DIR`: DIR/gpc and DIR/mc
        gpc_options["out"], mc_options["out"] = f"{out}/gpc", f"{out}/mc"
    gpc = run(scenario, progress=progress, method="gpc", **gpc_options)
    if mc_samples is not None:
        mc_options["samples"] = mc_samples
    mc = run(scenario, progress=progress, method="mc", **mc_options)
    return Comparison(gpc, mc, moment_gaps(gpc, mc))


def moment_gaps(reference, other):
    """How far two studies' moments are apart, per quantity, as `hps
    compare` reports it (engine/uq/analysis/moment_comparison.hpp): the largest gap
    of mean and variance over time and when, the Monte Carlo standard error
    there, the largest gap in standard errors (max_mean_z, max_variance_z;
    instants below the noise floor skipped) and gPC's estimated errors."""
    return _hps.compare_moments(reference._native, other._native)
