// verify/test/fuzz_reference_test.cc — the fuzz campaign's exact references against closed forms
// (form_factor.h), constructed configurations with known answers, and planted wrong splits.
#include "fuzz_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/hemisphere/polygon_bsp.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/exact_scene.h"

namespace nusselt::verify {
namespace {

using hemisphere::ParallelRectangleFormFactor;
using hemisphere::PerpendicularRectangleFormFactor;
using robust::Sign;

constexpr double kPi = 3.14159265358979323846;
// The closed forms are accurate to a few eps relative (form_factor.h: < 1e-15 measured against
// MPFR), the references to one rounding.
constexpr double kClosedFormRel = 4e-15;

void ExpectRel(double got, double want, double rel, const std::string& what) {
  EXPECT_NEAR(got, want, rel * std::fabs(want)) << what;
}

// The parallel-rectangle closed form for the corner rectangle, extended oddly to any signs.
double CornerF(double a, double b, double c) {
  if (a == 0.0 || b == 0.0) return 0.0;
  const double s = (a < 0.0) == (b < 0.0) ? 1.0 : -1.0;
  return s * ParallelRectangleFormFactor(std::fabs(a), std::fabs(b), c);
}
// [x0, x1] x [y0, y1] at height c above the element at the origin (coordinates relative to the
// foot point), by the corner sum.
double ParallelClosed(double x0, double x1, double y0, double y1, double c) {
  return CornerF(x1, y1, c) - CornerF(x0, y1, c) - CornerF(x1, y0, c) + CornerF(x0, y0, c);
}

// [x0, x1] x [y0, y1] in the plane z, counter-clockwise seen from below (front normal -z).
std::vector<Vec3> RectFacingDown(double x0, double x1, double y0, double y1, double z) {
  return {Vec3(x0, y0, z), Vec3(x0, y1, z), Vec3(x1, y1, z), Vec3(x1, y0, z)};
}
std::vector<Vec3> Reversed(std::vector<Vec3> v) { return {v.rbegin(), v.rend()}; }

// A rotation by coordinate permutation and sign changes (exact): z -> -x, x -> -y, y -> z.
Vec3 Rotate(const Vec3& v) { return Vec3(-v.z, -v.x, v.y); }
std::vector<Vec3> Rotate(std::vector<Vec3> p) {
  for (Vec3& v : p) v = Rotate(v);
  return p;
}

// ---- 1. Lone emitter ---------------------------------------------------------------------------

TEST(LoneEmitterReference, ParallelCornerRectanglesMatchTheClosedForm) {
  const double cases[][3] = {{1, 1, 1},     {0.5, 2, 1},  {3, 0.25, 0.7}, {1e-3, 1e-3, 1},
                             {100, 100, 1}, {1e-6, 5, 2}, {7, 9, 1e-3}};
  for (const auto& k : cases) {
    const double a = k[0], b = k[1], c = k[2];
    const std::string what =
        "a " + std::to_string(a) + " b " + std::to_string(b) + " c " + std::to_string(c);
    const LoneEmitterReference r =
        ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 1), RectFacingDown(0, a, 0, b, c));
    EXPECT_TRUE(r.front) << what;
    EXPECT_FALSE(r.edge_on) << what;
    ExpectRel(r.form_factor, ParallelRectangleFormFactor(a, b, c), kClosedFormRel, what);
    // Solid angle of the corner rectangle: atan(a b / (c sqrt(a^2 + b^2 + c^2))).
    ExpectRel(r.solid_angle, std::atan(a * b / (c * std::sqrt(a * a + b * b + c * c))), 1e-14,
              what);
    // A longer normal and the rotated frame change nothing.
    const LoneEmitterReference s =
        ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 2.5), RectFacingDown(0, a, 0, b, c));
    EXPECT_EQ(s.form_factor, r.form_factor) << what;
    const LoneEmitterReference t = ReferenceLoneEmitter(Vec3(0.0), Rotate(Vec3(0, 0, 3)),
                                                        Rotate(RectFacingDown(0, a, 0, b, c)));
    EXPECT_TRUE(t.front) << what;
    EXPECT_EQ(t.form_factor, r.form_factor) << what;
    EXPECT_EQ(t.solid_angle, r.solid_angle) << what;
  }
}

