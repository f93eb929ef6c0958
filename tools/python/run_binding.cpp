// Studies from Python. The keyword arguments go through the program's own
// option definitions (tools/hps/run_arguments.hpp), so names, checks,
// defaults and therefore bits are those of `hps run`. The study runs on a
// thread of its own with the GIL released (interruptible.hpp): Ctrl-C and
// an exception of `progress` stop it.

#include <filesystem>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "hps/io/number_format.hpp"
#include "hps/io/published_folder.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/uq/run.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/run_arguments.hpp"
#include "tools/hps/study_files.hpp"
#include "tools/hps/study_outputs.hpp"
#include "tools/python/bindings.hpp"
#include "tools/python/interruptible.hpp"

namespace hps::python {
namespace {

std::shared_ptr<StudyResult> run_study(const Scenario& scenario,
                                       const std::vector<std::pair<std::string, std::string>>& named,
                                       const py::object& progress, double poll_seconds) {
  namespace fs = std::filesystem;
  auto study = std::make_shared<StudyResult>();
  cli::RunArguments args = cli::parse_named_run_arguments(named);
  args.scenario = scenario.source;
  if (!args.shard.empty()) throw std::invalid_argument("shard: run shards with the hps program (hps run --shard)");
  study->scenario = scenario.scenario;
  study->scenario_text = scenario.text;
  study->options = cli::study_options(args, study->scenario, cli::keyword_option_names());
  uq::RunOptions& options = study->options;
  std::string checkpoint;
  std::unique_ptr<io::PublishedFolder> published;  // with out=: the folder, locked, published when complete
  if (!args.out.empty()) {
    study->folder = cli::output_folder(args.out, scenario.source, uq::method_name(options.method));
    published = std::make_unique<io::PublishedFolder>(study->folder);
    checkpoint = (fs::path(study->folder) / cli::kCheckpointFile).string();
    if (!args.resume && fs::exists(checkpoint)) {
      throw std::invalid_argument(checkpoint + " holds an unfinished study: pass resume=True to continue it, or "
                                  "remove it to start again");
    }
    if (uq::runs_in_blocks(uq::resolve_algorithm(options, study->scenario.dimension()))) {
      published->create_target();
      options.checkpoint = {checkpoint, args.checkpoint_seconds, args.resume};
    }
  } else if (args.resume) {
    throw std::invalid_argument("resume: needs out=FOLDER (the checkpoint is kept in the output folder)");
  }
  PythonObserver observer;
  options.observer = &observer;
  // A stop ends the run with StudyStopped, which the Python error replaces.
  run_interruptibly(observer, progress, poll_seconds, [&] {
    study->result = uq::run(study->scenario, options, &study->summary);
    study->surrogate = cli::surrogate_analysis(args, study->scenario, options, study->result);
  });
  options.observer = nullptr;
  if (published) {
    cli::write_study_outputs(args, published->staging().string(), study->scenario, study->scenario_text, options,
                             study->result, study->summary, study->surrogate ? &*study->surrogate : nullptr);
    // The previous folder, and with it the checkpoint that has served, goes.
    published->publish();
  }
  return study;
}

py::dict simulate(const Scenario& scenario, const std::map<std::string, double>& theta_overrides,
                  const std::string& solver) {
  uq::Scenario s = scenario.scenario;
  if (!solver.empty()) {
    const std::optional<mpc::SolverKind> kind = mpc::parse_solver(solver);
    if (!kind) throw std::invalid_argument("solver: expected slsqp or sqp, got '" + solver + "'");
    s.mpc.solver = *kind;
  }
  std::vector<std::string> overrides;
  for (const auto& [name, value] : theta_overrides) overrides.push_back(name + "=" + io::format_number(value));
  const Eigen::VectorXd theta = cli::apply_theta_overrides(s, s.nominal_theta, overrides);
  mpc::ClosedLoopResult r;
  {
    py::gil_scoped_release release;
    mpc::ClosedLoop loop(s.model, s.problem, s.mpc);
    r = loop.run(theta);
  }
  py::dict out;
  out["times"] = r.times;
  out["states"] = r.states;
  out["inputs"] = r.inputs;
  out["theta"] = theta;
  out["failed"] = r.failed;
  out["failed_step"] = r.failed_step;
  out["failure"] = r.failure;
  out["solves"] = r.summary.solves();
  out["mean_sqp_iterations"] = r.summary.mean_iterations();
  return out;
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("run", &run_study, py::arg("scenario"), py::arg("options"), py::arg("progress") = py::none(),
        py::arg("poll_seconds") = 0.1,
        "Runs a study; options are (name, value text) pairs of `hps run`'s options.");
  m.def("simulate", &simulate, py::arg("scenario"), py::arg("theta"), py::arg("solver") = "");
}

}  // namespace hps::python
