// localpass/test/irradiance_cli_test.cc — `nusselt irradiance` end to end: OBJ/MTL and points
// written here, the built command run, its JSON parsed. Closed-form form factors (parallel and
// perpendicular rectangles, straddling the horizon, tiny and far) to 1e-12 relative, by brute
// force and by the exact pass over the octree; a closed Cornell box covered to 1e-12; the octree
// passes against brute force (exact: 1e-12; error-bounded: the guaranteed rule's theorem) with
// --direct and with one solution file; solutions of another scene or other parameters refused;
// order independence; errors naming the file.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/robust/predicates.h"
#include "test_files.h"

namespace nusselt::localpass {
namespace {

using cli_test::Quote;
using cli_test::Result;
using cli_test::RunCli;

using hemisphere::ParallelRectangleFormFactor;
using hemisphere::PerpendicularRectangleFormFactor;
using robust::Vec3;
using scene::test_util::ReadFile;
using scene::test_util::TempDir;

const std::string kScenes = NUSSELT_SCENES_DIR;
// The shared scenes are optional outside CI (cmake/NusseltScenes.cmake): without them the scene
// tests skip, naming the missing file.
const char* const kNoScenes = " not present (NUSSELT_SCENES_DIR: the shared scenes folder)";

std::string F(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string V(const Vec3& p) { return "v " + F(p.x) + " " + F(p.y) + " " + F(p.z) + "\n"; }

// An OBJ of polygons (each its own vertices) with material "e<k>" for face k when emission[k] is
// nonzero, "dark" otherwise; writes name.obj and name.mtl.
std::string WriteScene(const TempDir& d, const std::string& name,
                       const std::vector<std::vector<Vec3>>& faces,
                       const std::vector<Vec3>& emission) {
  // (ostringstream rather than string +: GCC 12 -O3 gives a -Wrestrict false positive, PR 105329.)
  std::ostringstream mtl, obj;
  mtl << "newmtl dark\nKd 0.5 0.5 0.5\n";
  obj << "mtllib " << name << ".mtl\n";
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Vec3 e = k < emission.size() ? emission[k] : Vec3(0.0);
    std::ostringstream mat;
    if (e != Vec3(0.0)) {
      mat << "e" << k;
      mtl << "newmtl " << mat.str() << "\nKd 0 0 0\nKe " << F(e.x) << " " << F(e.y) << " " << F(e.z)
          << "\n";
    } else {
      mat << "dark";
    }
    for (const Vec3& p : faces[k]) obj << V(p);
    obj << "usemtl " << mat.str() << "\nf";
    for (std::size_t i = faces[k].size(); i > 0; --i) obj << " -" << i;
    obj << "\n";
  }
  d.Write(name + ".mtl", mtl.str());
  return d.Write(name + ".obj", obj.str());
}

std::string WritePoints(const TempDir& d, const std::string& name,
                        const std::vector<std::pair<Vec3, Vec3>>& points) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& [p, n] : points) j.push_back({{"p", {p.x, p.y, p.z}}, {"n", {n.x, n.y, n.z}}});
  return d.Write(name, j.dump());
}

nlohmann::json Irradiance(const TempDir& d, const std::string& obj, const std::string& points,
                          const std::string& flags = "--direct") {
  const Result r =
      RunCli(d, "irradiance " + Quote(obj) + " --points " + Quote(points) + " " + flags);
  EXPECT_EQ(r.code, 0) << r.err;
  if (r.code != 0) return nlohmann::json::object({{"points", nlohmann::json::array()}});
  return nlohmann::json::parse(r.out);
}

void ExpectRel(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, 1e-12 * std::fabs(want))
      << what << ": got " << F(got) << " want " << F(want);
}

// Rectangle [x0, x1] x [y0, y1] at height z = c facing down (-z).
std::vector<Vec3> Ceiling(double x0, double x1, double y0, double y1, double c) {
  return {{x0, y0, c}, {x0, y1, c}, {x1, y1, c}, {x1, y0, c}};
}
// Rectangle [x0, x1] x [z0, z1] in the plane y = c facing -y.
std::vector<Vec3> Wall(double x0, double x1, double z0, double z1, double c) {
  return {{x0, c, z0}, {x1, c, z0}, {x1, c, z1}, {x0, c, z1}};
}