TEST(LoneEmitterReference, OffsetRectangleIsTheCornerSum) {
  // x = (0.25, -0.5, 0.125): the rectangle [-1, 2] x [0.5, 1.5] at z = 1.125 is
  // [-1.25, 1.75] x [1, 2] at height 1 relative to x (all exact).
  const Vec3 x(0.25, -0.5, 0.125);
  const LoneEmitterReference r =
      ReferenceLoneEmitter(x, Vec3(0, 0, 1), RectFacingDown(-1, 2, 0.5, 1.5, 1.125));
  ExpectRel(r.form_factor, ParallelClosed(-1.25, 1.75, 1, 2, 1), kClosedFormRel, "offset");
  // The foot point inside the rectangle.
  const LoneEmitterReference s =
      ReferenceLoneEmitter(x, Vec3(0, 0, 1), RectFacingDown(-1, 2, -1.5, 1.5, 1.125));
  ExpectRel(s.form_factor, ParallelClosed(-1.25, 1.75, -1, 2, 1), kClosedFormRel, "around");
}

// Rectangle in the plane y = c spanning x in [0, b] and z in [z0, a], facing the origin.
std::vector<Vec3> Standing(double a, double b, double c, double z0) {
  return {Vec3(0, c, z0), Vec3(b, c, z0), Vec3(b, c, a), Vec3(0, c, a)};
}

TEST(LoneEmitterReference, PerpendicularRectanglesMatchTheClosedForm) {
  const double cases[][3] = {{1, 1, 1}, {2, 0.5, 1}, {0.1, 1, 1}, {1e-3, 1, 1}, {5, 3, 0.01}};
  for (const auto& k : cases) {
    const double a = k[0], b = k[1], c = k[2];
    const std::string what =
        "a " + std::to_string(a) + " b " + std::to_string(b) + " c " + std::to_string(c);
    const double want = PerpendicularRectangleFormFactor(a, b, c);
    // Standing on the horizon.
    const LoneEmitterReference r =
        ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 1), Standing(a, b, c, 0));
    EXPECT_TRUE(r.front) << what;
    ExpectRel(r.form_factor, want, kClosedFormRel, what);
    // Straddling it: only the part above counts (the clip is exact).
    const LoneEmitterReference s =
        ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 1), Standing(a, b, c, -0.75));
    EXPECT_TRUE(s.front) << what;
    ExpectRel(s.form_factor, want, kClosedFormRel, what + " straddling");
    EXPECT_EQ(s.solid_angle, r.solid_angle) << what;
    // Entirely below the horizon: nothing.
    const LoneEmitterReference u =
        ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 1), Standing(-0.5, b, c, -2));
    EXPECT_EQ(u.form_factor, 0.0) << what;
    EXPECT_EQ(u.solid_angle, 0.0) << what;
  }
}

TEST(LoneEmitterReference, BackFacingAndEdgeOn) {
  const std::vector<Vec3> down = RectFacingDown(-1, 2, 0.5, 3, 1.5);
  const LoneEmitterReference f = ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 1), down);
  const LoneEmitterReference b = ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 1), Reversed(down));
  EXPECT_TRUE(f.front);
  EXPECT_FALSE(b.front);
  EXPECT_FALSE(b.edge_on);
  EXPECT_EQ(b.form_factor, f.form_factor);
  EXPECT_EQ(b.solid_angle, f.solid_angle);
  ExpectRel(f.form_factor, ParallelClosed(-1, 2, 0.5, 3, 1.5), kClosedFormRel, "front");
  // Seen from above its plane, the downward-facing rectangle shows its back.
  const LoneEmitterReference above = ReferenceLoneEmitter(Vec3(0, 0, 3), Vec3(0, 0, -1), down);
  EXPECT_FALSE(above.front);
  ExpectRel(above.form_factor, ParallelClosed(-1, 2, 0.5, 3, 1.5), kClosedFormRel, "above");
  // Edge-on: x in the rectangle's plane (beside it), with two different normals.
  for (const Vec3& n : {Vec3(0, 0, 1), Vec3(0.3, -0.2, 0.9)}) {
    const LoneEmitterReference e = ReferenceLoneEmitter(Vec3(5, 5, 1.5), n, down);
    EXPECT_TRUE(e.edge_on);
    EXPECT_FALSE(e.front);
    EXPECT_EQ(e.form_factor, 0.0);
    EXPECT_EQ(e.solid_angle, 0.0);
  }
  // A vertical rectangle whose plane contains x.
  const LoneEmitterReference g =
      ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 1), Standing(1, 2, 0.0, 0.5));
  EXPECT_TRUE(g.edge_on);
}

