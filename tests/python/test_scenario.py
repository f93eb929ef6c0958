"""Scenarios from Python: loading, the errors of the program, changing
settings, equation models as strings or sympy expressions, pickling."""

import pickle

import pytest

import hps

EQUATIONS = "models/cstr_equations.toml"


def test_load_reads_the_settings_the_program_reads(cstr_paper):
    s = hps.load(cstr_paper)
    assert s.model == "cstr"
    assert s.uncertain == ["k0", "dH"]
    assert s.quantities == ["CA", "T", "u1", "u2"]
    settings = s.settings
    assert settings["mpc"]["horizon"] == 0.25
    assert s["study.mc.samples"] == 30000


def test_a_bad_value_raises_scenario_error_with_file_line_and_key(cstr_paper):
    text = open(cstr_paper).read().replace("nodes = 10 ", "nodes = 1  ")
    with pytest.raises(hps.ScenarioError) as error:
        hps.loads(text, source="edited.toml")
    e = error.value
    assert isinstance(e, ValueError)
    assert e.file == "edited.toml"
    assert e.key == "mpc.nodes"
    lines = text.splitlines()
    assert lines[e.line - 1].startswith("nodes = 1")
    assert str(e).startswith(f"edited.toml:{e.line}: mpc.nodes: expected")


def test_an_unknown_key_is_named():
    with pytest.raises(hps.ScenarioError) as error:
        hps.loads('[model]\nname = "cstr"\ncolour = "red"\n', source="x.toml")
    assert error.value.key == "model.colour"
    assert error.value.line == 3


def test_a_missing_file_raises_scenario_error(tmp_path):
    with pytest.raises(hps.ScenarioError):
        hps.load(tmp_path / "none.toml")


def test_setting_a_value_is_checked_and_a_bad_one_leaves_the_scenario(cstr_paper):
    s = hps.load(cstr_paper)
    s["mpc.horizon"] = 0.3
    assert s.settings["mpc"]["horizon"] == 0.3
    s["parameters.k0.std"] = 7.2e9
    assert s["parameters.k0.std"] == 7.2e9
    before = s.text
    with pytest.raises(hps.ScenarioError) as error:
        s["mpc.nodes"] = 1
    assert error.value.key == "mpc.nodes"
    assert s.text == before


def test_scenario_pickles_as_text_and_source(cstr_paper):
    s = hps.load(cstr_paper)
    s["mpc.horizon"] = 0.3
    t = pickle.loads(pickle.dumps(s))
    assert t.text == s.text and t.source == s.source
    assert t.settings == s.settings


def test_scenario_error_pickles():
    with pytest.raises(hps.ScenarioError) as error:
        hps.loads("[model]\nname = 3\n", source="y.toml")
    e = pickle.loads(pickle.dumps(error.value))
    assert (e.file, e.line, e.key) == ("y.toml", error.value.line, error.value.key)


def test_equations_from_strings_and_from_sympy_give_the_same_study(source_dir):
    sympy = pytest.importorskip("sympy")
    base = hps.load(source_dir / EQUATIONS)
    eq = base.toml["model"]["equations"]
    strings = base.copy()
    strings.set_equations(dict(eq))
    F, V, CA0s, u1, CA, rate = sympy.symbols("F V CA0s u1 CA rate")
    TA0, T, dH, rho, cp, seconds, u2 = sympy.symbols("TA0 T dH rho cp seconds u2")
    symbolic = base.copy()
    symbolic.set_equations({
        "CA": F / V * (CA0s + u1 - CA) - rate,
        "T": F / V * (TA0 - T) - dH / (rho * cp) * rate + seconds / (rho * cp * V) * u2,
    })
    assert "^" not in symbolic["model.equations.CA"] and "**" not in symbolic["model.equations.CA"]
    a = hps.run(strings, method="gpc", points=[3, 3], order=2, surrogate_samples=0, threads=1)
    b = hps.run(symbolic, method="gpc", points=[3, 3], order=2, surrogate_samples=0, threads=1)
    # sympy reorders the terms, so the last bits may differ: the same study to rounding.
    assert abs(a.moments["mean"] - b.moments["mean"]).max() <= 1e-9 * abs(a.moments["mean"]).max()


def test_sympy_powers_become_carets():
    sympy = pytest.importorskip("sympy")
    x = sympy.Symbol("x")
    assert hps.expression_text(x**2 + 1) in ("x^2 + 1", "1 + x^2")


def test_unknown_run_option_is_named(cstr_paper):
    with pytest.raises(ValueError, match="unknown option 'sample'.*samples"):
        hps.run(cstr_paper, sample=10)


def test_bad_run_option_gets_the_program_message(cstr_paper):
    import subprocess
    from conftest import HPS_BINARY
    cli = subprocess.run([HPS_BINARY, "run", cstr_paper, "--method", "mc", "--samples", "0"], capture_output=True,
                         text=True)
    assert cli.returncode == 2
    with pytest.raises(ValueError) as error:
        hps.run(cstr_paper, method="mc", samples=0)
    message = str(error.value)
    assert message.endswith(": samples (study.mc.samples): expected at least 2 samples")
    assert message.replace(" samples (", " --samples (") in cli.stderr
