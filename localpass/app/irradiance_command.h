// localpass/app/irradiance_command.h — `nusselt irradiance`: irradiance H (eq. 4) at given points,
// by the local pass over the octree (exact or error-bounded) or by brute force over all faces;
// one JSON object on stdout.
//
//   nusselt irradiance (SCENE | --builtin NAME) --points POINTS.json
//                      [--tolerance T] [--bound eq7|eq8|conservative] [--stop paper|guaranteed]
//                      [--solution SOLUTION.json] [--direct] [--threads N]
//                      [--brute-force [--fragments] [--cull-backfaces]]
//                      [--max-patch-size S] [--energy-threshold E] [--max-level L]
//                      [scene options: scene_args.h]
//
// The radiosity gathered is chosen as `nusselt render` chooses it (lit_octree.h): --direct: B = E
// on the front of every face, 0 on its back (no global pass); --solution: the solution of
// `nusselt radiosity`, refused when it was made for another scene or other octree parameters;
// else the global pass runs first (on --threads threads). --direct and --solution exclude each
// other.
//
// The gather:
//   default          the local pass over the octree lit by that radiosity: --tolerance 0 (the
//                    default) the exact pass (paper fig. 4, localpass::OctreeGather); T > 0 the
//                    error-bounded pass (fig. 6, localpass::BoundedIrradiance) with --bound
//                    (default conservative) and --stop (default guaranteed).
//   --brute-force    the reference: every face front to back through one coverage BSP
//                    (scene::Irradiance) — with --direct the scene's own faces, else the lit
//                    octree's patches as faces. Only here --fragments (then "face" indexes the
//                    scene's faces with --direct, the octree's patches otherwise) and
//                    --cull-backfaces. --tolerance, --bound and --stop are refused with it.
// --tolerance must be finite and >= 0 (else a usage error, exit 2).
//
// POINTS.json: [{"p": [x, y, z], "n": [nx, ny, nz]}, ...] (n need not be unit length; no other
// keys; the `PREFIX.points.json` of `nusselt render --write-points` is read too, its "pixel" and
// "H" ignored). Output, one line:
//   {"scene": SOURCE, "polygons": N, "gather": "exact" | "bounded" | "brute-force",
//    "tolerance": T | null, "bound": NAME | null, "stop": NAME | null, "direct": bool,
//    "patches": P | null, "voxels": V | null (the lit octree's; null for --brute-force --direct),
//    "octree": {"max_patch_size", "energy_threshold", "max_level"} (absent where patches is null),
//    "global_pass": {...} | null (lit_octree.h LitOctree::global),
//    "seconds_preparation": s (scene, octree, global pass, reference BSP),
//    "seconds": s (the points' gathers, one after the other on one thread),
//    "seconds_per_point": s / number of points (0 without points),
//    "points": [{"H": [r, g, b], "covered": c, "patches_projected": k, "fully_covered": bool,
//                "voxels_projected": v, "voxels_covered": w,
//                bounded only: "H_proj": [r, g, b], "remaining": [r, g, b], "exhausted": bool,
//                  "bound_total": b, "bound_projected": b, "contributed": c,
//                  "bound_violations": k (bounded_gather.h BoundedResult),
//                --fragments only: "fragments": [{"face": i, "front": bool, "solid_angle": s,
//                  "form_factor": f}, ...] (one per visible face and side, sorted by face)}, ...]}
// with the points in the order of POINTS.json; voxels_projected and voxels_covered are 0 for
// brute force. Numbers are written by nlohmann::json as the shortest decimal that reads back as
// the same double: no precision is lost.
// Errors go to stderr ("nusselt: error: CODE: FILE:...") with exit status 1 (2 for usage);
// loader warnings go to stderr too. A progress line is drawn on stderr when it is a terminal and
// there are many points.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lit_octree.h"
#include "scene_args.h"

namespace nusselt::app {

struct IrradianceCommandOptions {
  SceneArguments scene_args;        // the scene and its load options (scene_args.h)
  std::string points;               // points JSON file
  std::optional<double> tolerance;  // --tolerance (not given: 0, the exact pass)
  std::string bound;                // --bound ("" not given: conservative)
  std::string stop;                 // --stop ("" not given: guaranteed)
  std::string solution;             // --solution ("" none)
  bool direct = false;              // B = Ke, no global pass
  bool brute_force = false;         // the reference gather over all faces
  int threads = 0;                  // global pass threads (0: all hardware threads)
  OctreeArguments octree;           // octree parameters (lit_octree.h)
  bool fragments = false;           // list the visible faces of every point (brute force only)
  bool cull_backfaces = false;      // drop faces seen from behind (brute force, closed solids)
};

// Runs the command; returns the exit status. Throws nusselt::Error for bad input.
int RunIrradiance(const IrradianceCommandOptions& options);

}  // namespace nusselt::app
