// Dense linear algebra for Kriging in a fixed order of operations, so that the same inputs give
// the same bits whatever the instruction set the code is compiled for (x86-64 baseline, v3,
// v4, or a user's -march=native). With multiply-add contraction off (-ffp-contract=off, set
// for the whole project) and no -ffast-math, a compiler may vectorize a loop only across
// independent outputs; it never reorders a sum. Every loop below is written so that each
// output is one sequence of operations: the sums run in ascending index order, and the loops
// that vectorize do so across rows (the innermost index is the output's). Eigen's products,
// reductions and factorizations, by contrast, sum in packet-sized partial sums whose order
// follows the vector width.
//
// Matrices are column-major with leading dimension n. Static inline: each kernel copy
// (kernels.hpp) keeps its own, compiled for its instruction set.
#pragma once

#include <cstdint>
#include <cstring>
#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "engine/gp/vector_math.hpp"

namespace egompc::engine::fixed {

// Natural logarithm of a finite x > 0 in a fixed sequence of operations (std::log is chosen by
// the C library at run time among variants that may differ in the last bit between CPUs with
// and without FMA). x = 2^e m, m in [sqrt(1/2), sqrt(2)); log m = 2 atanh(s), s = (m-1)/(m+1),
// |s| < 0.172, by its series to s^23 (truncation below 1e-19). Within 2 ulp of std::log.
static inline double log_positive(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  int e = 0;
  if ((bits >> 52) == 0) {  // subnormal: scale into the normal range first
    x *= 0x1p54;
    std::memcpy(&bits, &x, sizeof bits);
    e = -54;
  }
  e += static_cast<int>(bits >> 52) - 1022;
  bits = (bits & 0x000fffffffffffffULL) | 0x3fe0000000000000ULL;  // m in [0.5, 1)
  double m;
  std::memcpy(&m, &bits, sizeof m);
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    e -= 1;
  }
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 23.0;
  for (int k = 21; k >= 1; k -= 2) p = p * s2 + 1.0 / k;
  constexpr double kLn2Hi = 0.693145751953125, kLn2Lo = 1.42860682030941723212e-6;
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (2.0 * s * p + de * kLn2Lo);
}

// log_positive of eight values, lane by lane the same operations, so the same bits. Lanes that
// are not finite and > 0 give unspecified values (the caller selects them away).
[[gnu::always_inline]] static inline Vec8d log_positive8(Vec8d x) {
  Vec8l bits = bits_of(x);
  const Vec8l subnormal = (bits >> 52) == 0;
  x = select(subnormal, x * 0x1p54, x);
  bits = bits_of(x);
  Vec8l e = select(subnormal, Vec8l{} - 54, Vec8l{});
  e += (bits >> 52) - 1022;
  bits = (bits & 0x000fffffffffffffLL) | 0x3fe0000000000000LL;  // m in [0.5, 1)
  Vec8d m = from_bits(bits);
  const Vec8l small = m < 0.70710678118654752440;
  m = select(small, m * 2.0, m);
  e = select(small, e - 1, e);
  const Vec8d s = (m - 1.0) / (m + 1.0);
  const Vec8d s2 = s * s;
  Vec8d p = Vec8d{} + 1.0 / 23.0;
  for (int k = 21; k >= 1; k -= 2) p = p * s2 + 1.0 / k;
  constexpr double kLn2Hi = 0.693145751953125, kLn2Lo = 1.42860682030941723212e-6;
  const Vec8d de = to_double(e);
  return de * kLn2Hi + (2.0 * s * p + de * kLn2Lo);
}

// exp(x) of any finite x, from the fixed-order exp of vector_math.hpp (1/exp(-x) for x > 0).
// For log length-scales and log nuggets, |x| < 700.
static inline double exp_any(double x) {
  const Vec8d v = exp_nonpositive(Vec8d{} + (x <= 0.0 ? x : -x));
  return x <= 0.0 ? v[0] : 1.0 / v[0];
}

