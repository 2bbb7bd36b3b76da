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
//
// `nusselt-bench curves ...` runs the tolerance-curve study instead (curves/curves_command.h);
// it ends with a short run of these benchmarks (RunMicroBenchmarks) whose JSON it keeps.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bench_common.h"
#include "curves/curves_command.h"
#include "nusselt/robust/error.h"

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

namespace {

class QuietReporter final : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>&) override {}
};

void RegisterAll() {
  RegisterOrientBenchmarks();
  RegisterPlaneSideBenchmarks();
  RegisterImplicitSideBenchmarks();
  RegisterCompareAlongArcBenchmarks();
  RegisterClipBenchmarks();
  RegisterIrradianceBenchmarks();
  RegisterPolygonBspBenchmarks();
  RegisterOctreeBenchmarks();
}

void AddContext() {
  benchmark::AddCustomContext("nusselt_seed", std::to_string(kSeed));
  benchmark::AddCustomContext("nusselt_cases", std::to_string(kCases));
  benchmark::AddCustomContext("nusselt_build", NUSSELT_BENCH_BUILD);
}

// The micro-benchmark summary of the curves report: every predicate's filtered and exact stage
// against CGAL's on random (R) and degenerate (D) inputs, and the clipper against Nef_S2, briefly
// (0.05 s per benchmark; quick: only R and the 4-gons, 0.01 s), as JSON into json_path.
int RunMicroBenchmarks(const std::string& json_path, bool quick) {
  std::vector<std::string> args = {
      "nusselt-bench",
      quick ? "--benchmark_filter=^(orient|plane_side|implicit_side|compare_along_arc)/"
              "(filtered|cgal_epeck)/R$|^clip_intersection/.*/4$"
            : "--benchmark_filter=^(orient|plane_side|implicit_side|compare_along_arc)/"
              "(naive|filtered|exact|cgal_epeck|cgal_epick)/(R|D)$|^clip_intersection/",
      quick ? "--benchmark_min_time=0.01" : "--benchmark_min_time=0.05",
      "--benchmark_out=" + json_path, "--benchmark_out_format=json"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  int argc = static_cast<int>(argv.size());
  RegisterAll();
  benchmark::Initialize(&argc, argv.data());
  AddContext();
  // The console copy goes nowhere: the curves command prints its own summary; the JSON file
  // reporter of --benchmark_out writes the results.
  QuietReporter quiet;
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks(&quiet);
  benchmark::Shutdown();
  return ran > 0 ? 0 : 1;
}

}  // namespace
}  // namespace nusselt::bench

int main(int argc, char** argv) {
  using namespace nusselt::bench;
  if (argc > 1 && std::string(argv[1]) == "curves") {
    CurvesOptions o;
    const int parsed = ParseCurvesArgs(argc - 1, argv + 1, &o);
    if (parsed >= 0) return parsed;
    for (int i = 0; i < argc; ++i) {
      if (i > 0) o.command_line.push_back(' ');
      o.command_line.append(argv[i]);
    }
    o.run_microbench = RunMicroBenchmarks;
    try {
      return RunCurves(o);
    } catch (const std::exception& e) {
      // nusselt::Error's message starts with its code name ("bad-file: ...").
      std::fprintf(stderr, "nusselt-bench: error: %s\n", e.what());
      return 1;
    }
  }
  RegisterAll();

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  AddContext();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
