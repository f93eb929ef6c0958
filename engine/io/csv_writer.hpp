#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace hps::io {

// A CSV file with a fixed header. Fields are numbers (written exactly, see
// number_format.hpp) or plain names (no quoting: hps names never hold commas).
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);

  CsvWriter& field(const std::string& text);
  CsvWriter& field(double value);
  CsvWriter& field(long long value);
  void end_row();
  // Flushes and throws std::runtime_error naming the file if writing failed
  // (a full disk, a file size limit); then passes the fault point
  // `written:<file name>` (fault_point.hpp).
  void close();

 private:
  std::string path_;
  std::ofstream out_;
  bool row_started_ = false;
};

}  // namespace hps::io
