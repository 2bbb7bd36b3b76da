// localpass/app/export_command.cc
#include "export_command.h"

#include "files.h"

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "nusselt/robust/error.h"
#include "nusselt/scene/export.h"

namespace nusselt::app {
namespace {

// The default base name: the built-in name, else the file's stem when it is a plain name.
std::string DefaultName(const SceneArguments& args) {
  std::string n = args.builtin;
  if (n.empty()) {
    n = args.scene.rfind("builtin:", 0) == 0 ? args.scene.substr(8)
                                             : std::filesystem::path(args.scene).stem().string();
  }
  if (n.empty() || n == "." || n == "..") return "scene";
  for (char c : n) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return "scene";
  }
  return n;
}

}  // namespace

CLI::App* AddExportCommand(CLI::App* app, ExportCommandOptions* options) {
  CLI::App* command = app->add_subcommand(
      "export",
      "Write a scene as OBJ + MTL (Kd, Ke) and as a Mitsuba scene XML with its camera, for "
      "other renderers; prints the files written as JSON");
  AddSceneArguments(command, &options->scene_args);
  command->add_option("--out", options->out, "Folder to write into (created if missing)")
      ->required()
      ->type_name("DIR");
  command
      ->add_option("--name", options->name,
                   "Base name of the files (default: the built-in name or the scene file's stem)")
      ->type_name("NAME");
  command->add_flag("--force", options->force, "Replace existing files");
  return command;
}

int RunExport(const ExportCommandOptions& options) {
  CheckOutputDir(options.out);  // before the work: a file at DIR, a folder that cannot be made
  const scene::Scene scene = LoadSceneFromArguments(options.scene_args);
  scene::ExportOptions o;
  o.name = options.name.empty() ? DefaultName(options.scene_args) : options.name;
  o.overwrite = options.force;
  const scene::ExportedFiles files = scene::ExportScene(scene, options.out, o);
  nlohmann::ordered_json out;
  out["faces"] = scene.faces.size();
  out["materials"] = scene.materials.size();
  out["obj"] = files.obj;
  out["mtl"] = files.mtl;
  out["xml"] = files.xml;
  out["meshes"] = files.meshes;
  std::cout << out.dump() << "\n";
  std::cout.flush();
  if (!std::cout) throw Error(ErrorCode::kBadFile, "stdout: write error");
  return 0;
}

}  // namespace nusselt::app
