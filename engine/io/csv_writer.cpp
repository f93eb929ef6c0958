#include "hps/io/csv_writer.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "hps/io/fault_point.hpp"

#include "hps/io/number_format.hpp"

namespace hps::io {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header) : path_(path), out_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  for (const auto& column : header) field(column);
  end_row();
}

CsvWriter& CsvWriter::field(const std::string& text) {
  if (row_started_) out_ << ',';
  out_ << text;
  row_started_ = true;
  return *this;
}

CsvWriter& CsvWriter::field(double value) { return field(format_number(value)); }

CsvWriter& CsvWriter::field(long long value) { return field(std::to_string(value)); }

void CsvWriter::end_row() {
  out_ << '\n';
  row_started_ = false;
}

void CsvWriter::close() {
  errno = 0;
  out_.close();
  if (out_.fail()) {
    const int error = errno;
    throw std::runtime_error("writing " + path_ + " failed" + (error != 0 ? ": " + std::string(std::strerror(error)) : ""));
  }
  fault_point("written:" + std::filesystem::path(path_).filename().string());
}

}  // namespace hps::io
