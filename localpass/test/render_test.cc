// localpass/test/render_test.cc — the frame pipeline with the brute-force gather: B = E + rho H
// at every pixel against an independent evaluation (ray cast + scene::Irradiance), results
// independent of threads and bands, misses black.
#include "nusselt/localpass/render.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <utility>

#include "nusselt/robust/error.h"

namespace nusselt::localpass {
namespace {

// A closed box [0,2]x[0,2]x[0,2] seen from inside: walls facing inwards, a square lamp on the
// ceiling (emission 5), the wall at x = 2 two-sided red.
scene::Scene Box() {
  scene::Scene s;
  s.source = "test:box";
  s.materials.push_back(scene::Material{"white", Vec3(0.7), Vec3(0.0), false, {}});
  s.materials.push_back(scene::Material{"lamp", Vec3(0.0), Vec3(5.0), false, {}});
  s.materials.push_back(scene::Material{"red", Vec3(0.6, 0.1, 0.1), Vec3(0.0), true, {}});
  // Each quad is turned so that its front faces `inside`.
  const auto quad = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 d, int m, Vec3 inside = Vec3(1.0)) {
    if (glm::dot(glm::cross(b - a, c - a), inside - a) < 0.0) std::swap(b, d);
    s.faces.push_back(scene::Face{{a, b, c, d}, m, {}});
  };
  quad(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 0, 2), Vec3(0, 0, 2), 0);  // floor y = 0
  quad(Vec3(0, 2, 0), Vec3(0, 2, 2), Vec3(2, 2, 2), Vec3(2, 2, 0), 0);  // ceiling y = 2
  quad(Vec3(0, 0, 0), Vec3(0, 0, 2), Vec3(0, 2, 2), Vec3(0, 2, 0), 0);  // x = 0
  quad(Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(2, 2, 2), Vec3(2, 0, 2), 2);  // x = 2
  quad(Vec3(0, 0, 0), Vec3(0, 2, 0), Vec3(2, 2, 0), Vec3(2, 0, 0), 0);  // z = 0
  // Lamp just below the ceiling, facing down.
  quad(Vec3(0.7, 1.99, 0.7), Vec3(0.7, 1.99, 1.3), Vec3(1.3, 1.99, 1.3), Vec3(1.3, 1.99, 0.7), 1,
       Vec3(1.0, 0.0, 1.0));
  // The wall z = 2 is missing: the camera looks in from outside through it.
  return s;
}

scene::Camera View() {
  scene::Camera c;
  c.eye = Vec3(1.0, 1.0, 4.5);
  c.look_at = Vec3(1.0, 1.0, 0.0);
  c.up = Vec3(0.0, 1.0, 0.0);
  c.vertical_fov_degrees = 50.0;
  return c;
}

TEST(Render, PixelsEqualAnIndependentEvaluation) {
  const scene::Scene s = Box();
  const auto exact = std::make_shared<const scene::ExactScene>(s, scene::DirectRadiosity(s));
  const BruteForceGather gather(exact);
  const Raycaster rc(s.faces);
  const PinholeCamera cam(View(), 12, 10);
  RenderOptions o;
  o.threads = 2;
  const Frame f = Render(s, rc, cam, gather, o);
  ASSERT_EQ(f.pixels.size(), 120u);
  int hits = 0, misses = 0, lit = 0;
  for (int row = 0; row < 10; ++row) {
    for (int col = 0; col < 12; ++col) {
      const PixelResult& p = f.at(col, row);
      const Ray r = cam.Generate(col, row, 0.5, 0.5);
      const auto h = rc.IntersectBruteForce(r.origin, r.direction);
      ASSERT_EQ(p.hit, h.has_value()) << col << "," << row;
      if (!h) {
        ++misses;
        EXPECT_EQ(p.B, Vec3(0.0));
        EXPECT_TRUE(p.samples.empty());
        continue;
      }
      ++hits;
      const scene::Face& face = s.faces[static_cast<std::size_t>(h->face)];
      const Vec3 n = h->front ? h->normal : -h->normal;
      EXPECT_GT(glm::dot(n, -r.direction), 0.0) << "N faces the camera";
      const scene::PointIrradiance ir = scene::Irradiance(*exact, h->x, n);
      const Vec3 rho = h->front || s.TwoSided(face) ? s.Reflectance(face) : Vec3(0.0);
      const Vec3 e = h->front ? s.Emission(face) : Vec3(0.0);
      ASSERT_EQ(p.samples.size(), 1u);
      EXPECT_EQ(p.samples[0].p, h->x);
      EXPECT_EQ(p.samples[0].H, ir.H);
      EXPECT_EQ(p.B, e + rho * ir.H) << col << "," << row;
      if (ir.H.x > 0.0) ++lit;
    }
  }
  EXPECT_GT(hits, 60);
  EXPECT_GT(lit, 30);
  (void)misses;
}

TEST(Render, ThreadsBandsAndSamplesDoNotChangePixels) {
  const scene::Scene s = Box();
  const auto exact = std::make_shared<const scene::ExactScene>(s, scene::DirectRadiosity(s));
  const BruteForceGather gather(exact);
  const Raycaster rc(s.faces);
  const PinholeCamera cam(View(), 9, 7);
  RenderOptions one;
  one.threads = 1;
  one.spp = 3;
  const Frame a = Render(s, rc, cam, gather, one);
  RenderOptions many = one;
  many.threads = 3;
  many.row_begin = 2;
  many.row_end = 5;
  const Frame b = Render(s, rc, cam, gather, many);
  for (int row = 2; row < 5; ++row) {
    for (int col = 0; col < 9; ++col) {
      EXPECT_EQ(a.at(col, row).B, b.at(col, row).B);
      EXPECT_EQ(a.at(col, row).H, b.at(col, row).H);
      EXPECT_EQ(a.at(col, row).samples.size(), b.at(col, row).samples.size());
    }
  }
  RenderOptions bad = one;
  bad.row_begin = 5;
  bad.row_end = 9;
  EXPECT_THROW(Render(s, rc, cam, gather, bad), Error);
  bad = one;
  bad.spp = 0;
  EXPECT_THROW(Render(s, rc, cam, gather, bad), Error);
}

}  // namespace
}  // namespace nusselt::localpass