// A square of half-size 1e150 passing 1e-150 below x: seen from x it is the lower hemisphere
// (to 1e-300), so clipped to the hemisphere of a normal tilted by alpha from +z it is a lune of
// angle alpha, with solid angle 2 alpha and form factor (1 - cos alpha) / 2. Its two horizon
// vertices are antipodal to within 1e-300, so the reference must cut its long edges to measure it
// (as verify/regressions/near-huge-lone-emitter-full-sphere.json needs too).
TEST(LoneEmitterReference, HugePolygonGrazingXIsALune) {
  const double big = 1e150;
  const std::vector<Vec3> square = {Vec3(-big, -0.75 * big, 0), Vec3(0.75 * big, -big, 0),
                                    Vec3(big, 0.75 * big, 0), Vec3(-0.75 * big, big, 0)};
  const Vec3 x(0.25, -0.5, 1e-150);
  for (const Vec3& n : {Vec3(3, 1, 2), Vec3(-0.2, 0.1, 1), Vec3(1, -1, 0.01)}) {
    const double cos_alpha = n.z / std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    const LoneEmitterReference r = ReferenceLoneEmitter(x, n, square);
    EXPECT_TRUE(r.front);
    ExpectRel(r.solid_angle, 2.0 * std::acos(cos_alpha), 1e-14, "lune area");
    ExpectRel(r.form_factor, 0.5 * (1.0 - cos_alpha), 1e-14, "lune form factor");
  }
}

TEST(LoneEmitterReference, BadInput) {
  const std::vector<Vec3> down = RectFacingDown(0, 1, 0, 1, 1);
  EXPECT_THROW(ReferenceLoneEmitter(Vec3(0.0), Vec3(0.0), down), Error);
  EXPECT_THROW(ReferenceLoneEmitter(Vec3(NAN, 0, 0), Vec3(0, 0, 1), down), Error);
  EXPECT_THROW(ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 1),
                                    std::vector<Vec3>(down.begin(), down.begin() + 2)),
               Error);
}

TEST(LoneEmitterAgrees, Rule) {
  std::string why;
  EXPECT_TRUE(LoneEmitterAgrees(0.25, 0.25 * (1 + 1e-13), &why));
  EXPECT_FALSE(LoneEmitterAgrees(0.25, 0.25 * (1 + 1e-11), &why));
  EXPECT_NE(why.find("tolerance"), std::string::npos) << why;
  EXPECT_TRUE(LoneEmitterAgrees(0.0, 2e-15, nullptr));  // absolute floor (horizon huggers)
  EXPECT_FALSE(LoneEmitterAgrees(0.0, 1e-14, nullptr));
  EXPECT_TRUE(LoneEmitterAgrees(1e-20, 1e-20 * (1 + 1e-13), nullptr));
  EXPECT_FALSE(LoneEmitterAgrees(NAN, 0.5, nullptr));
  EXPECT_FALSE(LoneEmitterAgrees(0.5, INFINITY, nullptr));
}

// The use the campaign makes of it: Irradiance() of a one-face scene, front and back, with
// random triangles, by the rule LoneEmitterAgrees (which also checks that the rule is not too
// tight for the pipeline).
TEST(LoneEmitterReference, AgreesWithIrradianceOfOneFaceScenes) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  int compared = 0;
  for (int c = 0; c < 300; ++c) {
    const Vec3 x(u(rng), u(rng), u(rng));
    const Vec3 n(u(rng), u(rng), u(rng));
    std::vector<Vec3> tri{Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)),
                          Vec3(u(rng), u(rng), u(rng))};
    const LoneEmitterReference r = ReferenceLoneEmitter(x, n, tri);
    const std::vector<scene::Face> faces{scene::Face{tri}};
    const std::vector<scene::SideRadiosity> b{{Vec3(1.0), Vec3(0.0)}};
    const scene::ExactScene exact(faces, b);
    scene::IrradianceOptions o;
    o.want_fragments = true;
    const scene::PointIrradiance h = scene::Irradiance(exact, x, n, o);
    std::string why;
    EXPECT_TRUE(LoneEmitterAgrees(h.H.x, r.front ? r.form_factor : 0.0, &why))
        << why << " case " << c;
    double ff = 0.0, omega = 0.0;
    for (const scene::FaceFragment& f : h.fragments) {
      EXPECT_EQ(f.front, r.front) << "case " << c;
      ff += f.form_factor, omega += f.solid_angle;
    }
    EXPECT_TRUE(LoneEmitterAgrees(std::fabs(ff), r.form_factor, &why)) << why << " case " << c;
    EXPECT_NEAR(std::fabs(omega), r.solid_angle, 1e-12 * r.solid_angle + 1e-14) << "case " << c;
    compared += r.form_factor > 0.0;
  }
  EXPECT_GT(compared, 100);
}

// ---- 2. Parallel rectangles --------------------------------------------------------------------

using Faces = std::vector<std::vector<Vec3>>;

std::optional<double> Parallel(const Faces& f, const Vec3& x = Vec3(0.0),
                               const Vec3& n = Vec3(0, 0, 1), std::string* why = nullptr) {
  return ReferenceParallelRectangles(x, n, f, 0, why);
}

