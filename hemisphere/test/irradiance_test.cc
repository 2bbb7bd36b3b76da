// hemisphere/test/irradiance_test.cc — exact brute-force irradiance (eq. 4) against closed-form
// form factors (parallel and perpendicular rectangles, straddling the horizon, tiny and far),
// closed rooms with non-convex faces (covered == 1), back faces, order independence and errors.
#include "nusselt/hemisphere/irradiance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/robust/error.h"

namespace nusselt::hemisphere {
namespace {

constexpr double kRel = 1e-12;

// Rectangle [x0, x1] x [y0, y1] in the plane z = c, facing -z (towards the origin when c > 0).
SceneFace CeilingRect(double x0, double x1, double y0, double y1, double c, int id, Vec3 b) {
  return SceneFace{{{x0, y0, c}, {x0, y1, c}, {x1, y1, c}, {x1, y0, c}}, id, b};
}
// Rectangle [x0, x1] x [z0, z1] in the plane y = c, facing -y.
SceneFace WallRect(double x0, double x1, double z0, double z1, double c, int id, Vec3 b) {
  return SceneFace{{{x0, c, z0}, {x1, c, z0}, {x1, c, z1}, {x0, c, z1}}, id, b};
}

void ExpectRel(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, kRel * std::fabs(want)) << what << " got " << got << " want " << want;
}

TEST(Irradiance, ParallelRectangleClosedForm) {
  const Vec3 b(1.0, 2.0, 0.5);
  for (double a : {0.1, 1.0, 3.0, 100.0}) {
    for (double bb : {0.2, 1.0, 7.0}) {
      for (double c : {0.01, 1.0, 10.0}) {
        const ExactScene corner({CeilingRect(0, a, 0, bb, c, 0, b)});
        const double f = ParallelRectangleFormFactor(a, bb, c);
        const PointIrradiance r = Irradiance(corner, Vec3(0.0), Vec3(0, 0, 2.5));
        ExpectRel(r.covered, f, "corner covered");
        for (int k = 0; k < 3; ++k) ExpectRel(r.H[k], b[k] * f, "corner H");
        // Centred: four corner rectangles.
        const ExactScene centred({CeilingRect(-a, a, -bb, bb, c, 0, b)});
        ExpectRel(Irradiance(centred, Vec3(0.0), Vec3(0, 0, 1)).H.x, 4 * f, "centred H");
      }
    }
  }
}

TEST(Irradiance, PerpendicularRectangleClosedFormAndHorizon) {
  const Vec3 b(3.0);
  for (double a : {0.1, 1.0, 5.0}) {
    for (double bb : {0.3, 1.0, 20.0}) {
      for (double c : {0.05, 1.0, 4.0}) {
        const double f = PerpendicularRectangleFormFactor(a, bb, c);
        const ExactScene above({WallRect(0, bb, 0, a, c, 0, b)});
        ExpectRel(Irradiance(above, Vec3(0.0), Vec3(0, 0, 1)).H.x, 3 * f, "perpendicular");
        // Straddling the horizon: only the part above it counts.
        const ExactScene straddle({WallRect(0, bb, -2.0 * a, a, c, 0, b)});
        ExpectRel(Irradiance(straddle, Vec3(0.0), Vec3(0, 0, 1)).H.x, 3 * f, "straddling");
        // Offset sideways: two perpendicular rectangles.
        const ExactScene offset({WallRect(-bb, 0.5 * bb, -a, a, c, 0, b)});
        const double f2 = f + PerpendicularRectangleFormFactor(a, 0.5 * bb, c);
        ExpectRel(Irradiance(offset, Vec3(0.0), Vec3(0, 0, 1)).covered, f2, "offset");
      }
    }
  }
}

TEST(Irradiance, TinyFarRectangle) {
  const ExactScene s({CeilingRect(0, 1e-6, 0, 1e-6, 1e3, 0, Vec3(1.0))});
  const double f = ParallelRectangleFormFactor(1e-6, 1e-6, 1e3);
  const PointIrradiance r = Irradiance(s, Vec3(0.0), Vec3(0, 0, 1));
  ExpectRel(r.H.x, f, "tiny far");
  EXPECT_GT(f, 0.0);
}

// A square of half-size 1e150 passing 1e-150 below x is, seen from x, the lower hemisphere (to
// 1e-300); clipped to the hemisphere of a normal tilted by alpha from +z it is a lune of angle
// alpha: solid angle 2 alpha, form factor (1 - cos alpha) / 2. Its horizon edge joins two
// vertices antipodal to within 1e-300, from whose directions alone the edge's circle is lost
// (convex_polygon.h MeasureDirections): the fuzz campaign measured 3.87 sr for 3.75 on such a
// case.
TEST(Irradiance, HugePolygonGrazingXIsALune) {
  const double big = 1e150;
  const SceneFace square{{Vec3(-big, -0.75 * big, 0), Vec3(0.75 * big, -big, 0),
                          Vec3(big, 0.75 * big, 0), Vec3(-0.75 * big, big, 0)},
                         0,
                         Vec3(1.0)};
  const ExactScene scene({square});
  const Vec3 x(0.25, -0.5, 1e-150);
  for (const Vec3& n : {Vec3(3, 1, 2), Vec3(-0.2, 0.1, 1), Vec3(1, -1, 0.01)}) {
    const double cos_alpha = n.z / std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    const PointIrradiance p = Irradiance(scene, x, n, {.want_fragments = true});
    ASSERT_EQ(p.fragments.size(), 1u);
    ExpectRel(p.fragments[0].solid_angle, 2.0 * std::acos(cos_alpha), "lune area");
    ExpectRel(p.H.x, 0.5 * (1.0 - cos_alpha), "lune form factor");
  }
}

TEST(Irradiance, BackFacesOccludeButEmitNothing) {
  // An emitter behind a back-facing occluder half covering it.
  std::vector<SceneFace> faces{CeilingRect(0, 1, 0, 1, 2, 0, Vec3(1.0))};
  SceneFace occ = CeilingRect(0, 1, 0, 0.5, 1, 1, Vec3(5.0));
  std::reverse(occ.vertices.begin(), occ.vertices.end());  // faces +z: seen from behind
  faces.push_back(occ);
  const ExactScene s(faces);
  IrradianceOptions o;
  o.want_fragments = true;
  const PointIrradiance r = Irradiance(s, Vec3(0.0), Vec3(0, 0, 1), o);
  const double f_occ = ParallelRectangleFormFactor(1, 0.5, 1);
  // Seen from the origin the occluder covers [0,2]x[0,1] at z = 2: all of the emitter.
  EXPECT_NEAR(r.covered, f_occ, 1e-12);
  EXPECT_NEAR(r.H.x, 0.0, 1e-15);
  ASSERT_EQ(r.fragments.size(), 1u);
  EXPECT_EQ(r.fragments[0].face, 1);
  EXPECT_FALSE(r.fragments[0].front);
  o.cull_backfaces = true;
  const PointIrradiance c = Irradiance(s, Vec3(0.0), Vec3(0, 0, 1), o);
  ExpectRel(c.H.x, ParallelRectangleFormFactor(1, 1, 2), "culled");
  ExpectRel(c.covered, c.H.x, "culled covered");
}

// A room with an L-shaped floor and ceiling (non-convex faces), walls facing inward.
std::vector<SceneFace> LRoom() {
  const std::vector<Vec3> l{{0, 0, 0}, {4, 0, 0}, {4, 2, 0}, {2, 2, 0}, {2, 4, 0}, {0, 4, 0}};
  const double h = 3.0;
  std::vector<SceneFace> faces;
  SceneFace floor{l, 0, Vec3(0.0)};  // counter-clockwise seen from +z: faces into the room
  SceneFace ceiling{{}, 1, Vec3(1.0)};
  for (auto it = l.rbegin(); it != l.rend(); ++it) ceiling.vertices.push_back(*it + Vec3(0, 0, h));
  faces.push_back(floor);
  faces.push_back(ceiling);
  for (std::size_t i = 0; i < l.size(); ++i) {
    const Vec3 a = l[i], b = l[(i + 1) % l.size()];
    // Seen from inside (left of a -> b), counter-clockwise: a, a + h, b + h, b.
    faces.push_back(SceneFace{{a, a + Vec3(0, 0, h), b + Vec3(0, 0, h), b},
                              static_cast<int>(faces.size()),
                              Vec3(0.25 * double(i), 0.0, 1.0)});
  }
  return faces;
}

TEST(Irradiance, ClosedRoomWithNonConvexFacesIsCovered) {
  const ExactScene room(LRoom());
  EXPECT_GT(room.piece_count(), room.face_count());
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(0.01, 1.99), w(0.01, 2.99);
  std::normal_distribution<double> nd;
  for (int i = 0; i < 100; ++i) {
    Vec3 x(u(g), u(g), w(g));
    if (i % 2) x += Vec3(i % 4 == 1 ? 2.0 : 0.0, i % 4 == 3 ? 2.0 : 0.0, 0.0);
    if (i % 5 == 0) x.z = 1e-6;
    const Vec3 n(nd(g), nd(g), nd(g));
    const PointIrradiance r = Irradiance(room, x, n);
    ASSERT_NEAR(r.covered, 1.0, 1e-12) << i;
    EXPECT_TRUE(r.fully_covered);
  }
}

// Random tilted triangles cutting through each other inside a closed room: PolygonBsp splits
// them by each other's planes with rounded crossing points, so its pieces are in general neither
// exactly planar nor exactly convex until decomposed (regression: covered reached 1.5 on a real
// mesh before polygon_bsp.cc decomposed its cut pieces).
TEST(Irradiance, InterpenetratingTrianglesInAClosedRoom) {
  std::mt19937_64 g(23);
  std::uniform_real_distribution<double> u(0.5, 3.5), d(-0.6, 0.6);
  std::vector<SceneFace> faces;
  for (int i = 0; i < 150; ++i) {
    const Vec3 c(u(g), u(g), u(g) * 0.75);
    faces.push_back(SceneFace{
        {c + Vec3(d(g), d(g), d(g)), c + Vec3(d(g), d(g), d(g)), c + Vec3(d(g), d(g), d(g))},
        i,
        Vec3(i % 7 == 0 ? 1.0 : 0.0)});
  }
  // The room [0, 4] x [0, 4] x [0, 3], walls facing inward, after the triangles.
  const Vec3 lo(0.0), hi(4.0, 4.0, 3.0);
  int id = 1000;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      Vec3 o = lo, e1(0.0), e2(0.0);
      o[axis] = side ? hi[axis] : lo[axis];
      e1[a1] = hi[a1] - lo[a1];
      e2[a2] = hi[a2] - lo[a2];
      // e1 x e2 points along +axis: counter-clockwise (o, o+e1, o+e1+e2, o+e2) faces +axis.
      std::vector<Vec3> q{o, o + e1, o + e1 + e2, o + e2};
      if (side == 1) std::reverse(q.begin(), q.end());
      faces.push_back(SceneFace{q, id++, Vec3(0.0, 0.0, 0.5)});
    }
  }
  const ExactScene scene(faces);
  EXPECT_GT(scene.bsp().split_count(), 100u);
  // Every piece the order hands out is exactly planar and convex (ProjectConvex's precondition).
  std::size_t visited = 0;
  scene.bsp().FrontToBack(Vec3(2.0, 2.0, 1.5), [&](const ScenePolygon& p) {
    ++visited;
    EXPECT_TRUE(AnalyzeFace(p.vertices).convex) << "piece of face " << p.id;
    return true;
  });
  EXPECT_GT(visited, faces.size());
  std::shuffle(faces.begin(), faces.end(), g);
  const ExactScene shuffled(faces);
  std::normal_distribution<double> nd;
  for (int i = 0; i < 25; ++i) {
    const Vec3 x(u(g), u(g), u(g) * 0.75);
    const Vec3 n(nd(g), nd(g), nd(g));
    const PointIrradiance r = Irradiance(scene, x, n);
    ASSERT_NEAR(r.covered, 1.0, 1e-12) << i;
    const PointIrradiance s = Irradiance(shuffled, x, n);
    ASSERT_NEAR(s.covered, 1.0, 1e-12) << i;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(r.H[k], s.H[k], 1e-12 * std::fabs(r.H[k]) + 1e-300) << i;
  }
}

