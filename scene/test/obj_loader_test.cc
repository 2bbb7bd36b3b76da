// scene/test/obj_loader_test.cc — LoadObj on the shared Cornell boxes and on small malformed
// files: face numbering, materials, correctly rounded coordinates, and errors naming file and line.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "nusselt/robust/error.h"
#include "nusselt/scene/obj.h"
#include "nusselt/scene/validate.h"
#include "test_files.h"

namespace nusselt::scene {
namespace {

using test_util::TempDir;

const std::string kScenes = NUSSELT_SCENES_DIR;
const std::string kCornell = kScenes + "/cornell-box/CornellBox-Original.obj";
const std::string kCornellMm = kScenes + "/cornell-box-mm/cornell_box.obj";

// Expects LoadObj to throw kBadFile with a message containing every one of `parts`.
void ExpectBadFile(const std::string& path, const std::vector<std::string>& parts,
                   const LoadOptions& options = {}) {
  try {
    LoadObj(path, options);
    ADD_FAILURE() << "no error for " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadFile) << e.what();
    for (const std::string& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "message lacks '" << p << "': " << e.what();
    }
  }
}

// The shared scenes are optional outside CI (cmake/NusseltScenes.cmake): without them the scene
// tests skip, naming the missing file.
const char* const kNoScenes = " not present (NUSSELT_SCENES_DIR: the shared scenes folder)";

TEST(LoadObj, CornellBoxOriginal) {
  if (!std::filesystem::exists(kCornell)) GTEST_SKIP() << kCornell << kNoScenes;
  // Its left wall is non-planar by 0.005: an error by default, naming face, line and file.
  ExpectBadFile(kCornell, {"CornellBox-Original.obj:62:", "face 4", "not planar"});
  LoadOptions o;
  o.allow_non_planar = true;
  const Scene s = LoadObj(kCornell, o);
  ASSERT_EQ(s.faces.size(), 18u);
  EXPECT_EQ(s.source, kCornell);
  EXPECT_EQ(s.EmitterCount(), 1u);
  const Face& light = s.faces[17];
  EXPECT_EQ(light.where.file, kCornell);
  EXPECT_EQ(light.where.line, 168);
  EXPECT_EQ(s.materials[light.material].name, "light");
  EXPECT_FALSE(s.TwoSided(light));
  EXPECT_EQ(s.materials[light.material].where.line, 81);
  EXPECT_NE(s.materials[light.material].where.file.find("CornellBox-Original.mtl"),
            std::string::npos);
  EXPECT_EQ(s.Emission(light), Vec3(17, 12, 4));
  EXPECT_EQ(s.materials[s.faces[0].material].name, "floor");
  EXPECT_EQ(s.Reflectance(s.faces[0]), Vec3(0.725, 0.71, 0.68));
  EXPECT_EQ(s.materials[s.faces[4].material].name, "leftWall");
  EXPECT_GT(MeasurePlanarity(s.faces[4].vertices).relative(), 1e-3);
  for (const Face& f : s.faces) EXPECT_EQ(f.vertices.size(), 4u);  // quads stay quads
  // Faces under usemtl shortBox (even though `g shortBox` comes after them).
  for (int k = 5; k < 11; ++k) EXPECT_EQ(s.materials[s.faces[k].material].name, "shortBox");
  int non_planar_warnings = 0;
  for (const std::string& w : s.warnings)
    non_planar_warnings += w.find("not planar") != std::string::npos;
  EXPECT_EQ(non_planar_warnings, 1);
  EXPECT_EQ(s.faces[0].vertices[0], Vec3(-1.01, 0.00, 0.99));  // correctly rounded decimals
}

TEST(LoadObj, CornellBoxMmHasNoEmitters) {
  if (!std::filesystem::exists(kCornellMm)) GTEST_SKIP() << kCornellMm << kNoScenes;
  ExpectBadFile(kCornellMm, {"cornell_box.obj:", "not planar"});
  LoadOptions o;
  o.allow_non_planar = true;
  const Scene s = LoadObj(kCornellMm, o);
  EXPECT_EQ(s.faces.size(), 18u);
  // The light is marked only by Ka 20 20 20; Ka is not emission.
  EXPECT_EQ(s.EmitterCount(), 0u);
  EXPECT_EQ(s.materials[s.faces[3].material].name, "light");
  EXPECT_EQ(s.Emission(s.faces[3]), Vec3(0.0));
}

TEST(LoadObj, PolygonsGroupsMaterialsAndReferences) {
  TempDir d;
  d.Write("m.mtl", "newmtl a\nKd 0.5 0.25 1\nKe 1 2 3\n\nnewmtl b\nKd 0.1 0.2 0.3\n");
  const std::string obj = d.Write("s.obj",
                                  "# test\r\n"
                                  "mtllib m.mtl\r\n"
                                  "v 0 0 0\r\n"
                                  "v 2 0 0\r\n"
                                  "v 2 1 0\n"
                                  "v 1 1 0\n"
                                  "v 1 2 0\n"
                                  "v 0 2 0  # trailing comment\n"
                                  "vt 0 0\nvn 0 0 1\n"
                                  "f 1 2 3 4 5 6\n"  // face 0, no material
                                  "g one\nusemtl a\n"
                                  "f -6/1/1 -5/1/1 -4/1/1\n"  // face 1, a
                                  "o two\nusemtl b\ns 1\n"
                                  "f 1//1 3//1 6//1\n"  // face 2, b
                                  "l 1 2\n");
  const Scene s = LoadObj(obj);
  const std::vector<Vec3> v{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  ASSERT_EQ(s.faces.size(), 3u);
  EXPECT_EQ(s.faces[0].vertices, v);  // the hexagon stays one polygon
  EXPECT_EQ(s.faces[0].material, -1);
  EXPECT_EQ(s.Emission(s.faces[0]), Vec3(0.0));
  EXPECT_EQ(s.faces[0].where.ToString(), obj + ":11");
  EXPECT_EQ(s.materials[s.faces[1].material].name, "a");
  EXPECT_EQ(s.Emission(s.faces[1]), Vec3(1, 2, 3));
  EXPECT_EQ(s.Reflectance(s.faces[1]), Vec3(0.5, 0.25, 1));
  EXPECT_EQ(s.faces[1].vertices, (std::vector<Vec3>{v[0], v[1], v[2]}));  // -6 -5 -4
  EXPECT_EQ(s.faces[1].where.line, 14);
  EXPECT_EQ(s.materials[s.faces[2].material].name, "b");
  EXPECT_EQ(s.Reflectance(s.faces[2]), Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s.faces[2].vertices, (std::vector<Vec3>{v[0], v[2], v[5]}));
  EXPECT_EQ(s.EmitterCount(), 1u);
  // Materials say where they were defined; OBJ materials are one-sided.
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].where.ToString(), d.Path("m.mtl") + ":1");
  EXPECT_EQ(s.materials[1].where.ToString(), d.Path("m.mtl") + ":5");
  EXPECT_FALSE(s.materials[0].two_sided);
}

