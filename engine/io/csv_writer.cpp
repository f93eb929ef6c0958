#include "hps/io/csv_writer.hpp"

#include <stdexcept>

#include "hps/io/number_format.hpp"

namespace hps::io {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header) : path_(path), out_(path) {
  if (!out_) throw std::runtime_error("cannot write " + path);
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
  out_.close();
  if (out_.fail()) throw std::runtime_error("writing " + path_ + " failed");
}

}  // namespace hps::io
