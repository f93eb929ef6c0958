#include "hps/io/trajectory_csv.hpp"

#include "hps/io/csv_writer.hpp"

namespace hps::io {

void write_trajectory_csv(const std::string& path, const mpc::ClosedLoopResult& result,
                          const std::vector<std::string>& quantity_names) {
  CsvWriter csv(path, {"time", "quantity", "value"});
  const auto nx = result.states.rows();
  for (Eigen::Index k = 0; k < result.times.size(); ++k) {
    for (std::size_t q = 0; q < quantity_names.size(); ++q) {
      const auto i = static_cast<Eigen::Index>(q);
      const double value = i < nx ? result.states(i, k) : result.inputs(i - nx, k);
      csv.field(result.times(k)).field(quantity_names[q]).field(value).end_row();
    }
  }
  csv.close();
}

}  // namespace hps::io
