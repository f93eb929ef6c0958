#include "hps/uq/distribution/study_state.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>


#include "hps/uq/study/bounded_file.hpp"
#include "hps/version.hpp"

namespace hps::uq {
namespace {

constexpr char kMagic[8] = {'H', 'P', 'S', 'S', 'T', 'A', 'T', 'E'};

void write_options(BinaryWriter& w, const RunOptions& o) {
  w.u8(static_cast<std::uint8_t>(o.method));
  w.u8(static_cast<std::uint8_t>(o.gpc.grid));
  w.u64(o.gpc.points.size());
  for (const int p : o.gpc.points) w.i32(p);
  w.i32(o.gpc.level);
  w.i32(o.gpc.order);
  w.u8(static_cast<std::uint8_t>(o.gpc.basis));
  w.f64(o.gpc.q);
  w.i64(o.mc.samples);
  w.u64(o.mc.seed);
  w.u8(static_cast<std::uint8_t>(o.mc.sampling));
  w.i32(o.noise_probes);
  w.u8(o.keep_samples ? 1 : 0);
  w.i64(o.block_samples);
}

template <class Enum>
Enum read_enum(BinaryReader& r, const char* what, int values) {
  const std::uint8_t v = r.u8(what);
  if (v >= values) r.fail(std::string("bad value of ") + what + ": " + std::to_string(v));
  return static_cast<Enum>(v);
}

RunOptions read_options(BinaryReader& r) {
  RunOptions o;
  o.method = read_enum<Method>(r, "method", 2);
  o.gpc.grid = read_enum<GridKind>(r, "gpc.grid", 2);
  o.gpc.points.resize(r.count("gpc.points", 4));
  for (int& p : o.gpc.points) p = r.i32("gpc.points");
  o.gpc.level = r.i32("gpc.level");
  o.gpc.order = r.i32("gpc.order");
  o.gpc.basis = read_enum<BasisKind>(r, "gpc.basis", 3);
  o.gpc.q = r.f64("gpc.q");
  o.mc.samples = r.i64("mc.samples");
  o.mc.seed = r.u64("mc.seed");
  o.mc.sampling = read_enum<Sampling>(r, "mc.sampling", 3);
  o.noise_probes = r.i32("noise_probes");
  o.keep_samples = r.u8("keep_samples") != 0;
  o.block_samples = r.i64("block_samples");
  return o;
}

void write_block(BinaryWriter& w, const BlockState& s) {
  w.u8(static_cast<std::uint8_t>(s.method));
  w.i64(s.samples);
  w.i64(s.failed);
  w.i64(s.solves);
  w.i64(s.retries);
  w.i64(s.fallbacks);
  w.i64(s.iterations);
  w.i32(s.max_iterations);
  w.f64(s.sample_seconds);
  w.f64(s.min_max_level);
  w.f64(s.max_max_level);
  w.i64(s.level_exceeds_max);
  w.i32(s.probes);
  w.vector(s.probe_difference);
  const StreamingMoments::Raw m = s.moments.raw();
  w.i64(m.n);
  for (const Eigen::MatrixXd* x : {&m.mean, &m.m2, &m.m3, &m.m4, &m.min, &m.max}) w.matrix(*x);
  w.i32(s.first_invalid_instant);
  w.u64(s.failures.size());
  for (const FailedSample& f : s.failures) {
    w.i64(f.index);
    w.vector(f.theta);
    w.i32(f.step);
    w.f64(f.time);
    w.string(f.reason);
  }
  w.u64(s.records.size());
  for (const SampleRecord& rec : s.records) {
    w.i64(rec.index);
    w.vector(rec.xi);
    w.vector(rec.theta);
    w.f64(rec.weight);
    w.matrix(rec.values);
    w.matrix(rec.terminal_p);
    w.f64(rec.terminal_level);
    w.f64(rec.terminal_max_level);
    w.u8(rec.failed ? 1 : 0);
  }
}

BlockState read_block(BinaryReader& r, Method method, int quantities, int instants) {
  BlockState s(method, quantities, instants);
  if (read_enum<Method>(r, "block method", 2) != method) r.fail("a block of another method");
  s.samples = r.i64("block samples");
  s.failed = r.i64("block failed");
  s.solves = r.i64("solves");
  s.retries = r.i64("retries");
  s.fallbacks = r.i64("fallbacks");
  s.iterations = r.i64("iterations");
  s.max_iterations = r.i32("max_iterations");
  s.sample_seconds = r.f64("sample_seconds");
  s.min_max_level = r.f64("min_max_level");
  s.max_max_level = r.f64("max_max_level");
  s.level_exceeds_max = r.i64("level_exceeds_max");
  s.probes = r.i32("probes");
  s.probe_difference = r.vector("probe_difference");
  if (s.probe_difference.size() != quantities) r.fail("probe_difference has the wrong size");
  StreamingMoments::Raw m;
  m.n = r.i64("moments count");
  const bool mc = method == Method::MonteCarlo;
  for (Eigen::MatrixXd* x : {&m.mean, &m.m2, &m.m3, &m.m4, &m.min, &m.max}) {
    *x = r.matrix("moments");
    if (x->rows() != (mc ? quantities : 0) || x->cols() != (mc ? instants : 0)) r.fail("moments of the wrong shape");
  }
  if (m.n < 0 || m.n > s.samples || s.failed < 0 || s.failed > s.samples) r.fail("inconsistent sample counts");
  s.moments = StreamingMoments::from_raw(std::move(m));
  s.first_invalid_instant = r.i32("first_invalid_instant");
  s.failures.resize(r.count("failures", 8));
  for (FailedSample& f : s.failures) {
    f.index = r.i64("failure index");
    f.theta = r.vector("failure theta");
    f.step = r.i32("failure step");
    f.time = r.f64("failure time");
    f.reason = r.string("failure reason");
  }
  s.records.resize(r.count("records", 8));
  for (SampleRecord& rec : s.records) {
    rec.index = r.i64("record index");
    rec.xi = r.vector("record xi");
    rec.theta = r.vector("record theta");
    rec.weight = r.f64("record weight");
    rec.values = r.matrix("record values");
    if (rec.values.size() > 0 && (rec.values.rows() != quantities || rec.values.cols() != instants)) {
      r.fail("record values of the wrong shape");
    }
    rec.terminal_p = r.matrix("record terminal_p");
    rec.terminal_level = r.f64("record terminal_level");
    rec.terminal_max_level = r.f64("record terminal_max_level");
    rec.failed = r.u8("record failed") != 0;
  }
  return s;
}

}  // namespace

StudyIdentity study_identity(const RunOptions& o) {
  StudyIdentity id{{"hps.version", std::string(version())},
                   {"study.method", method_name(o.method)},
                   {"study.block_samples", std::to_string(o.block_samples)},
                   {"study.noise_probes", std::to_string(o.noise_probes)},
                   {"study.keep_samples", o.keep_samples ? "true" : "false"}};
  if (o.method == Method::MonteCarlo) {
    id.push_back({"study.mc.samples", std::to_string(o.mc.samples)});
    id.push_back({"study.mc.seed", std::to_string(o.mc.seed)});
    id.push_back({"study.mc.sampling", sampling_name(o.mc.sampling)});
  } else {
    std::string points;
    for (const int p : o.gpc.points) points += (points.empty() ? "" : " ") + std::to_string(p);
    id.push_back({"study.gpc.grid", grid_name(o.gpc.grid)});
    id.push_back({"study.gpc.points", points});
    id.push_back({"study.gpc.level", std::to_string(o.gpc.level)});
    id.push_back({"study.gpc.order", std::to_string(o.gpc.order)});
    id.push_back({"study.gpc.basis", basis_name(o.gpc.basis)});
    id.push_back({"study.gpc.q", exact_text(o.gpc.q)});
  }
  id.insert(id.end(), o.identity.begin(), o.identity.end());
  return id;
}

std::string identity_difference(const StudyIdentity& recorded, const StudyIdentity& now) {
  const auto shorten = [](const std::string& v) { return v.size() <= 40 ? v : v.substr(0, 37) + "..."; };
  std::string diff;
  const auto add = [&](const std::string& text) { diff += (diff.empty() ? "" : ", ") + text; };
  for (const auto& [key, value] : recorded) {
    const auto it = std::find_if(now.begin(), now.end(), [&](const auto& e) { return e.first == key; });
    if (it == now.end()) {
      add(key + " (was " + shorten(value) + ", now not set)");
    } else if (it->second != value) {
      add(key + " (was " + shorten(value) + ", now " + shorten(it->second) + ")");
    }
  }
  for (const auto& [key, value] : now) {
    const auto it = std::find_if(recorded.begin(), recorded.end(), [&](const auto& e) { return e.first == key; });
    if (it == recorded.end()) add(key + " (was not set, now " + shorten(value) + ")");
  }
  return diff;
}

std::int64_t block_count(std::int64_t samples, std::int64_t block_samples) {
  return samples <= 0 || block_samples <= 0 ? 0 : (samples + block_samples - 1) / block_samples;
}

std::pair<std::int64_t, std::int64_t> shard_blocks(std::int64_t blocks, int index, int count) {
  // floor(blocks · i / count) without the product, which may overflow.
  const std::int64_t q = blocks / count, r = blocks % count;
  const auto at = [&](int i) { return q * i + r * i / count; };
  return {at(index), at(index + 1)};
}

std::string encode_state(const StudyState& state) {
  BinaryWriter w;
  for (const StudyIdentity* entries : {&state.identity, &state.context}) {
    w.u64(entries->size());
    for (const auto& [key, value] : *entries) {
      w.string(key);
      w.string(value);
    }
  }
  write_options(w, state.options);
  w.i32(state.quantities);
  w.i32(state.instants);
  w.i64(state.total_samples);
  w.i64(state.block_count);
  w.i64(state.first_block);
  w.i64(state.end_block);
  w.u64(state.tree.nodes().size());
  for (const BlockNode& node : state.tree.nodes()) {
    w.i32(node.level);
    w.i64(node.first);
    write_block(w, node.state);
  }
  return frame_file(kMagic, kStateFormatVersion, w.bytes());
}

StudyState decode_state(std::string_view bytes, const std::string& source) {
  const std::string_view payload = unframe_file(bytes, kMagic, kStateFormatVersion, source, "state file");

  BinaryReader r(payload, source);
  StudyState s;
  for (StudyIdentity* entries : {&s.identity, &s.context}) {
    entries->resize(r.count("identity entries", 16));
    for (auto& [key, value] : *entries) {
      key = r.string("identity key");
      value = r.string("identity value");
    }
  }
  s.options = read_options(r);
  s.quantities = r.i32("quantities");
  s.instants = r.i32("instants");
  s.total_samples = r.i64("total samples");
  s.block_count = r.i64("block count");
  s.first_block = r.i64("first block");
  s.end_block = r.i64("end block");
  if (s.quantities < 1 || s.instants < 1 || s.options.block_samples < 1 ||
      s.block_count != block_count(s.total_samples, s.options.block_samples) || s.first_block < 0 ||
      s.first_block > s.end_block || s.end_block > s.block_count) {
    r.fail("inconsistent study dimensions or block range");
  }
  s.tree = BlockTree(s.first_block);
  const std::uint64_t nodes = r.count("nodes", 12);
  for (std::uint64_t i = 0; i < nodes; ++i) {
    BlockNode node;
    node.level = r.i32("node level");
    node.first = r.i64("node first block");
    if (node.level < 0 || node.level > 62) r.fail("bad node level " + std::to_string(node.level));
    node.state = read_block(r, s.options.method, s.quantities, s.instants);
    if (node.first != s.tree.next_block() || node.first >= s.block_count || node.first % node.span() != 0 ||
        std::min(node.first + node.span(), s.block_count) > s.end_block) {
      r.fail("node " + std::to_string(i) + " does not continue the merge tree");
    }
    s.tree.push(std::move(node));
  }
  if (r.left() != 0) r.fail("trailing bytes after the state");
  return s;
}

void write_state_file(const std::string& path, const StudyState& state) { write_file_atomically(path, encode_state(state)); }

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string temporary = path + ".tmp";
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error("writing " + path + ": " + what + ": " + std::strerror(errno));
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + temporary);
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      fail("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("fsync failed");
  }
  if (::close(fd) != 0) fail("close failed");
  if (::rename(temporary.c_str(), path.c_str()) != 0) fail("rename failed");
  // The rename itself is durable only once the folder is synced.
  const std::string folder = std::filesystem::path(path).parent_path().string();
  const int dir = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

StudyState read_state_file(const std::string& path) {
  std::string bytes;
  try {
    bytes = read_bounded_file(path, kMaxStateFileBytes);
  } catch (const BoundedFileError& e) {
    throw StateFileError(path + ": " + e.what());
  }
  return decode_state(bytes, path);
}

}  // namespace hps::uq
