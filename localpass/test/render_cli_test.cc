// localpass/test/render_cli_test.cc — `nusselt render` and `nusselt merge` end to end on a small
// OBJ room: bands merged equal one run byte for byte; the exact pass over the octree equals
// `nusselt irradiance --brute-force`-style brute force (the irradiance command) at every pixel's
// point to 1e-12; the guaranteed error-bounded pass stays within T of the exact render at
// every pixel; bad input fails with a message and leaves no output file.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "nusselt/localpass/image.h"
#include "nusselt/octree/radiosity.h"
#include "nusselt/octree/solution.h"
#include "nusselt/scene/load.h"
#include "test_files.h"

namespace nusselt::localpass {
namespace {

using cli_test::Quote;
using cli_test::Result;
using cli_test::RunCli;

using scene::test_util::ReadFile;
using scene::test_util::TempDir;

std::string Q(const std::string& s) { return "'" + s + "'"; }

// A closed room [0,2] x [0,2] x [0,2] (faces towards the inside), a block on the floor that
// hides part of the room from part of the floor, and a lamp under the ceiling.
std::string WriteRoom(const TempDir& d, const std::string& name, double lamp = 4.0) {
  std::ostringstream obj, mtl;
  mtl << "newmtl wall\nKd 0.6 0.55 0.5\nnewmtl lamp\nKd 0 0 0\nKe " << lamp << " " << lamp << " "
      << lamp * 0.8 << "\nnewmtl wood\nKd 0.5 0.3 0.1\n";
  obj << "mtllib " << name << ".mtl\n";
  int base = 0;
  const auto quad = [&](const char* m, std::vector<std::array<double, 3>> v) {
    for (const auto& p : v) obj << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
    obj << "usemtl " << m << "\nf " << base + 1 << " " << base + 2 << " " << base + 3 << " "
        << base + 4 << "\n";
    base += 4;
  };
  // Room, counter-clockwise seen from inside.
  quad("wall", {{0, 0, 0}, {0, 0, 2}, {2, 0, 2}, {2, 0, 0}});  // floor y = 0 (normal +y)
  quad("wall", {{0, 2, 0}, {2, 2, 0}, {2, 2, 2}, {0, 2, 2}});  // ceiling (normal -y)
  quad("wall", {{0, 0, 0}, {0, 2, 0}, {0, 2, 2}, {0, 0, 2}});  // x = 0 (normal +x)
  quad("wall", {{2, 0, 0}, {2, 0, 2}, {2, 2, 2}, {2, 2, 0}});  // x = 2 (normal -x)
  quad("wall", {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}});  // z = 0 (normal +z)
  quad("wall", {{0, 0, 2}, {0, 2, 2}, {2, 2, 2}, {2, 0, 2}});  // z = 2 (normal -z)
  // Lamp facing down just under the ceiling.
  quad("lamp", {{0.75, 1.98, 0.75}, {1.25, 1.98, 0.75}, {1.25, 1.98, 1.25}, {0.75, 1.98, 1.25}});
  // A block [0.3, 0.9] x [0, 0.8] x [0.3, 0.9] seen from outside (its bottom on the floor).
  quad("wood", {{0.3, 0.8, 0.3}, {0.3, 0.8, 0.9}, {0.9, 0.8, 0.9}, {0.9, 0.8, 0.3}});  // top
  quad("wood", {{0.3, 0, 0.3}, {0.3, 0.8, 0.3}, {0.9, 0.8, 0.3}, {0.9, 0, 0.3}});      // z = 0.3
  quad("wood", {{0.3, 0, 0.9}, {0.9, 0, 0.9}, {0.9, 0.8, 0.9}, {0.3, 0.8, 0.9}});      // z = 0.9
  quad("wood", {{0.3, 0, 0.3}, {0.3, 0, 0.9}, {0.3, 0.8, 0.9}, {0.3, 0.8, 0.3}});      // x = 0.3
  quad("wood", {{0.9, 0, 0.3}, {0.9, 0.8, 0.3}, {0.9, 0.8, 0.9}, {0.9, 0, 0.9}});      // x = 0.9
  d.Write(name + ".mtl", mtl.str());
  return d.Write(name + ".obj", obj.str());
}

const std::string kCamera = "--camera 1.8,1.6,1.9,0.6,0.3,0.2,0,1,0,70";
const std::string kOctree = "--max-patch-size 0.6 --energy-threshold 0.5 --max-level 4";

std::vector<std::string> Files(const TempDir& d) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(d.Path(""))) {
    out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(RenderCli, TilesMergeToTheSingleRunBytes) {
  TempDir d;
  const std::string room = WriteRoom(d, "room");
  const std::string common = Q(room) + " " + kCamera + " " + kOctree +
                             " --width 10 --height 8 --direct --tolerance 0.3 --write-points";
  Result r = RunCli(d, "render " + common + " --out " + Q(d.Path("one")) + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  for (int k = 1; k <= 3; ++k) {
    r = RunCli(d, "render " + common + " --out " + Q(d.Path("band")) + " --threads 1 --tile " +
                      std::to_string(k) + "/3");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  r = RunCli(d, "merge " + Q(d.Path("band.tile1of3.json")) + " " + Q(d.Path("band.tile3of3.json")) +
                    " " + Q(d.Path("band.tile2of3.json")));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* ext : {".pfm", ".irradiance.pfm", ".png", ".patches.png", ".points.json"}) {
    const std::string a = ReadFile(d.Path(std::string("one") + ext));
    const std::string b = ReadFile(d.Path(std::string("band") + ext));
    EXPECT_FALSE(a.empty()) << ext;
    EXPECT_TRUE(a == b) << ext << " of the merged bands differs from the single run";
  }
  // A missing band, a band given twice, a band of another render: refused.
  r = RunCli(d, "merge " + Q(d.Path("band.tile1of3.json")) + " " + Q(d.Path("band.tile2of3.json")));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("band 3 of 3 is missing"), std::string::npos) << r.err;
  r = RunCli(d, "merge " + Q(d.Path("band.tile1of3.json")) + " " + Q(d.Path("band.tile1of3.json")));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("given twice"), std::string::npos) << r.err;
  r = RunCli(d, "render " + common + " --exposure 1 --out " + Q(d.Path("other")) + " --tile 2/3");
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunCli(d, "merge " + Q(d.Path("band.tile1of3.json")) + " " +
                    Q(d.Path("other.tile2of3.json")) + " " + Q(d.Path("band.tile3of3.json")) +
                    " --out " + Q(d.Path("mixed")));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("another render"), std::string::npos) << r.err;
}

