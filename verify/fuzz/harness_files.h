// verify/fuzz/harness_files.h — what the file-reading harnesses (obj_fuzzer, xml_fuzzer) share:
// failing loudly (a harness failure is an abort, so libFuzzer and the replay driver both report
// it), and a per-process temporary folder to write the input's files into.
//
// Each harness defines its name once: `extern const char nusselt::fuzz_support::kHarnessName[]
// = "obj_fuzzer";` (one harness per executable: the fuzzer or its replay driver).
#pragma once

#include <stdlib.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace nusselt::fuzz_support {

extern const char kHarnessName[];

// Prints "HARNESS: what" on stderr and aborts.
[[noreturn]] inline void Fail(const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", kHarnessName, what.c_str());
  std::abort();
}
inline void Expect(bool ok, const std::string& what) {
  if (!ok) Fail(what);
}

// The per-process folder (under the system's temporary folder), removed at exit.
inline const std::filesystem::path& Folder() {
  static const std::filesystem::path dir = [] {
    std::string t =
        (std::filesystem::temp_directory_path() / (std::string(kHarnessName) + ".XXXXXX")).string();
    if (!mkdtemp(t.data())) Fail("cannot create a temporary folder");
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(Folder(), ec);
    });
    return std::filesystem::path(t);
  }();
  return dir;
}

// Writes `bytes` to `p` (replacing it); a failure is a harness failure.
inline void Write(const std::filesystem::path& p, std::string_view bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) Fail("cannot write " + p.string());
}

}  // namespace nusselt::fuzz_support
