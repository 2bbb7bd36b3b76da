// scene/test/irradiance_test.cc — exact brute-force irradiance (eq. 4) against closed-form
// form factors (parallel and perpendicular rectangles, straddling the horizon, tiny and far),
// closed rooms with non-convex faces (covered == 1), back faces one- and two-sided, order
// independence and errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>

#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/exact_scene.h"

namespace nusselt::scene {
namespace {

using hemisphere::AnalyzeFace;
using hemisphere::ParallelRectangleFormFactor;
using hemisphere::PerpendicularRectangleFormFactor;
using hemisphere::ScenePolygon;

constexpr double kRel = 1e-12;

// A face and the radiosity of its sides, kept together while a test builds its scene.
struct LitFace {
  Face face;
  SideRadiosity b;
};

// The ExactScene of `lit`, face k = lit[k].
ExactScene Build(const std::vector<LitFace>& lit, std::span<const int> rank = {}) {
  std::vector<Face> faces;
  std::vector<SideRadiosity> b;
  for (const LitFace& f : lit) {
    faces.push_back(f.face);
    b.push_back(f.b);
  }
  return ExactScene(faces, b, rank);
}

LitFace Lit(std::vector<Vec3> v, Vec3 front, Vec3 back = Vec3(0.0)) {
  Face f;
  f.vertices = std::move(v);
  return LitFace{std::move(f), SideRadiosity{front, back}};
}

// Rectangle [x0, x1] x [y0, y1] in the plane z = c, facing -z (towards the origin when c > 0).
LitFace CeilingRect(double x0, double x1, double y0, double y1, double c, Vec3 b) {
  return Lit({{x0, y0, c}, {x0, y1, c}, {x1, y1, c}, {x1, y0, c}}, b);
}
// Rectangle [x0, x1] x [z0, z1] in the plane y = c, facing -y.
LitFace WallRect(double x0, double x1, double z0, double z1, double c, Vec3 b) {
  return Lit({{x0, c, z0}, {x1, c, z0}, {x1, c, z1}, {x0, c, z1}}, b);
}

void ExpectRel(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, kRel * std::fabs(want)) << what << " got " << got << " want " << want;
}

TEST(Irradiance, ParallelRectangleClosedForm) {
  const Vec3 b(1.0, 2.0, 0.5);
  for (double a : {0.1, 1.0, 3.0, 100.0}) {
    for (double bb : {0.2, 1.0, 7.0}) {
      for (double c : {0.01, 1.0, 10.0}) {
        const ExactScene corner = Build({CeilingRect(0, a, 0, bb, c, b)});
        const double f = ParallelRectangleFormFactor(a, bb, c);
        const PointIrradiance r = Irradiance(corner, Vec3(0.0), Vec3(0, 0, 2.5));
        ExpectRel(r.covered, f, "corner covered");
        for (int k = 0; k < 3; ++k) ExpectRel(r.H[k], b[k] * f, "corner H");
        // Centred: four corner rectangles.
        const ExactScene centred = Build({CeilingRect(-a, a, -bb, bb, c, b)});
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
        const ExactScene above = Build({WallRect(0, bb, 0, a, c, b)});
        ExpectRel(Irradiance(above, Vec3(0.0), Vec3(0, 0, 1)).H.x, 3 * f, "perpendicular");
        // Straddling the horizon: only the part above it counts.
        const ExactScene straddle = Build({WallRect(0, bb, -2.0 * a, a, c, b)});
        ExpectRel(Irradiance(straddle, Vec3(0.0), Vec3(0, 0, 1)).H.x, 3 * f, "straddling");
        // Offset sideways: two perpendicular rectangles.
        const ExactScene offset = Build({WallRect(-bb, 0.5 * bb, -a, a, c, b)});
        const double f2 = f + PerpendicularRectangleFormFactor(a, 0.5 * bb, c);
        ExpectRel(Irradiance(offset, Vec3(0.0), Vec3(0, 0, 1)).covered, f2, "offset");
      }
    }
  }
}

TEST(Irradiance, TinyFarRectangle) {
  const ExactScene s = Build({CeilingRect(0, 1e-6, 0, 1e-6, 1e3, Vec3(1.0))});
  const double f = ParallelRectangleFormFactor(1e-6, 1e-6, 1e3);
  const PointIrradiance r = Irradiance(s, Vec3(0.0), Vec3(0, 0, 1));
  ExpectRel(r.H.x, f, "tiny far");
  EXPECT_GT(f, 0.0);
}

// A square of half-size 1e150 passing 1e-150 below x is, seen from x, the lower hemisphere (to
// 1e-300); clipped to the hemisphere of a normal tilted by alpha from +z it is a lune of angle
// alpha: solid angle 2 alpha, form factor (1 - cos alpha) / 2. Its horizon edge joins two
// vertices antipodal to within 1e-300, from whose directions alone the edge's circle is lost, so
// it is measured through a midpoint on its own circle (convex_polygon.h MeasureDirections).
TEST(Irradiance, HugePolygonGrazingXIsALune) {
  const double big = 1e150;
  const ExactScene scene = Build({Lit({Vec3(-big, -0.75 * big, 0), Vec3(0.75 * big, -big, 0),
                                       Vec3(big, 0.75 * big, 0), Vec3(-0.75 * big, big, 0)},
                                      Vec3(1.0))});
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
  std::vector<LitFace> faces{CeilingRect(0, 1, 0, 1, 2, Vec3(1.0))};
  LitFace occ = CeilingRect(0, 1, 0, 0.5, 1, Vec3(5.0));
  std::reverse(occ.face.vertices.begin(), occ.face.vertices.end());  // faces +z: seen from behind
  faces.push_back(occ);
  const ExactScene s = Build(faces);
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

// A two-sided face seen from behind sends its back radiosity (and its front one is not seen);
// seen from the front, its front radiosity. cull_backfaces drops it from behind all the same.
TEST(Irradiance, TwoSidedFacesSendTheirBackRadiosityFromBehind) {
  const Vec3 front(1.0, 2.0, 3.0), back(0.25, 0.5, 4.0);
  for (double a : {0.3, 1.0, 6.0}) {
    for (double c : {0.1, 2.0}) {
      LitFace up = Lit({{0, 0, c}, {a, 0, c}, {a, a, c}, {0, a, c}}, front, back);  // faces +z
      const ExactScene s = Build({up});
      const double f = ParallelRectangleFormFactor(a, a, c);
      IrradianceOptions o;
      o.want_fragments = true;
      const PointIrradiance below = Irradiance(s, Vec3(0.0), Vec3(0, 0, 1), o);
      for (int k = 0; k < 3; ++k) ExpectRel(below.H[k], back[k] * f, "back side");
      ASSERT_EQ(below.fragments.size(), 1u);
      EXPECT_FALSE(below.fragments[0].front);
      ExpectRel(below.fragments[0].form_factor, f, "back fragment");
      const PointIrradiance above = Irradiance(s, Vec3(0, 0, 2 * c), Vec3(0, 0, -1), o);
      for (int k = 0; k < 3; ++k) ExpectRel(above.H[k], front[k] * f, "front side");
      ASSERT_EQ(above.fragments.size(), 1u);
      EXPECT_TRUE(above.fragments[0].front);
      o.cull_backfaces = true;
      const PointIrradiance culled = Irradiance(s, Vec3(0.0), Vec3(0, 0, 1), o);
      EXPECT_EQ(culled.H, Vec3(0.0));
      EXPECT_TRUE(culled.fragments.empty());
    }
  }
}

// DirectRadiosity: the front sends the material's emission, the back nothing, two-sided or not.
TEST(Irradiance, DirectRadiosityIsTheFrontEmission) {
  Scene scene;
  scene.materials.push_back(Material{"lamp", Vec3(0.5), Vec3(17, 12, 4), true, {}});
  scene.materials.push_back(Material{"wall", Vec3(0.8), Vec3(0.0), false, {}});
  for (int m : {0, 1, -1}) {
    Face f;
    f.vertices = {{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}};  // faces -z
    f.material = m;
    scene.faces.push_back(f);
  }
  const std::vector<SideRadiosity> b = DirectRadiosity(scene);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[0].front, Vec3(17, 12, 4));
  EXPECT_EQ(b[0].back, Vec3(0.0));
  EXPECT_EQ(b[1].front, Vec3(0.0));
  EXPECT_EQ(b[2].front, Vec3(0.0));
  const ExactScene s(scene, b);
  EXPECT_EQ(s.face_count(), 3u);
  // Three coplanar copies: the lowest rank (face 0, the lamp) is in front.
  const PointIrradiance r = Irradiance(s, Vec3(0.0), Vec3(0, 0, 1), {.want_fragments = true});
  const double f = ParallelRectangleFormFactor(1, 1, 1);
  ExpectRel(r.H.x, 17 * f, "lamp");
  ASSERT_EQ(r.fragments.size(), 1u);
  EXPECT_EQ(r.fragments[0].face, 0);
  // Seen from above, the two-sided lamp's back sends nothing under direct lighting.
  EXPECT_EQ(Irradiance(s, Vec3(0, 0, 2), Vec3(0, 0, -1)).H, Vec3(0.0));
}

// A room with an L-shaped floor and ceiling (non-convex faces), walls facing inward.
std::vector<LitFace> LRoom() {
  const std::vector<Vec3> l{{0, 0, 0}, {4, 0, 0}, {4, 2, 0}, {2, 2, 0}, {2, 4, 0}, {0, 4, 0}};
  const double h = 3.0;
  std::vector<LitFace> faces;
  faces.push_back(Lit(l, Vec3(0.0)));  // counter-clockwise seen from +z: faces into the room
  std::vector<Vec3> ceiling;
  for (auto it = l.rbegin(); it != l.rend(); ++it) ceiling.push_back(*it + Vec3(0, 0, h));
  faces.push_back(Lit(ceiling, Vec3(1.0)));
  for (std::size_t i = 0; i < l.size(); ++i) {
    const Vec3 a = l[i], b = l[(i + 1) % l.size()];
    // Seen from inside (left of a -> b), counter-clockwise: a, a + h, b + h, b.
    faces.push_back(
        Lit({a, a + Vec3(0, 0, h), b + Vec3(0, 0, h), b}, Vec3(0.25 * double(i), 0.0, 1.0)));
  }
  return faces;
}

TEST(Irradiance, ClosedRoomWithNonConvexFacesIsCovered) {
  const ExactScene room = Build(LRoom());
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
// exactly planar nor exactly convex until decomposed: the pieces must be decomposed (as
// polygon_bsp.cc does) for the covered region to stay in [0, 1].
TEST(Irradiance, InterpenetratingTrianglesInAClosedRoom) {
  std::mt19937_64 g(23);
  std::uniform_real_distribution<double> u(0.5, 3.5), d(-0.6, 0.6);
  std::vector<LitFace> faces;
  for (int i = 0; i < 150; ++i) {
    const Vec3 c(u(g), u(g), u(g) * 0.75);
    faces.push_back(
        Lit({c + Vec3(d(g), d(g), d(g)), c + Vec3(d(g), d(g), d(g)), c + Vec3(d(g), d(g), d(g))},
            Vec3(i % 7 == 0 ? 1.0 : 0.0)));
  }
  // The room [0, 4] x [0, 4] x [0, 3], walls facing inward, after the triangles.
  const Vec3 lo(0.0), hi(4.0, 4.0, 3.0);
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
      faces.push_back(Lit(q, Vec3(0.0, 0.0, 0.5)));
    }
  }
  const ExactScene scene = Build(faces);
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
  const ExactScene shuffled = Build(faces);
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
  std::vector<LitFace> faces = LRoom();
  // A floating emitter and an occluding box-ish pair of quads.
  faces.push_back(CeilingRect(0.5, 1.5, 0.5, 1.0, 2.5, Vec3(10.0, 5.0, 1.0)));
  faces.push_back(CeilingRect(0.2, 1.2, 0.2, 0.9, 1.5, Vec3(0.0)));
  // A rug on the floor: coplanar with it, in front of it by rank.
  faces.push_back(Lit({{0.5, 0.5, 0}, {1.5, 0.5, 0}, {1.5, 1.5, 0}, {0.5, 1.5, 0}}, Vec3(0.0)));
  std::rotate(faces.begin(), faces.end() - 1, faces.end());  // rank 0: before the floor
  const ExactScene a = Build(faces);
  // The same faces shuffled; face j of b is face order[j] of a, with a's rank.
  std::vector<int> order(faces.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 g(5);
  std::shuffle(order.begin(), order.end(), g);
  std::vector<LitFace> shuffled;
  for (int k : order) shuffled.push_back(faces[static_cast<std::size_t>(k)]);
  const ExactScene b = Build(shuffled, order);
  IrradianceOptions o;
  o.want_fragments = true;
  std::uniform_real_distribution<double> u(0.05, 1.95);
  for (int i = 0; i < 40; ++i) {
    // Points in the room; every fourth 1e-9 above the floor, and every eighth looking down at
    // the floor and the rug.
    const Vec3 x(u(g), u(g), i % 4 == 0 ? 1e-9 : 0.5 * u(g));
    const Vec3 n(0.1 * u(g), -0.2, i % 8 == 0 ? -1.0 : 1.0);
    const PointIrradiance ra = Irradiance(a, x, n, o), rb = Irradiance(b, x, n, o);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(ra.H[k], rb.H[k], 1e-12 * std::max(1e-300, std::fabs(ra.H[k]))) << i;
    }
    std::map<std::pair<int, bool>, double> fa, fb;
    for (const FaceFragment& f : ra.fragments) fa[{f.face, f.front}] = f.form_factor;
    for (const FaceFragment& f : rb.fragments) {
      fb[{order[static_cast<std::size_t>(f.face)], f.front}] = f.form_factor;
    }
    ASSERT_EQ(fa.size(), fb.size()) << i;
    for (const auto& [key, ff] : fa) {
      ASSERT_TRUE(fb.count(key)) << i << " face " << key.first;
      EXPECT_NEAR(ff, fb[key], 1e-12) << i << " face " << key.first;
    }
  }
  // Seen from above the floor, looking down, the rug (face 0) hides the floor under it.
  const PointIrradiance r = Irradiance(a, Vec3(1.0, 1.0, 0.5), Vec3(0, 0, -1), o);
  double rug = 0.0;
  for (const FaceFragment& f : r.fragments) rug += f.face == 0 ? f.form_factor : 0.0;
  EXPECT_GT(rug, 0.0);
}

