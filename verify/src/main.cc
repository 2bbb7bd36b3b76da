// nusselt-verify — verification campaigns for nusselt.
//
//   nusselt-verify predicates --cases N --seed S --class R|D|Z|X
//                             [--predicate orient|plane_side|implicit_side|compare_along_arc|all]
//                             [--out DIR] [--threads T] [--no-progress]
//   nusselt-verify clip --pairs N --seed S [--class C] [--out DIR] [--threads T] [--no-progress]
//                  C: convex, nonconvex, shared_edge, shared_vertex, collinear, containment,
//                     horizon, near_degenerate (default: all)
//
// Each prints one JSON object on stdout (see predicate_campaign.h, clip_campaign.h). Exit
// status: 0 when every case agrees with the exact reference, 1 on any disagreement (the first one
// of each predicate or class is written to DIR/disagreement-<pred>-<class>-<seed>-<index>.txt or
// DIR/clip-disagreement-<class>-<seed>-<index>.txt, named on stderr), 2 on a bad command line,
// 3 when a file cannot be written.
//
//   nusselt-verify fuzz --seconds S --seed N [--class C ...] [--out DIR] [--threads T]
//                  [--nef-fraction F] [--no-progress]
//                  C: coplanar, touching, interpenetrating, near, scene (default: all)
//   nusselt-verify replay FILE
//   nusselt-verify minimize FILE [--out FILE2] [--seconds S]
//
// fuzz runs the degenerate-configuration campaign (fuzz_campaign.h) and writes DIR/summary.json,
// DIR/summary.md and one minimised reproducer per disagreement (up to 4 per class); it prints the
// summary JSON on stdout. replay re-runs every check on one reproducer and prints what disagrees.
// Both exit 1 on any disagreement, 2 on a bad command line, 3 on a file that cannot be read or
// written.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "cases.h"
#include "clip_campaign.h"
#include "fuzz_campaign.h"
#include "predicate_campaign.h"

namespace {

using namespace nusselt::verify;

constexpr int kExitDisagreement = 1;
constexpr int kExitUsage = 2;
constexpr int kExitIo = 3;

// Prints a campaign result as JSON after writing its disagreement files (named on stderr);
// returns the exit status: kExitIo when a file cannot be written, else 0 or kExitDisagreement.
template <class Result, class Write>
int ReportCampaign(Result result, Write write_disagreements) {
  try {
    for (const auto& path : write_disagreements(result)) {
      std::cerr << "nusselt-verify: disagreement written to " << path.string() << "\n";
    }
  } catch (const std::exception& e) {
    std::cout << ToJson(result).dump(2) << std::endl;
    std::cerr << "nusselt-verify: " << e.what() << "\n";
    return kExitIo;
  }
  std::cout << ToJson(result).dump(2) << std::endl;
  return result.disagreements() == 0 ? 0 : kExitDisagreement;
}

// The options every checking campaign takes: where disagreements go, threads, progress line.
template <class Threads>
void AddRunOptions(CLI::App* app, std::string& out_dir, Threads& threads, bool& no_progress) {
  app->add_option("--out", out_dir, "directory for disagreement files")->capture_default_str();
  app->add_option("--threads", threads, "worker threads")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  app->add_flag("--no-progress", no_progress,
                "no progress line on stderr (drawn only when stderr is a terminal)");
}

// `nusselt-verify predicates`: every predicate against the exact reference.
struct PredicatesCommand {
  CampaignOptions options;
  std::string class_name;
  std::string predicate_name = "all";
  std::string out_dir = ".";
  bool no_progress = false;
  CLI::App* app = nullptr;

