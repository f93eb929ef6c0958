#include "hps/mpc/mpc_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace hps::mpc {

int MpcSummary::failures() const {
  return static_cast<int>(std::count_if(steps.begin(), steps.end(), [](const auto& s) { return !s.converged; }));
}
int MpcSummary::retries() const {
  return static_cast<int>(std::count_if(steps.begin(), steps.end(), [](const auto& s) { return s.retried; }));
}
int MpcSummary::fallbacks() const {
  return static_cast<int>(std::count_if(steps.begin(), steps.end(), [](const auto& s) { return s.fell_back; }));
}
long MpcSummary::total_qp_iterations() const {
  return std::accumulate(steps.begin(), steps.end(), 0L, [](long a, const auto& s) { return a + s.qp_iterations; });
}
int MpcSummary::total_iterations() const {
  return std::accumulate(steps.begin(), steps.end(), 0, [](int a, const auto& s) { return a + s.iterations; });
}
int MpcSummary::max_iterations() const {
  int m = 0;
  for (const auto& s : steps) m = std::max(m, s.iterations);
  return m;
}
double MpcSummary::mean_iterations() const {
  return steps.empty() ? 0.0 : static_cast<double>(total_iterations()) / solves();
}
double MpcSummary::total_seconds() const {
  return std::accumulate(steps.begin(), steps.end(), 0.0, [](double a, const auto& s) { return a + s.seconds; });
}
double MpcSummary::max_violation() const {
  double m = 0.0;
  for (const auto& s : steps) m = std::max(m, s.violation);
  return m;
}

std::string MpcSummary::brief_report() const {
  char line[256];
  // QP iterations and fallbacks only exist for the SQP backend.
  char sqp[96] = "";
  if (total_qp_iterations() > 0 || fallbacks() > 0) {
    std::snprintf(sqp, sizeof sqp, " (%.1f QP iterations), %d fell back to SLSQP",
                  steps.empty() ? 0.0 : static_cast<double>(total_qp_iterations()) / solves(), fallbacks());
  }
  std::snprintf(line, sizeof line,
                "%d MPC solves, %.1f iterations per solve (max %d)%s, %d retried, %d failed, max violation %.1e, "
                "%.3f s solving",
                solves(), mean_iterations(), max_iterations(), sqp, retries(), failures(), max_violation(),
                total_seconds());
  return line;
}

std::string MpcSummary::full_report() const {
  std::string out = brief_report() + "\n";
  out += " step        time  ok  warm retry  iter  qp-it  fb   violation          cost    time[ms]  message\n";
  char line[256];
  for (const auto& s : steps) {
    std::snprintf(line, sizeof line, "%5d %11.5g  %2s  %4s %5s %5d %6d %3s %11.2e %13.6g %11.3f  %s\n", s.step,
                  s.time, s.converged ? "y" : "n", s.warm_started ? "y" : "n", s.retried ? "y" : "n", s.iterations,
                  s.qp_iterations, s.fell_back ? "y" : "n", s.violation, s.cost, 1e3 * s.seconds, s.message);
    out += line;
  }
  return out;
}

}  // namespace hps::mpc