TEST(Irradiance, Errors) {
  const ExactScene s = Build({CeilingRect(0, 1, 0, 1, 1, Vec3(1.0))});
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
  // A bow tie (not simple) named by its index and where it was read from.
  std::vector<LitFace> faces{CeilingRect(0, 1, 0, 1, 1, Vec3(1.0)),
                             Lit({{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}, Vec3(0.0))};
  faces[1].face.where = SourceLocation{"room.obj", 12};
  try {
    Build(faces);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDegenerateInput);
    EXPECT_NE(std::string(e.what()).find("face 1 (room.obj:12)"), std::string::npos) << e.what();
  }
  faces[1] = CeilingRect(0, 1, 0, 1, 2, Vec3(0.0, std::nan(""), 0.0));
  try {
    Build(faces);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kNonFiniteInput);
    EXPECT_NE(std::string(e.what()).find("face 1"), std::string::npos) << e.what();
  }
  // One radiosity (and one rank, when ranks are given) per face.
  const std::vector<Face> two{faces[0].face, faces[0].face};
  const std::vector<SideRadiosity> one(1);
  const std::vector<int> ranks{0, 1, 2};
  const std::vector<SideRadiosity> b(2);
  for (const auto& make : std::vector<std::function<void()>>{
           [&] { (void)ExactScene(two, one); }, [&] { (void)ExactScene(two, b, ranks); }}) {
    try {
      make();
      FAIL();
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kPrecondition) << e.what();
    }
  }
}

}  // namespace
}  // namespace nusselt::scene
