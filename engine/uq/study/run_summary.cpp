#include "hps/uq/study/run_summary.hpp"

#include "hps/formatted.hpp"

namespace hps::uq {

std::string RunSummary::brief_report() const {
  std::string text =
      formatted("%s: %lld samples (%lld failed) on %d threads in %.2f s wall, %.2f s CPU (%.1f samples/s)",
                method == Method::Gpc ? "gPC" : "Monte Carlo", static_cast<long long>(samples),
                static_cast<long long>(failed_samples), threads, wall_seconds, cpu_seconds, samples_per_second());
  if (parts > 1) {
    text += formatted("\n  resumed: this part %.2f s wall, %.2f s CPU; all %d parts %.2f s wall, %.2f s CPU",
                      wall_seconds, cpu_seconds, parts, all_parts_wall_seconds, all_parts_cpu_seconds);
  }
  return text;
}

std::string RunSummary::full_report() const {
  std::string report = formatted(
      "%s\n"
      "  MPC solver %s: %lld solves, %.1f iterations per solve (max %d), %lld retried cold, %lld fell back to SLSQP\n"
      "  one closed loop: %.1f ms on one worker (mean)\n"
      "  terminal level headroom: a_max(theta) in [%.4g, %.4g]; a > a_max for %lld samples\n"
      "  moments %s",
      brief_report().c_str(), solver.c_str(), static_cast<long long>(solves), mean_sqp_iterations,
      max_sqp_iterations, static_cast<long long>(retries), static_cast<long long>(fallbacks), 1e3 * mean_sample_seconds, min_max_level,
      max_max_level, static_cast<long long>(samples_level_exceeds_max),
      moments_valid ? "valid" : "INVALID from the first failed instant on (failed gPC nodes)");
  report += "\n  solver noise floor (" + noise_floor_source + "):";
  for (std::size_t q = 0; q < noise_floor.size() && q < quantities.size(); ++q) {
    report += formatted(" %s %.2g", quantities[q].c_str(), noise_floor[q]);
  }
  std::string unresolved;
  for (std::size_t q = 0; q < unresolved_instants.size() && q < quantities.size(); ++q) {
    if (unresolved_instants[q] == 0) continue;
    unresolved += formatted("%s %s at %d of %d instants", unresolved.empty() ? "" : ",",
                            quantities[q].c_str(), unresolved_instants[q], instants);
  }
  if (!unresolved.empty()) {
    report += "\n  spread below the noise floor (variance there is solver noise; skewness, kurtosis, Sobol nan):" +
              unresolved;
  }
  if (kinks.used) {
    std::string cuts_text, points_text;
    for (const double c : kinks.cuts) cuts_text += (cuts_text.empty() ? "" : " ") + std::to_string(c).substr(0, 6);
    for (const int p : kinks.points_along) points_text += (points_text.empty() ? "" : "+") + std::to_string(p);
    if (kinks.per_slab_regression) {
      const bool strata = kinks.strata_for_control_variate;
      const char* what = strata ? "strata at a switch" : "split at kinks";
      report += kinks.found ? formatted("\n  %s: %s leaves/reaches its %s bound near step %.2f; %zu cuts of n.xi (%s), "
                                        "%s on %s closed loops, after %lld axial pilot runs",
                                        what, kinks.input.c_str(), kinks.bound.c_str(), kinks.switch_step,
                                        kinks.cuts.size(), cuts_text.c_str(),
                                        strata ? "a control variate in each stratum" : "a sparse regression in each slab",
                                        points_text.c_str(), static_cast<long long>(kinks.pilot_runs))
                            : formatted("\n  %s: no input bound switches in every pilot run; %s on %s closed loops "
                                        "after %lld axial pilot runs",
                                        what, strata ? "one stratum" : "one sparse regression", points_text.c_str(),
                                        static_cast<long long>(kinks.pilot_runs));
      if (kinks.found && !kinks.switch_steps.empty()) {
        std::string steps_text;
        for (const std::vector<KinkReport::StepCount>& slab : kinks.switch_steps) {
          std::string slab_text;
          for (const KinkReport::StepCount& c : slab) {
            slab_text += formatted("%s%s:%d", slab_text.empty() ? "" : " ",
                                   c.step < 0 ? "none" : std::to_string(c.step).c_str(), c.runs);
          }
          steps_text += (steps_text.empty() ? "" : " | ") + slab_text;
        }
        report += formatted("\n  switch step (step:closed loops) per %s: %s; %.1f %% of the probability mass switches "
                            "at another step than the pilot's fit predicts",
                            strata ? "stratum" : "slab", steps_text.c_str(), 100.0 * kinks.mispredicted_mass);
      }
    } else if (kinks.found) {
      report += formatted("\n  split at kinks: %s leaves/reaches its %s bound near step %.2f; %zu cuts of n.xi (%s), "
                          "%s x %d Gauss points, after %lld pilot runs",
                          kinks.input.c_str(), kinks.bound.c_str(), kinks.switch_step, kinks.cuts.size(),
                          cuts_text.c_str(), points_text.c_str(), kinks.points_across,
                          static_cast<long long>(kinks.pilot_runs));
    } else {
      report += formatted("\n  split at kinks: no input bound switches in every pilot run; a plain %s x %d Gauss grid "
                          "after %lld pilot runs",
                          points_text.c_str(), kinks.points_across, static_cast<long long>(kinks.pilot_runs));
    }
  }
  if (!refinement_stop.empty() && !refinement.empty()) {
    const RefinementStep& last = refinement.back();
    report += formatted("\n  adaptive sparse grid: stopped by %s after %zu steps, %lld closed loops; estimated error "
                        "%.2g of the largest std (mean), %.2g of the largest variance (variance); tolerance %.2g",
                        refinement_stop == "tolerance" ? "the tolerance (met)"
                        : refinement_stop == "budget"  ? "the run budget (tolerance NOT met)"
                        : (refinement_stop + " (tolerance NOT met)").c_str(),
                        refinement.size(), static_cast<long long>(last.runs), last.mean_estimate, last.variance_estimate,
                        tolerance);
  }
  if (!algorithm.empty()) {
    report += (method == Method::Gpc ? "\n  gPC algorithm: " : "\n  Monte Carlo design: ") + algorithm;
    if (!algorithm_reason.empty()) report += " (chosen: " + algorithm_reason + ")";
  }
  for (const SparseFit& f : sparse_fits) {
    report += formatted("\n  sparse expansion of %s: %d terms of degree <= %d on %d principal components, "
                        "leave-one-out error %.2g",
                        f.quantity.c_str(), f.terms, f.degree, f.components, f.loo_error);
  }
  if (mean_variance_reduction > 0.0) {
    report += formatted("\n  control variate: the estimators' variance %.1fx (mean) and %.1fx (variance) smaller than "
                        "plain Monte Carlo's %s (median over instants)",
                        mean_variance_reduction, variance_variance_reduction,
                        kinks.strata_for_control_variate ? "with as many closed loops" : "on the same samples");
  }
  if (sobol_rows > 0) {
    report += formatted("\n  Sobol indices by Monte Carlo: %lld of %lld rows of the pick-freeze design (%lld closed loops), "
                        "%.0f %% bootstrap intervals from %d resamples in sobol.csv",
                        static_cast<long long>(sobol_rows_used), static_cast<long long>(sobol_rows),
                        static_cast<long long>(samples), 100.0 * sobol_confidence, sobol_bootstrap);
  }
  return report;
}

}  // namespace hps::uq
