// localpass/test/cli_run.h — running the built `nusselt` (NUSSELT_CLI) from a test: exit status,
// stdout and stderr of one command line, for the command-line tests of localpass/test/.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "test_files.h"

namespace nusselt::localpass::cli_test {

inline const std::string kCli = NUSSELT_CLI;

struct Result {
  int code = -1;  // the exit status; 128 when the process did not exit normally
  std::string out, err;
};

// Runs `nusselt ARGS` through the shell (ARGS quoted by the caller, see Quote); stdout and stderr
// go through two files in `d`, removed again before returning (so a test can list `d`).
inline Result RunCli(const scene::test_util::TempDir& d, const std::string& args) {
  const std::string out = d.Path("stdout.txt"), err = d.Path("stderr.txt");
  const std::string cmd = "'" + kCli + "' " + args + " > '" + out + "' 2> '" + err + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.out = scene::test_util::ReadFile(out);
  r.err = scene::test_util::ReadFile(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// A path in single quotes for the shell (paths of the tests have no quote in them).
inline std::string Quote(const std::string& s) { return "'" + s + "'"; }

}  // namespace nusselt::localpass::cli_test
