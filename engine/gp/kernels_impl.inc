// The body of every copy of the Kriging kernels (kernels.hpp). Included by kernels_*.cpp, each
// compiled with its own -march, with EGOMPC_KERNEL_NS naming its namespace. Only raw pointers
// cross the interface, and no template of a library (Eigen, the standard containers) is used
// here, so no code is shared with another copy; every helper is static or in an anonymous
// namespace (scripts/check_kernel_symbols.sh checks it).
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/gp/kernels.hpp"
#include "engine/gp/fixed_order.hpp"
#include "engine/gp/vector_math.hpp"

namespace egompc::engine::kernels::EGOMPC_KERNEL_NS {

namespace {

using V = Vec8d;
constexpr long kChunk = 8;
constexpr long kRows = 6;
// With AVX (this copy one of x86-64-v3, v4) a batch may end in a half chunk of four queries,
// computed with four-lane vectors (H): an ARS batch of 20 is 2.5 chunks, and its padding to 24
// was a sixth of the prediction's work. The SSE2 copy pads to 8 (Table::query_multiple).
#if defined(__AVX__)
constexpr long kQueryMultiple = 4;
#else
constexpr long kQueryMultiple = 8;
#endif
using H = Vec4d;

// Loads and stores of V (eight lanes) and H (four).
template <class T> inline T load_v(const double* p);
template <> inline V load_v<V>(const double* p) { return load8(p); }
template <> inline H load_v<H>(const double* p) { return load4(p); }
inline void store_v(double* p, V v) { store8(p, v); }
inline void store_v(double* p, H v) { store4(p, v); }

// A query's correlations: fixed::correlation, the model's own formula (fixed_order.hpp). Its
// distances are sums of squares, never negative, so no clamp.
template <bool kSquaredExponential, class T = V>
[[gnu::always_inline]] inline T correlate(T q) {
  return fixed::correlation<kSquaredExponential, false, T>(q);
}

// C[0..total) <- correlate(C), four chunks at a time so that the long dependency chains of
// four exps overlap, and a last half chunk; every value goes through the same operations, so
// the same bits. total is a multiple of kQueryMultiple.
template <bool kSquaredExponential>
void correlate_all(double* C, long total) {
  long i = 0;
  for (; i + 4 * kChunk <= total; i += 4 * kChunk) {
    const V q0 = load8(C + i), q1 = load8(C + i + kChunk), q2 = load8(C + i + 2 * kChunk), q3 = load8(C + i + 3 * kChunk);
    store8(C + i, correlate<kSquaredExponential>(q0));
    store8(C + i + kChunk, correlate<kSquaredExponential>(q1));
    store8(C + i + 2 * kChunk, correlate<kSquaredExponential>(q2));
    store8(C + i + 3 * kChunk, correlate<kSquaredExponential>(q3));
  }
  for (; i + kChunk <= total; i += kChunk) store8(C + i, correlate<kSquaredExponential>(load8(C + i)));
  if constexpr (kQueryMultiple < kChunk)
    if (i < total) store4(C + i, correlate<kSquaredExponential, H>(load4(C + i)));
}

// Squared distances of kGroup chunks of queries to design point j, the sums over k side by
// side (one chunk's sum alone is a chain of dependent additions that waits on the adder).
template <int kGroup, class T = V>
[[gnu::always_inline]] inline void sqdist_group(const double* zq, long qp, long q0, long d, const double* Z, long n,
                                                long j, double* C) {
  T acc[kGroup];
  for (int g = 0; g < kGroup; ++g) {
    const T diff = load_v<T>(zq + q0 + g * kChunk) - Z[j];
    acc[g] = diff * diff;
  }
  for (long k = 1; k < d; ++k) {
    const double zjk = Z[j + k * n];
    for (int g = 0; g < kGroup; ++g) {
      const T diff = load_v<T>(zq + k * qp + q0 + g * kChunk) - zjk;
      acc[g] += diff * diff;
    }
  }
  for (int g = 0; g < kGroup; ++g) store_v(C + j * qp + q0 + g * kChunk, acc[g]);
}

// Two passes: the squared distances of the whole batch into C, then the correlations over C as
// one contiguous array (correlate_all). The distances go three chunks of queries at a time,
// then two: an ARS batch of 20 is two chunks and a half (on a Zen 5, the pair against two
// single chunks: bench table1 0.94 to 0.98 a row with AVX-512, unchanged with AVX2).
void cross(const double* zq, long qp, long d, const double* Z, long n, bool se, double* C) {
  for (long j = 0; j < n; ++j) {
    long q0 = 0;
    for (; q0 + 3 * kChunk <= qp; q0 += 3 * kChunk) sqdist_group<3>(zq, qp, q0, d, Z, n, j, C);
    if (q0 + 2 * kChunk <= qp) {
      sqdist_group<2>(zq, qp, q0, d, Z, n, j, C);
      q0 += 2 * kChunk;
    }
    for (; q0 + kChunk <= qp; q0 += kChunk) sqdist_group<1>(zq, qp, q0, d, Z, n, j, C);
    if constexpr (kQueryMultiple < kChunk)
      if (q0 < qp) sqdist_group<1, H>(zq, qp, q0, d, Z, n, j, C);
  }
  if (se) correlate_all<true>(C, qp * n);
  else correlate_all<false>(C, qp * n);
}

// A batch's prediction needs, for each query with cross-correlations c, the mean's w = alpha' c
// and, with a = L^-1 c by forward substitution, the variance's s = ||a||^2 and, for ordinary
// Kriging, t = u' a. A triangular solve rather than a product with an explicit L^-1: when R is
// nearly singular (paper mode, one input) the explicit inverse loses digits that the solve
// keeps. Each query has its own lane, so its result does not depend on its batch, and every
// lane runs the same sequence (ascending j in each row), so no vector width changes a bit.
// Rows go in blocks of kRows = 6: the contributions of all earlier rows are subtracted with the
// partial sums in registers, each chunk of a_j loaded once per block, then the block's own
// triangle is solved; kGroup chunks of 8 queries share each load of L. `a` holds the solved
// values, n x kGroup x 8; inv_diag the 1 / L_ii.
template <int kGroup, class T = V>
void forms_group(const double* C, long ldc, long q0, const double* alpha, const double* L, const double* inv_diag,
                 long n, const double* u, double* a, double* w, double* s, double* t) {
  T ww[kGroup], ss[kGroup], tt[kGroup];
  for (int g = 0; g < kGroup; ++g) ww[g] = ss[g] = tt[g] = T{};
  for (long j = 0; j < n; ++j)
    for (int g = 0; g < kGroup; ++g) ww[g] += alpha[j] * load_v<T>(C + j * ldc + q0 + g * kChunk);
  auto a_at = [&](long j, int g) { return a + (j * kGroup + g) * kChunk; };
  long i0 = 0;
  for (; i0 + kRows <= n; i0 += kRows) {
    T acc[kRows][kGroup];
    for (long r = 0; r < kRows; ++r)
      for (int g = 0; g < kGroup; ++g) acc[r][g] = load_v<T>(C + (i0 + r) * ldc + q0 + g * kChunk);
    for (long j = 0; j < i0; ++j) {
      const double* l = L + j * n + i0;
      for (int g = 0; g < kGroup; ++g) {
        const T aj = load_v<T>(a_at(j, g));
        for (long r = 0; r < kRows; ++r) acc[r][g] -= l[r] * aj;
      }
    }
    for (long r = 0; r < kRows; ++r) {
      const long i = i0 + r;
      for (long j = i0; j < i; ++j) {
        const double lij = L[j * n + i];
        for (int g = 0; g < kGroup; ++g) acc[r][g] -= lij * acc[j - i0][g];
      }
      for (int g = 0; g < kGroup; ++g) {
        acc[r][g] = acc[r][g] * inv_diag[i];
        store_v(a_at(i, g), acc[r][g]);
        ss[g] += acc[r][g] * acc[r][g];
        tt[g] += u[i] * acc[r][g];
      }
    }
  }
  for (; i0 < n; ++i0) {  // the last n mod kRows rows
    for (int g = 0; g < kGroup; ++g) {
      T acc = load_v<T>(C + i0 * ldc + q0 + g * kChunk);
      for (long j = 0; j < i0; ++j) acc -= L[j * n + i0] * load_v<T>(a_at(j, g));
      acc = acc * inv_diag[i0];
      store_v(a_at(i0, g), acc);
      ss[g] += acc * acc;
      tt[g] += u[i0] * acc;
    }
  }
  for (int g = 0; g < kGroup; ++g) {
    store_v(w + q0 + g * kChunk, ww[g]);
    store_v(s + q0 + g * kChunk, ss[g]);
    store_v(t + q0 + g * kChunk, tt[g]);
  }
}

// Groups of kFormsGroup chunks, then single chunks. A block of kRows rows holds kRows x kGroup
// accumulators of 8 lanes. With AVX-512's 32 registers, groups of 2: an ARS batch of 20 queries
// is two chunks and a half, so it is one group and the half chunk (groups of 3, chosen when the
// kernel multiplied by L^-1 and batches were padded to 24, never formed once they were not; on
// a Zen 5, groups of 2 against them: bench ego d = 15 0.96 to 0.97 of the time in both modes,
// d = 7 and bench table1 0.98 to 1.00, three and five interleaved pairs, the same traces). With
// AVX2's 16 (two per accumulator) groups of 3 spilled, and groups of 1 were 5 to 10% faster per
// paper-mode solve (bench ego and bench table1, three interleaved pairs), the SSE2 baseline too.
#if defined(__AVX512F__)
constexpr int kFormsGroup = 2;
#else
constexpr int kFormsGroup = 1;
#endif

void forms(const double* C, long ldc, long q, const double* alpha, const double* L, long n, const double* u,
           double* scratch, double* w, double* s, double* t) {
  // Multiplying by 1 / L_ii: a division in each row's dependency chain cost 10% of a search.
  double* inv_diag = scratch + 3 * kChunk * n;
  for (long i = 0; i < n; ++i) inv_diag[i] = 1.0 / L[i * n + i];
  long q0 = 0;
  if constexpr (kFormsGroup > 1)
    for (; q0 + kFormsGroup * kChunk <= q; q0 += kFormsGroup * kChunk)
      forms_group<kFormsGroup>(C, ldc, q0, alpha, L, inv_diag, n, u, scratch, w, s, t);
  for (; q0 + kChunk <= q; q0 += kChunk) forms_group<1>(C, ldc, q0, alpha, L, inv_diag, n, u, scratch, w, s, t);
  if constexpr (kQueryMultiple < kChunk)
    if (q0 < q) forms_group<1, H>(C, ldc, q0, alpha, L, inv_diag, n, u, scratch, w, s, t);
}

// ---------------------------------------------------------------- log EI
// log EI (expected_improvement.hpp) of q predictions, eight at a time: w = (y_min - mean) / sd,
// log(sd (w Phi(w) + phi(w))) for sd > 0 and w > -5, and for w <= -5 the continued fraction of
// the Mills ratio, evaluated on all lanes at once with each lane stopping at its own depth.
// Every lane runs the same operations as expected_improvement.cpp's scalar log_ei_h, whatever
// its place in the batch. Phi is the C library's erfc, one lane at a time.
// log v where v > 0, -inf elsewhere (log_positive8 sees 1 in those lanes).
static inline V log_or_minus_inf(V v) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Vec8l positive = v > 0.0;
  return select(positive, fixed::log_positive8(select(positive, v, V{} + 1.0)), V{} - kInf);
}

void log_ei(const double* mean, const double* sd, long q, double y_min, double* out) {
  constexpr double kInvSqrt2Pi = 0.3989422804014327, kLogSqrt2Pi = 0.9189385332046728;
  constexpr double kSqrt2 = 1.4142135623730951, kInf = std::numeric_limits<double>::infinity();
  for (long i0 = 0; i0 < q; i0 += kChunk) {
    const long len = q - i0 < kChunk ? q - i0 : kChunk;
    const V m = fixed::load_partial(mean + i0, len), s = fixed::load_partial(sd + i0, len);
    const V imp = y_min - m;
    const V w = imp / s;
    V cdf = V{};
    for (long l = 0; l < len; ++l) cdf[l] = w[l] > -5.0 ? 0.5 * std::erfc(-w[l] / kSqrt2) : 0.0;
    const V pdf = kInvSqrt2Pi * exp_nonpositive(-0.5 * w * w);
    const V v = s * (w * cdf + pdf);
    V r = log_or_minus_inf(v);
    const Vec8l positive = s > 0.0;
    const Vec8l common = positive & (w > -5.0);
    bool rest = false;
    for (long l = 0; l < len; ++l) rest = rest || !common[l];
    if (rest) {
      // w <= -5: h = phi(x) c / (x + c), x = -w, c = 1/(x + 2/(x + 3/(x + ...))) from depth 8 + 400/x^2 down
      const Vec8l tail = positive & ~common;
      const V x = select(tail, -w, V{} + 5.0);
      const Vec8l depth = 8 + to_int64(400.0 / (x * x));
      long deepest = 2;
      for (long l = 0; l < len; ++l)
        if (tail[l] && depth[l] > deepest) deepest = depth[l];
      V c = V{};
      for (long k = deepest; k >= 2; --k) {
        const V next = static_cast<double>(k) / (x + c);
        c = select(k <= depth, next, c);
      }
      c = 1.0 / (x + c);
      const V arg = s * c / (x + c);
      const V far = -0.5 * x * x - kLogSqrt2Pi + log_or_minus_inf(arg);
      for (long l = 0; l < len; ++l) {
        if (common[l]) continue;
        if (tail[l]) r[l] = far[l];
        else r[l] = imp[l] > 0.0 ? fixed::log_positive(imp[l]) : -kInf;  // sd = 0: log of the plain improvement
      }
    }
    fixed::store_partial(out + i0, r, len);
  }
}

// ---------------------------------------------------------------- likelihood
// In the fixed order of fixed_order.hpp, so that every copy gives the same bits. One
// allocation per fit holds every array (n x n or n x d, column-major).

struct Likelihood {
  LikelihoodData data;
  double* block = nullptr;
  double *S, *ys, *Z, *Q, *Cf, *L, *T, *W, *acc, *w, *u, *a, *dl;
};

void* likelihood_create(const LikelihoodData& d) {
  auto* lk = new Likelihood;
  lk->data = d;
  const long n = d.n, p = d.d;
  const long sizes[] = {n * p, n, n * p, n * n, n * n, n * n, n * n, n * n, 8 * p, n, n, n, p};
  long total = 0;
  for (long s : sizes) total += s;
  lk->block = new double[static_cast<unsigned long>(total)];
  double** fields[] = {&lk->S, &lk->ys, &lk->Z, &lk->Q, &lk->Cf, &lk->L, &lk->T,
                       &lk->W, &lk->acc, &lk->w, &lk->u, &lk->a, &lk->dl};
  double* at = lk->block;
  for (int i = 0; i < 13; ++i) {
    *fields[i] = at;
    at += sizes[i];
  }
  std::memcpy(lk->S, d.S, static_cast<unsigned long>(n * p) * sizeof(double));
  std::memcpy(lk->ys, d.ys, static_cast<unsigned long>(n) * sizeof(double));
  lk->data.S = nullptr;
  lk->data.ys = nullptr;
  return lk;
}

void likelihood_destroy(void* p) {
  auto* lk = static_cast<Likelihood*>(p);
  delete[] lk->block;
  delete lk;
}

double likelihood_eval(void* p, const double* theta, double* grad) {
  Likelihood& k = *static_cast<Likelihood*>(p);
  const LikelihoodData& o = k.data;
  const long n = o.n, d = o.d, np = d + (o.with_nugget ? 1 : 0);
  const double nugget = o.with_nugget ? fixed::exp_any(theta[d]) : o.nugget;
  for (long c = 0; c < d; ++c) {
    const double l = fixed::exp_any(theta[c]);
    for (long i = 0; i < n; ++i) k.Z[c * n + i] = k.S[c * n + i] / l;
  }
  fixed::sqdist_lower(k.Z, n, d, k.Q);
  for (long j = 0; j < n; ++j)  // lower triangles: R in Q, the gradient factor C in Cf
    fixed::correlate(k.Q + j * n + j, n - j, !o.matern52, o.matern52 ? k.Cf + j * n + j : nullptr);
  const double* R = k.Q;
  const double* Cf = o.matern52 ? k.Cf : k.Q;
  // The smallest eigenvalue of R + added I is at least `added`, so every squared pivot must be
  // too: demand half of it, and never less than the rounding level 8 n eps.
  bool ok = false;
  for (double j = o.initial_jitter; j <= o.max_jitter * (1.0 + 1e-12); j *= 10.0) {
    const double added = nugget + j;
    const double rounding = 8.0 * static_cast<double>(n) * std::numeric_limits<double>::epsilon();
    const double floor = 0.5 * added > rounding ? 0.5 * added : rounding;
    if (fixed::cholesky(R, n, added, floor, k.L)) {
      ok = true;
      break;
    }
  }
  if (!ok) {
    for (long i = 0; i < np; ++i) grad[i] = 0.0;
    return std::numeric_limits<double>::infinity();
  }
  std::memcpy(k.w, k.ys, static_cast<unsigned long>(n) * sizeof(double));
  fixed::forward_solve(k.L, n, k.w);  // w = L^-1 ys
  if (o.constant_trend) {
    for (long i = 0; i < n; ++i) k.u[i] = 1.0;
    fixed::forward_solve(k.L, n, k.u);
    const double c = fixed::dot(k.u, k.w, n) / fixed::dot(k.u, k.u, n);
    for (long i = 0; i < n; ++i) k.w[i] -= c * k.u[i];
  }
  const double wsq = fixed::dot(k.w, k.w, n) / static_cast<double>(n);
  const double sigma2 = wsq > std::numeric_limits<double>::min() ? wsq : std::numeric_limits<double>::min();
  double log_det = 0.0;
  for (long i = 0; i < n; ++i) log_det += fixed::log_positive(k.L[i * n + i]);
  const double nll = 0.5 * static_cast<double>(n) * fixed::log_positive(sigma2) + log_det;
  // Gradient: dl/dlog l_k = 1/2 sum_ij W_ij C_ij (z_ik - z_jk)^2,  W = a a'/sigma2 - R^-1, with
  // C = R for the squared exponential and C = 5/3 (1 + r) exp(-r), r = sqrt(5 q), for Matern 5/2.
  std::memcpy(k.a, k.w, static_cast<unsigned long>(n) * sizeof(double));
  fixed::backward_solve_transposed(k.L, n, k.a);  // a = R^-1 (ys - beta)
  fixed::inverse_from_cholesky(k.L, n, k.T, k.W);  // W <- lower triangle of R^-1
  // M = W o C (lower triangle, in W), and tr W.
  double trace_w = 0.0;
  for (long j = 0; j < n; ++j) {
    double* wj = k.W + j * n;
    const double aj = k.a[j] / sigma2;
    trace_w += k.a[j] * aj - wj[j];
    for (long i = j; i < n; ++i) wj[i] = (k.a[i] * aj - wj[i]) * Cf[j * n + i];
  }
  // sum_ij M_ij (z_ik - z_jk)^2 / 2 = sum_{i>j} M_ij (z_ik - z_jk)^2
  fixed::weighted_sqdist_sums(k.W, k.Z, n, d, k.acc, k.dl);
  for (long c = 0; c < d; ++c) grad[c] = -k.dl[c];  // minimize -l
  // dl/dlog(nugget) = 1/2 tr(W dR), dR = nugget I
  if (o.with_nugget) grad[d] = -0.5 * nugget * trace_w;
  return nll;
}

}  // namespace

extern const Table table;
const Table table = {EGOMPC_KERNEL_NAME, kQueryMultiple, cross, forms, log_ei, likelihood_create, likelihood_eval,
                     likelihood_destroy};

}  // namespace egompc::engine::kernels::EGOMPC_KERNEL_NS
