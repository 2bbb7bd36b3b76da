// localpass/app/lit_octree.cc — the radiosity a local pass gathers (lit_octree.h).
#include "lit_octree.h"

#include <chrono>
#include <utility>
#include <vector>

#include "nusselt/octree/radiosity.h"
#include "nusselt/octree/solution.h"
#include "nusselt/robust/error.h"

namespace nusselt::app {

void AddOctreeArguments(CLI::App* command, OctreeArguments* args) {
  command->add_option("--max-patch-size", args->max_patch_size, "Octree: largest patch diagonal");
  command->add_option("--energy-threshold", args->energy_threshold, "Octree: eq. 6 threshold");
  command->add_option("--max-level", args->max_level, "Octree: deepest level");
}

LitOctree LightOctree(const scene::Scene& scene, const LightOptions& o) {
  LitOctree out;
  octree::OctreeParams& params = out.params;
  if (o.octree.max_patch_size >= 0.0) params.max_patch_size = o.octree.max_patch_size;
  if (o.octree.energy_threshold >= 0.0) params.energy_threshold = o.octree.energy_threshold;
  if (o.octree.max_level >= 0) params.max_level = o.octree.max_level;
  nlohmann::ordered_json& global = out.global;
  const auto start = std::chrono::steady_clock::now();
  if (!o.solution.empty()) {
    const octree::Solution s = octree::ReadSolution(o.solution);
    const auto differs = [&](bool given, double mine, double theirs, const char* name) {
      if (given && mine != theirs) {
        throw Error(ErrorCode::kBadFile, o.solution + ": made with " + name + " " +
                                             std::to_string(theirs) + ", not the " +
                                             std::to_string(mine) + " given");
      }
    };
    differs(o.octree.max_patch_size >= 0.0, params.max_patch_size, s.params.max_patch_size,
            "--max-patch-size");
    differs(o.octree.energy_threshold >= 0.0, params.energy_threshold, s.params.energy_threshold,
            "--energy-threshold");
    differs(o.octree.max_level >= 0, params.max_level, s.params.max_level, "--max-level");
    params = s.params;
    const octree::Octree built = octree::Octree::Build(scene, params);
    octree::CheckSolution(s, scene, built, o.solution);
    out.octree = std::make_shared<const octree::Octree>(built.Rebuilt(s.radiosity));
    global["solution"] = o.solution;
    global["iterations"] = s.iterations;
    global["residual"] = s.residual;
  } else if (o.direct) {
    out.octree = std::make_shared<const octree::Octree>(octree::Octree::Build(scene, params));
    global["direct"] = true;
  } else {
    const octree::Octree built = octree::Octree::Build(scene, params);
    octree::RadiosityOptions ro;
    ro.threads = o.threads;
    ro.progress = o.progress;
    const octree::RadiositySolution sol = octree::SolveRadiosity(built, ro);
    out.octree = std::make_shared<const octree::Octree>(built.Rebuilt(sol.radiosity));
    global["iterations"] = sol.iterations;
    global["residual"] = sol.residual;
    global["converged"] = sol.converged;
  }
  global["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::shared_ptr<const scene::ExactScene> BruteForceScene(const scene::Scene& scene,
                                                         const octree::Octree* lit) {
  if (lit == nullptr) {
    return std::make_shared<const scene::ExactScene>(scene, scene::DirectRadiosity(scene));
  }
  std::vector<scene::Face> faces;
  std::vector<scene::SideRadiosity> b;
  std::vector<int> rank;
  for (const octree::Patch& p : lit->patches()) {
    faces.push_back(scene::Face{p.vertices, -1, {}});
    b.push_back(p.radiosity);
    rank.push_back(p.face);
  }
  return std::make_shared<const scene::ExactScene>(faces, b, rank);
}

}  // namespace nusselt::app
