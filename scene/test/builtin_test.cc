// scene/test/builtin_test.cc — the built-in living room (builtin.h): size, exact planarity on the
// 1/1024 m grid, the face rules, closure (exact ray tests), emitters, the rug in front of the
// floor, the camera, and LoadScene's handling of built-in names.
#include "nusselt/scene/builtin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/load.h"
#include "nusselt/scene/validate.h"

namespace nusselt::scene {
namespace {

using robust::Sign;

constexpr double kW = 6.0, kH = 2.625, kD = 4.5;

const Scene& Room() {
  static const Scene room = LoadScene("builtin:living-room");
  return room;
}

// splitmix64, uniform doubles in [0, 1).
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : s_(seed) {}
  double Uniform() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t s_;
};

// Exact: does the segment p -> q meet the convex planar face f (boundary included)? p and q
// strictly on opposite sides of f's plane, and the line through them inside every edge's plane
// through p (all Orient(p, a_i, a_{i+1}, q) of one sign or zero). Every decision is an exact
// predicate on the input doubles, so a crack between two faces, however thin, lets the segment
// through, and a segment through a shared edge meets both faces.
bool SegmentMeetsFace(const Vec3& p, const Vec3& q, const Face& f) {
  const std::vector<Vec3>& v = f.vertices;
  const Sign sp = robust::Orient(v[0], v[1], v[2], p);
  const Sign sq = robust::Orient(v[0], v[1], v[2], q);
  if (sp == Sign::Zero || sq == Sign::Zero || sp == sq) return false;
  bool neg = false, pos = false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Sign s = robust::Orient(p, v[i], v[(i + 1) % v.size()], q);
    neg |= s == Sign::Negative;
    pos |= s == Sign::Positive;
  }
  return !(neg && pos);
}

bool RayEscapes(const std::vector<Face>& faces, const Vec3& p, const Vec3& q) {
  return std::none_of(faces.begin(), faces.end(),
                      [&](const Face& f) { return SegmentMeetsFace(p, q, f); });
}

// A point strictly inside the room, and a far point (1000 m away, far outside) in a uniformly
// random direction from it.
Vec3 InsidePoint(Stream& r) {
  return Vec3((0.001 + 0.998 * r.Uniform()) * kW, (0.001 + 0.998 * r.Uniform()) * kH,
              (0.001 + 0.998 * r.Uniform()) * kD);
}
Vec3 FarPoint(Stream& r, const Vec3& p) {
  while (true) {
    const Vec3 d(2 * r.Uniform() - 1, 2 * r.Uniform() - 1, 2 * r.Uniform() - 1);
    const double l = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    if (l > 0.1 && l <= 1.0) return p + d * (1000.0 / l);
  }
}

bool PartIs(const Face& f, const std::string& part) {
  return f.where.file == "builtin:living-room (" + part + ")";
}

TEST(LivingRoom, HasBetweenOneAndTwoThousandFaces) {
  const Scene& s = Room();
  EXPECT_GE(s.faces.size(), 1000u);
  EXPECT_LE(s.faces.size(), 2000u);
  EXPECT_EQ(s.source, "builtin:living-room");
  EXPECT_TRUE(s.warnings.empty());
}

TEST(LivingRoom, IsDeterministic) {
  const Scene again = BuiltinScene("living-room");
  ASSERT_EQ(again.faces.size(), Room().faces.size());
  for (std::size_t k = 0; k < again.faces.size(); ++k) {
    EXPECT_EQ(again.faces[k].vertices, Room().faces[k].vertices) << "face " << k;
    EXPECT_EQ(again.faces[k].material, Room().faces[k].material) << "face " << k;
  }
}

