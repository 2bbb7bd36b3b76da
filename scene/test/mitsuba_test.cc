// scene/test/mitsuba_test.cc — the Mitsuba XML reader (mitsuba.h): shapes and transforms against
// hand-computed corners, both spellings, BSDFs and the non-diffuse fallback, area emitters
// (E = pi L), the sensor as the camera, errors with file and line, and veach-bidir.
#include "nusselt/scene/mitsuba.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "nusselt/robust/error.h"
#include "nusselt/scene/load.h"
#include "test_files.h"

namespace nusselt::scene {
namespace {

using test_util::TempDir;

const std::string kScenes = NUSSELT_SCENES_DIR;
constexpr double kPi = 3.14159265358979323846;

std::string Xml(const std::string& body, const std::string& version = "0.5.0") {
  return "<?xml version=\"1.0\"?>\n<scene version=\"" + version + "\">\n" + body + "</scene>\n";
}

void ExpectError(const std::string& path, const std::vector<std::string>& parts,
                 const LoadOptions& options = {}) {
  try {
    LoadScene(path, options);
    ADD_FAILURE() << "no error for " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadFile) << e.what();
    for (const std::string& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "message lacks '" << p << "': " << e.what();
    }
  }
}

bool HasWarning(const Scene& s, const std::string& part) {
  return std::any_of(s.warnings.begin(), s.warnings.end(),
                     [&](const std::string& w) { return w.find(part) != std::string::npos; });
}

void ExpectNear(const Vec3& a, const Vec3& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

Vec3 Normal(const Face& f) {
  const Vec3 a = f.vertices[1] - f.vertices[0], b = f.vertices[2] - f.vertices[0];
  return Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

TEST(Mitsuba, RectangleWithTranslateScaleRotateAndAnAreaEmitter) {
  TempDir d;
  // scale x 2, y 3; rotate 90 degrees about +x (y -> z, z -> -y); translate (1, 2, 3).
  const std::string path = d.Write(
      "s.xml",
      Xml("  <shape type=\"rectangle\">\n"
          "    <transform name=\"toWorld\">\n"
          "      <scale x=\"2\" y=\"3\"/>\n"
          "      <rotate x=\"1\" angle=\"90\"/>\n"
          "      <translate x=\"1\" y=\"2\" z=\"3\"/>\n"
          "    </transform>\n"
          "    <emitter type=\"area\"><rgb name=\"radiance\" value=\"1, 2, 3\"/></emitter>\n"
          "  </shape>\n"));
  const Scene s = LoadScene(path);
  ASSERT_EQ(s.faces.size(), 1u);
  const Face& f = s.faces[0];
  EXPECT_EQ(f.where.ToString(), path + ":3");
  // Corner (-1, -1, 0) -> (-2, -3, 0) -> (-2, 0, -3) -> (-1, 2, 0), and so on.
  ASSERT_EQ(f.vertices.size(), 4u);
  ExpectNear(f.vertices[0], Vec3(-1, 2, 0));
  ExpectNear(f.vertices[1], Vec3(3, 2, 0));
  ExpectNear(f.vertices[2], Vec3(3, 2, 6));
  ExpectNear(f.vertices[3], Vec3(-1, 2, 6));
  // Mitsuba's normal +z turns to -y.
  const Vec3 n = Normal(f);
  EXPECT_LT(n.y, 0.0);
  EXPECT_NEAR(n.x, 0.0, 1e-12);
  ExpectNear(s.Emission(f), Vec3(kPi, 2 * kPi, 3 * kPi));
  ExpectNear(s.Reflectance(f), Vec3(0.5));        // no BSDF: Mitsuba's default diffuse 0.5
  EXPECT_EQ(s.MaterialOf(f)->name, "emitter_9");  // the emitter element's line
}

TEST(Mitsuba, ThreeXSpellingMatrixLookatAndMirroredCube) {
  TempDir d;
  const std::string path =
      d.Write("s.xml", Xml("  <default name=\"side\" value=\"0.25\"/>\n"
                           "  <bsdf type=\"diffuse\" id=\"red\">\n"
                           "    <rgb name=\"reflectance\" value=\"0.8 0.1 0.1\"/>\n"
                           "  </bsdf>\n"
                           "  <shape type=\"cube\">\n"
                           "    <transform name=\"to_world\">\n"
                           "      <scale value=\"$side\"/>\n"
                           "      <scale value=\"-1, 1, 1\"/>\n"
                           "      <matrix value=\"1 0 0 10  0 1 0 0  0 0 1 0  0 0 0 1\"/>\n"
                           "    </transform>\n"
                           "    <ref id=\"red\"/>\n"
                           "  </shape>\n",
                           "3.0.0"));
  const Scene s = LoadScene(path);
  ASSERT_EQ(s.faces.size(), 6u);
  for (const Face& f : s.faces) {
    // Fronts outward from the centre (10, 0, 0), even though the transform mirrors.
    Vec3 c(0.0);
    for (const Vec3& v : f.vertices) c += v * 0.25;
    const Vec3 out = c - Vec3(10, 0, 0);
    const Vec3 n = Normal(f);
    EXPECT_GT(n.x * out.x + n.y * out.y + n.z * out.z, 0.0);
    for (const Vec3& v : f.vertices) {
      EXPECT_EQ(std::fabs(v.x - 10), 0.25);
      EXPECT_EQ(std::fabs(v.y), 0.25);
    }
    EXPECT_EQ(s.MaterialOf(f)->name, "red");
    EXPECT_EQ(s.Reflectance(f), Vec3(0.8, 0.1, 0.1));
  }
}

TEST(Mitsuba, ObjShapesTwosidedFallbackAndSensor) {
  TempDir d;
  std::filesystem::create_directories(d.Path("models"));
  d.Write("models/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string path = d.Write(
      "s.xml",
      Xml("  <integrator type=\"path\"/>\n"
          "  <mode type=\"final\"/>\n"
          "  <bsdf type=\"twosided\" id=\"wall\"><bsdf type=\"diffuse\">\n"
          "    <srgb name=\"reflectance\" value=\"#808080\"/></bsdf></bsdf>\n"
          "  <bsdf type=\"roughconductor\" id=\"metal\"/>\n"
          "  <bsdf type=\"plastic\" id=\"plastic\">\n"
          "    <rgb name=\"diffuseReflectance\" value=\"0.2, 0.3, 0.4\"/></bsdf>\n"
          "  <sensor type=\"perspective\">\n"
          "    <float name=\"fov\" value=\"90\"/>\n"
          "    <transform name=\"toWorld\"><lookat origin=\"0, 0, 5\" target=\"0, 0, 0\" "
          "up=\"0, 1, 0\"/></transform>\n"
          "    <film type=\"ldrfilm\"><integer name=\"width\" value=\"400\"/>\n"
          "      <integer name=\"height\" value=\"200\"/><rfilter type=\"tent\"/></film>\n"
          "  </sensor>\n"
          "  <shape type=\"obj\"><string name=\"filename\" value=\"models/tri.obj\"/>\n"
          "    <transform name=\"toWorld\"><translate value=\"0 0 1\"/></transform>\n"
          "    <boolean name=\"faceNormals\" value=\"true\"/><ref id=\"wall\"/></shape>\n"
          "  <shape type=\"obj\"><string name=\"filename\" value=\"models/tri.obj\"/>\n"
          "    <ref id=\"metal\"/></shape>\n"
          "  <shape type=\"obj\"><string name=\"filename\" value=\"models/tri.obj\"/>\n"
          "    <boolean name=\"flip_normals\" value=\"true\"/><ref id=\"plastic\"/></shape>\n"));
  const Scene s = LoadScene(path);
  ASSERT_EQ(s.faces.size(), 3u);
  EXPECT_EQ(s.faces[0].where.ToString(), d.Path("models/tri.obj") + ":4");
  ExpectNear(s.faces[0].vertices[1], Vec3(1, 0, 1));
  EXPECT_TRUE(s.TwoSided(s.faces[0]));
  // sRGB 128/255 to linear.
  const double srgb = 128.0 / 255.0, lin = std::pow((srgb + 0.055) / 1.055, 2.4);
  ExpectNear(s.Reflectance(s.faces[0]), Vec3(lin));
  EXPECT_FALSE(s.TwoSided(s.faces[1]));
  EXPECT_EQ(s.Reflectance(s.faces[1]), Vec3(0.5));
  EXPECT_EQ(s.Reflectance(s.faces[2]), Vec3(0.2, 0.3, 0.4));
  EXPECT_GT(Normal(s.faces[0]).z, 0.0);
  EXPECT_LT(Normal(s.faces[2]).z, 0.0);  // flipped
  EXPECT_TRUE(HasWarning(s, path + ":7: bsdf 'roughconductor' (id 'metal') is not diffuse"));
  EXPECT_TRUE(HasWarning(s, path + ":8: bsdf 'plastic'"));
  ASSERT_TRUE(s.camera.has_value());
  const Camera& c = *s.camera;
  ExpectNear(c.eye, Vec3(0, 0, 5));
  ExpectNear(c.look_at, Vec3(0, 0, 4));
  ExpectNear(c.up, Vec3(0, 1, 0));
  EXPECT_EQ(c.width, 400);
  EXPECT_EQ(c.height, 200);
  // fov 90 along x on a 2:1 film: tan(v/2) = tan(45) / 2.
  EXPECT_NEAR(c.vertical_fov_degrees, 2 * std::atan(0.5) * 180 / kPi, 1e-12);
}

TEST(Mitsuba, FovAxesAndFocalLength) {
  TempDir d;
  const auto vfov = [&](const std::string& props) {
    const std::string path =
        d.Write("f.xml", Xml("<sensor type=\"perspective\">" + props +
                             "<film type=\"hdrfilm\"><integer name=\"width\" value=\"300\"/>"
                             "<integer name=\"height\" value=\"400\"/></film></sensor>\n"));
    return LoadScene(path).camera->vertical_fov_degrees;
  };
  const double t = std::tan(30 * kPi / 180);  // fov 60
  const auto deg = [](double tan_half) { return 2 * std::atan(tan_half) * 180 / kPi; };
  EXPECT_NEAR(vfov("<float name=\"fov\" value=\"60\"/>"), deg(t * 4 / 3), 1e-12);
  EXPECT_NEAR(vfov("<float name=\"fov\" value=\"60\"/><string name=\"fovAxis\" value=\"y\"/>"), 60,
              1e-12);
  EXPECT_NEAR(
      vfov("<float name=\"fov\" value=\"60\"/><string name=\"fov_axis\" value=\"diagonal\"/>"),
      deg(t * 4 / 5), 1e-12);
  EXPECT_NEAR(
      vfov("<float name=\"fov\" value=\"60\"/><string name=\"fovAxis\" value=\"smaller\"/>"),
      deg(t * 4 / 3), 1e-12);
  EXPECT_NEAR(vfov("<float name=\"fov\" value=\"60\"/><string name=\"fovAxis\" value=\"larger\"/>"),
              60, 1e-12);
  // focalLength 18 mm on a 36 mm film: horizontal fov 90.
  EXPECT_NEAR(vfov("<string name=\"focalLength\" value=\"18mm\"/>"), deg(4.0 / 3), 1e-12);
}

TEST(Mitsuba, ErrorsNameTheFileAndLine) {
  TempDir d;
  const auto bad = [&](const std::string& text, const std::vector<std::string>& parts) {
    const std::string path = d.Write("bad.xml", text);
    std::vector<std::string> all = parts;
    all.push_back(path);
    ExpectError(path, all);
  };
  bad("<scene>\n<shape type=\"cube\">\n</scene>\n", {":3: malformed XML"});
  bad("<?xml version=\"1.0\"?>\n<world/>\n", {":2: the root element is <world>"});
  bad(Xml("<shape type=\"sphere\"/>\n"), {":3: unsupported shape type 'sphere'"});
  bad(Xml("<teapot/>\n"), {":3: unknown element <teapot>"});
  bad(Xml("<shape type=\"cube\">\n<wobble/></shape>\n"), {":4: unknown element <wobble>"});
  bad(Xml("<shape type=\"cube\"><ref id=\"nope\"/></shape>\n"),
      {":3: <ref id=\"nope\"> names no BSDF"});
  bad(Xml("<shape type=\"cube\"><transform name=\"toWorld\">\n"
          "<translate x=\"nan\"/></transform></shape>\n"),
      {":4: x: 'nan' is not finite"});
  bad(Xml("<shape type=\"cube\"><transform name=\"toWorld\">\n"
          "<matrix value=\"1 0 0\"/></transform></shape>\n"),
      {":4: a matrix has 16 (or 9) values, not 3"});
  bad(Xml("<shape type=\"cube\"><transform name=\"toWorld\">\n"
          "<scale value=\"0\"/></transform></shape>\n"),
      {":3: the shape's transform is singular"});
  bad(Xml("<shape type=\"obj\">\n<string name=\"filename\" value=\"missing.obj\"/></shape>\n"),
      {":4: the OBJ file of this shape", "missing.obj", "cannot open"});
  bad(Xml("<shape type=\"obj\">\n<string name=\"filename\" value=\".\"/></shape>\n"),
      {":4: the OBJ file of this shape", "is a folder"});
  bad(Xml("<bsdf type=\"diffuse\" id=\"a\"/>\n<bsdf type=\"diffuse\" id=\"a\"/>\n"),
      {":4: the id 'a' is defined twice"});
  bad(Xml("<shape type=\"cube\"><bsdf type=\"diffuse\">\n"
          "<rgb name=\"reflectance\" value=\"1.5\"/></bsdf></shape>\n"),
      {":4: the reflectance 1.5 1.5 1.5 is outside [0, 1]"});
  bad(Xml("<shape type=\"cube\"><emitter type=\"area\">\n"
          "<rgb name=\"radiance\" value=\"-1\"/></emitter></shape>\n"),
      {":3: a negative radiance"});
  bad(Xml("<shape type=\"cube\"><scale value=\"$s\"/></shape>\n"), {":3: unknown element <scale>"});
  bad(Xml("<shape type=\"cube\"><transform name=\"toWorld\"><scale value=\"$s\"/></transform>"
          "</shape>\n"),
      {":3: '$s' is not defined"});
  bad(Xml("<include filename=\"other.xml\"/>\n"), {":3: <include> is not supported"});
  // A horizontal fov just below 180 on a film 65536 times taller than wide: the vertical angle
  // rounds to 180.
  bad(Xml("<sensor type=\"perspective\"><float name=\"fov\" value=\"179.99999999999\"/>"
          "<film type=\"hdrfilm\"><integer name=\"width\" value=\"1\"/>"
          "<integer name=\"height\" value=\"65536\"/></film></sensor>\n"),
      {":3: the sensor's fov and film size give a vertical field of view of 180"});
  bad(Xml("<shape/>\n"), {":3: <shape> lacks the attribute 'type'"});
  // A degenerate face after the transform: the reader rules, naming the shape's line.
  bad(Xml("<shape type=\"rectangle\"><transform name=\"toWorld\">\n"
          "<matrix value=\"1 0 0 0  1 0 0 0  0 0 1 0  0 0 0 1\"/></transform></shape>\n"),
      {"singular"});
}

TEST(Mitsuba, WarningsForWhatIsIgnored) {
  TempDir d;
  const std::string path = d.Write(
      "w.xml", Xml("<emitter type=\"point\"/>\n"
                   "<texture type=\"bitmap\" id=\"tex\"/>\n"
                   "<shape type=\"rectangle\"><bsdf type=\"diffuse\">\n"
                   "  <spectrum name=\"reflectance\" value=\"400:0.2, 500:0.4, 600:0.6\"/>\n"
                   "</bsdf><emitter type=\"area\"><hide name=\"radiance\" value=\"9\"/>\n"
                   "<rgb name=\"radiance\" value=\"2\"/></emitter></shape>\n"
                   "<sensor type=\"orthographic\"/>\n"));
  const Scene s = LoadScene(path);
  EXPECT_TRUE(HasWarning(s, path + ":3: emitter 'point'"));
  EXPECT_TRUE(HasWarning(s, path + ":4: texture 'tex' is not used"));
  EXPECT_TRUE(HasWarning(s, path + ":6: 'reflectance': a sampled spectrum"));
  EXPECT_TRUE(HasWarning(s, path + ":7: <hide> ignored"));
  EXPECT_TRUE(HasWarning(s, path + ":9: sensor 'orthographic'"));
  EXPECT_FALSE(s.camera.has_value());
  ASSERT_EQ(s.faces.size(), 1u);
  ExpectNear(s.Reflectance(s.faces[0]), Vec3(0.4));
  ExpectNear(s.Emission(s.faces[0]), Vec3(2 * kPi));
}

// veach-bidir (PROVENANCE.md): 12 OBJ meshes and two rectangle emitters; the camera at about
// (16.2, 4.05, 0.01) looking along -x; the shell needs --two-sided to reflect towards the room.
TEST(Mitsuba, VeachBidirLoadsWithItsCamera) {
  const std::string path = kScenes + "/veach-bidir/scene.xml";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present (NUSSELT_SCENES_DIR)";
  const Scene s = LoadScene(path);
  EXPECT_EQ(s.faces.size(), 11540u + 2u);
  EXPECT_EQ(s.EmitterCount(), 2u);
  ASSERT_TRUE(s.camera.has_value());
  const Camera& c = *s.camera;
  ExpectNear(c.eye, Vec3(16.2155, 4.05167, 0.0114864), 1e-12);
  const Vec3 dir = c.look_at - c.eye;
  EXPECT_NEAR(dir.x, -0.999977, 1e-9);
  EXPECT_NEAR(c.up.y, 0.999989, 1e-9);
  EXPECT_EQ(c.width, 1024);
  EXPECT_EQ(c.height, 1024);
  EXPECT_NEAR(c.vertical_fov_degrees, 35.0, 1e-9);  // square film: fov along x = along y
  // The two lights: E = pi L, facing as PROVENANCE.md says (the ceiling-facing lamp: +y).
  int lamps = 0;
  for (const Face& f : s.faces) {
    const Vec3 e = s.Emission(f);
    if (e == Vec3(0.0)) continue;
    ++lamps;
    if (std::fabs(e.x - 156.3258 * kPi) < 1e-9) {
      EXPECT_GT(Normal(f).y, 0.0);
      for (const Vec3& v : f.vertices) EXPECT_NEAR(v.y, 6.0, 1e-6);
    } else {
      ExpectNear(e, Vec3(12048.2, 8605.84, 6196.21) * kPi, 1e-9);
    }
  }
  EXPECT_EQ(lamps, 2);
  EXPECT_TRUE(HasWarning(s, "bsdf 'dielectric' (id 'Glass') is not diffuse"));
  EXPECT_TRUE(HasWarning(s, "bsdf 'roughconductor' (id 'Lamp') is not diffuse"));
  // Mitsuba's twosided is absent from this file: --two-sided makes the outward shell reflect.
  LoadOptions o;
  o.two_sided = true;
  const Scene t = LoadScene(path, o);
  for (const Material& m : t.materials) EXPECT_TRUE(m.two_sided) << m.name;
}

}  // namespace
}  // namespace nusselt::scene
