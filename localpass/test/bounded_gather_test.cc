// localpass/test/bounded_gather_test.cc — the error-bounded pass against the exact pass over the
// same octree (octree::Gather, itself checked against brute force in octree_test.cc): tolerance 0
// is exact to 1e-12; the guaranteed rule with the conservative bound stays within T of exact
// at every point (the header's theorem), and no conservative bound is ever exceeded.
#include "nusselt/localpass/bounded_gather.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "nusselt/octree/gather.h"
#include "nusselt/octree/radiosity.h"
#include "nusselt/robust/error.h"
#include "nusselt/test_support/shapes.h"

namespace nusselt::localpass {
namespace {

using test_support::BoxQuads;

// A closed room with furniture (occluders between points and the lamps) and two lamps of
// different colours, lit by the global pass.
scene::Scene Room() {
  scene::Scene s;
  s.source = "test:bounded-room";
  s.materials.push_back(scene::Material{"wall", Vec3(0.7, 0.6, 0.5), Vec3(0.0), false, {}});
  s.materials.push_back(scene::Material{"lamp", Vec3(0.1), Vec3(10.0, 9.0, 8.0), false, {}});
  s.materials.push_back(scene::Material{"wood", Vec3(0.5, 0.3, 0.1), Vec3(0.0), false, {}});
  s.materials.push_back(scene::Material{"blue", Vec3(0.1), Vec3(0.5, 1.0, 3.0), false, {}});
  const auto add = [&](const std::vector<std::vector<Vec3>>& quads, int m) {
    for (const auto& q : quads) s.faces.push_back(scene::Face{q, m, {}});
  };
  add(BoxQuads(Vec3(0.0), Vec3(4.0, 3.0, 2.5), true, 3, 2), 0);
  add(BoxQuads(Vec3(0.3, 0.0, 0.0), Vec3(1.3, 0.45, 0.8), false), 2);
  add(BoxQuads(Vec3(2.0, 0.0, 0.0), Vec3(2.7, 1.9, 0.35), false), 2);
  add(BoxQuads(Vec3(1.5, 1.0, 1.0), Vec3(2.5, 1.1, 1.6), false), 2);  // a floating shelf
  add(BoxQuads(Vec3(1.9, 2.9, 1.1), Vec3(2.3, 2.95, 1.4), false), 1);
  add(BoxQuads(Vec3(3.6, 0.2, 2.2), Vec3(3.9, 0.5, 2.45), false), 3);
  return s;
}

struct Lit {
  scene::Scene scene;
  std::shared_ptr<const octree::Octree> tree;
};

const Lit& LitRoom() {
  static const Lit lit = [] {
    Lit l;
    l.scene = Room();
    octree::OctreeParams p;
    p.max_patch_size = 0.5;
    p.energy_threshold = 0.5;
    p.max_level = 5;
    const octree::Octree built = octree::Octree::Build(l.scene, p);
    octree::RadiosityOptions ro;
    ro.threads = 2;
    ro.tolerance = 1e-6;
    const octree::RadiositySolution sol = octree::SolveRadiosity(built, ro);
    l.tree = std::make_shared<const octree::Octree>(built.Rebuilt(sol.radiosity));
    return l;
  }();
  return lit;
}

// Random points on the room's inner surfaces (floor, walls, the furniture tops), normal inwards.
std::vector<std::pair<Vec3, Vec3>> Points(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.02, 0.98);
  std::vector<std::pair<Vec3, Vec3>> out;
  for (int i = 0; i < count; ++i) {
    switch (i % 5) {
      case 0:
        out.emplace_back(Vec3(4 * u(rng), 0.0, 2.5 * u(rng)), Vec3(0, 1, 0));
        break;
      case 1:
        out.emplace_back(Vec3(0.0, 3 * u(rng), 2.5 * u(rng)), Vec3(1, 0, 0));
        break;
      case 2:
        out.emplace_back(Vec3(4 * u(rng), 3 * u(rng), 2.5), Vec3(0, 0, -1));
        break;
      case 3:
        out.emplace_back(Vec3(0.3 + u(rng), 0.45, 0.8 * u(rng)), Vec3(0, 1, 0));
        break;
      default:
        out.emplace_back(Vec3(4 * u(rng), 3.0, 2.5 * u(rng)), Vec3(0, -1, 0));
        break;
    }
  }
  return out;
}

std::string Where(const Vec3& x, const Vec3& n) {
  char b[160];
  std::snprintf(b, sizeof b, "x = (%.17g, %.17g, %.17g), n = (%g, %g, %g)", x.x, x.y, x.z, n.x, n.y,
                n.z);
  return b;
}

TEST(BoundedGather, ToleranceZeroIsTheExactPass) {
  const Lit& lit = LitRoom();
  for (const auto kind : {octree::BoundKind::kConservative, octree::BoundKind::kEq8}) {
    for (const auto stop : {StopRule::kGuaranteed, StopRule::kPaper}) {
      BoundedOptions o;
      o.tolerance = 0.0;
      o.bound = kind;
      o.stop = stop;
      for (const auto& [x, n] : Points(6, 11)) {
        const octree::GatherResult exact = octree::Gather(*lit.tree, x, n);
        const BoundedResult r = BoundedIrradiance(*lit.tree, x, n, o);
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(r.H[k], exact.H[k], 1e-12 * exact.H[k]) << Where(x, n);
        }
        EXPECT_TRUE(r.fully_covered || r.exhausted) << Where(x, n);
      }
    }
  }
}

