// localpass/test/raycast_test.cc — the BVH against brute force over all triangles, watertightness
// on a closed mesh (every ray from inside hits), closed-form hits, non-convex faces, bad rays.
#include "nusselt/localpass/raycast.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <random>

#include "nusselt/localpass/camera.h"
#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"
#include "nusselt/scene/builtin.h"

namespace nusselt::localpass {
namespace {

scene::Face Tri(const Vec3& a, const Vec3& b, const Vec3& c) {
  return scene::Face{{a, b, c}, -1, {}};
}

// The six sides of the cube [-1, 1]^3 cut into n x n quads, facing inwards.
std::vector<scene::Face> ClosedCube(int n) {
  std::vector<scene::Face> faces;
  for (int axis = 0; axis < 3; ++axis) {
    for (int s = -1; s <= 1; s += 2) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const auto p = [&](int di, int dj) {
            Vec3 v(0.0);
            v[axis] = s;
            v[a] = -1.0 + 2.0 * (i + di) / n;
            v[b] = -1.0 + 2.0 * (j + dj) / n;
            return v;
          };
          // Counter-clockwise seen from inside for s = +1 when (a, b, axis) is right-handed.
          if (s > 0) {
            faces.push_back(scene::Face{{p(0, 0), p(0, 1), p(1, 1), p(1, 0)}, -1, {}});
          } else {
            faces.push_back(scene::Face{{p(0, 0), p(1, 0), p(1, 1), p(0, 1)}, -1, {}});
          }
        }
      }
    }
  }
  return faces;
}

TEST(Raycast, BvhEqualsBruteForceOnRandomTriangles) {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int scene_index = 0; scene_index < 4; ++scene_index) {
    std::vector<scene::Face> faces;
    const int count = 50 + 150 * scene_index;
    for (int k = 0; k < count; ++k) {
      const Vec3 c(u(rng) * 5, u(rng) * 5, u(rng) * 5);
      const double r = 0.2 + 0.8 * (u(rng) + 1.0);
      faces.push_back(Tri(c + r * Vec3(u(rng), u(rng), u(rng)),
                          c + r * Vec3(u(rng), u(rng), u(rng)),
                          c + r * Vec3(u(rng), u(rng), u(rng))));
    }
    const Raycaster rc(faces);
    EXPECT_EQ(rc.stats().triangles, faces.size());
    int hits = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec3 o(u(rng) * 7, u(rng) * 7, u(rng) * 7);
      Vec3 d(u(rng), u(rng), u(rng));
      if (i % 2 == 0) {
        // Aimed at a random point of a random triangle (it or one in front of it is hit).
        const scene::Face& f = faces[static_cast<std::size_t>(i / 2) % faces.size()];
        const double a = 0.5 * (u(rng) + 1.0), b = 0.5 * (u(rng) + 1.0) * (1.0 - a);
        d = f.vertices[0] + a * (f.vertices[1] - f.vertices[0]) +
            b * (f.vertices[2] - f.vertices[0]) - o;
      }
      if (i % 10 == 0) d[i % 3] = 0.0;  // axis-parallel components (infinite slab inverses)
      if (d == Vec3(0.0)) continue;
      const auto a = rc.Intersect(o, d);
      const auto b = rc.IntersectBruteForce(o, d);
      ASSERT_EQ(a.has_value(), b.has_value()) << "scene " << scene_index << " ray " << i;
      if (!a) continue;
      ++hits;
      EXPECT_EQ(a->face, b->face) << "scene " << scene_index << " ray " << i;
      EXPECT_EQ(a->t, b->t);
      EXPECT_EQ(a->x, b->x);
      EXPECT_EQ(a->front, b->front);
    }
    EXPECT_GT(hits, 1200) << "too few hits to test anything";
  }
}

// A point of the tilted plane z = (x + 3 y) / 8 + 1/2: exact in doubles for x, y multiples of 2^-10
// in [-8, 8], so faces built from such points are exactly coplanar, yet the plane is not axis
// aligned, so the rounded t of one point differs between triangles.
Vec3 OnTiltedPlane(double x, double y, double offset = 0.5) {
  return Vec3(x, y, (x + 3.0 * y) / 8.0 + offset);
}