TEST(Irradiance, OrderIndependence) {
  std::vector<SceneFace> faces = LRoom();
  // A floating emitter and an occluding box-ish pair of quads.
  faces.push_back(CeilingRect(0.5, 1.5, 0.5, 1.0, 2.5, 100, Vec3(10.0, 5.0, 1.0)));
  faces.push_back(CeilingRect(0.2, 1.2, 0.2, 0.9, 1.5, 101, Vec3(0.0)));
  const ExactScene a(faces);
  std::mt19937_64 g(5);
  std::shuffle(faces.begin(), faces.end(), g);
  const ExactScene b(faces);
  IrradianceOptions o;
  o.want_fragments = true;
  std::uniform_real_distribution<double> u(0.05, 1.95);
  for (int i = 0; i < 40; ++i) {
    const Vec3 x(u(g), u(g), 0.5 * u(g));
    const Vec3 n(0.1 * u(g), -0.2, 1.0);
    const PointIrradiance ra = Irradiance(a, x, n, o), rb = Irradiance(b, x, n, o);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(ra.H[k], rb.H[k], 1e-12 * std::max(1e-300, std::fabs(ra.H[k]))) << i;
    }
    ASSERT_EQ(ra.fragments.size(), rb.fragments.size());
    for (std::size_t k = 0; k < ra.fragments.size(); ++k) {
      EXPECT_EQ(ra.fragments[k].face, rb.fragments[k].face);
      EXPECT_NEAR(ra.fragments[k].form_factor, rb.fragments[k].form_factor, 1e-12);
    }
  }
}

TEST(Irradiance, Errors) {
  const ExactScene s({CeilingRect(0, 1, 0, 1, 1, 0, Vec3(1.0))});
  try {
    Irradiance(s, Vec3(0.0, std::nan(""), 0.0), Vec3(0, 0, 1));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNonFiniteInput);
  }
  try {
    Irradiance(s, Vec3(0.0), Vec3(0.0));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDegenerateInput);
  }
  try {
    ExactScene bad({SceneFace{{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}, 7, Vec3(0.0)}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDegenerateInput);
    EXPECT_NE(std::string(e.what()).find("face 7"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nusselt::hemisphere
