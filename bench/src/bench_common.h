// bench/src/bench_common.h — shared machinery of nusselt-bench.
//
// Every benchmark is named <predicate>/<implementation>/<class> and times one call per iteration on
// a pre-generated array of kCases inputs (case i of verify's generator for kSeed and the class, the
// same inputs for every implementation of a class), converted to the implementation's input type
// before timing. Iteration k calls case k mod kCases, so consecutive calls see different cases.
#pragma once

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cases.h"
#include "nusselt/robust/stats.h"
#include "stages.h"

namespace nusselt::bench {

using robust::GreatCircle;
using robust::Sign;
using robust::Vec3;
using verify::InputClass;

// At least 4096 cases per benchmark (issue #2); a power of two so that wrapping is a mask.
inline constexpr std::size_t kCases = 4096;
static_assert((kCases & (kCases - 1)) == 0, "kCases must be a power of two");
// One seed for every benchmark, so every implementation of a class sees the same inputs.
inline constexpr std::uint64_t kSeed = 20240602;

// The timed loop: one call of `fn` on the next case per iteration, its result kept alive with
// DoNotOptimize, and items_per_second reported (one item = one predicate call).
template <class Case, class Fn>
void TimeCalls(benchmark::State& state, const std::vector<Case>& cases, Fn fn) {
  std::size_t i = 0;
  for ([[maybe_unused]] auto _ : state) {
    auto result = fn(cases[i]);
    benchmark::DoNotOptimize(result);
    i = (i + 1) & (kCases - 1);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// Converts every case with `convert` (untimed), e.g. doubles to CGAL points.
template <class Case, class Convert>
auto ConvertAll(const std::vector<Case>& cases, Convert convert) {
  std::vector<decltype(convert(cases.front()))> out;
  out.reserve(cases.size());
  for (const Case& k : cases) out.push_back(convert(k));
  return out;
}

// Counters "share_<stage>": the fraction of the kCases calls that each stage resolved, measured by
// one untimed pass over the cases. For `filtered` benchmarks from the robust/ stage counters of the
// predicate; for `exact` benchmarks from the stage the exact function reports.
void SetStageShares(benchmark::State& state, const robust::StageCounts& counts);
template <class Case, class Fn>
void SetExactStageShares(benchmark::State& state, const std::vector<Case>& cases, Fn exact) {
  robust::StageCounts counts;
  for (const Case& k : cases) {
    switch (exact(k)) {
      case robust::internal::Stage::kTriage:
        ++counts.triage;
        break;
      case robust::internal::Stage::kShortcut:
        ++counts.shortcut;
        break;
      case robust::internal::Stage::kRefine:
        ++counts.refine;
        break;
      case robust::internal::Stage::kExpansion:
        ++counts.expansion;
        break;
      case robust::internal::Stage::kGmp:
        ++counts.gmp;
        break;
    }
  }
  SetStageShares(state, counts);
}

// Registers `fn` as the benchmark "<predicate>/<implementation>/<class>" (no suffixes: the name is
// exactly this, which bench/report_predicates.py relies on).
template <class Fn>
void Register(const char* predicate, const char* implementation, InputClass c, Fn fn) {
  const std::string name =
      std::string(predicate) + "/" + implementation + "/" + verify::InputClassName(c);
  benchmark::RegisterBenchmark(name.c_str(), [c, fn](benchmark::State& state) { fn(state, c); });
}

// Registration, one function per predicate, called from main in this order.
void RegisterOrientBenchmarks();
void RegisterPlaneSideBenchmarks();
void RegisterImplicitSideBenchmarks();
void RegisterCompareAlongArcBenchmarks();
void RegisterClipBenchmarks();        // clip_intersection/<ours|cgal_nef>/<k> (clip_bench.cc)
void RegisterIrradianceBenchmarks();  // irradiance_bruteforce/<scene> (irradiance_bench.cc)
void RegisterPolygonBspBenchmarks();  // polygon_bsp_build/<scene>/<choice> (polygon_bsp_bench.cc)
void RegisterOctreeBenchmarks();      // octree_gather/<scene> (octree_bench.cc)

}  // namespace nusselt::bench