// Square [x0, x1] x [y0, y1] of the tilted plane, counter-clockwise seen from above (+z side).
scene::Face TiltedSquare(double x0, double y0, double x1, double y1) {
  return scene::Face{
      {OnTiltedPlane(x0, y0), OnTiltedPlane(x1, y0), OnTiltedPlane(x1, y1), OnTiltedPlane(x0, y1)},
      -1,
      {}};
}

bool ExactlyCoplanar(const scene::Face& f, const scene::Face& g) {
  for (const Vec3& x : f.vertices) {
    if (robust::Orient(x, g.vertices[0], g.vertices[1], g.vertices[2]) != robust::Sign::Zero) {
      return false;
    }
  }
  return true;
}

// Many coplanar overlapping triangles in three parallel tilted planes (and their BVH nodes entered
// at nearly the same t): the coplanar rule's pruning slack must not make the BVH differ from the
// brute-force loop.
TEST(Raycast, BvhEqualsBruteForceOnCoplanarStacks) {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> grid(-2048, 2048);  // multiples of 2^-9 in [-4, 4]
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<scene::Face> faces;
  for (int k = 0; k < 300; ++k) {
    const double offset = 0.25 * (k % 3);
    const auto p = [&] { return OnTiltedPlane(grid(rng) / 512.0, grid(rng) / 512.0, offset); };
    faces.push_back(Tri(p(), p(), p()));
  }
  const Raycaster rc(faces);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 o(u(rng) * 6, u(rng) * 6, 3.0 + u(rng) * 2);
    Vec3 d = Vec3(u(rng) * 4, u(rng) * 4, 0.0) - o;
    if (i % 2 == 0) {
      const scene::Face& f = faces[static_cast<std::size_t>(i / 2) % faces.size()];
      const double a = 0.5 * (u(rng) + 1.0), b = 0.5 * (u(rng) + 1.0) * (1.0 - a);
      d = f.vertices[0] + a * (f.vertices[1] - f.vertices[0]) +
          b * (f.vertices[2] - f.vertices[0]) - o;
    }
    const auto a = rc.Intersect(o, d);
    const auto b = rc.IntersectBruteForce(o, d);
    ASSERT_EQ(a.has_value(), b.has_value()) << "ray " << i;
    if (!a) continue;
    ++hits;
    EXPECT_EQ(a->face, b->face) << "ray " << i;
    EXPECT_EQ(a->t, b->t) << "ray " << i;
    EXPECT_EQ(a->x, b->x) << "ray " << i;
    EXPECT_EQ(a->front, b->front) << "ray " << i;
  }
  EXPECT_GT(hits, 2000) << "too few hits to test anything";
}