  void Add(CLI::App& parent) {
    app = parent.add_subcommand(
        "predicates", "every predicate against the exact CGAL reference on generated cases");
    app->add_option("--cases", options.cases, "cases per predicate")->capture_default_str();
    app->add_option("--seed", options.seed, "generator seed")->capture_default_str();
    app->add_option("--class", class_name,
                    "input class: R random, D nearly degenerate, Z exactly degenerate, X extreme")
        ->required()
        ->check(CLI::IsMember({"R", "D", "Z", "X"}));
    app->add_option("--predicate", predicate_name, "which predicate")
        ->check(
            CLI::IsMember({"orient", "plane_side", "implicit_side", "compare_along_arc", "all"}))
        ->capture_default_str();
    AddRunOptions(app, out_dir, options.threads, no_progress);
  }
  int Run() {
    options.input_class = *ParseInputClass(class_name);
    if (predicate_name != "all") options.predicates = {*ParsePredicate(predicate_name)};
    options.out_dir = out_dir;
    options.progress = !no_progress;
    return ReportCampaign(RunPredicateCampaign(options),
                          [](CampaignResult& r) { return WriteDisagreementFiles(r); });
  }
};

// `nusselt-verify clip`: boolean operations against Nef_polyhedron_S2.
struct ClipCommand {
  ClipCampaignOptions options;
  std::string class_name = "all";
  std::string out_dir = ".";
  bool no_progress = false;
  CLI::App* app = nullptr;

  void Add(CLI::App& parent) {
    std::vector<std::string> class_names{"all"};
    for (ClipClass c : kAllClipClasses) class_names.push_back(ClipClassName(c));
    app = parent.add_subcommand(
        "clip",
        "intersection, difference and union of generated spherical polygon pairs against CGAL "
        "Nef_polyhedron_S2 (topology and area)");
    app->add_option("--pairs", options.pairs, "pairs per class")->capture_default_str();
    app->add_option("--seed", options.seed, "generator seed")->capture_default_str();
    app->add_option("--class", class_name, "pair class")
        ->check(CLI::IsMember(class_names))
        ->capture_default_str();
    AddRunOptions(app, out_dir, options.threads, no_progress);
  }
  int Run() {
    if (class_name != "all") options.classes = {*ParseClipClass(class_name)};
    options.out_dir = out_dir;
    options.progress = !no_progress;
    return ReportCampaign(RunClipCampaign(options),
                          [](ClipCampaignResult& r) { return WriteClipDisagreementFiles(r); });
  }
};

// `nusselt-verify fuzz`: the degenerate-configuration campaign.
struct FuzzCommand {
  FuzzOptions options;
  bool no_progress = false;
  CLI::App* app = nullptr;

  void Add(CLI::App& parent) {
    options.threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::string> class_names;
    for (const FuzzClass& c : FuzzClasses()) class_names.push_back(c.name);
    app = parent.add_subcommand(
        "fuzz",
        "degenerate-configuration campaign: generated scenes, every decision and measurement "
        "against exact references (CGAL, MPFR, closed forms) and invariants");
    app->add_option("--seconds", options.seconds, "wall time of the campaign")
        ->check(CLI::Range(0.0, 1e7))
        ->capture_default_str();
    app->add_option("--seed", options.seed, "generator seed")->capture_default_str();
    app->add_option("--class", options.classes, "classes to run (repeatable; default all)")
        ->check(CLI::IsMember(class_names));
    app->add_option("--out", options.out_dir, "directory for the summary and reproducers")
        ->capture_default_str();
    app->add_option("--threads", options.threads, "worker threads")
        ->check(CLI::Range(1u, 256u))
        ->capture_default_str();
    app->add_option("--nef-fraction", options.nef_fraction,
                    "share of each worker's time the Nef_polyhedron_S2 check may take")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    app->add_option("--max-reproducers", options.max_reproducers,
                    "minimised reproducers written per class")
        ->capture_default_str();
    app->add_option("--minimize-seconds", options.minimize_seconds,
                    "time limit of the minimiser per reproducer")
        ->capture_default_str();
    app->add_flag("--no-progress", no_progress, "no progress line on stderr");
  }
  int Run() {
    options.progress = !no_progress;
    FuzzResult result;
    try {
      result = RunFuzzCampaign(options);
    } catch (const std::exception& e) {
      std::cerr << "nusselt-verify: " << e.what() << "\n";
      return kExitIo;
    }
    std::cout << ToJson(result).dump(2) << std::endl;
    for (const FuzzClassOutcome& c : result.classes) {
      for (const Finding& f : c.findings) {
        std::cerr << "nusselt-verify: " << c.name << " case " << f.c.index << ": " << f.check
                  << " disagrees; reproducer " << f.file.string() << "\n";
      }
    }
    std::cerr << "nusselt-verify: summary in " << (options.out_dir / "summary.md").string() << "\n";
    return result.disagreements() == 0 ? 0 : kExitDisagreement;
  }
};

// `nusselt-verify replay FILE`: every check on one reproducer.
struct ReplayCommand {
  std::string file;
  CLI::App* app = nullptr;