TEST(ParallelRectanglesReference, NoOccluderIsTheClosedForm) {
  const Faces f{RectFacingDown(-1, 1, -1, 1, 2)};
  const std::optional<double> r = Parallel(f);
  ASSERT_TRUE(r);
  const double want = ParallelClosed(-1, 1, -1, 1, 2);
  ExpectRel(*r, want, kClosedFormRel, "no occluder");
  // The lone-emitter reference (a different formula) gives the same.
  ExpectRel(*r, ReferenceLoneEmitter(Vec3(0.0), Vec3(0, 0, 1), f[0]).form_factor, 1e-15, "lone");
  // Orientation of the emitter is ignored.
  ExpectRel(*Parallel({Reversed(f[0])}), want, kClosedFormRel, "reversed");
}

TEST(ParallelRectanglesReference, OccluderCoveringTheLeftHalf) {
  // At z = 1 the occluder [-0.5, 0] x [-0.5, 0.5] projects (scale 2) onto [-1, 0] x [-1, 1].
  const double right = ParallelClosed(0, 1, -1, 1, 2);
  const std::optional<double> r =
      Parallel({RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0, -0.5, 0.5, 1)});
  ASSERT_TRUE(r);
  ExpectRel(*r, right, kClosedFormRel, "left half");
  // A larger occluder clipped to the emitter gives the same.
  const std::optional<double> s =
      Parallel({RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-50, 0, -50, 50, 1)});
  ExpectRel(*s, right, kClosedFormRel, "clipped");
}

TEST(ParallelRectanglesReference, CoplanarOverlappingOccluders) {
  const std::optional<double> r =
      Parallel({RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0, -0.5, 0.5, 1),
                RectFacingDown(-0.25, 0.25, -0.5, 0.5, 1)});
  ASSERT_TRUE(r);
  ExpectRel(*r, ParallelClosed(0.5, 1, -1, 1, 2), kClosedFormRel, "overlap");
}

TEST(ParallelRectanglesReference, OccludersAtTwoHeightsAndAHole) {
  // Left half from z = 1; top right quadrant from z = 0.5 ([0, 0.25]^2 scaled by 4).
  const std::optional<double> r =
      Parallel({RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0, -0.5, 0.5, 1),
                RectFacingDown(0, 0.25, 0, 0.25, 0.5)});
  ASSERT_TRUE(r);
  ExpectRel(*r, ParallelClosed(0, 1, -1, 0, 2), kClosedFormRel, "quadrant");
  // A square hole in the middle of the visible region: the emitter minus [-0.5, 0.5]^2.
  const std::optional<double> h =
      Parallel({RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.25, 0.25, -0.25, 0.25, 1)});
  ASSERT_TRUE(h);
  ExpectRel(*h, ParallelClosed(-1, 1, -1, 1, 2) - ParallelClosed(-0.5, 0.5, -0.5, 0.5, 2),
            kClosedFormRel, "hole");
}

TEST(ParallelRectanglesReference, FullCoverIsZero) {
  EXPECT_EQ(*Parallel({RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0.5, -0.5, 0.5, 1)}),
            0.0);
  // Two occluders sharing an edge, together covering everything.
  EXPECT_EQ(*Parallel({RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0, -0.5, 0.5, 1),
                       RectFacingDown(0, 0.5, -0.5, 0.5, 1)}),
            0.0);
  // Four quadrants at different heights sharing edges (projected).
  EXPECT_EQ(*Parallel({RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0, -0.5, 0, 1),
                       RectFacingDown(0, 0.25, -0.25, 0, 0.5), RectFacingDown(0, 1.5, 0, 1.5, 1.5),
                       RectFacingDown(-0.25, 0, 0, 0.25, 0.5)}),
            0.0);
}

TEST(ParallelRectanglesReference, FacesThatCannotOccludeAreIgnored) {
  const double want = ParallelClosed(-1, 1, -1, 1, 2);
  const std::vector<Vec3> big = RectFacingDown(-10, 10, -10, 10, 0);
  Faces f{RectFacingDown(-1, 1, -1, 1, 2),
          RectFacingDown(-10, 10, -10, 10, 3),   // beyond the emitter
          RectFacingDown(-10, 10, -10, 10, -1),  // behind x
          big,                                   // in x's plane
          RectFacingDown(1, 3, -1, 1, 2)};       // in the emitter's plane, sharing an edge
  ExpectRel(*Parallel(f), want, kClosedFormRel, "ignored");
}

