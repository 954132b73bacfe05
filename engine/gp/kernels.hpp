// The hot loops of Kriging (the cross-correlations and quadratic forms of a prediction batch,
// log EI over the batch, and the concentrated likelihood with its gradient), compiled three
// times, for the x86-64 baseline, x86-64-v3 (AVX2, FMA) and x86-64-v4 (AVX-512), and chosen
// once at run time by what the CPU supports. This is how the library uses wide vectors without compiling anything else
// with -march: the interface is raw pointers only, and each copy keeps its own Eigen in its own
// namespace (kernels_impl.inc), so no object crosses between code built for different
// instruction sets. EGOMPC_KERNELS=baseline|x86-64-v3|x86-64-v4 forces a copy.
//
// Every kernel uses no multiply-add contraction and sums in a fixed order (fixed_order.hpp),
// so every copy gives the same bits, and a trace does not depend on the CPU it was made on.
#pragma once

namespace egompc::engine::kernels {

// C (qp x n, column-major) = correlations between the rows of zq (qp x d, column-major, qp a
// multiple of the copy's query_multiple) and of Z (n x d, column-major): exp(-q/2) (squared
// exponential) or Matern 5/2.
using CrossFn = void (*)(const double* zq, long qp, long d, const double* Z, long n, bool squared_exponential,
                         double* C);
// For each of the q columns c of C' (q a multiple of query_multiple): w = alpha' c, s = ||L^-1 c||^2,
// t = u' L^-1 c, with L lower triangular (n x n, column-major) and L^-1 c by forward
// substitution. `scratch` holds at least 25 n doubles.
using FormsFn = void (*)(const double* C, long ldc, long q, const double* alpha, const double* L, long n,
                         const double* u, double* scratch, double* w, double* s, double* t);
constexpr long kFormsScratchPerPoint = 25;
// out[0..q) = log EI at predictions mean[0..q), sd[0..q) for the best value y_min
// (expected_improvement.hpp: -inf where EI is exactly 0).
using LogEiFn = void (*)(const double* mean, const double* sd, long q, double y_min, double* out);

// The concentrated negative log-likelihood of standardized data ys at the scaled inputs S
// (n x d, column-major), as a function of theta = [log length-scales (d), log nugget if
// with_nugget]; +inf when no jitter up to max_jitter makes R positive definite.
struct LikelihoodData {
  const double* S = nullptr;
  const double* ys = nullptr;
  int n = 0, d = 0;
  bool matern52 = false;          // else squared exponential
  bool constant_trend = false;    // ordinary Kriging
  bool with_nugget = false;
  double nugget = 0.0;            // when !with_nugget
  double initial_jitter = 1e-12, max_jitter = 1e-2;
};
using LikelihoodCreateFn = void* (*)(const LikelihoodData&);
using LikelihoodEvalFn = double (*)(void* workspace, const double* theta, double* gradient);
using LikelihoodDestroyFn = void (*)(void* workspace);

struct Table {
  const char* name;               // "baseline", "x86-64-v3", "x86-64-v4"
  long query_multiple;            // cross and forms take batches padded to a multiple of this: 8, or 4 with AVX
  CrossFn cross;
  FormsFn forms;
  LogEiFn log_ei;
  LikelihoodCreateFn likelihood_create;
  LikelihoodEvalFn likelihood_eval;
  LikelihoodDestroyFn likelihood_destroy;
};

// The copy in use: the widest the CPU supports, unless EGOMPC_KERNELS names another.
const Table& active();
// A copy by name, or nullptr when this CPU or build cannot run it (for tests and benchmarks).
const Table* by_name(const char* name);

}  // namespace egompc::engine::kernels