TEST(BoundedGather, GuaranteedStopIsWithinTolerance) {
  const Lit& lit = LitRoom();
  for (const double t : {0.05, 0.2, 0.5}) {
    BoundedOptions o;
    o.tolerance = t;
    o.bound = octree::BoundKind::kConservative;
    o.stop = StopRule::kGuaranteed;
    double worst = 0.0;
    std::size_t projected = 0, exact_projected = 0;
    for (const auto& [x, n] : Points(40, 23)) {
      const octree::GatherResult exact = octree::Gather(*lit.tree, x, n);
      const BoundedResult r = BoundedIrradiance(*lit.tree, x, n, o);
      EXPECT_EQ(r.bound_violations, 0u) << Where(x, n);
      for (int k = 0; k < 3; ++k) {
        // The theorem: |H - H_exact| <= T H_exact; 1e-12 relative for the measurement.
        const double err = std::fabs(r.H[k] - exact.H[k]);
        EXPECT_LE(err, (t + 1e-12) * exact.H[k]) << "T = " << t << ", " << Where(x, n);
        // The interval contains the exact value.
        EXPECT_LE(r.H_proj[k], exact.H[k] * (1 + 1e-12)) << Where(x, n);
        EXPECT_GE(r.H_proj[k] + r.remaining[k], exact.H[k] * (1 - 1e-12)) << Where(x, n);
        if (exact.H[k] > 0.0) worst = std::max(worst, err / exact.H[k]);
      }
      projected += r.patches_projected;
      exact_projected += exact.patches_projected;
    }
    EXPECT_GT(worst, 0.0) << "T = " << t << ": the pass never stopped early (nothing tested)";
    RecordProperty("worst_relative_error_T" + std::to_string(t), std::to_string(worst));
    (void)projected;
    (void)exact_projected;
  }
}

TEST(BoundedGather, PaperRuleRunsAndReportsItsFigures) {
  const Lit& lit = LitRoom();
  BoundedOptions o;
  o.tolerance = 0.2;
  o.bound = octree::BoundKind::kEq8;
  o.stop = StopRule::kPaper;
  for (const auto& [x, n] : Points(10, 5)) {
    const BoundedResult r = BoundedIrradiance(*lit.tree, x, n, o);
    EXPECT_GE(r.bound_total, r.bound_projected);
    EXPECT_GE(r.H.x, r.H_proj.x);
    EXPECT_TRUE(std::isfinite(r.H.x));
  }
}

TEST(BoundedGather, BadTolerance) {
  const Lit& lit = LitRoom();
  BoundedOptions o;
  o.tolerance = -0.1;
  EXPECT_THROW(BoundedIrradiance(*lit.tree, Vec3(1, 0, 1), Vec3(0, 1, 0), o), Error);
  o.tolerance = NAN;
  EXPECT_THROW(BoundedGather(lit.tree, o), Error);
  o.tolerance = INFINITY;
  EXPECT_THROW(BoundedGather(lit.tree, o), Error);
}

}  // namespace
}  // namespace nusselt::localpass
