// exp(x) for x <= 0, eight values at a time, for the correlations of a prediction batch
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

using Vec8d = double __attribute__((vector_size(64)));
using Vec8l = std::int64_t __attribute__((vector_size(64)));

static inline Vec8d load8(const double* p) {
  Vec8d v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
static inline void store8(double* p, Vec8d v) { std::memcpy(p, &v, sizeof v); }

static inline Vec8d exp_nonpositive(Vec8d x) {
  constexpr double kLowest = -708.0;
  constexpr double kRound = 0x1.8p52;  // adding it rounds to an integer held in the low bits
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 0.693145751953125, kLn2Lo = 1.42860682030941723212e-6;
  x = x < kLowest ? Vec8d{} + kLowest : x;
  const Vec8d t = x * kLog2e + kRound;
  const Vec8d n = t - kRound;
  const Vec8d g = (x - n * kLn2Hi) - n * kLn2Lo;
  // Chebyshev fit of degree 11 (mpmath.chebyfit, error 3e-18): 1.0 ulp where Taylor to
  // degree 12 gave 1.4, one multiply-add less.
  constexpr double kPoly[] = {2.5110037605963777e-08, 2.763263963904103e-07, 2.755724091857897e-06,
                              2.4801485482328494e-05, 0.00019841269890047113, 0.0013888888952314775,
                              0.008333333333319601,   0.0416666666664881,     0.1666666666666668,
                              0.5000000000000019,     1.0,                    1.0};
  Vec8d p = Vec8d{} + kPoly[0];
  for (int k = 1; k < 12; ++k) p = p * g + kPoly[k];
  // 2^n: n sits in the low bits of t; move it, biased, into the exponent field.
  Vec8l bits;
  std::memcpy(&bits, &t, sizeof t);
  std::int64_t round_bits;
  std::memcpy(&round_bits, &kRound, sizeof round_bits);
  const Vec8l e = (bits - round_bits + 1023) << 52;
  Vec8d scale;
  std::memcpy(&scale, &e, sizeof scale);
  return p * scale;
}

}  // namespace egompc::engine
