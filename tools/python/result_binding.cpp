// A finished study's numbers for Python. Tables that sit in the Result as
// quantities × instants (column-major) are handed out as (time, quantity)
// numpy arrays over the same memory; those the Result holds in pieces
// (Sobol indices per parameter, quantiles per level, one matrix per sample)
// are put together into new arrays.

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "hps/io/netcdf_file.hpp"
#include "hps/io/published_folder.hpp"
#include "hps/io/result_files.hpp"
#include "hps/uq/analysis/moment_comparison.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/run_arguments.hpp"
#include "tools/hps/study_outputs.hpp"
#include "tools/python/bindings.hpp"

namespace hps::python {
namespace {

using Owner = std::shared_ptr<StudyResult>;

// (time, quantity) over a quantities × instants matrix, kept alive by `owner`.
py::array view(const Owner& owner, const Eigen::MatrixXd& m) {
  const auto q = static_cast<py::ssize_t>(m.rows()), k = static_cast<py::ssize_t>(m.cols());
  const auto d = static_cast<py::ssize_t>(sizeof(double));
  py::array a(py::dtype::of<double>(), {k, q}, {q * d, d}, m.data(), py::cast(owner));
  a.attr("setflags")(py::arg("write") = false);  // the Result's numbers, not the caller's scratch
  return a;
}

const Eigen::MatrixXd& table(const StudyResult& s, const std::string& name) {
  const uq::Result& r = s.result;
  if (name == "mean") return r.mean;
  if (name == "var") return r.variance;
  if (name == "skewness") return r.skewness;
  if (name == "kurtosis") return r.kurtosis;
  if (name == "mean_error") return r.mean_error;
  if (name == "var_error") return r.variance_error;
  if (name == "mean_se") return r.mean_standard_error;
  if (name == "var_se") return r.variance_standard_error;
  if (name == "min") return r.minimum;
  if (name == "max") return r.maximum;
  throw std::invalid_argument("no table '" + name + "'");
}

// (time, quantity, n) from n matrices of quantities × instants.
py::array_t<double> stack(const std::vector<Eigen::MatrixXd>& matrices, const uq::Result& r) {
  const py::ssize_t k = r.instant_count(), q = r.quantity_count(), n = static_cast<py::ssize_t>(matrices.size());
  py::array_t<double> out({k, q, n});
  auto o = out.mutable_unchecked<3>();
  for (py::ssize_t t = 0; t < k; ++t)
    for (py::ssize_t i = 0; i < q; ++i)
      for (py::ssize_t p = 0; p < n; ++p) o(t, i, p) = matrices[p](i, t);
  return out;
}

std::vector<std::string> units(const StudyResult& s) {
  const mpc::ModelInfo& info = s.scenario.model->info();
  std::vector<std::string> u(info.state_units);
  u.insert(u.end(), info.input_units.begin(), info.input_units.end());
  u.resize(s.result.quantities.size());
  return u;
}

}  // namespace

void bind_result(py::module_& m) {
  py::class_<StudyResult, Owner>(m, "Result")
      .def_property_readonly("method", [](const StudyResult& s) { return uq::method_name(s.result.method); })
      .def_property_readonly("quantities", [](const StudyResult& s) { return s.result.quantities; })
      .def_property_readonly("parameters", [](const StudyResult& s) { return s.result.parameters; })
      .def_property_readonly("theta_names", [](const StudyResult& s) { return s.scenario.model->info().parameter_names; })
      .def_property_readonly("units", &units)
      .def_property_readonly("time_unit", [](const StudyResult& s) { return s.scenario.model->info().time_unit; })
      .def_property_readonly("scenario_text", [](const StudyResult& s) { return s.scenario_text; })
      .def_property_readonly("scenario_source", [](const StudyResult& s) { return s.scenario.source; })
      .def_property_readonly("folder", [](const StudyResult& s) { return s.folder; })
      .def_property_readonly("seed", [](const StudyResult& s) { return s.options.mc.seed; })
      .def_property_readonly("times",
                             [](const Owner& s) {
                               const Eigen::VectorXd& t = s->result.times;
                               return py::array(py::dtype::of<double>(), {t.size()}, {sizeof(double)}, t.data(),
                                                py::cast(s));
                             })
      .def("has_table",
           [](const StudyResult& s, const std::string& name) {
             const Eigen::MatrixXd& t = table(s, name);
             return t.rows() == s.result.quantity_count() && t.cols() == s.result.instant_count();
           })
      .def("table", [](const Owner& s, const std::string& name) { return view(s, table(*s, name)); },
           "A (time, quantity) table over the Result's memory: mean, var, skewness, kurtosis, mean_error, var_error, "
           "mean_se, var_se, min, max.")
      .def_property_readonly("has_sobol", [](const StudyResult& s) { return !s.result.first_order_sobol.empty(); })
      .def_property_readonly("has_sobol_intervals",
                             [](const StudyResult& s) { return !s.result.first_order_sobol_low.empty(); })
      .def("sobol",
           [](const StudyResult& s, const std::string& kind) {
             const uq::Result& r = s.result;
             const std::map<std::string, const std::vector<Eigen::MatrixXd>*> kinds = {
                 {"first_order", &r.first_order_sobol},     {"total", &r.total_sobol},
                 {"first_order_low", &r.first_order_sobol_low}, {"first_order_high", &r.first_order_sobol_high},
                 {"total_low", &r.total_sobol_low},         {"total_high", &r.total_sobol_high}};
             const auto found = kinds.find(kind);
             if (found == kinds.end() || found->second->empty()) {
               throw std::invalid_argument("no Sobol indices '" + kind + "' in this result");
             }
             return stack(*found->second, r);
           })
      .def_property_readonly("quantile_levels",
                             [](const StudyResult& s) {
                               return s.surrogate ? s.surrogate->levels : std::vector<double>{};
                             })
      .def("quantiles",
           [](const StudyResult& s) {
             if (!s.surrogate) throw std::invalid_argument("no surrogate quantiles (Monte Carlo, or surrogate_samples=0)");
             return stack(s.surrogate->quantiles, s.result);
           })
      .def_property_readonly("sample_count", [](const StudyResult& s) { return s.result.samples.size(); })
      .def("sample_index",
           [](const StudyResult& s) {
             std::vector<std::int64_t> i;
             for (const auto& r : s.result.samples) i.push_back(r.index);
             return py::array_t<std::int64_t>(static_cast<py::ssize_t>(i.size()), i.data());
           })
      .def("sample_weight",
           [](const StudyResult& s) {
             std::vector<double> w;
             for (const auto& r : s.result.samples) w.push_back(r.weight);
             return py::array_t<double>(static_cast<py::ssize_t>(w.size()), w.data());
           })
      .def("sample_theta",
           [](const StudyResult& s) {
             const py::ssize_t n = static_cast<py::ssize_t>(s.result.samples.size());
             const py::ssize_t p = s.scenario.model->info().ntheta();
             py::array_t<double> out({n, p});
             auto o = out.mutable_unchecked<2>();
             for (py::ssize_t i = 0; i < n; ++i)
               for (py::ssize_t j = 0; j < p; ++j) {
                 const Eigen::VectorXd& theta = s.result.samples[i].theta;
                 o(i, j) = j < theta.size() ? theta(j) : std::nan("");
               }
             return out;
           })
      .def("sample_values",
           [](const StudyResult& s) {
             const uq::Result& r = s.result;
             const py::ssize_t n = static_cast<py::ssize_t>(r.samples.size()), k = r.instant_count(),
                               q = r.quantity_count();
             py::array_t<double> out({n, k, q});
             double* o = out.mutable_data();
             std::fill(o, o + n * k * q, std::nan(""));
             for (py::ssize_t i = 0; i < n; ++i) {
               const Eigen::MatrixXd& v = r.samples[i].values;  // quantities × instants: (time, quantity)
               std::copy(v.data(), v.data() + v.size(), o + i * k * q);
             }
             return out;
           })
      .def_property_readonly("has_trajectories",
                             [](const StudyResult& s) {
                               for (const auto& r : s.result.samples)
                                 if (r.values.size() > 0) return true;
                               return false;
                             })
      .def("summary_json",
           [](const StudyResult& s) { return io::summary_json(s.scenario, s.options, s.result, s.summary).dump(); })
      .def(
          "to_netcdf",
          [](const StudyResult& s, const std::string& path) {
            io::write_netcdf_file(path, s.scenario, s.scenario_text, s.options, s.result, s.summary,
                                  s.surrogate ? &*s.surrogate : nullptr);
          },
          py::arg("path"), "Writes the study as one NetCDF-4 file (the layout of `hps run --format netcdf`).")
      .def(
          "write",
          [](const StudyResult& s, const std::string& folder, const std::string& format) {
            cli::RunArguments args = cli::parse_named_run_arguments({{"format", format}});
            args.scenario = s.scenario.source;
            const std::string out = cli::output_folder(folder, s.scenario.source, uq::method_name(s.result.method));
            py::gil_scoped_release release;
            io::PublishedFolder published(out);
            cli::write_study_outputs(args, published.staging().string(), s.scenario, s.scenario_text, s.options,
                                     s.result, s.summary, s.surrogate ? &*s.surrogate : nullptr);
            published.publish();
          },
          py::arg("folder"), py::arg("format") = "csv", "Writes the files `hps run --out FOLDER` writes.");

  m.def("compare_moments", [](const StudyResult& reference, const StudyResult& other) {
    py::list out;
    for (const uq::QuantityGap& g : uq::compare_moments(reference.result, other.result)) {
      py::dict d;
      d["quantity"] = g.quantity;
      d["max_mean_gap"] = g.max_mean_gap;
      d["mean_gap_time"] = g.mean_gap_time;
      d["mean_standard_error"] = g.mean_standard_error;
      d["max_variance_gap"] = g.max_variance_gap;
      d["variance_gap_time"] = g.variance_gap_time;
      d["variance_standard_error"] = g.variance_standard_error;
      d["max_mean_z"] = g.max_mean_z;
      d["max_variance_z"] = g.max_variance_z;
      d["estimated_mean_error"] = g.estimated_mean_error;
      d["estimated_variance_error"] = g.estimated_variance_error;
      d["mean_coverage"] = g.mean_coverage;
      d["variance_coverage"] = g.variance_coverage;
      out.append(d);
    }
    return out;
  });
}

}  // namespace hps::python
