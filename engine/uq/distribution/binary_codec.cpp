#include "hps/uq/distribution/binary_codec.hpp"

#include <cstdio>
#include <cstring>

#include <boost/crc.hpp>

namespace hps::uq {

void BinaryWriter::string(std::string_view s) {
  u64(s.size());
  raw(s.data(), s.size());
}

void BinaryWriter::vector(const Eigen::VectorXd& v) {
  u64(static_cast<std::uint64_t>(v.size()));
  raw(v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
}

void BinaryWriter::matrix(const Eigen::MatrixXd& m) {
  u64(static_cast<std::uint64_t>(m.rows()));
  u64(static_cast<std::uint64_t>(m.cols()));
  raw(m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
}

void BinaryReader::fail(const std::string& what) const {
  throw StateFileError(source_ + ": " + what + " (at byte " + std::to_string(at_) + " of " +
                       std::to_string(bytes_.size()) + ")");
}

void BinaryReader::raw(void* data, std::size_t size, const char* what) {
  if (size > left()) fail(std::string("truncated: ") + what + " needs " + std::to_string(size) + " bytes");
  if (size > 0) std::memcpy(data, bytes_.data() + at_, size);
  at_ += size;
}

std::uint8_t BinaryReader::u8(const char* what) {
  std::uint8_t v;
  raw(&v, 1, what);
  return v;
}
std::uint32_t BinaryReader::u32(const char* what) {
  std::uint32_t v;
  raw(&v, 4, what);
  return v;
}
std::int32_t BinaryReader::i32(const char* what) {
  std::int32_t v;
  raw(&v, 4, what);
  return v;
}
std::int64_t BinaryReader::i64(const char* what) {
  std::int64_t v;
  raw(&v, 8, what);
  return v;
}
std::uint64_t BinaryReader::u64(const char* what) {
  std::uint64_t v;
  raw(&v, 8, what);
  return v;
}
double BinaryReader::f64(const char* what) {
  double v;
  raw(&v, 8, what);
  return v;
}

std::uint64_t BinaryReader::count(const char* what, std::size_t item_bytes) {
  const std::uint64_t n = u64(what);
  if (item_bytes > 0 && n > left() / item_bytes) {
    fail(std::string("bad length: ") + what + " = " + std::to_string(n) + " does not fit in the " +
         std::to_string(left()) + " bytes left");
  }
  return n;
}

std::string BinaryReader::string(const char* what) {
  const std::uint64_t n = count(what, 1);
  std::string s(static_cast<std::size_t>(n), '\0');
  raw(s.data(), s.size(), what);
  return s;
}

Eigen::VectorXd BinaryReader::vector(const char* what) {
  const std::uint64_t n = count(what, sizeof(double));
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  raw(v.data(), sizeof(double) * static_cast<std::size_t>(n), what);
  return v;
}

Eigen::MatrixXd BinaryReader::matrix(const char* what) {
  const std::uint64_t rows = u64(what), cols = u64(what);
  if (rows > (1u << 30) || cols > (1u << 30) || (cols > 0 && rows > left() / sizeof(double) / cols)) {
    fail(std::string("bad length: ") + what + " of " + std::to_string(rows) + " × " + std::to_string(cols) +
         " does not fit in the " + std::to_string(left()) + " bytes left");
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  raw(m.data(), sizeof(double) * static_cast<std::size_t>(m.size()), what);
  return m;
}

namespace {

constexpr std::size_t kFrameHeaderBytes = 8 + 4 + 8;

std::uint32_t crc32(std::string_view bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

}  // namespace

std::string frame_file(const char (&magic)[8], std::uint32_t version, const std::string& payload) {
  BinaryWriter sizes;
  sizes.u32(version);
  sizes.u64(payload.size());
  BinaryWriter tail;
  tail.u32(crc32(payload));
  std::string out;
  out.reserve(kFrameHeaderBytes + payload.size() + 4);
  out.append(magic, sizeof magic);
  out += sizes.bytes();
  out += payload;
  out += tail.bytes();
  return out;
}

std::string_view unframe_file(std::string_view bytes, const char (&magic)[8], std::uint32_t version,
                              const std::string& source, const std::string& kind) {
  const bool has_magic = bytes.size() >= sizeof magic && std::memcmp(bytes.data(), magic, sizeof magic) == 0;
  if (!has_magic) throw StateFileError(source + ": not an hps " + kind);
  if (bytes.size() < kFrameHeaderBytes + 4) {
    throw StateFileError(source + ": truncated (" + std::to_string(bytes.size()) + " bytes)");
  }
  BinaryReader header(bytes.substr(sizeof magic, 12), source);
  const std::uint32_t format = header.u32("format version");
  if (format != version) {
    throw StateFileError(source + ": format version " + std::to_string(format) + ", this hps reads version " +
                         std::to_string(version));
  }
  const std::uint64_t size = header.u64("payload size");
  if (size != bytes.size() - kFrameHeaderBytes - 4) {
    throw StateFileError(source + ": truncated or padded: the header announces " + std::to_string(size) +
                         " bytes, the file holds " + std::to_string(bytes.size() - kFrameHeaderBytes - 4));
  }
  const std::string_view payload = bytes.substr(kFrameHeaderBytes, size);
  BinaryReader tail(bytes.substr(kFrameHeaderBytes + size), source);
  if (tail.u32("checksum") != crc32(payload)) throw StateFileError(source + ": corrupted (checksum mismatch)");
  return payload;
}

std::string exact_text(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace hps::uq
