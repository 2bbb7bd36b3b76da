// octree_gather/<scene>: the exact gather over the octree (octree/gather.h) at one point, as the
// global pass (a row of F) and the renderer (a pixel's surface point) call it.
//   living-room  builtin:living-room with the default OctreeParams (2,970 patches), built on the
//                emission.
// Points: 64 patch centres spread evenly over the patch list, each with its patch's normal and
// its own face excluded (what SolveRadiosity does for one row). Counters per call: the fraction
// of points where the traversal stopped on a fully covered hemisphere, leaves projected, voxels
// skipped as covered, convex pieces taken, exact predicate calls (robust/stats.h: a measure of
// the work that does not depend on the machine's load).
#include <cstdint>
#include <utility>
#include <vector>

#include "bench_common.h"
#include "nusselt/octree/gather.h"
#include "nusselt/octree/octree.h"
#include "nusselt/scene/builtin.h"

namespace nusselt::bench {
namespace {

void Gather(benchmark::State& state, const scene::Scene& scene) {
  const octree::Octree o = octree::Octree::Build(scene, octree::OctreeParams{});
  std::vector<std::size_t> points;
  for (std::size_t k = 0; k < 64; ++k) points.push_back(k * o.patches().size() / 64);
  std::size_t i = 0, calls = 0, full = 0, leaves = 0, skipped = 0, pieces = 0;
  const auto predicates = [] {
    const robust::PredicateStats s = robust::ThreadPredicateStats();
    return s.orient.total() + s.plane_side.total() + s.implicit_side.total() +
           s.compare_along_arc.total();
  };
  const std::uint64_t predicates_before = predicates();
  for ([[maybe_unused]] auto _ : state) {
    const octree::Patch& p = o.patches()[points[i]];
    octree::GatherOptions go;
    go.exclude_face = p.face;
    const octree::GatherResult g = octree::Gather(o, p.centre, p.normal, go);
    benchmark::DoNotOptimize(g.H);
    ++calls;
    full += g.fully_covered;
    leaves += g.voxels_projected;
    skipped += g.voxels_skipped;
    pieces += g.pieces_projected;
    i = (i + 1) % points.size();
  }
  const double c = calls ? static_cast<double>(calls) : 1.0;
  state.counters["predicates"] = static_cast<double>(predicates() - predicates_before) / c;
  state.counters["patches"] = static_cast<double>(o.patches().size());
  state.counters["fully_covered"] = static_cast<double>(full) / c;
  state.counters["leaves_projected"] = static_cast<double>(leaves) / c;
  state.counters["voxels_skipped"] = static_cast<double>(skipped) / c;
  state.counters["pieces_taken"] = static_cast<double>(pieces) / c;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace

void RegisterOctreeBenchmarks() {
  benchmark::RegisterBenchmark("octree_gather/living-room", [](benchmark::State& st) {
    Gather(st, scene::BuiltinScene("living-room"));
  })->Unit(benchmark::kMillisecond);
}

}  // namespace nusselt::bench
