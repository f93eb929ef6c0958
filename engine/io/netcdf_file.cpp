#include "hps/io/netcdf_file.hpp"

#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vector>

#include "hps/io/result_files.hpp"
#include "hps/io/scenario_json.hpp"
#include "hps/version.hpp"

namespace hps::io {
namespace {

// Samples per chunk of the trajectories: a reader of a few samples touches
// few chunks, and a chunk is large enough for the compressor to work on.
constexpr std::size_t kSamplesPerChunk = 64;

class NetCdfFile {
 public:
  explicit NetCdfFile(std::string path) : path_(std::move(path)) {
    check(nc_create(path_.c_str(), NC_NETCDF4 | NC_CLOBBER, &id_), "creating");
  }
  ~NetCdfFile() {
    if (open_) nc_close(id_);
  }
  NetCdfFile(const NetCdfFile&) = delete;
  NetCdfFile& operator=(const NetCdfFile&) = delete;

  int dimension(const char* name, std::size_t length) {
    int dim = 0;
    check(nc_def_dim(id_, name, length, &dim), name);
    return dim;
  }
  int variable(const std::string& name, nc_type type, std::vector<int> dims) {
    int var = 0;
    check(nc_def_var(id_, name.c_str(), type, static_cast<int>(dims.size()), dims.data(), &var), name.c_str());
    if (type == NC_DOUBLE) {
      const double fill = std::numeric_limits<double>::quiet_NaN();
      check(nc_def_var_fill(id_, var, 0, &fill), name.c_str());
    }
    return var;
  }
  void chunk_and_compress(int var, const std::vector<std::size_t>& chunks, const char* name) {
    check(nc_def_var_chunking(id_, var, NC_CHUNKED, chunks.data()), name);
    // Deflate level 1 without the byte shuffle: on trajectories the shuffle makes chunks larger and slower to
    // write (docs/performance-history.md, "Python module and NetCDF output").
    check(nc_def_var_deflate(id_, var, 0, 1, 1), name);
  }
  void text_attribute(int var, const char* name, const std::string& value) {
    check(nc_put_att_text(id_, var, name, value.size(), value.c_str()), name);
  }
  void long_attribute(int var, const char* name, long long value) {
    check(nc_put_att_longlong(id_, var, name, NC_INT64, 1, &value), name);
  }
  void end_definitions() { check(nc_enddef(id_), "ending the definitions"); }
  void put(int var, const double* values) { check(nc_put_var_double(id_, var, values), "writing"); }
  void put(int var, const long long* values) { check(nc_put_var_longlong(id_, var, values), "writing"); }
  void put_strings(int var, const std::vector<std::string>& values) {
    std::vector<const char*> pointers;
    for (const auto& v : values) pointers.push_back(v.c_str());
    check(nc_put_var_string(id_, var, pointers.data()), "writing strings");
  }
  void put_slab(int var, const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                const double* values) {
    check(nc_put_vara_double(id_, var, start.data(), count.data(), values), "writing a slab");
  }
  void close() {
    open_ = false;
    check(nc_close(id_), "closing");
  }

