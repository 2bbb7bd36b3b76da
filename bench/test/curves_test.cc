// bench/test/curves_test.cc — the Monte Carlo gather against closed forms and the exact gather,
// and the error statistics of `nusselt-bench curves` against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <memory>
#include <numbers>
#include <vector>

#include "curves/error_stats.h"
#include "curves/monte_carlo.h"
#include "nusselt/octree/gather.h"
#include "nusselt/octree/octree.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/test_support/shapes.h"

namespace nusselt::bench {
namespace {

using test_support::BoxQuads;

// A closed box [0, 2] x [0, 1.5] x [0, 1] seen from inside; the +y face (the ceiling) emits E.
scene::Scene Box(double e) {
  scene::Scene s;
  s.source = "test:box";
  s.materials.push_back(scene::Material{"wall", Vec3(0.5), Vec3(0.0), false, {}});
  s.materials.push_back(scene::Material{"lamp", Vec3(0.0), Vec3(e, e, e), false, {}});
  const auto quads = BoxQuads(Vec3(0.0), Vec3(2.0, 1.5, 1.0), true, 2, 2);
  for (std::size_t i = 0; i < quads.size(); ++i) {
    // Faces come -x, +x, -y, +y, -z, +z with 4 quads each: +y is quads 12..15.
    s.faces.push_back(scene::Face{quads[i], i >= 12 && i < 16 ? 1 : 0, {}});
  }
  return s;
}

std::shared_ptr<const octree::Octree> Lit(const scene::Scene& s) {
  octree::OctreeParams p;
  p.max_patch_size = 0.6;
  p.max_level = 5;
  return std::make_shared<const octree::Octree>(octree::Octree::Build(s, p));
}

TEST(MonteCarloDirections, UnitCosWeightedAndStratified) {
  // Under the density cos(theta) / pi, E[cos theta] = integral cos^2 / pi dw = 2/3 and
  // E[cos^2 theta] = 1/2; 4096 stratified samples with any jitter reproduce both to well under
  // 1e-3 (the stratified error of a smooth integrand falls like N^-3/4 or faster).
  const Vec3 n = glm::normalize(Vec3(0.3, -0.8, 0.52));
  const int m = 64;
  double c1 = 0.0, c2 = 0.0;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const double ju = std::fmod(0.618 * (i * m + j), 1.0),
                   jv = std::fmod(0.414 * (j * m + i), 1.0);
      const Vec3 w = MonteCarloGather::Direction(n, m, i, j, ju, jv);
      ASSERT_NEAR(glm::length(w), 1.0, 1e-12) << i << " " << j;
      const double c = glm::dot(w, n);
      ASSERT_GE(c, -1e-15) << i << " " << j;
      c1 += c;
      c2 += c * c;
    }
  }
  EXPECT_NEAR(c1 / (m * m), 2.0 / 3.0, 1e-3);
  EXPECT_NEAR(c2 / (m * m), 0.5, 1e-3);
  // The basis works for normals along -z, where the branch of the sign flips.
  const Vec3 w = MonteCarloGather::Direction(Vec3(0, 0, -1), 2, 1, 1, 0.5, 0.5);
  EXPECT_LT(w.z, 0.0);
}

TEST(MonteCarloGather, ConstantRadiosityIsExactInAClosedBox) {
  // Every ray from inside a closed box meets a patch; with B = 1 on every front side the
  // estimate is exactly 1 (a miss or a self-hit would read 0 or the wrong side).
  const scene::Scene s = Box(1.0);
  auto o = std::make_shared<octree::Octree>(octree::Octree::Build(s, {0.6, 1.0, 5}));
  std::vector<scene::SideRadiosity> b(o->patches().size(), {Vec3(1.0), Vec3(0.0)});
  o->Rebound(b);
  const MonteCarloGather mc(o, 256);
  for (const Vec3& x : {Vec3(1.0, 0.0, 0.5), Vec3(0.0, 0.75, 0.25), Vec3(0.7, 0.9, 0.33)}) {
    const Vec3 n = x.y == 0.0 ? Vec3(0, 1, 0) : x.x == 0.0 ? Vec3(1, 0, 0) : Vec3(0, 0, 1);
    const localpass::GatherResult g = mc.Irradiance(x, n, -1);
    EXPECT_EQ(g.H, Vec3(1.0)) << x.x << " " << x.y << " " << x.z;
    EXPECT_EQ(g.stats.covered, 1.0);
  }
}

