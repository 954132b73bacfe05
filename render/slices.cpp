#include "render/slices.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "engine/opt/ego.hpp"
#include "engine/io/error.hpp"
#include "engine/gp/expected_improvement.hpp"
#include "engine/mpc/cost.hpp"
#include "engine/io/json_io.hpp"
#include "engine/gp/latin_hypercube.hpp"
#include "engine/io/rng.hpp"
#include "render/image.hpp"

namespace egompc::render {

using namespace egompc::engine;

namespace {

constexpr Eigen::Index kSliceBatch = 1024;

// work(i0, i1) over [0, count) in contiguous runs, one per thread (`requested`, or 0 for the CPU
// count; never more than count or kMaxSliceThreads), the first on the calling thread; the first
// exception any of them threw is rethrown once all have finished.
template <class Work>
void split_among_threads(Eigen::Index count, int requested, const Work& work) {
  const Eigen::Index wanted = requested > 0 ? requested : usable_cpus();
  const Eigen::Index threads = std::clamp<Eigen::Index>(std::min(wanted, count), 1, kMaxSliceThreads);
  auto run = [&](Eigen::Index t) { work(count * t / threads, count * (t + 1) / threads); };
  if (threads == 1) return run(0);
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  for (Eigen::Index t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      try {
        run(t);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
      }
    });
  try {
    run(0);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& th : pool) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// work(c0, c1) over cells [0, cells) in runs of whole batches, one run per thread. Each cell's
// prediction depends on its own query alone (a lane of its own in the kernels, kriging.hpp) and
// its sums over the samples run in sample order within one run, so the grids are the same bits
// whatever the split. A dashboard frame's one slice is 16 batches: on 2 CPUs its predictions were
// about 45 % of the drawing thread's time (perf), and the rasterizer's threads waited for them.
template <class Work>
void predict_cells(Eigen::Index cells, int requested, const Work& work) {
  const Eigen::Index batches = (cells + kSliceBatch - 1) / kSliceBatch;
  split_among_threads(batches, requested, [&](Eigen::Index b0, Eigen::Index b1) {
    work(std::min(cells, b0 * kSliceBatch), std::min(cells, b1 * kSliceBatch));
  });
}

// compute_slice, with the step's Kriging model given (built once for the slices of a matrix)
// or, when null, rebuilt here from the trace.
SliceGrids compute_slice_with(const Trace& trace, const SliceSpec& spec, const KrigingModel* prebuilt) {
  const int nsteps = static_cast<int>(trace.steps.size());
  if (spec.step < 0 || spec.step >= nsteps)
    throw InputError("step", "must be in [0, " + std::to_string(nsteps - 1) + "], got " + std::to_string(spec.step));
  if (spec.resolution < 2) throw InputError("resolution", "must be >= 2, got " + std::to_string(spec.resolution));
  require_in_range(spec.threads, 0, kMaxSliceThreads, "threads");
  const Scene& scene = trace.scene;
  const TraceStep& st = trace.steps[static_cast<std::size_t>(spec.step)];
  const Box box = scene.decision_box();
  const int d = box.dim();
  SliceGrids g;
  g.step = spec.step;
  g.solver = st.solve.solver;
  g.u_best = st.u_h;
  g.dim_x = spec.dim_x;
  const bool one = d == 1 || spec.one_dim;
  // A 1-D slice is a line of points (the matrix's diagonal takes 4 x the cells per axis).
  const int max_resolution = one ? 8 * kMaxSliceResolution : kMaxSliceResolution;
  if (spec.resolution > max_resolution)
    throw InputError("resolution", "must be at most " + std::to_string(max_resolution) + " cells per axis, got " +
                                       std::to_string(spec.resolution));
  g.dim_y = one ? -1 : spec.dim_y;
  if (g.dim_x < 0 || g.dim_x >= d) throw InputError("dim_x", "must be in [0, " + std::to_string(d - 1) + "], got " + std::to_string(g.dim_x));
  if (!one && (g.dim_y < 0 || g.dim_y >= d || g.dim_y == g.dim_x))
    throw InputError("dim_y", "must be in [0, " + std::to_string(d - 1) + "] and differ from dim_x, got " + std::to_string(g.dim_y));

  const int n = spec.resolution;
  auto extent = [&](int c) {
    return spec.zoom ? slice_extent(trace, spec.step, c) : std::make_pair(box.lo[c], box.hi[c]);
  };
  g.zoomed = spec.zoom;
  const auto [x0, x1] = extent(g.dim_x);
  g.xs = Eigen::VectorXd::LinSpaced(n, x0, x1);
  if (one) {
    g.ys = Eigen::VectorXd::Zero(1);
  } else {
    const auto [y0, y1] = extent(g.dim_y);
    g.ys = Eigen::VectorXd::LinSpaced(n, y0, y1);
  }
  const int ny = static_cast<int>(g.ys.size());
  require_in_range(spec.partial_samples, 0, kMaxPartialSamples, "partial_samples");
  // The other coordinates: u_h*, or for partial dependence (when there are others) S points of a
  // Latin hypercube over the box, seeded by the step so that the same frame always gets the same
  // samples.
  const bool partial = spec.partial_samples > 0 && d > (one ? 1 : 2);
  g.partial_samples = partial ? spec.partial_samples : 0;
  Eigen::MatrixXd others = st.u_h.transpose();
  if (partial) {
    Rng rng(0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(spec.step));
    others = latin_hypercube(spec.partial_samples, box, rng);
    g.partial_points = others;
  }
  const Eigen::Index cells = static_cast<Eigen::Index>(n) * ny, samples = others.rows();
  // The query points of sample s for cells [c0, c1), row-major over (y, x); one sample at a
  // time, so partial dependence needs no more memory than a slice.
  Eigen::MatrixXd Q(cells, d);
  auto fill_queries = [&](Eigen::Index s, Eigen::Index c0, Eigen::Index c1) {
    for (Eigen::Index i = c0; i < c1; ++i) {
      Q.row(i) = others.row(s);
      Q(i, g.dim_x) = g.xs[i % n];
      if (!one) Q(i, g.dim_y) = g.ys[i / n];
    }
  };
  auto to_grid = [&](const Eigen::VectorXd& v) {
    Eigen::MatrixXd m(ny, n);
    for (int r = 0; r < ny; ++r) m.row(r) = v.segment(r * n, n).transpose();
    return m;
  };
  const double inv_samples = 1.0 / static_cast<double>(samples);

  const auto& its = st.solve.iterations;
  g.iterations = static_cast<int>(its.size());
  if (!its.empty()) {
    const int k = spec.iteration < 0 ? g.iterations - 1 : spec.iteration;
    if (k >= g.iterations)
      throw InputError("--iteration", "step " + std::to_string(spec.step) + " has EGO iterations 0.." +
                                          std::to_string(g.iterations - 1) + ", got " + std::to_string(k));
    g.iteration = k;
    const EgoIteration& it = its[static_cast<std::size_t>(k)];
    std::optional<KrigingModel> own;
    const KrigingModel& model = prebuilt ? *prebuilt : own.emplace(ego_model_at(st.solve, k, box, scene.solver.ego.kriging));
    // Sums over the samples; log EI as the log of the mean of EI, accumulated without underflow
    // (a running log-sum-exp). In batches of 1024 points, so that the n x batch intermediates
    // stay in cache, the batches shared out among threads (predict_cells).
    const double y_min = model.y.minCoeff();
    Eigen::VectorXd sum_mean = Eigen::VectorXd::Zero(cells), sum_sd = sum_mean, sum_ei = sum_mean,
                    log_sum_ei = Eigen::VectorXd::Constant(cells, -std::numeric_limits<double>::infinity());
    predict_cells(cells, spec.threads, [&](Eigen::Index c0, Eigen::Index c1) {
      Eigen::VectorXd bm, bv;
      PredictWorkspace ws;
      for (Eigen::Index s = 0; s < samples; ++s) {
        fill_queries(s, c0, c1);
        for (Eigen::Index i0 = c0; i0 < c1; i0 += kSliceBatch) {
          const Eigen::Index m = std::min<Eigen::Index>(kSliceBatch, c1 - i0);
          predict(model, Q.middleRows(i0, m), bm, bv, ws);
          const Eigen::ArrayXd sd = bv.array().sqrt();
          const Eigen::ArrayXd ei = expected_improvement(bm.array(), sd, y_min);
          const Eigen::ArrayXd lei = log_expected_improvement(bm.array(), sd, y_min);
          sum_mean.segment(i0, m) += bm;
          sum_sd.segment(i0, m) += sd.matrix();
          sum_ei.segment(i0, m) += ei.matrix();
          for (Eigen::Index q = 0; q < m; ++q) {
            double& acc = log_sum_ei[i0 + q];
            const double x = lei[q];
            if (x == -std::numeric_limits<double>::infinity()) continue;
            acc = acc == -std::numeric_limits<double>::infinity() ? x
                  : acc > x                                     ? acc + std::log1p(std::exp(x - acc))
                                                                : x + std::log1p(std::exp(acc - x));
          }
        }
      }
    });
    g.mean = to_grid(sum_mean * inv_samples);
    g.sd = to_grid(sum_sd * inv_samples);
    g.ei = to_grid(sum_ei * inv_samples);
    g.log_ei = to_grid((log_sum_ei.array() + std::log(inv_samples)).matrix());
    g.ei_max = it.ei_max;
    g.log_ei_max = it.log_ei_max;
    g.skipped = it.skipped;
    g.has_model = true;
    g.points = st.solve.X.topRows(it.design_size);
    g.point_values = st.solve.y.head(it.design_size);
    g.origin.assign(st.solve.origin.begin(), st.solve.origin.begin() + it.design_size);
    g.x_next = it.skipped ? Eigen::VectorXd() : it.x_next;
    g.next_is_exploit = it.exploit;
    g.search_lo = it.search_lo;  // the trust region EGO searched, as it recorded it (empty: the whole box)
    g.search_hi = it.search_hi;
    g.y_min = model.y.minCoeff();
    g.jitter = model.jitter;
    g.nugget = model.nugget;
    g.length_scales = model.length_scales;
  } else {
    g.points = st.solve.X;
    g.point_values = st.solve.y;
    g.origin = st.solve.origin;
    g.y_min = st.solve.y_best;
  }
  if (spec.with_truth && trace.info.builtin) {  // a user's cost lives in their program, not in the trace
    const auto model = scene.make_model();
    StateVector x0 = st.state;
    const HorizonCost cost(*model, x0, scene.goal, scene.horizon, scene.cost, scene.zones);
    Eigen::VectorXd truth = Eigen::VectorXd::Zero(cells);
    for (Eigen::Index s = 0; s < samples; ++s) {
      fill_queries(s, 0, cells);
      for (Eigen::Index i = 0; i < cells; ++i) truth[i] += cost(Q.row(i).transpose());
    }
    g.truth = to_grid(truth * inv_samples);
  }
  return g;
}

}  // namespace

std::pair<double, double> slice_extent(const Trace& trace, int step, int c) {
  const int nsteps = static_cast<int>(trace.steps.size());
  if (step < 0 || step >= nsteps)
    throw InputError("step", "must be in [0, " + std::to_string(nsteps - 1) + "], got " + std::to_string(step));
  const Box box = trace.scene.decision_box();
  if (c < 0 || c >= box.dim())
    throw InputError("dim", "must be in [0, " + std::to_string(box.dim() - 1) + "], got " + std::to_string(c));
  const TraceStep& st = trace.steps[static_cast<std::size_t>(step)];
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  };
  if (c < st.solve.X.cols())
    for (Eigen::Index i = 0; i < st.solve.X.rows(); ++i) take(st.solve.X(i, c));
  if (c < st.u_h.size()) take(st.u_h[c]);
  for (const EgoIteration& it : st.solve.iterations) {
    if (!it.skipped && c < it.x_next.size()) take(it.x_next[c]);
    if (c < it.search_lo.size() && c < it.search_hi.size()) take(it.search_lo[c]), take(it.search_hi[c]);
  }
  const double width = box.hi[c] - box.lo[c];
  if (!(lo <= hi)) return {box.lo[c], box.hi[c]};  // nothing to zoom to
  const double pad = std::max(0.1 * (hi - lo), 0.02 * width);
  return {std::max(box.lo[c], lo - pad), std::min(box.hi[c], hi + pad)};
}

