// nusselt/octree/solution.h — SOLUTION.json: a global-pass solution saved for the renderer.
//
// The file is one JSON object:
//   {"format": "nusselt-solution", "version": 1,
//    "scene": {"source": "...", "faces": N, "fingerprint": "16 hex digits"},
//    "params": {"max_patch_size": s, "energy_threshold": t, "max_level": l},
//    "patches": P, "iterations": k, "residual": r, "max_row_sum_error": e,
//    "radiosity": [[front r, g, b, back r, g, b], ...]   (one per patch, P entries)}
// The radiosities are those of the octree BUILT by Octree::Build(scene, params) (on emission,
// the one the solve ran on), in its patch order; doubles are written with 17 significant digits
// so they read back bit for bit. The fingerprint (FNV-1a, 64 bits) hashes every face's vertex
// doubles and material index and every material's reflectance, emission and sidedness: a
// solution is refused for a scene it was not made for.
//
// To render: Octree built = Octree::Build(scene, s.params); CheckSolution(s, scene, built);
// Octree lit = built.Rebuilt(s.radiosity).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nusselt/octree/octree.h"
#include "nusselt/octree/radiosity.h"

namespace nusselt::octree {

struct Solution {
  std::string scene_source;
  std::size_t scene_faces = 0;
  std::uint64_t fingerprint = 0;
  OctreeParams params;
  int iterations = 0;
  double residual = 0.0, max_row_sum_error = 0.0;
  std::vector<SideRadiosity> radiosity;
};

// The fingerprint of the scene (see the file comment).
std::uint64_t SceneFingerprint(const scene::Scene& scene);

// A Solution of `solved` (the result of SolveRadiosity on `built`).
Solution MakeSolution(const scene::Scene& scene, const Octree& built,
                      const RadiositySolution& solved);

// Writes s to path. Throws kBadFile "PATH: cannot write" when it cannot.
void WriteSolution(const std::string& path, const Solution& s);

// Reads path. Throws kBadFile "PATH: reason" for a missing or malformed file (wrong format,
// missing or mistyped member, non-finite number, a radiosity array of the wrong length).
Solution ReadSolution(const std::string& path);

// Throws kBadFile "PATH: ..." (path: where s was read from, for the message) when s was made for
// another scene (fingerprint or face count) or does not have one radiosity per patch of `built`.
void CheckSolution(const Solution& s, const scene::Scene& scene, const Octree& built,
                   const std::string& path);

}  // namespace nusselt::octree
