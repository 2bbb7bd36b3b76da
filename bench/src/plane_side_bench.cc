// plane_side/<implementation>/<class>: PlaneSide(x, n, v) = sign(n . (v - x)).
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <array>
#include <vector>

#include "bench_common.h"

namespace nusselt::bench {
namespace {

using robust::internal::PlaneSideExact;
using robust::internal::PlaneSideNaive;
using verify::PlaneSideCase;

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

const std::vector<PlaneSideCase>& Cases(InputClass c) {
  static std::array<std::vector<PlaneSideCase>, 4> cache;
  std::vector<PlaneSideCase>& cases = cache[static_cast<int>(c)];
  if (cases.empty()) cases = verify::GeneratePlaneSideCases(c, kSeed, kCases);
  return cases;
}

struct EpeckPlaneSideCase {
  Epeck::Point_3 x;
  Epeck::Vector_3 n;
  Epeck::Point_3 v;
};

EpeckPlaneSideCase ToEpeck(const PlaneSideCase& k) {
  return {Epeck::Point_3(k.x.x, k.x.y, k.x.z), Epeck::Vector_3(k.n.x, k.n.y, k.n.z),
          Epeck::Point_3(k.v.x, k.v.y, k.v.z)};
}

void Naive(benchmark::State& state, InputClass c) {
  TimeCalls(state, Cases(c), [](const PlaneSideCase& k) { return PlaneSideNaive(k.x, k.n, k.v); });
}

void Filtered(benchmark::State& state, InputClass c) {
  const std::vector<PlaneSideCase>& cases = Cases(c);
  robust::ResetThreadPredicateStats();
  for (const PlaneSideCase& k : cases) benchmark::DoNotOptimize(robust::PlaneSide(k.x, k.n, k.v));
  SetStageShares(state, robust::ThreadPredicateStats().plane_side);
  TimeCalls(state, cases, [](const PlaneSideCase& k) { return robust::PlaneSide(k.x, k.n, k.v); });
}

void Exact(benchmark::State& state, InputClass c) {
  const std::vector<PlaneSideCase>& cases = Cases(c);
  SetExactStageShares(state, cases,
                      [](const PlaneSideCase& k) { return PlaneSideExact(k.x, k.n, k.v).stage; });
  TimeCalls(state, cases,
            [](const PlaneSideCase& k) { return PlaneSideExact(k.x, k.n, k.v).sign; });
}

// CGAL's exact kernel computing the same thing: the lazy difference v - x (timed: it is part of
// the computation), its scalar product with n and the exact sign of that number.
void CgalEpeck(benchmark::State& state, InputClass c) {
  const auto cases = ConvertAll(Cases(c), ToEpeck);
  TimeCalls(state, cases, [](const EpeckPlaneSideCase& k) {
    return CGAL::sign(CGAL::scalar_product(k.n, k.v - k.x));
  });
}

}  // namespace

void RegisterPlaneSideBenchmarks() {
  for (InputClass c : verify::kAllInputClasses) {
    Register("plane_side", "naive", c, Naive);
    Register("plane_side", "filtered", c, Filtered);
    Register("plane_side", "exact", c, Exact);
    Register("plane_side", "cgal_epeck", c, CgalEpeck);
  }
}

}  // namespace nusselt::bench
