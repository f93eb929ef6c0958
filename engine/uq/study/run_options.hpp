#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <string>
#include <utility>
#include <vector>

#include "hps/uq/study/run_observer.hpp"

namespace hps::uq {

enum class Method { Gpc, MonteCarlo };
enum class GridKind { Tensor, Smolyak };
enum class BasisKind { TotalDegree, Tensor, Hyperbolic };
enum class RuleKind { Gauss, Leja };
enum class PilotKind { Corners, Gauss };
enum class Sampling { Random, LatinHypercube, Sobol };

// How a gPC study chooses its closed loops and builds its expansion. It is
// chosen once, where the options are read (a scenario's study.gpc.algorithm;
// on the command line --tolerance, --kinks, --regression, or --max-runs
// alone), and run() dispatches on it once.
enum class GpcAlgorithm {
  Grid,        // a fixed tensor or Smolyak grid (Gauss or Leja rules)
  Adaptive,    // the dimension-adaptive sparse grid on Leja points, to a tolerance
  KinkSplit,   // the germ split where an input bound switches (engine/uq/methods/kink_gpc.hpp)
  Regression,  // sparse regression on max_runs closed loops at a design (engine/uq/methods/regression_gpc.hpp)
  Automatic,   // one of the above, chosen by the dimension within max_runs closed loops
};

// Collocation gPC: a quadrature grid of the germs, and the expansion basis.
struct GpcOptions {
  GpcAlgorithm algorithm = GpcAlgorithm::Grid;
  GridKind grid = GridKind::Tensor;
  std::vector<int> points{6};  // tensor: points per germ (one value: the same for all)
  int level = 5;               // Smolyak level k (exact to total degree 2k + 1)
  int order = 5;               // expansion degree p
  BasisKind basis = BasisKind::TotalDegree;
  double q = 1.0;              // hyperbolic-cross exponent, 0 < q ≤ 1
  // The 1-D rules of the grid: Gauss (most exact per node, not nested) or
  // weighted Leja sequences (nested: a finer grid keeps every closed loop of
  // a coarser one; engine/chaos/leja.hpp). With Leja the tensor grid is the
  // box of `points` Leja points per germ, the Smolyak grid of level L the
  // total-degree-L set of them; the expansion is their interpolant (order
  // and basis are not used) and the error estimate the difference to the
  // grid one level lower (engine/uq/methods/adaptive_gpc.hpp).
  RuleKind rule = RuleKind::Gauss;
  // Adaptive: refine the dimension-adaptive sparse grid on Leja points
  // (engine/uq/methods/adaptive_gpc.hpp) until every quantity's estimated mean error
  // is below tolerance × its largest std over time and its variance error
  // below tolerance × its largest variance, or max_runs closed loops are
  // spent (grid/points/level/order are not used).
  double tolerance = 0.0;
  // Adaptive: the budget; Regression: the closed loops run; Automatic: the
  // budget of whichever algorithm is chosen.
  std::int64_t max_runs = 200;
  // Regression: the design of the closed loops (its seed is McOptions::seed)
  // and the largest total degree of the candidate basis, a hyperbolic cross
  // of exponent q (the expansion's terms are chosen from it by the corrected
  // leave-one-out error; engine/chaos/sparse_expansion.hpp).
  Sampling design = Sampling::LatinHypercube;
  int max_degree = 6;
  // KinkSplit: split the germ where the closed
  // loop has kinks (engine/uq/methods/kink_gpc.hpp; normal germs only): a pilot
  // (the 2^d corners ξ_i = ±√2, or the Gauss–Hermite tensor grid of
  // pilot_points per parameter; engine/uq/methods/kink_gpc.hpp) finds the input bound whose
  // switch step depends on θ, then a multi-element grid cut at every step
  // the switch passes within |n·ξ| < kink_reach, with points_along Gauss
  // points over the slabs and points_across in each other direction. `order`
  // is that of the expansion projected on it (surrogate, Sobol indices).
  PilotKind pilot = PilotKind::Corners;
  int pilot_points = 3;  // with PilotKind::Gauss
  int points_along = 14;
  int points_across = 3;
  double kink_reach = 3.0;
};

// Monte Carlo: draw i of θ comes from a generator seeded by (seed, i), so
// every sample is reproducible on its own and independent of thread count.
struct McOptions {
  std::int64_t samples = 1000;
  std::uint64_t seed = 1;
  Sampling sampling = Sampling::Random;
  // Use a sparse polynomial chaos of the samples, cross-fitted, as a control
  // variate: unbiased means and variances with smaller standard errors
  // (engine/chaos/control_variate.hpp). Keeps every sample's trajectory in
  // memory while the study runs.
  bool control_variate = false;
  // The control variate's samples stratified at the switch of an input
  // bound (engine/uq/methods/stratified_control_variate.hpp): set by
  // resolve_algorithm with three or more parameters when the samples afford
  // the axial pilot and a slab, not read from files.
  bool stratified = false;
  // Sobol indices by Monte Carlo, assuming nothing of the closed loop
  // (engine/chaos/pick_freeze_sobol.hpp): `samples` rows of the pick-freeze
  // design, samples × (d + 2) closed loops; the moments from the
  // 2 × samples independent ones; every index with a bootstrap interval of
  // this confidence from this many resamples. Random sampling only.
  bool sobol = false;
  int sobol_bootstrap = 200;
  double sobol_confidence = 0.95;
};

// Which share of a study's blocks this process runs (`hps run --shard i/K`):
// shard `index` of `count` runs blocks [B·index/K, B·(index+1)/K).
struct ShardOptions {
  int index = 0;
  int count = 1;
};

// Checkpoints: the reduced state written to `path` at most every `seconds`
// (0: after every block), atomically; with `resume`, a study whose
// checkpoint exists continues from it. An empty path writes none.
struct CheckpointOptions {
  std::string path;
  double seconds = 5.0;
  bool resume = false;
};

// The split at kinks with this many parameters or more runs an axial pilot
// and a sparse regression per slab (engine/uq/methods/kink_regression.hpp),
// at least kMinimumSlabRuns closed loops in each; with fewer, the Gauss
// element grid (engine/uq/methods/kink_gpc.hpp).
inline constexpr int kKinkRegressionDimension = 3;
inline constexpr int kMinimumSlabRuns = 20;

// The closed loops the axial pilot (2d + 1 runs) and one slab need: below
// this budget no split at kinks or stratified control variate is possible.
constexpr int minimum_slab_split_runs(int dimension) { return 2 * dimension + 1 + kMinimumSlabRuns; }

// One uncertainty study: options in (Ceres style), a RunSummary out.
struct RunOptions {
  Method method = Method::Gpc;
  GpcOptions gpc;
  McOptions mc;
  int threads = 0;            // 0: all cores
  int max_in_flight = 0;      // samples in flight at once; 0: 4 × threads
  bool keep_samples = false;  // keep every sample's trajectory in the Result (--dump-samples)
  // The first this many samples are solved again by a much tighter reference
  // solver to measure the closed loops' accuracy (engine/uq/study/noise_floor.hpp);
  // 0: assume the configured solver's typical accuracy instead.
  int noise_probes = 3;
  // Told of every reduced sample and of the end (progress reports); not
  // owned, must outlive the run; may be null.
  RunObserver* observer = nullptr;
  // Samples are reduced in blocks of this many consecutive indices, merged
  // in a fixed tree (engine/uq/reduce/block_tree.hpp). It changes the last bits of
  // the Monte Carlo moments, so it is part of the study, never derived from
  // the thread count.
  std::int64_t block_samples = 16;
  ShardOptions shard;
  CheckpointOptions checkpoint;
  // Entries the caller adds to the study's identity (study_state.hpp), which
  // a resume and a merge check: the program adds the scenario's settings.
  std::vector<std::pair<std::string, std::string>> identity;
};

// Whether the study runs in blocks of fixed samples (Monte Carlo, a Gauss
// grid), which can be checkpointed, sharded and spread over MPI ranks; the
// other gPC algorithms choose their points as they go, in one process.
bool runs_in_blocks(const RunOptions& options);
// Whether its blocks may be shared among processes (MPI ranks): blocked,
// and not a control variate, whose fit needs every sample in one process.
bool spreads_over_processes(const RunOptions& options);
// For messages about a study that does not run in blocks: what it is and
// the option that asks for it, e.g. "gPC split at kinks (--kinks)".
std::string one_process_study(const RunOptions& options);
// The algorithm an Automatic gPC study runs for `dimension` uncertain
// parameters, with the options it needs (grid points, order), and whether a
// Monte Carlo control variate is stratified (McOptions::stratified); any
// other options come back unchanged. `why` gets one sentence for the report.
RunOptions resolve_algorithm(const RunOptions& options, int dimension, std::string* why = nullptr);
// The threads a study runs on: options.threads, or all cores for 0.
int thread_count(const RunOptions& options);

// The names used in scenario files and on the command line, both ways.
const char* method_name(Method method);
const char* grid_name(GridKind grid);
const char* basis_name(BasisKind basis);
const char* rule_name(RuleKind rule);
const char* pilot_name(PilotKind pilot);
const char* sampling_name(Sampling sampling);
const char* algorithm_name(GpcAlgorithm algorithm);
std::optional<Method> parse_method(std::string_view name);      // "gpc", "mc"
std::optional<GridKind> parse_grid(std::string_view name);      // "tensor", "smolyak"
std::optional<BasisKind> parse_basis(std::string_view name);    // "total", "tensor", "hyperbolic"
std::optional<RuleKind> parse_rule(std::string_view name);      // "gauss", "leja"
std::optional<PilotKind> parse_pilot(std::string_view name);    // "corners", "gauss"
std::optional<Sampling> parse_sampling(std::string_view name);  // "random", "lhs", "sobol"
// "grid", "adaptive", "kinks", "regression", "auto"
std::optional<GpcAlgorithm> parse_algorithm(std::string_view name);

}  // namespace hps::uq