// Regression: a small square lying inside a large one in the same (tilted) plane. The lower face
// index is in front (raycast.h, "Coplanar faces"; scene/exact_scene.h), so every ray at a point of
// the small square reports the small square when it is face 0 and the large one when that is face
// 0, whatever the rounded t of that point in each triangle. Comparing rounded t alone reported the
// other face for a large share of these rays.
TEST(Raycast, LowerOfCoplanarOverlappingFacesWins) {
  const scene::Face small = TiltedSquare(-0.3779296875, -0.4619140625, 0.6630859375, 0.5419921875);
  const scene::Face large = TiltedSquare(-2.0009765625, -1.9990234375, 2.0029296875, 2.0048828125);
  ASSERT_TRUE(ExactlyCoplanar(small, large) && ExactlyCoplanar(large, small));
  // The small one also facing down: the winner's own orientation gives normal and front.
  scene::Face small_down = small;
  std::reverse(small_down.vertices.begin(), small_down.vertices.end());
  struct Case {
    std::vector<scene::Face> faces;
    int expected;
    bool front;
  };
  const std::vector<Case> cases = {{{small, large}, 0, true},
                                   {{large, small}, 0, true},
                                   {{small_down, large}, 0, false},
                                   {{large, large, small}, 0, true}};
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const Raycaster rc(cases[c].faces);
    std::mt19937_64 rng(1234 + c);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int wrong = 0;
    const int rays = 4000;
    for (int i = 0; i < rays; ++i) {
      // Origins 0.5 to 8.5 above the plane (along z), up to 6 aside: rays from steep to shallow;
      // targets strictly inside the small square.
      const Vec3 o = OnTiltedPlane(-6.0 + 12.0 * u(rng), -6.0 + 12.0 * u(rng), 1.0 + 8.0 * u(rng));
      const double x = -0.3779296875 + (0.05 + 0.9 * u(rng)) * (0.6630859375 + 0.3779296875);
      const double y = -0.4619140625 + (0.05 + 0.9 * u(rng)) * (0.5419921875 + 0.4619140625);
      const Vec3 target = OnTiltedPlane(x, y);
      const auto h = rc.Intersect(o, target - o);
      ASSERT_TRUE(h.has_value()) << "case " << c << " ray " << i;
      const auto b = rc.IntersectBruteForce(o, target - o);
      ASSERT_TRUE(b.has_value());
      EXPECT_EQ(h->face, b->face);
      EXPECT_EQ(h->t, b->t);
      EXPECT_EQ(h->x, b->x);
      EXPECT_NEAR(glm::length(h->x - target), 0.0, 1e-12);
      if (h->face != cases[c].expected) {
        ++wrong;
        continue;
      }
      EXPECT_EQ(h->front, cases[c].front) << "case " << c << " ray " << i;
      const scene::Face& f = cases[c].faces[static_cast<std::size_t>(h->face)];
      const Vec3 n =
          glm::normalize(glm::cross(f.vertices[1] - f.vertices[0], f.vertices[2] - f.vertices[0]));
      EXPECT_NEAR(glm::length(h->normal - n), 0.0, 1e-15);
    }
    EXPECT_EQ(wrong, 0) << "case " << c << ": " << wrong << " of " << rays
                        << " rays at the face in front reported another coplanar face";
  }
  // A face in front of the plane still wins by t, coplanar faces behind it or not.
  std::vector<scene::Face> faces = {large, small};
  faces.push_back(scene::Face{{OnTiltedPlane(-1, -1, 0.625), OnTiltedPlane(1, -1, 0.625),
                               OnTiltedPlane(1, 1, 0.625), OnTiltedPlane(-1, 1, 0.625)},
                              -1,
                              {}});
  const Raycaster rc(faces);
  const auto h = rc.Intersect(Vec3(0.1, 0.05, 4.0), Vec3(0.0, 0.0, -1.0));
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->face, 2);
}

