// irradiance_bruteforce/<scene>: exact irradiance at one point by brute force over all faces
// (scene::Irradiance: 3D BSP order, exact projection, spherical coverage BSP, eq. 3-4).
// Scenes are generated here, deterministically, so the benchmark needs no files:
//   room3k  a 6 x 4 x 3 room whose walls are split into 20 x 20 patches, furnished with 20 boxes
//           of 24 patches (some through each other and through the floor) and one emitting
//           ceiling panel: 2,881 faces;
//   room300 the same with 6 x 6 patches per wall and 5 boxes: 337 faces.
// Each iteration evaluates the next of 64 points (inside the room, outside the boxes, random
// normals), so every call is a different point.
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "bench_common.h"
#include "nusselt/scene/exact_scene.h"
#include "nusselt/test_support/shapes.h"
#include "nusselt/test_support/split_mix.h"

namespace nusselt::bench {
namespace {

using robust::Vec3;

using Rng = test_support::SplitMix64;

// Box [lo, hi], faces split into n x n patches, facing inward or outward.
void AddBox(std::vector<scene::Face>& faces, const Vec3& lo, const Vec3& hi, bool inward, int n) {
  for (std::vector<Vec3>& q : test_support::BoxQuads(lo, hi, inward, n, n)) {
    scene::Face f;
    f.vertices = std::move(q);
    faces.push_back(f);
  }
}

struct BenchScene {
  std::vector<scene::Face> faces;
  std::vector<scene::SideRadiosity> radiosity;  // one per face
  std::vector<std::pair<Vec3, Vec3>> points;
};

BenchScene Room(int wall_patches, int boxes) {
  BenchScene s;
  Rng rng(12345);
  const Vec3 room(6.0, 4.0, 3.0);
  AddBox(s.faces, Vec3(0.0), room, true, wall_patches);
  std::vector<std::pair<Vec3, Vec3>> solids;
  for (int b = 0; b < boxes; ++b) {
    const Vec3 lo(0.2 + 5.0 * rng.Unit(), 0.2 + 3.2 * rng.Unit(), -0.2 + 2.0 * rng.Unit());
    const Vec3 size(0.1 + 0.6 * rng.Unit(), 0.1 + 0.6 * rng.Unit(), 0.1 + 0.8 * rng.Unit());
    AddBox(s.faces, lo, lo + size, false, 2);
    solids.push_back({lo, lo + size});
  }
  scene::Face light;
  light.vertices = {Vec3(2.5, 1.5, 2.99), Vec3(2.5, 2.5, 2.99), Vec3(3.5, 2.5, 2.99),
                    Vec3(3.5, 1.5, 2.99)};  // facing down
  s.faces.push_back(light);
  s.radiosity.resize(s.faces.size());  // only the light emits, from its front
  s.radiosity.back().front = Vec3(17.0, 12.0, 4.0);
  while (s.points.size() < 64) {
    const Vec3 p(0.05 + 5.9 * rng.Unit(), 0.05 + 3.9 * rng.Unit(), 0.05 + 2.8 * rng.Unit());
    bool inside = false;
    for (const auto& [lo, hi] : solids) {
      inside |=
          p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
    }
    if (inside) continue;
    const Vec3 n(2.0 * rng.Unit() - 1.0, 2.0 * rng.Unit() - 1.0, 2.0 * rng.Unit() - 1.0);
    s.points.push_back({p, n});
  }
  return s;
}

void Irradiance(benchmark::State& state, int wall_patches, int boxes) {
  BenchScene s = Room(wall_patches, boxes);
  const std::size_t faces = s.faces.size();
  const scene::ExactScene exact(s.faces, s.radiosity);
  std::size_t i = 0, projected = 0, calls = 0;
  for ([[maybe_unused]] auto _ : state) {
    const auto& [p, n] = s.points[i];
    const scene::PointIrradiance r = scene::Irradiance(exact, p, n);
    benchmark::DoNotOptimize(r.H);
    projected += r.patches_projected;
    ++calls;
    i = (i + 1) % s.points.size();
  }
  state.counters["faces"] = static_cast<double>(faces);
  state.counters["pieces"] = static_cast<double>(exact.piece_count());
  state.counters["patches_projected"] =
      calls ? static_cast<double>(projected) / static_cast<double>(calls) : 0.0;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace

void RegisterIrradianceBenchmarks() {
  benchmark::RegisterBenchmark("irradiance_bruteforce/room3k", [](benchmark::State& st) {
    Irradiance(st, 20, 20);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("irradiance_bruteforce/room300", [](benchmark::State& st) {
    Irradiance(st, 6, 5);
  })->Unit(benchmark::kMillisecond);
}

}  // namespace nusselt::bench
