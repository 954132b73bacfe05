// `egompc bench baselines`: what the baselines' own bookkeeping costs. MPPI's step (its
// Budget: every evaluation recorded for the trace, the time budget, the weights kept) is timed
// against a bare loop over the same rollouts: the same draws, the same clamped samples, the
// same weights and the same weighted mean, with nothing recorded, as a plain implementation
// would write it. The two return the same plan (checked), so the ratio is the price of the
// record alone. Interleaved pairs on the first NMPC step of each scene.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/quality.hpp"
#include "app/run_support.hpp"
#include "app/table.hpp"
#include "engine/io/error.hpp"
#include "engine/io/statistics.hpp"
#include "engine/mpc/cost.hpp"
#include "engine/mpc/problem.hpp"
#include "engine/opt/baseline_solvers.hpp"

namespace egompc::app {

using namespace egompc::engine;

namespace {

using Clock = std::chrono::steady_clock;

// MPPI as a plain loop: samples, costs, weights, mean; nothing kept beyond the round.
Eigen::VectorXd bare_mppi(const Objective& f, const Box& box, const MppiOptions& o, int budget, Rng& rng,
                          const Eigen::VectorXd& nominal) {
  const int d = box.dim();
  const Eigen::VectorXd sigma = o.noise * 0.5 * box.width();
  Eigen::VectorXd u = nominal;
  const int samples = budget - 1, rounds = std::min(o.rounds, samples);
  Eigen::MatrixXd X(samples, d);
  std::vector<double> S(static_cast<std::size_t>(samples)), sorted;
  Eigen::VectorXd eps(d), x(d), mean(d);
  for (int r = 0; r < rounds; ++r) {
    const int n = samples / rounds + (r < samples % rounds ? 1 : 0);
    for (int k = 0; k < n; ++k) {
      if (k == 0 && o.nominal_sample) {
        x = u;
      } else {
        rng.fill_normal(eps.data(), static_cast<std::size_t>(d));
        x = (u + sigma.cwiseProduct(eps)).cwiseMax(box.lo).cwiseMin(box.hi);
      }
      X.row(k) = x.transpose();
      S[static_cast<std::size_t>(k)] = f(x);
    }
    double smin = std::numeric_limits<double>::infinity(), smean = 0.0;
    for (int k = 0; k < n; ++k) smin = std::min(smin, S[static_cast<std::size_t>(k)]), smean += S[static_cast<std::size_t>(k)];
    smean /= n;
    double scale = 1.0;
    if (o.spread == "mean") scale = smean - smin;
    else if (o.spread == "median") {
      sorted.assign(S.begin(), S.begin() + n);
      std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
      scale = sorted[static_cast<std::size_t>(n / 2)] - smin;
    }
    const double lambda = o.temperature * std::max(scale, 1e-300);
    double wsum = 0.0;
    for (int k = 0; k < n; ++k) wsum += (S[static_cast<std::size_t>(k)] = std::exp(-(S[static_cast<std::size_t>(k)] - smin) / lambda));
    mean.setZero();
    for (int k = 0; k < n; ++k) mean += (S[static_cast<std::size_t>(k)] / wsum) * X.row(k).transpose();
    u = mean.cwiseMax(box.lo).cwiseMin(box.hi);
  }
  f(u);
  return u;
}

}  // namespace

int bench_baselines(int argc, char** argv, int first) {
  Args args("egompc bench baselines [flags]",
            "MPPI's step against a bare loop over the same rollouts (the same draws, samples, weights and\n"
            "mean, nothing recorded), on the first NMPC step of each scene at its default budget, in\n"
            "interleaved pairs: the median time of each and the median of the per-pair ratios, which is\n"
            "the price of egompc's record of every evaluation (the trace's).",
            {{"--scenes", "DIR", "folder of the scenes (default scenes)"},
             {"--only", "LIST", "comma-separated scene names (default fig8,zone_wall_gap,teach_variable_speed)"},
             {"--repeats", "N", "interleaved pairs per scene (default 2000)"},
             {"--json", "", "print the rows as a JSON array instead of a table"}},
            0, 0);
  if (!args.parse(argc, argv, first)) return 0;
  const std::string dir = args.value("--scenes", "scenes");
  const std::vector<std::string> names = split_list(args.value("--only", "fig8,zone_wall_gap,teach_variable_speed"));
  const int repeats = static_cast<int>(args.integer("--repeats", 2000, 1, 10000000));
  Json rows = Json::array();
  Table table({"scene", "d", "evaluations", "mppi_ms", "bare_ms", "ratio_median", "ratio_p10", "ratio_p90"});
  for (const auto& name : names) {
    Scene s = scene_from_folder(dir, name);
    apply_solver_flag(s, "mppi");
    scale_budget(s, 1.0);
    const Problem p = make_problem(s);
    const Box box = p.decision_box();
    const HorizonCost y(*p.model, *p.cost, p.start, 0.0, p.horizon);
    const Objective f = [&y](const Eigen::VectorXd& u) { return y(u); };
    const int budget = s.solver.mppi.evaluations;
    std::vector<double> t_mppi, t_bare, ratio;
    for (int i = 0; i < repeats; ++i) {
      Rng r1(static_cast<std::uint64_t>(i + 1)), r2(static_cast<std::uint64_t>(i + 1));
      // Alternate which goes first, so that neither always runs on a warmer cache.
      double a = 0, b = 0;
      SolveResult res;
      Eigen::VectorXd bare;
      for (int order = 0; order < 2; ++order) {
        const auto t0 = Clock::now();
        if ((order == 0) == (i % 2 == 0)) {
          res = mppi_minimize(f, box, s.solver.mppi, budget, r1);
          a = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        } else {
          bare = bare_mppi(f, box, s.solver.mppi, budget, r2, box.center());
          b = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        }
      }
      if (res.x_best != bare)
        throw SystemError("bench baselines: MPPI and the bare loop returned different plans on " + name + " (a bug)");
      t_mppi.push_back(a);
      t_bare.push_back(b);
      ratio.push_back(a / b);
    }
    const Json row{{"scene", name},          {"d", box.dim()},
                   {"evaluations", budget},  {"mppi_ms_median", median(t_mppi)},
                   {"bare_ms_median", median(t_bare)}, {"ratio_median", median(ratio)},
                   {"ratio_p10", quantile(ratio, 0.1)}, {"ratio_p90", quantile(ratio, 0.9)},
                   {"repeats", repeats}, {"machine", machine_json()}};
    rows.push_back(row);
    table.add({name, std::to_string(box.dim()), std::to_string(budget), fixed(median(t_mppi), 4), fixed(median(t_bare), 4),
               fixed(median(ratio), 3), fixed(quantile(ratio, 0.1), 3), fixed(quantile(ratio, 0.9), 3)});
  }
  if (args.has("--json")) {
    std::printf("%s\n", rows.dump(2).c_str());
    return 0;
  }
  table.print(stdout);
  std::printf("\nmppi_ms: mppi_minimize (every evaluation recorded); bare_ms: the same algorithm as a plain loop; ratio:\n"
              "per interleaved pair, mppi / bare (median and 10th / 90th percentiles). The plans are checked equal.\n%s\n",
              machine_line().c_str());
  return 0;
}

}  // namespace egompc::app