TEST(MonteCarloGather, AgreesWithTheExactGatherWithinItsStatisticalError) {
  // The lamp's form factor p from a floor point: the estimate of E p from N rays reading E or 0
  // has a standard deviation at most E sqrt(p (1 - p) / N) (stratification only lowers it); the
  // check allows 5 of them (a chance below 1e-6 for an unbiased estimator to fail).
  const double e = 3.0;
  const auto o = Lit(Box(e));
  const int n_rays = 4096;
  const MonteCarloGather mc(o, n_rays);
  for (const Vec3& x : {Vec3(1.0, 0.0, 0.5), Vec3(0.3, 0.0, 0.2), Vec3(0.0, 0.4, 0.6)}) {
    const Vec3 n = x.y == 0.0 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
    const double exact = octree::Gather(*o, x, n).H.x;
    const double p = exact / e;
    ASSERT_GT(p, 0.05);
    const double sigma = e * std::sqrt(p * (1.0 - p) / n_rays);
    EXPECT_NEAR(mc.Irradiance(x, n, -1).H.x, exact, 5.0 * sigma) << x.x << " " << x.y << " " << x.z;
  }
  // Deterministic: the same point gives the same estimate.
  EXPECT_EQ(mc.Irradiance(Vec3(1.0, 0.0, 0.5), Vec3(0, 1, 0), -1).H,
            mc.Irradiance(Vec3(1.0, 0.0, 0.5), Vec3(0, 1, 0), -1).H);
}

// Form factor from a differential area to a parallel rectangle a x b whose corner lies on the
// area's normal at distance h (Howell's catalogue, configuration B-3):
//   F = 1/(2 pi) [A/sqrt(1+A^2) atan(B/sqrt(1+A^2)) + B/sqrt(1+B^2) atan(A/sqrt(1+B^2))],
// A = a/h, B = b/h.
double CornerRectangleFormFactor(double a, double b, double h) {
  const double A = a / h, B = b / h, sa = std::sqrt(1.0 + A * A), sb = std::sqrt(1.0 + B * B);
  return (A / sa * std::atan(B / sa) + B / sb * std::atan(A / sb)) / (2.0 * std::numbers::pi);
}

// The square of half-side r centred at (cx, cy) in the plane z = h, facing -z.
std::vector<Vec3> SquareFacingDown(double cx, double cy, double r, double h) {
  return {Vec3(cx - r, cy - r, h), Vec3(cx - r, cy + r, h), Vec3(cx + r, cy + r, h),
          Vec3(cx + r, cy - r, h)};
}

