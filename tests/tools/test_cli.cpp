#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hps/io/number_format.hpp"
#include "hps/io/scenario_file.hpp"
#include "hps/uq/run.hpp"
#include "hps/models/registry.hpp"
#include "tests/support/study_output.hpp"
#include "tests/support/test_folder.hpp"

// End-to-end runs of every hps command on both paper scenarios with small
// sample counts: exit codes, the schema of every output, and values equal to
// what the library API gives for the same settings (the program is a thin
// layer over it).

namespace {

namespace fs = std::filesystem;
using hps::testing::TestFolder;

using hps::testing::Command;
using hps::testing::file_text;
using hps::testing::study_files;

// Runs the program and reads what it prints (stdout and stderr) through a
// pipe; `hps_plain` for commands without a progress report.
Command hps_plain(const std::string& arguments) {
  return hps::testing::run_command(std::string(HPS_BINARY) + " " + arguments);
}

Command hps(const std::string& arguments) { return hps_plain(arguments + " --no-progress"); }

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string field;
    while (std::getline(s, field, ',')) fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

std::string header_of(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string scenario(const char* name) { return std::string(HPS_SOURCE_DIR) + "/models/" + name; }

TEST(Cli, ModelsListsEveryBuiltInModelWithUnitsAndBounds) {
  const Command c = hps_plain("models");
  EXPECT_EQ(c.exit_code, 0) << c.output;
  for (const char* name : {"cstr:", "van_der_pol:", "cart_pole:"}) EXPECT_NE(c.output.find(name), std::string::npos) << name;
  EXPECT_NE(c.output.find("kJ/s"), std::string::npos);
  // The models' default bounds (models/cstr.hpp, models/cart_pole.hpp).
  EXPECT_NE(c.output.find("CA - target in [-1, 1], T - target in [-100, 100]"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("u1 in [-1, 1], u2 in [-92, 92]"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("F in [-10, 10]"), std::string::npos) << c.output;
}

TEST(Cli, ModelsOfAFileShowsTheBoundsTheFileSets) {
  // The paper's CSTR file with its input bounds narrowed: the description
  // shows the file's bounds, not the model's defaults.
  const TestFolder folder;
  std::string text = file_text(scenario("cstr_paper.toml"));
  const std::string bound = "input_upper = [1.0, 92.0]";
  ASSERT_NE(text.find(bound), std::string::npos);
  text.replace(text.find(bound), bound.size(), "input_upper = [0.5, 80.0]");
  const fs::path file = folder / "narrow.toml";
  std::ofstream(file) << text;
  const Command c = hps_plain("models " + file.string());
  EXPECT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("CA - target in [-1, 1], T - target in [-100, 100]"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("u1 in [-1, 0.5], u2 in [-92, 80]"), std::string::npos) << c.output;
}

TEST(Cli, ProgramOptionsAreAcceptedAfterTheSubcommand) {
  // --log-level belongs to the program; before or after the subcommand it
  // shows the engine's info messages (the study's start) on stderr.
  const TestFolder folder;
  for (const std::string& arguments :
       {"--log-level info run " + scenario("cstr_paper.toml"), "run " + scenario("cstr_paper.toml") + " --log-level info"}) {
    const Command c = hps(arguments + " --order 1 --points 2 --surrogate-samples 0 --out " + (folder / "out").string());
    EXPECT_EQ(c.exit_code, 0) << arguments << "\n" << c.output;
    EXPECT_NE(c.output.find("hps info:"), std::string::npos) << arguments << "\n" << c.output;
  }
  const Command quiet = hps("run " + scenario("cstr_paper.toml") + " --order 1 --points 2 --surrogate-samples 0 --out " +
                            (folder / "quiet").string());
  EXPECT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("hps info:"), std::string::npos) << quiet.output;
}

TEST(Cli, CheckAcceptsThePaperScenariosAndNamesErrors) {
  for (const char* file : {"cstr_paper.toml", "vdp_paper.toml"}) {
    const Command c = hps_plain("check " + scenario(file));
    EXPECT_EQ(c.exit_code, 0) << c.output;
    EXPECT_NE(c.output.find("valid"), std::string::npos);
  }
  // The germs by the names the files give them: the paper's VdP keeps B on a
  // uniform germ; the CSTR's normal parameters are on Hermite ones.
  const Command vdp = hps_plain("check " + scenario("vdp_paper.toml"));
  EXPECT_NE(vdp.output.find("weibull(shape=1, scale=0.1), germ uniform (Legendre)"), std::string::npos) << vdp.output;
  EXPECT_NE(hps_plain("check " + scenario("cstr_paper.toml")).output.find("germ normal (Hermite)"), std::string::npos);
  // The study it states is the algorithm the file asks for.
  const Command paper = hps_plain("check " + scenario("cstr_paper.toml"));
  EXPECT_NE(paper.output.find("study: gPC, tensor grid, order 5"), std::string::npos) << paper.output;
  const Command eight = hps_plain("check " + scenario("cstr8_equations.toml"));
  EXPECT_NE(eight.output.find("study: gPC by sparse regression on 500 closed loops (lhs design), degree <= 6"),
            std::string::npos)
      << eight.output;
  const TestFolder folder;
  const fs::path bad = folder / "bad.toml";
  std::ofstream(bad) << "[model]\nname = \"cstr\"\n[mpc]\nnodes = \"ten\"\n";
  const Command c = hps_plain("check " + bad.string());
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.output.find(bad.string() + ":4: mpc.nodes: expected an integer"), std::string::npos) << c.output;
}

TEST(Cli, SimulateWritesTheTrajectory) {
  const TestFolder folder;
  for (const char* file : {"cstr_paper.toml", "vdp_paper.toml"}) {
    const fs::path out = folder / (std::string("simulate_") + file);
    const Command c = hps_plain("simulate " + scenario(file) + " --out " + out.string());
    ASSERT_EQ(c.exit_code, 0) << c.output;
    EXPECT_NE(c.output.find("MPC solves"), std::string::npos);
    const auto rows = read_csv(out / "trajectory.csv");
    EXPECT_EQ(header_of(out / "trajectory.csv"), "time,quantity,value");
    const auto s = hps::io::load_scenario(scenario(file), hps::models::builtin_models());
    const std::size_t quantities = s.quantity_names().size();
    ASSERT_EQ(rows.size(), 1 + (s.problem.steps() + 1) * quantities);
    EXPECT_EQ(rows[1][0], "0");
    EXPECT_EQ(rows[1][1], s.quantity_names()[0]);
    EXPECT_EQ(std::stod(rows[1][2]), s.problem.initial_state(0));
    const auto summary = read_json(out / "simulate.json");
    EXPECT_FALSE(summary["failed"].get<bool>());
    EXPECT_EQ(summary["solves"].get<int>(), s.problem.steps() + 1);
    EXPECT_EQ(summary["terminal"]["P"].size(), 2u);
  }
  // The SQP backend from the command line: its totals, and the trajectory
  // of the SLSQP run above to that solver's accuracy (1e-3 of each
  // quantity's scale in the scenario file).
  const fs::path sqp_out = folder / "simulate_sqp";
  const fs::path slsqp_out = folder / "simulate_cstr_paper.toml";
  const Command sqp = hps_plain("simulate " + scenario("cstr_paper.toml") + " --solver sqp --out " + sqp_out.string());
  ASSERT_EQ(sqp.exit_code, 0) << sqp.output;
  EXPECT_NE(sqp.output.find("fell back to SLSQP"), std::string::npos) << sqp.output;
  const auto sqp_summary = read_json(sqp_out / "simulate.json");
  EXPECT_EQ(sqp_summary["scenario"]["solver"]["name"], "sqp");
  EXPECT_EQ(sqp_summary["fallbacks"].get<int>(), 0);
  const auto sqp_rows = read_csv(sqp_out / "trajectory.csv"), slsqp_rows = read_csv(slsqp_out / "trajectory.csv");
  ASSERT_EQ(sqp_rows.size(), slsqp_rows.size());
  for (std::size_t i = 1; i < sqp_rows.size(); ++i) {
    const std::map<std::string, double> scale = {{"CA", 0.3}, {"T", 10.0}, {"u1", 1.0}, {"u2", 92.0}};
    EXPECT_NEAR(std::stod(sqp_rows[i][2]), std::stod(slsqp_rows[i][2]), 1e-3 * scale.at(sqp_rows[i][1]))
        << sqp_rows[i][0] << " " << sqp_rows[i][1];
  }
  const Command bad = hps_plain("simulate " + scenario("cstr_paper.toml") + " --theta k1=3");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("no parameter 'k1'"), std::string::npos) << bad.output;
}

TEST(Cli, RunGpcMatchesTheLibraryAndWritesEveryFile) {
  const TestFolder folder;
  const fs::path out = folder / "run_gpc";
  const Command c = hps("run " + scenario("vdp_paper.toml") + " --points 4 --order 3 --threads 2 --surrogate-samples 2000 --out " + out.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("mean ± 3 std"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("largest estimated gPC error: "), std::string::npos) << c.output;
  EXPECT_EQ(header_of(out / "moments.csv"), "time,quantity,mean,var,std,skewness,kurtosis,mean_error,var_error");
  EXPECT_EQ(header_of(out / "sobol.csv"), "time,quantity,parameter,first_order,total");
  EXPECT_EQ(header_of(out / "quantiles.csv"), "time,quantity,level,value");
  EXPECT_EQ(header_of(out / "risk.csv"), "time,quantity,p_touch_lower,p_touch_upper");
  EXPECT_EQ(header_of(out / "sizing.csv"), "quantity,lower_bound,upper_bound,probability,peak_abs,p_touch_any");
  EXPECT_TRUE(fs::exists(out / "nodes.csv"));
  const auto summary = read_json(out / "summary.json");
  for (const char* key : {"method", "samples", "failed_samples", "threads", "wall_seconds", "cpu_seconds",
                          "mean_sqp_iterations", "max_sqp_iterations", "scenario", "version"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["method"], "gpc");
  EXPECT_EQ(summary["samples"].get<int>(), 16);
  EXPECT_EQ(summary["scenario"]["mpc"]["nodes"].get<int>(), 4);

  // The same study through the library gives the same numbers, digit for digit.
  const auto s = hps::io::load_scenario(scenario("vdp_paper.toml"), hps::models::builtin_models());
  hps::uq::RunOptions o = s.study;
  o.gpc.points = {4};
  o.gpc.order = 3;
  const hps::uq::Result r = hps::uq::run(s, o);
  const auto rows = read_csv(out / "moments.csv");
  ASSERT_EQ(rows.size(), 1u + r.instant_count() * r.quantity_count());
  for (std::size_t i = 1; i < rows.size(); i += 37) {
    const int k = static_cast<int>((i - 1) / r.quantity_count()), q = static_cast<int>((i - 1) % r.quantity_count());
    EXPECT_EQ(rows[i][1], r.quantities[q]);
    EXPECT_EQ(rows[i][2], hps::io::format_number(r.mean(q, k)));
    EXPECT_EQ(rows[i][3], hps::io::format_number(r.variance(q, k)));
    EXPECT_EQ(rows[i][7], hps::io::format_number(r.mean_error(q, k)));
    EXPECT_EQ(rows[i][8], hps::io::format_number(r.variance_error(q, k)));
  }
}

TEST(Cli, RunMonteCarloDumpsSamples) {
  const TestFolder folder;
  const fs::path out = folder / "run_mc";
  const Command c = hps("run " + scenario("cstr_paper.toml") + " --method mc --samples 4 --dump-samples --out " + out.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(header_of(out / "samples.csv"), "sample,time,quantity,value");
  EXPECT_EQ(header_of(out / "mc_errors.csv"), "time,quantity,mean_se,var_se,min,max");
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["method"], "mc");
  ASSERT_EQ(summary["sample_parameters"].size(), 4u);
  EXPECT_TRUE(summary["sample_parameters"][0]["theta"].contains("k0"));
  EXPECT_EQ(read_csv(out / "samples.csv").size(), 1u + 4 * 121 * 4);
}

TEST(Cli, RunSobolWritesTheIndicesWithTheirIntervals) {
  const TestFolder folder;
  const fs::path out = folder / "run_sobol";
  const Command c = hps("run " + scenario("cstr_paper.toml") + " --method mc --samples 20 --sobol --bootstrap 50 --out " +
                        out.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("Sobol indices by Monte Carlo: 20 of 20 rows"), std::string::npos) << c.output;
  EXPECT_EQ(header_of(out / "sobol.csv"),
            "time,quantity,parameter,first_order,total,first_order_low,first_order_high,total_low,total_high");
  EXPECT_EQ(read_csv(out / "sobol.csv").size(), 1u + 121 * 4 * 2);
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["samples"], 80);
  EXPECT_EQ(summary["mc"]["sobol"]["bootstrap_resamples"], 50);
  EXPECT_EQ(summary["mc"]["sobol"]["rows_used"], 20);
  // Sobol points would make A and B dependent: refused, naming the key.
  const Command refused =
      hps("run " + scenario("cstr_paper.toml") + " --method mc --samples 20 --sobol --sampling sobol --out " +
          (folder / "refused").string());
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("study.mc.sampling"), std::string::npos) << refused.output;
}

TEST(Cli, RunControlVariateStratifiesWithManyParameters) {
  const TestFolder folder;
  // Two parameters: the plain control variate on the samples.
  const fs::path paper = folder / "paper";
  const Command two = hps("run " + scenario("cstr_paper.toml") + " --method mc --samples 40 --control-variate --out " +
                          paper.string());
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_EQ(read_json(paper / "summary.json")["mc"]["stratified"], false);
  EXPECT_EQ(read_csv(paper / "mc_errors.csv").size(), 1u + 121 * 4);
  // Eight: strata at the switch of u1 the axial pilot finds.
  const fs::path eight = folder / "eight";
  const Command c = hps("run " + scenario("cstr8_equations.toml") + " --method mc --samples 60 --control-variate --out " +
                        eight.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("strata at a switch: u1 leaves/reaches its lower bound"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("Monte Carlo design: stratified control variate"), std::string::npos) << c.output;
  const auto summary = read_json(eight / "summary.json");
  EXPECT_EQ(summary["samples"], 60);
  EXPECT_EQ(summary["mc"]["stratified"], true);
  EXPECT_TRUE(summary["strata"]["found"].get<bool>());
  EXPECT_EQ(summary["strata"]["pilot_runs"], 17);
  EXPECT_GT(summary["mc"]["variance_reduction"]["mean"].get<double>(), 1.0);
  EXPECT_EQ(header_of(eight / "mc_errors.csv"), "time,quantity,mean_se,var_se,min,max");
  // It runs in one process: no resume.
  const Command resume = hps("run " + scenario("cstr8_equations.toml") +
                             " --method mc --samples 60 --control-variate --resume --out " + (folder / "r").string());
  EXPECT_EQ(resume.exit_code, 2);
  EXPECT_NE(resume.output.find("--resume: not available for Monte Carlo with a control variate stratified"),
            std::string::npos)
      << resume.output;
}

TEST(Cli, CompareAndConvergeWriteTheirTables) {
  const TestFolder folder;
  const fs::path out = folder / "compare";
  const Command c = hps("compare " + scenario("vdp_paper.toml") + " --points 4 --order 3 --mc-samples 8 --out " + out.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("speed-up"), std::string::npos);
  EXPECT_NE(c.output.find("gPC est."), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("|gPC - MC| <= estimate + 3 s.e."), std::string::npos) << c.output;
  const auto j = read_json(out / "compare.json");
  EXPECT_EQ(j["gpc"]["samples"].get<int>(), 16);
  EXPECT_EQ(j["mc"]["samples"].get<int>(), 8);
  for (const char* q : {"x1", "x2", "u"}) {
    EXPECT_TRUE(j["quantities"][q].contains("max_mean_diff")) << q;
    EXPECT_TRUE(j["quantities"][q].contains("mc_var_standard_error_there")) << q;
    EXPECT_TRUE(j["quantities"][q].contains("mean_coverage")) << q;
    EXPECT_TRUE(j["quantities"][q].contains("gpc_estimated_var_error_there")) << q;
  }
  EXPECT_TRUE(fs::exists(out / "gpc" / "moments.csv"));
  EXPECT_TRUE(fs::exists(out / "mc" / "moments.csv"));

  const fs::path conv = folder / "converge";
  const Command v = hps("converge " + scenario("cstr_paper.toml") + " --orders 1,2 --mc-samples 3 --out " + conv.string());
  ASSERT_EQ(v.exit_code, 0) << v.output;
  EXPECT_EQ(header_of(conv / "converge.csv"),
            "method,setting,samples,wall_seconds,quantity,max_mean_diff,max_var_diff,relative_mean_diff,relative_var_diff");
  const auto rows = read_csv(conv / "converge.csv");
  EXPECT_EQ(rows.size(), 1u + 3 * 4);  // (two orders + one MC size) × four quantities
  EXPECT_EQ(read_json(conv / "converge.json")["reference"]["order"].get<int>(), 2);
}

TEST(Cli, BadCommandLinesExitWithTwo) {
  EXPECT_EQ(hps_plain("run").exit_code, 2);
  const Command c = hps("run " + scenario("vdp_paper.toml") + " --points 2 --order 3");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.output.find("--points (study.gpc.points): too few nodes"), std::string::npos) << c.output;
  // The adaptive gPC chooses each step's nodes from the runs before: it has
  // no blocks to resume or to share out.
  const TestFolder folder;
  for (const char* option : {"--resume", "--shard 0/2"}) {
    const Command a = hps("run " + scenario("vdp_paper.toml") + " --tolerance 1e-3 " + option + " --out " +
                          (folder / "adaptive").string());
    EXPECT_EQ(a.exit_code, 2) << option;
    EXPECT_NE(a.output.find("not available for gPC on Leja points"), std::string::npos) << a.output;
  }
}

// Every typed option rejects a value that is not of its type by name, before
// the scenario is read; a value out of its range is the engine's to refuse
// (uq::validate), named by the option and its scenario key.
TEST(Cli, BadOptionValuesNameTheOptionAndTheExpectation) {
  const std::string vdp = scenario("vdp_paper.toml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run " + vdp + " --method both", "--method: expected gpc or mc, got 'both'"},
      {"run " + vdp + " --grid sparse", "--grid: expected tensor or smolyak, got 'sparse'"},
      {"run " + vdp + " --sampling halton", "--sampling: expected random, lhs or sobol, got 'halton'"},
      {"run " + vdp + " --tolerance 2", "--tolerance (study.gpc.tolerance): expected a relative tolerance in (0, 1)"},
      {"run " + vdp + " --tolerance 1e-3 --max-runs 0",
       "--max-runs (study.gpc.max_runs): expected a budget of closed loops in [1, 100000]"},
      {"run " + vdp + " --solver ipopt", "--solver: expected slsqp or sqp, got 'ipopt'"},
      {"simulate " + vdp + " --solver SQP", "--solver: expected slsqp or sqp, got 'SQP'"},
      {"run " + vdp + " --order x", "--order: expected an integer, got 'x'"},
      {"run " + vdp + " --order 61", "--order (study.gpc.order): expected an order in [0, 60]"},
      {"run " + vdp + " --order 3.0", "--order: expected an integer, got '3.0'"},
      {"run " + vdp + " --grid smolyak --level 21", "--level (study.gpc.level): expected a Smolyak level in [0, 20]"},
      {"run " + vdp + " --points 4 0", "--points (study.gpc.points): too few nodes for order 19: need at least 20 per "
                                     "parameter, got 0"},
      {"run " + vdp + " --method mc --samples 0", "--samples (study.mc.samples): expected at least 2 samples"},
      {"run " + vdp + " --samples 99999999999999999999", "--samples: expected an integer"},
      {"run " + vdp + " --seed -1", "--seed: expected a non-negative integer, got '-1'"},
      {"run " + vdp + " --threads -2", "--threads (threads): expected a non-negative thread count"},
      {"run " + vdp + " --surrogate-samples many", "--surrogate-samples: expected a non-negative integer"},
      {"compare " + vdp + " --mc-samples 0", "--mc-samples (study.mc.samples): expected at least 2 samples"},
      {"converge " + vdp + " --orders 1,x", "--orders: expected an integer, got 'x'"},
      {"converge " + vdp + " --mc-samples 10,-3", "--mc-samples (study.mc.samples): expected at least 2 samples"},
      {"--log-level loud models", "--log-level: loud not in {trace,debug,info,warn,error,critical,off}"},
  };
  for (const auto& [arguments, message] : cases) {
    const Command c = hps_plain(arguments);
    EXPECT_EQ(c.exit_code, 2) << arguments << "\n" << c.output;
    EXPECT_NE(c.output.find(message), std::string::npos) << arguments << "\n" << c.output;
  }
}