TEST(ParallelRectanglesReference, OtherAxesAndOffsets) {
  // The left-half configuration rotated (n = -x) and shifted by a dyadic offset: same value.
  const double right = ParallelClosed(0, 1, -1, 1, 2);
  const Vec3 off(0.375, -1.25, 2.5);
  Faces f{RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0, -0.5, 0.5, 1)};
  for (auto& face : f) {
    for (Vec3& v : face) v = Rotate(v) + off;
  }
  const std::optional<double> r = Parallel(f, off, Rotate(Vec3(0, 0, 0.5)));
  ASSERT_TRUE(r);
  ExpectRel(*r, right, kClosedFormRel, "rotated");
  // Looking down (n = -z) at a rectangle below.
  const std::optional<double> d =
      Parallel({RectFacingDown(-1, 1, -1, 1, -2), RectFacingDown(-0.5, 0, -0.5, 0.5, -1)},
               Vec3(0.0), Vec3(0, 0, -4));
  ASSERT_TRUE(d);
  ExpectRel(*d, right, kClosedFormRel, "down");
}

TEST(ParallelRectanglesReference, PreconditionFailures) {
  const Faces ok{RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0, -0.5, 0.5, 1)};
  std::string why;
  EXPECT_FALSE(Parallel(ok, Vec3(0.0), Vec3(0, 1, 1), &why));
  EXPECT_NE(why.find("axis"), std::string::npos) << why;
  EXPECT_FALSE(Parallel(ok, Vec3(0.0), Vec3(0.0), &why));
  EXPECT_FALSE(Parallel(ok, Vec3(0.0), Vec3(1, 0, 0), &why));   // faces not perpendicular to n
  EXPECT_FALSE(Parallel(ok, Vec3(0.0), Vec3(0, 0, -1), &why));  // emitter behind x
  EXPECT_NE(why.find("above"), std::string::npos) << why;
  EXPECT_FALSE(Parallel(ok, Vec3(0, 0, 2), Vec3(0, 0, 1), &why));  // emitter in x's plane
  EXPECT_FALSE(Parallel(ok, Vec3(NAN, 0, 0), Vec3(0, 0, 1), &why));
  EXPECT_FALSE(ReferenceParallelRectangles(Vec3(0.0), Vec3(0, 0, 1), ok, 2, &why));
  // Not rectangles: a triangle, a skewed quad, a quad with a diagonal edge, a vertical one.
  const Faces bad[] = {
      {RectFacingDown(-1, 1, -1, 1, 2), {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)}},
      {RectFacingDown(-1, 1, -1, 1, 2),
       {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1.5, 1, 1), Vec3(0.5, 1, 1)}},
      {RectFacingDown(-1, 1, -1, 1, 2),
       {Vec3(0, 0, 1), Vec3(1, 1, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)}},
      {RectFacingDown(-1, 1, -1, 1, 2),
       {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 0, 1.5), Vec3(0, 0, 1.5)}},
      {RectFacingDown(-1, 1, -1, 1, 2),
       {Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 1, 1)}},
  };
  for (const Faces& f : bad) {
    why.clear();
    EXPECT_FALSE(Parallel(f, Vec3(0.0), Vec3(0, 0, 1), &why));
    EXPECT_NE(why.find("face 1"), std::string::npos) << why;
  }
  // A face in the emitter's plane overlapping it: no visibility order.
  EXPECT_FALSE(Parallel({RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(0, 3, 0, 3, 2)}, Vec3(0.0),
                        Vec3(0, 0, 1), &why));
  EXPECT_NE(why.find("emitter's plane"), std::string::npos) << why;
}

// What the campaign compares: Irradiance() of the scene with the emitter facing x.
TEST(ParallelRectanglesReference, AgreesWithIrradiance) {
  const Faces configs[] = {
      {RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0, -0.5, 0.5, 1)},
      {RectFacingDown(-1, 1, -1, 1, 2), RectFacingDown(-0.5, 0, -0.5, 0.5, 1),
       RectFacingDown(-0.25, 0.25, -0.5, 0.5, 1), RectFacingDown(0, 0.25, 0, 0.25, 0.5)},
      {RectFacingDown(-3, 1, -1, 2, 1.75), RectFacingDown(-0.3, 0.1, -0.2, 0.7, 0.6),
       RectFacingDown(-0.1, 0.4, 0.1, 0.3, 1.2)},
  };
  for (const Faces& f : configs) {
    const std::optional<double> r = Parallel(f);
    ASSERT_TRUE(r);
    std::vector<scene::Face> faces;
    std::vector<scene::SideRadiosity> b;
    for (std::size_t i = 0; i < f.size(); ++i) {
      faces.push_back(scene::Face{f[i]});
      b.push_back({Vec3(i == 0 ? 1.0 : 0.0), Vec3(0.0)});
    }
    const scene::ExactScene exact(faces, b);
    const scene::PointIrradiance h = scene::Irradiance(exact, Vec3(0.0), Vec3(0, 0, 1));
    std::string why;
    EXPECT_TRUE(LoneEmitterAgrees(h.H.x, *r, &why)) << why;
  }
}

