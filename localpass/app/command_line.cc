// localpass/app/command_line.cc
#include "command_line.h"

#include <cctype>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "nusselt/robust/error.h"

namespace nusselt::app {
namespace {

// "nusselt irradiance": the names from the root down to `app`.
std::string CommandPath(const CLI::App& app) {
  std::string path = app.get_name();
  for (const CLI::App* a = app.get_parent(); a != nullptr; a = a->get_parent()) {
    path = a->get_name() + " " + path;
  }
  return path;
}

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// How an option appears on a usage line: SCENE (a positional's type name, else its name in
// capitals), --points POINTS.json, --json (a flag).
std::string OptionUsage(const CLI::Option& o) {
  if (o.get_positional()) {
    return o.get_type_name().empty() ? Upper(o.get_name()) : o.get_type_name();
  }
  return o.get_type_name().empty() ? o.get_name() : o.get_name() + " " + o.get_type_name();
}

// "usage: nusselt irradiance (SCENE | --builtin NAME) --points POINTS.json [OPTIONS]": the
// subcommand marker, the positionals ([NAME] when optional), each option group that requires one
// of its options as "(A | B)", the required options, and [OPTIONS] when there are others.
std::string UsageLine(const CLI::App& app) {
  const auto named = [](const CLI::App* s) { return !s->get_name().empty(); };
  const auto group = [](const CLI::App* s) { return s->get_name().empty(); };
  std::string line = "usage: " + CommandPath(app);
  if (!app.get_subcommands(named).empty()) line += " SUBCOMMAND";
  bool optional = false;
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_positional()) {
      line += " " + (o->get_required() ? OptionUsage(*o) : "[" + OptionUsage(*o) + "]");
    }
  }
  for (const CLI::App* g : app.get_subcommands(group)) {
    // An option group carries a --help flag of its own; it is no alternative.
    const std::vector<const CLI::Option*> members = g->get_options(
        [g](const CLI::Option* o) { return o != g->get_help_ptr() && o != g->get_help_all_ptr(); });
    if (g->get_require_option_min() == 0 || members.empty()) {
      optional = optional || !members.empty();
      continue;
    }
    std::string alternatives;
    for (const CLI::Option* o : members) {
      alternatives += (alternatives.empty() ? "" : " | ") + OptionUsage(*o);
    }
    line += members.size() == 1 ? " " + alternatives : " (" + alternatives + ")";
  }
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_positional()) continue;
    if (o->get_required()) {
      line += " " + OptionUsage(*o);
    } else {
      optional = true;
    }
  }
  if (optional) line += " [OPTIONS]";
  return line;
}

std::string SubcommandList(const CLI::App& app) {
  std::string list;
  for (const CLI::App* s :
       app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); })) {
    list += (list.empty() ? "" : ", ") + s->get_name();
  }
  return list;
}

// The deepest subcommand parsed so far (`app` itself when none was).
const CLI::App& Parsed(const CLI::App& app) {
  const CLI::App* a = &app;
  while (!a->get_subcommands().empty()) a = a->get_subcommands().back();
  return *a;
}

// CLI11's sentence as a clause of ours: "The following argument..." -> "the following ...";
// "A subcommand ..." -> "a subcommand ..." (not "FOO is required" or "--points is required").
std::string Clause(std::string s) {
  if (s.size() >= 2 && std::isupper(static_cast<unsigned char>(s[0])) &&
      (std::islower(static_cast<unsigned char>(s[1])) || s[1] == ' ')) {
    s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  }
  return s;
}

void PrintUsageError(const CLI::App& app, const std::string& why) {
  std::fprintf(stderr, "nusselt: error: %s: %s\n", ErrorCodeName(ErrorCode::kBadOption),
               why.c_str());
  if (!app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); }).empty()) {
    std::fprintf(stderr, "subcommands: %s\n", SubcommandList(app).c_str());
  }
  std::fprintf(stderr, "%s\n('%s --help' describes the options)\n", UsageLine(app).c_str(),
               CommandPath(app).c_str());
}

}  // namespace

std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version: printed on stdout, status 0
  } catch (const CLI::ParseError& e) {
    const CLI::App& at = Parsed(app);
    // Without a subcommand, CLI11 says only "A subcommand is required", also when the first word
    // names none: say which word that was.
    if (&at == &app) {
      const std::vector<std::string> rest = app.remaining();
      if (!rest.empty() && !rest.front().empty() && rest.front()[0] != '-') {
        PrintUsageError(app, "unknown subcommand '" + rest.front() + "'");
        return kExitUsage;
      }
      if (!rest.empty()) {
        PrintUsageError(app, "unknown option '" + rest.front() + "'");
        return kExitUsage;
      }
    }
    PrintUsageError(at, Clause(e.what()));
    return kExitUsage;
  }
}

int RunCommand(const CLI::App& app, const std::function<int()>& command) {
  try {
    return command();
  } catch (const Error& e) {
    // nusselt::Error's message starts with its code name ("bad-file: ...").
    std::fprintf(stderr, "nusselt: error: %s\n", e.what());
    if (e.code() == ErrorCode::kBadOption) {
      const CLI::App& at = Parsed(app);
      std::fprintf(stderr, "%s\n", UsageLine(at).c_str());
      return kExitUsage;
    }
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "nusselt: error: out of memory\n");
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nusselt: internal error: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace nusselt::app