// The exact pass over the octree (tolerance 0) at every pixel's point equals the brute force of
// `nusselt irradiance --direct` over the scene's faces at the same p, n, to 1e-12 relative; the
// irradiance PFM holds the same H rounded to float.
TEST(RenderCli, ExactPassEqualsBruteForceAtEveryPixel) {
  TempDir d;
  const std::string room = WriteRoom(d, "room");
  Result r = RunCli(d, "render " + Q(room) + " " + kCamera + " " + kOctree +
                           " --width 9 --height 7 --direct --tolerance 0 --write-points --out " +
                           Q(d.Path("exact")));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json pts = nlohmann::json::parse(ReadFile(d.Path("exact.points.json")));
  ASSERT_GT(pts.size(), 40u);
  nlohmann::json query = nlohmann::json::array();
  for (const auto& p : pts) query.push_back({{"p", p["p"]}, {"n", p["n"]}});
  d.Write("query.json", query.dump());
  r = RunCli(d, "irradiance " + Q(room) + " --direct --points " + Q(d.Path("query.json")));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json brute = nlohmann::json::parse(r.out)["points"];
  ASSERT_EQ(brute.size(), pts.size());
  const RgbImage h = ReadPfm(d.Path("exact.irradiance.pfm"));
  std::size_t lit = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int col = pts[i]["pixel"][0], row = pts[i]["pixel"][1];
    for (int k = 0; k < 3; ++k) {
      const double got = pts[i]["H"][k], want = brute[i]["H"][k];
      EXPECT_NEAR(got, want, 1e-12 * std::fabs(want)) << "pixel " << col << "," << row;
      EXPECT_EQ(h.at(col, row)[k], static_cast<double>(static_cast<float>(got)));
      if (want > 0.0) ++lit;
    }
  }
  EXPECT_GT(lit, 60u);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(d.Path("exact.json")));
  for (const char* key : {"width", "height", "polygons", "patches", "voxels", "seconds",
                          "seconds_per_pixel", "patches_projected_mean", "patches_projected_max",
                          "fully_covered_fraction", "bound_tightness", "bound_violations"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["gather"], "exact");
}

