// localpass/app/lit_octree.h — the radiosity a local pass gathers, as `nusselt render` and
// `nusselt irradiance` both choose it on the command line: the octree of the given parameters
// lit by the emission (--direct), by a global pass run now, or by a solution file written by
// `nusselt radiosity` (--solution, checked against the scene and the parameters); and the
// brute-force reference scene over the same radiosity.
//
//   --max-patch-size S      octree.h OctreeParams; each not given (< 0) is the solution's, or the
//   --energy-threshold E    octree's default
//   --max-level L
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include <CLI/CLI.hpp>

#include "nusselt/octree/octree.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/scene.h"

namespace nusselt::app {

// The octree parameters as given on the command line: a value < 0 means "not given".
struct OctreeArguments {
  double max_patch_size = -1.0;    // --max-patch-size
  double energy_threshold = -1.0;  // --energy-threshold
  int max_level = -1;              // --max-level
};

// Adds --max-patch-size, --energy-threshold and --max-level to `command`, storing into *args
// (which must outlive parsing).
void AddOctreeArguments(CLI::App* command, OctreeArguments* args);

struct LightOptions {
  OctreeArguments octree;
  std::string solution;  // --solution SOLUTION.json ("" for none)
  bool direct = false;   // --direct: B = E, no global pass (excludes `solution`: the caller checks)
  int threads = 0;       // threads of the global pass (0: all hardware threads)
  // Progress of the global pass, (patch sides done, total); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct LitOctree {
  std::shared_ptr<const octree::Octree> octree;  // the octree lit by the radiosity gathered
  octree::OctreeParams params;                   // the parameters it was built with
  // What was done, for the command's JSON: {"solution": PATH, "iterations", "residual"},
  // {"direct": true}, or {"iterations", "residual", "converged"}; and "seconds" (all of it).
  nlohmann::ordered_json global;
};

// The octree of the parameters (the given ones over the defaults) lit by
//   - the solution read from options.solution: refused (nusselt::Error kBadFile "SOLUTION: ...")
//     when a parameter given differs from the solution's ("made with --max-patch-size 0.5, not
//     the 1 given"), or when the solution was made for another scene or another octree
//     (octree::CheckSolution); the octree is then built with the solution's parameters;
//   - else with options.direct the emission (Octree::Build: B = E on the front, 0 on the back);
//   - else the global pass (octree::SolveRadiosity) run now on options.threads threads; throws
//     kPrecondition for a scene without emitters (radiosity.h).
// Then rebuilt on the radiosity (Octree::Rebuilt). Throws what octree::ValidateParams,
// Octree::Build and octree::ReadSolution throw.
LitOctree LightOctree(const scene::Scene& scene, const LightOptions& options);

// The brute-force reference over the same radiosity: with lit == nullptr the scene's own faces
// with B = E on the front and 0 on the back (scene::DirectRadiosity; the same radiosity as the
// octree lit by the emission); else lit's patches as faces, each with its radiosity, ties broken
// by the face a patch came from.
std::shared_ptr<const scene::ExactScene> BruteForceScene(const scene::Scene& scene,
                                                         const octree::Octree* lit);

}  // namespace nusselt::app
