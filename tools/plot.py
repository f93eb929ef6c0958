#!/usr/bin/python3
"""Figures for hps output folders.

    tools/plot.py FOLDER [--format png,svg] [--out FIGDIR] [--tmax T]

FOLDER is what `hps run`, `hps compare` or `hps converge` wrote; the kind is
detected from the files in it. Figures go to FOLDER/figures/ (or --out):

  run folder (gPC or MC)  terminal_sets, <q>_band, <q>_quantiles, sobol
                          (each only if its input file is there)
  compare folder          the gPC run's figures, plus <q>_mean_gpc_vs_mc and
                          <q>_var_gpc_vs_mc for every state and input
  converge folder         convergence

Exit code 2 when FOLDER holds none of the known files.
Needs Debian's matplotlib: run it with /usr/bin/python3.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

DPI = 150
FORMATS = ("png", "svg", "pdf")
QUANTILE_BANDS = ((0.001, 0.999), (0.01, 0.99), (0.05, 0.95), (0.25, 0.75))
# Where a quantity's std is below this fraction of its peak (the states once
# they have settled, an input while saturated) its variance is at the level
# of the solver's tolerances, and Sobol indices there are ratios of noise:
# the sobol figure greys those times out.
NOISE_STD_FRACTION = 1e-5


# ---------------------------------------------------------------- reading --

def read_csv(path):
    """{column: [string, ...]} of a CSV file with a header row."""
    with open(path, newline="") as f:
        rows = [row for row in csv.reader(f) if row]
    if not rows:
        return {}
    header = [h.strip() for h in rows[0]]
    table = {h: [] for h in header}
    for row in rows[1:]:
        for h, value in zip(header, row):
            table[h].append(value.strip())
    return table


def numbers(values):
    """Floats of CSV fields; 'nan', 'inf' and empty fields become nan/inf."""
    out = []
    for v in values:
        try:
            out.append(float(v))
        except ValueError:
            out.append(math.nan)
    return np.array(out)


def split_by(table, key):
    """{value of column key: sub-table}, in order of first appearance."""
    rows = {}
    for i, value in enumerate(table.get(key, [])):
        rows.setdefault(value, []).append(i)
    return {value: {h: [col[i] for i in idx] for h, col in table.items()}
            for value, idx in rows.items()}


def read_optional_csv(folder, name):
    path = os.path.join(folder, name)
    return read_csv(path) if os.path.isfile(path) else None


def load_meta(folder):
    """Names, units and bounds from summary.json (empty defaults without it)."""
    path = os.path.join(folder, "summary.json")
    summary = {}
    if os.path.isfile(path):
        with open(path) as f:
            summary = json.load(f)
    scenario = summary.get("scenario", {})
    model = scenario.get("model", {})
    mpc = scenario.get("mpc", {})
    meta = {
        "description": model.get("description") or model.get("name")
        or os.path.basename(os.path.abspath(folder)),
        "time_unit": model.get("time_unit", ""),
        "method": summary.get("method", ""),
        "samples": summary.get("samples"),
        "parameters": list(scenario.get("parameters", {})),
        "x0": mpc.get("x0"),
        "states": list(model.get("states", [])),
        "quantities": {},
    }
    for kind, names, units, lower, upper in (
            ("state", model.get("states", []), model.get("state_units", []),
             mpc.get("state_lower", []), mpc.get("state_upper", [])),
            ("input", model.get("inputs", []), model.get("input_units", []),
             mpc.get("input_lower", []), mpc.get("input_upper", []))):
        for i, name in enumerate(names):
            meta["quantities"][name] = {
                "kind": kind,
                "unit": units[i] if i < len(units) else "",
                "lower": lower[i] if i < len(lower) else None,
                "upper": upper[i] if i < len(upper) else None,
            }
    return meta


def up_to(table, tmax):
    """The rows of a table with a time column at or before tmax."""
    if table is None or tmax is None or "time" not in table:
        return table
    keep = [i for i, t in enumerate(numbers(table["time"])) if t <= tmax]
    return {h: [col[i] for i in keep] for h, col in table.items()}


def load_run(folder, tmax=None):
    run = {"dir": folder, "meta": load_meta(folder)}
    for name in ("moments", "sobol", "nodes", "quantiles", "mc_errors"):
        run[name] = up_to(read_optional_csv(folder, name + ".csv"), tmax)
    return run


# ------------------------------------------------------------- labelling --

def pretty_unit(unit):
    return unit.replace("^2", "²").replace("^3", "³").replace("^-1", "⁻¹")


def quantity_label(meta, q):
    info = meta["quantities"].get(q)
    if info is None:
        return q
    unit = f" [{pretty_unit(info['unit'])}]" if info["unit"] else ""
    if info["kind"] == "state":
        return f"{q} − {q}_s{unit}"  # states are written as deviations
    return f"{q} (input){unit}"


def time_label(meta):
    return f"time [{meta['time_unit']}]" if meta["time_unit"] else "time"


def run_caption(meta):
    method = {"gpc": "gPC", "mc": "Monte Carlo"}.get(meta["method"], meta["method"])
    if meta["samples"]:
        return f"{method}, {meta['samples']} runs"
    return method


def title(ax, meta, what):
    ax.set_title(f"{meta['description']}\n{what}", fontsize=10)


def quantity_order(meta, table):
    """States, then inputs, as the model lists them; others as they come."""
    present = list(split_by(table, "quantity"))
    known = [q for q in meta["quantities"] if q in present]
    return known + [q for q in present if q not in known]


def file_name(q):
    return re.sub(r"[^A-Za-z0-9_.-]", "_", q)


# --------------------------------------------------------------- drawing --

def save(fig, out, name):
    """Write fig as out["dir"]/name.<format> for each of out["formats"]."""
    os.makedirs(out["dir"], exist_ok=True)
    for fmt in out["formats"]:
        path = os.path.join(out["dir"], f"{name}.{fmt}")
        fig.savefig(path, dpi=DPI, bbox_inches="tight")
        out["written"].append(path)
    plt.close(fig)


def draw_bounds(ax, info, lo, hi):
    """Dashed lines for the bounds within (or near) the data range [lo, hi];
    bounds far outside are named in the legend as off scale."""
    if info is None or not (np.isfinite(lo) and np.isfinite(hi)):
        return
    span = hi - lo if hi > lo else max(abs(hi), 1e-12)
    view_lo, view_hi = lo - 0.15 * span, hi + 0.15 * span
    shown = [lo, hi]
    for side, colour in (("lower", "tab:red"), ("upper", "tab:purple")):
        b = info.get(side)
        if b is None or not np.isfinite(b):
            continue
        if view_lo <= b <= view_hi:
            ax.axhline(b, ls="--", lw=1.2, color=colour, label=f"{side} bound {b:g}")
            shown.append(b)
        else:
            ax.plot([], [], ls="--", lw=1.2, color="0.7", label=f"{side} bound {b:g} (off scale)")
    margin = 0.05 * (max(shown) - min(shown) or 1.0)
    ax.set_ylim(min(shown) - margin, max(shown) + margin)


def fig_bands(run, out):
    meta = run["meta"]
    per_q = split_by(run["moments"], "quantity")
    errors = split_by(run["mc_errors"], "quantity") if run["mc_errors"] else {}
    for q in quantity_order(meta, run["moments"]):
        t = numbers(per_q[q]["time"])
        mean, std = numbers(per_q[q]["mean"]), numbers(per_q[q]["std"])
        fig, ax = plt.subplots(figsize=(7, 4.2))
        ax.fill_between(t, mean - 3 * std, mean + 3 * std, color="tab:blue", alpha=0.25,
                        lw=0, label="mean ± 3σ")
        ax.plot(t, mean, color="tab:blue", lw=1.6, label="mean")
        if "mean_error" in per_q[q]:  # gPC folders since the error estimate
            err = numbers(per_q[q]["mean_error"])
            ax.fill_between(t, mean - err, mean + err, color="tab:red", alpha=0.35, lw=0,
                            label="mean ± estimated gPC error")
        lo, hi = np.nanmin(mean - 3 * std), np.nanmax(mean + 3 * std)
        if q in errors:
            smin, smax = numbers(errors[q]["min"]), numbers(errors[q]["max"])
            ax.plot(t, smin, ":", color="0.3", lw=1, label="sample min / max")
            ax.plot(t, smax, ":", color="0.3", lw=1)
            lo, hi = min(lo, np.nanmin(smin)), max(hi, np.nanmax(smax))
        draw_bounds(ax, meta["quantities"].get(q), lo, hi)
        ax.set_xlabel(time_label(meta))
        ax.set_ylabel(quantity_label(meta, q))
        title(ax, meta, f"{q}: mean and mean ± 3σ over time ({run_caption(meta)})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        save(fig, out, f"{file_name(q)}_band")


def fig_quantiles(run, out):
    meta = run["meta"]
    per_q = split_by(run["quantiles"], "quantity")
    for q in quantity_order(meta, run["quantiles"]):
        per_level = split_by(per_q[q], "level")
        curves = {float(level): (numbers(rows["time"]), numbers(rows["value"]))
                  for level, rows in per_level.items()}
        fig, ax = plt.subplots(figsize=(7, 4.2))
        values = []
        for i, (a, b) in enumerate(QUANTILE_BANDS):
            if a in curves and b in curves:
                t, lower = curves[a]
                ax.fill_between(t, lower, curves[b][1], color="tab:green", lw=0,
                                alpha=0.15 + 0.15 * i,
                                label=f"{100 * a:g}–{100 * b:g} %")
                values += [lower, curves[b][1]]
        if 0.5 in curves:
            ax.plot(*curves[0.5], color="darkgreen", lw=1.6, label="median")
            values.append(curves[0.5][1])
        if values:
            all_values = np.concatenate(values)
            draw_bounds(ax, meta["quantities"].get(q), np.nanmin(all_values), np.nanmax(all_values))
        ax.set_xlabel(time_label(meta))
        ax.set_ylabel(quantity_label(meta, q))
        title(ax, meta, f"{q}: quantiles over time ({run_caption(meta)})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        save(fig, out, f"{file_name(q)}_quantiles")


def panel_grid(count, width=6.0, height=3.2):
    cols = 1 if count == 1 else 2
    rows = math.ceil(count / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows + 0.8),
                             squeeze=False)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:count])


def figure_legend(fig, axes):
    """One legend below all panels (the panels share their entries)."""
    legend = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    if not legend:
        fig.tight_layout()
        return
    columns = min(len(legend), 6)
    rows = math.ceil(len(legend) / columns)
    fig.tight_layout(rect=(0, 0.015 + 0.025 * rows, 1, 1))
    fig.legend(legend.values(), legend.keys(), loc="lower center", ncol=columns,
               fontsize=8, frameon=False)


def noise_spans(t, std):
    """[(t0, t1)] where std is below NOISE_STD_FRACTION of its peak."""
    peak = np.nanmax(std) if np.any(np.isfinite(std)) else 0.0
    quiet = ~(std >= NOISE_STD_FRACTION * peak) if peak > 0 else np.ones_like(t, bool)
    spans, start = [], None
    for i, flag in enumerate(quiet):
        if flag and start is None:
            start = i
        if start is not None and (not flag or i == len(t) - 1):
            end = i if flag else i - 1
            spans.append((t[start], t[end]))
            start = None
    return spans


def fig_sobol(run, out):
    meta = run["meta"]
    per_q = split_by(run["sobol"], "quantity")
    moments = split_by(run["moments"], "quantity") if run["moments"] else {}
    quantities = quantity_order(meta, run["sobol"])
    fig, axes = panel_grid(len(quantities))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, q in zip(axes, quantities):
        for i, (p, rows) in enumerate(split_by(per_q[q], "parameter").items()):
            t = numbers(rows["time"])
            colour = colours[i % len(colours)]
            ax.plot(t, numbers(rows["first_order"]), color=colour, lw=1.5, label=f"{p}: first order")
            ax.plot(t, numbers(rows["total"]), color=colour, lw=1.2, ls="--", label=f"{p}: total")
        if q in moments:
            for k, (t0, t1) in enumerate(noise_spans(numbers(moments[q]["time"]),
                                                    numbers(moments[q]["std"]))):
                ax.axvspan(t0, t1, color="0.85", zorder=0,
                           label=f"σ < {NOISE_STD_FRACTION:g}·peak σ: unreliable" if k == 0 else None)
        ax.set_ylim(-0.03, 1.05)
        ax.set_title(f"{q} ({quantity_label(meta, q)})", fontsize=9)
        ax.set_xlabel(time_label(meta))
        ax.set_ylabel("Sobol index [-]")
        ax.grid(alpha=0.3)
    fig.suptitle(f"{meta['description']}\nSobol indices over time: share of each "
                 f"quantity's variance due to each parameter ({run_caption(meta)})", fontsize=10)
    figure_legend(fig, axes)
    save(fig, out, "sobol")


def ellipse(P, level, points=200):
    """Boundary of {x : ½ xᵀ P x ≤ level}, as a 2 × points array; None if P is not positive definite."""
    try:
        L = np.linalg.cholesky(P)
    except np.linalg.LinAlgError:
        return None
    s = np.linspace(0.0, 2.0 * np.pi, points)
    circle = np.vstack([np.cos(s), np.sin(s)])
    return math.sqrt(2.0 * level) * np.linalg.solve(L.T, circle)


def fig_terminal_sets(run, out):
    meta, nodes = run["meta"], run["nodes"]
    p_columns = [h for h in nodes if re.fullmatch(r"P\d+", h)]
    n = math.isqrt(len(p_columns))
    if n < 2 or "terminal_level" not in nodes:
        print("skip terminal_sets: nodes.csv has no 2 × 2 (or larger) P", file=sys.stderr)
        return
    Ps = np.column_stack([numbers(nodes[h]) for h in p_columns]).reshape(-1, n, n)
    levels, weights = numbers(nodes["terminal_level"]), numbers(nodes["weight"])
    failed = numbers(nodes.get("failed", ["0"] * len(levels))) > 0
    # The ellipse in the plane of the first two states: the shadow (projection)
    # of the n-dimensional one, whose matrix is inv(inv(P)[:2, :2]).
    curves = []
    for P, level in zip(Ps, levels):
        curve = None
        if np.all(np.isfinite(P)) and np.isfinite(level) and level > 0:
            try:
                curve = ellipse(np.linalg.inv(np.linalg.inv(P)[:2, :2]), level)
            except np.linalg.LinAlgError:
                curve = None
        curves.append(curve)
    if not any(c is not None for c in curves):
        print("skip terminal_sets: no node has a positive definite P", file=sys.stderr)
        return
    parameters = [p for p in meta["parameters"] if p in nodes] or \
        [h for h in nodes if h.startswith("xi_")]
    order = np.argsort(weights)  # heaviest nodes drawn last, on top
    states = meta["states"][:2] or ["x1", "x2"]
    extent = np.max([np.abs(c).max(axis=1) for c in curves if c is not None], axis=0)
    fig, axes = panel_grid(max(len(parameters), 1), width=5.5, height=4.6)
    for ax, p in zip(axes, parameters or [None]):
        values = numbers(nodes[p]) if p else weights
        norm = plt.Normalize(np.nanmin(values), np.nanmax(values))
        cmap = plt.get_cmap("viridis")
        for i in order:
            if curves[i] is None:
                continue
            style = dict(color="red", ls=":", lw=1) if failed[i] else dict(color=cmap(norm(values[i])), lw=0.9)
            ax.plot(curves[i][0], curves[i][1], alpha=0.8, **style)
        bar = fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax)
        bar.set_label(f"parameter {p}" if p else "node weight")
        ax.plot([0], [0], "k+", ms=10, label="target (origin)")
        if failed.any():
            ax.plot([], [], "r:", label="failed node")
        ax.set_xlim(-1.15 * extent[0], 1.15 * extent[0])
        ax.set_ylim(-1.15 * extent[1], 1.15 * extent[1])
        for axis, name, limit in ((0, states[0], extent[0]), (1, states[1], extent[1])):
            info = meta["quantities"].get(name, {})
            for side in ("lower", "upper"):
                b = info.get(side)
                if b is not None and abs(b) <= 1.15 * limit:
                    line = ax.axvline if axis == 0 else ax.axhline
                    line(b, ls="--", color="tab:red", lw=1.2, label=f"bound {name} = {b:g}")
        x0 = meta["x0"]
        if x0 and abs(x0[0]) <= 1.15 * extent[0] and abs(x0[1]) <= 1.15 * extent[1]:
            ax.plot([x0[0]], [x0[1]], "ko", ms=5, label="x(0)")
        elif x0:
            ax.plot([], [], "o", color="0.7", ms=5,
                    label=f"x(0) = ({', '.join(f'{v:g}' for v in x0[:2])}) (off scale)")
        ax.set_xlabel(quantity_label(meta, states[0]))
        ax.set_ylabel(quantity_label(meta, states[1]))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    used = ", ".join(f"{v:g}" for v in sorted(set(levels[np.isfinite(levels)])))
    note = f"level a = {used}"
    if "terminal_max_level" in nodes:
        max_levels = numbers(nodes["terminal_max_level"])
        note += f"; a_max(θ) ∈ [{np.nanmin(max_levels):.3g}, {np.nanmax(max_levels):.3g}]"
    fig.suptitle(f"{meta['description']}\nTerminal sets Xf(θ) = {{x : ½ xᵀP(θ)x ≤ a}} of the "
                 f"{len(levels)} gPC nodes ({note})", fontsize=10)
    fig.tight_layout()
    save(fig, out, "terminal_sets")


def on_times(t_ref, t, values):
    """values(t) on the instants t_ref (the gPC and MC grids normally agree)."""
    if len(t) == len(t_ref) and np.allclose(t, t_ref):
        return values
    return np.interp(t_ref, t, values)


def fig_gpc_vs_mc(gpc, mc, out):
    meta = gpc["meta"]
    g, m = split_by(gpc["moments"], "quantity"), split_by(mc["moments"], "quantity")
    errors = split_by(mc["mc_errors"], "quantity") if mc["mc_errors"] else {}
    for q in [q for q in quantity_order(meta, gpc["moments"]) if q in m]:
        t = numbers(g[q]["time"])
        tm = numbers(m[q]["time"])
        for moment, se_column, name in (("mean", "mean_se", "mean"), ("var", "var_se", "variance")):
            gv = numbers(g[q][moment])
            # Older gPC folders have no error columns: no band then.
            est = numbers(g[q][f"{moment}_error"]) if f"{moment}_error" in g[q] else None
            mv = on_times(t, tm, numbers(m[q][moment]))
            se = on_times(t, tm, numbers(errors[q][se_column])) if q in errors else None
            fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5.6), sharex=True,
                                              gridspec_kw={"height_ratios": [2, 1]})
            if se is not None:
                top.fill_between(t, mv - 2 * se, mv + 2 * se, color="tab:orange", alpha=0.3, lw=0,
                                 label="MC ± 2 standard errors")
                bottom.fill_between(t, -2 * se, 2 * se, color="tab:orange", alpha=0.3, lw=0,
                                    label="± 2 MC standard errors")
            if est is not None:
                top.fill_between(t, gv - est, gv + est, color="tab:blue", alpha=0.2, lw=0,
                                 label="gPC ± its estimated error")
                bottom.fill_between(t, -est, est, color="tab:blue", alpha=0.2, lw=0,
                                    label="± estimated gPC error")
            top.plot(t, gv, color="tab:blue", lw=1.6, label=f"gPC ({gpc['meta']['samples']} runs)")
            top.plot(t, mv, color="tab:orange", lw=1.0, ls="--", marker=".", ms=3,
                     label=f"Monte Carlo ({mc['meta']['samples']} runs)")
            bottom.plot(t, gv - mv, color="k", lw=1.0, label="gPC − MC")
            unit = pretty_unit(meta["quantities"].get(q, {}).get("unit", ""))
            if moment == "var":
                unit = f"({unit})²" if unit and unit != "-" else unit
            top.set_ylabel(f"{name} of {q}" + (f" [{unit}]" if unit else ""))
            bottom.set_ylabel("difference" + (f" [{unit}]" if unit else ""))
            bottom.set_xlabel(time_label(meta))
            what = quantity_label(meta, q).split(" [")[0]
            title(top, meta, f"{what}: {name}, gPC against Monte Carlo")
            for ax in (top, bottom):
                ax.grid(alpha=0.3)
                ax.legend(fontsize=8, loc="best")
            fig.tight_layout()
            save(fig, out, f"{file_name(q)}_{moment}_gpc_vs_mc")


def find_reference(table):
    """(method, setting, samples) of the run the others were compared with:
    the one whose differences are all zero; None if there is none."""
    runs = {}
    for i, key in enumerate(zip(table["method"], table["setting"], table["samples"])):
        diffs = (table["relative_mean_diff"][i], table["relative_var_diff"][i])
        runs[key] = runs.get(key, True) and all(numbers(diffs) == 0)
    zero = [key for key, all_zero in runs.items() if all_zero]
    return zero[0] if zero else None


def fig_convergence(table, folder, out):
    reference = find_reference(table)
    per_q = split_by(table, "quantity")
    fig, axes = panel_grid(len(per_q))
    for ax, (q, rows) in zip(axes, per_q.items()):
        for method, marker, colour in (("gpc", "o", "tab:blue"), ("mc", "s", "tab:orange")):
            sel = [i for i, mth in enumerate(rows["method"]) if mth == method]
            if not sel:
                continue
            n = numbers([rows["samples"][i] for i in sel])
            name = "gPC" if method == "gpc" else "MC"
            for column, ls, what in (("relative_mean_diff", "-", "mean"), ("relative_var_diff", "--", "variance")):
                y = numbers([rows[column][i] for i in sel])
                keep = y > 0  # on a log axis; the reference differs from itself by 0
                ax.plot(n[keep], y[keep], marker=marker, ls=ls, color=colour,
                        mfc=colour if what == "mean" else "white", label=f"{name} {what}")
                if method == "gpc" and what == "mean":
                    for i, k in zip(sel, keep):
                        if k:
                            ax.annotate(rows["setting"][i], (n[sel.index(i)], y[sel.index(i)]),
                                        textcoords="offset points", xytext=(4, 4), fontsize=7)
                if method == "mc" and what == "mean" and keep[0]:
                    ax.plot(n, y[0] * np.sqrt(n[0] / n), ":", color="0.5", lw=1,
                            label="∝ N^(−1/2) (MC rate)")
        if reference:
            ax.axvline(float(reference[2]), color="0.4", lw=1, ls="-.",
                       label=f"reference ({reference[0]} {reference[1]})")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(q, fontsize=9)
        ax.set_xlabel("closed-loop runs (samples)")
        ax.set_ylabel("relative difference [-]")
        ax.grid(alpha=0.3, which="both")
    against = f"{reference[0]} {reference[1]}" if reference else "the reference run"
    fig.suptitle(f"{os.path.basename(os.path.abspath(folder))}: convergence of the moments\n"
                 f"largest difference over time from {against}, relative to the largest std "
                 "(mean) or variance (variance)", fontsize=10)
    figure_legend(fig, axes)
    save(fig, out, "convergence")


# ------------------------------------------------------------------ main --

def plot_run(run, out):
    """Every figure one run folder has the files for."""
    checks = (("terminal_sets", "nodes", fig_terminal_sets), ("bands", "moments", fig_bands),
              ("quantiles", "quantiles", fig_quantiles), ("sobol", "sobol", fig_sobol))
    for what, needs, draw in checks:
        if run[needs]:
            draw(run, out)
        else:
            print(f"skip {what}: no {needs}.csv in {run['dir']}", file=sys.stderr)


def main(argv=None):
    parser = argparse.ArgumentParser(description="Figures for an hps output folder "
                                     "(run, compare or converge).")
    parser.add_argument("folder", help="folder written by hps run / compare / converge")
    parser.add_argument("--format", default="png,svg", help="comma-separated: png, svg, pdf (default png,svg)")
    parser.add_argument("--out", help="where to write the figures (default FOLDER/figures)")
    parser.add_argument("--tmax", type=float,
                        help="plot time series only up to this time (e.g. to see a short transient)")
    args = parser.parse_args(argv)

    formats = [f.strip().lower() for f in args.format.split(",") if f.strip()]
    bad = [f for f in formats if f not in FORMATS]
    if bad or not formats:
        parser.error(f"unknown format(s) {', '.join(bad) or '(none)'}; choose from {', '.join(FORMATS)}")
    folder = args.folder
    out = {"dir": args.out or os.path.join(folder, "figures"), "formats": formats,
           "tmax": args.tmax, "written": []}

    def has(*names):
        return all(os.path.exists(os.path.join(folder, n)) for n in names)

    if has("converge.csv"):
        fig_convergence(read_csv(os.path.join(folder, "converge.csv")), folder, out)
    elif has("gpc", "mc") or has("compare.json"):
        gpc_dir, mc_dir = os.path.join(folder, "gpc"), os.path.join(folder, "mc")
        gpc = load_run(gpc_dir, args.tmax) if os.path.isdir(gpc_dir) else None
        mc = load_run(mc_dir, args.tmax) if os.path.isdir(mc_dir) else None
        if gpc:
            plot_run(gpc, out)
        if gpc and mc and gpc["moments"] and mc["moments"]:
            fig_gpc_vs_mc(gpc, mc, out)
        else:
            print("skip gpc_vs_mc: needs gpc/moments.csv and mc/moments.csv", file=sys.stderr)
    elif any(has(n) for n in ("moments.csv", "nodes.csv", "sobol.csv", "quantiles.csv")):
        plot_run(load_run(folder, args.tmax), out)
    else:
        print(f"plot.py: {folder}: not an hps output folder (found none of moments.csv, "
              "nodes.csv, sobol.csv, quantiles.csv, compare.json with gpc/ and mc/, converge.csv)",
              file=sys.stderr)
        return 2
    if not out["written"]:
        print(f"plot.py: {folder}: the known files held nothing to plot", file=sys.stderr)
        return 2
    print(f"wrote {len(out['written'])} files to {out['dir']}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
