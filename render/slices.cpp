#include "render/slices.hpp"

#include <sstream>

#include "engine/opt/ego.hpp"
#include "engine/io/error.hpp"
#include "engine/gp/expected_improvement.hpp"
#include "engine/mpc/cost.hpp"
#include "engine/io/json_io.hpp"

namespace egompc::render {

using namespace egompc::engine;

SliceGrids compute_slice(const Trace& trace, const SliceSpec& spec) {
  const int nsteps = static_cast<int>(trace.steps.size());
  if (spec.step < 0 || spec.step >= nsteps)
    throw InputError("--step", "must be in [0, " + std::to_string(nsteps - 1) + "], got " + std::to_string(spec.step));
  if (spec.resolution < 2) throw InputError("resolution", "must be >= 2, got " + std::to_string(spec.resolution));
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
  g.dim_y = one ? -1 : spec.dim_y;
  if (g.dim_x < 0 || g.dim_x >= d) throw InputError("dim_x", "must be in [0, " + std::to_string(d - 1) + "], got " + std::to_string(g.dim_x));
  if (!one && (g.dim_y < 0 || g.dim_y >= d || g.dim_y == g.dim_x))
    throw InputError("dim_y", "must be in [0, " + std::to_string(d - 1) + "] and differ from dim_x, got " + std::to_string(g.dim_y));

  const int n = spec.resolution;
  g.xs = Eigen::VectorXd::LinSpaced(n, box.lo[g.dim_x], box.hi[g.dim_x]);
  if (one) g.ys = Eigen::VectorXd::Zero(1);
  else g.ys = Eigen::VectorXd::LinSpaced(n, box.lo[g.dim_y], box.hi[g.dim_y]);
  const int ny = static_cast<int>(g.ys.size());
  // The query points, row-major over (y, x), other coordinates at u_h*.
  Eigen::MatrixXd Q(static_cast<Eigen::Index>(n) * ny, d);
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < n; ++c) {
      Q.row(r * n + c) = st.u_h.transpose();
      Q(r * n + c, g.dim_x) = g.xs[c];
      if (!one) Q(r * n + c, g.dim_y) = g.ys[r];
    }
  auto to_grid = [&](const Eigen::VectorXd& v) {
    Eigen::MatrixXd m(ny, n);
    for (int r = 0; r < ny; ++r) m.row(r) = v.segment(r * n, n).transpose();
    return m;
  };

  const auto& its = st.solve.iterations;
  g.iterations = static_cast<int>(its.size());
  if (!its.empty()) {
    const int k = spec.iteration < 0 ? g.iterations - 1 : spec.iteration;
    if (k >= g.iterations)
      throw InputError("--iteration", "step " + std::to_string(spec.step) + " has EGO iterations 0.." +
                                          std::to_string(g.iterations - 1) + ", got " + std::to_string(k));
    g.iteration = k;
    const EgoIteration& it = its[static_cast<std::size_t>(k)];
    const KrigingModel model = ego_model_at(st.solve, k, box, scene.solver.ego.kriging);
    // In batches of 1024 points, so that the n x batch intermediates stay in cache.
    Eigen::VectorXd mean(Q.rows()), var(Q.rows()), bm, bv;
    PredictWorkspace ws;
    for (Eigen::Index i0 = 0; i0 < Q.rows(); i0 += 1024) {
      const Eigen::Index m = std::min<Eigen::Index>(1024, Q.rows() - i0);
      predict(model, Q.middleRows(i0, m), bm, bv, ws);
      mean.segment(i0, m) = bm;
      var.segment(i0, m) = bv;
    }
    g.mean = to_grid(mean);
    g.sd = to_grid(var.array().sqrt().matrix());
    g.ei = to_grid(expected_improvement(mean.array(), var.array().sqrt(), model.y.minCoeff()).matrix());
    g.log_ei = to_grid(log_expected_improvement(mean.array(), var.array().sqrt(), model.y.minCoeff()).matrix());
    g.ei_max = it.ei_max;
    g.log_ei_max = it.log_ei_max;
    g.skipped = it.skipped;
    g.has_model = true;
    g.points = st.solve.X.topRows(it.design_size);
    g.point_values = st.solve.y.head(it.design_size);
    g.origin.assign(st.solve.origin.begin(), st.solve.origin.begin() + it.design_size);
    g.x_next = it.skipped ? Eigen::VectorXd() : it.x_next;
    g.next_is_exploit = it.exploit;
    if (scene.solver.ego.trust_region > 0.0 && it.design_size > 0) {  // around the best design point so far
      Eigen::Index best;
      st.solve.y.head(it.design_size).minCoeff(&best);
      const Box region = ego_search_box(box, st.solve.X.row(best).transpose(), scene.solver.ego.trust_region);
      g.search_lo = region.lo;
      g.search_hi = region.hi;
    }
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
    Eigen::VectorXd truth(Q.rows());
    for (Eigen::Index i = 0; i < Q.rows(); ++i) truth[i] = cost(Q.row(i).transpose());
    g.truth = to_grid(truth);
  }
  return g;
}

SliceMatrix compute_slice_matrix(const Trace& trace, int step, int iteration, int resolution, bool with_truth) {
  SliceMatrix m;
  m.d = trace.scene.decision_dim();
  SliceSpec spec;
  spec.step = step;
  spec.iteration = iteration;
  spec.with_truth = with_truth;
  spec.one_dim = true;
  spec.resolution = 4 * resolution;
  for (int i = 0; i < m.d; ++i) {
    spec.dim_x = i;
    m.diagonal.push_back(compute_slice(trace, spec));
  }
  spec.one_dim = false;
  spec.resolution = resolution;
  for (int i = 1; i < m.d; ++i)
    for (int j = 0; j < i; ++j) {
      spec.dim_x = j;
      spec.dim_y = i;
      m.pairs.push_back(compute_slice(trace, spec));
    }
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