TEST(MonteCarloGather, CoplanarFacesShowTheLowerRankAsTheExactPassDoes) {
  // A rug on a floor, upside down: two coplanar squares facing down at height h over x, the
  // small "rug" (face 0) inside the large "floor" (face 1). Among coplanar faces the lower rank
  // (the scene face index) is in front (scene/exact_scene.h), so x sees the rug's B where the
  // rug is and the floor's around it:
  //   H.x = F(rug), H.y = F(floor) - F(rug), H.z = 0 (rug B = (1, 0, 0), floor B = (0, 1, 0)),
  // F of a centred square = 4 corner rectangles (CornerRectangleFormFactor). The two faces'
  // triangles differ, so the ray caster's t of the same point differs by rounding between them
  // and its "lower t wins" picked either face at random behind the rug: the estimate of H.x
  // came out 8 % low here (15 sigma), 40 % behind the living room's rug. Each channel reads 1 or 0
  // per ray, so its standard deviation is at most sqrt(p (1 - p) / N); the check allows 5 of them
  // (a chance below 1e-6 to fail for an unbiased estimator).
  const double h = 0.7, cx = 0.1, cy = 0.2, r_rug = 0.45, r_floor = 1.3;
  scene::Scene s;
  s.source = "test:rug";
  s.materials.push_back(scene::Material{"rug", Vec3(0.0), Vec3(0.0), false, {}});
  s.faces.push_back(scene::Face{SquareFacingDown(cx, cy, r_rug, h), 0, {}});
  s.faces.push_back(scene::Face{SquareFacingDown(cx, cy, r_floor, h), 0, {}});
  octree::OctreeParams p;
  p.max_patch_size = 0.6;
  p.max_level = 5;
  auto o = std::make_shared<octree::Octree>(octree::Octree::Build(s, p));
  std::vector<scene::SideRadiosity> b;
  for (const octree::Patch& q : o->patches()) {
    b.push_back({q.face == 0 ? Vec3(1, 0, 0) : Vec3(0, 1, 0), Vec3(0.0)});
  }
  o->Rebound(b);
  const Vec3 x(cx, cy, 0.0), n(0, 0, 1);
  const double f_rug = 4.0 * CornerRectangleFormFactor(r_rug, r_rug, h);
  const double f_floor = 4.0 * CornerRectangleFormFactor(r_floor, r_floor, h);
  const Vec3 expected(f_rug, f_floor - f_rug, 0.0);
  // The exact pass (an independent check of the reference rule on the same octree).
  const Vec3 exact = octree::Gather(*o, x, n).H;
  EXPECT_NEAR(exact.x, expected.x, 1e-9);
  EXPECT_NEAR(exact.y, expected.y, 1e-9);
  const int n_rays = 65536;
  const Vec3 h_mc = MonteCarloGather(o, n_rays).Irradiance(x, n, -1).H;
  for (int c = 0; c < 2; ++c) {
    const double sigma = std::sqrt(expected[c] * (1.0 - expected[c]) / n_rays);
    EXPECT_NEAR(h_mc[c], expected[c], 5.0 * sigma) << "channel " << c;
  }
  EXPECT_EQ(h_mc.z, 0.0);
}

TEST(MonteCarloGather, RefusesARayCountThatIsNotASquare) {
  const auto o = Lit(Box(1.0));
  EXPECT_THROW(MonteCarloGather(o, 8), Error);
  EXPECT_THROW(MonteCarloGather(o, 0), Error);
  EXPECT_NO_THROW(MonteCarloGather(o, 9));
}

TEST(ErrorStats, RelativeErrorOverPositiveChannelsOnly) {
  EXPECT_EQ(RelativeError(Vec3(1.25, 2.0, 5.0), Vec3(1.0, 2.0, 0.0)), 0.25);
  EXPECT_DOUBLE_EQ(RelativeError(Vec3(0.5, 3.0, 0.0), Vec3(1.0, 2.0, 1.0)), 1.0);
  EXPECT_LT(RelativeError(Vec3(1.0), Vec3(0.0)), 0.0);  // nothing to be relative to
}

TEST(ErrorStats, NearestRankPercentileMaxAndMean) {
  // Errors 0.01, 0.02, ..., 1.00 (and two undefined pixels): p99 is the 99th smallest, 0.99.
  std::vector<double> map;
  for (int i = 1; i <= 100; ++i) map.push_back(i / 100.0);
  map.push_back(-1.0);
  map.insert(map.begin(), -1.0);
  const ErrorStats s = Summarise(map);
  EXPECT_EQ(s.pixels, 100u);
  EXPECT_DOUBLE_EQ(s.max, 1.0);
  EXPECT_DOUBLE_EQ(s.p99, 0.99);
  EXPECT_NEAR(s.mean, 0.505, 1e-15);
  EXPECT_EQ(Summarise({}).pixels, 0u);
  EXPECT_THROW(RelativeErrorMap({Vec3(1.0)}, {}), Error);
}

TEST(ErrorStats, CsvHasTheIssuesColumnsAndRoundTrips) {
  CurveRow r;
  r.bound = "conservative";
  r.stop = "guaranteed";
  r.tolerance = 0.2;
  r.max_rel_error = 0.1 + 0.2;  // not a short decimal: must read back exactly
  const std::string csv = CurvesCsv({r});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "bound,stop,tolerance,patches_projected_mean,patches_projected_fraction,"
            "voxels_projected_mean,max_rel_error,mean_rel_error,p99_rel_error,seconds,"
            "bound_tightness");
  EXPECT_NE(csv.find(",0.30000000000000004,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace nusselt::bench