  void Add(CLI::App& parent) {
    app = parent.add_subcommand("replay",
                                "re-run every check on one reproducer file written by fuzz");
    app->add_option("FILE", file, "reproducer (JSON)")->required();
  }
  int Run() const {
    Reproducer r;
    try {
      r = ReadReproducer(file);
    } catch (const std::exception& e) {
      std::cerr << "nusselt-verify: " << e.what() << "\n";
      return kExitIo;
    }
    std::cout << file << ": class " << r.c.cls << " (" << r.c.variant << "), seed " << r.c.seed
              << ", case " << r.c.index << ", " << r.c.faces.size() << " face(s)";
    if (!r.check.empty()) std::cout << "; recorded disagreement: " << r.check;
    std::cout << "\n";
    std::uint64_t bad = 0;
    for (const CheckResult& k : RunCase(r.c, CheckOptions{true})) {
      std::cout << "  " << k.name << ": ";
      if (!k.applied) {
        std::cout << "does not apply\n";
        continue;
      }
      std::cout << k.comparisons << " comparison(s), " << k.disagreement_count
                << " disagreement(s)\n";
      for (const std::string& d : k.disagreements) std::cout << "    " << d << "\n";
      bad += k.disagreement_count;
    }
    std::cout << (bad == 0 ? "no disagreement\n" : "DISAGREES\n");
    return bad == 0 ? 0 : kExitDisagreement;
  }
};

// `nusselt-verify minimize FILE`: shrink one reproducer further.
struct MinimizeCommand {
  std::string in, out;
  double seconds = 60.0;
  CLI::App* app = nullptr;

  void Add(CLI::App& parent) {
    app = parent.add_subcommand(
        "minimize", "shrink a reproducer further (faces, then vertices) while its check disagrees");
    app->add_option("FILE", in, "reproducer (JSON)")->required();
    app->add_option("--out", out, "where to write the result (default: FILE)");
    app->add_option("--seconds", seconds, "time limit")->capture_default_str();
  }
  int Run() const {
    try {
      Reproducer r = ReadReproducer(in);
      const std::size_t before = r.c.faces.size();
      r.c = Minimize(r.c, r.check, seconds);
      for (const CheckResult& k : RunCase(r.c, CheckOptions{true})) {
        if (k.name == r.check && !k.disagreements.empty()) {
          r.detail.clear();
          for (const std::string& d : k.disagreements) r.detail += d + "\n";
        }
      }
      const std::string target = out.empty() ? in : out;
      WriteReproducer(target, r);
      std::cout << target << ": " << before << " -> " << r.c.faces.size() << " face(s)\n";
    } catch (const std::exception& e) {
      std::cerr << "nusselt-verify: " << e.what() << "\n";
      return kExitIo;
    }
    return 0;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nusselt-verify: cross-checks of nusselt against independent exact evaluation"};
  app.require_subcommand(1);
  PredicatesCommand predicates;
  ClipCommand clip;
  FuzzCommand fuzz;
  ReplayCommand replay;
  MinimizeCommand minimize;
  predicates.Add(app);
  clip.Add(app);
  fuzz.Add(app);
  replay.Add(app);
  minimize.Add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  if (predicates.app->parsed()) return predicates.Run();
  if (clip.app->parsed()) return clip.Run();
  if (fuzz.app->parsed()) return fuzz.Run();
  if (minimize.app->parsed()) return minimize.Run();
  if (replay.app->parsed()) return replay.Run();
  return kExitUsage;
}