 private:
  void check(int status, const char* what) const {
    if (status != NC_NOERR) throw std::runtime_error(path_ + ": NetCDF error " + what + ": " + nc_strerror(status));
  }
  std::string path_;
  int id_ = 0;
  bool open_ = true;
};

bool has_shape(const Eigen::MatrixXd& m, const uq::Result& r) {
  return m.rows() == r.quantity_count() && m.cols() == r.instant_count();
}

// (time, quantity, n) from n matrices of quantities × instants.
std::vector<double> interleave(const std::vector<Eigen::MatrixXd>& matrices, const uq::Result& r) {
  const std::size_t n = matrices.size();
  std::vector<double> out(static_cast<std::size_t>(r.instant_count()) * r.quantity_count() * n);
  std::size_t i = 0;
  for (int k = 0; k < r.instant_count(); ++k)
    for (int q = 0; q < r.quantity_count(); ++q)
      for (std::size_t p = 0; p < n; ++p) out[i++] = matrices[p](q, k);
  return out;
}

void write_file(const std::string& path, const uq::Scenario& scenario, const std::string& scenario_text,
                const uq::RunOptions& options, const uq::Result& r, const uq::RunSummary& summary,
                const uq::SurrogateAnalysis* surrogate) {
  const mpc::ModelInfo& info = scenario.model->info();
  NetCdfFile nc(path);
  const int time = nc.dimension("time", r.instant_count());
  const int quantity = nc.dimension("quantity", r.quantity_count());
  const int time_var = nc.variable("time", NC_DOUBLE, {time});
  nc.text_attribute(time_var, "units", info.time_unit);
  const int quantity_var = nc.variable("quantity", NC_STRING, {quantity});
  const int units_var = nc.variable("units", NC_STRING, {quantity});

  std::vector<std::pair<int, const Eigen::MatrixXd*>> tables;
  const auto table = [&](const char* name, const Eigen::MatrixXd& m, const char* long_name) {
    if (!has_shape(m, r)) return;
    const int var = nc.variable(name, NC_DOUBLE, {time, quantity});
    nc.text_attribute(var, "long_name", long_name);
    nc.text_attribute(var, "coordinates", "units");  // xarray: units become a coordinate, as in hps's datasets
    tables.emplace_back(var, &m);
  };
  table("mean", r.mean, "mean");
  table("var", r.variance, "variance");
  const Eigen::MatrixXd std_dev = r.variance.array().sqrt().matrix();
  table("std", std_dev, "standard deviation");
  table("skewness", r.skewness, "skewness");
  table("kurtosis", r.kurtosis, "kurtosis (not excess)");
  table("mean_error", r.mean_error, "estimated error of the gPC mean");
  table("var_error", r.variance_error, "estimated error of the gPC variance");
  if (r.method == uq::Method::MonteCarlo) {
    table("mean_se", r.mean_standard_error, "Monte Carlo standard error of the mean");
    table("var_se", r.variance_standard_error, "Monte Carlo standard error of the variance");
    table("min", r.minimum, "smallest sample value");
    table("max", r.maximum, "largest sample value");
  }

  const bool sobol = !r.parameters.empty() && r.first_order_sobol.size() == r.parameters.size();
  int parameter_var = -1, first_var = -1, total_var = -1;
  if (sobol) {
    const int parameter = nc.dimension("parameter", r.parameters.size());
    parameter_var = nc.variable("parameter", NC_STRING, {parameter});
    first_var = nc.variable("first_order", NC_DOUBLE, {time, quantity, parameter});
    total_var = nc.variable("total", NC_DOUBLE, {time, quantity, parameter});
    nc.text_attribute(first_var, "long_name", "first-order Sobol index");
    nc.text_attribute(total_var, "long_name", "total Sobol index");
  }
  const bool quantiles = surrogate && !surrogate->levels.empty();
  int level_var = -1, quantile_var = -1;
  if (quantiles) {
    const int level = nc.dimension("level", surrogate->levels.size());
    level_var = nc.variable("level", NC_DOUBLE, {level});
    quantile_var = nc.variable("quantile", NC_DOUBLE, {time, quantity, level});
    nc.text_attribute(quantile_var, "long_name", "quantile of the gPC surrogate");
    nc.long_attribute(quantile_var, "surrogate_samples", surrogate->samples);
  }

  const std::size_t samples = r.samples.size();
  const bool trajectories = std::any_of(r.samples.begin(), r.samples.end(),
                                        [](const uq::SampleRecord& s) { return s.values.size() > 0; });
  int sample_var = -1, trajectory_var = -1, weight_var = -1;
  std::vector<int> theta_vars;
  if (samples > 0) {
    const int sample = nc.dimension("sample", samples);
    sample_var = nc.variable("sample", NC_INT64, {sample});
    nc.text_attribute(sample_var, "long_name", "sample index in the study");
    std::string coordinates;
    for (int p = 0; p < info.ntheta(); ++p) {
      theta_vars.push_back(nc.variable(info.parameter_names[p], NC_DOUBLE, {sample}));
      nc.text_attribute(theta_vars.back(), "units", info.parameter_units[p]);
      coordinates += info.parameter_names[p] + " ";
    }
    if (r.method == uq::Method::Gpc) weight_var = nc.variable("weight", NC_DOUBLE, {sample});
    if (trajectories) {
      trajectory_var = nc.variable("trajectory", NC_DOUBLE, {sample, time, quantity});
      nc.text_attribute(trajectory_var, "coordinates", coordinates + "units");
      nc.text_attribute(trajectory_var, "long_name", "closed-loop trajectory of each kept sample");
      nc.chunk_and_compress(trajectory_var,
                            {std::min(samples, kSamplesPerChunk), static_cast<std::size_t>(r.instant_count()),
                             static_cast<std::size_t>(r.quantity_count())},
                            "trajectory");
    }
  }

  nc.text_attribute(NC_GLOBAL, "title", "hps " + std::string(uq::method_name(r.method)) + " study of " + info.name);
  nc.text_attribute(NC_GLOBAL, "hps_version", std::string(version()));
  nc.text_attribute(NC_GLOBAL, "method", uq::method_name(r.method));
  nc.text_attribute(NC_GLOBAL, "solver", summary.solver);
  nc.long_attribute(NC_GLOBAL, "seed", static_cast<long long>(options.mc.seed));
  nc.long_attribute(NC_GLOBAL, "samples", static_cast<long long>(summary.samples));
  nc.text_attribute(NC_GLOBAL, "scenario", scenario_text);
  nc.text_attribute(NC_GLOBAL, "scenario_source", scenario.source);
  nc.text_attribute(NC_GLOBAL, "settings", scenario_json(scenario, uq::resolve_algorithm(options, scenario.dimension())).dump());
  nc.text_attribute(NC_GLOBAL, "summary", summary_json(scenario, options, r, summary).dump());
  nc.end_definitions();

  nc.put(time_var, r.times.data());
  nc.put_strings(quantity_var, r.quantities);
  std::vector<std::string> units(info.state_units);
  units.insert(units.end(), info.input_units.begin(), info.input_units.end());
  units.resize(r.quantities.size());
  nc.put_strings(units_var, units);
  // quantities × instants, column-major: exactly (time, quantity) row-major.
  for (const auto& [var, m] : tables) nc.put(var, m->data());
  if (sobol) {
    nc.put_strings(parameter_var, r.parameters);
    nc.put(first_var, interleave(r.first_order_sobol, r).data());
    nc.put(total_var, interleave(r.total_sobol, r).data());
  }
  if (quantiles) {
    nc.put(level_var, surrogate->levels.data());
    nc.put(quantile_var, interleave(surrogate->quantiles, r).data());
  }
  if (samples > 0) {
    std::vector<long long> index(samples);
    std::vector<double> column(samples);
    for (std::size_t s = 0; s < samples; ++s) index[s] = r.samples[s].index;
    nc.put(sample_var, index.data());
    for (int p = 0; p < info.ntheta(); ++p) {
      for (std::size_t s = 0; s < samples; ++s) {
        const Eigen::VectorXd& theta = r.samples[s].theta;
        column[s] = p < theta.size() ? theta(p) : std::nan("");
      }
      nc.put(theta_vars[p], column.data());
    }
    if (weight_var >= 0) {
      for (std::size_t s = 0; s < samples; ++s) column[s] = r.samples[s].weight;
      nc.put(weight_var, column.data());
    }
    if (trajectories) {
      // One write per chunk: HDF5's cost per call is far above a sample's.
      const std::size_t k = r.instant_count(), q = r.quantity_count();
      std::vector<double> buffer(kSamplesPerChunk * k * q);
      for (std::size_t first = 0; first < samples; first += kSamplesPerChunk) {
        const std::size_t n = std::min(kSamplesPerChunk, samples - first);
        // A failed sample's trajectory may be shorter: the rest stays NaN.
        std::fill(buffer.begin(), buffer.end(), std::nan(""));
        for (std::size_t i = 0; i < n; ++i) {
          const Eigen::MatrixXd& v = r.samples[first + i].values;  // quantities × instants: (time, quantity)
          std::copy(v.data(), v.data() + v.size(), buffer.begin() + static_cast<std::ptrdiff_t>(i * k * q));
        }
        nc.put_slab(trajectory_var, {first, 0, 0}, {n, k, q}, buffer.data());
      }
    }
  }
  nc.close();
}

}  // namespace

void write_netcdf_file(const std::string& path, const uq::Scenario& scenario, const std::string& scenario_text,
                       const uq::RunOptions& options, const uq::Result& result, const uq::RunSummary& summary,
                       const uq::SurrogateAnalysis* surrogate) {
  const std::string partial = path + ".partial";
  try {
    write_file(partial, scenario, scenario_text, options, result, summary, surrogate);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
  std::filesystem::rename(partial, path);
}

}  // namespace hps::io
