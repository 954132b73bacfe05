// Google Benchmark timings of the hot kernels, for speed work (egompc bench measures the
// targets): batched Kriging prediction by model size and batch, log EI, the O(n^2) update and
// the ML fit, at the sizes an NMPC step sees (n = 10 d to 10 d + 10, d = 1..7).
#include <benchmark/benchmark.h>

#include "engine/gp/expected_improvement.hpp"
#include "engine/gp/kriging.hpp"
#include "engine/gp/latin_hypercube.hpp"
#include "engine/opt/test_problems.hpp"

using namespace egompc::engine;

namespace {
struct Fixture {
  Box box;
  Eigen::MatrixXd X, Q;
  Eigen::VectorXd y;
  Fixture(int d, int n, int batch) : box(Box::cube(d, -1.0, 1.0)) {
    Rng rng(1);
    X = latin_hypercube(n, box, rng);
    Q = latin_hypercube(batch, box, rng);
    const TestProblem p = uav_problem(std::min(d, 7));
    y.resize(n);
    for (int i = 0; i < n; ++i) y[i] = p.f(X.row(i).transpose());
  }
};
}  // namespace

// One batch of EI candidates: args d, batch.
static void BM_PredictBatch(benchmark::State& state) {
  const int d = static_cast<int>(state.range(0)), batch = static_cast<int>(state.range(1));
  Fixture f(d, 10 * d + 10, batch);
  const KrigingModel m = fit_kriging(f.X, f.y, f.box, KrigingOptions{});
  PredictWorkspace ws;
  Eigen::VectorXd mean, var;
  for (auto _ : state) {
    predict(m, f.Q, mean, var, ws);
    benchmark::DoNotOptimize(mean.data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_PredictBatch)->ArgsProduct({{1, 3, 5, 7}, {20, 100}});

static void BM_LogExpectedImprovement(benchmark::State& state) {
  const int d = static_cast<int>(state.range(0));
  Fixture f(d, 10 * d + 10, 20);
  const KrigingModel m = fit_kriging(f.X, f.y, f.box, KrigingOptions{});
  ExpectedImprovement ei(m);
  for (auto _ : state) benchmark::DoNotOptimize(ei.log_ei(f.Q));
  state.SetItemsProcessed(state.iterations() * 20);
}
BENCHMARK(BM_LogExpectedImprovement)->Arg(1)->Arg(5)->Arg(7);

static void BM_AddPoint(benchmark::State& state) {
  const int d = static_cast<int>(state.range(0));
  Fixture f(d, 10 * d + 1, 1);
  const KrigingModel base = fit_kriging(f.X.topRows(10 * d), f.y.head(10 * d), f.box, KrigingOptions{});
  for (auto _ : state) {
    KrigingModel m = base;
    add_point(m, f.X.row(10 * d).transpose(), f.y[10 * d]);
    benchmark::DoNotOptimize(m.alpha.data());
  }
}
BENCHMARK(BM_AddPoint)->Arg(3)->Arg(7);

static void BM_FitMaximumLikelihood(benchmark::State& state) {
  const int d = static_cast<int>(state.range(0));
  Fixture f(d, 10 * d + 10, 1);
  KrigingOptions o = ml_ego_options().kriging;
  for (auto _ : state) benchmark::DoNotOptimize(fit_kriging(f.X, f.y, f.box, o).log_likelihood);
}
BENCHMARK(BM_FitMaximumLikelihood)->Arg(3)->Arg(7)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