// The guaranteed rule with the conservative bound: every pixel's H within T of the exact
// render's (bounded_gather.h), no bound exceeded. The global pass runs here (no --direct).
TEST(RenderCli, GuaranteedPassIsWithinToleranceOfExact) {
  TempDir d;
  const std::string room = WriteRoom(d, "room");
  const std::string common = Q(room) + " " + kCamera + " " + kOctree + " --width 9 --height 7";
  Result r = RunCli(d, "render " + common + " --tolerance 0 --out " + Q(d.Path("exact")));
  ASSERT_EQ(r.code, 0) << r.err;
  const double t = 0.4;
  r = RunCli(d, "render " + common +
                    " --tolerance 0.4 --bound conservative --stop guaranteed --out " +
                    Q(d.Path("tol")));
  ASSERT_EQ(r.code, 0) << r.err;
  const RgbImage a = ReadPfm(d.Path("exact.irradiance.pfm"));
  const RgbImage b = ReadPfm(d.Path("tol.irradiance.pfm"));
  double worst = 0.0;
  for (int row = 0; row < a.height(); ++row) {
    for (int col = 0; col < a.width(); ++col) {
      for (int k = 0; k < 3; ++k) {
        const double e = a.at(col, row)[k], g = b.at(col, row)[k];
        // T plus float rounding of both PFM values.
        EXPECT_LE(std::fabs(g - e), (t + 1e-6) * e) << "pixel " << col << "," << row;
        if (e > 0.0) worst = std::max(worst, std::fabs(g - e) / e);
      }
    }
  }
  const nlohmann::json s = nlohmann::json::parse(ReadFile(d.Path("tol.json")));
  EXPECT_EQ(s["bound_violations"], 0);
  EXPECT_EQ(s["gather"], "bounded");
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(RenderCli, BadInputFailsAndLeavesNoFiles) {
  TempDir d;
  const std::string room = WriteRoom(d, "room");
  const std::string base = "render " + Q(room) + " " + kOctree + " --width 4 --height 3 --direct ";
  const std::vector<std::string> before = Files(d);
  struct Case {
    std::string args;
    int code;  // 2: a usage error (bad option), 1: bad input; 109: any non-zero status
    std::string message;
  };
  const std::vector<Case> cases = {
      {kCamera + " --no-such-option --out " + Q(d.Path("x")), 109, "--no-such-option"},
      {kCamera + " --tolerance -0.1 --out " + Q(d.Path("x")), 2, "--tolerance"},
      {kCamera + " --tolerance nan --out " + Q(d.Path("x")), 109, "--tolerance"},
      {kCamera + " --tolerance inf --out " + Q(d.Path("x")), 109, "--tolerance"},
      {kCamera + " --tile 0/3 --out " + Q(d.Path("x")), 2, "out of range"},
      {kCamera + " --tile 4/3 --out " + Q(d.Path("x")), 2, "out of range"},
      {kCamera + " --tile 1/9 --out " + Q(d.Path("x")), 2, "bands for 3 rows"},
      {kCamera + " --tile two --out " + Q(d.Path("x")), 2, "is not K/N"},
      {kCamera + " --out " + Q(d.Path("no-such-folder/x")), 1, "does not exist"},
      {"--camera 1,1,1,1,1,0,0,0,0,60 --out " + Q(d.Path("x")), 2, "up vector is zero"},
      {"--camera 1,1,1,1,1,0,0,0,1,60 --out " + Q(d.Path("x")), 2, "parallel"},
      {"--camera 5,5,5,9,9,9,0,1,0,30 --out " + Q(d.Path("x")), 1, "sees no surface"},
      {"--out " + Q(d.Path("x")), 2, "no camera"},
  };
  for (const Case& c : cases) {
    const Result r = RunCli(d, base + c.args);
    EXPECT_NE(r.code, 0) << c.args;
    if (c.code != 109) {
      EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    }
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(Files(d), before) << c.args << ": files left behind";
  }
}

// A solution made for another scene (the lamp's emission differs) is detected, as is one used
// with other octree parameters.
TEST(RenderCli, ForeignSolutionIsRefused) {
  TempDir d;
  const std::string room = WriteRoom(d, "room");
  const std::string other = WriteRoom(d, "other", 9.0);
  octree::OctreeParams p;
  p.max_patch_size = 0.6;
  p.energy_threshold = 0.5;
  p.max_level = 4;
  const scene::Scene s = scene::LoadScene(other);
  const octree::Octree built = octree::Octree::Build(s, p);
  const octree::RadiositySolution sol = octree::SolveRadiosity(built);
  octree::WriteSolution(d.Path("other.solution.json"), octree::MakeSolution(s, built, sol));
  const std::vector<std::string> before = Files(d);
  Result r = RunCli(d, "render " + Q(room) + " " + kCamera + " --width 4 --height 3 --solution " +
                           Q(d.Path("other.solution.json")) + " --out " + Q(d.Path("x")));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("other.solution.json"), std::string::npos) << r.err;
  EXPECT_EQ(Files(d), before);
  r = RunCli(d, "render " + Q(other) + " " + kCamera +
                    " --width 4 --height 3 --max-level 3 --solution " +
                    Q(d.Path("other.solution.json")) + " --out " + Q(d.Path("x")));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("--max-level"), std::string::npos) << r.err;
  // The right scene and parameters: accepted.
  r = RunCli(d, "render " + Q(other) + " " + kCamera + " --width 4 --height 3 --solution " +
                    Q(d.Path("other.solution.json")) + " --out " + Q(d.Path("ok")));
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
}  // namespace nusselt::localpass