// ---- 3. Plane split ----------------------------------------------------------------------------

struct SplitCase {
  std::vector<Vec3> polygon;
  Vec3 p0, p1, p2;
};

// Random convex polygons (rounded: a few ulps off planar) and planes of several kinds: generic,
// nearly collinear splitter triples, planes through a vertex, axis planes through a vertex
// coordinate, and far offsets.
SplitCase RandomSplitCase(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), ang(0.0, 2 * kPi), lg(-3.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 4), count(3, 8);
  const Vec3 offset = kind(rng) == 0 ? Vec3(1e6 * u(rng), 1e6 * u(rng), 1e6 * u(rng)) : Vec3(0.0);
  const Vec3 c = offset + Vec3(u(rng), u(rng), u(rng));
  Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
  a /= std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  b -= (b.x * a.x + b.y * a.y + b.z * a.z) * a;
  b /= std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
  const double r = std::pow(10.0, lg(rng));
  const int m = count(rng);
  std::vector<double> t(static_cast<std::size_t>(m));
  for (double& x : t) x = ang(rng);
  std::sort(t.begin(), t.end());
  SplitCase k;
  for (double x : t) k.polygon.push_back(c + r * std::cos(x) * a + r * std::sin(x) * b);
  const Vec3 inside = c + 0.3 * r * (u(rng) * a + u(rng) * b);
  switch (kind(rng)) {
    case 0:  // generic plane through a point of the polygon
      k.p0 = inside;
      k.p1 = inside + Vec3(u(rng), u(rng), u(rng));
      k.p2 = inside + Vec3(u(rng), u(rng), u(rng));
      break;
    case 1: {  // sliver: p0, p1, p2 nearly collinear
      const Vec3 d(u(rng), u(rng), u(rng)), e(u(rng), u(rng), u(rng));
      k.p0 = inside - 3.0 * d;
      k.p1 = inside + 2.0 * d;
      k.p2 = inside + 5.0 * d + 1e-9 * e;
      break;
    }
    case 2: {  // through a vertex
      const Vec3& v = k.polygon[static_cast<std::size_t>(count(rng)) % k.polygon.size()];
      k.p0 = v;
      k.p1 = inside;
      k.p2 = v + Vec3(u(rng), u(rng), u(rng));
      break;
    }
    case 3: {  // axis plane through a vertex coordinate (exact zeros)
      const Vec3& v = k.polygon[0];
      k.p0 = v;
      k.p1 = v + Vec3(0, 1, 0);
      k.p2 = v + Vec3(0, 0, 1);
      break;
    }
    default:  // tiny-scale plane far from its defining points' span
      k.p0 = inside;
      k.p1 = inside + 1e-7 * Vec3(u(rng), u(rng), u(rng));
      k.p2 = inside + 1e-7 * Vec3(u(rng), u(rng), u(rng));
      break;
  }
  return k;
}

SplitCheck Check(const SplitCase& k, const hemisphere::PlaneSplit& s) {
  return CheckSplitAgainstCgal(k.polygon, k.p0, k.p1, k.p2, s);
}
hemisphere::PlaneSplit Split(const SplitCase& k) {
  return hemisphere::SplitByPlane(k.polygon, k.p0, k.p1, k.p2);
}

TEST(SplitCheck, RandomSplitsAgreeWithinTheBound) {
  std::mt19937_64 rng(7);
  double worst = 0.0;
  int split = 0, zeros = 0;
  for (int c = 0; c < 3000; ++c) {
    const SplitCase k = RandomSplitCase(rng);
    const hemisphere::PlaneSplit s = Split(k);
    const SplitCheck r = Check(k, s);
    ASSERT_TRUE(r.agrees) << "case " << c << ": " << r.detail;
    EXPECT_LT(r.worst_error_over_bound, 1.0);
    worst = std::max(worst, r.worst_error_over_bound);
    split += s.crossings > 0;
    for (Sign x : s.sides) zeros += x == Sign::Zero;
  }
  EXPECT_GT(split, 1000);
  EXPECT_GT(zeros, 200);
  EXPECT_GT(worst, 0.0);  // the crossing points are rounded: the check measures something
  RecordProperty("worst_error_over_bound", std::to_string(worst));
  std::printf("worst error / bound over the random splits: %.3g\n", worst);
}

