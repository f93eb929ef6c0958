"""Scenarios: the TOML text the hps program reads, read by the same engine."""

import json
import tomllib

from . import _hps


def expression_text(value):
    """An equation model's expression as hps writes it: strings as they are,
    sympy expressions printed with ^ for powers."""
    if isinstance(value, str):
        return value
    try:
        import sympy
    except ImportError:  # without sympy, only strings are expressions
        raise TypeError(f"expected an expression string, got {type(value).__name__}") from None
    if isinstance(value, sympy.Basic):
        return sympy.sstr(value, order="none").replace("**", "^")
    raise TypeError(f"expected an expression string or a sympy expression, got {type(value).__name__}")


def _plain(value):
    """A setting's value as bool, int, float, str, list or dict (numpy scalars
    and arrays, tuples and sympy expressions converted)."""
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return _plain(value.tolist())
    return expression_text(value)


class Scenario:
    """A scenario file's settings (the model, the parameters' distributions,
    the MPC and the study), read and checked by the engine exactly as
    `hps run` reads the file. Change settings with ``scenario["mpc.horizon"]
    = 0.3`` (a dotted key as in the TOML file); every change is checked at
    once and a bad one raises ScenarioError, leaving the scenario as it was.
    Pickles as its text and source path."""

    def __init__(self, text, source="<string>"):
        self._native = _hps.Scenario(text, source)

    @property
    def text(self):
        """The TOML text (after changes: re-written from the settings, without comments)."""
        return self._native.text

    @property
    def source(self):
        """The file it was read from, or the name given to loads()."""
        return self._native.source

    @property
    def settings(self):
        """Every setting as the engine understood it (the settings echo of
        summary.json), as nested dicts."""
        return json.loads(self._native.settings_json())

    @property
    def toml(self):
        """The TOML text as nested dicts (what the file says, defaults left out)."""
        return tomllib.loads(self.text)

    @property
    def model(self):
        return self._native.model

    @property
    def quantities(self):
        """States then inputs, the names of the results' quantity coordinate."""
        return list(self._native.quantities)

    @property
    def parameters(self):
        """The model's parameters (θ), uncertain or not."""
        return list(self._native.parameters)

    @property
    def uncertain(self):
        """The uncertain parameters, in the order of the germs."""
        return list(self._native.uncertain)

    @property
    def warnings(self):
        return list(self._native.warnings)

    def __getitem__(self, key):
        node = self.toml
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                raise KeyError(key)
            node = node[part]
        return node

    def __setitem__(self, key, value):
        self.set(key, value)

    def set(self, key, value):
        """Sets one setting by its dotted key (None removes it); checked at once."""
        text = _hps.with_setting(self.text, self.source, key, _plain(value))
        self._native = _hps.Scenario(text, self.source)

    def update(self, settings):
        """Sets several settings at once ({dotted key: value}), checked together."""
        text = self.text
        for key, value in settings.items():
            text = _hps.with_setting(text, self.source, key, _plain(value))
        self._native = _hps.Scenario(text, self.source)

    def set_equations(self, equations, section="equations"):
        """An equation model's right-hand sides (or intermediates,
        steady_input, ...): a dict of names to expression strings or sympy
        expressions, the [model.<section>] table of the file."""
        self.set(f"model.{section}", {name: expression_text(e) for name, e in equations.items()})

    def copy(self):
        return Scenario(self.text, self.source)

    def __reduce__(self):
        return (Scenario, (self.text, self.source))

    def __repr__(self):
        return f"<hps.Scenario {self.source!r}: model {self.model}, uncertain {', '.join(self.uncertain)}>"


def load(path):
    """Reads a scenario file (TOML), as `hps run` does."""
    path = str(path)
    try:
        with open(path, "rb") as f:
            text = f.read().decode("utf-8")
    except OSError as e:
        from ._errors import ScenarioError
        raise ScenarioError(f"{path}: cannot open the file", path, 0, 0, "", "cannot open the file") from e
    return Scenario(text, path)


def loads(text, source="<string>"):
    """Reads a scenario from TOML text; `source` names it in messages."""
    return Scenario(text, source)


def as_scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario
    return load(scenario)
