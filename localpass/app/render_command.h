// localpass/app/render_command.h — `nusselt render` and `nusselt merge`.
//
//   nusselt render (SCENE | --builtin NAME) --out PREFIX [--width W] [--height H] [--spp N]
//                  [--tolerance T] [--bound eq7|eq8|conservative] [--stop paper|guaranteed]
//                  [--solution SOLUTION.json] [--direct] [--brute-force] [--threads N]
//                  [--camera ex,ey,ez,lx,ly,lz,ux,uy,uz,fov] [--tile K/N] [--exposure EV]
//                  [--write-points] [--max-patch-size S] [--energy-threshold E] [--max-level L]
//                  [scene options of scene_args.h]
//   nusselt merge PREFIX.tile1of3.json PREFIX.tile2of3.json ... [--out PREFIX]
//
// The radiosity gathered: --direct: B = E on the front of every patch (the octree built on the
// emission, no global pass); else the global pass (octree/radiosity.h) on the octree of the
// parameters, or the solution read from --solution (checked against the scene and the
// parameters: a solution for another scene, or --max-patch-size/--energy-threshold/--max-level
// given and different from the solution's, is refused). The gather: --brute-force: every face
// (--direct: the scene's faces; else the lit octree's patches as faces) through
// scene::ExactScene; else --tolerance 0: the exact pass over the octree (fig. 4); else the
// error-bounded pass (bounded_gather.h, fig. 6) with --bound (default conservative) and --stop
// (default guaranteed).
//
// Outputs (render.h for what a pixel holds; image.h for the formats):
//   PREFIX.png             tone-mapped B (exposure --exposure EV, default 0: L = B / pi shown 1:1)
//   PREFIX.pfm             linear RGB B per pixel (little-endian PFM, bottom row first)
//   PREFIX.irradiance.pfm  H per pixel
//   PREFIX.patches.png     heat map of the patches projected per pixel, with a colour bar
//   PREFIX.points.json     (--write-points) [{"pixel":[col,row],"p":[x,y,z],"n":[nx,ny,nz],
//                          "H":[r,g,b]}, ...], row 0 the top row of the PNG, one entry per
//                          sample that saw a surface; the --points format of `nusselt irradiance`
//   PREFIX.json            the run's figures (RenderSummary in render_command.cc lists them)
// all written to temporaries and renamed into place only when every one is complete.
//
// --tile K/N renders only rows [floor((K-1) H / N), floor(K H / N)) and writes the single file
// PREFIX.tileKofN.json holding those pixels' full results (doubles in shortest round-trip form)
// and the run's settings; `nusselt merge` checks that the N files are the N bands of one run
// (same settings, every band once) and writes the outputs above for PREFIX (default: the tiles'
// common prefix) through the same code as a single run, so every image file equals a single
// run's byte for byte (PREFIX.json differs only in its timings: seconds are the sum of the
// bands').
#pragma once

#include <string>
#include <vector>

#include "lit_octree.h"
#include "scene_args.h"

namespace nusselt::app {

struct RenderCommandOptions {
  SceneArguments scene_args;  // SCENE | --builtin NAME and the loader options (scene_args.h)
  std::string out;            // PREFIX
  int width = 0, height = 0;  // 0: the scene camera's size, else 160 x 120
  int spp = 1;
  double tolerance = 0.0;
  std::string bound = "conservative";
  std::string stop = "guaranteed";
  std::string solution;
  bool direct = false;
  bool brute_force = false;
  int threads = 0;  // 0: all hardware threads
  std::string camera;
  std::string tile;  // "K/N"
  double exposure = 0.0;
  bool write_points = false;
  // Octree parameters (lit_octree.h): those not given are the solution's, or the defaults.
  OctreeArguments octree;
};

struct MergeCommandOptions {
  std::vector<std::string> tiles;
  std::string out;  // PREFIX; empty: from the tile names
};

// Run the commands; return the exit status. Throw nusselt::Error for bad input.
int RunRender(const RenderCommandOptions& options);
int RunMerge(const MergeCommandOptions& options);

}  // namespace nusselt::app