// The two exact gathers every closed-form test runs: brute force over the faces, and the exact
// pass over the octree (the default).
const char* const kExactGathers[] = {"--direct --brute-force", "--direct"};

TEST(IrradianceCli, ParallelRectangleClosedForm) {
  TempDir d;
  const Vec3 ke(1.0, 0.5, 17.0);
  int n = 0;
  for (double a : {0.25, 1.0, 8.0}) {
    for (double b : {0.5, 3.0}) {
      for (double c : {0.125, 1.0, 16.0}) {
        const std::string obj =
            WriteScene(d, "par" + std::to_string(n++), {Ceiling(0, a, 0, b, c)}, {ke});
        // Corner point; centre point (four corner rectangles); corner point seen with a long
        // normal.
        const std::string pts = WritePoints(d, "p.json",
                                            {{Vec3(0.0), Vec3(0, 0, 1)},
                                             {Vec3(0.5 * a, 0.5 * b, 0), Vec3(0, 0, 1)},
                                             {Vec3(a, b, 0), Vec3(0, 0, 123.0)}});
        const double f = ParallelRectangleFormFactor(a, b, c);
        const double fc = 4 * ParallelRectangleFormFactor(0.5 * a, 0.5 * b, c);
        for (const std::string gather : kExactGathers) {
          const nlohmann::json j = Irradiance(d, obj, pts, gather);
          ASSERT_EQ(j["points"].size(), 3u);
          for (int k = 0; k < 3; ++k) {
            ExpectRel(j["points"][0]["H"][k].get<double>(), ke[k] * f, "corner " + gather);
            ExpectRel(j["points"][1]["H"][k].get<double>(), ke[k] * fc, "centre " + gather);
            ExpectRel(j["points"][2]["H"][k].get<double>(), ke[k] * f, "far corner " + gather);
          }
          ExpectRel(j["points"][0]["covered"].get<double>(), f, "covered " + gather);
          EXPECT_FALSE(j["points"][0].contains("fragments"));
          if (gather == kExactGathers[0]) {
            EXPECT_EQ(j["gather"], "brute-force");
            EXPECT_EQ(j["points"][0]["patches_projected"].get<int>(), 1);
            EXPECT_EQ(j["points"][0]["voxels_projected"].get<int>(), 0);
          } else {  // the rectangle may be split into several patches
            EXPECT_EQ(j["gather"], "exact");
            EXPECT_GE(j["points"][0]["patches_projected"].get<int>(), 1);
            EXPECT_GE(j["points"][0]["voxels_projected"].get<int>(), 1);
          }
        }
      }
    }
  }
}

TEST(IrradianceCli, PerpendicularRectangleClosedFormAndHorizon) {
  TempDir d;
  int n = 0;
  for (double a : {0.25, 1.0, 4.0}) {
    for (double b : {0.5, 2.0, 32.0}) {
      for (double c : {0.0625, 1.0, 8.0}) {
        for (double below : {0.0, 0.5 * a, 3.0}) {  // below > 0: straddles the horizon
          const std::string obj =
              WriteScene(d, "perp" + std::to_string(n++), {Wall(0, b, -below, a, c)}, {Vec3(2.0)});
          const std::string pts = WritePoints(
              d, "p.json", {{Vec3(0.0), Vec3(0, 0, 1)}, {Vec3(0.5 * b, 0, 0), Vec3(0, 0, 0.5)}});
          const nlohmann::json j = Irradiance(d, obj, pts, "--direct --brute-force --fragments");
          ASSERT_EQ(j["points"].size(), 2u);
          // Only the part above the tangent plane counts: the closed form of [0, a].
          const double f = PerpendicularRectangleFormFactor(a, b, c);
          const double fm = 2 * PerpendicularRectangleFormFactor(a, 0.5 * b, c);
          ExpectRel(j["points"][0]["H"][0].get<double>(), 2 * f, "corner");
          ExpectRel(j["points"][1]["H"][1].get<double>(), 2 * fm, "middle");
          const nlohmann::json o = Irradiance(d, obj, pts, "--direct");  // the octree's exact pass
          ASSERT_EQ(o["points"].size(), 2u);
          ExpectRel(o["points"][0]["H"][0].get<double>(), 2 * f, "corner, octree");
          ExpectRel(o["points"][1]["H"][1].get<double>(), 2 * fm, "middle, octree");
          const nlohmann::json& fr = j["points"][0]["fragments"];
          ASSERT_EQ(fr.size(), 1u);
          EXPECT_EQ(fr[0]["face"].get<int>(), 0);
          EXPECT_TRUE(fr[0]["front"].get<bool>());
          ExpectRel(fr[0]["form_factor"].get<double>(), f, "fragment");
        }
      }
    }
  }
}

