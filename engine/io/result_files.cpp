#include "hps/io/result_files.hpp"

#include <cmath>

#include "hps/io/csv_writer.hpp"
#include "hps/io/scenario_json.hpp"
#include "hps/io/text_file.hpp"
#include "hps/uq/analysis/gpc_error_summary.hpp"
#include "hps/version.hpp"

namespace hps::io {
namespace {

// JSON has no NaN: invalid values become null.
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// A gPC result adds its estimated errors of mean and variance beside them
// (Monte Carlo's standard errors are in mc_errors.csv with its extremes).
void write_moments(const std::string& path, const uq::Result& r) {
  std::vector<std::string> header{"time", "quantity", "mean", "var", "std", "skewness", "kurtosis"};
  const bool errors = r.mean_error.rows() == r.quantity_count() && r.mean_error.cols() == r.instant_count();
  if (errors) header.insert(header.end(), {"mean_error", "var_error"});
  CsvWriter csv(path, header);
  for (int k = 0; k < r.instant_count(); ++k) {
    for (int q = 0; q < r.quantity_count(); ++q) {
      csv.field(r.times(k)).field(r.quantities[q]).field(r.mean(q, k)).field(r.variance(q, k));
      csv.field(std::sqrt(r.variance(q, k))).field(r.skewness(q, k)).field(r.kurtosis(q, k));
      if (errors) csv.field(r.mean_error(q, k)).field(r.variance_error(q, k));
      csv.end_row();
    }
  }
  csv.close();
}

void write_sobol(const std::string& path, const uq::Result& r) {
  // Monte Carlo estimates come with their confidence intervals.
  const bool intervals = !r.first_order_sobol_low.empty();
  std::vector<std::string> header = {"time", "quantity", "parameter", "first_order", "total"};
  if (intervals) header.insert(header.end(), {"first_order_low", "first_order_high", "total_low", "total_high"});
  CsvWriter csv(path, header);
  for (int k = 0; k < r.instant_count(); ++k) {
    for (int q = 0; q < r.quantity_count(); ++q) {
      for (std::size_t p = 0; p < r.parameters.size(); ++p) {
        csv.field(r.times(k)).field(r.quantities[q]).field(r.parameters[p]);
        csv.field(r.first_order_sobol[p](q, k)).field(r.total_sobol[p](q, k));
        if (intervals) {
          csv.field(r.first_order_sobol_low[p](q, k)).field(r.first_order_sobol_high[p](q, k));
          csv.field(r.total_sobol_low[p](q, k)).field(r.total_sobol_high[p](q, k));
        }
        csv.end_row();
      }
    }
  }
  csv.close();
}

void write_mc_errors(const std::string& path, const uq::Result& r) {
  CsvWriter csv(path, {"time", "quantity", "mean_se", "var_se", "min", "max"});
  for (int k = 0; k < r.instant_count(); ++k) {
    for (int q = 0; q < r.quantity_count(); ++q) {
      csv.field(r.times(k)).field(r.quantities[q]).field(r.mean_standard_error(q, k));
      csv.field(r.variance_standard_error(q, k)).field(r.minimum(q, k)).field(r.maximum(q, k)).end_row();
    }
  }
  csv.close();
}

void write_samples(const std::string& path, const uq::Result& r) {
  CsvWriter csv(path, {"sample", "time", "quantity", "value"});
  for (const auto& s : r.samples) {
    for (int k = 0; k < s.values.cols(); ++k) {
      for (int q = 0; q < s.values.rows(); ++q) {
        csv.field(static_cast<long long>(s.index)).field(r.times(k)).field(r.quantities[q]).field(s.values(q, k)).end_row();
      }
    }
  }
  csv.close();
}

void write_nodes(const std::string& path, const uq::Scenario& scenario, const uq::Result& r) {
  const mpc::ModelInfo& info = scenario.model->info();
  std::vector<std::string> header{"sample", "weight"};
  for (const auto& p : r.parameters) header.push_back("xi_" + p);
  for (const auto& p : info.parameter_names) header.push_back(p);
  header.insert(header.end(), {"terminal_level", "terminal_max_level"});
  for (int i = 0; i < info.nx(); ++i)
    for (int j = 0; j < info.nx(); ++j) header.push_back("P" + std::to_string(i + 1) + std::to_string(j + 1));
  header.push_back("failed");
  CsvWriter csv(path, header);
  for (const auto& s : r.samples) {
    csv.field(static_cast<long long>(s.index)).field(s.weight);
    for (Eigen::Index i = 0; i < s.xi.size(); ++i) csv.field(s.xi(i));
    for (Eigen::Index i = 0; i < s.theta.size(); ++i) csv.field(s.theta(i));
    csv.field(s.terminal_level).field(s.terminal_max_level);
    for (int i = 0; i < info.nx(); ++i)
      for (int j = 0; j < info.nx(); ++j)
        csv.field(s.terminal_p.size() > 0 ? s.terminal_p(i, j) : std::nan(""));
    csv.field(static_cast<long long>(s.failed ? 1 : 0)).end_row();
  }
  csv.close();
}

}  // namespace

nlohmann::json summary_json(const uq::Scenario& scenario, const uq::RunOptions& options, const uq::Result& result,
                            const uq::RunSummary& s) {
  nlohmann::json j;
  j["version"] = std::string(version());
  j["method"] = uq::method_name(s.method);
  j["solver"] = s.solver;
  j["samples"] = s.samples;
  j["failed_samples"] = s.failed_samples;
  j["used_samples"] = result.used_samples;
  j["threads"] = s.threads;
  j["wall_seconds"] = s.wall_seconds;
  j["cpu_seconds"] = s.cpu_seconds;
  if (s.parts > 1) {  // resumed: the times above are the last part's
    j["parts"] = s.parts;
    j["wall_seconds_all_parts"] = s.all_parts_wall_seconds;
    j["cpu_seconds_all_parts"] = s.all_parts_cpu_seconds;
  }
  j["samples_per_second"] = s.samples_per_second();
  j["mpc_solves"] = s.solves;
  j["mpc_retries"] = s.retries;
  j["mpc_fallbacks"] = s.fallbacks;
  j["mean_sqp_iterations"] = s.mean_sqp_iterations;
  j["max_sqp_iterations"] = s.max_sqp_iterations;
  j["mean_closed_loop_seconds"] = s.mean_sample_seconds;
  j["moments_valid"] = s.moments_valid;
  j["first_invalid_time"] =
      result.first_invalid_instant >= 0 ? nlohmann::json(result.times(result.first_invalid_instant)) : nlohmann::json(nullptr);
  j["terminal_max_level"] = {{"min", number_or_null(s.min_max_level)},
                             {"max", number_or_null(s.max_max_level)},
                             {"samples_with_level_above_max", s.samples_level_exceeds_max}};
  if (result.method == uq::Method::Gpc && result.expansion) {
    // The settings the study ran with: an automatic choice as it was made.
    const uq::GpcOptions g = uq::resolve_algorithm(options, scenario.dimension()).gpc;
    const bool adaptive = g.algorithm == uq::GpcAlgorithm::Adaptive;
    const bool leja = g.rule == uq::RuleKind::Leja || adaptive;
    j["gpc"] = {{"algorithm", uq::algorithm_name(g.algorithm)},
                {"grid", adaptive ? "adaptive" : uq::grid_name(g.grid)},
                {"rule", leja ? "leja" : "gauss"},
                {"nodes", result.used_samples},
                {"order", g.order},
                {"basis", uq::basis_name(g.basis)},
                {"terms", result.expansion->basis().size()}};
    if (!s.algorithm_reason.empty()) j["gpc"]["chosen_because"] = s.algorithm_reason;
    if (g.algorithm == uq::GpcAlgorithm::Regression) {
      j["gpc"]["grid"] = "regression";
      j["gpc"]["design"] = uq::sampling_name(g.design);
      j["gpc"]["seed"] = options.mc.seed;
      j["gpc"]["max_runs"] = g.max_runs;
      j["gpc"]["max_degree"] = g.max_degree;
      j["gpc"]["q"] = g.q;
    }
    if (const auto e = uq::largest_estimated_errors(result)) {
      const auto entry = [](const uq::LargestEstimatedError& x) {
        return nlohmann::json{{"quantity", x.quantity}, {"value", x.value}, {"time", x.time}, {"relative", x.relative}};
      };
      j["gpc"]["largest_estimated_error"] = {{"mean", entry(e->mean)}, {"variance", entry(e->variance)}};
    }
  } else {
    j["mc"] = {{"sampling", uq::sampling_name(options.mc.sampling)},
               {"seed", options.mc.seed},
               {"control_variate", options.mc.control_variate}};
    if (options.mc.sobol) {
      j["mc"]["sobol"] = {{"base_samples", options.mc.samples},
                          {"closed_loops", s.samples},
                          {"rows_used", s.sobol_rows_used},
                          {"bootstrap_resamples", options.mc.sobol_bootstrap},
                          {"confidence", options.mc.sobol_confidence}};
    }
    if (options.mc.control_variate) {
      j["mc"]["variance_reduction"] = {{"mean", s.mean_variance_reduction}, {"variance", s.variance_variance_reduction}};
      j["mc"]["stratified"] = uq::resolve_algorithm(options, scenario.dimension()).mc.stratified;
      if (!s.algorithm_reason.empty()) j["mc"]["chosen_because"] = s.algorithm_reason;
    }
  }
  if (!s.sparse_fits.empty()) {
    nlohmann::json fits = nlohmann::json::array();
    for (const uq::RunSummary::SparseFit& f : s.sparse_fits) {
      fits.push_back({{"quantity", f.quantity},
                      {"degree", f.degree},
                      {"terms", f.terms},
                      {"components", f.components},
                      {"loo_error", f.loo_error}});
    }
    j["sparse_expansion"] = fits;
  }
  nlohmann::json peaks = nlohmann::json::object();
  for (int q = 0; q < result.quantity_count(); ++q) {
    const auto [low, high] = result.band_extremes(q, 3.0);
    peaks[result.quantities[q]] = {{"min_mean_minus_3std", number_or_null(low)}, {"max_mean_plus_3std", number_or_null(high)}};
  }
  j["band_3std"] = peaks;
  // The measured accuracy of the closed loops (engine/uq/study/noise_floor.hpp):
  // below `resolution` a standard deviation is solver noise.
  nlohmann::json floor = {{"source", s.noise_floor_source}, {"noise_probes", options.noise_probes}};
  for (std::size_t q = 0; q < s.quantities.size() && q < s.noise_floor.size(); ++q) {
    floor["resolution"][s.quantities[q]] = s.noise_floor[q];
    if (q < s.unresolved_instants.size()) floor["instants_below_resolution"][s.quantities[q]] = s.unresolved_instants[q];
  }
  j["noise_floor"] = floor;
  if (s.kinks.used) {
    if (result.method == uq::Method::Gpc) j["gpc"]["grid"] = "kinks";
    j[s.kinks.strata_for_control_variate ? "strata" : "kinks"] = {{"found", s.kinks.found},
                  {"input", s.kinks.input},
                  {"bound", s.kinks.bound},
                  {"switch_step", s.kinks.switch_step},
                  {"direction", s.kinks.direction},
                  {"cuts", s.kinks.cuts},
                  {"points_along", s.kinks.points_along},
                  {"points_across", s.kinks.points_across},
                  {"pilot_runs", s.kinks.pilot_runs}};
    if (!s.kinks.switch_steps.empty()) {
      nlohmann::json& kinks = j[s.kinks.strata_for_control_variate ? "strata" : "kinks"];
      nlohmann::json per_slab = nlohmann::json::array();
      for (const auto& slab : s.kinks.switch_steps) {
        nlohmann::json counts = nlohmann::json::array();
        for (const uq::RunSummary::KinkReport::StepCount& c : slab) counts.push_back({{"step", c.step}, {"runs", c.runs}});
        per_slab.push_back(counts);
      }
      kinks["switch_steps"] = per_slab;
      kinks["mispredicted_mass"] = s.kinks.mispredicted_mass;
    }
  }
  if (!s.refinement_stop.empty()) {
    nlohmann::json history = nlohmann::json::array();
    for (const uq::RunSummary::RefinementStep& step : s.refinement) {
      history.push_back({{"refined", step.refined}, {"runs", step.runs}, {"mean_estimate", step.mean_estimate},
                         {"variance_estimate", step.variance_estimate}});
    }
    j["refinement"] = {{"rule", "leja"},
                       {"tolerance", s.tolerance},
                       {"max_runs", options.gpc.max_runs},
                       {"stop", s.refinement_stop},
                       {"tolerance_met", s.refinement_stop == "tolerance"},
                       {"history", history}};
  }
  nlohmann::json failures = nlohmann::json::array();
  const mpc::ModelInfo& info = scenario.model->info();
  const auto theta_json = [&](const Eigen::VectorXd& theta) {
    nlohmann::json t = nlohmann::json::object();
    for (int i = 0; i < info.ntheta(); ++i) t[info.parameter_names[i]] = theta(i);
    return t;
  };
  for (const auto& f : result.failures) {
    failures.push_back({{"sample", f.index}, {"theta", theta_json(f.theta)}, {"step", f.step}, {"time", f.time}, {"reason", f.reason}});
  }
  j["failures"] = failures;
  if (options.keep_samples) {
    nlohmann::json samples = nlohmann::json::array();
    for (const auto& rec : result.samples) samples.push_back({{"sample", rec.index}, {"theta", theta_json(rec.theta)}});
    j["sample_parameters"] = samples;
  }
  nlohmann::json run = {{"threads", options.threads}, {"max_in_flight", options.max_in_flight}};
  j["run_options"] = run;
  // The terminal design at the nominal parameters (each gPC node's is in nodes.csv).
  try {
    j["terminal_nominal"] = terminal_json(mpc::design_terminal(*scenario.model, scenario.nominal_theta, scenario.problem));
  } catch (const std::exception& e) {
    j["terminal_nominal"] = {{"error", e.what()}};
  }
  j["scenario"] = scenario_json(scenario, uq::resolve_algorithm(options, scenario.dimension()));
  return j;
}

void write_result_files(const std::string& folder, const uq::Scenario& scenario, const uq::RunOptions& options,
                        const uq::Result& result, const uq::RunSummary& summary) {
  write_moments(folder + "/moments.csv", result);
  if (result.method == uq::Method::Gpc) {
    write_sobol(folder + "/sobol.csv", result);
    write_nodes(folder + "/nodes.csv", scenario, result);
  } else {
    write_mc_errors(folder + "/mc_errors.csv", result);
    if (!result.first_order_sobol.empty()) write_sobol(folder + "/sobol.csv", result);
  }
  if (options.keep_samples) write_samples(folder + "/samples.csv", result);
  // A path with bytes that are not UTF-8 (the scenario's, in the echo) is
  // written with U+FFFD in their place rather than failing after the study.
  const nlohmann::json j = summary_json(scenario, options, result, summary);
  write_text_file(folder + "/summary.json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace hps::io
