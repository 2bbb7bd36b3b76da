// localpass/app/info_command.cc — `nusselt info` and the scene / octree options (info_command.h).
#include "info_command.h"

#include <cstdio>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "nusselt/robust/error.h"
#include "scene_args.h"

namespace nusselt::app {

void AddSceneArgs(CLI::App* command, SceneArgs* args) {
  AddSceneArguments(command, &args->scene);
  command
      ->add_option("--max-patch-size", args->params.max_patch_size,
                   "Largest patch diagonal, in scene units (> 0)")
      ->capture_default_str();
  command
      ->add_option("--energy-threshold", args->params.energy_threshold,
                   "EnergyThreshold of eq. 6: a voxel stays a leaf when max B * diagonal is "
                   "below it (> 0)")
      ->capture_default_str();
  command->add_option("--max-level", args->params.max_level, "Deepest octree level (root 0)")
      ->capture_default_str();
}

scene::Scene LoadSceneArgs(const SceneArgs& args) {
  octree::ValidateParams(args.params);
  return LoadSceneFromArguments(args.scene);
}

int RunInfo(const InfoCommandOptions& options) {
  const scene::Scene s = LoadSceneArgs(options.scene);
  const octree::Octree o = octree::Octree::Build(s, options.scene.params);
  const octree::OctreeParams& p = o.params();
  nlohmann::json j = {{"scene", s.source},
                      {"polygons", s.faces.size()},
                      {"patches", o.patches().size()},
                      {"voxels", o.voxels().size()},
                      {"leaves", o.leaf_count()},
                      {"depth", o.depth()},
                      {"emitters", s.EmitterCount()},
                      {"materials", s.materials.size()},
                      {"camera", s.camera.has_value()},
                      {"patch_cell", o.patch_cell()},
                      {"max_patch_size", p.max_patch_size},
                      {"energy_threshold", p.energy_threshold},
                      {"max_level", p.max_level}};
  if (options.json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    for (const auto& [k, v] : j.items()) std::printf("%-17s %s\n", k.c_str(), v.dump().c_str());
  }
  return 0;
}

}  // namespace nusselt::app