TEST(IrradianceCli, TinyFarRectangle) {
  TempDir d;
  const std::string obj =
      WriteScene(d, "tiny", {Ceiling(0, 1e-6, 0, 1e-6, 1e3), Wall(0, 1e-6, 0, 1e-6, 1e3)},
                 {Vec3(1.0), Vec3(5.0)});
  const std::string pts = WritePoints(d, "p.json", {{Vec3(0.0), Vec3(0, 0, 1)}});
  const double want = ParallelRectangleFormFactor(1e-6, 1e-6, 1e3) +
                      5 * PerpendicularRectangleFormFactor(1e-6, 1e-6, 1e3);
  EXPECT_GT(want, 0.0);
  for (const std::string gather : kExactGathers) {
    const nlohmann::json j = Irradiance(d, obj, pts, gather);
    ExpectRel(j["points"][0]["H"][0].get<double>(), want, "tiny far " + gather);
  }
}

// The Cornell box with a front wall added (the original is open at +z), in a temp folder with a
// copy of its MTL. Returns the faces as written (for shuffling) or an empty vector without scenes.
struct Cornell {
  std::vector<std::vector<Vec3>> faces;
  std::vector<std::string> materials;
  std::string mtl;
};

Cornell ReadCornell() {
  Cornell c;
  const std::string dir = kScenes + "/cornell-box/";
  if (!std::filesystem::exists(dir + "CornellBox-Original.obj")) return c;
  std::istringstream in(ReadFile(dir + "CornellBox-Original.obj"));
  std::vector<Vec3> v;
  std::string line, mat;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "v") {
      Vec3 p;
      ls >> p.x >> p.y >> p.z;
      v.push_back(p);
    } else if (key == "usemtl") {
      ls >> mat;
    } else if (key == "f") {
      std::vector<Vec3> f;
      long i;
      while (ls >> i) f.push_back(v[static_cast<std::size_t>(i < 0 ? long(v.size()) + i : i - 1)]);
      c.faces.push_back(f);
      c.materials.push_back(mat);
    }
  }
  // Front wall at z = 0.99 facing -z (into the room), on the open side's edges.
  c.faces.push_back(
      {{-1.01, 0.00, 0.99}, {-1.02, 1.99, 0.99}, {1.00, 1.99, 0.99}, {1.00, 0.00, 0.99}});
  c.materials.push_back("backWall");
  c.mtl = ReadFile(dir + "CornellBox-Original.mtl");
  return c;
}

std::string WriteCornell(const TempDir& d, const std::string& name, const Cornell& c,
                         const std::vector<std::size_t>& order) {
  d.Write(name + ".mtl", c.mtl);
  std::string obj = "mtllib " + name + ".mtl\n";
  for (std::size_t k : order) {
    for (const Vec3& p : c.faces[k]) obj += V(p);
    obj += "usemtl " + c.materials[k] + "\nf";
    for (std::size_t i = c.faces[k].size(); i > 0; --i) obj += " -" + std::to_string(i);
    obj += "\n";
  }
  return d.Write(name + ".obj", obj);
}

