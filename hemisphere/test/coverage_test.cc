// hemisphere/test/coverage_test.cc — exact visibility on closed scenes: the visible fragments'
// form factors sum to 1 (the invariant of docs/ARCHITECTURE.md), whatever the degeneracies, and do
// not depend on the input order.
#include "nusselt/hemisphere/coverage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/hemisphere/polygon_bsp.h"
#include "nusselt/hemisphere/projection.h"
#include "nusselt/test_support/shapes.h"

namespace nusselt::hemisphere {
namespace {

// A quad (a, a + u, a + u + v, a + v): counter-clockwise seen from the side u x v points to.
ScenePolygon Quad(const Vec3& a, const Vec3& u, const Vec3& v, int id) {
  return ScenePolygon{{a, a + u, a + u + v, a + v}, id};
}

// Axis-aligned box [lo, hi] with faces facing inward (inward = true) or outward; each face split
// into nu x nv patches.
void AddBox(std::vector<ScenePolygon>& s, const Vec3& lo, const Vec3& hi, bool inward, int nu,
            int nv, int& id) {
  for (std::vector<Vec3>& q : test_support::BoxQuads(lo, hi, inward, nu, nv)) {
    s.push_back(ScenePolygon{std::move(q), id++});
  }
}

struct Result {
  double ff_sum = 0, sa_sum = 0;
  std::map<int, double> ff_by_id;
  bool fully_covered = false;
  std::size_t fragments = 0;
};

Result Visibility(const std::vector<ScenePolygon>& scene, const Vec3& x, const Vec3& n) {
  PolygonBsp bsp(scene);
  CoverageBsp cover(x, n);
  Result r;
  std::vector<VisibleFragment> vis;
  bsp.FrontToBack(x, [&](const ScenePolygon& p) {
    const Projection pr = ProjectConvex(x, p.vertices);
    if (pr.polygon.empty()) return true;
    cover.Insert(ClipToHemisphere(x, n, pr.polygon), p.id, &vis);
    return !cover.FullyCovered();
  });
  for (const VisibleFragment& f : vis) {
    const std::vector<Vec3> d = f.polygon.Directions(x);
    const PolygonMeasure m = Measure(d, n);
    r.ff_sum += m.form_factor;
    r.sa_sum += m.solid_angle;
    r.ff_by_id[f.id] += m.form_factor;
  }
  r.fully_covered = cover.FullyCovered();
  r.fragments = vis.size();
  return r;
}

Vec3 RandomUnit(std::mt19937_64& g) {
  std::normal_distribution<double> nd;
  Vec3 v(nd(g), nd(g), nd(g));
  return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
}

TEST(Coverage, RoomFormFactorsSumToOne) {
  std::vector<ScenePolygon> room;
  int id = 0;
  AddBox(room, Vec3(0.0), Vec3(1.0), true, 1, 1, id);
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> u(0.01, 0.99);
  for (int i = 0; i < 200; ++i) {
    const Vec3 x(u(g), u(g), u(g));
    const Vec3 n = RandomUnit(g);
    const Result r = Visibility(room, x, n);
    ASSERT_NEAR(r.ff_sum, 1.0, 1e-12) << i;
    ASSERT_NEAR(r.sa_sum, 2 * std::numbers::pi, 1e-11) << i;
    EXPECT_TRUE(r.fully_covered) << i;
  }
}

TEST(Coverage, TJunctionsAndPointsNearWalls) {
  // Walls split into different grids: vertices of one patch lie on the edges of the adjacent
  // walls' patches (T-junctions along every room edge).
  std::vector<ScenePolygon> room;
  int id = 0;
  AddBox(room, Vec3(0.0), Vec3(2.0, 1.0, 1.5), true, 3, 2, id);
  std::mt19937_64 g(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    Vec3 x(2.0 * u(g), u(g), 1.5 * u(g));
    if (i % 3 == 0) x.z = 1e-6;        // 1e-6 above the floor
    if (i % 3 == 1) x.x = 2.0 - 1e-6;  // 1e-6 from a wall
    Vec3 n = RandomUnit(g);
    if (i % 4 == 0) n = Vec3(1e-9, 1.0, 0.0);  // nearly parallel to the floor and side walls
    if (i % 3 == 0) n = Vec3(0.3, -0.2, 1.0);  // looking up from near the floor
    const Result r = Visibility(room, x, n);
    ASSERT_NEAR(r.ff_sum, 1.0, 1e-12) << i << " x=" << x.x << "," << x.y << "," << x.z;
  }
}

TEST(Coverage, CoplanarOverlapsAndInterpenetratingBoxes) {
  std::vector<ScenePolygon> scene;
  int id = 0;
  AddBox(scene, Vec3(0.0), Vec3(4.0), true, 2, 2, id);
  // A rug lying exactly on the floor, overlapping floor patches (coplanar overlap).
  scene.push_back(Quad(Vec3(0.5, 0.5, 0.0), Vec3(2.0, 0.0, 0.0), Vec3(0.0, 1.5, 0.0), id++));
  // Two boxes through each other, and one through the floor and a wall.
  AddBox(scene, Vec3(1.0, 1.0, 1.0), Vec3(2.0, 2.0, 2.0), false, 1, 1, id);
  AddBox(scene, Vec3(1.5, 1.2, 1.3), Vec3(2.6, 1.8, 2.4), false, 1, 1, id);
  AddBox(scene, Vec3(3.0, 3.0, -0.5), Vec3(4.5, 3.5, 1.0), false, 1, 1, id);
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(0.05, 3.95);
  int tested = 0;
  for (int i = 0; i < 200 && tested < 60; ++i) {
    const Vec3 x(u(g), u(g), u(g));
    const auto inside = [&](const Vec3& lo, const Vec3& hi) {
      return x.x > lo.x && x.x < hi.x && x.y > lo.y && x.y < hi.y && x.z > lo.z && x.z < hi.z;
    };
    if (inside(Vec3(1.0), Vec3(2.0)) || inside(Vec3(1.5, 1.2, 1.3), Vec3(2.6, 1.8, 2.4)) ||
        inside(Vec3(3.0, 3.0, -0.5), Vec3(4.5, 3.5, 1.0))) {
      continue;
    }
    ++tested;
    const Vec3 n = RandomUnit(g);
    const Result r = Visibility(scene, x, n);
    ASSERT_NEAR(r.ff_sum, 1.0, 1e-12) << i;
    // Order independence: a shuffled scene gives the same form factor for every face.
    std::vector<ScenePolygon> shuffled = scene;
    std::shuffle(shuffled.begin(), shuffled.end(), g);
    const Result s = Visibility(shuffled, x, n);
    ASSERT_NEAR(s.ff_sum, 1.0, 1e-12) << i;
    for (const auto& [face, ff] : r.ff_by_id) {
      const double other = s.ff_by_id.count(face) ? s.ff_by_id.at(face) : 0.0;
      // The rug and the floor patches it overlaps are coplanar: which one is credited with the
      // overlap depends on the order (documented); every other face must agree.
      // Floor patches are ids 16..19 (axis z, side 0, 2 x 2 patches), the rug is 24.
      if ((face >= 16 && face <= 19) || face == 24) continue;
      EXPECT_NEAR(ff, other, 1e-12 * std::max(1.0, std::fabs(ff))) << "face " << face;
    }
  }
  EXPECT_GE(tested, 30);
}

}  // namespace
}  // namespace nusselt::hemisphere