// The living room's rug (face 0) lies on the floor planks in the plane y = 0 and comes first in
// Scene::faces (scene/builtin.h): every camera ray of a 160 x 120 image that meets the plane y = 0
// inside the rug (by the closed-form intersection with that plane, 1 mm from its border) and is
// not stopped before it by something else reports the rug.
TEST(Raycast, LivingRoomRugCoversTheFloor) {
  const scene::Scene room = scene::BuiltinScene("living-room");
  ASSERT_TRUE(room.camera.has_value());
  const scene::Face& rug = room.faces.at(0);
  Vec3 lo(INFINITY), hi(-INFINITY);
  for (const Vec3& v : rug.vertices) {
    ASSERT_EQ(v.y, 0.0) << "the rug lies in y = 0";
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  ASSERT_EQ(rug.vertices.size(), 4u) << "the rug is a rectangle";
  std::vector<bool> on_floor_plane(room.faces.size());
  int coplanar = 0;
  for (std::size_t k = 0; k < room.faces.size(); ++k) {
    bool all = true;
    for (const Vec3& v : room.faces[k].vertices) all = all && v.y == 0.0;
    on_floor_plane[k] = all;
    coplanar += all && k > 0;
  }
  ASSERT_GT(coplanar, 0) << "floor faces under the rug";
  const Raycaster rc(room.faces);
  const PinholeCamera camera(*room.camera, 160, 120);
  int rug_rays = 0, wrong = 0;
  for (int row = 0; row < 120; ++row) {
    for (int col = 0; col < 160; ++col) {
      const Ray ray = camera.Generate(col, row, 0.5, 0.5);
      if (!(ray.direction.y < 0.0)) continue;
      const double t = -ray.origin.y / ray.direction.y;
      const Vec3 p = ray.origin + t * ray.direction;
      if (p.x < lo.x + 1e-3 || p.x > hi.x - 1e-3 || p.z < lo.z + 1e-3 || p.z > hi.z - 1e-3)
        continue;
      const auto h = rc.Intersect(ray.origin, ray.direction);
      ASSERT_TRUE(h.has_value());
      const auto b = rc.IntersectBruteForce(ray.origin, ray.direction);
      ASSERT_TRUE(b.has_value());
      EXPECT_EQ(h->face, b->face);
      EXPECT_EQ(h->x, b->x);
      if (!on_floor_plane[static_cast<std::size_t>(h->face)]) {
        EXPECT_LT(h->t, t * (1.0 + 1e-9)) << "pixel " << col << "," << row;
        continue;  // something stands on the rug there (a table leg)
      }
      ++rug_rays;
      if (h->face != 0) ++wrong;
    }
  }
  EXPECT_GT(rug_rays, 300) << "the camera sees the rug (" << rug_rays << " rays)";
  EXPECT_EQ(wrong, 0) << wrong << " of " << rug_rays << " rug pixels show a floor face";
}

// The hit point is never strictly beyond its face's plane seen from the ray's origin (decided by
// exact Orient): a point rounded 1 ulp outside a closed room would see the room from outside. The
// room's sides (2.625 and 4.5 high and deep, as the living room's) make interpolated hit points
// round off their planes often.
TEST(Raycast, HitPointsStayOnTheOriginsSideOfTheirFace) {
  std::vector<scene::Face> faces = ClosedCube(5);
  for (scene::Face& f : faces) {
    for (Vec3& v : f.vertices) v = Vec3(3.0 + 3.0 * v.x, 1.3125 + 1.3125 * v.y, 2.25 + 2.25 * v.z);
  }
  const Raycaster rc(faces);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  int behind = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 o(6.0 * u(rng), 2.625 * u(rng), 4.5 * u(rng));
    const Vec3 d = Vec3(u(rng), u(rng), u(rng)) - Vec3(0.5);
    const auto h = rc.Intersect(o, d);
    ASSERT_TRUE(h.has_value());
    const scene::Face& f = faces[static_cast<std::size_t>(h->face)];
    const robust::Sign so = robust::Orient(o, f.vertices[0], f.vertices[1], f.vertices[2]);
    const robust::Sign sx = robust::Orient(h->x, f.vertices[0], f.vertices[1], f.vertices[2]);
    if (sx == -so) ++behind;
  }
  EXPECT_EQ(behind, 0) << "hit points beyond their face's plane";
}

TEST(Raycast, ClosedMeshIsWatertight) {
  const std::vector<scene::Face> faces = ClosedCube(7);
  const Raycaster rc(faces);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Rays aimed exactly at mesh vertices and edge midpoints (the cases a non-watertight test
  // loses), from random interior origins, and random directions.
  std::vector<Vec3> targets;
  for (const scene::Face& f : faces) {
    for (std::size_t k = 0; k < f.vertices.size(); ++k) {
      targets.push_back(f.vertices[k]);
      targets.push_back(0.5 * (f.vertices[k] + f.vertices[(k + 1) % f.vertices.size()]));
      targets.push_back(0.5 * (f.vertices[k] + f.vertices[(k + 2) % f.vertices.size()]));
    }
  }
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Vec3 o = i % 3 == 0 ? Vec3(0.0) : Vec3(u(rng), u(rng), u(rng)) * 0.9;
    const auto h = rc.Intersect(o, targets[i] - o);
    ASSERT_TRUE(h.has_value()) << "ray from (" << o.x << "," << o.y << "," << o.z << ") to ("
                               << targets[i].x << "," << targets[i].y << "," << targets[i].z
                               << ") escaped";
    EXPECT_NEAR(h->t, 1.0, 1e-12);
    EXPECT_TRUE(h->front) << "the cube's faces face inwards";
  }
  for (int i = 0; i < 5000; ++i) {
    const Vec3 o = Vec3(u(rng), u(rng), u(rng)) * 0.99;
    const Vec3 d(u(rng), u(rng), u(rng));
    const auto h = rc.Intersect(o, d);
    ASSERT_TRUE(h.has_value()) << "random ray " << i << " escaped";
    EXPECT_NEAR(std::max({std::fabs(h->x.x), std::fabs(h->x.y), std::fabs(h->x.z)}), 1.0, 1e-12);
  }
}

