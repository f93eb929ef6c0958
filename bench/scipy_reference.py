#!/usr/bin/env python3
"""An independent scipy implementation of hps's nominal closed loop.

For a scenario file (the paper's `cstr` and `vdp`, or a path), this runs the
whole receding-horizon loop the way hps's `mpc::ClosedLoop::run` does
(docs/nlp.md defines it): at every sample instant the LGL pseudo-spectral NLP
of one MPC step, solved by scipy's SLSQP with analytic gradients and
Jacobians, warm-started from the previous solution shifted by one sample
time; between instants the plant integrated by scipy's Dormand-Prince 5(4)
(`solve_ivp`, method RK45) under a zero-order hold.

It is the reference hps's speed is measured against (BENCHMARKS.md, "Closed
loops against an independent scipy implementation"; bench/versus_scipy.sh), and a check
that hps solves the NLP it says it does: `--compare-with DIR` compares the
trajectory with `hps simulate SCENARIO --out DIR`.

The MPC settings, θ (the parameters' means) and the terminal design's
settings are read from the scenario file. The model equations and their
constants (which are not in the files but in models/cstr.hpp and
models/van_der_pol.hpp) are written out below. The terminal ingredients
(u_s, A, B, K, P, a) are computed here as engine/mpc/terminal.cpp does; with
`--compare-with` they are also checked against hps's simulate.json.

  bench/scipy_reference.py cstr vdp                         # time both (median of 3)
  bench/scipy_reference.py cstr --out /tmp/cstr_scipy       # + trajectory.csv
  bench/scipy_reference.py cstr --compare-with /tmp/cstr_hps --repeats 1

  bench/scipy_reference.py --check-derivatives cstr vdp    # analytic vs finite differences

Exit codes: 0 success; 1 a closed loop failed; 2 bad input (scenario file,
command line); 3 the trajectory (or a derivative) check failed.
Needs python3 >= 3.11 (tomllib), numpy and scipy (Debian: python3-scipy).
"""

import argparse
import json
import math
import pathlib
import statistics
import sys
import time
import tomllib

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import solve_continuous_are, solve_continuous_lyapunov
from scipy.optimize import Bounds, minimize

REPO = pathlib.Path(__file__).resolve().parent.parent
SCENARIOS = {"cstr": REPO / "models" / "cstr_paper.toml", "vdp": REPO / "models" / "vdp_paper.toml"}


class InputError(Exception):
    """Bad input (scenario file, command line): reported in one line, exit 2."""


class SolveError(Exception):
    """An MPC step that neither the warm nor the cold start solved: exit 1."""


# --------------------------------------------------------------------------
# Models: F(x_abs, u, θ) and its Jacobians, vectorized over the N nodes
# (X: N × nx absolute states, U: N × nu inputs). Constants as in models/*.hpp.


class Cstr:
    name = "cstr"
    state_names = ["CA", "T"]
    input_names = ["u1", "u2"]
    parameter_names = ["k0", "dH"]
    nominal_parameters = np.array([7.2e10, -4.78e4])
    target = np.array([0.5733662365, 395.3267526968])  # the unstable steady state
    state_lower, state_upper = np.array([-1.0, -100.0]), np.array([1.0, 100.0])
    input_lower, input_upper = np.array([-1.0, -92.0]), np.array([1.0, 92.0])

    flow, volume, gas_constant = 0.1, 0.1, 8.314
    feed_concentration, feed_temperature = 1.0, 310.0
    activation_energy, heat_capacity, density = 8.314e4, 0.239, 1000.0

    def __init__(self):
        self.dilution = self.flow / self.volume
        # u2 is in kJ/s, the energy balance per minute: hence the 60.
        self.heat_gain = 60.0 / (self.density * self.heat_capacity * self.volume)
        self.input_gain = np.array([self.dilution, self.heat_gain])

    def dynamics(self, x, u, theta):
        """F at the rows of x (..., 2) and u (..., 2)."""
        k0, dh = theta
        ca, t = x[..., 0], x[..., 1]
        rate = k0 * np.exp(-self.activation_energy / (self.gas_constant * t)) * ca
        f = np.empty(x.shape)
        f[..., 0] = self.dilution * (self.feed_concentration + u[..., 0] - ca) - rate
        f[..., 1] = (self.dilution * (self.feed_temperature - t) - dh / (self.density * self.heat_capacity) * rate
                     + self.heat_gain * u[..., 1])
        return f

    def jacobians(self, x, u, theta):
        """F, ∂F/∂x (..., 2, 2) and ∂F/∂u (..., 2, 2) at the rows of x, u."""
        k0, dh = theta
        ca, t = x[..., 0], x[..., 1]
        arrhenius = k0 * np.exp(-self.activation_energy / (self.gas_constant * t))
        rate = arrhenius * ca
        rate_t = rate * self.activation_energy / (self.gas_constant * t * t)  # ∂r/∂T
        c = dh / (self.density * self.heat_capacity)
        f = self.dynamics(x, u, theta)
        fx = np.empty(x.shape[:-1] + (2, 2))
        fx[..., 0, 0] = -self.dilution - arrhenius
        fx[..., 0, 1] = -rate_t
        fx[..., 1, 0] = -c * arrhenius
        fx[..., 1, 1] = -self.dilution - c * rate_t
        fu = np.zeros(x.shape[:-1] + (2, 2))
        fu[..., 0, 0] = self.dilution
        fu[..., 1, 1] = self.heat_gain
        return f, fx, fu

    def steady_input(self, theta):
        # Input-affine with a constant diagonal input matrix: u_s = −B⁻¹F(x_s, 0, θ).
        return -self.dynamics(self.target, np.zeros(2), theta) / self.input_gain


