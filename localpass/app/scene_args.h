// localpass/app/scene_args.h — the scene arguments every `nusselt` command that reads a scene
// takes, and the one way to load the scene they name.
//
//   SCENE | --builtin NAME            exactly one: a scene file (.obj, .xml) or builtin:NAME as
//                                     SCENE, or a built-in scene by name (scene/builtin.h)
//   --two-sided                       every material two-sided (scene/load.h LoadOptions)
//   --emitter MATERIAL=R,G,B          make a material emit (repeatable, applied in order)
//   --allow-non-planar                warn about and triangulate faces beyond the tolerance
//   --allow-missing-materials         warn about missing MTL files / materials (Kd = Ke = 0)
//   --planarity-tolerance T           relative to the face diameter (default 1e-6)
//
// Giving both SCENE and --builtin, or neither, is a usage error; so is a malformed --emitter
// value (the CLI11 validator names it).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "nusselt/scene/load.h"
#include "nusselt/scene/scene.h"

namespace nusselt::app {

struct SceneArguments {
  std::string scene;                     // positional SCENE ("" when --builtin is given)
  std::string builtin;                   // --builtin NAME ("" when SCENE is given)
  bool two_sided = false;                // --two-sided
  std::vector<std::string> emitters;     // --emitter MATERIAL=R,G,B, in order (ParseEmitter)
  bool allow_non_planar = false;         // --allow-non-planar
  bool allow_missing_materials = false;  // --allow-missing-materials
  double planarity_tolerance = 1e-6;     // --planarity-tolerance
};

// Adds the arguments above to `command`, storing into *args (which must outlive parsing).
void AddSceneArguments(CLI::App* command, SceneArguments* args);

// The scene::LoadScene source: SCENE, or "builtin:NAME".
std::string SceneSource(const SceneArguments& args);

// Loads the scene with the options given; prints its warnings to stderr ("nusselt: warning:
// ..."). Throws nusselt::Error as scene::LoadScene does, the message extended with the switch
// that relaxes the check where there is one ("(--allow-non-planar splits such faces ...)").
scene::Scene LoadSceneFromArguments(const SceneArguments& args);

// Parses an --emitter value "MATERIAL=R,G,B" (the material name is everything before the last
// '='; R, G, B are finite non-negative decimal numbers). Returns an empty string and sets *out,
// or returns the reason the text is malformed (for the usage error).
std::string ParseEmitter(const std::string& text, scene::EmitterOverride* out);

}  // namespace nusselt::app
