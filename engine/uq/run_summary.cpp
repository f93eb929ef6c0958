#include "engine/uq/run_summary.hpp"

#include <cstdio>

namespace hps::uq {

std::string RunSummary::brief_report() const {
  char line[320];
  std::snprintf(line, sizeof line, "%s: %lld samples (%lld failed) on %d threads in %.2f s wall, %.2f s CPU (%.1f samples/s)",
                method == Method::Gpc ? "gPC" : "Monte Carlo", static_cast<long long>(samples),
                static_cast<long long>(failed_samples), threads, wall_seconds, cpu_seconds, samples_per_second());
  return line;
}

std::string RunSummary::full_report() const {
  char text[1024];
  std::snprintf(text, sizeof text,
                "%s\n"
                "  MPC solver %s: %lld solves, %.1f iterations per solve (max %d), %lld retried cold, %lld fell back to SLSQP\n"
                "  one closed loop: %.1f ms on one worker (mean)\n"
                "  terminal level headroom: a_max(theta) in [%.4g, %.4g]; a > a_max for %lld samples\n"
                "  moments %s",
                brief_report().c_str(), solver.c_str(), static_cast<long long>(solves), mean_sqp_iterations,
                max_sqp_iterations, static_cast<long long>(retries), static_cast<long long>(fallbacks), 1e3 * mean_sample_seconds, min_max_level,
                max_max_level, static_cast<long long>(samples_level_exceeds_max),
                moments_valid ? "valid" : "INVALID from the first failed instant on (failed gPC nodes)");
  return text;
}

}  // namespace hps::uq