class VanDerPol:
    name = "van_der_pol"
    state_names = ["x1", "x2"]
    input_names = ["u"]
    parameter_names = ["A", "B"]
    nominal_parameters = np.array([0.0, 0.0])
    target = np.array([0.0, 0.0])
    state_lower, state_upper = np.array([-100.0, -100.0]), np.array([100.0, 100.0])
    input_lower, input_upper = np.array([-100.0]), np.array([100.0])

    def dynamics(self, x, u, theta):
        stiffness, damping = 1.0 + theta[0], 1.0 + theta[1]
        position = stiffness * x[..., 0]
        f = np.empty(x.shape)
        f[..., 0] = damping * x[..., 1]
        f[..., 1] = -position + u[..., 0] + (1.0 - position * position) * damping * x[..., 1]
        return f

    def jacobians(self, x, u, theta):
        stiffness, damping = 1.0 + theta[0], 1.0 + theta[1]
        position = stiffness * x[..., 0]
        f = self.dynamics(x, u, theta)
        fx = np.zeros(x.shape[:-1] + (2, 2))
        fx[..., 0, 1] = damping
        fx[..., 1, 0] = -stiffness - 2.0 * position * stiffness * damping * x[..., 1]
        fx[..., 1, 1] = (1.0 - position * position) * damping
        fu = np.zeros(x.shape[:-1] + (2, 1))
        fu[..., 1, 0] = 1.0
        return f, fx, fu

    def steady_input(self, theta):
        return np.zeros(1)  # the origin is an equilibrium at u = 0 for every θ


MODELS = {"cstr": Cstr, "van_der_pol": VanDerPol}


# --------------------------------------------------------------------------
# The scenario file. Only what the NLP needs is read; hps checks the rest.


