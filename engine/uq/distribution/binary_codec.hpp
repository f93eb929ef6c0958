#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include <Eigen/Dense>

namespace hps::uq {

// A state file (checkpoint or shard) that cannot be used: truncated,
// corrupted, of another format version, or not one at all. The message
// names the file and what is wrong.
class StateFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Little-endian-host binary encoding of the reduced state: fixed-width
// integers, IEEE doubles as their bits (so a NaN or an infinity survives),
// strings and matrices prefixed by their lengths.
class BinaryWriter {
 public:
  void u8(std::uint8_t v) { raw(&v, 1); }
  void u32(std::uint32_t v) { raw(&v, 4); }
  void i32(std::int32_t v) { raw(&v, 4); }
  void i64(std::int64_t v) { raw(&v, 8); }
  void u64(std::uint64_t v) { raw(&v, 8); }
  void f64(double v) { raw(&v, 8); }
  void string(std::string_view s);
  void vector(const Eigen::VectorXd& v);
  void matrix(const Eigen::MatrixXd& m);
  const std::string& bytes() const { return bytes_; }

 private:
  void raw(const void* data, std::size_t size) { bytes_.append(static_cast<const char*>(data), size); }
  std::string bytes_;
};

// Reads what BinaryWriter wrote from untrusted bytes: every length is
// checked against what is left before anything is allocated, and every
// failure is a StateFileError naming `source` and the field being read.
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, std::string source) : bytes_(bytes), source_(std::move(source)) {}
  std::uint8_t u8(const char* what);
  std::uint32_t u32(const char* what);
  std::int32_t i32(const char* what);
  std::int64_t i64(const char* what);
  std::uint64_t u64(const char* what);
  double f64(const char* what);
  std::string string(const char* what);
  Eigen::VectorXd vector(const char* what);
  Eigen::MatrixXd matrix(const char* what);
  // A count of items of at least `item_bytes` each, checked against what is left.
  std::uint64_t count(const char* what, std::size_t item_bytes);
  std::size_t left() const { return bytes_.size() - at_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  void raw(void* data, std::size_t size, const char* what);
  std::string_view bytes_;
  std::size_t at_ = 0;
  std::string source_;
};

// The frame of hps's binary files (checkpoints, shards, risk journals): an
// 8-byte magic, the format version (u32), the payload's size (u64), the
// payload and its CRC-32 (u32).
std::string frame_file(const char (&magic)[8], std::uint32_t version, const std::string& payload);
// The payload, once the magic, the version, the size and the checksum are
// right; else a StateFileError naming `source` and calling it `kind`
// ("state file", "risk checkpoint").
std::string_view unframe_file(std::string_view bytes, const char (&magic)[8], std::uint32_t version,
                              const std::string& source, const std::string& kind);

// The shortest text that reads back as exactly v (identity entries).
std::string exact_text(double v);

}  // namespace hps::uq
