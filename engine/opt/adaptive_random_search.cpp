#include "engine/opt/adaptive_random_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/io/error.hpp"

namespace egompc::engine {

const OptionFields<ArsOptions>& ars_option_fields() {
  using O = ArsOptions;
  static const OptionFields<O> fields = {
      {"evaluations", &O::evaluations, {1, 1e7}, "evaluations of log EI per EGO iteration, the start points included"},
      {"radii", &O::radii, {1, 15}, "search radii sigma_i = (hi - lo) 10^-(i-1), i = 1..radii"},
      {"selection_trials", &O::selection_trials, {1, 1e5}, "trials per radius in each selection phase"},
      {"exploitation_trials", &O::exploitation_trials, {0, 1e6}, "trials with the chosen radius in each exploitation phase"},
      {"restart_after", &O::restart_after, {1, 1000}, "restart when the smallest radius wins this many cycles in a row"},
      {"initial_draws", &O::initial_draws, {0, 1e5}, "uniform draws added to the given start points"},
      {"restart_draws", &O::restart_draws, {1, 1e5}, "uniform draws a restart picks its best from"},
      {"batch", &O::batch, {1, 1e4}, "candidates per batch (the selection walks share one batch)"},
  };
  return fields;
}

void ArsOptions::validate(const std::string& path) const { validate_option_fields(*this, ars_option_fields(), path); }

Json to_json(const ArsOptions& o) { return option_fields_to_json(o, ars_option_fields()); }

ArsOptions ars_options_from_json(const Json& j, const std::string& path, const ArsOptions& base) {
  ArsOptions o = base;
  ObjectReader r(j, path);
  read_option_fields(r, o, ars_option_fields());
  r.finish();
  o.validate(path);
  return o;
}

namespace {

class Search {
public:
  Search(const BatchObjective& f, const Box& box, const ArsOptions& o, Rng& rng)
      : f_(f), box_(box), o_(o), rng_(rng), d_(box.dim()) {}

  int remaining() const { return o_.evaluations - used_; }

  // Evaluate the first m rows of X_ (m <= remaining); updates the global best.
  void evaluate(int m) {
    if (m <= 0) return;
    if (X_.rows() != m) X_.conservativeResize(m, Eigen::NoChange);  // the objective sees exactly m rows, no copy
    f_(X_, vals_);
    used_ += m;
    for (int k = 0; k < m; ++k) {
      const double v = std::isnan(vals_[k]) ? std::numeric_limits<double>::infinity() : vals_[k];
      vals_[k] = v;
      if (v < best_f_) {
        best_f_ = v;
        best_x_ = X_.row(k).transpose();
      }
    }
  }
  void reserve(int m) {
    if (X_.rows() < m) X_.conservativeResize(m, d_);
  }
  void set_uniform_row(int k) {
    for (int j = 0; j < d_; ++j) X_(k, j) = rng_.uniform(box_.lo[j], box_.hi[j]);
  }
  // The normals of m trials, row by row (d per trial), drawn in one call.
  void draw_noise(int m) {
    noise_.resize(static_cast<Eigen::Index>(m) * d_);
    rng_.fill_normal(noise_.data(), static_cast<std::size_t>(noise_.size()));
  }
  // trial(x, s) = clip(x + s .* N(0, I), lo, hi), with row k of the drawn noise
  void set_trial_row(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& s) {
    const double* z = noise_.data() + static_cast<Eigen::Index>(k) * d_;
    for (int j = 0; j < d_; ++j) X_(k, j) = std::clamp(x[j] + s[j] * z[j], box_.lo[j], box_.hi[j]);
  }
  // Best of `m` uniform draws (plus `extra` given rows first); returns its index in X_.
  int draw_uniform_best(const Eigen::MatrixXd& extra, int draws, Eigen::VectorXd& x, double& fx) {
    const int ne = static_cast<int>(std::min<Eigen::Index>(extra.rows(), remaining()));
    const int m = std::min(ne + draws, remaining());
    if (m <= 0) return -1;
    reserve(m);
    for (int k = 0; k < ne; ++k) X_.row(k) = box_.clamp(extra.row(k).transpose()).transpose();
    for (int k = ne; k < m; ++k) set_uniform_row(k);
    evaluate(m);
    Eigen::Index i;
    fx = vals_.head(m).minCoeff(&i);
    x = X_.row(i).transpose();
    return static_cast<int>(i);
  }

