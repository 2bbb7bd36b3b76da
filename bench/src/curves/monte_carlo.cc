// bench/src/curves/monte_carlo.cc — the Monte Carlo gather (monte_carlo.h).
#include "monte_carlo.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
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
  const double size = std::max({extent.x, extent.y, extent.z, 1e-300});
  tmin_ = kSelfHitT * size;

  // The coincident patches of lower rank (monte_carlo.h, "Coplanar faces"). Each patch's plane is
  // (m, d): m its normal turned so that its first component of magnitude > 1/2 is positive (a unit
  // vector has one; nearly equal or opposite normals pick the same one and agree on its sign),
  // d = m . centre. Patches are swept in increasing d; pairs within the tolerance in d, with
  // normals within it and overlapping boxes, from different faces, are coincident.
  const std::vector<octree::Patch>& patches = octree_->patches();
  const std::size_t count = patches.size();
  const double tol = 0x1.0p-40 * size;
  struct Plane {
    Vec3 m{0.0}, lo{0.0}, hi{0.0};
    double d = 0.0;
  };
  std::vector<Plane> planes(count);
  for (std::size_t i = 0; i < count; ++i) {
    const octree::Patch& p = patches[i];
    Plane& pl = planes[i];
    pl.m = p.normal;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(pl.m[k]) > 0.5) {
        if (pl.m[k] < 0.0) pl.m = -pl.m;
        break;
      }
    }
    pl.d = glm::dot(pl.m, p.centre);
    pl.lo = Vec3(INFINITY);
    pl.hi = Vec3(-INFINITY);
    for (const Vec3& v : p.vertices) {
      pl.lo = glm::min(pl.lo, v);
      pl.hi = glm::max(pl.hi, v);
    }
  }
  std::vector<int> order(count);
  for (std::size_t i = 0; i < count; ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return planes[static_cast<std::size_t>(a)].d < planes[static_cast<std::size_t>(b)].d;
  });
  coincident_.assign(count, {});
  for (std::size_t a = 0; a < count; ++a) {
    const auto i = static_cast<std::size_t>(order[a]);
    for (std::size_t b = a + 1; b < count; ++b) {
      const auto j = static_cast<std::size_t>(order[b]);
      if (planes[j].d - planes[i].d > tol) break;
      if (patches[i].face == patches[j].face) continue;
      if (glm::dot(planes[i].m, planes[j].m) < 1.0 - 0x1.0p-40) continue;
      bool overlap = true;
      for (int k = 0; k < 3; ++k) {
        overlap = overlap && planes[i].lo[k] <= planes[j].hi[k] + tol &&
                  planes[j].lo[k] <= planes[i].hi[k] + tol;
      }
      if (!overlap) continue;
      // Ranks are the scene faces (different here): the higher-ranked one lists the other.
      if (patches[i].face < patches[j].face) {
        coincident_[j].push_back(static_cast<int>(i));
      } else {
        coincident_[i].push_back(static_cast<int>(j));
      }
    }
  }
  for (std::vector<int>& list : coincident_) {
    std::sort(list.begin(), list.end(), [&](int a, int b) {
      const int fa = patches[static_cast<std::size_t>(a)].face,
                fb = patches[static_cast<std::size_t>(b)].face;
      return fa != fb ? fa < fb : a < b;
    });
  }
}

bool MonteCarloGather::Contains(int p, const Vec3& q) const {
  const octree::Patch& patch = octree_->patches()[static_cast<std::size_t>(p)];
  // Project along the normal's largest axis onto the other two (u, v); crossing-number test.
  const Vec3 a = glm::abs(patch.normal);
  const int drop = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  const std::vector<Vec3>& poly = patch.vertices;
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec3 &pi = poly[i], &pj = poly[j];
    if ((pi[v] > q[v]) != (pj[v] > q[v])) {
      const double cross = pi[u] + (q[v] - pi[v]) * (pj[u] - pi[u]) / (pj[v] - pi[v]);
      if (q[u] < cross) inside = !inside;
    }
  }
  return inside;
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
    // Behind coincident faces the lowest rank containing the hit point is seen (monte_carlo.h).
    int face = hit->face;
    bool front = hit->front;
    for (int c : coincident_[static_cast<std::size_t>(face)]) {
      if (Contains(c, hit->x)) {
        face = c;
        front = glm::dot(w, patches[static_cast<std::size_t>(c)].normal) < 0.0;
        break;
      }
    }
    const octree::Patch& p = patches[static_cast<std::size_t>(face)];
    sum += front ? p.radiosity.front : p.radiosity.back;
  }
  localpass::GatherResult g;
  g.H = sum / static_cast<double>(rays_);
  g.stats.covered = static_cast<double>(hits) / rays_;
  g.stats.fully_covered = hits == rays_;
  return g;
}

}  // namespace nusselt::bench
