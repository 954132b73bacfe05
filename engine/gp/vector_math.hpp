// exp(x) for x <= 0, eight (or four) values at a time, for the correlations of a prediction batch
// (exp(-q/2) and exp(-sqrt(5 q)) only ever take arguments <= 0). Eigen's packet exp spends
// most of its time in a general ldexp that guards against overflow, which cannot happen here;
// this one builds 2^n from its bits. Written with GCC/Clang vector extensions, which compile
// to AVX-512, AVX2 or SSE2 as the target allows. Static: each kernel copy (kernels.hpp) keeps its own.
//
//   n = round(x / ln 2), g = x - n ln 2 (Cody-Waite, two parts), |g| <= ln(2) / 2
//   exp(g) by a polynomial of degree 11 (approximation error 3e-18), times 2^n
//
// Arguments below -708 give exp(-708) ~ 3.3e-308 rather than a denormal or 0; at these
// magnitudes a correlation is 0 for every purpose. Accuracy: within 1 ulp of std::exp on
// [-708, 0], measured; the test asks for 2 (tests/engine/vector_math_test.cpp).
#pragma once

#include <cstdint>
#include <cstring>

namespace egompc::engine {

// Four lanes (Vec4d, Vec4l), GCC vector types in every copy: the half chunk at the end of a
// batch whose size is a multiple of 4 but not of 8 (kernels_impl.inc). With AVX and AVX-512 one
// register; the SSE2 copy does not use them in its hot loops.
using Vec4d = double __attribute__((vector_size(32)));
using Vec4l = std::int64_t __attribute__((vector_size(32)));
static inline Vec4d select(Vec4l m, Vec4d a, Vec4d b) { return m ? a : b; }
static inline Vec4l bits_of(Vec4d v) { return reinterpret_cast<Vec4l>(v); }
static inline Vec4d from_bits(Vec4l v) { return reinterpret_cast<Vec4d>(v); }
static inline Vec4d load4(const double* p) {
  Vec4d v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
static inline void store4(double* p, Vec4d v) { std::memcpy(p, &v, sizeof v); }

// Eight lanes of double (Vec8d) and of int64 (Vec8l, also the masks of comparisons). With
// AVX-512 they are GCC vector types, one register each. Elsewhere GCC 12 lowers a 64-byte
// vector through the stack after most operations, which made the AVX2 and SSE2 copies of the
// kernels 4 to 18 times slower than the AVX-512 one (README); there they are structs of two (AVX) or
// four (SSE2, other targets) native vectors with the same operators, lane by lane the same
// operations, so the same bits. Code that uses them writes select(mask, a, b) for a lane-wise
// choice and to_double / to_int64 for conversions, which both forms provide.
#if defined(__AVX512F__)
using Vec8d = double __attribute__((vector_size(64)));
using Vec8l = std::int64_t __attribute__((vector_size(64)));
template <class V>  // Vec8d or Vec8l
static inline V select(Vec8l m, V a, V b) {
  return m ? a : b;
}
static inline Vec8d to_double(Vec8l v) { return __builtin_convertvector(v, Vec8d); }
static inline Vec8l to_int64(Vec8d v) { return __builtin_convertvector(v, Vec8l); }
#else
// In an unnamed namespace: each kernel copy, compiled for its own instruction set, has its own
// types and operators, and no symbol of them is shared between copies (or with the library).
namespace {
namespace lanes8 {
#if defined(__AVX__)
constexpr int kWidth = 4;
#else
constexpr int kWidth = 2;
#endif
constexpr int kParts = 8 / kWidth;
using Hd = double __attribute__((vector_size(8 * kWidth)));
using Hl = std::int64_t __attribute__((vector_size(8 * kWidth)));
template <class V, class E>
struct LaneRef {  // v[i] = x on a lane
  V& v;
  int i;
  LaneRef& operator=(E x) {
    v.h[i / kWidth][i % kWidth] = x;
    return *this;
  }
  operator E() const { return v.h[i / kWidth][i % kWidth]; }
};
}  // namespace lanes8

struct Vec8l {
  lanes8::Hl h[lanes8::kParts];
  std::int64_t operator[](int i) const { return h[i / lanes8::kWidth][i % lanes8::kWidth]; }
  lanes8::LaneRef<Vec8l, std::int64_t> operator[](int i) { return {*this, i}; }
};
struct Vec8d {
  lanes8::Hd h[lanes8::kParts];
  double operator[](int i) const { return h[i / lanes8::kWidth][i % lanes8::kWidth]; }
  lanes8::LaneRef<Vec8d, double> operator[](int i) { return {*this, i}; }
};

// a OP b lane by lane, for two vectors or a vector and a scalar on either side; R is the
// result's type (T itself, or Vec8l for a comparison).
#define EGOMPC_LANES8_ELEMENTWISE(R, T, S, OP)                                          \
  static inline R operator OP(T a, T b) {                                               \
    R r;                                                                                \
    for (int p = 0; p < lanes8::kParts; ++p) r.h[p] = a.h[p] OP b.h[p];                 \
    return r;                                                                           \
  }                                                                                     \
  static inline R operator OP(T a, S b) {                                               \
    R r;                                                                                \
    for (int p = 0; p < lanes8::kParts; ++p) r.h[p] = a.h[p] OP b;                      \
    return r;                                                                           \
  }                                                                                     \
  static inline R operator OP(S a, T b) {                                               \
    R r;                                                                                \
    for (int p = 0; p < lanes8::kParts; ++p) r.h[p] = a OP b.h[p];                      \
    return r;                                                                           \
  }
#define EGOMPC_LANES8_BINARY(T, S, OP)                                                  \
  EGOMPC_LANES8_ELEMENTWISE(T, T, S, OP)                                                \
  static inline T& operator OP##=(T& a, T b) { return a = a OP b; }                     \
  static inline T& operator OP##=(T& a, S b) { return a = a OP b; }
#define EGOMPC_LANES8_COMPARE(T, S, OP) EGOMPC_LANES8_ELEMENTWISE(Vec8l, T, S, OP)
// OP a, or a OP k for a shift by k, lane by lane.
#define EGOMPC_LANES8_UNARY(T, OP)                                                      \
  static inline T operator OP(T a) {                                                    \
    T r;                                                                                \
    for (int p = 0; p < lanes8::kParts; ++p) r.h[p] = OP a.h[p];                        \
    return r;                                                                           \
  }
#define EGOMPC_LANES8_SHIFT(OP)                                                         \
  static inline Vec8l operator OP(Vec8l a, int k) {                                     \
    Vec8l r;                                                                            \
    for (int p = 0; p < lanes8::kParts; ++p) r.h[p] = a.h[p] OP k;                      \
    return r;                                                                           \
  }
EGOMPC_LANES8_BINARY(Vec8d, double, +)
EGOMPC_LANES8_BINARY(Vec8d, double, -)
EGOMPC_LANES8_BINARY(Vec8d, double, *)
EGOMPC_LANES8_BINARY(Vec8d, double, /)
EGOMPC_LANES8_BINARY(Vec8l, std::int64_t, +)
EGOMPC_LANES8_BINARY(Vec8l, std::int64_t, -)
EGOMPC_LANES8_BINARY(Vec8l, std::int64_t, &)
EGOMPC_LANES8_BINARY(Vec8l, std::int64_t, |)
EGOMPC_LANES8_COMPARE(Vec8d, double, <)
EGOMPC_LANES8_COMPARE(Vec8d, double, >)
EGOMPC_LANES8_COMPARE(Vec8d, double, <=)
EGOMPC_LANES8_COMPARE(Vec8d, double, >=)
EGOMPC_LANES8_COMPARE(Vec8l, std::int64_t, ==)
EGOMPC_LANES8_COMPARE(Vec8l, std::int64_t, <)
EGOMPC_LANES8_COMPARE(Vec8l, std::int64_t, >)
EGOMPC_LANES8_COMPARE(Vec8l, std::int64_t, <=)
EGOMPC_LANES8_UNARY(Vec8d, -)
EGOMPC_LANES8_UNARY(Vec8l, ~)
EGOMPC_LANES8_SHIFT(>>)
EGOMPC_LANES8_SHIFT(<<)
#undef EGOMPC_LANES8_ELEMENTWISE
#undef EGOMPC_LANES8_BINARY
#undef EGOMPC_LANES8_COMPARE
#undef EGOMPC_LANES8_UNARY
#undef EGOMPC_LANES8_SHIFT
template <class V>  // Vec8d or Vec8l
static inline V select(Vec8l m, V a, V b) {
  V r;
  for (int p = 0; p < lanes8::kParts; ++p) r.h[p] = m.h[p] ? a.h[p] : b.h[p];
  return r;
}
static inline Vec8d to_double(Vec8l v) {
  Vec8d r;
  for (int p = 0; p < lanes8::kParts; ++p) r.h[p] = __builtin_convertvector(v.h[p], lanes8::Hd);
  return r;
}
static inline Vec8l to_int64(Vec8d v) {
  Vec8l r;
  for (int p = 0; p < lanes8::kParts; ++p) r.h[p] = __builtin_convertvector(v.h[p], lanes8::Hl);
  return r;
}
}  // namespace
#endif

#if defined(__AVX512F__)
static inline Vec8d load8(const double* p) {
  Vec8d v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
static inline void store8(double* p, Vec8d v) { std::memcpy(p, &v, sizeof v); }
static inline Vec8l bits_of(Vec8d v) { return reinterpret_cast<Vec8l>(v); }
static inline Vec8d from_bits(Vec8l v) { return reinterpret_cast<Vec8d>(v); }
#else
// Part by part: one 64-byte copy went through the stack and stalled the reloads.
static inline Vec8d load8(const double* p) {
  Vec8d v;
  for (int q = 0; q < lanes8::kParts; ++q) std::memcpy(&v.h[q], p + q * lanes8::kWidth, sizeof v.h[q]);
  return v;
}
static inline void store8(double* p, Vec8d v) {
  for (int q = 0; q < lanes8::kParts; ++q) std::memcpy(p + q * lanes8::kWidth, &v.h[q], sizeof v.h[q]);
}
static inline Vec8l bits_of(Vec8d v) {
  Vec8l r;
  for (int q = 0; q < lanes8::kParts; ++q) r.h[q] = reinterpret_cast<lanes8::Hl>(v.h[q]);
  return r;
}
static inline Vec8d from_bits(Vec8l v) {
  Vec8d r;
  for (int q = 0; q < lanes8::kParts; ++q) r.h[q] = reinterpret_cast<lanes8::Hd>(v.h[q]);
  return r;
}
#endif

// D: Vec8d, or Vec4d for a half chunk; the same operations lane by lane, so the same bits.
template <class D>
[[gnu::always_inline]] static inline D exp_nonpositive(D x) {
  constexpr double kLowest = -708.0;
  constexpr double kRound = 0x1.8p52;  // adding it rounds to an integer held in the low bits
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 0.693145751953125, kLn2Lo = 1.42860682030941723212e-6;
  x = select(x < kLowest, D{} + kLowest, x);
  const D t = x * kLog2e + kRound;
  const D n = t - kRound;
  const D g = (x - n * kLn2Hi) - n * kLn2Lo;
  // Chebyshev fit of degree 11 (mpmath.chebyfit, error 3e-18): 1.0 ulp where Taylor to
  // degree 12 gave 1.4, one multiply-add less.
  constexpr double kPoly[] = {2.5110037605963777e-08, 2.763263963904103e-07, 2.755724091857897e-06,
                              2.4801485482328494e-05, 0.00019841269890047113, 0.0013888888952314775,
                              0.008333333333319601,   0.0416666666664881,     0.1666666666666668,
                              0.5000000000000019,     1.0,                    1.0};
  D p = D{} + kPoly[0];
  for (int k = 1; k < 12; ++k) p = p * g + kPoly[k];
  // 2^n: n sits in the low bits of t; move it, biased, into the exponent field.
  const auto bits = bits_of(t);
  std::int64_t round_bits;
  std::memcpy(&round_bits, &kRound, sizeof round_bits);
  const auto e = (bits - round_bits + 1023) << 52;
  return p * from_bits(e);
}

}  // namespace egompc::engine
