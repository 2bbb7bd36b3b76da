// localpass/app/irradiance_command.h — `nusselt irradiance`: exact irradiance (eq. 4) at given
// points by brute force over all faces of a scene; one JSON object on stdout.
//
//   nusselt irradiance SCENE --points POINTS.json [--direct] [--fragments] [--cull-backfaces]
//                      [--allow-non-planar] [--allow-missing-materials] [--planarity-tolerance T]
//                      [--two-sided] [--emitter MATERIAL=R,G,B]...
//
// SCENE is anything scene::LoadScene reads (scene/load.h): a .obj file (.xml and builtin:NAME as
// their readers come); --two-sided and --emitter are its LoadOptions::two_sided and ::emitters.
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

#include "nusselt/scene/load.h"

namespace nusselt::app {

struct IrradianceCommandOptions {
  std::string scene;              // scene::LoadScene source
  std::string points;             // points JSON file
  bool direct = false;            // B = Ke (the only mode for now)
  bool fragments = false;         // list the visible faces of every point
  bool cull_backfaces = false;    // drop faces seen from behind (closed solids only)
  bool allow_non_planar = false;  // warn and triangulate instead of failing
  bool allow_missing_materials = false;
  double planarity_tolerance = 1e-6;  // relative to the face diameter (scene/validate.h)
  bool two_sided = false;             // every material two-sided
  std::vector<std::string> emitters;  // MATERIAL=R,G,B overrides, in order (ParseEmitter)
};

// Parses an --emitter value "MATERIAL=R,G,B" (the material name is everything before the last
// '='; R, G, B are finite non-negative decimal numbers). Returns an empty string and sets *out,
// or returns the reason the text is malformed (for the usage error).
std::string ParseEmitter(const std::string& text, scene::EmitterOverride* out);

// Runs the command; returns the exit status. Throws nusselt::Error for bad input.
int RunIrradiance(const IrradianceCommandOptions& options);

}  // namespace nusselt::app
