#include "hps/io/scenario_file.hpp"

#include <fstream>
#include <sstream>

#include "hps/io/equation_model_file.hpp"
#include "hps/io/event_reader.hpp"
#include "hps/io/toml_section.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/study/bounded_file.hpp"
#include "hps/uq/study/validate_run_options.hpp"

namespace hps::io {
namespace {

chaos::Germ read_germ(TomlSection& s, const chaos::Germ& fallback) {
  const auto name = s.optional_string("germ");
  if (!name) return fallback;
  if (*name == "uniform" || *name == "legendre") return chaos::Germ::legendre();
  if (*name == "normal" || *name == "hermite") return chaos::Germ::hermite();
  if (*name == "exponential" || *name == "laguerre") return chaos::Germ::laguerre(0);
  s.fail("germ", "expected \"uniform\" (Legendre), \"normal\" (Hermite) or \"exponential\" (Laguerre), got \"" +
                     *name + "\"");
}

chaos::Distribution read_distribution(TomlSection& s) {
  const std::string kind = s.string("distribution");
  try {
    if (kind == "normal") return chaos::Distribution::normal(s.number("mean"), s.number("std"));
    if (kind == "uniform") return chaos::Distribution::uniform(s.number("lower"), s.number("upper"));
    if (kind == "gamma") return chaos::Distribution::gamma(s.number("shape"), s.number("scale"));
    if (kind == "exponential") return chaos::Distribution::exponential(s.number("scale"));
    if (kind == "beta") {
      return chaos::Distribution::beta(s.number("alpha"), s.number("beta"), s.optional_number("lower").value_or(0.0),
                                       s.optional_number("upper").value_or(1.0));
    }
    if (kind == "weibull") {
      const double shape = s.number("shape"), scale = s.number("scale");
      return chaos::Distribution::weibull(shape, scale, read_germ(s, chaos::Distribution::default_weibull_germ(shape)));
    }
    if (kind == "lognormal") {
      const double mu = s.number("mu"), sigma = s.number("sigma");
      return chaos::Distribution::lognormal(mu, sigma, read_germ(s, chaos::Germ::hermite()));
    }
    if (kind == "truncated_normal") {
      const double mean = s.number("mean"), sd = s.number("std"), lower = s.number("lower"), upper = s.number("upper");
      return chaos::Distribution::truncated_normal(mean, sd, lower, upper, read_germ(s, chaos::Germ::legendre()));
    }
  } catch (const std::invalid_argument& e) {
    s.fail("", e.what());
  }
  s.fail("distribution",
         "expected one of normal, uniform, gamma, exponential, beta, weibull, lognormal, truncated_normal; got \"" +
             kind + "\"");
}

void read_parameters(TomlSection& root, uq::Scenario& scenario) {
  const mpc::ModelInfo& info = scenario.model->info();
  scenario.nominal_theta = info.nominal_parameters;
  auto section = root.optional_section("parameters");
  if (!section) return;
  for (const std::string& name : section->keys()) {
    if (info.parameter_index(name) < 0) {
      std::string known;
      for (const auto& p : info.parameter_names) known += " " + p;
      section->fail(name, "model '" + info.name + "' has no parameter of this name (its parameters:" + known + ")");
    }
  }
  // In the model's parameter order, which is the order of the germs.
  for (int index = 0; index < info.ntheta(); ++index) {
    const std::string& name = info.parameter_names[index];
    if (!section->has(name)) continue;
    TomlSection p = section->section(name);
    if (p.has("value")) {
      scenario.nominal_theta(index) = p.number("value");
    } else {
      uq::UncertainParameter u{name, index, read_distribution(p)};
      scenario.nominal_theta(index) = u.distribution.mean();
      scenario.uncertain.push_back(std::move(u));
    }
    p.finish();
  }
  section->finish();
}

Eigen::VectorXd vector_or(TomlSection& s, const std::string& key, const Eigen::VectorXd& fallback) {
  return s.has(key) ? s.vector(key) : fallback;
}

void read_mpc(TomlSection& root, uq::Scenario& scenario) {
  const mpc::ModelInfo& info = scenario.model->info();
  TomlSection s = root.section("mpc");
  mpc::MpcProblem p = mpc::MpcProblem::with_model_defaults(info);
  p.nodes = s.int_value("nodes");
  p.horizon = s.number("horizon");
  p.sample_time = s.number("sample_time");
  p.final_time = s.number("final_time");
  p.state_weight = s.matrix_or_diagonal("Q");
  p.input_weight = s.matrix_or_diagonal("R");
  p.initial_state = s.vector("x0");
  p.state_lower = vector_or(s, "state_lower", p.state_lower);
  p.state_upper = vector_or(s, "state_upper", p.state_upper);
  p.input_lower = vector_or(s, "input_lower", p.input_lower);
  p.input_upper = vector_or(s, "input_upper", p.input_upper);
  p.state_scale = vector_or(s, "state_scale", p.state_scale);
  p.input_scale = vector_or(s, "input_scale", p.input_scale);
  p.terminal_scale = s.optional_number("terminal_scale").value_or(1.0);
  TomlSection t = s.section("terminal");
  const std::string gain = t.optional_string("gain").value_or("poles");
  if (gain == "poles") {
    p.terminal.gain = mpc::TerminalGain::PolePlacement;
    p.terminal.poles = t.vector("poles");
  } else if (gain == "lqr") {
    p.terminal.gain = mpc::TerminalGain::Lqr;
  } else {
    t.fail("gain", "expected \"poles\" or \"lqr\", got \"" + gain + "\"");
  }
  if (t.is_string("level")) {
    const std::string level = t.string("level");
    if (level != "max") t.fail("level", "expected a positive number or \"max\", got \"" + level + "\"");
    p.terminal.level_rule = mpc::TerminalLevel::Maximal;
    p.terminal.level_fraction = t.optional_number("level_fraction").value_or(1.0);
  } else {
    p.terminal.level_rule = mpc::TerminalLevel::Fixed;
    p.terminal.level = t.number("level");
  }
  t.finish();
  s.finish();
  scenario.problem = p;
}

// An optional number key; an absent key keeps `target`. The ranges of all
// settings are their types' validate() (through Scenario::validate and
// uq::validate below), the one place the library and the reader share.
void read_number(TomlSection& s, const std::string& key, double& target) {
  target = s.optional_number(key).value_or(target);
}

// [solver.sqp]: the SQP backend's own settings (mpc::SqpOptions).
void read_sqp_solver(TomlSection& s, mpc::SqpOptions& o) {
  o.max_iterations = s.optional_int("max_iterations").value_or(o.max_iterations);
  read_number(s, "stationarity_tolerance", o.stationarity_tolerance);
  read_number(s, "feasibility_tolerance", o.feasibility_tolerance);
  read_number(s, "complementarity_tolerance", o.complementarity_tolerance);
  read_number(s, "eigenvalue_floor", o.eigenvalue_floor);
  o.fall_back_to_slsqp = s.optional_boolean("fall_back_to_slsqp").value_or(o.fall_back_to_slsqp);
  if (const auto name = s.optional_string("qp_solver")) {
    const auto kind = mpc::parse_sqp_qp_solver(*name);
    if (!kind) s.fail("qp_solver", "expected \"active_set\" or \"interior_point\", got \"" + *name + "\"");
    o.qp_solver = *kind;
  }
  s.finish();
}

// An optional string key naming one of an enumeration's values.
template <class Enum>
Enum read_choice(TomlSection& s, const std::string& key, Enum fallback, std::optional<Enum> (*parse)(std::string_view),
                 const char* expected) {
  if (!s.has(key)) return fallback;
  const std::string text = s.string(key);
  if (const auto value = parse(text)) return *value;
  s.fail(key, std::string("expected ") + expected + ", got \"" + text + "\"");
}

void read_solver(TomlSection& root, uq::Scenario& scenario) {
  mpc::MpcOptions& o = scenario.mpc;
  auto section = root.optional_section("solver");
  if (!section) return;
  TomlSection& s = *section;
  o.solver = read_choice(s, "name", o.solver, mpc::parse_solver, "\"slsqp\" or \"sqp\"");
  read_number(s, "relative_cost_tolerance", o.relative_cost_tolerance);
  read_number(s, "relative_step_tolerance", o.relative_step_tolerance);
  read_number(s, "constraint_tolerance", o.constraint_tolerance);
  read_number(s, "stall_step_tolerance", o.stall_step_tolerance);
  read_number(s, "feasibility_tolerance", o.feasibility_tolerance);
  read_number(s, "plant_tolerance", o.plant_tolerance);
  o.max_iterations = s.optional_int("max_iterations").value_or(o.max_iterations);
  o.warm_start = s.optional_boolean("warm_start").value_or(o.warm_start);
  o.retry_cold_start = s.optional_boolean("retry_cold_start").value_or(o.retry_cold_start);
  if (auto sqp = s.optional_section("sqp")) read_sqp_solver(*sqp, o.sqp);
  s.finish();
}

void read_study(TomlSection& root, uq::Scenario& scenario) {
  uq::RunOptions& r = scenario.study;
  auto section = root.optional_section("study");
  if (!section) return;
  TomlSection& s = *section;
  r.method = read_choice(s, "method", r.method, uq::parse_method, "\"gpc\" or \"mc\"");
  if (auto g = s.optional_section("gpc")) {
    const bool algorithm_given = g->has("algorithm");
    r.gpc.algorithm = read_choice(*g, "algorithm", r.gpc.algorithm, uq::parse_algorithm,
                                  "\"grid\", \"adaptive\", \"kinks\", \"regression\" or \"auto\"");
    r.gpc.grid = read_choice(*g, "grid", r.gpc.grid, uq::parse_grid, "\"tensor\" or \"smolyak\"");
    if (g->has("points")) r.gpc.points = g->integers("points");
    r.gpc.level = g->optional_int("level").value_or(r.gpc.level);
    r.gpc.order = g->optional_int("order").value_or(r.gpc.order);
    r.gpc.basis = read_choice(*g, "basis", r.gpc.basis, uq::parse_basis, "\"total\", \"tensor\" or \"hyperbolic\"");
    r.gpc.q = g->optional_number("q").value_or(r.gpc.q);
    r.gpc.rule = read_choice(*g, "rule", r.gpc.rule, uq::parse_rule, "\"gauss\" or \"leja\"");
    r.gpc.tolerance = g->optional_number("tolerance").value_or(r.gpc.tolerance);
    if (const auto max_runs = g->optional_integer("max_runs")) r.gpc.max_runs = *max_runs;
    r.gpc.design = read_choice(*g, "design", r.gpc.design, uq::parse_sampling, "\"random\", \"lhs\" or \"sobol\"");
    r.gpc.max_degree = g->optional_int("max_degree").value_or(r.gpc.max_degree);
    // The older spellings of two algorithms: a tolerance alone means the
    // adaptive grid, kinks = true the split.
    const bool kinks = g->optional_boolean("kinks").value_or(false);
    if (!algorithm_given && r.gpc.tolerance > 0) r.gpc.algorithm = uq::GpcAlgorithm::Adaptive;
    if (kinks && !algorithm_given) r.gpc.algorithm = uq::GpcAlgorithm::KinkSplit;
    if (kinks && r.gpc.algorithm != uq::GpcAlgorithm::KinkSplit) {
      g->fail("kinks", "contradicts algorithm = \"" + std::string(uq::algorithm_name(r.gpc.algorithm)) +
                           "\" (kinks = true is algorithm = \"kinks\")");
    }
    r.gpc.pilot = read_choice(*g, "pilot", r.gpc.pilot, uq::parse_pilot, "\"corners\" or \"gauss\"");
    r.gpc.pilot_points = g->optional_int("pilot_points").value_or(r.gpc.pilot_points);
    r.gpc.points_along = g->optional_int("points_along").value_or(r.gpc.points_along);
    r.gpc.points_across = g->optional_int("points_across").value_or(r.gpc.points_across);
    r.gpc.kink_reach = g->optional_number("kink_reach").value_or(r.gpc.kink_reach);
    g->finish();
  }
  if (auto m = s.optional_section("mc")) {
    if (const auto samples = m->optional_integer("samples")) r.mc.samples = *samples;
    if (const auto seed = m->optional_integer("seed")) {
      if (*seed < 0) m->fail("seed", "expected a non-negative integer");
      r.mc.seed = static_cast<std::uint64_t>(*seed);
    }
    r.mc.sampling = read_choice(*m, "sampling", r.mc.sampling, uq::parse_sampling, "\"random\", \"lhs\" or \"sobol\"");
    r.mc.control_variate = m->optional_boolean("control_variate").value_or(r.mc.control_variate);
    r.mc.sobol = m->optional_boolean("sobol").value_or(r.mc.sobol);
    r.mc.sobol_bootstrap = m->optional_int("sobol_bootstrap").value_or(r.mc.sobol_bootstrap);
    r.mc.sobol_confidence = m->optional_number("sobol_confidence").value_or(r.mc.sobol_confidence);
    m->finish();
  }
  s.finish();
}

// The line of a dotted key (e.g. "mpc.x0") for errors found after reading.
int line_of_path(const toml::table& root, const std::string& key) {
  const toml::node_view<const toml::node> node = root.at_path(key);
  if (node) return static_cast<int>(node.node()->source().begin.line);
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? 0 : line_of_path(root, key.substr(0, dot));
}

}  // namespace

uq::Scenario parse_scenario(std::string_view text, const std::string& name, const mpc::ModelRegistry& models) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(name, static_cast<int>(e.source().begin.line), "",
                        "not valid TOML: " + std::string(e.description()));
  }
  uq::Scenario scenario;
  scenario.source = name;
  TomlSection top(root, "", name);
  top.optional_string("description");
  TomlSection model = top.section("model");
  if (defines_equation_model(model)) {
    scenario.model = read_equation_model(model, text, scenario.warnings);
  } else {
    const std::string model_name = model.string("name");
    try {
      scenario.model = models.make(model_name);
    } catch (const std::invalid_argument& e) {
      model.fail("name", e.what());
    }
  }
  model.finish();
  read_parameters(top, scenario);
  read_mpc(top, scenario);
  read_solver(top, scenario);
  read_study(top, scenario);
  scenario.events = read_events(top, scenario);
  top.finish();
  std::vector<SettingProblem> problems = scenario.validate();
  for (SettingProblem& p : uq::validate(scenario.study, scenario.dimension())) problems.push_back(std::move(p));
  if (!problems.empty()) {
    std::vector<ScenarioProblem> located;
    for (SettingProblem& p : problems) located.push_back({line_of_path(root, p.key), 0, p.key, std::move(p.message)});
    throw ScenarioError(name, std::move(located));
  }
  return scenario;
}

uq::Scenario load_scenario(const std::string& path, const mpc::ModelRegistry& models) {
  std::string text;
  try {
    text = uq::read_bounded_file(path, kMaxScenarioFileBytes);
  } catch (const uq::BoundedFileError& e) {
    const std::string why = e.what();
    throw ScenarioError(path, 0, "", why.rfind("cannot open", 0) == 0 ? why : "the scenario file " + why);
  }
  return parse_scenario(text, path, models);
}

}  // namespace hps::io
