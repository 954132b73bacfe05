// The data behind the cost-surface views: at step k and EGO iteration i, the Kriging mean, its
// standard deviation, the true cost and EI on a grid over two coordinates of u_h (the others
// held at the step's u_h*), or over u itself when m*h = 1. Computed with the engine's batched
// prediction from the model rebuilt out of the trace; no GL here, so tests and CSV export use
// it directly.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "engine/mpc/trace.hpp"

namespace egompc::render {

// The most cells per axis of a 2-D slice (512 x 512 predictions; a 1-D slice may have 8 x as many).
constexpr int kMaxSliceResolution = 512;

struct SliceSpec {
  int step = 0;
  int iteration = -1;    // index into the step's EGO iterations; -1: the last one
  int dim_x = 0, dim_y = 1;
  int resolution = 128;  // cells per axis, >= 2
  bool with_truth = true;  // the true cost, for traces of built-in problems (a user's cost is not in the trace)
  bool one_dim = false;    // a 1-D slice along dim_x (the others at u_h*), whatever d: the slice matrix's diagonal
  // Partial dependence instead of a slice: each cell averages its layers over this many points
  // of the other coordinates, a Latin hypercube over the decision box with a fixed seed (so the
  // same step gives the same grids), as scikit-optimize's plot_objective does. 0: the exact slice
  // through u_h*, which is also what a slice gets that leaves no other coordinate (d = 2, or a
  // 1-D slice of d = 1). At most kMaxPartialSamples.
  int partial_samples = 0;
  // Threads for the predictions, each a run of the grid's batches of 1024 cells: 0, one per CPU
  // this process may use (usable_cpus(), image.hpp; at most as many as there are batches and
  // kMaxSliceThreads). Any count gives the same grids.
  int threads = 0;
  // The slice's extent: false, the whole decision box; true, zoomed to the step's samples,
  // slice_extent() below. For steps whose design spans the box (paper mode's Latin
  // hypercube) the two are nearly the same; for a warm-started design round the last plan
  // (`warm_design_region`) or a trust region the zoom shows the surface where it was searched.
  bool zoom = false;
};
constexpr int kMaxPartialSamples = 1024;
constexpr int kMaxSliceThreads = 8;

struct SliceGrids {
  int step = 0, iteration = -1, iterations = 0;  // iteration used, and how many the step had
  int dim_x = 0, dim_y = -1;      // dim_y < 0: a 1-D slice (m*h = 1)
  int partial_samples = 0;        // > 0: partial dependence over that many samples (SliceSpec)
  bool zoomed = false;            // xs and ys span slice_extent(), not the whole box (SliceSpec::zoom)
  Eigen::MatrixXd partial_points; // those samples (rows, all d coordinates; the sliced ones replaced per cell)
  bool has_model = false;         // false: the step's solver built no Kriging model
  std::string solver;
  Eigen::VectorXd xs, ys;         // grid coordinates (ys has one entry, 0, for 1-D)
  Eigen::MatrixXd mean, sd, truth, ei;  // rows: ys, columns: xs; empty when unavailable
  Eigen::MatrixXd log_ei;         // natural log of EI, without underflow (-inf only where EI is exactly 0)
  double ei_max = 0.0, log_ei_max = 0.0;  // EI at the point this iteration chose, as the search found it
  bool skipped = false;           // that point duplicated a design point and was not evaluated
  Eigen::MatrixXd points;         // the design points the model knew (rows, all d coordinates)
  std::vector<int> origin;        // their origins (0 initial, k EI iteration k, -1 warm start)
  Eigen::VectorXd point_values;
  Eigen::VectorXd u_best;         // the step's u_h*
  Eigen::VectorXd x_next;         // the point this iteration's criterion picked (empty if none)
  bool next_is_exploit = false;
  Eigen::VectorXd search_lo, search_hi;  // where this iteration's criterion was searched, if not
                                         // the whole box (EgoOptions::trust_region > 0); else empty
  double y_min = 0.0;             // best value known to the model
  double jitter = 0.0, nugget = 0.0;
  Eigen::VectorXd length_scales;
};

// The zoomed extent of coordinate c at a step: from the least to the largest value of c over
// the points the step's solver evaluated, u_h*, the points its EGO iterations chose and the
// regions they searched, widened by a tenth of that width each side (at least 2 % of the box's
// width), within the box. One extent for the whole step, so that its iterations' frames
// (render --iterations, the window's iteration scrubber) keep their axes. Throws
// engine::InputError for a step or coordinate out of range.
std::pair<double, double> slice_extent(const engine::Trace&, int step, int c);

// Throws engine::InputError for a step, iteration or dimension out of range.
SliceGrids compute_slice(const engine::Trace& trace, const SliceSpec& spec);
// Every pair (i, j), i > j, of u_h's coordinates as 2-D slices (x = j, y = i), and every
// coordinate as a 1-D slice, all through the step's u_h*: the slice matrix (a lower triangle,
// like scikit-optimize's plot_objective, but exact slices of the step's model).
struct SliceMatrix {
  int d = 0;
  std::vector<SliceGrids> diagonal;  // d 1-D slices, coordinate i at i
  std::vector<SliceGrids> pairs;     // (1, 0), (2, 0), (2, 1), (3, 0), ...: pair (i, j) at i (i - 1) / 2 + j
  const SliceGrids& pair(int i, int j) const { return pairs[static_cast<std::size_t>(i * (i - 1) / 2 + j)]; }
};
// resolution: cells per axis of each 2-D slice (the 1-D ones get 4 times as many points);
// partial_samples and threads as in SliceSpec (0: exact slices; one thread per CPU), the
// threads here sharing out the slices, each computed on one.
// zoom: every slice over slice_extent() (SliceSpec::zoom).
SliceMatrix compute_slice_matrix(const engine::Trace&, int step, int iteration, int resolution, bool with_truth,
                                 int partial_samples = 0, int threads = 0, bool zoom = false);

// CSV: x, y (absent in 1-D), mean, sd, truth, ei, one row per cell.
std::string slice_csv(const SliceGrids& g);

}  // namespace egompc::render
