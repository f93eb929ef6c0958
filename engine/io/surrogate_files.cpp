#include "hps/io/surrogate_files.hpp"

#include "hps/io/csv_writer.hpp"

namespace hps::io {

void write_surrogate_files(const std::string& folder, const uq::Result& r, const uq::SurrogateAnalysis& a) {
  {
    CsvWriter csv(folder + "/quantiles.csv", {"time", "quantity", "level", "value"});
    for (int k = 0; k < r.instant_count(); ++k)
      for (int q = 0; q < r.quantity_count(); ++q)
        for (std::size_t l = 0; l < a.levels.size(); ++l)
          csv.field(r.times(k)).field(r.quantities[q]).field(a.levels[l]).field(a.quantiles[l](q, k)).end_row();
    csv.close();
  }
  {
    CsvWriter csv(folder + "/risk.csv", {"time", "quantity", "p_touch_lower", "p_touch_upper"});
    for (int k = 0; k < r.instant_count(); ++k)
      for (int q = 0; q < r.quantity_count(); ++q)
        csv.field(r.times(k)).field(r.quantities[q]).field(a.p_touch_lower(q, k)).field(a.p_touch_upper(q, k)).end_row();
    csv.close();
  }
  CsvWriter csv(folder + "/sizing.csv", {"quantity", "lower_bound", "upper_bound", "probability", "peak_abs", "p_touch_any"});
  for (int q = 0; q < r.quantity_count(); ++q) {
    csv.field(r.quantities[q]).field(a.lower_bound(q)).field(a.upper_bound(q)).field(a.sizing_probability);
    csv.field(a.peak_size(q)).field(a.p_touch_any(q)).end_row();
  }
  csv.close();
}

}  // namespace hps::io