// Every face: on the 1/1024 m grid inside the room's box, exactly planar and convex (decided
// exactly by hemisphere::AnalyzeFace), and accepted by the reader rules with the tightest
// tolerance.
TEST(LivingRoom, EveryFaceIsExactlyPlanarConvexOnTheGridAndValid) {
  const Scene& s = Room();
  LoadOptions strict;
  strict.planarity_tolerance = std::numeric_limits<double>::min();
  std::vector<std::string> warnings;
  for (std::size_t k = 0; k < s.faces.size(); ++k) {
    const Face& f = s.faces[k];
    ASSERT_GE(f.vertices.size(), 3u);
    for (const Vec3& v : f.vertices) {
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(v[a] * 1024.0, std::round(v[a] * 1024.0)) << "face " << k;
      }
      EXPECT_TRUE(v.x >= 0 && v.x <= kW && v.y >= 0 && v.y <= kH && v.z >= 0 && v.z <= kD)
          << "face " << k << " " << f.where.ToString();
    }
    const hemisphere::FaceShape shape = hemisphere::AnalyzeFace(f.vertices);
    EXPECT_TRUE(shape.convex) << "face " << k << " " << f.where.ToString();
    EXPECT_NO_THROW(ValidateFace(f, k, strict, warnings)) << "face " << k;
    ASSERT_GE(f.material, 0);
    ASSERT_LT(static_cast<std::size_t>(f.material), s.materials.size());
  }
  EXPECT_TRUE(warnings.empty());
  for (const Material& m : s.materials) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(m.reflectance[c] >= 0.0 && m.reflectance[c] <= 1.0) << m.name;
      EXPECT_TRUE(m.emission[c] >= 0.0 && std::isfinite(m.emission[c])) << m.name;
    }
  }
}

// Closure: segments from random points inside the room to points 1000 m away, and segments
// aimed exactly at (rounded towards) vertices of the shell faces, where cracks would open; each
// must meet a face. The same test on the room without its window pane must find the opening
// (so it can fail).
TEST(LivingRoom, IsClosedEveryRayFromInsideMeetsAFace) {
  const Scene& s = Room();
  Stream r(0x5eed);
  int escaped = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 p = InsidePoint(r);
    const Vec3 q = FarPoint(r, p);
    if (RayEscapes(s.faces, p, q)) {
      ++escaped;
      ADD_FAILURE() << "the ray from (" << p.x << ", " << p.y << ", " << p.z << ") to (" << q.x
                    << ", " << q.y << ", " << q.z << ") meets no face";
      if (escaped > 5) return;
    }
  }
  // Through the shell's vertices (corners, T-junctions of the wall tiles, the window's and the
  // door's rims).
  std::vector<Vec3> rims;
  for (const Face& f : s.faces) {
    if (PartIs(f, "window pane") || PartIs(f, "door") ||
        f.where.file.find("(wall") != std::string::npos || PartIs(f, "floor") ||
        PartIs(f, "ceiling")) {
      rims.insert(rims.end(), f.vertices.begin(), f.vertices.end());
    }
  }
  ASSERT_GT(rims.size(), 40u);
  for (const Vec3& v : rims) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 p = InsidePoint(r);
      const Vec3 q = p + (v - p) * 1000.0;  // through v up to the rounding of q
      EXPECT_FALSE(RayEscapes(s.faces, p, q))
          << "towards (" << v.x << ", " << v.y << ", " << v.z << ") from (" << p.x << ", " << p.y
          << ", " << p.z << ")";
    }
  }
  // Without the window pane, rays through the window's middle escape.
  std::vector<Face> open;
  for (const Face& f : s.faces) {
    if (!PartIs(f, "window pane")) open.push_back(f);
  }
  ASSERT_EQ(open.size() + 1, s.faces.size());
  const Vec3 p(3.0, 1.2, 2.5), pane(2.75, 1.25, 0.0);  // a pane point between the mullions
  EXPECT_TRUE(RayEscapes(open, p, p + (pane - p) * 1000.0));
  EXPECT_FALSE(RayEscapes(s.faces, p, p + (pane - p) * 1000.0));
}

