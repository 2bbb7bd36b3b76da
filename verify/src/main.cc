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
// 3 when a file cannot be written. Later subcommands (fuzz, replay) join here.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cases.h"
#include "clip_campaign.h"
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
  return kExitUsage;
}