std::vector<std::pair<Vec3, Vec3>> CornellPoints() {
  std::vector<std::pair<Vec3, Vec3>> p{
      {{0.0, 1e-6, 0.8}, {0, 1, 0}},          // floor, in front of the short box
      {{-0.8, 1e-3, 0.8}, {0, 1, 0}},         // floor, left front
      {{0.3, 1.99 - 1e-6, 0.5}, {0, -1, 0}},  // ceiling
      {{0.0, 1.0, -1.04 + 1e-6}, {0, 0, 1}},  // back wall
      {{1.0 - 1e-6, 1.5, 0.5}, {-1, 0, 0}},   // right wall
      {{-0.95, 0.9, 0.5}, {1, 0, 0}},         // near the (non-planar) left wall
      {{0.2, 1.7, 0.9}, {0.3, -1, -0.2}},     // in the air, looking down
      {{0.0, 1.98 + 1e-4, 0.0}, {0, -1, 0}},  // between the light and the ceiling, looking down
  };
  return p;
}

TEST(IrradianceCli, ClosedCornellBoxIsCovered) {
  const Cornell c = ReadCornell();
  if (c.faces.empty())
    GTEST_SKIP() << kScenes << "/cornell-box/CornellBox-Original.obj" << kNoScenes;
  ASSERT_EQ(c.faces.size(), 19u);
  TempDir d;
  std::vector<std::size_t> order(c.faces.size());
  std::iota(order.begin(), order.end(), 0);
  const std::string obj = WriteCornell(d, "closed", c, order);
  const auto pts = CornellPoints();
  for (const std::string gather : kExactGathers) {
    const nlohmann::json j =
        Irradiance(d, obj, WritePoints(d, "p.json", pts), gather + " --allow-non-planar");
    ASSERT_EQ(j["points"].size(), pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_NEAR(j["points"][i]["covered"].get<double>(), 1.0, 1e-12)
          << "point " << i << " " << gather;
    }
    // The floor points see the light (Ke 17 12 4): H in the ratio of Ke.
    const double h0 = j["points"][0]["H"][0].get<double>();
    EXPECT_GT(h0, 0.0);
    EXPECT_NEAR(j["points"][0]["H"][1].get<double>(), h0 * 12 / 17, 1e-15 * h0) << gather;
    // Above the light: it is seen from behind and emits nothing upwards.
    EXPECT_EQ(j["points"][7]["H"][0].get<double>(), 0.0) << gather;
  }
}

// The H of point i, channel k, of a command's output.
double H(const nlohmann::json& j, std::size_t i, int k) {
  return j["points"][i]["H"][k].get<double>();
}

