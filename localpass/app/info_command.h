// localpass/app/info_command.h — `nusselt info` and `nusselt radiosity`: the octree layer on the
// command line (octree/octree.h, octree/radiosity.h, octree/solution.h).
//
//   nusselt info SCENE [--json] [octree options] [scene options]
//     prints polygons (scene faces), patches, voxels, leaves, depth, emitters (faces with an
//     emission), the lattice cell and the parameters; one JSON object with --json, else lines.
//     A scene without emitters is fine here.
//   nusselt radiosity SCENE --out SOLUTION.json [--threads N] [--tolerance R] [--preview FILE.png]
//                     [octree options] [scene options]
//     builds the octree on emission, solves (radiosity.h), writes SOLUTION.json (solution.h),
//     rebuilds the octree on the solution, and prints one JSON object: polygons, patches and
//     voxels (of the octree solved on), patches_rebuilt, voxels_rebuilt, iterations, residual,
//     converged, max_row_sum_error, form_factor_entries, seconds (all), seconds_form_factors,
//     seconds_solve, threads. Progress on stderr when stderr is a terminal. No emitter: an error.
//     --preview writes a flat-shaded picture of the patch solution seen from the scene's camera
//     (or, without one, from a corner of the scene's box), B mapped to 8 bits by dividing by the
//     99th percentile and a 2.2 gamma.
//
// Octree options: --max-patch-size S, --energy-threshold T, --max-level L (octree.h defaults).
// Scene options: those of `nusselt irradiance` (--two-sided, --emitter, --allow-non-planar,
// --allow-missing-materials, --planarity-tolerance). SCENE is what scene::LoadScene reads
// (builtin:NAME included once its reader exists).
#pragma once

#include <string>
#include <vector>

#include "nusselt/octree/octree.h"

namespace CLI {
class App;
}

namespace nusselt::app {

struct SceneArgs {
  std::string scene;
  bool allow_non_planar = false;
  bool allow_missing_materials = false;
  double planarity_tolerance = 1e-6;
  bool two_sided = false;
  std::vector<std::string> emitters;
  octree::OctreeParams params;
};

// Adds SCENE and the scene and octree options to a subcommand.
void AddSceneArgs(CLI::App* command, SceneArgs* args);

struct InfoCommandOptions {
  SceneArgs scene;
  bool json = false;
};

struct RadiosityCommandOptions {
  SceneArgs scene;
  std::string out;
  std::string preview;
  int threads = 1;
  double tolerance = 1e-9;
};

// Run the commands; return the exit status. Throw nusselt::Error for bad input.
int RunInfo(const InfoCommandOptions& options);
int RunRadiosity(const RadiosityCommandOptions& options);

}  // namespace nusselt::app