TEST(Raycast, ClosedFormHit) {
  // Triangle in the plane z = 2, counter-clockwise seen from +z (normal +z).
  const std::vector<scene::Face> faces = {Tri(Vec3(0, 0, 2), Vec3(4, 0, 2), Vec3(0, 4, 2))};
  const Raycaster rc(faces);
  const Vec3 o(1.0, 1.0, 5.0);
  const auto h = rc.Intersect(o, Vec3(0.0, 0.0, -3.0));
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->face, 0);
  EXPECT_DOUBLE_EQ(h->t, 1.0);
  EXPECT_DOUBLE_EQ(h->x.x, 1.0);
  EXPECT_DOUBLE_EQ(h->x.y, 1.0);
  EXPECT_DOUBLE_EQ(h->x.z, 2.0);
  EXPECT_EQ(h->normal, Vec3(0.0, 0.0, 1.0));
  EXPECT_TRUE(h->front);
  const auto back = rc.Intersect(Vec3(1.0, 1.0, -1.0), Vec3(0.0, 0.0, 1.0));
  ASSERT_TRUE(back.has_value());
  EXPECT_FALSE(back->front);
  EXPECT_DOUBLE_EQ(back->t, 3.0);
  // tmax excludes it, tmin past it too, and a miss beside it.
  EXPECT_FALSE(rc.Intersect(o, Vec3(0.0, 0.0, -3.0), 0.0, 1.0).has_value());
  EXPECT_FALSE(rc.Intersect(o, Vec3(0.0, 0.0, -3.0), 1.0).has_value());
  EXPECT_FALSE(rc.Intersect(Vec3(3.0, 3.0, 5.0), Vec3(0.0, 0.0, -1.0)).has_value());
  // A ray in the triangle's plane never hits it.
  EXPECT_FALSE(rc.Intersect(Vec3(-1.0, 1.0, 2.0), Vec3(1.0, 0.0, 0.0)).has_value());
}

TEST(Raycast, NearestOfStackedFacesAndTies) {
  // Two coincident triangles (faces 1 and 0 reversed in input order) and one behind them.
  const std::vector<scene::Face> faces = {Tri(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)),
                                          Tri(Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)),
                                          Tri(Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1))};
  const Raycaster rc(faces);
  const auto h = rc.Intersect(Vec3(0.2, 0.2, 3.0), Vec3(0.0, 0.0, -1.0));
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->face, 1) << "equal t: the lower face index";
  EXPECT_DOUBLE_EQ(h->t, 2.0);
}

TEST(Raycast, NonConvexFace) {
  // An L in z = 0: the square [0,2]^2 without [1,2]^2.
  const std::vector<scene::Face> faces = {scene::Face{
      {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(1, 1, 0), Vec3(1, 2, 0), Vec3(0, 2, 0)},
      -1,
      {}}};
  const Raycaster rc(faces);
  EXPECT_TRUE(rc.Intersect(Vec3(1.5, 0.5, 1.0), Vec3(0, 0, -1)).has_value());
  EXPECT_TRUE(rc.Intersect(Vec3(0.5, 1.5, 1.0), Vec3(0, 0, -1)).has_value());
  EXPECT_FALSE(rc.Intersect(Vec3(1.5, 1.5, 1.0), Vec3(0, 0, -1)).has_value());
}

TEST(Raycast, BadRaysAndFaces) {
  const std::vector<scene::Face> faces = {Tri(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0))};
  const Raycaster rc(faces);
  EXPECT_THROW(rc.Intersect(Vec3(NAN, 0, 0), Vec3(0, 0, 1)), Error);
  EXPECT_THROW(rc.Intersect(Vec3(0, 0, 0), Vec3(0, 0, 0)), Error);
  EXPECT_THROW(rc.Intersect(Vec3(0, 0, 0), Vec3(0, INFINITY, 0)), Error);
  const std::vector<scene::Face> bad = {Tri(Vec3(0, 0, 0), Vec3(1, NAN, 0), Vec3(0, 1, 0))};
  EXPECT_THROW(Raycaster{bad}, Error);
  // No faces: every ray misses.
  const Raycaster empty(std::span<const scene::Face>{});
  EXPECT_FALSE(empty.Intersect(Vec3(0.0), Vec3(1, 0, 0)).has_value());
}

}  // namespace
}  // namespace nusselt::localpass
