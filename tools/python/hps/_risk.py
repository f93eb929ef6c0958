"""Event probabilities from Python: hps.risk, as `hps risk`."""

import json
import math
from dataclasses import dataclass

import numpy as np

from . import _hps
from ._scenario import as_scenario
from ._study import _option_text, _progress_callback


def _number(value):
    """risk.json writes an unbounded CoV (no hit) as null."""
    return math.inf if value is None else value


@dataclass(frozen=True)
class SubsetLevel:
    """One conditional level of a subset simulation (docs/risk.md)."""
    threshold: float    # b_j (-inf for level 0)
    probability: float  # P(g > b_{j+1} | g > b_j), or P(g > 0 | g > b_j) at the last
    gamma: float        # the chains' correlation factor
    acceptance: float   # NaN for level 0
    runs: int
    proposal_scale: float = math.nan  # the chains' λ at the level's end (NaN for level 0)


@dataclass(frozen=True, eq=False)
class EventRisk:
    """One event's estimate: risk.json's entry, with the closed loops that
    hit as arrays (one row per hit, columns `parameters`)."""
    name: str
    quantity: str
    direction: str                   # "above" or "below"
    level: float
    window: tuple | None             # (t0, t1), or None: the whole loop
    check: str                       # "instants" or "integration" (also between instants)
    method: str                      # "mc", "subset" or "importance" (what ran)
    probability: float
    interval: tuple                  # (lower, upper) at `confidence`
    interval_kind: str               # "clopper-pearson", "zero-failure" or "lognormal"
    confidence: float
    cov: float                       # inf when no loop hit
    runs: int                        # closed loops, the surrogate's fit included
    hits: int
    failed_runs: int
    complete: bool
    choice: str | None               # auto: what it chose and why
    level_runs: int | None           # subset simulation without level_runs given: the N it chose
    level_runs_choice: str | None    # ... and why
    surrogate_probability: float | None
    surrogate_runs: int
    cov_uncorrelated_levels: float | None  # subset simulation
    cov_correlated_levels: float | None
    cov_genealogy: float | None      # subset simulation: the CoV the chains' family tree shows (a diagnostic)
    pareto_k: float | None           # importance sampling: the weights' tail (>= 0.7: CoV not to be trusted)
    levels: tuple                    # SubsetLevel per level (subset simulation)
    parameters: tuple                # the uncertain parameters' names
    hit_theta: np.ndarray            # (hits recorded, parameters): θ
    hit_z: np.ndarray                # the same points in standard-normal coordinates
    hit_time: np.ndarray             # the instant of each hit's worst margin
    hit_margin: np.ndarray           # its margin (> 0)

    @property
    def zero_failure(self):
        """No loop hit: the interval is the zero-failure bound [0, upper]."""
        return self.interval_kind == "zero-failure"


@dataclass(frozen=True, eq=False)
class Risk:
    """Every event's estimate, by name (in the order estimated), risk.json's
    document, and the folder it was written to (None without out=)."""
    events: dict
    document: dict
    folder: str | None

    def __getitem__(self, name):
        return self.events[name]

    def __iter__(self):
        return iter(self.events.values())

    def __len__(self):
        return len(self.events)


def _event_risk(entry, hits, parameters):
    window = entry.get("window")
    direction = "above" if "above" in entry else "below"
    surrogate = entry.get("surrogate")
    levels = tuple(SubsetLevel(-math.inf if l["threshold"] is None else l["threshold"],
                               l["probability"], l["gamma"],
                               math.nan if l["acceptance"] is None else l["acceptance"], l["runs"],
                               math.nan if l.get("proposal_scale") is None else l["proposal_scale"])
                   for l in entry.get("levels", []))
    return EventRisk(
        name=entry["name"], quantity=entry["quantity"], direction=direction, level=entry[direction],
        window=None if window is None else tuple(window), check=entry.get("check", "instants"),
        method=entry["method"],
        probability=entry["probability"], interval=tuple(entry["interval"]), interval_kind=entry["interval_kind"],
        confidence=entry["confidence"], cov=_number(entry["cov"]), runs=entry["runs"], hits=entry["hits"],
        failed_runs=entry["failed_runs"], complete=entry["complete"], choice=entry.get("choice"),
        level_runs=entry.get("level_runs"), level_runs_choice=entry.get("level_runs_choice"),
        surrogate_probability=None if surrogate is None else surrogate["probability"],
        surrogate_runs=0 if surrogate is None else surrogate["runs"],
        cov_uncorrelated_levels=(_number(entry["cov_uncorrelated_levels"])
                                 if "cov_uncorrelated_levels" in entry else None),
        cov_correlated_levels=_number(entry["cov_correlated_levels"]) if "cov_correlated_levels" in entry else None,
        cov_genealogy=_number(entry["cov_genealogy"]) if "cov_genealogy" in entry else None,
        pareto_k=_number(entry["pareto_k"]) if "pareto_k" in entry else None,
        levels=levels, parameters=tuple(parameters),
        hit_theta=np.asarray(hits["theta"]), hit_z=np.asarray(hits["z"]),
        hit_time=np.asarray(hits["time"]), hit_margin=np.asarray(hits["margin"]))


def risk(scenario, event=None, progress=None, **options):
    """The probabilities of a Scenario's (or a scenario file's) [[events]]
    with confidence intervals, as `hps risk` (docs/risk.md): a Risk with
    an EventRisk per event. `event` is a name or a list of names (default:
    every event). Keyword arguments are `hps risk`'s options with _ for -:
    method ("mc", "subset", "importance", "auto"), max_runs, level_runs
    (default: subset simulation's N from max_runs and the surrogate's P,
    given back as EventRisk.level_runs and level_runs_choice),
    subset_chains ("plain", "delayed-acceptance"), target_cov, confidence,
    seed, threads, out, resume, checkpoint_seconds;
    None leaves one at its default. Their checks and defaults are the
    program's, and so are the numbers, bit for bit. With out=FOLDER,
    risk.json is written there and a checkpoint kept while the estimates
    run; resume=True continues an interrupted one to the same bits.

    progress: None, a callable progress(done, total, failed) called on the
    calling thread about ten times a second while closed loops complete
    (and once at the end) with the closed loops of the estimate under way —
    each estimate, and the gPC study of a surrogate before it, counts from
    zero, as `hps risk`'s bar — or True for a tqdm bar. Ctrl-C
    (KeyboardInterrupt), or an exception raised by the callable, stops the
    estimates after the closed loops under way and raises it; with out= the
    checkpoint then holds every batch that ran whole, and resume=True
    continues it."""
    s = as_scenario(scenario)
    if event is not None:
        options["event"] = [event] if isinstance(event, str) else list(event)
    named = [(name, _option_text(name, value)) for name, value in options.items() if value is not None]
    callback, bar = _progress_callback(progress, unit="closed loop")
    try:
        native = _hps.risk(s._native, named, None if callback is None else (lambda p: callback(*p)))
    finally:
        if bar is not None:
            bar.close()
    document = json.loads(native["json"])
    parameters = s.uncertain
    events = {}
    for entry, hits in zip(document["events"], native["hits"]):
        events[entry["name"]] = _event_risk(entry, hits, parameters)
    return Risk(events=events, document=document, folder=native["folder"] or None)
