// bench/src/curves/monte_carlo.cc — the Monte Carlo gather (monte_carlo.h).
#include "monte_carlo.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <glm/common.hpp>
#include <numbers>
#include <vector>

#include "nusselt/robust/error.h"
#include "nusselt/scene/scene.h"

namespace nusselt::bench {
namespace {

// SplitMix64 finaliser (Steele, Lea and Flood 2014): a bijective mix of a 64-bit word.
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A double in [0, 1) from the top 53 bits.
double Unit(std::uint64_t z) { return static_cast<double>(z >> 11) * 0x1.0p-53; }

std::uint64_t HashPoint(const Vec3& x, const Vec3& n, std::uint64_t seed) {
  std::uint64_t h = Mix(seed);
  for (double c : {x.x, x.y, x.z, n.x, n.y, n.z}) h = Mix(h ^ std::bit_cast<std::uint64_t>(c));
  return h;
}

}  // namespace

MonteCarloGather::MonteCarloGather(std::shared_ptr<const octree::Octree> octree, int rays,
                                   std::uint64_t seed)
    : octree_(std::move(octree)), rays_(rays), seed_(seed) {
  m_ = static_cast<int>(std::lround(std::sqrt(static_cast<double>(std::max(rays, 0)))));
  if (rays < 1 || m_ * m_ != rays) {
    throw Error(ErrorCode::kBadOption,
                "Monte Carlo rays per point must be a square m^2 >= 1 (the " +
                    std::to_string(rays) + " given is not): the strata are an m x m grid");
  }
  std::vector<scene::Face> faces;
  faces.reserve(octree_->patches().size());
  Vec3 lo(INFINITY), hi(-INFINITY);
  for (const octree::Patch& p : octree_->patches()) {
    faces.push_back(scene::Face{p.vertices, -1, {}});
    for (const Vec3& v : p.vertices) {
      lo = glm::min(lo, v);
      hi = glm::max(hi, v);
    }
  }
  raycaster_ = std::make_unique<localpass::Raycaster>(faces);
  const Vec3 extent = faces.empty() ? Vec3(1.0) : hi - lo;
  tmin_ = kSelfHitT * std::max({extent.x, extent.y, extent.z, 1e-300});
}

Vec3 MonteCarloGather::Direction(const Vec3& n, int m, int i, int j, double ju, double jv) {
  // Jittered point of stratum (i, j), mapped to [-1, 1]^2.
  const double a = 2.0 * (i + ju) / m - 1.0, b = 2.0 * (j + jv) / m - 1.0;
  // Concentric map (Shirley and Chiu 1997): squares of the grid go to rings of equal area.
  double r = 0.0, phi = 0.0;
  if (a != 0.0 || b != 0.0) {
    constexpr double kQuarter = std::numbers::pi / 4.0;
    if (std::abs(a) > std::abs(b)) {
      r = a;
      phi = kQuarter * (b / a);
    } else {
      r = b;
      phi = 2.0 * kQuarter - kQuarter * (a / b);
    }
  }
  const double dx = r * std::cos(phi), dy = r * std::sin(phi);
  const double dz = std::sqrt(std::max(0.0, 1.0 - dx * dx - dy * dy));
  // Orthonormal basis of n (Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin 2017).
  const double sign = std::copysign(1.0, n.z);
  const double p = -1.0 / (sign + n.z), q = n.x * n.y * p;
  const Vec3 t(1.0 + sign * n.x * n.x * p, sign * q, -sign * n.x);
  const Vec3 bt(q, sign + n.y * n.y * p, -n.y);
  return dx * t + dy * bt + dz * n;
}

localpass::GatherResult MonteCarloGather::Irradiance(const Vec3& x, const Vec3& n,
                                                     int /*face*/) const {
  const std::uint64_t h = HashPoint(x, n, seed_);
  const std::vector<octree::Patch>& patches = octree_->patches();
  Vec3 sum(0.0);
  int hits = 0;
  for (int k = 0; k < rays_; ++k) {
    const std::uint64_t r = Mix(h + 2 * static_cast<std::uint64_t>(k));
    const std::uint64_t s = Mix(h + 2 * static_cast<std::uint64_t>(k) + 1);
    const Vec3 w = Direction(n, m_, k % m_, k / m_, Unit(r), Unit(s));
    const std::optional<localpass::Hit> hit = raycaster_->Intersect(x, w, tmin_);
    if (!hit) continue;
    ++hits;
    const octree::Patch& p = patches[static_cast<std::size_t>(hit->face)];
    sum += hit->front ? p.radiosity.front : p.radiosity.back;
  }
  localpass::GatherResult g;
  g.H = sum / static_cast<double>(rays_);
  g.stats.covered = static_cast<double>(hits) / rays_;
  g.stats.fully_covered = hits == rays_;
  return g;
}

}  // namespace nusselt::bench
