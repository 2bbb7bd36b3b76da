// localpass/test/cli_errors_test.cc — every mistake a user makes at the command line, one row of
// a table each: the built `nusselt` is run on a folder of fixtures and must exit with the row's
// status (localpass/app/command_line.h: 0 success, 1 bad input, 2 usage) and print on stderr a
// message matching the row's regex (naming the file, the line where there is one, and the
// reason). Every failing row must also:
//   - print nothing on stdout (nothing that looks like a result);
//   - print its message in the project's form, "nusselt: error: CODE: ..." (after the loader's
//     "nusselt: warning: ..." lines, if any), never CLI11's own text
//     ("Run with --help") or an "internal" error;
//   - leave the fixture folder exactly as it was (no partial output, no temporary left behind).
//
// ## Adding a row (one line)
//
//   {"radiosity_no_faces", "radiosity @D@/empty.obj --out @D@/r", 1, R"(@D@/empty\.obj: no
//   faces)"},
//
// - name: the test's name (ctest: CliErrors/CliTable.Row/NAME); letters, digits and '_'.
// - args: the command line after `nusselt`, split at spaces (fixture paths have none).
// - status: the expected exit status.
// - regex: ECMAScript (std::regex), searched in stderr; '.' in file names needs "\.".
// In both, @D@ stands for the fixture folder. A row may use any file of kFixtures; a new fixture
// is one more line there ({path, content}, or {path, nullptr} for a folder). Rows with status 0
// (a warning, not an error) check only the status and stderr.
#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <regex>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

extern char** environ;

namespace nusselt::localpass {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  const char* path;     // relative to the fixture folder
  const char* content;  // nullptr: a folder
};

// The files every row can name. Folders before the files inside them.
const Fixture kFixtures[] = {
    {"tri.obj", "v 0 0 1\nv 0 1 1\nv 1 0 1\nf 1 2 3\n"},
    {"p.json", "[{\"p\": [0.25, 0.25, 0], \"n\": [0, 0, 1]}]\n"},
    {"file.txt", "a regular file\n"},
    {"folder", nullptr},
    {"folder.obj", nullptr},
    {"empty.obj", ""},
    {"nofaces.obj", "# vertices only\nv 0 0 0\nv 1 0 0\n"},
    {"m.mtl", nullptr},
    {"mtldir.obj", "mtllib m.mtl\nv 0 0 1\nv 0 1 1\nv 1 0 1\nusemtl a\nf 1 2 3\n"},
    {"truncated.json", "[{\"p\": [0.25, 0.25, 0],\n \"n\": [0, 0"},
    {"empty.json", ""},
    {"badvalue.json", "[{\"p\": [0, 0, 0], \"n\": [0, 0, 1]},\n {\"p\": [0, 0, x]}]\n"},
    {"occupied", nullptr},
    {"occupied/demo-orient.png", nullptr},
};

struct Row {
  const char* name;
  const char* args;
  int status;
  const char* regex;
};

// For gtest's messages: the row as a command line.
void PrintTo(const Row& row, std::ostream* os) {
  *os << "nusselt " << row.args << " (status " << row.status << ")";
}