// The octree passes against brute force (the reference: every face through one coverage BSP) in
// the closed Cornell box: with --direct (brute force over the scene's faces), and with one
// global solution file (brute force over the lit octree's patches). The exact pass agrees to
// 1e-12 relative; the guaranteed error-bounded pass with the conservative bound satisfies its
// theorem (bounded_gather.h): H_proj <= H_exact <= H_proj + remaining and
// |H - H_exact| <= T H_exact.
TEST(IrradianceCli, OctreePassesAgainstBruteForce) {
  const Cornell c = ReadCornell();
  if (c.faces.empty())
    GTEST_SKIP() << kScenes << "/cornell-box/CornellBox-Original.obj" << kNoScenes;
  TempDir d;
  std::vector<std::size_t> order(c.faces.size());
  std::iota(order.begin(), order.end(), 0);
  const std::string obj = WriteCornell(d, "closed", c, order);
  const auto pts = CornellPoints();
  const std::string points = WritePoints(d, "p.json", pts);
  const std::string solution = d.Path("solution.json");
  const Result rad =
      RunCli(d, "radiosity " + Quote(obj) + " --allow-non-planar --out " + Quote(solution));
  ASSERT_EQ(rad.code, 0) << rad.err;
  const double tolerance = 0.2;
  for (const std::string& light :
       std::vector<std::string>{"--direct", "--solution " + Quote(solution)}) {
    const std::string flags = light + " --allow-non-planar";
    const nlohmann::json brute = Irradiance(d, obj, points, flags + " --brute-force");
    const nlohmann::json exact = Irradiance(d, obj, points, flags);
    const nlohmann::json bounded =
        Irradiance(d, obj, points, flags + " --tolerance 0.2 --bound conservative");
    ASSERT_EQ(brute["points"].size(), pts.size());
    ASSERT_EQ(exact["points"].size(), pts.size());
    ASSERT_EQ(bounded["points"].size(), pts.size());
    EXPECT_EQ(exact["gather"], "exact");
    EXPECT_EQ(bounded["gather"], "bounded");
    EXPECT_EQ(bounded["stop"], "guaranteed");
    bool lit_by_reflection = false;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string what = light + " point " + std::to_string(i);
      for (int k = 0; k < 3; ++k) {
        const double want = H(brute, i, k);
        ExpectRel(H(exact, i, k), want, "exact " + what);
        const nlohmann::json& b = bounded["points"][i];
        const double lo = b["H_proj"][k].get<double>();
        const double hi = lo + b["remaining"][k].get<double>();
        EXPECT_LE(lo, want * (1 + 1e-12)) << what;
        EXPECT_GE(hi, want * (1 - 1e-12)) << what;
        EXPECT_LE(std::fabs(H(bounded, i, k) - want), (tolerance + 1e-12) * want) << what;
      }
      EXPECT_EQ(bounded["points"][i]["bound_violations"].get<int>(), 0) << what;
      // Above the light nothing emits towards the point: only reflected light reaches it.
      if (i == 7 && H(brute, i, 0) > 0.0) lit_by_reflection = true;
    }
    // The solution is not the emission: the check above compared the global pass too.
    EXPECT_EQ(lit_by_reflection, light != "--direct") << light;
  }
  // The paper's rule runs and reports the same keys.
  const nlohmann::json paper = Irradiance(
      d, obj, points, "--direct --allow-non-planar --tolerance 0.2 --bound eq8 --stop paper");
  ASSERT_EQ(paper["points"].size(), pts.size());
  EXPECT_EQ(paper["bound"], "eq8");
  EXPECT_EQ(paper["stop"], "paper");
  for (const char* key : {"H_proj", "remaining", "voxels_projected", "bound_total"}) {
    EXPECT_TRUE(paper["points"][0].contains(key)) << key;
  }
}

// A solution is refused for another scene and for octree parameters other than its own, as
// `nusselt render` refuses it; one of the same scene is used.
TEST(IrradianceCli, SolutionOfAnotherSceneIsRefused) {
  TempDir d;
  const std::string a =
      WriteScene(d, "a", {Ceiling(0, 1, 0, 1, 1), Wall(0, 1, 0, 1, 1)}, {Vec3(1.0), Vec3(0.0)});
  const std::string b =
      WriteScene(d, "b", {Ceiling(0, 2, 0, 1, 1), Wall(0, 1, 0, 1, 1)}, {Vec3(1.0), Vec3(0.0)});
  const std::string pts = WritePoints(d, "p.json", {{Vec3(0.5, 0.5, 0), Vec3(0, 0, 1)}});
  const std::string solution = d.Path("a.solution.json");
  ASSERT_EQ(RunCli(d, "radiosity " + Quote(a) + " --out " + Quote(solution)).code, 0);
  const std::string tail = " --points " + Quote(pts) + " --solution " + Quote(solution);
  for (const std::string gather : {"", " --brute-force", " --tolerance 0.1"}) {
    const Result same = RunCli(d, "irradiance " + Quote(a) + tail + gather);
    EXPECT_EQ(same.code, 0) << gather << ": " << same.err;
    const Result other = RunCli(d, "irradiance " + Quote(b) + tail + gather);
    EXPECT_EQ(other.code, 1) << gather;
    EXPECT_TRUE(other.out.empty()) << gather;
    EXPECT_NE(other.err.find("bad-file: " + solution + ": made for another scene"),
              std::string::npos)
        << gather << ": " << other.err;
    const Result params =
        RunCli(d, "irradiance " + Quote(a) + tail + gather + " --max-patch-size 0.25");
    EXPECT_EQ(params.code, 1) << gather;
    EXPECT_NE(params.err.find(solution + ": made with --max-patch-size"), std::string::npos)
        << gather << ": " << params.err;
  }
}