// Sum of x[0..n) in index order.
static inline double sum(const double* x, long n) {
  double s = 0.0;
  for (long i = 0; i < n; ++i) s += x[i];
  return s;
}
static inline double dot(const double* x, const double* y, long n) {
  double s = 0.0;
  for (long i = 0; i < n; ++i) s += x[i] * y[i];
  return s;
}

// Loads and stores of len <= 8 values, the other lanes zero. In the AVX2 and AVX-512 copies by
// masked moves, which touch no memory past the len values: through a buffer, the copy and the
// reload that waits on it (store forwarding fails) were a third of sqdist_lower's time and a
// quarter of weighted_sqdist_sums' (perf, d = 7 ml solve, AVX2).
#if defined(__AVX512F__)
namespace detail {
// The mask of lanes l < len.
static inline __mmask8 lanes_below(long len) { return static_cast<__mmask8>((1u << len) - 1u); }
}  // namespace detail
static inline Vec8d load_partial(const double* p, long len) {
  if (len == 8) return load8(p);
  return _mm512_maskz_loadu_pd(detail::lanes_below(len), p);
}
static inline void store_partial(double* p, Vec8d v, long len) {
  if (len == 8) return store8(p, v);
  _mm512_mask_storeu_pd(p, detail::lanes_below(len), v);
}
#elif defined(__AVX__)
namespace detail {
// The masks of lanes l < len: all ones there, zero elsewhere.
alignas(64) static constexpr std::int64_t kMaskRow[16] = {-1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0, 0, 0, 0, 0, 0};
static inline void masks_for(long len, __m256i& lo, __m256i& hi) {
  const std::int64_t* m = kMaskRow + (8 - len);
  lo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(m));
  hi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(m + 4));
}
}  // namespace detail
static inline Vec8d load_partial(const double* p, long len) {
  if (len == 8) return load8(p);
  __m256i lo, hi;
  detail::masks_for(len, lo, hi);
  Vec8d v;
  v.h[0] = _mm256_maskload_pd(p, lo);
  v.h[1] = _mm256_maskload_pd(p + 4, hi);
  return v;
}
static inline void store_partial(double* p, Vec8d v, long len) {
  if (len == 8) return store8(p, v);
  __m256i lo, hi;
  detail::masks_for(len, lo, hi);
  _mm256_maskstore_pd(p, lo, v.h[0]);
  _mm256_maskstore_pd(p + 4, hi, v.h[1]);
}
#else
static inline Vec8d load_partial(const double* p, long len) {
  if (len == 8) return load8(p);
  double buf[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::memcpy(buf, p, static_cast<std::size_t>(len) * sizeof(double));
  return load8(buf);
}
static inline void store_partial(double* p, Vec8d v, long len) {
  if (len == 8) return store8(p, v);
  double buf[8];
  store8(buf, v);
  std::memcpy(p, buf, static_cast<std::size_t>(len) * sizeof(double));
}
#endif

// The correlation of squared scaled distances q >= 0, lane by lane: exp(-q/2) (squared
// exponential, eq. 9) or Matern 5/2, (1 + r + r^2/3) exp(-r) with r = sqrt(5 q); with kFactor
// also the Matern likelihood-gradient factor 5/3 (1 + r) exp(-r) into *factor. The one
// definition of both, for a model's R (correlate below) and a query's r (kernels_impl.inc), so
// that the two are computed alike. T: Vec8d, or Vec4d for a half chunk. Always inlined, so that
// the calls of a loop over four chunks overlap their exps' chains.
template <bool kSquaredExponential, bool kFactor = false, class T = Vec8d>
[[gnu::always_inline]] static inline T correlation(T q, T* factor = nullptr) {
  if constexpr (kSquaredExponential) {
    return exp_nonpositive(-0.5 * q);
  } else {
    T r = 5.0 * q;
    for (int k = 0; k < static_cast<int>(sizeof(T) / sizeof(double)); ++k) r[k] = __builtin_sqrt(r[k]);
    const T e = exp_nonpositive(-r);
    if constexpr (kFactor) *factor = (5.0 / 3.0) * (1.0 + r) * e;
    return (1.0 + r + r * r / 3.0) * e;
  }
}

namespace detail {
// One chunk of correlate() below, a negative distance (rounding) counted as 0.
template <bool kSquaredExponential, bool kFactor>
[[gnu::always_inline]] static inline Vec8d correlate8(Vec8d v, Vec8d& factor) {
  return correlation<kSquaredExponential, kFactor>(select(v < 0.0, Vec8d{}, v), &factor);
}
template <bool kSquaredExponential, bool kFactor>
static inline void correlate_run(double* q, long count, double* factor) {
  Vec8d f[4];
  long i0 = 0;
  for (; i0 + 32 <= count; i0 += 32) {  // four chunks at a time: four exps' chains side by side
    const Vec8d c0 = correlate8<kSquaredExponential, kFactor>(load8(q + i0), f[0]);
    const Vec8d c1 = correlate8<kSquaredExponential, kFactor>(load8(q + i0 + 8), f[1]);
    const Vec8d c2 = correlate8<kSquaredExponential, kFactor>(load8(q + i0 + 16), f[2]);
    const Vec8d c3 = correlate8<kSquaredExponential, kFactor>(load8(q + i0 + 24), f[3]);
    store8(q + i0, c0);
    store8(q + i0 + 8, c1);
    store8(q + i0 + 16, c2);
    store8(q + i0 + 24, c3);
    if constexpr (kFactor)
      for (int k = 0; k < 4; ++k) store8(factor + i0 + 8 * k, f[k]);
  }
  for (; i0 < count; i0 += 8) {
    const long len = count - i0 < 8 ? count - i0 : 8;
    store_partial(q + i0, correlate8<kSquaredExponential, kFactor>(load_partial(q + i0, len), f[0]), len);
    if constexpr (kFactor) store_partial(factor + i0, f[0], len);
  }
}
}  // namespace detail

// Correlations of `count` squared distances (each >= 0; a negative one counts as 0) in place:
// exp(-q/2) (squared exponential, eq. 9) or Matern 5/2; if `derivative_factor` is non-null it
// also receives the Matern likelihood-gradient factor 5/3 (1 + r) exp(-r), r = sqrt(5 q). Uses
// the same exp as the prediction kernel, so a model's R and a query's r are computed alike.
// Each value goes through the same operations wherever it sits, so the chunking changes no bit.
static inline void correlate(double* q, long count, bool squared_exponential, double* derivative_factor = nullptr) {
  if (squared_exponential) detail::correlate_run<true, false>(q, count, nullptr);
  else if (derivative_factor) detail::correlate_run<false, true>(q, count, derivative_factor);
  else detail::correlate_run<false, false>(q, count, nullptr);
}

// Lanes 0..7 summed in order.
static inline double lane_sum(Vec8d v) {
  double s = v[0];
  for (int k = 1; k < 8; ++k) s += v[k];
  return s;
}

// The lower triangle (diagonal included, exact zeros) of the squared distances between the
// rows of Z (n x d): Q(i, j) = sum_k (Z(i, k) - Z(j, k))^2, from the differences (not from
// ||a||^2 + ||b||^2 - 2 a'b, which cancels), k ascending; eight rows at a time in registers.
// The strict upper triangle is left untouched.
static inline void sqdist_lower(const double* Z, long n, long d, double* Q) {
  for (long j = 0; j < n; ++j) {
    double* col = Q + j * n;
    col[j] = 0.0;
    for (long i0 = j + 1; i0 < n; i0 += 8) {
      const long len = n - i0 < 8 ? n - i0 : 8;
      Vec8d acc{};
      for (long k = 0; k < d; ++k) {
        const Vec8d t = load_partial(Z + k * n + i0, len) - Z[k * n + j];
        acc += t * t;
      }
      store_partial(col + i0, acc, len);
    }
  }
}

// Column j of a Cholesky factor after its subtractions: false unless the squared pivot
// lj[j] + added exceeds the floor; else L_jj = its root and the rows below divided by it.
static inline bool finish_cholesky_column(double* lj, long j, long n, double added, double pivot_floor) {
  const double pivot = lj[j] + added;
  if (!(pivot > pivot_floor)) return false;
  const double djj = __builtin_sqrt(pivot);
  lj[j] = djj;
  for (long i = j + 1; i < n; ++i) lj[i] /= djj;
  return true;
}

// Lower Cholesky factor L of A + added I from the lower triangle of A (left-looking: column j
// of L is column j of A minus the earlier columns' contributions, k ascending, eight rows at a
// time in registers). Returns false unless every squared pivot exceeds `pivot_floor` (the
// upper triangle of L is zeroed).
static inline bool cholesky_narrow(const double* A, long n, double added, double pivot_floor, double* L) {
  for (long j = 0; j < n; ++j) {
    double* lj = L + j * n;
    for (long i = 0; i < j; ++i) lj[i] = 0.0;
    for (long i0 = j; i0 < n; i0 += 8) {
      const long len = n - i0 < 8 ? n - i0 : 8;
      Vec8d acc = load_partial(A + j * n + i0, len);
      for (long k = 0; k < j; ++k) acc -= load_partial(L + k * n + i0, len) * L[k * n + j];
      store_partial(lj + i0, acc, len);
    }
    if (!finish_cholesky_column(lj, j, n, added, pivot_floor)) return false;
  }
  return true;
}

// x <- L^-1 x (forward substitution, column-oriented: x_i = (x_i - sum_{j<i} L_ij x_j) / L_ii
// with the sum in ascending j).
static inline void forward_solve(const double* L, long n, double* x) {
  for (long j = 0; j < n; ++j) {
    const double* lj = L + j * n;
    const double xj = x[j] / lj[j];
    x[j] = xj;
    for (long i = j + 1; i < n; ++i) x[i] -= lj[i] * xj;
  }
}

// x <- L^-T x (back substitution: x_i = (x_i - sum_{j>i} L_ji x_j) / L_ii, the sum in ascending j).
static inline void backward_solve_transposed(const double* L, long n, double* x) {
  for (long i = n - 1; i >= 0; --i) {
    const double* li = L + i * n;
    double s = x[i];
    for (long j = i + 1; j < n; ++j) s -= li[j] * x[j];
    x[i] = s / li[i];
  }
}

// T = (L^-1)' (upper triangular, n x n), eight columns of L^-1 at a time: lane c solves
// L x = e_c by rows, x_i = (e_ci - sum_{j<i} L_ij x_j) / L_ii, j ascending from the block's
// first column (the x_j before column c are exactly 0), and row i of the block's columns of
// L^-1 is T's column i. The strict lower triangle of T is zeroed.
static inline void inverse_transposed_narrow(const double* L, long n, double* T) {
  for (long i = 0; i < n * n; ++i) T[i] = 0.0;
  for (long c0 = 0; c0 < n; c0 += 8) {
    const long len = n - c0 < 8 ? n - c0 : 8;
    for (long i = c0; i < n; ++i) {
      Vec8d acc{};
      if (i - c0 < 8) acc[i - c0] = 1.0;
      for (long j = c0; j < i; ++j) acc -= L[j * n + i] * load_partial(T + j * n + c0, len);
      acc = acc / L[i * n + i];
      store_partial(T + i * n + c0, acc, len);
    }
  }
}

// Lower triangle of R^-1 = L^-T L^-1 into Rinv (strict upper triangle untouched), T = (L^-1)'
// as workspace (n x n): Rinv(i, j) = sum_{k >= i0} T(i, k) T(j, k) for i >= j, k ascending
// from the first row i0 of i's block of eight (T(i, k) = 0 for k < i adds exact zeros).
static inline void inverse_from_cholesky_narrow(const double* L, long n, double* T, double* Rinv) {
  inverse_transposed_narrow(L, n, T);
  for (long j = 0; j < n; ++j) {
    for (long i0 = j; i0 < n; i0 += 8) {
      const long len = n - i0 < 8 ? n - i0 : 8;
      Vec8d acc{};
      for (long k = i0; k < n; ++k) acc += load_partial(T + k * n + i0, len) * T[k * n + j];
      store_partial(Rinv + j * n + i0, acc, len);
    }
  }
}

// The same three with up to four chunks of eight side by side where AVX-512's 32 registers
// hold them (two elsewhere): each chunk's sum is a chain of dependent subtractions, so one
// chunk at a time waits on the adder's latency. Every lane runs the same operations as above, in the same
// order, with two changes that cannot move a bit: a chunk that would be partial is replaced by
// the full chunk that ends at n (its rows computed again, to the same values), and a lane's
// sum may start earlier than its own first nonzero term, adding exact zeros to +0, which stay
// +0 (tests/engine/gp/fixed_order_test.cpp compares them to the bit). Measured on the
// likelihood's sizes (n = 75, Zen 4): Cholesky 28.6 -> 10.3 us, R^-1 18.7 -> 13.3 us with
// AVX-512; with one chunk, for AVX2, Cholesky 23.8 -> 10.7 us (no partial chunk to gather).
#if defined(__AVX512F__)
constexpr int kMaxChunks = 4;
#else
// Four chunks are 8 to 16 registers here: slower, measured. Two, against one: an ml-mode solve
// (bench ego, d = 7 and 15, three interleaved pairs, AVX2) 3 to 9% faster.
constexpr int kMaxChunks = 2;
#endif
template <int G>
static inline void cholesky_chunks(const double* A, long n, long j, long i0, double* L) {
  Vec8d acc[G];
  for (int g = 0; g < G; ++g) acc[g] = load8(A + j * n + i0 + 8 * g);
  for (long k = 0; k < j; ++k) {
    const double ljk = L[k * n + j];
    const double* lk = L + k * n + i0;
    for (int g = 0; g < G; ++g) acc[g] -= load8(lk + 8 * g) * ljk;
  }
  for (int g = 0; g < G; ++g) store8(L + j * n + i0 + 8 * g, acc[g]);
}
static inline bool cholesky_wide(const double* A, long n, double added, double pivot_floor, double* L) {
  for (long j = 0; j < n; ++j) {
    double* lj = L + j * n;
    for (long i = 0; i < j; ++i) lj[i] = 0.0;
    if (n - j >= 8) {
      long i0 = j;
      if constexpr (kMaxChunks >= 4)
        for (; i0 + 32 <= n; i0 += 32) cholesky_chunks<4>(A, n, j, i0, L);
      if constexpr (kMaxChunks >= 2)
        for (; i0 + 16 <= n; i0 += 16) cholesky_chunks<2>(A, n, j, i0, L);
      for (; i0 + 8 <= n; i0 += 8) cholesky_chunks<1>(A, n, j, i0, L);
      if (i0 < n) cholesky_chunks<1>(A, n, j, n - 8, L);  // the last rows again, in the chunk that ends at n
    } else {
      const long len = n - j;
      Vec8d acc = load_partial(A + j * n + j, len);
      for (long k = 0; k < j; ++k) acc -= load_partial(L + k * n + j, len) * L[k * n + j];
      store_partial(lj + j, acc, len);
    }
    if (!finish_cholesky_column(lj, j, n, added, pivot_floor)) return false;
  }
  return true;
}
// Rows [c0, n) of the 8 G columns c0.. of L^-1, as columns of T; every lane's sum starts at
// j = c0, at or before its own column, where its first nonzero term is.
template <int G>
static inline void inverse_block(const double* L, long n, long c0, double* T) {
  for (long i = c0; i < n; ++i) {
    Vec8d acc[G];
    for (int g = 0; g < G; ++g) {
      acc[g] = Vec8d{};
      const long lane = i - c0 - 8 * g;
      if (lane >= 0 && lane < 8) acc[g][lane] = 1.0;
    }
    for (long j = c0; j < i; ++j) {
      const double lij = L[j * n + i];
      for (int g = 0; g < G; ++g) acc[g] -= lij * load8(T + j * n + c0 + 8 * g);
    }
    for (int g = 0; g < G; ++g) store8(T + i * n + c0 + 8 * g, acc[g] / L[i * n + i]);
  }
}
static inline void inverse_transposed_wide(const double* L, long n, double* T) {
  if (n < 8) return inverse_transposed_narrow(L, n, T);
  for (long i = 0; i < n * n; ++i) T[i] = 0.0;
  long c0 = 0;
  if constexpr (kMaxChunks >= 4)
    for (; c0 + 32 <= n; c0 += 32) inverse_block<4>(L, n, c0, T);
  if constexpr (kMaxChunks >= 2)
    for (; c0 + 16 <= n; c0 += 16) inverse_block<2>(L, n, c0, T);
  for (; c0 + 8 <= n; c0 += 8) inverse_block<1>(L, n, c0, T);
  if (c0 < n) inverse_block<1>(L, n, n - 8, T);  // the last columns again, from row n - 8
}
template <int G>
static inline void inverse_chunks(const double* T, long n, long j, long i0, double* Rinv) {
  Vec8d acc[G];
  for (int g = 0; g < G; ++g) acc[g] = Vec8d{};
  for (long k = i0; k < n; ++k) {
    const double tjk = T[k * n + j];
    const double* tk = T + k * n + i0;
    for (int g = 0; g < G; ++g) acc[g] += load8(tk + 8 * g) * tjk;
  }
  for (int g = 0; g < G; ++g) store8(Rinv + j * n + i0 + 8 * g, acc[g]);
}
static inline void inverse_from_cholesky_wide(const double* L, long n, double* T, double* Rinv) {
  inverse_transposed_wide(L, n, T);
  for (long j = 0; j < n; ++j) {
    if (n - j >= 8) {
      long i0 = j;
      if constexpr (kMaxChunks >= 4)
        for (; i0 + 32 <= n; i0 += 32) inverse_chunks<4>(T, n, j, i0, Rinv);
      if constexpr (kMaxChunks >= 2)
        for (; i0 + 16 <= n; i0 += 16) inverse_chunks<2>(T, n, j, i0, Rinv);
      for (; i0 + 8 <= n; i0 += 8) inverse_chunks<1>(T, n, j, i0, Rinv);
      if (i0 < n) inverse_chunks<1>(T, n, j, n - 8, Rinv);
    } else {
      const long len = n - j;
      Vec8d acc{};
      for (long k = j; k < n; ++k) acc += load_partial(T + k * n + j, len) * T[k * n + j];
      store_partial(Rinv + j * n + j, acc, len);
    }
  }
}

// What the rest of the code calls: the chunked forms. The one-chunk forms above define the order
// of operations; the chunked ones are tested against them to the bit, and fall back on them
// below eight rows (inverse_transposed).
static inline bool cholesky(const double* A, long n, double added, double pivot_floor, double* L) {
  return cholesky_wide(A, n, added, pivot_floor, L);
}
static inline void inverse_transposed(const double* L, long n, double* T) { inverse_transposed_wide(L, n, T); }
static inline void inverse_from_cholesky(const double* L, long n, double* T, double* Rinv) {
  inverse_from_cholesky_wide(L, n, T, Rinv);
}

// Sum over i > j of M(i, j) (Z(i, c) - Z(j, c))^2 for each column c of Z (n x d), M's lower
// triangle given: the likelihood gradient's sum_ij M_ij (z_ic - z_jc)^2 / 2 for a symmetric M
// with M's diagonal irrelevant. Partial sums in eight fixed lanes (acc: d x 8 workspace),
// added lane by lane at the end.
static inline void weighted_sqdist_sums(const double* M, const double* Z, long n, long d, double* acc, double* out) {
  for (long c = 0; c < d; ++c) store8(acc + 8 * c, Vec8d{});
  for (long j = 0; j < n; ++j) {
    for (long i0 = j + 1; i0 < n; i0 += 8) {
      const long len = n - i0 < 8 ? n - i0 : 8;
      const Vec8d m = load_partial(M + j * n + i0, len);
      for (long c = 0; c < d; ++c) {
        const Vec8d t = load_partial(Z + c * n + i0, len) - Z[c * n + j];
        store8(acc + 8 * c, load8(acc + 8 * c) + m * (t * t));
      }
    }
  }
  for (long c = 0; c < d; ++c) out[c] = lane_sum(load8(acc + 8 * c));
}

}  // namespace egompc::engine::fixed
