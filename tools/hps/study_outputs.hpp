#pragma once

// What `hps run` writes after a study, shared with the Python module (whose
// run(..., out=...) writes the same files).

#include <optional>
#include <string>

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"
#include "hps/uq/analysis/surrogate_analysis.hpp"
#include "tools/hps/run_arguments.hpp"

namespace hps::cli {

// The gPC surrogate's analysis the arguments ask for (--surrogate-samples),
// on the study's threads; none for Monte Carlo or 0 samples.
std::optional<uq::SurrogateAnalysis> surrogate_analysis(const RunArguments& args, const uq::Scenario& scenario,
                                                        const uq::RunOptions& options, const uq::Result& result);

// Writes the study's files into `folder`: the tables as CSV files or as one
// NetCDF file (result.nc, with `scenario_text` as an attribute) beside
// summary.json, as args.format says, and the surrogate's quantiles, risk and
// sizing tables (CSV) when there is an analysis.
void write_study_outputs(const RunArguments& args, const std::string& folder, const uq::Scenario& scenario,
                         const std::string& scenario_text, const uq::RunOptions& options, const uq::Result& result,
                         const uq::RunSummary& summary, const uq::SurrogateAnalysis* surrogate);

// A file's whole text (the scenario's, for the NetCDF attribute); throws
// std::runtime_error naming the file when it cannot be read.
std::string read_text(const std::string& path);

}  // namespace hps::cli