class Section:
    """A TOML table that names itself and its file in every error."""

    def __init__(self, table, where, path):
        self.table, self.where, self.path = table, where, path

    def fail(self, key, expected):
        raise InputError(f"{self.path}: [{self.where}] {key}: expected {expected}")

    def has(self, key):
        return key in self.table

    def section(self, key):
        value = self.table.get(key)
        if not isinstance(value, dict):
            self.fail(key, "a table" if key in self.table else "a table, but it is missing")
        return Section(value, f"{self.where}.{key}" if self.where else key, self.path)

    def number(self, key):
        if key not in self.table:
            self.fail(key, "a number, but the key is missing")
        value = self.table[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(key, f"a finite number, got {value!r}")
        return float(value)

    def string(self, key):
        value = self.table.get(key)
        if not isinstance(value, str):
            self.fail(key, f"a string, got {value!r}" if key in self.table else "a string, but the key is missing")
        return value

    def vector(self, key, size, default=None):
        if key not in self.table:
            if default is not None:
                return np.array(default, dtype=float)
            self.fail(key, f"{size} numbers, but the key is missing")
        value = self.table[key]
        if (not isinstance(value, list) or len(value) != size
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
            self.fail(key, f"{size} numbers, got {value!r}")
        return np.array(value, dtype=float)

    def matrix_or_diagonal(self, key, size):
        value = self.table.get(key)
        if isinstance(value, list) and value and all(isinstance(row, list) for row in value):
            m = np.array(value, dtype=float)
            if m.shape != (size, size):
                self.fail(key, f"a {size} x {size} matrix, got shape {m.shape}")
            return m
        return np.diag(self.vector(key, size))


def parameter_mean(p):
    """The mean of one [parameters.NAME] distribution (what hps simulate uses)."""
    if p.has("value"):
        return p.number("value")
    kind = p.string("distribution")
    if kind == "normal":
        return p.number("mean")
    if kind == "uniform":
        return 0.5 * (p.number("lower") + p.number("upper"))
    if kind == "weibull":
        return p.number("scale") * math.gamma(1.0 + 1.0 / p.number("shape"))
    if kind == "gamma":
        return p.number("shape") * p.number("scale")
    if kind == "exponential":
        return p.number("scale")
    if kind == "lognormal":
        return math.exp(p.number("mu") + 0.5 * p.number("sigma") ** 2)
    p.fail("distribution", f"normal, uniform, weibull, gamma, exponential or lognormal (this script's), got {kind!r}")


def load_scenario(path):
    path = pathlib.Path(path)
    try:
        with open(path, "rb") as f:
            root = Section(tomllib.load(f), "", path)
    except OSError as e:
        raise InputError(f"{path}: cannot read the scenario file ({e.strerror})") from None
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"{path}: not valid TOML ({e})") from None

    model_name = root.section("model").string("name")
    if model_name not in MODELS:
        raise InputError(f"{path}: [model] name: expected one of {sorted(MODELS)} (this script's models), "
                         f"got {model_name!r}")
    model = MODELS[model_name]()
    nx, nu = len(model.state_names), len(model.input_names)

    theta = model.nominal_parameters.copy()
    if root.has("parameters"):
        parameters = root.section("parameters")
        for name in parameters.table:
            if name not in model.parameter_names:
                parameters.fail(name, f"a parameter of {model_name} ({', '.join(model.parameter_names)})")
        for i, name in enumerate(model.parameter_names):
            if parameters.has(name):
                theta[i] = parameter_mean(parameters.section(name))

    m = root.section("mpc")
    s = {"path": path, "model": model, "theta": theta}
    nodes = m.number("nodes")
    if nodes != int(nodes) or not 2 <= nodes <= 64:
        m.fail("nodes", f"an integer in [2, 64], got {nodes}")
    s["nodes"] = int(nodes)
    s["horizon"] = m.number("horizon")
    s["sample_time"] = m.number("sample_time")
    s["final_time"] = m.number("final_time")
    if not 0.0 < s["sample_time"] <= s["horizon"]:
        m.fail("sample_time", "a positive time no longer than the horizon")
    steps = round(s["final_time"] / s["sample_time"])
    if abs(steps * s["sample_time"] - s["final_time"]) > 1e-9 * max(1.0, s["final_time"]):
        m.fail("final_time", "a whole multiple of mpc.sample_time")
    s["steps"] = steps
    s["Q"] = m.matrix_or_diagonal("Q", nx)
    s["R"] = m.matrix_or_diagonal("R", nu)
    s["x0"] = m.vector("x0", nx)
    s["state_lower"] = m.vector("state_lower", nx, model.state_lower)
    s["state_upper"] = m.vector("state_upper", nx, model.state_upper)
    s["input_lower"] = m.vector("input_lower", nu, model.input_lower)
    s["input_upper"] = m.vector("input_upper", nu, model.input_upper)
    s["state_scale"] = m.vector("state_scale", nx, np.ones(nx))
    s["input_scale"] = m.vector("input_scale", nu, np.ones(nu))
    s["terminal_scale"] = m.number("terminal_scale") if m.has("terminal_scale") else 1.0

    t = m.section("terminal")
    s["gain"] = t.string("gain") if t.has("gain") else "poles"
    if s["gain"] == "poles":
        s["poles"] = t.vector("poles", nx)
    elif s["gain"] != "lqr":
        t.fail("gain", f'"poles" or "lqr", got {s["gain"]!r}')
    if isinstance(t.table.get("level"), str):
        if t.string("level") != "max":
            t.fail("level", f'a positive number or "max", got {t.table["level"]!r}')
        s["level"] = None
        s["level_fraction"] = t.number("level_fraction") if t.has("level_fraction") else 1.0
    else:
        s["level"] = t.number("level")

    # hps's plant tolerance ([solver] plant_tolerance, default 1e-12).
    s["plant_tolerance"] = 1e-12
    if root.has("solver") and root.section("solver").has("plant_tolerance"):
        s["plant_tolerance"] = root.section("solver").number("plant_tolerance")
    return s


# --------------------------------------------------------------------------
# Terminal ingredients (engine/mpc/terminal.cpp, docs/nlp.md "Terminal
# ingredients"), continuous time.


def place_poles(a, b, poles):
    n, m = b.shape
    if m == n:  # A − BK = diag(p) exactly
        return np.linalg.solve(b, a - np.diag(poles))
    if m != 1:
        raise InputError("pole placement needs one input or a square B (use gain = \"lqr\")")
    # Ackermann: K = e_nᵀ C⁻¹ φ(A).
    controllability = np.hstack([np.linalg.matrix_power(a, i) @ b for i in range(n)])
    phi = np.eye(n)
    for p in poles:
        phi = phi @ (a - p * np.eye(n))
    return np.linalg.solve(controllability, phi)[-1:, :]


def max_terminal_level(p, k, us, s):
    """The largest a with {½xᵀPx ≤ a} inside the state box and κ_f inside the input box."""
    p_inv = np.linalg.inv(p)
    level = math.inf
    halfspaces = []
    for i in range(p.shape[0]):
        e = np.eye(p.shape[0])[i]
        halfspaces += [(e, s["state_upper"][i]), (-e, -s["state_lower"][i])]
    for i in range(k.shape[0]):
        halfspaces += [(-k[i], s["input_upper"][i] - us[i]), (k[i], us[i] - s["input_lower"][i])]
    for c, bound in halfspaces:
        if bound <= 0.0:
            return 0.0
        level = min(level, bound * bound / (2.0 * c @ p_inv @ c))
    return level


def design_terminal(s):
    model, theta = s["model"], s["theta"]
    us = model.steady_input(theta)
    _, fx, fu = model.jacobians(model.target, us, theta)
    if s["gain"] == "poles":
        k = place_poles(fx, fu, s["poles"])
    else:
        x = solve_continuous_are(fx, fu, s["Q"], s["R"])
        k = np.linalg.solve(s["R"], fu.T @ x)
    closed = fx - fu @ k
    q_star = s["Q"] + k.T @ s["R"] @ k
    p = solve_continuous_lyapunov(closed.T, -2.0 * q_star)  # A_Kᵀ P + P A_K + 2Q* = 0
    p = 0.5 * (p + p.T)
    if np.any(np.linalg.eigvalsh(p) <= 0.0):
        raise SolveError("the terminal controller does not stabilize (P not positive definite)")
    a_max = max_terminal_level(p, k, us, s)
    level = s["level"] if s["level"] is not None else s["level_fraction"] * a_max
    if not level > 0.0:
        raise SolveError("the terminal level is zero")
    return {"steady_input": us, "A": fx, "B": fu, "K": k, "P": p, "level": level, "max_level": a_max}


# --------------------------------------------------------------------------
# LGL nodes, weights, differentiation matrix (docs/nlp.md), from numpy's
# Legendre polynomials rather than hps's Newton iteration.


def lgl_rule(n):
    legendre = np.polynomial.legendre.Legendre.basis(n - 1)
    interior = np.sort(np.real(legendre.deriv().roots()))
    tau = np.concatenate([[-1.0], interior, [1.0]])
    tau = 0.5 * (tau - tau[::-1])  # exactly symmetric, ends exactly ±1
    p = legendre(tau)
    weights = 2.0 / (n * (n - 1) * p * p)
    d = np.zeros((n, n))
    for k in range(n):
        for j in range(n):
            if j != k:
                d[k, j] = p[k] / (p[j] * (tau[k] - tau[j]))
        d[k, k] = -d[k].sum()  # rows annihilate constants exactly
    return tau, weights, d


def lagrange_matrix(nodes, points):
    """Row i: the Lagrange basis of `nodes` evaluated at points[i]."""
    m = np.ones((len(points), len(nodes)))
    for j, xj in enumerate(nodes):
        for k, xk in enumerate(nodes):
            if k != j:
                m[:, j] *= (points - xk) / (xj - xk)
    return m


# --------------------------------------------------------------------------
# The NLP of one MPC step (docs/nlp.md): z = [U_0 | X_1, U_1 | … | X_{N−1}, U_{N−1}]
# scaled by s_x, s_u; J with the LGL weights and h = Tp/2; defects at every
# node, divided by s_x; terminal row γ(½XᵀPX − a)/a ≤ 0.


class LglNlp:
    def __init__(self, s, terminal):
        self.s, self.model, self.theta = s, s["model"], s["theta"]
        self.n, self.nx, self.nu = s["nodes"], len(s["x0"]), len(s["input_lower"])
        n, nx, nu = self.n, self.nx, self.nu
        self.h = 0.5 * s["horizon"]
        self.tau, self.w, self.d = lgl_rule(n)
        self.hw = self.h * self.w
        self.sx, self.su = s["state_scale"], s["input_scale"]
        self.terminal = terminal
        self.us, self.p, self.level = terminal["steady_input"], terminal["P"], terminal["level"]
        self.gamma = s["terminal_scale"]

        block = nx + nu
        self.nz = (n - 1) * nx + n * nu
        # Index of X_k (k ≥ 1) and U_k in z.
        self.xi = np.array([[nu + (k - 1) * block + i for i in range(nx)] for k in range(1, n)])
        self.ui = np.array([list(range(nu))] + [[nu + (k - 1) * block + nx + i for i in range(nu)]
                                                for k in range(1, n)])
        lower, upper = np.empty(self.nz), np.empty(self.nz)
        lower[self.xi] = s["state_lower"] / self.sx
        upper[self.xi] = s["state_upper"] / self.sx
        lower[self.ui] = s["input_lower"] / self.su
        upper[self.ui] = s["input_upper"] / self.su
        self.lower, self.upper = lower, upper
        self.bounds = Bounds(lower, upper)

        # The defect Jacobian's constant part: D_kj·I for the states X_j, j ≥ 1,
        # rows divided by s_x and columns multiplied by s_x.
        self.jac_const = np.zeros((n * nx, self.nz))
        for k in range(n):
            for j in range(1, n):
                for i in range(nx):
                    self.jac_const[k * nx + i, self.xi[j - 1, i]] = self.d[k, j]
        # Where the model's Jacobians go, as (node, row, column) index arrays:
        # ∂F/∂X_k into defect rows k at X_k's columns (k ≥ 1; X_0 is data),
        # ∂F/∂U_k at U_k's columns.
        rows = np.arange(n * nx).reshape(n, nx)
        self.fx_rows = np.broadcast_to(rows[1:, :, None], (n - 1, nx, nx))
        self.fx_cols = np.broadcast_to(self.xi[:, None, :], (n - 1, nx, nx))
        self.fu_rows = np.broadcast_to(rows[:, :, None], (n, nx, nu))
        self.fu_cols = np.broadcast_to(self.ui[:, None, :], (n, nx, nu))
        self.x_scale_ratio = self.sx[None, :] / self.sx[:, None]      # (1/s_x,i)·s_x,j
        self.u_scale_ratio = self.su[None, :] / self.sx[:, None]
        self.x0 = None
        self.cache_z = None

    def unpack(self, z):
        x = np.empty((self.n, self.nx))
        x[0] = self.x0
        x[1:] = z[self.xi] * self.sx
        return x, z[self.ui] * self.su

    def pack(self, x, u):
        z = np.empty(self.nz)
        z[self.xi] = x[1:] / self.sx
        z[self.ui] = u / self.su
        return z

    def evaluate(self, z):
        # SLSQP asks for the defects and their Jacobian at the same point.
        if self.cache_z is not None and np.array_equal(z, self.cache_z):
            return
        self.cache_z = z.copy()
        x, u = self.unpack(z)
        self.x, self.u = x, u
        self.f, self.fx, self.fu = self.model.jacobians(self.model.target + x, u, self.theta)

    def cost(self, z):
        x, u = self.unpack(z)
        ut = u - self.us
        qx, ru, px = x @ self.s["Q"].T, ut @ self.s["R"].T, self.p @ x[-1]
        value = 0.5 * (self.hw @ (np.sum(x * qx, axis=1) + np.sum(ut * ru, axis=1))) + 0.5 * x[-1] @ px
        g = np.empty(self.nz)
        g[self.xi] = self.hw[1:, None] * qx[1:] * self.sx
        g[self.ui] = self.hw[:, None] * ru * self.su
        g[self.xi[-1]] += px * self.sx
        return value, g

    def defects(self, z):
        self.evaluate(z)
        return ((self.d @ self.x - self.h * self.f) / self.sx).ravel()

    def defect_jacobian(self, z):
        self.evaluate(z)
        jac = self.jac_const.copy()
        jac[self.fx_rows, self.fx_cols] -= self.h * self.fx[1:] * self.x_scale_ratio
        jac[self.fu_rows, self.fu_cols] = -self.h * self.fu * self.u_scale_ratio
        return jac

    def terminal_row(self, z):
        x_end = z[self.xi[-1]] * self.sx
        return self.gamma * (0.5 * x_end @ self.p @ x_end - self.level) / self.level

    def terminal_gradient(self, z):
        x_end = z[self.xi[-1]] * self.sx
        g = np.zeros(self.nz)
        g[self.xi[-1]] = self.gamma / self.level * (self.p @ x_end) * self.sx
        return g

    def violation(self, z):
        """Largest scaled violation of defects, bounds and terminal row (as hps checks it)."""
        bound = max(0.0, np.max(self.lower - z), np.max(z - self.upper))
        return max(np.max(np.abs(self.defects(z))), bound, max(0.0, self.terminal_row(z)))


# --------------------------------------------------------------------------
# The controller (engine/mpc/mpc_controller.cpp): cold and shifted starts,
# one restart from where SLSQP stopped, one cold retry.


class Controller:
    FEASIBILITY_TOLERANCE = 1e-6  # hps's MpcOptions::feasibility_tolerance

    def __init__(self, s, terminal, ftol, max_iterations):
        self.s, self.nlp = s, LglNlp(s, terminal)
        self.terminal = terminal
        self.options = {"ftol": ftol, "maxiter": max_iterations}
        # SLSQP wants inequalities as fun(z) ≥ 0: the terminal row negated.
        self.constraints = [
            {"type": "eq", "fun": self.nlp.defects, "jac": self.nlp.defect_jacobian},
            {"type": "ineq", "fun": lambda z: -self.nlp.terminal_row(z),
             "jac": lambda z: -self.nlp.terminal_gradient(z)},
        ]
        n, nlp = self.nlp.n, self.nlp
        shifted = nlp.tau + 2.0 * s["sample_time"] / s["horizon"]
        inside = shifted <= 1.0
        self.interpolated = int(inside.sum())
        self.shift_rows = lagrange_matrix(nlp.tau, shifted[inside])
        self.tail_offsets = (shifted[~inside] - 1.0) * nlp.h  # time past the old end
        self.solution = None  # node values (X, U) of the last accepted solve
        self.iterations = 0
        self.retries = 0

    def terminal_input(self, x):
        u = self.terminal["steady_input"] - self.terminal["K"] @ x
        # minimum/maximum rather than np.clip: the same, with less overhead per call.
        return np.minimum(np.maximum(u, self.s["input_lower"]), self.s["input_upper"])

    def cold_start(self, x):
        n = self.nlp.n
        u = np.clip(self.terminal["steady_input"], self.s["input_lower"], self.s["input_upper"])
        return self.nlp.pack(np.tile(x, (n, 1)), np.tile(u, (n, 1)))

    def shifted_start(self):
        old_x, old_u = self.solution
        n, m = self.nlp.n, self.interpolated
        x, u = np.empty_like(old_x), np.empty_like(old_u)
        x[:m], u[:m] = self.shift_rows @ old_x, self.shift_rows @ old_u
        # Past the old end: the terminal controller on the model, fixed-step
        # RK4 with 8 steps per gap (a guess only), states clipped to the box.
        model, theta, target = self.nlp.model, self.nlp.theta, self.nlp.model.target

        def rhs(state):
            return model.dynamics(target + state, self.terminal_input(state), theta)

        state, elapsed = old_x[-1].copy(), 0.0
        for i, until in zip(range(m, n), self.tail_offsets):
            step = (until - elapsed) / 8.0
            if step > 0.0:
                for _ in range(8):
                    k1 = rhs(state)
                    k2 = rhs(state + 0.5 * step * k1)
                    k3 = rhs(state + 0.5 * step * k2)
                    k4 = rhs(state + step * k3)
                    state = state + step / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            elapsed = until
            if not np.all(np.isfinite(state)):
                state = old_x[-1].copy()
            x[i] = np.clip(state, self.s["state_lower"], self.s["state_upper"])
            u[i] = self.terminal_input(state)
        return self.nlp.pack(x, u)

    def attempt(self, z):
        nlp = self.nlp
        z = np.clip(z, nlp.lower, nlp.upper)
        result = minimize(nlp.cost, z, jac=True, method="SLSQP", bounds=nlp.bounds,
                          constraints=self.constraints, options=self.options)
        self.iterations += result.nit
        if result.status != 0 and nlp.violation(result.x) > self.options["ftol"]:
            # As hps does for NLopt's SLSQP: a restart from where it stopped,
            # with a fresh quasi-Newton matrix, usually finishes.
            result = minimize(nlp.cost, result.x, jac=True, method="SLSQP", bounds=nlp.bounds,
                              constraints=self.constraints, options=self.options)
            self.iterations += result.nit
        # Status 9 is the iteration cap: feasible maybe, optimal not.
        accepted = result.status != 9 and nlp.violation(result.x) <= self.FEASIBILITY_TOLERANCE
        return accepted, result

    def solve(self, step, x):
        self.nlp.x0 = x
        self.nlp.cache_z = None
        warm = self.solution is not None
        accepted, result = self.attempt(self.shifted_start() if warm else self.cold_start(x))
        if not accepted and warm:
            self.retries += 1
            accepted, result = self.attempt(self.cold_start(x))
        if not accepted:
            raise SolveError(f"step {step}: SLSQP found no feasible optimum ({result.message}, "
                             f"violation {self.nlp.violation(result.x):.3g})")
        self.solution = self.nlp.unpack(result.x)
        return self.solution[1][0]


# --------------------------------------------------------------------------
# The closed loop (engine/mpc/closed_loop.cpp) and the plant (plant.cpp).


def time_of_step(k, dt):
    """k·Δt rounded to 12 significant digits, as hps records it."""
    t = k * dt
    return 0.0 if t == 0.0 else float(f"{t:.11e}")


def closed_loop(s, ftol, max_iterations):
    start, cpu_start = time.perf_counter(), time.process_time()
    terminal = design_terminal(s)
    controller = Controller(s, terminal, ftol, max_iterations)
    model, theta, target, tol = s["model"], s["theta"], s["model"].target, s["plant_tolerance"]
    dt, steps = s["sample_time"], s["steps"]
    states, inputs = np.empty((steps + 1, len(s["x0"]))), np.empty((steps + 1, len(s["input_lower"])))
    x = s["x0"].copy()
    plant_seconds = 0.0
    for k in range(steps + 1):
        states[k] = x
        inputs[k] = controller.solve(k, x)
        if k < steps:
            # Zero-order hold; Dormand–Prince 5(4) like hps's odeint stepper,
            # same tolerances, first trial step Δt/20.
            plant_start = time.perf_counter()
            u = inputs[k].copy()
            sol = solve_ivp(lambda t, y: model.dynamics(target + y, u, theta), (0.0, dt), x, method="RK45",
                            rtol=tol, atol=tol, first_step=dt / 20.0)
            if sol.status != 0 or not np.all(np.isfinite(sol.y[:, -1])):
                raise SolveError(f"step {k}: the plant integration failed ({sol.message})")
            x = sol.y[:, -1].copy()
            plant_seconds += time.perf_counter() - plant_start
    seconds, cpu_seconds = time.perf_counter() - start, time.process_time() - cpu_start
    return {"seconds": seconds, "cpu_seconds": cpu_seconds, "plant_seconds": plant_seconds, "states": states, "inputs": inputs,
            "times": [time_of_step(k, dt) for k in range(steps + 1)], "terminal": terminal,
            "iterations": controller.iterations, "retries": controller.retries, "solves": steps + 1}


def write_trajectory(path, s, run):
    names = s["model"].state_names + s["model"].input_names
    with open(path, "w") as f:
        f.write("time,quantity,value\n")
        for k, t in enumerate(run["times"]):
            values = list(run["states"][k]) + list(run["inputs"][k])
            for name, v in zip(names, values):
                f.write(f"{t!r},{name},{float(v)!r}\n")


# --------------------------------------------------------------------------
# The check against hps simulate --out DIR.


def read_trajectory(path):
    table = {}
    try:
        with open(path) as f:
            header = f.readline().strip()
            if header != "time,quantity,value":
                raise InputError(f"{path}: expected the header time,quantity,value, got {header!r}")
            for line in f:
                t, name, value = line.strip().split(",")
                table.setdefault(name, []).append((float(t), float(value)))
    except OSError as e:
        raise InputError(f"{path}: cannot read hps's trajectory ({e.strerror})") from None
    return table


def compare(s, run, hps_dir, limit):
    """Per quantity the largest |scipy − hps| relative to hps's range; True if all ≤ limit."""
    hps_dir = pathlib.Path(hps_dir)
    hps = read_trajectory(hps_dir / "trajectory.csv")
    names = s["model"].state_names + s["model"].input_names
    ours = np.hstack([run["states"], run["inputs"]])
    ok = True
    print(f"  trajectory against {hps_dir / 'trajectory.csv'} (largest |scipy - hps| / range of hps's values):")
    for q, name in enumerate(names):
        if name not in hps:
            raise InputError(f"{hps_dir}/trajectory.csv has no quantity {name!r}")
        times = np.array([t for t, _ in hps[name]])
        values = np.array([v for _, v in hps[name]])
        if len(times) != len(run["times"]) or np.max(np.abs(times - np.array(run["times"]))) > 1e-9:
            raise InputError(f"{hps_dir}/trajectory.csv: {name} is not on this run's time grid")
        diff = np.abs(ours[:, q] - values)
        span = values.max() - values.min()
        worst = int(np.argmax(diff))
        relative = diff[worst] / span if span > 0 else diff[worst]
        ok = ok and bool(relative <= limit)
        print(f"    {name:4s} {relative:9.2e}  (|d| = {diff[worst]:.3e} at t = {times[worst]:g}, range {span:.4g})")
    simulate = hps_dir / "simulate.json"
    if simulate.exists():
        with open(simulate) as f:
            reference = json.load(f)
        print("  terminal ingredients against simulate.json (largest relative difference):")
        found = find_terminal(reference)
        for key, ours_value in [("A", run["terminal"]["A"]), ("B", run["terminal"]["B"]),
                                ("K", run["terminal"]["K"]), ("P", run["terminal"]["P"]),
                                ("level", run["terminal"]["level"])]:
            if key not in found:
                print(f"    {key:5s} not in simulate.json")
                continue
            theirs = np.array(found[key], dtype=float).reshape(np.shape(ours_value))
            scale = max(np.max(np.abs(theirs)), 1e-300)
            print(f"    {key:5s} {np.max(np.abs(ours_value - theirs)) / scale:9.2e}")
    return ok


def find_terminal(reference):
    """The terminal block of simulate.json: A, B, K, P and the level a."""
    block = reference.get("terminal", reference)
    out = {}
    for key, names in [("A", ["a", "A"]), ("B", ["b", "B"]), ("K", ["k", "K"]), ("P", ["p", "P"]),
                       ("level", ["level", "a_level"])]:
        for name in names:
            if name in block and not isinstance(block[name], dict):
                out[key] = block[name]
                break
    return out


def check_derivatives(path):
    """Analytic derivatives against central differences at a random point."""
    s = load_scenario(path)
    nlp = LglNlp(s, design_terminal(s))
    nlp.x0 = s["x0"]
    z = np.random.default_rng(2019).uniform(0.2 * nlp.lower, 0.2 * nlp.upper)

    def numeric(fun, step=1e-6):
        columns = []
        for i in range(nlp.nz):
            e = np.zeros(nlp.nz)
            e[i] = step
            nlp.cache_z = None
            columns.append((np.atleast_1d(fun(z + e)) - np.atleast_1d(fun(z - e))) / (2.0 * step))
        nlp.cache_z = None
        return np.array(columns).T

    ok = True
    print(f"{path}: analytic against central differences (largest difference / largest entry)")
    for label, analytic, fun in [("cost gradient", nlp.cost(z)[1], lambda v: nlp.cost(v)[0]),
                                 ("defect Jacobian", nlp.defect_jacobian(z), nlp.defects),
                                 ("terminal gradient", nlp.terminal_gradient(z), nlp.terminal_row)]:
        approx = numeric(fun).reshape(np.shape(analytic))
        error = np.max(np.abs(analytic - approx)) / max(np.max(np.abs(analytic)), 1e-300)
        ok = ok and error <= 1e-6
        print(f"  {label:18s} {error:9.2e}")
    return ok


# --------------------------------------------------------------------------


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenarios", nargs="+", help="cstr, vdp, or a scenario file")
    parser.add_argument("--repeats", type=int, default=3, help="closed loops timed (median reported), default 3")
    # SLSQP stops when the cost changes by less than ftol (absolutely) and the
    # constraints' summed violation is below it. 1e-13: the CSTR's u1 then
    # agrees with hps to 1.6e-4 of its range (1e-12: 9.7e-4, 1e-10: 3.5e-3;
    # weakly curved directions); at 1e-14 the first CSTR step hits the cap.
    parser.add_argument("--ftol", type=float, default=1e-13,
                        help="SLSQP's ftol (its absolute cost-change and constraint tolerance), default 1e-13")
    parser.add_argument("--max-iterations", type=int, default=500, help="SLSQP iterations per solve, default 500")
    parser.add_argument("--out", help="write DIR/trajectory.csv (one scenario) or DIR/<name>/trajectory.csv")
    parser.add_argument("--compare-with", metavar="DIR",
                        help="hps simulate --out DIR of the same scenario (one scenario), or DIR/<name>/")
    parser.add_argument("--limit", type=float, default=1e-3,
                        help="largest trajectory difference accepted, relative to the range, default 1e-3")
    parser.add_argument("--json", help="write the timings to this file")
    parser.add_argument("--check-derivatives", action="store_true",
                        help="compare the analytic gradients and Jacobians with finite differences, then stop")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats: expected a positive integer")
    if not args.ftol > 0.0:
        parser.error("--ftol: expected a positive number")

    if args.check_derivatives:
        return 0 if all([check_derivatives(SCENARIOS.get(n, n)) for n in args.scenarios]) else 3

    several = len(args.scenarios) > 1
    summary, all_agree = {}, True
    for name in args.scenarios:
        path = SCENARIOS.get(name, name)
        label = name if name in SCENARIOS else pathlib.Path(name).stem
        s = load_scenario(path)
        runs = [closed_loop(s, args.ftol, args.max_iterations) for _ in range(args.repeats)]
        times = [r["seconds"] for r in runs]
        run = runs[0]
        median = statistics.median(times)
        cpu_median = statistics.median(r["cpu_seconds"] for r in runs)
        print(f"{label}: {path}")
        print(f"  closed loop {1e3 * median:.1f} ms (median of {args.repeats}: "
              f"{', '.join(f'{1e3 * t:.1f}' for t in times)}; CPU {1e3 * cpu_median:.1f} ms); plant {1e3 * run['plant_seconds']:.1f} ms of it; "
              f"{run['solves']} solves, {run['iterations'] / run['solves']:.2f} SLSQP iterations per solve, "
              f"{run['retries']} cold retries")
        summary[label] = {"scenario": str(path), "median_ms": 1e3 * median, "runs_ms": [1e3 * t for t in times],
                          "cpu_median_ms": 1e3 * cpu_median,
                          "plant_ms": 1e3 * run["plant_seconds"], "solves": run["solves"],
                          "iterations_per_solve": run["iterations"] / run["solves"], "retries": run["retries"]}
        if args.out:
            out = pathlib.Path(args.out) / label if several else pathlib.Path(args.out)
            out.mkdir(parents=True, exist_ok=True)
            write_trajectory(out / "trajectory.csv", s, run)
            print(f"  trajectory written to {out / 'trajectory.csv'}")
        if args.compare_with:
            hps_dir = pathlib.Path(args.compare_with) / label if several else pathlib.Path(args.compare_with)
            agree = compare(s, run, hps_dir, args.limit)
            summary[label]["agrees"] = agree
            all_agree = all_agree and agree
            print(f"  {'agrees' if agree else 'DOES NOT AGREE'} with hps to {args.limit:g} of each range")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=2)
    return 0 if all_agree else 3


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as e:
        print(f"scipy_reference: {e}", file=sys.stderr)
        sys.exit(2)
    except SolveError as e:
        print(f"scipy_reference: the closed loop failed: {e}", file=sys.stderr)
        sys.exit(1)
