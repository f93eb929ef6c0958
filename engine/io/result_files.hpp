#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::io {

// Writes a study's outputs into `folder` (which must exist):
//   moments.csv   time,quantity,mean,var,std,skewness,kurtosis
//   summary.json  run figures, failures, terminal levels and the settings echo
//   sobol.csv     time,quantity,parameter,first_order,total      (gPC)
//   mc_errors.csv time,quantity,mean_se,var_se,min,max            (Monte Carlo)
//   samples.csv   sample,time,quantity,value                      (kept samples)
//   nodes.csv     sample,weight,xi_<p>...,<θ>...,terminal_level,terminal_max_level,P11..Pnn,failed (gPC)
void write_result_files(const std::string& folder, const uq::Scenario& scenario, const uq::RunOptions& options,
                        const uq::Result& result, const uq::RunSummary& summary);

// The summary.json document.
nlohmann::json summary_json(const uq::Scenario& scenario, const uq::RunOptions& options, const uq::Result& result,
                            const uq::RunSummary& summary);

}  // namespace hps::io
