#include "tools/hps/study_outputs.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "hps/io/netcdf_file.hpp"
#include "hps/io/result_files.hpp"
#include "hps/io/surrogate_files.hpp"
#include "tools/hps/cli_common.hpp"

namespace hps::cli {

std::optional<uq::SurrogateAnalysis> surrogate_analysis(const RunArguments& args, const uq::Scenario& scenario,
                                                        const uq::RunOptions& options, const uq::Result& result) {
  if (options.method != uq::Method::Gpc || args.surrogate_samples <= 0) return std::nullopt;
  uq::SurrogateOptions o;
  o.samples = args.surrogate_samples;
  o.threads = options.threads;
  return uq::analyze_surrogate(scenario, result, o);
}

void write_study_outputs(const RunArguments& args, const std::string& folder, const uq::Scenario& scenario,
                         const std::string& scenario_text, const uq::RunOptions& options, const uq::Result& result,
                         const uq::RunSummary& summary, const uq::SurrogateAnalysis* surrogate) {
  if (surrogate) io::write_surrogate_files(folder, result, *surrogate);
  if (args.format == OutputFormat::Csv) {
    io::write_result_files(folder, scenario, options, result, summary);
    return;
  }
  io::write_netcdf_file(folder + "/result.nc", scenario, scenario_text, options, result, summary, surrogate);
  write_text(folder + "/summary.json", io::summary_json(scenario, options, result, summary).dump(2));
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace hps::cli
