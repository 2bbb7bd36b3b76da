// localpass/test/raycast_test.cc — the BVH against brute force over all triangles, watertightness
// on a closed mesh (every ray from inside hits), closed-form hits, non-convex faces, bad rays.
#include "nusselt/localpass/raycast.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"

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
