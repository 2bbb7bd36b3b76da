// localpass/app/info_command.cc — `nusselt info` and the scene / octree options (info_command.h).
#include "info_command.h"

#include <cstdio>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "irradiance_command.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/load.h"
#include "scene_args.h"

namespace nusselt::app {

void AddSceneArgs(CLI::App* command, SceneArgs* args) {
  command
      ->add_option("scene", args->scene,
                   "The scene: a Wavefront OBJ file, a Mitsuba .xml or builtin:NAME (as "
                   "scene::LoadScene reads them)")
      ->required()
      ->type_name("SCENE");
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
  command->add_flag("--two-sided", args->two_sided,
                    "Make every material two-sided (back sides reflect like the front)");
  command
      ->add_option("--emitter", args->emitters,
                   "Make material MATERIAL emit R,G,B from its faces' front sides (repeatable)")
      ->type_name("MATERIAL=R,G,B")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command->add_flag("--allow-non-planar", args->allow_non_planar,
                    "Warn about faces beyond the planarity tolerance instead of failing");
  command->add_flag("--allow-missing-materials", args->allow_missing_materials,
                    "Warn about missing MTL files and undefined materials instead of failing");
  command
      ->add_option("--planarity-tolerance", args->planarity_tolerance,
                   "Largest vertex distance from a face's plane, relative to its diameter")
      ->capture_default_str();
}

scene::Scene LoadSceneArgs(const SceneArgs& args) {
  octree::ValidateParams(args.params);
  scene::LoadOptions load;
  load.planarity_tolerance = args.planarity_tolerance;
  load.allow_non_planar = args.allow_non_planar;
  load.allow_missing_materials = args.allow_missing_materials;
  load.two_sided = args.two_sided;
  for (const std::string& text : args.emitters) {
    scene::EmitterOverride e;
    const std::string why = ParseEmitter(text, &e);
    if (!why.empty()) throw Error(ErrorCode::kBadOption, "--emitter: " + why);
    load.emitters.push_back(e);
  }
  scene::Scene s = scene::LoadScene(args.scene, load);
  for (const std::string& w : s.warnings) std::fprintf(stderr, "nusselt: warning: %s\n", w.c_str());
  return s;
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
