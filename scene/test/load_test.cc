// scene/test/load_test.cc — LoadScene: dispatch on the source's form (OBJ, Mitsuba XML,
// built-in names, folders and unknown extensions refused naming the path) and the
// material options every reader shares (two-sided, emitter overrides).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "nusselt/robust/error.h"
#include "nusselt/scene/load.h"
#include "nusselt/scene/obj.h"
#include "test_files.h"

namespace nusselt::scene {
namespace {

using test_util::TempDir;

// Expects LoadScene(source, options) to throw `code` with a message containing every one of
// `parts`.
void ExpectError(const std::string& source, ErrorCode code, const std::vector<std::string>& parts,
                 const LoadOptions& options = {}) {
  try {
    LoadScene(source, options);
    ADD_FAILURE() << "no error for " << source;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    for (const std::string& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "message lacks '" << p << "': " << e.what();
    }
  }
}

// Two triangles facing -z: one under material "lamp" (emits), one under "wall"; and a third
// before any usemtl (no material).
std::string WriteRoom(const TempDir& d, const std::string& name) {
  d.Write("room.mtl", "newmtl lamp\nKd 0.5 0.5 0.5\nKe 1 2 3\nnewmtl wall\nKd 0.8 0.7 0.6\n");
  return d.Write(name,
                 "mtllib room.mtl\n"
                 "v 0 0 1\nv 0 1 1\nv 1 0 1\nv 1 1 1\n"
                 "f 1 2 3\n"
                 "usemtl lamp\nf 2 4 3\n"
                 "usemtl wall\nf 1 3 2\n");
}

TEST(LoadScene, ReadsObjByExtensionInAnyCase) {
  TempDir d;
  for (const std::string name : {"room.obj", "ROOM.OBJ", "room.Obj"}) {
    const std::string path = WriteRoom(d, name);
    const Scene s = LoadScene(path);
    EXPECT_EQ(s.source, path);
    ASSERT_EQ(s.faces.size(), 3u);
    EXPECT_EQ(s.faces[1].where.ToString(), path + ":8");
    EXPECT_EQ(s.Emission(s.faces[1]), Vec3(1, 2, 3));
    EXPECT_EQ(s.faces[2].vertices, LoadObj(path).faces[2].vertices);
  }
}

TEST(LoadScene, RefusesWhatIsNotASceneFileNamingThePath) {
  TempDir d;
  // A folder, even one named like a scene.
  const std::string folder = d.Path("scene.obj");
  std::filesystem::create_directories(folder);
  ExpectError(folder, ErrorCode::kBadFile, {folder, "folder"});
  ExpectError(d.Path(""), ErrorCode::kBadFile, {"folder"});
  const std::string ply = d.Write("mesh.ply", "ply\n");
  ExpectError(ply, ErrorCode::kBadFile, {ply, "unknown scene format '.ply'", ".obj, .xml"});
  const std::string bare = d.Write("scene", "v 0 0 0\n");
  ExpectError(bare, ErrorCode::kBadFile, {bare, "no extension"});
  const std::string missing = d.Path("missing.obj");
  ExpectError(missing, ErrorCode::kBadFile, {missing, "cannot open"});
  // The OBJ reader's own errors come through unchanged.
  const std::string bad = d.Write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  ExpectError(bad, ErrorCode::kBadFile, {bad + ":3:", "refers to no vertex"});
}

// A scene without faces loads with a warning; RequireFaces turns it into the error of the
// commands that need faces, naming the source.
TEST(LoadScene, NoFacesIsAWarningAndRequireFacesAnError) {
  TempDir d;
  const std::string empty = d.Write("empty.obj", "");
  const Scene s = LoadScene(empty);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0], empty + ": no faces");
  try {
    RequireFaces(s, "nusselt radiosity");
    ADD_FAILURE() << "no error for a scene without faces";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadFile);
    EXPECT_EQ(std::string(e.what()),
              "bad-file: " + empty + ": no faces (nusselt radiosity needs at least one)");
  }
  const Scene room = LoadScene(WriteRoom(d, "room.obj"));
  EXPECT_TRUE(room.warnings.empty());
  RequireFaces(room, "nusselt radiosity");  // returns
  // A folder named like a scene of a known format says which format it is not.
  const std::string folder = d.Path("dir.xml");
  std::filesystem::create_directories(folder);
  ExpectError(folder, ErrorCode::kBadFile, {folder + ": is a folder, not a Mitsuba XML file"});
  const std::string obj = d.Path("dir.obj");
  std::filesystem::create_directories(obj);
  ExpectError(obj, ErrorCode::kBadFile, {obj + ": is a folder, not an OBJ file"});
}

