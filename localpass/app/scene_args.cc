// localpass/app/scene_args.cc
#include "scene_args.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

#include "nusselt/robust/error.h"
#include "nusselt/scene/builtin.h"

namespace nusselt::app {

void AddSceneArguments(CLI::App* command, SceneArguments* args) {
  std::string names;
  for (const std::string& n : scene::BuiltinSceneNames()) names += (names.empty() ? "" : ", ") + n;
  CLI::Option_group* which =
      command->add_option_group("scene", "The scene: a file as SCENE, or --builtin NAME");
  which
      ->add_option("scene", args->scene,
                   "The scene: a Wavefront OBJ file (materials from its MTL files), a Mitsuba "
                   "scene .xml, or builtin:NAME")
      ->type_name("SCENE");
  which->add_option("--builtin", args->builtin, "A built-in scene (" + names + ")")
      ->type_name("NAME");
  which->require_option(1);
  command->add_flag("--two-sided", args->two_sided,
                    "Make every material two-sided: back sides reflect like the front (and emit "
                    "nothing) instead of being black (e.g. veach-bidir's outward-facing shell)");
  command
      ->add_option("--emitter", args->emitters,
                   "Make material MATERIAL emit R,G,B (radiosity, W m^-2) from its faces' front "
                   "sides, replacing its emission (repeatable; applied in order; e.g. "
                   "cornell-box-mm's light=...)")
      ->type_name("MATERIAL=R,G,B")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::Validator(
          [](std::string& text) {
            scene::EmitterOverride e;
            return ParseEmitter(text, &e);
          },
          "MATERIAL=R,G,B"));
  command->add_flag("--allow-non-planar", args->allow_non_planar,
                    "Warn about faces beyond the planarity tolerance and split them into "
                    "triangles, instead of failing");
  command->add_flag("--allow-missing-materials", args->allow_missing_materials,
                    "Warn about missing MTL files and undefined materials (Kd = Ke = 0), "
                    "instead of failing");
  command
      ->add_option("--planarity-tolerance", args->planarity_tolerance,
                   "Largest vertex distance from a face's plane, relative to its diameter")
      ->capture_default_str();
}

std::string SceneSource(const SceneArguments& args) {
  return args.builtin.empty() ? args.scene : "builtin:" + args.builtin;
}

scene::Scene LoadSceneFromArguments(const SceneArguments& args) {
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
  scene::Scene scene;
  try {
    scene = scene::LoadScene(SceneSource(args), load);
  } catch (const Error& e) {
    // Name the command-line switch that relaxes the check, where there is one.
    std::string what = e.what();
    const std::string prefix = std::string(ErrorCodeName(e.code())) + ": ";
    if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
    if (what.find(": not planar:") != std::string::npos) {
      what += " (--allow-non-planar splits such faces into triangles)";
    } else if (what.find("material library") != std::string::npos ||
               what.find("usemtl '") != std::string::npos) {
      what += " (--allow-missing-materials gives such faces Kd = Ke = 0)";
    }
    throw Error(e.code(), what);
  }
  for (const std::string& w : scene.warnings) {
    std::fprintf(stderr, "nusselt: warning: %s\n", w.c_str());
  }
  return scene;
}

std::string ParseEmitter(const std::string& text, scene::EmitterOverride* out) {
  const std::size_t eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0) {
    return "'" + text + "' is not MATERIAL=R,G,B";
  }
  scene::EmitterOverride e;
  e.material = text.substr(0, eq);
  const std::string rgb = text.substr(eq + 1);
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? rgb.find(',', at) : rgb.size();
    if (end == std::string::npos) return "'" + text + "': expected three numbers R,G,B";
    const std::string_view tok(rgb.data() + at, end - at);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (tok.empty() || ec != std::errc() || ptr != tok.data() + tok.size()) {
      return "'" + text + "': '" + std::string(tok) + "' is not a number";
    }
    if (!std::isfinite(v) || v < 0.0) {
      return "'" + text + "': the emission must be finite and non-negative";
    }
    e.emission[k] = v;
    at = end + 1;
  }
  *out = std::move(e);
  return {};
}

}  // namespace nusselt::app