SliceGrids compute_slice(const Trace& trace, const SliceSpec& spec) { return compute_slice_with(trace, spec, nullptr); }

SliceMatrix compute_slice_matrix(const Trace& trace, int step, int iteration, int resolution, bool with_truth,
                                 int partial_samples, int threads, bool zoom) {
  require_in_range(threads, 0, kMaxSliceThreads, "threads");
  SliceMatrix m;
  m.d = trace.scene.decision_dim();
  SliceSpec spec;
  spec.partial_samples = partial_samples;
  spec.step = step;
  spec.iteration = iteration;
  spec.with_truth = with_truth;
  spec.threads = 1;  // the threads share out whole slices
  spec.zoom = zoom;
  std::vector<SliceSpec> specs;
  spec.one_dim = true;
  spec.resolution = 4 * resolution;
  for (int i = 0; i < m.d; ++i) {
    spec.dim_x = i;
    specs.push_back(spec);
  }
  spec.one_dim = false;
  spec.resolution = resolution;
  for (int i = 1; i < m.d; ++i)
    for (int j = 0; j < i; ++j) {
      spec.dim_x = j;
      spec.dim_y = i;
      specs.push_back(spec);
    }
  // Each slice from its own spec alone (its true cost from a model and a cost of its own), into
  // its own place: the same matrix whatever the threads. At d = 7 a matrix is 28 slices of up to
  // 1024 cells, one batch each, so the threads share out slices rather than batches.
  // The step's model, built once for all of them (read only, so shared by the threads); a step
  // or iteration out of range is left to compute_slice to report.
  std::optional<KrigingModel> model;
  if (step >= 0 && step < static_cast<int>(trace.steps.size())) {
    const SolveResult& solve = trace.steps[static_cast<std::size_t>(step)].solve;
    const int iterations = static_cast<int>(solve.iterations.size());
    const int k = iteration < 0 ? iterations - 1 : iteration;
    if (k >= 0 && k < iterations) model.emplace(ego_model_at(solve, k, trace.scene.decision_box(), trace.scene.solver.ego.kriging));
  }
  const KrigingModel* shared = model ? &*model : nullptr;
  std::vector<SliceGrids> all(specs.size());
  split_among_threads(static_cast<Eigen::Index>(specs.size()), threads, [&](Eigen::Index i0, Eigen::Index i1) {
    for (auto i = static_cast<std::size_t>(i0); i < static_cast<std::size_t>(i1); ++i)
      all[i] = compute_slice_with(trace, specs[i], shared);
  });
  m.diagonal.assign(std::make_move_iterator(all.begin()), std::make_move_iterator(all.begin() + m.d));
  m.pairs.assign(std::make_move_iterator(all.begin() + m.d), std::make_move_iterator(all.end()));
  return m;
}

std::string slice_csv(const SliceGrids& g) {
  std::ostringstream c;
  const bool two = g.dim_y >= 0;
  c << "u" << g.dim_x;
  if (two) c << ",u" << g.dim_y;
  c << ",mean,sd,truth,ei\n";
  auto cell = [](const Eigen::MatrixXd& m, Eigen::Index r, Eigen::Index k) {
    return m.size() ? format_number(m(r, k)) : std::string();
  };
  for (Eigen::Index r = 0; r < g.ys.size(); ++r)
    for (Eigen::Index k = 0; k < g.xs.size(); ++k) {
      c << format_number(g.xs[k]);
      if (two) c << "," << format_number(g.ys[r]);
      c << "," << cell(g.mean, r, k) << "," << cell(g.sd, r, k) << "," << cell(g.truth, r, k) << "," << cell(g.ei, r, k)
        << "\n";
    }
  return c.str();
}

}  // namespace egompc::render
