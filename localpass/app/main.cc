// localpass/app/main.cc — the `nusselt` command line.
//
//   nusselt demo [--out DIR] [--json]   naive vs exact orientation on a near-degenerate grid
//   nusselt --version | --help
//
// Exit status: 0 on success; 1 on an error (bad input, unwritable file: the message names it and
// its nusselt::ErrorCode) or a failed self-check; CLI11's non-zero codes for unknown or malformed
// options.
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "orient_demo.h"

#ifndef NUSSELT_VERSION
#define NUSSELT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"nusselt: exact and error-bounded local illumination on robust spherical geometry",
               "nusselt"};
  app.set_version_flag("--version", std::string("nusselt ") + NUSSELT_VERSION);
  app.require_subcommand(1);

  nusselt::app::OrientDemoOptions demo;
  CLI::App* demo_command = app.add_subcommand(
      "demo",
      "Naive double vs exact orientation on a near-degenerate grid of ulp steps; "
      "writes demo-orient.png");
  demo_command->add_option("--out", demo.out_dir, "Folder for demo-orient.png (created if missing)")
      ->type_name("DIR")
      ->capture_default_str();
  demo_command->add_flag("--json", demo.json, "Print the summary as one JSON object");

  CLI11_PARSE(app, argc, argv);

  try {
    if (*demo_command) return nusselt::app::RunOrientDemo(demo);
  } catch (const std::exception& e) {
    // nusselt::Error's message starts with its code name ("bad-file: ...").
    std::fprintf(stderr, "nusselt: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
