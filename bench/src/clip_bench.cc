// clip_intersection/<implementation>/<k>: the intersection of two overlapping random convex
// k-gons seen from x (k = 4, 8, 16), on the same kClipPairs pairs for both implementations
// (verify's GenerateConvexPair(k, kSeed, i)):
//   ours      hemisphere::Intersection on the regions of the two polygons (exact, regularised);
//   cgal_nef  CGAL Nef_polyhedron_S2 (Homogeneous<Gmpz>) intersection `*` of the two polygons
//             built beforehand (untimed) as intersections of half-spheres; the regularisation
//             pass is not timed, so this is a lower bound of Nef_S2's cost for the same result.
// One item = one intersection; iteration i uses pair i mod kClipPairs.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <string>
#include <vector>

#include "bench_common.h"
#include "clip_cases.h"
#include "nef_check.h"
#include "nusselt/hemisphere/boolean.h"

namespace nusselt::bench {
namespace {

constexpr std::size_t kClipPairs = 32;

const std::vector<verify::ClipPair>& Pairs(int k) {
  static std::vector<verify::ClipPair> cache[17];
  std::vector<verify::ClipPair>& pairs = cache[k];
  if (pairs.empty()) {
    for (std::size_t i = 0; i < kClipPairs; ++i) {
      pairs.push_back(verify::GenerateConvexPair(k, kSeed, i));
    }
  }
  return pairs;
}

void Ours(benchmark::State& state, int k) {
  struct Input {
    Vec3 x;
    hemisphere::Region a, b;
  };
  std::vector<Input> in;
  double vertices = 0;
  for (const verify::ClipPair& p : Pairs(k)) {
    in.push_back(Input{p.x, verify::BuildOurs(p, p.a), verify::BuildOurs(p, p.b)});
    vertices +=
        static_cast<double>(hemisphere::Intersection(p.x, in.back().a, in.back().b).vertex_count());
  }
  std::size_t i = 0;
  for ([[maybe_unused]] auto _ : state) {
    hemisphere::Region r = hemisphere::Intersection(in[i].x, in[i].a, in[i].b);
    benchmark::DoNotOptimize(r);
    i = (i + 1) % in.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["result_vertices"] = vertices / static_cast<double>(in.size());
}

void CgalNef(benchmark::State& state, int k) {
  struct Input {
    verify::NefRegion a, b;
  };
  std::vector<Input> in;
  for (const verify::ClipPair& p : Pairs(k)) {
    in.push_back(Input{verify::BuildNef(p, p.a), verify::BuildNef(p, p.b)});
  }
  std::size_t i = 0;
  for ([[maybe_unused]] auto _ : state) {
    verify::NefRegion r =
        verify::NefBoolean(in[i].a, in[i].b, hemisphere::BooleanOp::kIntersection, false);
    benchmark::DoNotOptimize(r);
    i = (i + 1) % in.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace

void RegisterClipBenchmarks() {
  for (int k : {4, 8, 16}) {
    // (Names built with append: GCC 12 warns falsely on operator+ of short literals.)
    std::string ours = "clip_intersection/ours/", nef = "clip_intersection/cgal_nef/";
    ours.append(std::to_string(k));
    nef.append(std::to_string(k));
    benchmark::RegisterBenchmark(ours.c_str(), [k](benchmark::State& s) { Ours(s, k); });
    benchmark::RegisterBenchmark(nef.c_str(), [k](benchmark::State& s) {
      CgalNef(s, k);
    })->Unit(benchmark::kMillisecond);
  }
}

}  // namespace nusselt::bench