// The table (see "Adding a row" above).
const Row kRows[] = {
    // The command line itself: status 2, the reason and a usage line.
    {"no_subcommand", "", 2,
     R"(bad-option: a subcommand is required\nsubcommands: demo, irradiance[a-z, ]*\n)"},
    {"unknown_subcommand", "frobnicate", 2,
     R"(^nusselt: error: bad-option: unknown subcommand 'frobnicate'\nsubcommands: demo, irradiance[a-z, ]*\nusage: nusselt SUBCOMMAND)"},
    {"unknown_top_option", "--frobnicate", 2, R"(bad-option: unknown option '--frobnicate')"},
    {"unknown_option", "irradiance @D@/tri.obj --points @D@/p.json --bogus", 2,
     R"(bad-option: .*--bogus\nusage: nusselt irradiance \(SCENE \| --builtin NAME\) --points POINTS\.json \[OPTIONS\])"},
    {"missing_points", "irradiance @D@/tri.obj", 2,
     R"(^nusselt: error: bad-option: --points is required\nusage: nusselt irradiance \(SCENE \| --builtin NAME\) --points POINTS\.json \[OPTIONS\]\n)"},
    {"missing_scene", "irradiance --points @D@/p.json", 2,
     R"(bad-option: exactly 1 option from \[scene,--builtin\] is required\nusage: nusselt irradiance \(SCENE \| --builtin NAME\))"},
    {"extra_argument", "irradiance @D@/tri.obj @D@/tri.obj --points @D@/p.json", 2,
     R"(bad-option: .*not expected: @D@/tri\.obj\nusage: nusselt irradiance)"},
    {"bad_number", "irradiance @D@/tri.obj --points @D@/p.json --planarity-tolerance abc", 2,
     R"(bad-option: .*--planarity-tolerance.*abc\nusage: nusselt irradiance)"},
    {"bad_emitter", "irradiance @D@/tri.obj --points @D@/p.json --emitter lamp", 2,
     R"(bad-option: --emitter: 'lamp' is not MATERIAL=R,G,B\nusage: nusselt irradiance)"},
    {"demo_extra_argument", "demo extra", 2,
     R"(bad-option: .*extra\nusage: nusselt demo \[OPTIONS\])"},

    // irradiance: the scene.
    {"scene_folder", "irradiance @D@/folder --points @D@/p.json", 1,
     R"(^nusselt: error: bad-file: @D@/folder: is a folder, not a scene file)"},
    {"scene_folder_obj", "irradiance @D@/folder.obj --points @D@/p.json", 1,
     R"(^nusselt: error: bad-file: @D@/folder\.obj: is a folder, not an OBJ file)"},
    {"scene_missing", "irradiance @D@/missing.obj --points @D@/p.json", 1,
     R"(bad-file: @D@/missing\.obj: cannot open the file \(No such file or directory\))"},
    {"scene_below_a_file", "irradiance @D@/file.txt/s.obj --points @D@/p.json", 1,
     R"(bad-file: @D@/file\.txt/s\.obj: cannot open the file \(Not a directory\))"},
    {"scene_unknown_format", "irradiance @D@/file.txt --points @D@/p.json", 1,
     R"(bad-file: @D@/file\.txt: unknown scene format '\.txt')"},
    {"mtllib_folder", "irradiance @D@/mtldir.obj --points @D@/p.json", 1,
     R"(^nusselt: error: bad-file: @D@/mtldir\.obj:1: material library '@D@/m\.mtl' is a folder)"},
    {"empty_obj", "irradiance @D@/empty.obj --points @D@/p.json --direct", 0,
     R"(^nusselt: warning: @D@/empty\.obj: no faces\n$)"},
    {"obj_without_faces", "irradiance @D@/nofaces.obj --points @D@/p.json --direct", 0,
     R"(^nusselt: warning: @D@/nofaces\.obj: no faces\n$)"},

    // irradiance: the points file.
    {"points_folder", "irradiance @D@/tri.obj --points @D@/folder", 1,
     R"(^nusselt: error: bad-file: @D@/folder: is a folder, not a points file)"},
    {"points_missing", "irradiance @D@/tri.obj --points @D@/missing.json", 1,
     R"(bad-file: @D@/missing\.json: no such file\n)"},
    {"points_missing_folder", "irradiance @D@/tri.obj --points @D@/gone/p.json", 1,
     R"(bad-file: @D@/gone/p\.json: no such file \(no such folder '@D@/gone'\))"},
    {"points_below_a_file", "irradiance @D@/tri.obj --points @D@/file.txt/p.json", 1,
     R"(bad-file: @D@/file\.txt/p\.json: no such file \('@D@/file\.txt' is a file, not a folder\))"},
    {"points_truncated", "irradiance @D@/tri.obj --points @D@/truncated.json", 1,
     R"(bad-file: @D@/truncated\.json:2: invalid JSON: the file ends in the middle)"},
    {"points_empty", "irradiance @D@/tri.obj --points @D@/empty.json", 1,
     R"(bad-file: @D@/empty\.json: the file is empty)"},
    {"points_bad_value", "irradiance @D@/tri.obj --points @D@/badvalue.json", 1,
     R"(bad-file: @D@/badvalue\.json:2: invalid JSON at column [0-9]+: )"},
    {"points_not_points", "irradiance @D@/tri.obj --points @D@/tri.obj", 1,
     R"(bad-file: @D@/tri\.obj:1: invalid JSON at column 1: )"},

    // irradiance: the gather's options (irradiance_command.h), usage errors before any work.
    {"irradiance_negative_tolerance", "irradiance @D@/tri.obj --points @D@/p.json --tolerance -1",
     2,
     R"(^nusselt: error: bad-option: --tolerance must be finite and >= 0, not -1\nusage: nusselt irradiance)"},
    {"irradiance_nan_tolerance", "irradiance @D@/tri.obj --points @D@/p.json --tolerance nan", 2,
     R"(^nusselt: error: bad-option: --tolerance must be finite and >= 0, not nan\n)"},
    {"irradiance_inf_tolerance", "irradiance @D@/tri.obj --points @D@/p.json --tolerance inf", 2,
     R"(^nusselt: error: bad-option: --tolerance must be finite and >= 0, not inf\n)"},
    {"irradiance_text_tolerance", "irradiance @D@/tri.obj --points @D@/p.json --tolerance big", 2,
     R"(^nusselt: error: bad-option: .*--tolerance.*big\nusage: nusselt irradiance)"},
    {"irradiance_bad_bound", "irradiance @D@/tri.obj --points @D@/p.json --bound eq9", 2,
     R"(^nusselt: error: bad-option: --bound: eq9 not in \{eq7,eq8,conservative\}\n)"},
    {"irradiance_bad_stop", "irradiance @D@/tri.obj --points @D@/p.json --stop never", 2,
     R"(^nusselt: error: bad-option: --stop: never not in \{paper,guaranteed\}\n)"},
    {"irradiance_brute_force_tolerance",
     "irradiance @D@/tri.obj --points @D@/p.json --brute-force --tolerance 0.2", 2,
     R"(^nusselt: error: bad-option: --tolerance applies to the octree pass, not --brute-force\n)"},
    {"irradiance_brute_force_bound",
     "irradiance @D@/tri.obj --points @D@/p.json --brute-force --bound eq8", 2,
     R"(^nusselt: error: bad-option: --bound applies to the octree pass, not --brute-force\n)"},
    {"irradiance_brute_force_stop",
     "irradiance @D@/tri.obj --points @D@/p.json --brute-force --stop paper", 2,
     R"(^nusselt: error: bad-option: --stop applies to the octree pass, not --brute-force\n)"},
    {"irradiance_fragments_need_brute_force",
     "irradiance @D@/tri.obj --points @D@/p.json --fragments", 2,
     R"(^nusselt: error: bad-option: --fragments needs --brute-force\n)"},
    {"irradiance_cull_needs_brute_force",
     "irradiance @D@/tri.obj --points @D@/p.json --cull-backfaces", 2,
     R"(^nusselt: error: bad-option: --cull-backfaces needs --brute-force\n)"},
    {"irradiance_direct_and_solution",
     "irradiance @D@/tri.obj --points @D@/p.json --direct --solution @D@/file.txt", 2,
     R"(^nusselt: error: bad-option: --direct and --solution exclude each other\n)"},
    {"irradiance_solution_missing",
     "irradiance @D@/tri.obj --points @D@/p.json --solution @D@/s.json", 1,
     R"(^nusselt: error: bad-file: @D@/s\.json: no such file\n$)"},
    {"irradiance_solution_folder",
     "irradiance @D@/tri.obj --points @D@/p.json --solution @D@/folder", 1,
     R"(^nusselt: error: bad-file: @D@/folder: is a folder, not a solution file)"},
    {"irradiance_solution_not_json",
     "irradiance @D@/tri.obj --points @D@/p.json --solution @D@/file.txt", 1,
     R"(^nusselt: error: bad-file: @D@/file\.txt: not JSON)"},
    {"irradiance_no_emitter", "irradiance @D@/tri.obj --points @D@/p.json", 1,
     R"(^nusselt: error: precondition: no emitter: )"},

    // info, radiosity (their own rows: scene_args.h, radiosity_command.h).
    {"info_scene_folder", "info @D@/folder.obj", 1,
     R"(^nusselt: error: bad-file: @D@/folder\.obj: is a folder, not an OBJ file)"},
    {"radiosity_scene_missing", "radiosity @D@/missing.obj --out @D@/s.json", 1,
     R"(bad-file: @D@/missing\.obj: cannot open the file)"},
    {"radiosity_missing_out", "radiosity @D@/tri.obj", 2,
     R"(^nusselt: error: bad-option: --out is required\nusage: nusselt radiosity \(SCENE \| --builtin NAME\) --out SOLUTION\.json \[OPTIONS\]\n)"},

    {"radiosity_no_faces", "radiosity @D@/empty.obj --out @D@/s.json", 1,
     R"(@D@/empty\.obj: no faces \(nusselt radiosity needs at least one\))"},
    {"radiosity_out_is_a_folder", "radiosity @D@/tri.obj --out @D@/folder", 1,
     R"(^nusselt: error: bad-file: @D@/folder: is a folder, not replaced\n$)"},
    {"radiosity_out_below_a_file", "radiosity @D@/tri.obj --out @D@/file.txt/s.json", 1,
     R"(^nusselt: error: bad-file: @D@/file\.txt: is a file, not a folder\n$)"},

    // render, merge (render_command.h).
    {"render_missing_out", "render @D@/tri.obj", 2,
     R"(^nusselt: error: bad-option: --out is required\nusage: nusselt render \(SCENE \| --builtin NAME\) --out PREFIX \[OPTIONS\])"},
    {"render_out_folder_missing", "render @D@/tri.obj --out @D@/gone/r", 1,
     R"(^nusselt: error: bad-file: @D@/gone/r: the output folder '@D@/gone' does not exist\n$)"},
    {"render_out_below_a_file", "render @D@/tri.obj --out @D@/file.txt/r", 1,
     R"(^nusselt: error: bad-file: @D@/file\.txt: is a file, not a folder\n$)"},
    {"render_output_is_a_folder", "render @D@/tri.obj --out @D@/occupied/demo-orient", 1,
     R"(^nusselt: error: bad-file: @D@/occupied/demo-orient\.png: is a folder, not replaced\n$)"},
    {"render_no_faces", "render @D@/empty.obj --out @D@/r", 1,
     R"(@D@/empty\.obj: no faces \(nusselt render needs at least one\))"},
    {"render_scene_folder", "render @D@/folder.obj --out @D@/r", 1,
     R"(^nusselt: error: bad-file: @D@/folder\.obj: is a folder, not an OBJ file)"},
    {"render_bad_tolerance", "render @D@/tri.obj --out @D@/r --tolerance -1", 2,
     R"(bad-option: --tolerance must be finite and >= 0\nusage: nusselt render)"},
    {"render_tile_out_of_range", "render @D@/tri.obj --out @D@/r --tile 4/3", 2,
     R"(bad-option: --tile: 4/3 is out of range)"},
    {"render_zero_up", "render @D@/tri.obj --out @D@/r --camera 0,0,0,0,0,1,0,0,0,45", 2,
     R"(bad-option: camera: the up vector is zero\nusage: nusselt render)"},
    {"merge_tile_missing", "merge @D@/missing.tile1of2.json", 1,
     R"(^nusselt: error: bad-file: @D@/missing\.tile1of2\.json: cannot open the tile file)"},
    {"merge_not_a_tile", "merge @D@/file.txt", 1,
     R"(^nusselt: error: bad-file: @D@/file\.txt: not a tile file \(invalid JSON\))"},

    // export --out.
    {"export_out_is_a_file", "export @D@/tri.obj --out @D@/file.txt", 1,
     R"(^nusselt: error: bad-file: @D@/file\.txt: is a file, not a folder\n$)"},

    // demo --out.
    {"demo_out_is_a_file", "demo --out @D@/file.txt", 1,
     R"(^nusselt: error: bad-file: @D@/file\.txt: is a file, not a folder\n$)"},
    {"demo_out_uncreatable", "demo --out @D@/file.txt/sub", 1,
     R"(^nusselt: error: bad-file: @D@/file\.txt/sub: cannot create the folder \('@D@/file\.txt' is a file, not a folder\)\n$)"},
    {"demo_output_is_a_folder", "demo --out @D@/occupied", 1,
     R"(^nusselt: error: bad-file: @D@/occupied/demo-orient\.png: is a folder, not replaced\n$)"},
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

std::string RegexEscape(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (std::string_view("\\^$.|?*+()[]{}").find(c) != std::string_view::npos) r += '\\';
    r += c;
  }
  return r;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A folder from mkdtemp, removed at destruction.
class Scratch {
 public:
  Scratch() {
    std::string t = (fs::temp_directory_path() / "nusselt-cli-XXXXXX").string();
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = t;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Every entry below `dir` with its type and size: what a failed command must leave unchanged.
std::string Listing(const fs::path& dir) {
  std::ostringstream out;
  std::vector<std::string> lines;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    std::string line = fs::relative(e.path(), dir).string();
    if (e.is_directory()) {
      line += "/";
    } else {
      line += ' ';
      line += std::to_string(e.file_size());
    }
    lines.push_back(line);
  }
  std::sort(lines.begin(), lines.end());
  for (const std::string& l : lines) out << l << "\n";
  return out.str();
}

struct CliRun {
  int status = -1;
  std::string out, err;
};

// Runs `nusselt args...` without a shell, stdout and stderr to files in `scratch`.
CliRun RunCli(const std::vector<std::string>& args, const fs::path& scratch) {
  const std::string out = (scratch / "stdout").string(), err = (scratch / "stderr").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> owned = {NUSSELT_CLI};
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  CliRun r;
  if (posix_spawn(&pid, NUSSELT_CLI, &actions, nullptr, argv.data(), environ) == 0) {
    int status = 0;
    if (::waitpid(pid, &status, 0) == pid) {
      r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
  }
  posix_spawn_file_actions_destroy(&actions);
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}

class CliTable : public ::testing::TestWithParam<Row> {};

TEST_P(CliTable, Row) {
  const Row& row = GetParam();
  Scratch fixtures, scratch;
  const fs::path& d = fixtures.path();
  for (const Fixture& f : kFixtures) {
    if (f.content == nullptr) {
      fs::create_directories(d / f.path);
    } else {
      std::ofstream(d / f.path, std::ios::binary) << f.content;
    }
  }
  const std::string before = Listing(d);

  std::vector<std::string> args;
  std::istringstream words(Replace(row.args, "@D@", d.string()));
  for (std::string w; words >> w;) args.push_back(w);
  const CliRun r = RunCli(args, scratch.path());
  const std::string pattern = Replace(row.regex, "@D@", RegexEscape(d.string()));
  const std::string shown = std::string("nusselt ") + row.args + "\n(@D@ = " + d.string() +
                            ")\n--- exit status " + std::to_string(r.status) + "\n--- stdout\n" +
                            r.out + "\n--- stderr\n" + r.err;

  EXPECT_EQ(r.status, row.status) << shown;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(pattern)))
      << "stderr does not match\n  " << pattern << "\n"
      << shown;
  EXPECT_EQ(r.err.find("internal"), std::string::npos) << shown;
  if (row.status != 0) {
    EXPECT_EQ(r.out, "") << "a failed command printed on stdout\n" << shown;
    // The error comes first, or after the loader's warnings ("nusselt: warning: ..." lines).
    std::size_t at = 0;
    while (r.err.compare(at, 17, "nusselt: warning:") == 0) at = r.err.find('\n', at) + 1;
    EXPECT_EQ(r.err.compare(at, 16, "nusselt: error: "), 0) << shown;
    EXPECT_EQ(r.err.find("Run with --help"), std::string::npos) << shown;
    EXPECT_EQ(Listing(d), before) << "a failed command changed the fixture folder\n" << shown;
  }
}

INSTANTIATE_TEST_SUITE_P(CliErrors, CliTable, ::testing::ValuesIn(kRows),
                         [](const ::testing::TestParamInfo<Row>& p) {
                           return std::string(p.param.name);
                         });

}  // namespace
}  // namespace nusselt::localpass