// The exact pipeline agrees: inside the closed room the visible form factors sum to 1 and the
// hemisphere is topologically covered (architecture invariant 4; coverage.h).
TEST(LivingRoom, FormFactorsSumToOneInsideTheRoom) {
  const Scene& s = Room();
  const ExactScene exact(s, DirectRadiosity(s));
  struct Query {
    Vec3 x, n;
  };
  for (const Query& q : {Query{Vec3(3.0, 1.0, 2.25), Vec3(0, 1, 0)},
                         Query{Vec3(2.0, 1.25, 1e-6), Vec3(0, 0, 1)},    // 1e-6 from the wall
                         Query{Vec3(4.0, 0.0, 3.75), Vec3(0, 1, 0)}}) {  // on the floor
    const PointIrradiance h = Irradiance(exact, q.x, q.n);
    EXPECT_NEAR(h.covered, 1.0, 1e-12) << q.x.x << " " << q.x.y << " " << q.x.z;
    EXPECT_TRUE(h.fully_covered) << q.x.x << " " << q.x.y << " " << q.x.z;
    for (int c = 0; c < 3; ++c) EXPECT_GT(h.H[c], 0.0);  // some emitter is in view
  }
}

TEST(LivingRoom, HasTheWindowCeilingLampAndFloorLampAsEmitters) {
  const Scene& s = Room();
  for (const std::string name : {"window_daylight", "ceiling_lamp", "floor_lamp_shade"}) {
    const auto m = std::find_if(s.materials.begin(), s.materials.end(),
                                [&](const Material& x) { return x.name == name; });
    ASSERT_NE(m, s.materials.end()) << name;
    EXPECT_GT(std::min({m->emission.x, m->emission.y, m->emission.z}), 0.0) << name;
    const int index = static_cast<int>(m - s.materials.begin());
    EXPECT_TRUE(std::any_of(s.faces.begin(), s.faces.end(), [&](const Face& f) {
      return f.material == index;
    })) << name;
  }
  // Only those emit.
  std::size_t emitting_materials = 0;
  for (const Material& m : s.materials) emitting_materials += m.emission != Vec3(0.0);
  EXPECT_EQ(emitting_materials, 3u);
  EXPECT_EQ(s.EmitterCount(), 1u + 1u + 4u);  // pane, diffuser, four shade sides
  // Emitters face into the room: the pane towards +z (away from its wall z = 0).
  for (const Face& f : s.faces) {
    if (!PartIs(f, "window pane")) continue;
    const Vec3 n = glm::cross(f.vertices[1] - f.vertices[0], f.vertices[2] - f.vertices[0]);
    EXPECT_GT(n.z, 0.0);
  }
}

// Above the rug's middle looking down, the face seen most is the rug's field, not the floor
// plank under it: the rug is coplanar with the floor and in front of it.
TEST(LivingRoom, TheRugLiesOnTheFloorInFrontOfIt) {
  const Scene& s = Room();
  int rug = -1, first_floor = -1;
  for (std::size_t k = 0; k < s.faces.size(); ++k) {
    if (rug < 0 && PartIs(s.faces[k], "rug")) rug = static_cast<int>(k);
    if (first_floor < 0 && PartIs(s.faces[k], "floor")) first_floor = static_cast<int>(k);
    if (PartIs(s.faces[k], "rug")) {
      for (const Vec3& v : s.faces[k].vertices) EXPECT_EQ(v.y, 0.0);
    }
  }
  ASSERT_GE(rug, 0);
  ASSERT_GE(first_floor, 0);
  EXPECT_LT(rug, first_floor);
  const ExactScene exact(s, DirectRadiosity(s));
  IrradianceOptions o;
  o.want_fragments = true;
  // Between the coffee table (z from 2.125) and the sofa, above the rug's blue field.
  const PointIrradiance h = Irradiance(exact, Vec3(2.0, 0.05, 1.75), Vec3(0, -1, 0), o);
  const auto most = std::max_element(
      h.fragments.begin(), h.fragments.end(),
      [](const FaceFragment& a, const FaceFragment& b) { return a.form_factor < b.form_factor; });
  ASSERT_NE(most, h.fragments.end());
  EXPECT_TRUE(PartIs(s.faces[static_cast<std::size_t>(most->face)], "rug"))
      << s.faces[static_cast<std::size_t>(most->face)].where.ToString();
  EXPECT_NEAR(h.covered, 1.0, 1e-12);
}

