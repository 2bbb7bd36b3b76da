// localpass/app/irradiance_command.h — `nusselt irradiance`: exact irradiance (eq. 4) at given
// points by brute force over all faces of a scene; one JSON object on stdout.
//
//   nusselt irradiance (SCENE | --builtin NAME) --points POINTS.json [--direct] [--fragments]
//                      [--cull-backfaces] [scene options: scene_args.h]
//
// The scene and its load options are the shared scene arguments (scene_args.h).
// POINTS.json: [{"p": [x, y, z], "n": [nx, ny, nz]}, ...] (n need not be unit length; no other
// keys). Output:
//   {"points": [{"H": [r, g, b], "covered": c, "patches_projected": k, "fully_covered": bool,
//                "fragments": [{"face": i, "front": bool, "solid_angle": s, "form_factor": f},
//                              ...]}, ...]}
// in the order of POINTS.json; "fragments" (one entry per visible face and side, sorted by face
// index; scene/exact_scene.h) only with --fragments. Numbers are written by nlohmann::json as
// the shortest decimal that reads back as the same double (at most 17 significant digits): no
// precision is lost. Radiosity: B = E on the front of every face and 0 on its back
// (scene::DirectRadiosity; --direct, and until the global pass exists also without the flag).
// Errors go to stderr ("nusselt: error: CODE: FILE:...") with exit status 1; loader warnings go to
// stderr too. A progress line is drawn on stderr when it is a terminal and there are many points.
#pragma once

#include <string>
#include <vector>

#include "scene_args.h"

namespace nusselt::app {

struct IrradianceCommandOptions {
  SceneArguments scene_args;    // the scene and its load options (scene_args.h)
  std::string points;           // points JSON file
  bool direct = false;          // B = Ke (the only mode for now)
  bool fragments = false;       // list the visible faces of every point
  bool cull_backfaces = false;  // drop faces seen from behind (closed solids only)
};

// Runs the command; returns the exit status. Throws nusselt::Error for bad input.
int RunIrradiance(const IrradianceCommandOptions& options);

}  // namespace nusselt::app
