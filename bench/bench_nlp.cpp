// The LGL transcription's NLP functions, one call each, for the CSTR (N = 10)
// and the Van der Pol system (N = 4): what SLSQP asks for at every iterate.
//
// The point is the solution of the first MPC step of the nominal closed loop
// (the start the second step's warm start is shifted from). The transcription
// caches the model's values and Jacobians at the nodes, keyed by z, so every
// benchmark but *_cached alternates between that point and a copy shifted by
// 1e-6: each call pays for the model at all N nodes, as at a new SLSQP iterate.
// No solver runs inside the timed region, so these are not per backend.

#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "bench/bench_support.hpp"
#include "hps/mpc/lgl_transcription.hpp"
#include "hps/mpc/mpc_controller.hpp"
#include "hps/mpc/terminal.hpp"

namespace {

using hps::mpc::LglTranscription;

struct NlpPoint {
  std::unique_ptr<LglTranscription> nlp;
  Eigen::VectorXd z[2];  // the point and its shifted copy
  int last = 0;
  // The other point than last time: a miss of the transcription's node cache.
  const Eigen::VectorXd& new_point() { return z[last = 1 - last]; }
  Eigen::VectorXd gradient, defects;
  Eigen::MatrixXd jacobian;
};

std::shared_ptr<NlpPoint> first_step_solution(const hps::uq::Scenario& s) {
  const hps::mpc::TerminalIngredients terminal = hps::mpc::design_terminal(*s.model, s.nominal_theta, s.problem);
  hps::mpc::MpcController controller(s.model, s.problem, s.mpc);
  controller.reset(s.nominal_theta, terminal);
  const hps::mpc::MpcStepStats stats = controller.solve(0, 0.0, s.problem.initial_state);
  if (!stats.converged) throw std::runtime_error("the first MPC step did not converge: " + std::string(stats.message));

  auto p = std::make_shared<NlpPoint>();
  p->nlp = std::make_unique<LglTranscription>(s.model, s.problem);
  p->nlp->set_parameters(s.nominal_theta, terminal);
  p->nlp->set_initial_state(s.problem.initial_state);
  p->z[0].resize(p->nlp->variable_count());
  p->nlp->pack(controller.predicted_states(), controller.predicted_inputs(), p->z[0]);
  p->z[1] = p->z[0].array() + 1e-6;
  p->gradient.resize(p->nlp->variable_count());
  p->defects.resize(p->nlp->defect_count());
  p->jacobian.resize(p->nlp->defect_count(), p->nlp->variable_count());
  return p;
}

void set_size_counters(benchmark::State& state, const LglTranscription& nlp) {
  state.counters["nodes"] = nlp.nodes();
  state.counters["variables"] = nlp.variable_count();
  state.counters["defect_rows"] = nlp.defect_count();
}

void cost_gradient(benchmark::State& state, NlpPoint& p) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.nlp->cost(p.new_point(), &p.gradient));
    benchmark::ClobberMemory();
  }
  set_size_counters(state, *p.nlp);
}

// The same point every call: the node cache hits, so this is the cost's own
// arithmetic without the model.
void cost_gradient_cached(benchmark::State& state, NlpPoint& p) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.nlp->cost(p.z[0], &p.gradient));
    benchmark::ClobberMemory();
  }
  set_size_counters(state, *p.nlp);
}

void defects(benchmark::State& state, NlpPoint& p) {
  for (auto _ : state) {
    p.nlp->defects(p.new_point(), p.defects, nullptr);
    benchmark::DoNotOptimize(p.defects.data());
    benchmark::ClobberMemory();
  }
  set_size_counters(state, *p.nlp);
}

void defects_jacobian(benchmark::State& state, NlpPoint& p) {
  for (auto _ : state) {
    p.nlp->defects(p.new_point(), p.defects, &p.jacobian);
    benchmark::DoNotOptimize(p.jacobian.data());
    benchmark::ClobberMemory();
  }
  set_size_counters(state, *p.nlp);
}

// The terminal row reads X_{N-1} from z directly (no node cache involved).
void terminal_gradient(benchmark::State& state, NlpPoint& p) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.nlp->terminal_constraint(p.new_point(), &p.gradient));
    benchmark::ClobberMemory();
  }
  set_size_counters(state, *p.nlp);
}

// What one SLSQP iterate costs in NLP evaluations: cost and gradient, defects
// and Jacobian, terminal row and gradient, all at one new point (the node
// cache is filled by the first and reused by the second).
void all_at_new_point(benchmark::State& state, NlpPoint& p) {
  for (auto _ : state) {
    const Eigen::VectorXd& z = p.new_point();
    benchmark::DoNotOptimize(p.nlp->cost(z, &p.gradient));
    p.nlp->defects(z, p.defects, &p.jacobian);
    benchmark::DoNotOptimize(p.nlp->terminal_constraint(z, &p.gradient));
    benchmark::ClobberMemory();
  }
  set_size_counters(state, *p.nlp);
}

void register_benchmarks() {
  using Function = void (*)(benchmark::State&, NlpPoint&);
  const struct {
    const char* name;
    Function function;
  } functions[] = {{"cost_gradient", cost_gradient},       {"cost_gradient_cached", cost_gradient_cached},
                   {"defects", defects},                   {"defects_jacobian", defects_jacobian},
                   {"terminal_gradient", terminal_gradient}, {"all_at_new_point", all_at_new_point}};
  for (const auto& file : hps::bench::kScenarioFiles) {
    const std::shared_ptr<NlpPoint> point = first_step_solution(hps::bench::load(file));
    for (const auto& f : functions) {
      const std::string name = std::string("Nlp/") + file.name + "/" + f.name;
      auto* b = benchmark::RegisterBenchmark(name.c_str(), [point, fn = f.function](benchmark::State& state) {
        fn(state, *point);
      });
      hps::bench::report_medians(b, 5)->Unit(benchmark::kNanosecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) { return hps::bench::run_main(argc, argv, register_benchmarks); }