// The camera: a 4:3 image from a point inside the room (in the air, not in furniture: its view
// ray and its four corner rays travel at least 1.5 m before meeting a face).
TEST(LivingRoom, TheCameraLooksIntoTheRoom) {
  const Scene& s = Room();
  ASSERT_TRUE(s.camera.has_value());
  const Camera& c = *s.camera;
  EXPECT_EQ(c.width * 3, c.height * 4);
  EXPECT_GT(c.width, 0);
  EXPECT_TRUE(c.vertical_fov_degrees > 0 && c.vertical_fov_degrees < 180);
  for (const Vec3& p : {c.eye, c.look_at}) {
    EXPECT_TRUE(p.x > 0 && p.x < kW && p.y > 0 && p.y < kH && p.z > 0 && p.z < kD);
  }
  const Vec3 w = glm::normalize(c.look_at - c.eye);
  const Vec3 u = glm::normalize(glm::cross(w, c.up));
  const Vec3 v = glm::cross(u, w);
  EXPECT_GT(glm::length(glm::cross(w, glm::normalize(c.up))), 0.5);
  const double ty = std::tan(c.vertical_fov_degrees * M_PI / 360.0);
  const double tx = ty * c.width / c.height;
  for (const Vec3& d :
       {w, w + u * tx + v * ty, w - u * tx + v * ty, w + u * tx - v * ty, w - u * tx - v * ty}) {
    // Nearest face along the ray (rounded measurement; the test only needs a margin).
    double nearest = HUGE_VAL;
    for (const Face& f : s.faces) {
      const Vec3 q = c.eye + glm::normalize(d) * 1000.0;
      if (!SegmentMeetsFace(c.eye, q, f)) continue;
      const Vec3 n = glm::cross(f.vertices[1] - f.vertices[0], f.vertices[2] - f.vertices[0]);
      nearest =
          std::min(nearest, glm::dot(n, f.vertices[0] - c.eye) / glm::dot(n, glm::normalize(d)));
    }
    EXPECT_GT(nearest, 1.5) << d.x << " " << d.y << " " << d.z;
    EXPECT_LT(nearest, 10.0);
  }
}

TEST(LivingRoom, LoadOptionsApply) {
  LoadOptions o;
  o.two_sided = true;
  o.emitters = {{"rug_blue", Vec3(1, 2, 3)}};
  const Scene s = LoadScene("builtin:living-room", o);
  for (const Material& m : s.materials) EXPECT_TRUE(m.two_sided) << m.name;
  EXPECT_GT(s.EmitterCount(), Room().EmitterCount());
  const Scene t = BuiltinScene("living-room", o);
  EXPECT_EQ(t.materials.size(), s.materials.size());
  EXPECT_EQ(t.EmitterCount(), s.EmitterCount());
}

TEST(BuiltinScene, UnknownNamesListTheKnownOnes) {
  EXPECT_EQ(BuiltinSceneNames(), std::vector<std::string>{"living-room"});
  for (const std::string source : {"builtin:nope", "builtin:", "builtin:Living-Room"}) {
    try {
      LoadScene(source);
      ADD_FAILURE() << source;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kBadOption);
      const std::string what = e.what();
      EXPECT_NE(what.find("unknown built-in scene '" + source.substr(8) + "'"), std::string::npos)
          << what;
      EXPECT_NE(what.find("known: living-room"), std::string::npos) << what;
    }
  }
  EXPECT_THROW(BuiltinScene("nope"), Error);
  LoadOptions bad;
  bad.planarity_tolerance = -1;
  EXPECT_THROW(BuiltinScene("living-room", bad), Error);
}

}  // namespace
}  // namespace nusselt::scene
