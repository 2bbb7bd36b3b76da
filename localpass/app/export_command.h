// localpass/app/export_command.h — `nusselt export`: a scene written as OBJ + MTL and as a
// Mitsuba scene XML with its camera (scene/export.h), so that other renderers load the same
// scene.
//
//   nusselt export (SCENE | --builtin NAME) --out DIR [--force] [--name NAME]
//                  [scene options: scene_args.h]
//
// Writes DIR/NAME.obj, DIR/NAME.mtl, DIR/NAME.xml and DIR/NAME-meshes/*.obj (DIR is created if
// missing). NAME defaults to the built-in scene's name or the scene file's stem (or "scene"
// when that is not a plain file name). An existing file is an error (exit 1, nothing written)
// unless --force. The scene options apply before writing (an --emitter override is exported as
// the material's Ke). Prints one JSON object on stdout:
//   {"faces": n, "materials": m, "obj": PATH, "mtl": PATH, "xml": PATH, "meshes": [PATH, ...]}
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "scene_args.h"

namespace nusselt::app {

struct ExportCommandOptions {
  SceneArguments scene_args;
  std::string out;     // --out DIR (required)
  std::string name;    // --name NAME ("" : see the file comment)
  bool force = false;  // --force: replace existing files
};

// Adds the `export` subcommand to `app`, storing into *options; returns it.
CLI::App* AddExportCommand(CLI::App* app, ExportCommandOptions* options);

// Runs the command; returns the exit status. Throws nusselt::Error for bad input.
int RunExport(const ExportCommandOptions& options);

}  // namespace nusselt::app
