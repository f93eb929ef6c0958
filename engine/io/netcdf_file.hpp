#pragma once

#include <string>

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"
#include "hps/uq/analysis/surrogate_analysis.hpp"

namespace hps::io {

// A study's tables in one NetCDF-4 file, readable without hps (e.g.
// xarray.open_dataset). Dimensions time, quantity, and as the study has them
// parameter (uncertain ones), level (surrogate quantiles) and sample (kept
// samples); coordinates time, quantity (strings), parameter, level, sample
// (the sample's index) and one variable per model parameter holding each kept
// sample's θ. Variables, with the CSVs' names:
//   mean var std skewness kurtosis        (time, quantity)  moments.csv
//   mean_error var_error                  (time, quantity)  gPC's estimates
//   mean_se var_se min max                (time, quantity)  mc_errors.csv
//   first_order total                     (time, quantity, parameter)  sobol.csv
//   quantile                              (time, quantity, level)  quantiles.csv
//   trajectory                            (sample, time, quantity) samples.csv,
//                                         chunked by whole samples, compressed
//   weight                                (sample)  gPC node weights
// and units (quantity). Global attributes: hps_version, method, seed,
// samples, solver, scenario (its TOML text), scenario_source, settings (the
// settings echo, JSON) and summary (summary.json's document). Written to a
// temporary name and renamed into place; throws std::runtime_error naming
// the file and the NetCDF error.
void write_netcdf_file(const std::string& path, const uq::Scenario& scenario, const std::string& scenario_text,
                       const uq::RunOptions& options, const uq::Result& result, const uq::RunSummary& summary,
                       const uq::SurrogateAnalysis* surrogate);

}  // namespace hps::io