  ArsResult run(const Eigen::MatrixXd& starts) {
    best_x_ = box_.center();
    Eigen::VectorXd x_cur;
    double f_cur = std::numeric_limits<double>::infinity();
    draw_uniform_best(starts, o_.initial_draws, x_cur, f_cur);
    std::vector<Eigen::VectorXd> sigma(static_cast<std::size_t>(o_.radii));
    for (int i = 0; i < o_.radii; ++i) sigma[static_cast<std::size_t>(i)] = box_.width() * std::pow(10.0, -i);

    ArsResult res;
    int smallest_wins = 0;
    std::vector<Eigen::VectorXd> walk_x(sigma.size());
    std::vector<double> walk_f(sigma.size());
    const int per_radius = std::max(1, o_.batch / o_.radii);
    while (remaining() > 0 && x_cur.size() == d_) {
      ++res.cycles;
      const double f_cycle_start = f_cur;
      // Selection: one walk per radius from x_cur, run side by side in shared batches.
      for (std::size_t i = 0; i < sigma.size(); ++i) {
        walk_x[i] = x_cur;
        walk_f[i] = f_cur;
      }
      for (int done = 0; done < o_.selection_trials && remaining() > 0; done += per_radius) {
        const int per = std::min(per_radius, o_.selection_trials - done);
        const int m = std::min(per * o_.radii, remaining());
        reserve(m);
        draw_noise(m);
        for (int k = 0; k < m; ++k) set_trial_row(k, walk_x[static_cast<std::size_t>(k / per)], sigma[static_cast<std::size_t>(k / per)]);
        evaluate(m);
        for (int k = 0; k < m; ++k) {
          const auto i = static_cast<std::size_t>(k / per);
          if (vals_[k] < walk_f[i]) {
            walk_f[i] = vals_[k];
            walk_x[i] = X_.row(k).transpose();
          }
        }
      }
      // The radius whose walk ended lowest; ties go to the larger radius (smaller index).
      std::size_t i_star = 0;
      for (std::size_t i = 1; i < sigma.size(); ++i)
        if (walk_f[i] < walk_f[i_star]) i_star = i;
      x_cur = walk_x[i_star];
      f_cur = walk_f[i_star];
      // Exploitation with the chosen radius, keeping improvements.
      for (int done = 0; done < o_.exploitation_trials && remaining() > 0; done += o_.batch) {
        const int m = std::min({o_.batch, o_.exploitation_trials - done, remaining()});
        reserve(m);
        draw_noise(m);
        for (int k = 0; k < m; ++k) set_trial_row(k, x_cur, sigma[i_star]);
        evaluate(m);
        Eigen::Index kb;
        const double fb = vals_.head(m).minCoeff(&kb);
        if (fb < f_cur) {
          f_cur = fb;
          x_cur = X_.row(kb).transpose();
        }
      }
      // Restart when the walk has shrunk to the smallest radius for a while, or stalled.
      smallest_wins = (i_star + 1 == sigma.size()) ? smallest_wins + 1 : 0;
      if (remaining() > 0 && (smallest_wins >= o_.restart_after || !(f_cur < f_cycle_start))) {
        ++res.restarts;
        smallest_wins = 0;
        draw_uniform_best(Eigen::MatrixXd(0, d_), o_.restart_draws, x_cur, f_cur);
      }
    }
    res.x = best_x_;
    res.f = best_f_;
    res.evaluations = used_;
    return res;
  }

private:
  const BatchObjective& f_;
  const Box& box_;
  const ArsOptions& o_;
  Rng& rng_;
  int d_;
  int used_ = 0;
  Eigen::MatrixXd X_;
  Eigen::VectorXd noise_;
  Eigen::ArrayXd vals_;
  Eigen::VectorXd best_x_;
  double best_f_ = std::numeric_limits<double>::infinity();
};

}  // namespace

ArsResult adaptive_random_search(const BatchObjective& f, const Box& box, const Eigen::MatrixXd& starts,
                                 const ArsOptions& options, Rng& rng) {
  box.validate("ars.box");
  options.validate();
  if (starts.rows() > 0 && starts.cols() != box.dim())
    throw InputError("ars.starts", "points have dimension " + std::to_string(starts.cols()) + ", the box has " +
                                       std::to_string(box.dim()));
  Search s(f, box, options, rng);
  return s.run(starts);
}

}  // namespace egompc::engine