// The timings the notes quote, and the points of `nusselt render --write-points` read as points.
TEST(IrradianceCli, TimingsAndRenderPoints) {
  TempDir d;
  const std::string obj = WriteScene(d, "panel", {Ceiling(0, 1, 0, 2, 1.5)}, {Vec3(1.0)});
  const std::string pts = d.Write(
      "points.json",
      R"([{"pixel":[3,4],"p":[0,0,0],"n":[0,0,1],"H":[9,9,9]},{"p":[0.5,0.5,0],"n":[0,0,1]}])");
  for (const std::string gather : {"--direct --brute-force", "--direct", "--tolerance 0.5"}) {
    const nlohmann::json j = Irradiance(d, obj, pts, gather);
    ASSERT_EQ(j["points"].size(), 2u) << gather;
    // The given "H" is ignored: the closed form is computed.
    ExpectRel(H(j, 0, 0), ParallelRectangleFormFactor(1, 2, 1.5), "render point " + gather);
    const double s = j["seconds"].get<double>(), per = j["seconds_per_point"].get<double>();
    EXPECT_GE(s, 0.0);
    EXPECT_NEAR(per * 2, s, 1e-12 * s) << gather;
    EXPECT_GE(j["seconds_preparation"].get<double>(), 0.0);
  }
}

TEST(IrradianceCli, CornellBoxMmHasNoEmitters) {
  const std::string obj = kScenes + "/cornell-box-mm/cornell_box.obj";
  if (!std::filesystem::exists(obj)) GTEST_SKIP() << obj << kNoScenes;
  TempDir d;
  const std::string pts = WritePoints(d, "p.json", {{Vec3(278, 1, 279), Vec3(0, 1, 0)}});
  // Millimetres: patches of at most 100 (the default 1 would cut each wall into 10^5 patches).
  for (const std::string gather : {"--direct --brute-force", "--direct --max-patch-size 100"}) {
    const nlohmann::json j = Irradiance(d, obj, pts, gather + " --allow-non-planar");
    EXPECT_EQ(j["points"][0]["H"], nlohmann::json::array({0.0, 0.0, 0.0})) << gather;
    EXPECT_GT(j["points"][0]["covered"].get<double>(), 0.5) << gather;  // open at the front
  }
}

TEST(IrradianceCli, ShufflingFacesChangesNothing) {
  const Cornell c = ReadCornell();
  if (c.faces.empty())
    GTEST_SKIP() << kScenes << "/cornell-box/CornellBox-Original.obj" << kNoScenes;
  TempDir d;
  std::vector<std::size_t> order(c.faces.size());
  std::iota(order.begin(), order.end(), 0);
  const auto pts = CornellPoints();
  const std::string points = WritePoints(d, "p.json", pts);
  const std::string flags = "--direct --brute-force --allow-non-planar --fragments";
  const nlohmann::json a = Irradiance(d, WriteCornell(d, "a", c, order), points, flags);
  // The two duplicated box faces (coplanar copies): which copy is credited with their common
  // visible part depends on the order; compare their sum.
  std::map<std::size_t, std::size_t> group;
  for (std::size_t i = 0; i < c.faces.size(); ++i) {
    group[i] = i;
    for (std::size_t k = 0; k < i; ++k) {
      std::vector<Vec3> x = c.faces[i], y = c.faces[k];
      const auto less = [](const Vec3& p, const Vec3& q) {
        return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
      };
      std::sort(x.begin(), x.end(), less);
      std::sort(y.begin(), y.end(), less);
      if (x == y) group[i] = group[k];
    }
  }
  std::mt19937_64 g(17);
  for (int trial = 0; trial < 3; ++trial) {
    std::shuffle(order.begin(), order.end(), g);
    const nlohmann::json b = Irradiance(d, WriteCornell(d, "b", c, order), points, flags);
    ASSERT_EQ(b["points"].size(), pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto& pa = a["points"][i];
      const auto& pb = b["points"][i];
      for (int k = 0; k < 3; ++k) {
        const double ha = pa["H"][k].get<double>(), hb = pb["H"][k].get<double>();
        EXPECT_NEAR(ha, hb, 1e-12 * std::fabs(ha)) << "point " << i;
      }
      std::map<std::size_t, double> fa, fb;
      for (const auto& f : pa["fragments"]) {
        fa[group[f["face"].get<std::size_t>()]] += f["form_factor"].get<double>();
      }
      for (const auto& f : pb["fragments"]) {  // map the shuffled face index back
        fb[group[order[f["face"].get<std::size_t>()]]] += f["form_factor"].get<double>();
      }
      for (const auto& [face, ff] : fa) {
        EXPECT_NEAR(ff, fb[face], 1e-12 * std::max(1.0, ff)) << "point " << i << " face " << face;
      }
      for (const auto& [face, ff] : fb) EXPECT_TRUE(fa.count(face) || ff == 0.0) << face;
    }
  }
}

