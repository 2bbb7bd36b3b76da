// scene/test/export_test.cc — ExportScene (export.h): the living room written as OBJ + MTL and
// as Mitsuba XML and read back by the readers (same faces, materials and camera), name
// collisions, faces without a material, two-sidedness, and the overwrite rule.
#include "nusselt/scene/export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "nusselt/robust/error.h"
#include "nusselt/scene/load.h"
#include "test_files.h"

namespace nusselt::scene {
namespace {

using test_util::TempDir;

using Key = std::vector<std::tuple<double, double, double>>;
Key KeyOf(const Face& f) {
  Key k;
  for (const Vec3& v : f.vertices) k.emplace_back(v.x, v.y, v.z);
  return k;
}

void ExpectNearRel(const Vec3& a, const Vec3& b, double rel) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], rel * std::fabs(b[c])) << c;
}

TEST(ExportScene, TheLivingRoomRoundTripsThroughObjAndMtlExactly) {
  TempDir d;
  const Scene room = LoadScene("builtin:living-room");
  ExportOptions o;
  o.name = "living-room";
  const ExportedFiles files = ExportScene(room, d.Path("out"), o);
  EXPECT_EQ(files.obj, d.Path("out/living-room.obj"));
  const Scene back = LoadScene(files.obj);
  EXPECT_TRUE(back.warnings.empty());
  ASSERT_EQ(back.faces.size(), room.faces.size());
  for (std::size_t k = 0; k < room.faces.size(); ++k) {
    EXPECT_EQ(back.faces[k].vertices, room.faces[k].vertices) << "face " << k;
    EXPECT_EQ(back.Reflectance(back.faces[k]), room.Reflectance(room.faces[k])) << "face " << k;
    EXPECT_EQ(back.Emission(back.faces[k]), room.Emission(room.faces[k])) << "face " << k;
    EXPECT_EQ(back.MaterialOf(back.faces[k])->name, room.MaterialOf(room.faces[k])->name);
  }
  EXPECT_EQ(back.EmitterCount(), room.EmitterCount());
}

TEST(ExportScene, TheLivingRoomRoundTripsThroughMitsubaXml) {
  TempDir d;
  const Scene room = LoadScene("builtin:living-room");
  const ExportedFiles files = ExportScene(room, d.Path("out"));
  EXPECT_EQ(files.xml, d.Path("out/scene.xml"));
  const Scene back = LoadScene(files.xml);
  EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
  ASSERT_EQ(back.faces.size(), room.faces.size());
  // Grouped by material: compare as a multiset keyed by the vertices.
  std::multimap<Key, const Face*> want;
  for (const Face& f : room.faces) want.emplace(KeyOf(f), &f);
  for (const Face& f : back.faces) {
    const auto it = want.find(KeyOf(f));
    ASSERT_NE(it, want.end()) << f.where.ToString();
    EXPECT_EQ(back.Reflectance(f), room.Reflectance(*it->second));
    ExpectNearRel(back.Emission(f), room.Emission(*it->second), 1e-15);
    EXPECT_EQ(back.TwoSided(f), room.TwoSided(*it->second));
    want.erase(it);
  }
  EXPECT_TRUE(want.empty());
  ASSERT_TRUE(back.camera.has_value());
  const Camera &a = *room.camera, &b = *back.camera;
  EXPECT_EQ(b.eye, a.eye);
  const Vec3 da = (a.look_at - a.eye), db = (b.look_at - b.eye);
  const double la = std::sqrt(da.x * da.x + da.y * da.y + da.z * da.z);
  const double lb = std::sqrt(db.x * db.x + db.y * db.y + db.z * db.z);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(da[c] / la, db[c] / lb, 1e-15);
  EXPECT_NEAR(b.vertical_fov_degrees, a.vertical_fov_degrees, 1e-12);
  EXPECT_EQ(b.width, a.width);
  EXPECT_EQ(b.height, a.height);
  // Mitsuba's up is a's up made orthogonal to the view direction and unit.
  const Vec3 w = da / la;
  const double dot = a.up.x * w.x + a.up.y * w.y + a.up.z * w.z;
  const Vec3 ortho = a.up - w * dot;
  const double lo = std::sqrt(ortho.x * ortho.x + ortho.y * ortho.y + ortho.z * ortho.z);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.up[c], ortho[c] / lo, 1e-15);
}

TEST(ExportScene, NamesFacesWithoutMaterialAndTwoSidedness) {
  TempDir d;
  Scene s;
  s.source = "hand-made";
  s.materials.push_back(Material{"a b", Vec3(0.25), Vec3(1, 2, 3), true, {}});
  s.materials.push_back(Material{"a_b", Vec3(0.5), Vec3(0.0), false, {}});
  s.materials.push_back(Material{"none", Vec3(0.75), Vec3(0.0), false, {}});
  const auto tri = [&](double z, int m) {
    Face f;
    f.vertices = {Vec3(0, 0, z), Vec3(1, 0, z), Vec3(0, 1, z)};
    f.material = m;
    s.faces.push_back(f);
  };
  tri(0, 0), tri(1, -1), tri(2, 1), tri(3, 2), tri(4, 0);
  const ExportedFiles files = ExportScene(s, d.Path("x"));
  EXPECT_EQ(files.meshes.size(), 4u);
  for (const bool two : {false, true}) {
    LoadOptions o;
    o.two_sided = two;
    const Scene back = LoadScene(files.obj, o);
    ASSERT_EQ(back.faces.size(), 5u);
    const std::vector<Vec3> rho = {Vec3(0.25), Vec3(0.0), Vec3(0.5), Vec3(0.75), Vec3(0.25)};
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_EQ(back.Reflectance(back.faces[k]), rho[k]) << k;
      EXPECT_EQ(back.faces[k].vertices, s.faces[k].vertices);
    }
    EXPECT_EQ(back.Emission(back.faces[4]), Vec3(1, 2, 3));
    EXPECT_EQ(back.TwoSided(back.faces[0]), two);
    // Four distinct material names, none with white space.
    std::set<std::string> names;
    for (const Face& f : back.faces) names.insert(back.MaterialOf(f)->name);
    EXPECT_EQ(names.size(), 4u);
    for (const std::string& n : names) EXPECT_EQ(n.find(' '), std::string::npos) << n;
  }
  // The XML keeps two-sidedness itself; no camera, no sensor.
  const Scene x = LoadScene(files.xml);
  EXPECT_FALSE(x.camera.has_value());
  int two_sided = 0;
  for (const Face& f : x.faces) two_sided += x.TwoSided(f);
  EXPECT_EQ(two_sided, 2);
}

TEST(ExportScene, RefusesToOverwriteWithoutTheOptionAndBadNames) {
  TempDir d;
  const Scene room = LoadScene("builtin:living-room");
  ExportScene(room, d.Path("o"));
  try {
    ExportScene(room, d.Path("o"));
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadFile);
    EXPECT_NE(std::string(e.what()).find(d.Path("o/scene.obj") + ": exists"), std::string::npos)
        << e.what();
  }
  ExportOptions o;
  o.overwrite = true;
  EXPECT_NO_THROW(ExportScene(room, d.Path("o"), o));
  for (const std::string bad : {"", ".", "..", "a/b", "a b"}) {
    ExportOptions n;
    n.name = bad;
    EXPECT_THROW(ExportScene(room, d.Path("o"), n), Error) << bad;
  }
  // A folder that cannot be created (a file is in the way).
  const std::string file = d.Write("plain", "x");
  EXPECT_THROW(ExportScene(room, file), Error);
}

}  // namespace
}  // namespace nusselt::scene
