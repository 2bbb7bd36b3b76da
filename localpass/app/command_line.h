// localpass/app/command_line.h — the exit statuses of `nusselt` and the one form of its error
// messages, the same for every subcommand (README "Exit status").
//
//   0  success (also --help and --version)
//   1  bad input or a failed check: a file that is missing, a folder, malformed, unwritable
//      (nusselt::Error, "nusselt: error: bad-file: PATH:LINE: reason"), input the library refuses,
//      a self-check that fails (the command prints why)
//   2  usage: an unknown subcommand or option, a missing required argument, an option value that
//      does not parse or that the command cannot use (nusselt::Error kBadOption), printed as
//      "nusselt: error: bad-option: reason" followed by the subcommand's usage line
//
// CLI11's own exit codes (100 and up) never leave the program. An exception that is not a
// nusselt::Error is a bug: "nusselt: internal error: ..." with status 1.
#pragma once

#include <functional>
#include <optional>

#include <CLI/CLI.hpp>

namespace nusselt::app {

inline constexpr int kExitSuccess = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

// Parses the command line into `app`. Returns nullopt when the parsed subcommand is to run;
// otherwise the exit status to return at once, after printing: the help or the version (status
// 0, on stdout), or a usage error (status 2, on stderr) — "unknown subcommand 'X'" with the list
// of subcommands, or CLI11's reason in the project's form — with the usage line of the
// subcommand concerned, "usage: nusselt irradiance (SCENE | --builtin NAME) --points POINTS.json
// [OPTIONS]" (positionals, option groups requiring one of theirs, required options, then
// [OPTIONS] for the rest), built from `app` itself, so a new subcommand needs nothing here.
std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv);

// Runs `command` (the parsed subcommand's body; it returns its exit status) and maps what it
// throws to the exit statuses above, printing the message on stderr (and, for kBadOption, the
// usage line of the parsed subcommand).
int RunCommand(const CLI::App& app, const std::function<int()>& command);

}  // namespace nusselt::app
