// Event probabilities from Python (hps.risk). The keyword arguments go
// through `hps risk`'s own option definitions and the estimates through the
// program's own code (tools/hps/event_risks.hpp), so names, checks,
// defaults, checkpoints and bits are those of `hps risk`. The estimates run
// on a thread of their own with the GIL released (interruptible.hpp):
// Ctrl-C and an exception of `progress` stop them, the checkpoint of out=
// keeping every batch of closed loops that ran whole.

#include <stdexcept>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "tools/hps/cli_common.hpp"
#include "tools/hps/event_risks.hpp"
#include "tools/python/bindings.hpp"
#include "tools/python/interruptible.hpp"

namespace hps::python {
namespace {

// risk.json's text (every number as the program writes it) and, per event,
// the closed loops that hit as arrays: z and θ of the uncertain parameters
// (one row per hit), the instant and the margin.
py::dict risk(const Scenario& scenario, const std::vector<std::pair<std::string, std::string>>& named,
              const py::object& progress, double poll_seconds) {
  cli::RiskArguments args = cli::parse_named_risk_arguments(named);
  args.scenario = scenario.source;
  if (!args.shard.empty()) {
    throw std::invalid_argument("shard: hps.risk returns estimates, and a shard has none (run the shards with "
                                "`hps risk --shard i/K` and `hps merge`)");
  }
  const std::string folder = args.out.empty() ? std::string() : cli::output_folder(args.out, scenario.source, "risk");
  cli::RiskStudy study;
  PythonObserver observer;
  // A stop ends the estimates with StudyStopped, which the Python error replaces.
  run_interruptibly(observer, progress, poll_seconds, [&] {
    study = cli::run_risk_study(args, scenario.scenario, folder, nullptr, nullptr, nullptr, &observer);
  });
  const uq::Scenario& s = scenario.scenario;
  py::list hits;
  for (const cli::EventRisk& e : study.events) {
    const auto& samples = e.estimate.hit_samples;
    const auto n = static_cast<Eigen::Index>(samples.size());
    Eigen::MatrixXd z(n, s.dimension()), theta(n, s.dimension());
    Eigen::VectorXd time(n), margin(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& h = samples[static_cast<std::size_t>(i)];
      z.row(i) = h.z.transpose();
      for (int p = 0; p < s.dimension(); ++p) theta(i, p) = h.theta(s.uncertain[static_cast<std::size_t>(p)].index);
      time(i) = h.time;
      margin(i) = h.margin;
    }
    py::dict d;
    d["z"] = z;
    d["theta"] = theta;
    d["time"] = time;
    d["margin"] = margin;
    hits.append(d);
  }
  py::dict out;
  out["json"] = cli::risk_json(s, study).dump(2);
  out["folder"] = study.folder;
  out["hits"] = hits;
  return out;
}

}  // namespace

void bind_risk(py::module_& m) {
  m.def("risk", &risk, py::arg("scenario"), py::arg("options"), py::arg("progress") = py::none(),
        py::arg("poll_seconds") = 0.1,
        "Estimates the scenario's event probabilities; options are (name, value text) pairs of `hps risk`'s options; "
        "progress is called with (closed loops done, total, failed) of each estimate in turn.");
}

}  // namespace hps::python
