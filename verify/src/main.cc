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

constexpr int kExitDisagreement = 1;
constexpr int kExitUsage = 2;
constexpr int kExitIo = 3;

}  // namespace

int main(int argc, char** argv) {
  using namespace nusselt::verify;

  CLI::App app{"nusselt-verify: cross-checks of nusselt against independent exact evaluation"};
  app.require_subcommand(1);

  CampaignOptions options;
  std::string class_name;
  std::string predicate_name = "all";
  std::string out_dir = ".";
  bool no_progress = false;
  CLI::App* predicates = app.add_subcommand(
      "predicates", "every predicate against the exact CGAL reference on generated cases");
  predicates->add_option("--cases", options.cases, "cases per predicate")->capture_default_str();
  predicates->add_option("--seed", options.seed, "generator seed")->capture_default_str();
  predicates
      ->add_option("--class", class_name,
                   "input class: R random, D nearly degenerate, Z exactly degenerate, X extreme")
      ->required()
      ->check(CLI::IsMember({"R", "D", "Z", "X"}));
  predicates->add_option("--predicate", predicate_name, "which predicate")
      ->check(CLI::IsMember({"orient", "plane_side", "implicit_side", "compare_along_arc", "all"}))
      ->capture_default_str();
  predicates->add_option("--out", out_dir, "directory for disagreement files")
      ->capture_default_str();
  predicates->add_option("--threads", options.threads, "worker threads")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  predicates->add_flag("--no-progress", no_progress,
                       "no progress line on stderr (drawn only when stderr is a terminal)");

  ClipCampaignOptions clip_options;
  std::string clip_class = "all";
  std::string clip_out = ".";
  bool clip_no_progress = false;
  std::vector<std::string> clip_class_names{"all"};
  for (ClipClass c : kAllClipClasses) clip_class_names.push_back(ClipClassName(c));
  CLI::App* clip = app.add_subcommand(
      "clip",
      "intersection, difference and union of generated spherical polygon pairs against CGAL "
      "Nef_polyhedron_S2 (topology and area)");
  clip->add_option("--pairs", clip_options.pairs, "pairs per class")->capture_default_str();
  clip->add_option("--seed", clip_options.seed, "generator seed")->capture_default_str();
  clip->add_option("--class", clip_class, "pair class")
      ->check(CLI::IsMember(clip_class_names))
      ->capture_default_str();
  clip->add_option("--out", clip_out, "directory for disagreement files")->capture_default_str();
  clip->add_option("--threads", clip_options.threads, "worker threads")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  clip->add_flag("--no-progress", clip_no_progress,
                 "no progress line on stderr (drawn only when stderr is a terminal)");

  FuzzOptions fuzz_options;
  fuzz_options.threads = std::max(1u, std::thread::hardware_concurrency());
  bool fuzz_no_progress = false;
  std::vector<std::string> fuzz_class_names;
  for (const FuzzClass& c : FuzzClasses()) fuzz_class_names.push_back(c.name);
  CLI::App* fuzz = app.add_subcommand(
      "fuzz",
      "degenerate-configuration campaign: generated scenes, every decision and measurement "
      "against exact references (CGAL, MPFR, closed forms) and invariants");
  fuzz->add_option("--seconds", fuzz_options.seconds, "wall time of the campaign")
      ->check(CLI::Range(0.0, 1e7))
      ->capture_default_str();
  fuzz->add_option("--seed", fuzz_options.seed, "generator seed")->capture_default_str();
  fuzz->add_option("--class", fuzz_options.classes, "classes to run (repeatable; default all)")
      ->check(CLI::IsMember(fuzz_class_names));
  fuzz->add_option("--out", fuzz_options.out_dir, "directory for the summary and reproducers")
      ->capture_default_str();
  fuzz->add_option("--threads", fuzz_options.threads, "worker threads")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  fuzz->add_option("--nef-fraction", fuzz_options.nef_fraction,
                   "share of each worker's time the Nef_polyhedron_S2 check may take")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  fuzz->add_option("--max-reproducers", fuzz_options.max_reproducers,
                   "minimised reproducers written per class")
      ->capture_default_str();
  fuzz->add_option("--minimize-seconds", fuzz_options.minimize_seconds,
                   "time limit of the minimiser per reproducer")
      ->capture_default_str();
  fuzz->add_flag("--no-progress", fuzz_no_progress, "no progress line on stderr");

  std::string replay_file;
  CLI::App* replay =
      app.add_subcommand("replay", "re-run every check on one reproducer file written by fuzz");
  replay->add_option("FILE", replay_file, "reproducer (JSON)")->required();

  std::string minimize_in, minimize_out;
  double minimize_seconds = 60.0;
  CLI::App* minimize = app.add_subcommand(
      "minimize", "shrink a reproducer further (faces, then vertices) while its check disagrees");
  minimize->add_option("FILE", minimize_in, "reproducer (JSON)")->required();
  minimize->add_option("--out", minimize_out, "where to write the result (default: FILE)");
  minimize->add_option("--seconds", minimize_seconds, "time limit")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }

  if (predicates->parsed()) {
    options.input_class = *ParseInputClass(class_name);
    if (predicate_name != "all") options.predicates = {*ParsePredicate(predicate_name)};
    options.out_dir = out_dir;
    options.progress = !no_progress;
    CampaignResult result = RunPredicateCampaign(options);
    try {
      for (const auto& path : WriteDisagreementFiles(result)) {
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
  if (clip->parsed()) {
    if (clip_class != "all") clip_options.classes = {*ParseClipClass(clip_class)};
    clip_options.out_dir = clip_out;
    clip_options.progress = !clip_no_progress;
    ClipCampaignResult result = RunClipCampaign(clip_options);
    try {
      for (const auto& path : WriteClipDisagreementFiles(result)) {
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
  if (fuzz->parsed()) {
    fuzz_options.progress = !fuzz_no_progress;
    FuzzResult result;
    try {
      result = RunFuzzCampaign(fuzz_options);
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
    std::cerr << "nusselt-verify: summary in " << (fuzz_options.out_dir / "summary.md").string()
              << "\n";
    return result.disagreements() == 0 ? 0 : kExitDisagreement;
  }
  if (minimize->parsed()) {
    try {
      Reproducer r = ReadReproducer(minimize_in);
      const std::size_t before = r.c.faces.size();
      r.c = Minimize(r.c, r.check, minimize_seconds);
      for (const CheckResult& k : RunCase(r.c, CheckOptions{true})) {
        if (k.name == r.check && !k.disagreements.empty()) {
          r.detail.clear();
          for (const std::string& d : k.disagreements) r.detail += d + "\n";
        }
      }
      const std::string out = minimize_out.empty() ? minimize_in : minimize_out;
      WriteReproducer(out, r);
      std::cout << out << ": " << before << " -> " << r.c.faces.size() << " face(s)\n";
    } catch (const std::exception& e) {
      std::cerr << "nusselt-verify: " << e.what() << "\n";
      return kExitIo;
    }
    return 0;
  }
  if (replay->parsed()) {
    Reproducer r;
    try {
      r = ReadReproducer(replay_file);
    } catch (const std::exception& e) {
      std::cerr << "nusselt-verify: " << e.what() << "\n";
      return kExitIo;
    }
    std::cout << replay_file << ": class " << r.c.cls << " (" << r.c.variant << "), seed "
              << r.c.seed << ", case " << r.c.index << ", " << r.c.faces.size() << " face(s)";
    if (!r.check.empty()) std::cout << "; recorded disagreement: " << r.check;
    std::cout << "\n";
    const std::vector<CheckResult> results = RunCase(r.c, CheckOptions{true});
    std::uint64_t bad = 0;
    for (const CheckResult& k : results) {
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
  return kExitUsage;
}
