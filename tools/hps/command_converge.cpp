#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "hps/io/csv_writer.hpp"
#include "hps/io/published_folder.hpp"
#include "hps/io/scenario_json.hpp"
#include "hps/uq/analysis/moment_comparison.hpp"
#include "hps/uq/run.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/option_checks.hpp"
#include "tools/hps/progress_bar.hpp"
#include "tools/hps/run_arguments.hpp"

namespace hps::cli {
namespace {

struct ConvergeArguments {
  std::string scenario, out;
  std::vector<int> orders;
  std::vector<long long> mc_samples{50, 200, 800};
  bool plot = false;
  StudyArguments study;
};

struct Level {
  std::string method, setting;
  uq::RunSummary summary;
  uq::Result result;
};

int converge(const ConvergeArguments& args, const mpc::ModelRegistry& registry) {
  uq::Scenario scenario = load(args.scenario, registry);
  apply_solver(scenario, args.study.solver);
  ProgressBar bar;  // serves every level in turn
  uq::RunOptions base = args.study.apply(scenario);
  if (args.study.progress) base.observer = &bar;
  std::vector<int> orders = args.orders;
  if (orders.empty()) {
    for (int p = 1; p <= base.gpc.order; ++p) orders.push_back(p);
  }
  if (orders.empty()) throw std::invalid_argument("--orders: expected at least one order (the scenario's order is 0)");
  std::sort(orders.begin(), orders.end());

  std::vector<Level> levels;
  std::vector<uq::RunOptions> options;
  for (const int order : orders) {
    uq::RunOptions o = base;
    o.method = uq::Method::Gpc;
    o.gpc.order = order;
    o.gpc.points = {order + 1};
    o.gpc.level = o.gpc.basis == uq::BasisKind::Tensor ? scenario.dimension() * order : order;
    levels.push_back({"gpc", "order " + std::to_string(order), {}, {}});
    options.push_back(o);
  }
  for (const long long n : args.mc_samples) {
    uq::RunOptions o = base;
    o.method = uq::Method::MonteCarlo;
    o.mc.samples = n;
    levels.push_back({"mc", std::to_string(n) + " samples", {}, {}});
    options.push_back(o);
  }
  const OptionNames names =
      with_option_names(study_option_names(), {{"study.gpc.order", "--orders"}, {"study.mc.samples", "--mc-samples"}});
  for (const uq::RunOptions& o : options) validate_study(scenario, o, names);
  const std::string folder = output_folder(args.out, args.scenario, "converge");
  io::PublishedFolder published(folder);
  for (std::size_t i = 0; i < levels.size(); ++i) {
    std::fprintf(stderr, "hps converge: %s, %s\n", levels[i].method == "gpc" ? "gPC" : "Monte Carlo",
                 levels[i].setting.c_str());
    levels[i].result = uq::run(scenario, options[i], &levels[i].summary);
  }
  // The reference: the highest gPC order.
  const uq::Result& reference = levels[orders.size() - 1].result;
  io::CsvWriter csv(published.file("converge.csv"), {"method", "setting", "samples", "wall_seconds", "quantity",
                                               "max_mean_diff", "max_var_diff", "relative_mean_diff",
                                               "relative_var_diff"});
  std::printf("hps converge: %s — differences from gPC order %d (largest over time, relative to the largest std / variance)\n\n",
              args.scenario.c_str(), orders.back());
  std::printf("  %-6s %-14s %8s %9s", "method", "setting", "samples", "wall [s]");
  for (const auto& q : reference.quantities) std::printf("  %9s mean %9s var", q.c_str(), q.c_str());
  std::printf("\n");
  for (const Level& level : levels) {
    const std::vector<uq::QuantityGap> gaps = uq::compare_moments(reference, level.result);
    std::printf("  %-6s %-14s %8lld %9.2f", level.method.c_str(), level.setting.c_str(),
                static_cast<long long>(level.summary.samples), level.summary.wall_seconds);
    for (const auto& gap : gaps) {
      const double std_scale = gap.reference_max_std > 0 ? gap.reference_max_std : 1.0;
      const double relative_mean = gap.max_mean_gap / std_scale;
      const double relative_var = gap.max_variance_gap / (std_scale * std_scale);
      std::printf("  %14.2e %13.2e", relative_mean, relative_var);
      csv.field(level.method).field(level.setting).field(static_cast<long long>(level.summary.samples));
      csv.field(level.summary.wall_seconds).field(gap.quantity).field(gap.max_mean_gap).field(gap.max_variance_gap);
      csv.field(relative_mean).field(relative_var).end_row();
    }
    std::printf("%s\n", level.summary.failed_samples > 0 ? "  (failed samples!)" : "");
  }
  csv.close();
  nlohmann::json j;
  j["scenario"] = args.scenario;
  j["reference"] = {{"method", "gpc"}, {"order", orders.back()}, {"samples", levels[orders.size() - 1].summary.samples}};
  j["settings"] = io::scenario_json(scenario, base);  // each level changes its order or sample count
  write_text(published.file("converge.json"), j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  published.publish();
  std::printf("\n  wrote %s/converge.csv and converge.json\n", folder.c_str());
  if (args.plot) run_plot_script(folder);
  return kSuccess;
}

}  // namespace

void add_converge_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto args = std::make_shared<ConvergeArguments>();
  CLI::App* cmd = app.add_subcommand("converge", "gPC at increasing order and MC at increasing N: how the moments settle");
  cmd->add_option("scenario", args->scenario, "Scenario file (TOML)")->required();
  cmd->add_option("--orders", args->orders, "gPC orders (default 1..the scenario's order); tensor grids get order+1 points")
      ->delimiter(',')
      ->check(an_integer<int>());
  cmd->add_option("--mc-samples", args->mc_samples, "Monte Carlo sample counts")
      ->delimiter(',')
      ->check(an_integer<long long>())
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder (default out/<scenario>/converge)");
  cmd->add_flag("--plot", args->plot, "Write the convergence figure");
  args->study.add_to(*cmd, false);
  cmd->callback([args, &registry, &exit_code] { exit_code = converge(*args, registry); });
}

}  // namespace hps::cli
