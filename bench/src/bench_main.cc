// nusselt-bench — timings of the robust/ predicates, stage by stage, against plain doubles and
// CGAL.
//
// Benchmarks are named <predicate>/<implementation>/<class>:
//   predicate       orient, plane_side, implicit_side, compare_along_arc (see predicates.h);
//   implementation  naive       plain double evaluation, no filter (signs can be wrong);
//                   filtered    the public predicate: triage, shortcuts, expansions, GMP;
//                   exact       the exact stage alone (shortcuts, expansions, GMP; no triage);
//                   cgal_epeck  CGAL::Exact_predicates_exact_constructions_kernel computing the
//                               same products and determinant (lazy exact constructions);
//                   cgal_epick  CGAL::Exact_predicates_inexact_constructions_kernel's
//                               Orientation_3 (orient only: it has no exact constructions);
//   class           R, D, Z, X: the input classes of verify/src/cases.h.
// All implementations of one predicate and class run on the same kCases inputs (bench_common.h).
// clip_intersection/<ours|cgal_nef>/<k> times the intersection of two convex k-gons
// (clip_bench.cc); polygon_bsp_build/<scene>/<choice> the 3D BSP build of a real scene with each
// splitter choice (polygon_bsp_bench.cc).
// filtered and exact benchmarks carry counters share_{triage,shortcut,refine,expansion,gmp}: the
// fraction of the cases each stage resolved.
//
// All standard Google Benchmark flags work (--benchmark_filter, --benchmark_format=json,
// --benchmark_repetitions, --benchmark_min_time, --benchmark_out, ...).
// bench/report_predicates.py reads the JSON and checks the ratios issue #2 asks for.
#include <benchmark/benchmark.h>

#include <string>

#include "bench_common.h"

#ifndef NUSSELT_BENCH_BUILD
#define NUSSELT_BENCH_BUILD "unknown"
#endif

namespace nusselt::bench {

void SetStageShares(benchmark::State& state, const robust::StageCounts& counts) {
  const double total = static_cast<double>(counts.total());
  if (total == 0) return;
  state.counters["share_triage"] = static_cast<double>(counts.triage) / total;
  state.counters["share_shortcut"] = static_cast<double>(counts.shortcut) / total;
  state.counters["share_refine"] = static_cast<double>(counts.refine) / total;
  state.counters["share_expansion"] = static_cast<double>(counts.expansion) / total;
  state.counters["share_gmp"] = static_cast<double>(counts.gmp) / total;
}

}  // namespace nusselt::bench

int main(int argc, char** argv) {
  using namespace nusselt::bench;
  RegisterOrientBenchmarks();
  RegisterPlaneSideBenchmarks();
  RegisterImplicitSideBenchmarks();
  RegisterCompareAlongArcBenchmarks();
  RegisterClipBenchmarks();
  RegisterIrradianceBenchmarks();
  RegisterPolygonBspBenchmarks();
  RegisterOctreeBenchmarks();

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("nusselt_seed", std::to_string(kSeed));
  benchmark::AddCustomContext("nusselt_cases", std::to_string(kCases));
  benchmark::AddCustomContext("nusselt_build", NUSSELT_BENCH_BUILD);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
