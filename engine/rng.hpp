// The one source of randomness: a small seeded generator passed by reference, never global.
// Our own xoshiro256** and our own normal sampler, a ziggurat (not <random>'s distributions,
// whose output differs between standard libraries), so a scene and a seed give the same run,
// bit for bit.
#pragma once

#include <cmath>
#include <cstdint>

namespace egompc::engine {

class Rng {
public:
  explicit Rng(std::uint64_t seed = 1) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& s : state_) s = splitmix64(x);
  }

  // 64 uniformly distributed bits (xoshiro256**, Blackman & Vigna 2018).
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform on [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // Uniform on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; the tiny bias is irrelevant here).
  std::uint64_t below(std::uint64_t n) {
    __extension__ using u128 = unsigned __int128;
    return static_cast<std::uint64_t>((static_cast<u128>(next_u64()) * n) >> 64);
  }
  // Standard normal by the ziggurat method (Marsaglia & Tsang 2000, with Doornik's 2005
  // correction: the layer index and the uniform come from separate bits of one draw). In about
  // 99% of draws it costs one 64-bit draw, a table lookup and a compare; ARS draws d normals per
  // candidate, so this is on the EI search's hot path (the polar method cost a log per pair).
  double normal() {
    const Ziggurat& z = ziggurat();
    for (;;) {
      const std::uint64_t b = next_u64();
      const double u = 2.0 * (static_cast<double>(b >> 11) * 0x1.0p-53) - 1.0;  // (-1, 1), bits 11..63
      const unsigned i = static_cast<unsigned>(b & (Ziggurat::kLayers - 1));     // bits 0..6
      if (std::fabs(u) < z.ratio[i]) return u * z.x[i];                        // inside the layer's core
      if (i == 0) return normal_tail(Ziggurat::kR, u < 0.0);                     // the base strip's tail
      const double x = u * z.x[i];
      const double f0 = std::exp(-0.5 * (z.x[i] * z.x[i] - x * x));
      const double f1 = std::exp(-0.5 * (z.x[i + 1] * z.x[i + 1] - x * x));
      if (f1 + uniform() * (f0 - f1) < 1.0) return x;                          // under the density
    }
  }

private:
  // Layer edges x[0] > x[1] = R > ... > x[128] = 0 of 128 layers of equal area under
  // exp(-x^2 / 2), and ratio[i] = x[i+1] / x[i], computed once.
  struct Ziggurat {
    static constexpr unsigned kLayers = 128;
    static constexpr double kR = 3.442619855899;           // start of the tail
    static constexpr double kArea = 9.91256303526217e-3;   // area of each layer
    double x[kLayers + 1];
    double ratio[kLayers];
    Ziggurat() {
      double f = std::exp(-0.5 * kR * kR);
      x[0] = kArea / f;
      x[1] = kR;
      x[kLayers] = 0.0;
      for (unsigned i = 2; i < kLayers; ++i) {
        x[i] = std::sqrt(-2.0 * std::log(kArea / x[i - 1] + f));
        f = std::exp(-0.5 * x[i] * x[i]);
      }
      for (unsigned i = 0; i < kLayers; ++i) ratio[i] = x[i + 1] / x[i];
    }
  };
  static const Ziggurat& ziggurat() {
    static const Ziggurat z;
    return z;
  }
  // Beyond |x| = r (Marsaglia 1964).
  double normal_tail(double r, bool negative) {
    double x, y;
    do {
      x = std::log(1.0 - uniform()) / r;
      y = std::log(1.0 - uniform());
    } while (-2.0 * y < x * x);
    return negative ? x - r : r - x;
  }

  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  std::uint64_t state_[4]{};
};

}  // namespace egompc::engine