TEST(LoadObj, CoordinatesAreCorrectlyRounded) {
  TempDir d;
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::string text;
  std::vector<Vec3> want;
  char buf[128];
  for (int i = 0; i < 300; ++i) {
    const Vec3 p(u(g), u(g) * 1e-9, u(g) * 1e12);
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
    text += buf;
    want.push_back(p);
  }
  text += "v 0.1 0.2 0.3\nv 0.3 0.1 0.2\nv 0.2 0.3 0.1\n";
  want.insert(want.end(), {Vec3(0.1, 0.2, 0.3), Vec3(0.3, 0.1, 0.2), Vec3(0.2, 0.3, 0.1)});
  for (std::size_t i = 0; i < want.size(); i += 3) {
    text += "f " + std::to_string(i + 1) + " " + std::to_string(i + 2) + " " +
            std::to_string(i + 3) + "\n";
  }
  const Scene s = LoadObj(d.Write("r.obj", text));
  ASSERT_EQ(s.faces.size(), want.size() / 3);
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(s.faces[i / 3].vertices[i % 3], want[i]) << i;
  }
}

TEST(LoadObj, Errors) {
  TempDir d;
  ExpectBadFile(d.Path("missing.obj"), {"missing.obj", "cannot open"});
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const auto file = [&](const std::string& name, const std::string& text) {
    return d.Write(name, text);
  };
  ExpectBadFile(file("short.obj", "v 1 2\n"), {"short.obj:1:", "malformed vertex"});
  ExpectBadFile(file("nan.obj", tri + "v nan 0 0\n"), {"nan.obj:4:", "not finite"});
  ExpectBadFile(file("inf.obj", "v 0 inf 0\n"), {"inf.obj:1:", "not finite"});
  ExpectBadFile(file("huge.obj", "v 0 0 1e400\n"), {"huge.obj:1:", "not finite"});
  ExpectBadFile(file("word.obj", "v 0 abc 0\n"), {"word.obj:1:", "'abc' is not a number"});
  ExpectBadFile(file("range.obj", tri + "f 1 2 9\n"), {"range.obj:4:", "refers to no vertex"});
  ExpectBadFile(file("neg.obj", tri + "f -1 -2 -4\n"), {"neg.obj:4:", "refers to no vertex"});
  ExpectBadFile(file("zero.obj", tri + "f 1 0 2\n"), {"zero.obj:4:", "malformed face"});
  ExpectBadFile(file("slash.obj", tri + "f 1/1/1/1 2 3\n"), {"slash.obj:4:", "malformed face"});
  ExpectBadFile(file("two.obj", tri + "\nf 1 2\n"), {"two.obj:5:", "fewer than 3 vertices"});
  ExpectBadFile(file("unknown.obj", tri + "frobnicate 1\n"),
                {"unknown.obj:4:", "unknown statement"});
  ExpectBadFile(file("curv.obj", tri + "curv 0 1 1 2\n"), {"curv.obj:4:", "free-form"});
  ExpectBadFile(file("dup.obj", tri + "f 1 2 2 1\n"),
                {"dup.obj:4:", "face 0", "fewer than 3 distinct"});
  ExpectBadFile(file("revisit.obj", tri + "f 1 2 3 2\n"),
                {"revisit.obj:4:", "face 0", "not a simple polygon", "2 and 4"});
  ExpectBadFile(file("samepoint.obj", tri + "v 1 0 0\nf 1 2 3 4\n"),
                {"samepoint.obj:5:", "face 0", "not a simple polygon", "2 and 4"});
  ExpectBadFile(file("line.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n"),
                {"line.obj:4:", "zero area"});
  ExpectBadFile(file("bowtie.obj", "v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 4\n"),
                {"bowtie.obj:6:", "face 1", "not a simple polygon"});
  const std::string bent = "v 0 0 0\nv 1 0 0\nv 1 1 0.01\nv 0 1 0\nf 1 2 3 4\n";
  ExpectBadFile(file("bent.obj", bent), {"bent.obj:5:", "face 0", "not planar"});
  LoadOptions allow;
  allow.allow_non_planar = true;
  EXPECT_EQ(LoadObj(file("bent2.obj", bent), allow).warnings.size(), 1u);
  // Within the tolerance: accepted silently.
  EXPECT_TRUE(LoadObj(file("flat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 1e-9\nv 0 1 0\nf 1 2 3 4\n"))
                  .warnings.empty());
  // Materials.
  ExpectBadFile(file("nomtl.obj", "mtllib nothere.mtl\n" + tri + "f 1 2 3\n"),
                {"nomtl.obj:1:", "nothere.mtl", "not found"});
  ExpectBadFile(file("undef.obj", tri + "usemtl ghost\nf 1 2 3\n"), {"undef.obj:4:", "ghost"});
  LoadOptions lax;
  lax.allow_missing_materials = true;
  const Scene s =
      LoadObj(file("nomtl2.obj", "mtllib nothere.mtl\n" + tri + "usemtl x\nf 1 2 3\n"), lax);
  EXPECT_EQ(s.faces.size(), 1u);
  EXPECT_EQ(s.faces[0].material, -1);
  EXPECT_EQ(s.warnings.size(), 2u);
  d.Write("bad.mtl", "newmtl m\nKe -1 0 0\n");
  ExpectBadFile(file("badmtl.obj", "mtllib bad.mtl\n" + tri + "usemtl m\nf 1 2 3\n"),
                {"bad.mtl:2:", "Ke", "non-negative"});
  d.Write("nan.mtl", "# x\nnewmtl m\nKd 0.5 nan 0\n");
  ExpectBadFile(file("nanmtl.obj", "mtllib nan.mtl\n" + tri + "usemtl m\nf 1 2 3\n"),
                {"nan.mtl:3:", "Kd", "not finite"});
  d.Write("bright.mtl", "newmtl m\nKe 5 5 5\nKd 0.5 1.25 0\n");
  ExpectBadFile(file("bright.obj", "mtllib bright.mtl\n" + tri + "usemtl m\nf 1 2 3\n"),
                {"bright.mtl:3:", "Kd", "above 1"});
  d.Write("early.mtl", "# a comment\n\nKd 0.5 0.5 0.5\nnewmtl m\n");
  ExpectBadFile(file("early.obj", "mtllib early.mtl\n" + tri + "f 1 2 3\n"),
                {"early.mtl:3:", "Kd", "before the first newmtl"});
  // One value means grey (MTL rule); trailing blanks in newmtl names are not part of the name.
  d.Write("grey.mtl", "newmtl m  \nKd 0.25 # grey\nKe 2\n");
  const Scene grey = LoadObj(file("grey.obj", "mtllib grey.mtl\n" + tri + "usemtl m\nf 1 2 3\n"));
  EXPECT_EQ(grey.Reflectance(grey.faces[0]), Vec3(0.25));
  EXPECT_EQ(grey.Emission(grey.faces[0]), Vec3(2.0));
  try {
    LoadOptions t;
    t.planarity_tolerance = -1;
    LoadObj(file("t.obj", tri), t);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadOption);
  }
}