// .xml goes to the Mitsuba reader (mitsuba_test.cc), in any case of the extension; built-in
// names to builtin.h (builtin_test.cc).
TEST(LoadScene, ReadsMitsubaXmlAndBuiltinNames) {
  TempDir d;
  for (const std::string name : {"scene.xml", "SCENE.XML"}) {
    const std::string xml =
        d.Write(name, "<scene version=\"3.0.0\"><shape type=\"cube\"/></scene>\n");
    const Scene s = LoadScene(xml);
    EXPECT_EQ(s.source, xml);
    EXPECT_EQ(s.faces.size(), 6u);
  }
  const std::string bad = d.Write("bad.xml", "<scene>\n<shape>\n");
  ExpectError(bad, ErrorCode::kBadFile, {bad + ":", "malformed XML"});
  ExpectError("builtin:living-room-2", ErrorCode::kBadOption,
              {"unknown built-in scene 'living-room-2'", "living-room"});
  ExpectError("builtin:", ErrorCode::kBadOption, {"unknown built-in scene ''"});
}

TEST(LoadScene, ChecksThePlanarityToleranceWhateverTheSource) {
  TempDir d;
  const std::string path = WriteRoom(d, "room.obj");
  for (double t : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    LoadOptions o;
    o.planarity_tolerance = t;
    ExpectError(path, ErrorCode::kBadOption, {"planarity tolerance"}, o);
    ExpectError("builtin:x", ErrorCode::kBadOption, {"planarity tolerance"}, o);
  }
}

TEST(LoadScene, TwoSidedMakesEveryMaterialTwoSided) {
  TempDir d;
  const std::string path = WriteRoom(d, "room.obj");
  const Scene one = LoadScene(path);
  for (const Material& m : one.materials) EXPECT_FALSE(m.two_sided) << m.name;
  LoadOptions o;
  o.two_sided = true;
  for (const Scene& s : {LoadScene(path, o), LoadObj(path, o)}) {
    ASSERT_EQ(s.materials.size(), 2u);
    for (const Material& m : s.materials) EXPECT_TRUE(m.two_sided) << m.name;
    EXPECT_FALSE(s.TwoSided(s.faces[0]));  // no material: black, one-sided
    EXPECT_TRUE(s.TwoSided(s.faces[1]));
    // Reflectance and emission are the file's.
    EXPECT_EQ(s.Reflectance(s.faces[2]), Vec3(0.8, 0.7, 0.6));
    EXPECT_EQ(s.Emission(s.faces[1]), Vec3(1, 2, 3));
  }
}

TEST(LoadScene, EmitterOverridesReplaceTheEmissionInOrder) {
  TempDir d;
  const std::string path = WriteRoom(d, "room.obj");
  LoadOptions o;
  o.emitters = {{"wall", Vec3(5, 6, 7)}, {"lamp", Vec3(0.0)}, {"wall", Vec3(8, 9, 10)}};
  for (const Scene& s : {LoadScene(path, o), LoadObj(path, o)}) {
    EXPECT_EQ(s.Emission(s.faces[2]), Vec3(8, 9, 10));  // the last override of "wall" wins
    EXPECT_EQ(s.Emission(s.faces[1]), Vec3(0.0));
    EXPECT_EQ(s.Reflectance(s.faces[2]), Vec3(0.8, 0.7, 0.6));
    EXPECT_EQ(s.EmitterCount(), 1u);
  }
  LoadOptions unknown;
  unknown.emitters = {{"lamp", Vec3(1.0)}, {"ceiling", Vec3(1.0)}};
  ExpectError(path, ErrorCode::kBadOption, {"emitter 'ceiling'", path, "'lamp', 'wall'"}, unknown);
  for (const Vec3& e : {Vec3(-1, 0, 0), Vec3(0, HUGE_VAL, 0), Vec3(0, 0, std::nan(""))}) {
    LoadOptions bad;
    bad.emitters = {{"lamp", e}};
    ExpectError(path, ErrorCode::kBadOption, {"emitter 'lamp'", "finite and non-negative"}, bad);
  }
}

TEST(ApplyMaterialOptions, LeavesTheSceneUnchangedOnError) {
  Scene s;
  s.source = "hand-made";
  s.materials.push_back(Material{"a", Vec3(0.5), Vec3(1.0), false, {}});
  s.materials.push_back(Material{"a", Vec3(0.25), Vec3(2.0), false, {}});  // same name
  LoadOptions o;
  o.two_sided = true;
  o.emitters = {{"a", Vec3(3.0)}, {"b", Vec3(1.0)}};
  try {
    ApplyMaterialOptions(s, o);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadOption);
    // Each name listed once.
    EXPECT_NE(std::string(e.what()).find("hand-made has no material of that name (its materials: "
                                         "'a')"),
              std::string::npos)
        << e.what();
  }
  for (const Material& m : s.materials) EXPECT_FALSE(m.two_sided);
  EXPECT_EQ(s.materials[0].emission, Vec3(1.0));
  o.emitters.pop_back();
  ApplyMaterialOptions(s, o);
  for (const Material& m : s.materials) {
    EXPECT_TRUE(m.two_sided);
    EXPECT_EQ(m.emission, Vec3(3.0));  // every material of the name
  }
  Scene empty;
  empty.source = "empty";
  try {
    ApplyMaterialOptions(empty, o);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("it has no materials"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nusselt::scene