// --emitter gives a material an emission on its faces' front sides; --two-sided changes only
// reflection, which direct lighting does not use; bad values are errors naming the option.
TEST(IrradianceCli, EmitterOverridesAndTwoSided) {
  TempDir d;
  const double c = 1.5;
  const std::string obj = WriteScene(d, "panel", {Ceiling(0, 1, 0, 2, c)}, {Vec3(0.0)});  // "dark"
  const std::string pts =
      WritePoints(d, "p.json", {{Vec3(0.0), Vec3(0, 0, 1)}, {Vec3(0, 0, 2 * c), Vec3(0, 0, -1)}});
  const double f = ParallelRectangleFormFactor(1, 2, c);
  const nlohmann::json plain = Irradiance(d, obj, pts);
  EXPECT_EQ(plain["points"][0]["H"], nlohmann::json::array({0.0, 0.0, 0.0}));
  for (const std::string extra : {"", " --two-sided"}) {
    const nlohmann::json j = Irradiance(d, obj, pts, "--direct --emitter dark=2,3,0.5" + extra);
    ExpectRel(j["points"][0]["H"][0].get<double>(), 2 * f, "front" + extra);
    ExpectRel(j["points"][0]["H"][1].get<double>(), 3 * f, "front" + extra);
    ExpectRel(j["points"][0]["H"][2].get<double>(), 0.5 * f, "front" + extra);
    // Above the panel: its back, which emits nothing, two-sided or not.
    EXPECT_EQ(j["points"][1]["H"], nlohmann::json::array({0.0, 0.0, 0.0})) << extra;
    ExpectRel(j["points"][1]["covered"].get<double>(), f, "back covered" + extra);
  }
  // Repeated: applied in order, the last one wins.
  const nlohmann::json twice = Irradiance(d, obj, pts, "--emitter dark=9,9,9 --emitter dark=1,1,1");
  ExpectRel(twice["points"][0]["H"][0].get<double>(), f, "last override");

  const std::string base = "irradiance " + Quote(obj) + " --points " + Quote(pts);
  const Result ghost = RunCli(d, base + " --emitter ghost=1,1,1");
  EXPECT_EQ(ghost.code, 2);  // an option the scene cannot use: a usage error
  EXPECT_NE(ghost.err.find("emitter 'ghost'"), std::string::npos) << ghost.err;
  EXPECT_NE(ghost.err.find("'dark'"), std::string::npos) << ghost.err;  // lists the materials
  EXPECT_TRUE(ghost.out.empty());
  for (const std::string bad : {"dark=1,2", "dark=1,-2,3", "dark=1,2,3,4", "=1,2,3", "dark",
                                "dark=1,x,3", "dark=inf,0,0"}) {
    const Result r = RunCli(d, base + " --emitter '" + bad + "'");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;  // a usage error, not a run
    EXPECT_NE(r.err.find("--emitter"), std::string::npos) << bad << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << bad;
  }
}