// Path mistakes: the OBJ or an MTL file is a folder; an MTL file that defines nothing; a file
// without faces (a warning, not an error).
TEST(LoadObj, FoldersEmptyLibrariesAndNoFaces) {
  TempDir d;
  const std::string tri = "v 0 0 1\nv 0 1 1\nv 1 0 1\n";
  const std::string folder = d.Path("dir.obj");
  std::filesystem::create_directories(folder);
  ExpectBadFile(folder, {folder + ": is a folder, not an OBJ file"});
  std::filesystem::create_directories(d.Path("m.mtl"));
  const std::string lib = d.Write("lib.obj", "mtllib m.mtl\n" + tri + "f 1 2 3\n");
  ExpectBadFile(lib, {lib + ":1: material library '" + d.Path("m.mtl") + "' is a folder"});
  LoadOptions lax;
  lax.allow_missing_materials = true;
  const Scene s = LoadObj(lib, lax);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("is a folder"), std::string::npos) << s.warnings[0];
  // Two names, one a folder, one missing: each with its reason.
  const std::string two = d.Write("two.obj", "mtllib m.mtl gone.mtl\n" + tri + "f 1 2 3\n");
  ExpectBadFile(two, {two + ":1:", "m.mtl' is a folder", "gone.mtl' not found"});
  // An MTL without newmtl defines no material: its library is found, a usemtl names nothing.
  for (const std::string text : {"", "# only a comment\n\n"}) {
    d.Write("none.mtl", text);
    const std::string obj = d.Write("none.obj", "mtllib none.mtl\n" + tri + "f 1 2 3\n");
    const Scene n = LoadObj(obj);
    EXPECT_TRUE(n.materials.empty());
    EXPECT_TRUE(n.warnings.empty()) << n.warnings[0];
    const std::string use = d.Write("use.obj", "mtllib none.mtl\n" + tri + "usemtl a\nf 1 2 3\n");
    ExpectBadFile(use, {use + ":5:", "usemtl 'a': no such material"});
  }
  // A NUL byte (a binary file): the line it is on.
  const std::string nul = d.Write("nul.obj", tri + "f 1 2" + std::string(1, '\0') + " 3\n");
  ExpectBadFile(nul, {nul + ":4: contains a NUL byte"});
  d.Write("nul.mtl", "# x\nnewmtl w" + std::string(1, '\0') + "x\n");
  const std::string nulmtl =
      d.Write("nulmtl.obj", "mtllib nul.mtl\n" + tri + "usemtl w\nf 1 2 3\n");
  ExpectBadFile(nulmtl, {d.Path("nul.mtl") + ":2: contains a NUL byte"});
  for (const std::string text : {"", "v 0 0 0\n", "# nothing\ng group\n"}) {
    const std::string obj = d.Write("empty.obj", text);
    const Scene e = LoadObj(obj);
    EXPECT_TRUE(e.faces.empty());
    ASSERT_EQ(e.warnings.size(), 1u) << text;
    EXPECT_EQ(e.warnings[0], obj + ": no faces");
  }
}

}  // namespace
}  // namespace nusselt::scene
