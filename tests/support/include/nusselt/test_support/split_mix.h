// nusselt/test_support/split_mix.h — the one deterministic random stream of the tests,
// harnesses, generators and benchmarks (test-only: not part of the installed library).
//
// splitmix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", 2014).
// A stream is a function of its start state alone: SplitMix64(seed) for a test's own stream, or
// SplitMix64(seed, index, tag) for the case generators of verify/, where a case is reproduced
// from its class, seed and index on every machine (the tag keeps the streams of different
// generators apart). No std:: distribution is used (their output differs between standard
// libraries); doubles are the top 53 bits of a draw, so every value below is exact.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace nusselt::test_support {

inline constexpr std::uint64_t kSplitMixGolden = 0x9e3779b97f4a7c15ULL;

// The splitmix64 output function of the state z + golden.
constexpr std::uint64_t SplitMix(std::uint64_t z) {
  z += kSplitMixGolden;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class SplitMix64 {
 public:
  // The stream whose first draw is SplitMix(state).
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  // The stream of case `index` of a generator tagged `tag` under `seed`.
  SplitMix64(std::uint64_t seed, std::uint64_t index, std::uint64_t tag)
      : state_(SplitMix(SplitMix(seed ^ SplitMix(tag)) ^ SplitMix(index ^ 0x5851f42d4c957f2dULL))) {
  }

  std::uint64_t Next() {
    const std::uint64_t z = SplitMix(state_);
    state_ += kSplitMixGolden;
    return z;
  }
  // Uniform in [0, 1), a multiple of 2^-53.
  double Unit() { return static_cast<double>(Next() >> 11) * 0x1p-53; }
  // Uniform in [-1, 1) on the grid 2^-52 (exact).
  double Sym() { return 2.0 * Unit() - 1.0; }
  // Uniform in [lo, hi) up to the rounding of lo + u (hi - lo).
  double Range(double lo, double hi) {
    const double u = Unit();
    return lo + u * (hi - lo);
  }
  // Log-uniform in [lo, hi) (lo > 0), up to rounding.
  double LogRange(double lo, double hi) { return std::exp(Range(std::log(lo), std::log(hi))); }
  // Uniform integer in [lo, hi] (the modulo bias, below 2^-32 for spans below 2^32, is irrelevant).
  int Int(int lo, int hi) {
    const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1);
    return lo + static_cast<int>(Next() % span);
  }
  // True with probability num / den.
  bool Chance(int num, int den) { return Int(0, den - 1) < num; }
  template <class T, std::size_t N>
  const T& Pick(const T (&a)[N]) {
    return a[Next() % N];
  }

 private:
  std::uint64_t state_;
};

}  // namespace nusselt::test_support
