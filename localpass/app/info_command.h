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
// The scene and its options: the shared scene arguments (scene_args.h: SCENE | --builtin NAME,
// --two-sided, --emitter, --allow-non-planar, --allow-missing-materials,
// --planarity-tolerance).
#pragma once

#include <string>
#include <vector>

#include "nusselt/octree/octree.h"
#include "nusselt/scene/scene.h"
#include "scene_args.h"

namespace CLI {
class App;
}

namespace nusselt::app {

struct SceneArgs {
  SceneArguments scene;  // the scene and its load options (scene_args.h)
  octree::OctreeParams params;
};

// Adds the shared scene arguments and the octree options to a subcommand.
void AddSceneArgs(CLI::App* command, SceneArgs* args);

// Validates the octree parameters, then loads the scene (LoadSceneFromArguments, which prints
// its warnings on stderr). Throws nusselt::Error for bad input.
scene::Scene LoadSceneArgs(const SceneArgs& args);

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
