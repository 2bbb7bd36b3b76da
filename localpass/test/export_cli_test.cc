// localpass/test/export_cli_test.cc — `nusselt export` and the shared scene arguments
// (scene_args.h): the living room written and read back, --force, SCENE vs --builtin, and the
// shared scenes that need --emitter (cornell-box-mm) and --two-sided (veach-bidir).
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"
#include "nusselt/scene/load.h"
#include "test_files.h"

namespace nusselt::localpass {
namespace {

using cli_test::Quote;
using cli_test::Result;
using cli_test::RunCli;

using scene::test_util::ReadFile;
using scene::test_util::TempDir;

const std::string kScenes = NUSSELT_SCENES_DIR;

// A usage error: CLI11's codes (100 to 127) or the project's 2.
bool IsUsage(int code) { return code == 2 || (code >= 100 && code <= 127); }

TEST(ExportCli, WritesTheLivingRoomAndRefusesToOverwriteWithoutForce) {
  TempDir d;
  const std::string out = d.Path("room");
  const Result r = RunCli(d, "export --builtin living-room --out " + Quote(out));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["obj"], out + "/living-room.obj");
  EXPECT_EQ(j["xml"], out + "/living-room.xml");
  const scene::Scene room = scene::LoadScene("builtin:living-room");
  EXPECT_EQ(j["faces"], room.faces.size());
  const scene::Scene back = scene::LoadScene(j["obj"].get<std::string>());
  ASSERT_EQ(back.faces.size(), room.faces.size());
  for (std::size_t k = 0; k < room.faces.size(); ++k) {
    EXPECT_EQ(back.faces[k].vertices, room.faces[k].vertices) << k;
  }
  EXPECT_TRUE(scene::LoadScene(j["xml"].get<std::string>()).camera.has_value());

  const Result again = RunCli(d, "export --builtin living-room --out " + Quote(out));
  EXPECT_EQ(again.code, 1);
  EXPECT_NE(again.err.find("living-room.obj: exists (give --force"), std::string::npos)
      << again.err;
  EXPECT_TRUE(again.out.empty());
  const Result forced = RunCli(d, "export builtin:living-room --out " + Quote(out) + " --force");
  EXPECT_EQ(forced.code, 0) << forced.err;
}

TEST(ExportCli, SceneOrBuiltinExactlyOnce) {
  TempDir d;
  const std::string tri = d.Write("tri.obj", "v 0 0 1\nv 0 1 1\nv 1 0 1\nf 1 2 3\n");
  const Result both = RunCli(d, "export " + Quote(tri) + " --builtin living-room --out x");
  EXPECT_TRUE(IsUsage(both.code)) << both.code << ": " << both.err;
  EXPECT_TRUE(both.out.empty());
  const Result neither = RunCli(d, "export --out x");
  EXPECT_TRUE(IsUsage(neither.code)) << neither.code << ": " << neither.err;
  const Result no_out = RunCli(d, "export " + Quote(tri));
  EXPECT_TRUE(IsUsage(no_out.code)) << no_out.code << ": " << no_out.err;
  EXPECT_NE(no_out.err.find("--out"), std::string::npos) << no_out.err;
  const Result unknown = RunCli(d, "export --builtin nope --out " + Quote(d.Path("n")));
  EXPECT_EQ(unknown.code, 2);  // bad-option: a usage error (localpass/app/command_line.h)
  EXPECT_NE(unknown.err.find("unknown built-in scene 'nope' (known: living-room)"),
            std::string::npos)
      << unknown.err;
  const Result bad_emitter =
      RunCli(d, "export " + Quote(tri) + " --out " + Quote(d.Path("e")) + " --emitter x=1");
  EXPECT_TRUE(IsUsage(bad_emitter.code)) << bad_emitter.err;
  // A file export: the stem names the files; the options apply (two-sided, an emitter).
  d.Write("tri.mtl", "newmtl m\nKd 0.5 0.5 0.5\n");
  const std::string lit =
      d.Write("lit.obj", "mtllib tri.mtl\nv 0 0 1\nv 0 1 1\nv 1 0 1\nusemtl m\nf 1 2 3\n");
  const Result ok = RunCli(d, "export " + Quote(lit) + " --out " + Quote(d.Path("f")) +
                                  " --emitter m=1,2,3 --two-sided");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const std::string mtl = ReadFile(d.Path("f/lit.mtl"));
  EXPECT_NE(mtl.find("Ke 1 2 3"), std::string::npos) << mtl;
  EXPECT_NE(ReadFile(d.Path("f/lit.xml")).find("twosided"), std::string::npos);
}

// cornell-box-mm's light is given by Ka only: --emitter makes it emit (and its red wall needs
// --allow-non-planar, obj.h). veach-bidir's shell faces outward: --two-sided.
TEST(ExportCli, TheSharedScenesLoadWithTheirDocumentedOptions) {
  const std::string mm = kScenes + "/cornell-box-mm/cornell_box.obj";
  const std::string veach = kScenes + "/veach-bidir/scene.xml";
  if (!std::filesystem::exists(mm) || !std::filesystem::exists(veach)) {
    GTEST_SKIP() << kScenes << ": the shared scenes are not present (NUSSELT_SCENES_DIR)";
  }
  TempDir d;
  const Result plain =
      RunCli(d, "export " + Quote(mm) + " --out " + Quote(d.Path("a")) + " --allow-non-planar");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(ReadFile(d.Path("a/cornell_box.xml")).find("<emitter"), std::string::npos);
  const Result lit = RunCli(d, "export " + Quote(mm) + " --out " + Quote(d.Path("b")) +
                                   " --allow-non-planar --emitter light=20,20,20");
  ASSERT_EQ(lit.code, 0) << lit.err;
  EXPECT_NE(ReadFile(d.Path("b/cornell_box.xml")).find("<emitter type=\"area\">"),
            std::string::npos);
  scene::LoadOptions bent;
  bent.allow_non_planar = true;
  EXPECT_EQ(scene::LoadScene(d.Path("b/cornell_box.obj"), bent).EmitterCount(), 1u);

  const Result v = RunCli(
      d, "export " + Quote(veach) + " --out " + Quote(d.Path("v")) + " --two-sided --name veach");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.err.find("warning:"), std::string::npos);  // the non-diffuse BSDFs
  const scene::Scene back = scene::LoadScene(d.Path("v/veach.xml"));
  EXPECT_EQ(back.faces.size(), 11542u);
  EXPECT_EQ(back.EmitterCount(), 2u);
  for (const scene::Material& m : back.materials) EXPECT_TRUE(m.two_sided) << m.name;
  EXPECT_TRUE(back.camera.has_value());
}

}  // namespace
}  // namespace nusselt::localpass
