#pragma once

// The closed loops of a study split at the switch of an input bound, in any
// dimension (the split at kinks, kink_regression.hpp, and the stratified
// control variate, stratified_control_variate.hpp): an axial pilot in
// standard normal coordinates z, the cuts of n·z where the fitted switch
// time crosses a step, and slabs between the cuts, each with its own design
// of closed loops. Internal: includes batch_study.hpp.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hps/chaos/germ.hpp"
#include "hps/uq/methods/batch_study.hpp"
#include "hps/uq/methods/kink_detection.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// A slab lower < n·z ≤ upper of standard normal mass `mass`, with `runs`
// closed loops from column `first` of the study's runs (the pilot's first).
struct Slab {
  double lower = 0.0, upper = 0.0;
  double mass = 1.0;
  Eigen::Index runs = 0;
  Eigen::Index first = 0;
};

// A slab's design: the germ points run, and the coordinates its expansion
// is fitted in, with their germs: u ∈ [−1, 1] along n (Legendre) and ζ
// across (Hermite); or, without a switch, the germs themselves. With a
// switch, `along` holds each run's n·z.
struct SlabDesign {
  Eigen::MatrixXd xi, coordinates;
  std::vector<chaos::Germ> germs;
  Eigen::VectorXd along;
};

struct SlabRuns {
  KinkSplit split;                    // what the pilot shows
  Eigen::MatrixXd pilot_xi, pilot_values;  // the pilot's germ points and values (failed runs too)
  std::vector<Slab> slabs;            // one, of mass 1, when the pilot shows no switch
  std::vector<SlabDesign> designs;
  Eigen::MatrixXd xi, values;         // every slab's runs, slab after slab
};

// Runs the pilot, then `runs` − (2·dim + 1) closed loops in the slabs (at
// least kMinimumSlabRuns each: cuts furthest out are dropped until that
// fits; the rest in proportion to √mass), each slab's design a plan of
// options.gpc.design in (u, ζ) seeded by options.mc.seed and the slab's
// place. No switch: one slab, the plain design of regression_gpc.hpp in the
// germs. The study keeps every run, the pilot's first.
SlabRuns run_slabs(const Scenario& scenario, const RunOptions& options, BatchStudy& study, std::int64_t runs);

// Slab k's closed loops that succeeded (not failed, every value finite):
// their coordinates in the slab's design, their germ points and their
// values, one column each.
struct SlabSample {
  Eigen::MatrixXd coordinates, xi, values;
};
SlabSample slab_sample(const SlabRuns& runs, const std::vector<SampleResult>& study_runs, std::size_t k);
// Every slab's germ points and values side by side, slab after slab (the
// samples share their row counts).
struct SlabColumns {
  Eigen::MatrixXd xi, values;
};
SlabColumns side_by_side(const std::vector<SlabSample>& samples);
// A slab with fewer successful closed loops than this gives no moments.
inline constexpr int kMinimumSlabSuccesses = 10;

// The slabs' standard normal masses, in order.
std::vector<double> slab_masses(const std::vector<Slab>& slabs);

// The report of such a split: what the pilot found, the cuts, each slab's
// closed loops and the pilot's; with a switch, each slab's successful closed
// loops by the step they switch at, and the mass where that is not the step
// the pilot's fit predicts.
RunSummary::KinkReport slab_report(const Scenario& scenario, const SlabRuns& runs,
                                   const std::vector<SampleResult>& study_runs);

}  // namespace hps::uq