TEST(SplitCheck, ExactlyPlanarPolygonWithVerticesOnThePlane) {
  // A hexagon in z = 0 with two vertices on the plane x = 0, and a square cut through two
  // opposite corners (all sides exact zeros or strict).
  const SplitCase hex{{Vec3(0, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(-1, 1, 0),
                       Vec3(-1, -1, 0)},
                      Vec3(0.0),
                      Vec3(0, 1, 0),
                      Vec3(0, 0, 1)};
  const hemisphere::PlaneSplit s = Split(hex);
  EXPECT_EQ(s.crossings, 0u);
  EXPECT_EQ(s.back.size(), 4u);
  EXPECT_EQ(s.front.size(), 4u);
  const SplitCheck r = Check(hex, s);
  EXPECT_TRUE(r.agrees) << r.detail;
  const SplitCase diag{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)},
                       Vec3(0.0),
                       Vec3(1, 1, 0),
                       Vec3(0, 0, 1)};
  EXPECT_TRUE(Check(diag, Split(diag)).agrees);
  // One crossing and one vertex on the plane.
  const SplitCase one{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)},
                      Vec3(0.0),
                      Vec3(0.75, 1, 0),
                      Vec3(0, 0, 1)};
  const hemisphere::PlaneSplit o = Split(one);
  EXPECT_EQ(o.crossings, 1u);
  EXPECT_TRUE(Check(one, o).agrees) << Check(one, o).detail;
}

// The bug SplitByPlane's accurately rounded normal fixed (polygon_bsp.cc): with the plain double
// cross product, a nearly collinear splitter triple turns the normal by ~eps / sin(angle), and
// the crossing points leave the exact plane by far more than the bound. The check must see it.
hemisphere::PlaneSplit PlainNormalSplit(const SplitCase& k) {
  hemisphere::PlaneSplit out = Split(k);
  out.front.clear(), out.back.clear();
  const Vec3 u = k.p1 - k.p0, w = k.p2 - k.p0;
  const Vec3 n(u.y * w.z - u.z * w.y, u.z * w.x - u.x * w.z, u.x * w.y - u.y * w.x);
  const auto value = [&](const Vec3& q) {
    const Vec3 e = q - k.p0;
    return n.x * e.x + n.y * e.y + n.z * e.z;
  };
  const std::size_t m = k.polygon.size();
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m;
    const int si = robust::ToInt(out.sides[i]), sj = robust::ToInt(out.sides[j]);
    if (si >= 0) out.front.push_back(k.polygon[i]);
    if (si <= 0) out.back.push_back(k.polygon[i]);
    if (si * sj < 0) {
      const double oa = value(k.polygon[i]), ob = value(k.polygon[j]);
      const double t = std::clamp(oa / (oa - ob), 0.0, 1.0);
      const Vec3 q = k.polygon[i] + t * (k.polygon[j] - k.polygon[i]);
      out.front.push_back(q);
      out.back.push_back(q);
    }
  }
  return out;
}

TEST(SplitCheck, PlainDoubleNormalIsCaughtOnSliverSplitters) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int tried = 0, caught = 0;
  for (int c = 0; c < 200; ++c) {
    SplitCase k;
    for (int i = 0; i < 4; ++i) {
      k.polygon.push_back(Vec3(u(rng), u(rng), 0.1 * u(rng)));
    }
    std::sort(k.polygon.begin(), k.polygon.end(), [](const Vec3& a, const Vec3& b) {
      return std::atan2(a.y, a.x) < std::atan2(b.y, b.x);
    });
    const Vec3 d(u(rng), u(rng), u(rng)), e(u(rng), u(rng), u(rng));
    k.p0 = Vec3(0.1 * u(rng), 0.1 * u(rng), 0.0) - 3.0 * d;
    k.p1 = k.p0 + 5.0 * d;
    k.p2 = k.p0 + 8.0 * d + 1e-10 * e;
    const hemisphere::PlaneSplit good = Split(k);
    if (good.crossings == 0) continue;
    ASSERT_TRUE(Check(k, good).agrees) << Check(k, good).detail;
    ++tried;
    caught += !Check(k, PlainNormalSplit(k)).agrees;
  }
  EXPECT_GT(tried, 50);
  EXPECT_GT(caught, tried * 9 / 10) << caught << " of " << tried;
}