// An option the study's method, or its gPC algorithm, does not use would be
// a silent default: it is refused, every one at once, and nothing is run or
// written. A bound on one point count given for every parameter is said once.
TEST(Cli, OptionsTheMethodDoesNotUseAreRefused) {
  const TestFolder folder;
  const std::string cstr = scenario("cstr_paper.toml"), cstr8 = scenario("cstr8_equations.toml");
  const std::string gpc = "a gPC setting, which a Monte Carlo study does not use";
  const std::string mc = "a Monte Carlo setting, which a gPC study does not use";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {cstr + " --method gpc --samples 100 --control-variate --sobol --bootstrap 9 --sampling lhs",
       {"--samples (study.mc.samples): " + mc, "--control-variate (study.mc.control_variate): " + mc,
        "--sobol (study.mc.sobol): " + mc, "--bootstrap (study.mc.sobol_bootstrap): " + mc,
        "--sampling (study.mc.sampling): " + mc}},
      {cstr + " --method mc --order 2 --grid smolyak --level 2 --max-runs 50 --kinks --regression",
       {"--order (study.gpc.order): " + gpc, "--grid (study.gpc.grid): " + gpc, "--level (study.gpc.level): " + gpc,
        "--max-runs (study.gpc.max_runs): " + gpc, "--kinks (study.gpc.algorithm = kinks): " + gpc,
        "--regression (study.gpc.algorithm = regression): " + gpc}},
      {cstr + " --method mc --tolerance 1e-2 --algorithm auto --points-along 9 --points-across 3",
       {"--tolerance (study.gpc.tolerance): " + gpc, "--algorithm (study.gpc.algorithm): " + gpc,
        "--points-along (study.gpc.points_along): " + gpc, "--points-across (study.gpc.points_across): " + gpc}},
      {cstr + " --method mc --samples 50 --bootstrap 10 --max-degree 3",
       {"--bootstrap (study.mc.sobol_bootstrap): used only with --sobol (study.mc.sobol)",
        "--max-degree (study.gpc.max_degree): used by Monte Carlo only with --control-variate"}},
      // Within gPC, what the algorithm that runs does not read.
      {cstr + " --kinks --regression --max-degree 3 --tolerance 1e-2",
       {"--regression (study.gpc.algorithm = regression): not used by this study's gPC algorithm, kinks (a grid "
        "across the kink)",
        "--max-degree (study.gpc.max_degree): not used", "--tolerance (study.gpc.tolerance): not used"}},
      {cstr + " --points 4 --order 3 --max-runs 50 --design sobol",
       {"--max-runs (study.gpc.max_runs): not used by this study's gPC algorithm, grid",
        "--design (study.gpc.design): not used by this study's gPC algorithm, grid"}},
      {cstr + " --regression --max-runs 50 --grid smolyak --level 2 --points-along 9",
       {"--grid (study.gpc.grid): not used by this study's gPC algorithm, regression",
        "--level (study.gpc.level): not used", "--points-along (study.gpc.points_along): not used"}},
      {cstr8 + " --kinks --max-runs 100 --order 2 --points-across 3",
       {"--order (study.gpc.order): not used by this study's gPC algorithm, kinks (a sparse regression per slab)",
        "--points-across (study.gpc.points_across): not used"}},
      // Two parameters: the control variate is not stratified, so no design.
      {cstr + " --method mc --samples 50 --control-variate --design lhs",
       {"--design (study.gpc.design): used by Monte Carlo only with a stratified control variate"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path out = folder / ("out_" + std::to_string(i));
    const Command c = hps("run " + cases[i].first + " --out " + out.string());
    EXPECT_EQ(c.exit_code, 2) << cases[i].first << "\n" << c.output;
    for (const std::string& message : cases[i].second) {
      EXPECT_NE(c.output.find(message), std::string::npos) << cases[i].first << "\n" << c.output;
    }
    EXPECT_FALSE(fs::exists(out)) << cases[i].first;
  }
  // What the method does use passes: the stratified control variate's design
  // and expansion degree, Sobol's bootstrap, the seed of a gPC design.
  for (const std::string& used : {cstr8 + " --method mc --samples 60 --control-variate --design lhs --max-degree 2",
                                  cstr + " --method mc --samples 8 --sobol --bootstrap 20",
                                  cstr + " --method gpc --points 3 --order 2 --seed 5",
                                  cstr + " --kinks --points-along 8 --points-across 2 --order 2",
                                  cstr + " --tolerance 0.3 --max-runs 12",
                                  cstr8 + " --max-runs 40 --design sobol --max-degree 2"}) {
    const Command c = hps("run " + used + " --out " + (folder / "used").string());
    EXPECT_EQ(c.exit_code, 0) << used << "\n" << c.output;
  }
  const Command few = hps("run " + cstr + " --method gpc --points 3 --out " + (folder / "few").string());
  EXPECT_EQ(few.exit_code, 2) << few.output;
  const std::string bound = "--points (study.gpc.points): too few nodes for order 5";
  const auto first = few.output.find(bound);
  ASSERT_NE(first, std::string::npos) << few.output;
  EXPECT_EQ(few.output.find(bound, first + 1), std::string::npos) << few.output;
}

// Input that parses but cannot run is rejected before the output folder is made.
TEST(Cli, InvalidInputCreatesNoOutputFolder) {
  const TestFolder folder;
  const fs::path bad_scenario = folder / "bad.toml";
  std::ofstream(bad_scenario) << "[model]\nname = \"cstr\"\n";
  const std::string vdp = scenario("vdp_paper.toml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run " + vdp + " --method mc --samples 1", "--samples (study.mc.samples): expected at least 2 samples"},
      {"run " + vdp + " --points 2 --order 3", "--points (study.gpc.points): too few nodes"},
      {"run " + bad_scenario.string(), "mpc"},
      {"compare " + vdp + " --mc-samples 1", "--mc-samples (study.mc.samples): expected at least 2 samples"},
      {"compare " + vdp + " --points 2 --order 3", "--points (study.gpc.points): too few nodes"},
      {"converge " + vdp + " --orders 1,2 --mc-samples 50,1", "--mc-samples (study.mc.samples): expected at least 2 samples"},
      {"simulate " + vdp + " --theta A=fast", "--theta A=fast: expected a number"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path out = folder / ("out_" + std::to_string(i));
    const Command c = hps_plain(cases[i].first + " --out " + out.string());
    EXPECT_EQ(c.exit_code, 2) << cases[i].first << "\n" << c.output;
    EXPECT_NE(c.output.find(cases[i].second), std::string::npos) << cases[i].first << "\n" << c.output;
    EXPECT_FALSE(fs::exists(out)) << cases[i].first;
  }
}

// --- checkpoints, resume, shards and merge --------------------------------

// Killed by a signal: popen's shell either execs the program (a signalled
// status) or reports 128 + SIGKILL.
bool killed(const Command& c) { return c.exit_code == -1 || c.exit_code == 137; }

struct StudyCase {
  const char* scenario;
  std::string options;
};

// Every study has more samples than the 4 x threads the run keeps in flight
// plus two: a stop asked at the first checkpoint then always finds samples
// not yet handed out, whatever the threads' timing (with 9, the source could
// hand out the last one before the stop and the study end whole).
std::vector<StudyCase> resumable_studies() {
  const std::string mc = " --method mc --samples 20 --block-samples 3";
  const std::string gpc = " --method gpc --points 4 --order 2 --block-samples 2 --surrogate-samples 300";
  return {{"vdp_paper.toml", mc}, {"vdp_paper.toml", gpc}, {"cstr_paper.toml", mc}, {"cstr_paper.toml", gpc}};
}

// SIGKILL after the 1st, then the 2nd, then the 1st checkpoint of each
// resumed run (a checkpoint after every block: the kill points depend on no
// timing), then a resume to the end: the files of an uninterrupted run.
TEST(Cli, KilledAndResumedStudiesEndByteIdentical) {
  const TestFolder dir;
  for (const StudyCase& study : resumable_studies()) {
    SCOPED_TRACE(std::string(study.scenario) + study.options);
    const std::string base = "run " + scenario(study.scenario) + study.options;
    const fs::path whole = dir / "whole", resumed = dir / "resumed";
    fs::remove_all(whole);
    fs::remove_all(resumed);
    ASSERT_EQ(hps(base + " --threads 2 --out " + whole.string()).exit_code, 0);
    const std::string interrupted = base + " --checkpoint-seconds 0 --out " + resumed.string();
    const Command first = hps(interrupted + " --threads 2 --kill-after-checkpoint 1");
    EXPECT_TRUE(killed(first)) << first.output;
    EXPECT_TRUE(fs::exists(resumed / "checkpoint.hpsstate"));
    EXPECT_FALSE(fs::exists(resumed / "moments.csv"));
    EXPECT_TRUE(killed(hps(interrupted + " --threads 1 --resume --kill-after-checkpoint 2")));
    EXPECT_TRUE(killed(hps(interrupted + " --threads 2 --resume --kill-after-checkpoint 1")));
    const Command last = hps(interrupted + " --threads 2 --resume");
    ASSERT_EQ(last.exit_code, 0) << last.output;
    EXPECT_FALSE(fs::exists(resumed / "checkpoint.hpsstate"));  // served, removed
    EXPECT_EQ(study_files(resumed), study_files(whole));
  }
}

// Ctrl-C (SIGINT, raised by the program after its first checkpoint: a point
// that depends on no timing) stops the study after the blocks under way:
// exit 130, a message saying how to go on, the checkpoint and no result;
// --resume then ends with the files of an uninterrupted run.
TEST(Cli, InterruptedStudyKeepsItsCheckpointAndResumesByteIdentical) {
  const TestFolder dir;
  for (const StudyCase& study : resumable_studies()) {
    if (std::string(study.scenario) != "cstr_paper.toml") continue;
    SCOPED_TRACE(study.options);
    const std::string base = "run " + scenario(study.scenario) + study.options;
    const fs::path whole = dir / "whole", resumed = dir / "resumed";
    fs::remove_all(whole);
    fs::remove_all(resumed);
    ASSERT_EQ(hps(base + " --threads 2 --out " + whole.string()).exit_code, 0);
    const std::string interrupted = base + " --checkpoint-seconds 0 --out " + resumed.string();
    const Command first = hps(interrupted + " --threads 2 --interrupt-after-checkpoint 1");
    EXPECT_EQ(first.exit_code, 130) << first.output;
    EXPECT_NE(first.output.find("hps: interrupted: study stopped"), std::string::npos) << first.output;
    EXPECT_NE(first.output.find("the same command with --resume continues it"), std::string::npos) << first.output;
    EXPECT_TRUE(fs::exists(resumed / "checkpoint.hpsstate"));
    EXPECT_FALSE(fs::exists(resumed / "moments.csv"));
    const Command last = hps(interrupted + " --threads 1 --resume");
    ASSERT_EQ(last.exit_code, 0) << last.output;
    EXPECT_NE(last.output.find("resumed"), std::string::npos) << last.output;
    EXPECT_EQ(study_files(resumed), study_files(whole));
  }
}

TEST(Cli, ResumeRefusesAnotherStudyAndADamagedCheckpoint) {
  const TestFolder dir;
  const fs::path out = dir / "out";
  const fs::path edited = dir / "vdp_edited.toml";
  {
    std::string text = file_text(scenario("vdp_paper.toml"));
    const std::string from = "horizon = 0.6", to = "horizon = 0.5";
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), to);
    std::ofstream(edited) << text;
  }
  const std::string options = " --method mc --samples 20 --block-samples 3 --checkpoint-seconds 0 --out " + out.string();
  const std::string run = "run " + scenario("vdp_paper.toml") + options;
  ASSERT_TRUE(killed(hps(run + " --kill-after-checkpoint 2")));
  const fs::path checkpoint = out / "checkpoint.hpsstate";
  const std::string saved = file_text(checkpoint);
  ASSERT_FALSE(saved.empty());
  const std::vector<std::pair<std::string, std::string>> refusals = {
      {run, "holds an unfinished study: pass --resume to continue it"},
      {run + " --resume --seed 99", "the checkpoint is of another study; changed: study.mc.seed (was 2019, now 99)"},
      {run + " --resume --sampling sobol", "study.mc.sampling (was "},
      {"run " + scenario("vdp_paper.toml") + " --method mc --samples 24 --block-samples 3 --checkpoint-seconds 0 --out " +
           out.string() + " --resume",
       "study.mc.samples (was 20, now 24)"},
      {"run " + edited.string() + options + " --resume", "scenario.mpc.horizon (was 0.6, now 0.5)"},
      {run + " --resume --shard 1/2", "another --shard?"},
  };
  for (const auto& [command, message] : refusals) {
    const Command c = hps(command);
    EXPECT_EQ(c.exit_code, 2) << command << "\n" << c.output;
    EXPECT_NE(c.output.find(message), std::string::npos) << command << "\n" << c.output;
    EXPECT_EQ(file_text(checkpoint), saved) << command;  // nothing overwritten
    EXPECT_FALSE(fs::exists(out / "moments.csv"));
  }
  std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << saved.substr(0, saved.size() / 2);
  Command c = hps(run + " --resume");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.output.find("checkpoint.hpsstate: truncated"), std::string::npos) << c.output;
  std::string flipped = saved;
  flipped[saved.size() / 2] = static_cast<char>(flipped[saved.size() / 2] ^ 1);
  std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << flipped;
  c = hps(run + " --resume");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.output.find("corrupted (checksum mismatch)"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(out / "moments.csv"));
}