TEST(IrradianceCli, Errors) {
  TempDir d;
  const std::string good = WriteScene(d, "good", {Ceiling(0, 1, 0, 1, 1)}, {Vec3(1.0)});
  const std::string pts = WritePoints(d, "p.json", {{Vec3(0.0), Vec3(0, 0, 1)}});
  const auto expect_error = [&](const std::string& args, const std::vector<std::string>& parts) {
    const Result r = RunCli(d, args);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_TRUE(r.out.empty()) << args << ": " << r.out;
    for (const std::string& p : parts) {
      EXPECT_NE(r.err.find(p), std::string::npos)
          << args << ": stderr lacks '" << p << "': " << r.err;
    }
  };
  const std::string missing = d.Path("missing.obj");
  expect_error("irradiance " + Quote(missing) + " --points " + Quote(pts),
               {missing, "cannot open"});
  const std::string malformed = d.Write("malformed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  expect_error("irradiance " + Quote(malformed) + " --points " + Quote(pts),
               {"malformed.obj:4:", "malformed face"});
  const std::string nan = d.Write("nan.obj", "v 0 0 1\nv 0 1 1\nv nan 0 1\nf 1 2 3\n");
  expect_error("irradiance " + Quote(nan) + " --points " + Quote(pts),
               {"nan.obj:3:", "not finite"});
  const std::string bent = d.Write("bent.obj", "v 0 0 1\nv 1 0 1\nv 1 1 1.2\nv 0 1 1\nf 1 2 3 4\n");
  expect_error("irradiance " + Quote(bent) + " --points " + Quote(pts),
               {"bent.obj:5:", "face 0", "not planar"});
  const auto bad_points = [&](const std::string& name, const std::string& text,
                              const std::string& why) {
    const std::string p = d.Write(name, text);
    expect_error("irradiance " + Quote(good) + " --points " + Quote(p), {p, why});
  };
  bad_points("syntax.json", "[{\"p\":[0,0,0],\"n\":[0,0,1]", "invalid JSON");
  bad_points("object.json", "{\"p\":[0,0,0]}", "expected an array");
  bad_points("missing_n.json", "[{\"p\":[0,0,0]}]", "point 0: missing \"n\"");
  bad_points("short_p.json", "[{\"p\":[0,0,0],\"n\":[0,0,1]},{\"p\":[0,0],\"n\":[0,0,1]}]",
             "point 1: \"p\" must be an array of 3 numbers");
  bad_points("zero_n.json", "[{\"p\":[0,0,0],\"n\":[0,0,0]}]", "point 0: \"n\" is zero");
  bad_points("string.json", "[{\"p\":[0,\"a\",0],\"n\":[0,0,1]}]", "must be an array of 3 numbers");
  bad_points("key.json", "[{\"p\":[0,0,0],\"n\":[0,0,1],\"normal\":1}]", "unknown key");
  bad_points("huge.json", "[{\"p\":[0,0,1e400],\"n\":[0,0,1]}]", "");
  expect_error("irradiance " + Quote(good) + " --points " + Quote(d.Path("none.json")),
               {"none.json", "no such file"});
  expect_error("irradiance " + Quote(good) + " --points " + Quote(pts) + " --bogus", {"--bogus"});
  expect_error("irradiance " + Quote(good), {"--points"});
  // Sources LoadScene refuses, naming them.
  const std::string ply = d.Write("mesh.ply", "ply\n");
  expect_error("irradiance " + Quote(ply) + " --points " + Quote(pts),
               {ply, "unknown scene format"});
  expect_error("irradiance " + Quote(d.Path("")) + " --points " + Quote(pts), {"folder"});
  expect_error("irradiance builtin:nothing --points " + Quote(pts),
               {"bad-option", "unknown built-in scene 'nothing'"});
  // Good input works, and --help documents --direct.
  EXPECT_EQ(RunCli(d, "irradiance " + Quote(good) + " --points " + Quote(pts)).code, 0);
  const Result help = RunCli(d, "irradiance --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("without --direct"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace nusselt::localpass