// Coordinates near 1e52 with a vertex a few ulps from the plane, where |A - B|^2 ~ 1e311 would
// overflow: the bound is evaluated dividing before multiplying, holds, and still catches a
// crossing moved by a little more than it
// (verify/regressions/near-scale-ulps-split-crossing-bound.json).
TEST(SplitCheck, BoundAtLargeScaleWithAVertexNearThePlane) {
  const SplitCase k{
      {Vec3(0x1.5800000000003p+173, 0x0p+0, 0x1.4p+171), Vec3(0x1.6p+171, 0x1p+172, 0x1.4p+171),
       Vec3(0x1.5800000000003p+173, -0x1.8p+173, -0x1.8p+170)},
      Vec3(-0x1.1p+173, -0x1.1000000000002p+173, -0x1.ffffffffffffdp+170),
      Vec3(0x1.58p+173, 0x0p+0, 0x1.4p+171),
      Vec3(-0x1p+169, -0x1.08p+174, -0x1.0000000000003p+171)};
  const hemisphere::PlaneSplit s = Split(k);
  ASSERT_EQ(s.crossings, 2u);
  const SplitCheck r = Check(k, s);
  EXPECT_TRUE(r.agrees) << r.detail;
  EXPECT_LT(r.worst_error_over_bound, 1.0);
  std::size_t q = 0;
  while (std::find(k.polygon.begin(), k.polygon.end(), s.front[q]) != k.polygon.end()) ++q;
  hemisphere::PlaneSplit w = s;
  w.front[q].y += 1e-12 * std::fabs(w.front[q].x);  // 1e40: the bound is about 1e38
  EXPECT_FALSE(Check(k, w).agrees);
}

TEST(SplitCheck, PlantedWrongSplitsAreCaught) {
  std::mt19937_64 rng(11);
  int planted = 0;
  for (int c = 0; c < 400 && planted < 40; ++c) {
    const SplitCase k = RandomSplitCase(rng);
    const hemisphere::PlaneSplit s = Split(k);
    if (s.crossings == 0) continue;
    ++planted;
    ASSERT_TRUE(Check(k, s).agrees);
    // The first crossing point in front.
    std::size_t q = 0;
    while (std::find(k.polygon.begin(), k.polygon.end(), s.front[q]) != k.polygon.end()) ++q;
    ASSERT_LT(q, s.front.size());
    {
      hemisphere::PlaneSplit w = s;  // a crossing moved by 1e-6 (relative to its size)
      w.front[q].x += 1e-6 * std::max(1.0, std::fabs(w.front[q].x));
      const SplitCheck r = Check(k, w);
      EXPECT_FALSE(r.agrees) << "case " << c;
      EXPECT_NE(r.detail.find("crossing"), std::string::npos) << r.detail;
    }
    {
      hemisphere::PlaneSplit w = s;  // the same in back, by a few thousand ulps
      const std::size_t b = static_cast<std::size_t>(
          std::find(w.back.begin(), w.back.end(), s.front[q]) - w.back.begin());
      ASSERT_LT(b, w.back.size());
      for (int i = 0; i < 4096; ++i) w.back[b].y = std::nextafter(w.back[b].y, INFINITY);
      w.back[b].z = std::nextafter(w.back[b].z, -INFINITY);
      const SplitCheck r = Check(k, w);
      EXPECT_FALSE(r.agrees) << "case " << c << " worst " << Check(k, s).worst_error_over_bound;
    }
    {
      hemisphere::PlaneSplit w = s;  // a vertex dropped
      const std::size_t v = q == 0 ? 1 : 0;
      w.front.erase(w.front.begin() + static_cast<std::ptrdiff_t>(v));
      EXPECT_FALSE(Check(k, w).agrees) << "case " << c;
    }
    {
      hemisphere::PlaneSplit w = s;  // a side flipped
      w.sides[0] = w.sides[0] == Sign::Positive ? Sign::Negative : Sign::Positive;
      const SplitCheck r = Check(k, w);
      EXPECT_FALSE(r.agrees) << "case " << c;
      EXPECT_NE(r.detail.find("side"), std::string::npos) << r.detail;
    }
    {
      hemisphere::PlaneSplit w = s;  // front and back swapped
      std::swap(w.front, w.back);
      EXPECT_FALSE(Check(k, w).agrees) << "case " << c;
    }
    {
      hemisphere::PlaneSplit w = s;  // an input vertex off by one ulp
      const std::size_t v = q == 0 ? 1 : 0;
      w.front[v].x = std::nextafter(w.front[v].x, INFINITY);
      EXPECT_FALSE(Check(k, w).agrees) << "case " << c;
    }
    {
      hemisphere::PlaneSplit w = s;  // crossing count wrong
      ++w.crossings;
      EXPECT_FALSE(Check(k, w).agrees) << "case " << c;
    }
    {
      hemisphere::PlaneSplit w = s;  // a crossing replaced by an endpoint of its edge
      w.front[q] = k.polygon[0];
      EXPECT_FALSE(Check(k, w).agrees) << "case " << c;
    }
  }
  EXPECT_GE(planted, 40);
}

}  // namespace
}  // namespace nusselt::verify
