// The one source of randomness: a small seeded generator passed by reference, never global.
// Our own xoshiro256** and our own normal sampler, a ziggurat (not <random>'s distributions,
// whose output differs between standard libraries), so a scene and a seed give the same run,
// bit for bit.
#pragma once

#include <cmath>
#include <cstddef>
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
  std::uint64_t next_u64() { return advance(state_[0], state_[1], state_[2], state_[3]); }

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
  // 97% of draws it costs one 64-bit draw, a table lookup and a compare; ARS draws d normals per
  // candidate, so this is on the EI search's hot path (the polar method cost a log per pair).
  double normal() {
    double x;
    fill_normal(&x, 1);
    return x;
  }
  // `count` normals, the same values as `count` calls of normal(). The state is kept in locals
  // for the loop: through state_, GCC merges its four stores into one vector store that the
  // next draw's scalar loads cannot forward from. Measured: 3.2 ns per draw here, 7 ns per
  // normal() call; draw in batches on hot paths.
  void fill_normal(double* out, std::size_t count) {
    const Ziggurat& z = ziggurat();
    std::uint64_t s0 = state_[0], s1 = state_[1], s2 = state_[2], s3 = state_[3];
    const auto uniform01 = [&] { return static_cast<double>(advance(s0, s1, s2, s3) >> 11) * 0x1.0p-53; };
    for (std::size_t k = 0; k < count; ++k) {
      for (;;) {
        const std::uint64_t b = advance(s0, s1, s2, s3);
        const double u = 2.0 * (static_cast<double>(b >> 11) * 0x1.0p-53) - 1.0;  // [-1, 1), bits 11..63
        const unsigned i = static_cast<unsigned>(b & (Ziggurat::kLayers - 1));     // bits 0..6
        if (std::fabs(u) < z.ratio[i]) {                                           // inside the layer's core
          out[k] = u * z.x[i];
          break;
        }
        if (i == 0) {  // the base strip's tail, beyond R (Marsaglia 1964)
          double x, y;
          do {
            x = std::log(1.0 - uniform01()) / Ziggurat::kR;
            y = std::log(1.0 - uniform01());
          } while (-2.0 * y < x * x);
          out[k] = u < 0.0 ? x - Ziggurat::kR : Ziggurat::kR - x;
          break;
        }
        const double x = u * z.x[i];  // the wedge: accept under the density
        const double f0 = std::exp(-0.5 * (z.x[i] * z.x[i] - x * x));
        const double f1 = std::exp(-0.5 * (z.x[i + 1] * z.x[i + 1] - x * x));
        if (f1 + uniform01() * (f0 - f1) < 1.0) {
          out[k] = x;
          break;
        }
      }
    }
    state_[0] = s0;
    state_[1] = s1;
    state_[2] = s2;
    state_[3] = s3;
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
  static std::uint64_t advance(std::uint64_t& s0, std::uint64_t& s1, std::uint64_t& s2, std::uint64_t& s3) {
    const std::uint64_t result = rotl(s1 * 5, 7) * 9;
    const std::uint64_t t = s1 << 17;
    s2 ^= s0;
    s3 ^= s1;
    s1 ^= s2;
    s0 ^= s3;
    s2 ^= t;
    s3 = rotl(s3, 45);
    return result;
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