// The settings a study ran with are what summary.json echoes and what a
// checkpoint records: the command line's, not the file's [study] table. A
// file whose [study] table changed while the command line keeps the
// study's settings resumes; the echo of an override says the override.
TEST(Cli, TheEchoAndTheCheckpointHoldTheSettingsTheRunUsed) {
  const TestFolder dir;
  const fs::path out = dir / "out", edited = dir / "vdp_other_study.toml";
  {
    std::string text = file_text(scenario("vdp_paper.toml"));
    const std::string from = "samples = 10000", to = "samples = 500";
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, from.size(), to);
    std::ofstream(edited) << text;
  }
  const std::string options = " --method mc --samples 20 --block-samples 3 --checkpoint-seconds 0 --out " + out.string();
  ASSERT_TRUE(killed(hps("run " + scenario("vdp_paper.toml") + options + " --kill-after-checkpoint 2")));
  const Command resumed = hps("run " + edited.string() + options + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["samples"], 20);
  EXPECT_EQ(summary["scenario"]["study"]["method"], "mc");
  EXPECT_EQ(summary["scenario"]["study"]["mc"]["samples"], 20);  // the file says 500
  EXPECT_EQ(summary["scenario"]["study"]["mc"]["seed"], 2019);
}

// Every setting out of its range is listed at once, each with its option.
TEST(Cli, EveryBadSettingIsListedAtOnce) {
  const TestFolder dir;
  const Command c = hps_plain("run " + scenario("vdp_paper.toml") + " --order 61 --threads -2 --block-samples 0 --out " +
                              (dir / "out").string());
  EXPECT_EQ(c.exit_code, 2) << c.output;
  for (const char* expected : {"--order (study.gpc.order): expected an order in [0, 60]",
                               "--threads (threads): expected a non-negative thread count",
                               "--block-samples (block_samples): expected at least 1 sample per block"}) {
    EXPECT_NE(c.output.find(expected), std::string::npos) << expected << "\n" << c.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, ShardsMergeToTheFilesOfOneRun) {
  const TestFolder dir;
  for (const StudyCase& study : resumable_studies()) {
    SCOPED_TRACE(std::string(study.scenario) + study.options);
    const std::string base = "run " + scenario(study.scenario) + study.options;
    const fs::path whole = dir / "whole", merged = dir / "merged";
    fs::remove_all(whole);
    fs::remove_all(merged);
    ASSERT_EQ(hps(base + " --threads 2 --out " + whole.string()).exit_code, 0);
    std::string shards;
    for (int i = 0; i < 3; ++i) {
      const fs::path shard = dir / ("shard" + std::to_string(i));
      fs::remove_all(shard);
      const Command c = hps(base + " --threads " + std::to_string(1 + i % 2) + " --shard " + std::to_string(i) +
                            "/3 --out " + shard.string());
      ASSERT_EQ(c.exit_code, 0) << c.output;
      EXPECT_TRUE(fs::exists(shard / "shard.hpsstate"));
      EXPECT_FALSE(fs::exists(shard / "checkpoint.hpsstate"));
      shards = shard.string() + " " + shards;  // given in any order
    }
    const Command c = hps_plain("merge " + merged.string() + " " + shards);
    ASSERT_EQ(c.exit_code, 0) << c.output;
    EXPECT_EQ(study_files(merged), study_files(whole));
  }
}

TEST(Cli, MergeRefusesMissingDuplicatedAndForeignShardsAndOverwritesNothing) {
  const TestFolder dir;
  const std::string base = "run " + scenario("vdp_paper.toml") + " --method mc --samples 12 --block-samples 2";
  std::vector<std::string> shard(3);
  for (int i = 0; i < 3; ++i) {
    shard[i] = (dir / ("s" + std::to_string(i))).string();
    ASSERT_EQ(hps(base + " --shard " + std::to_string(i) + "/3 --out " + shard[i]).exit_code, 0);
  }
  const std::string foreign = (dir / "foreign").string();
  ASSERT_EQ(hps(base + " --seed 5 --shard 1/3 --out " + foreign).exit_code, 0);
  const Command again = hps(base + " --shard 1/3 --out " + shard[1]);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("this shard is done"), std::string::npos) << again.output;
  const std::string out = (dir / "merged").string();
  const std::vector<std::pair<std::string, std::string>> refusals = {
      {shard[0] + " " + shard[2], "missing shard: none of the shards given holds blocks 2..3 (of 6 blocks)"},
      {shard[0] + " " + shard[1], "missing shard: none of the shards given holds blocks 4..5"},
      {shard[0] + " " + shard[1] + " " + shard[1] + " " + shard[2], "duplicated shard: " + shard[1] + " and " + shard[1]},
      {shard[0] + " " + foreign + " " + shard[2], foreign + " is of another study than " + shard[0] +
                                                      "; differs: study.mc.seed (was 2019, now 5)"},
      {shard[0] + " " + (dir / "nothing").string(), "no shard.hpsstate"},
  };
  for (const auto& [shards, message] : refusals) {
    const Command c = hps_plain("merge " + out + " " + shards);
    EXPECT_EQ(c.exit_code, 2) << shards << "\n" << c.output;
    EXPECT_NE(c.output.find(message), std::string::npos) << shards << "\n" << c.output;
    EXPECT_FALSE(fs::exists(out)) << shards;
  }
  const Command into_shard = hps_plain("merge " + shard[0] + " " + shard[0] + " " + shard[1] + " " + shard[2]);
  EXPECT_EQ(into_shard.exit_code, 2);
  EXPECT_NE(into_shard.output.find("is not an empty folder"), std::string::npos) << into_shard.output;
  EXPECT_FALSE(fs::exists(fs::path(shard[0]) / "moments.csv"));
}

}  // namespace
