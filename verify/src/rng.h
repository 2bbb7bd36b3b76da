// verify/src/rng.h — the deterministic random stream of the verify/ generators.
//
// splitmix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators", 2014):
// a stream is a function of (seed, index, stream tag) alone, so a case is reproduced from its
// class, seed and index on every machine. No std:: distribution is used (their output differs
// between standard libraries); doubles are the top 53 bits of a draw.
#pragma once

#include <cstdint>

namespace nusselt::verify {

inline constexpr std::uint64_t kSplitMixGolden = 0x9e3779b97f4a7c15ULL;

constexpr std::uint64_t SplitMix(std::uint64_t z) {
  z += kSplitMixGolden;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class SplitMixStream {
 public:
  SplitMixStream(std::uint64_t seed, std::uint64_t index, std::uint64_t stream)
      : state_(SplitMix(SplitMix(seed ^ SplitMix(stream)) ^
                        SplitMix(index ^ 0x5851f42d4c957f2dULL))) {}
  std::uint64_t Next() {
    state_ += kSplitMixGolden;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), a multiple of 2^-53.
  double Unit() { return static_cast<double>(Next() >> 11) * 0x1p-53; }
  // Uniform in [-1, 1) on the grid 2^-52 (exact).
  double Sym() { return 2.0 * Unit() - 1.0; }
  double Range(double lo, double hi) {
    const double u = Unit();
    return lo + u * (hi - lo);
  }
  // Uniform integer in [lo, hi] (the modulo bias, below 2^-32 for these spans, is irrelevant).
  int Int(int lo, int hi) {
    const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1);
    return lo + static_cast<int>(Next() % span);
  }
  bool Chance(int num, int den) { return Int(0, den - 1) < num; }
  template <class T, std::size_t N>
  const T& Pick(const T (&a)[N]) {
    return a[Next() % N];
  }

 private:
  std::uint64_t state_;
};

}  // namespace nusselt::verify
