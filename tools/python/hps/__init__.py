"""hps from Python: uncertainty quantification of nonlinear MPC closed loops.

    import hps
    result = hps.run("models/cstr_paper.toml", method="gpc")
    result.moments          # xarray Dataset (time, quantity)

See docs/python.md.
"""

from . import _hps
from ._datasets import Comparison, Result
from ._errors import ScenarioError
from ._risk import EventRisk, Risk, SubsetLevel, risk
from ._scenario import Scenario, expression_text, load, loads
from ._study import compare, moment_gaps, run, simulate

__version__ = _hps.__version__
__all__ = ["Comparison", "EventRisk", "Result", "Risk", "Scenario", "ScenarioError", "SubsetLevel", "compare",
           "expression_text", "load", "loads", "moment_gaps", "risk", "run", "simulate"]
