// orient/<implementation>/<class>: Orient(x, a, b, c) = sign det(a - x, b - x, c - x).
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <vector>

#include "bench_common.h"

namespace nusselt::bench {
namespace {

using robust::internal::OrientExact;
using robust::internal::OrientNaive;
using verify::OrientCase;

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

const std::vector<OrientCase>& Cases(InputClass c) {
  static std::array<std::vector<OrientCase>, 4> cache;
  std::vector<OrientCase>& cases = cache[static_cast<int>(c)];
  if (cases.empty()) cases = verify::GenerateOrientCases(c, kSeed, kCases);
  return cases;
}

template <class K>
struct CgalOrientCase {
  typename K::Point_3 x, a, b, c;
};

template <class K>
CgalOrientCase<K> ToCgal(const OrientCase& k) {
  using P = typename K::Point_3;
  return {P(k.x.x, k.x.y, k.x.z), P(k.a.x, k.a.y, k.a.z), P(k.b.x, k.b.y, k.b.z),
          P(k.c.x, k.c.y, k.c.z)};
}

void Naive(benchmark::State& state, InputClass c) {
  TimeCalls(state, Cases(c), [](const OrientCase& k) { return OrientNaive(k.x, k.a, k.b, k.c); });
}

void Filtered(benchmark::State& state, InputClass c) {
  const std::vector<OrientCase>& cases = Cases(c);
  robust::ResetThreadPredicateStats();
  for (const OrientCase& k : cases) benchmark::DoNotOptimize(robust::Orient(k.x, k.a, k.b, k.c));
  SetStageShares(state, robust::ThreadPredicateStats().orient);
  TimeCalls(state, cases, [](const OrientCase& k) { return robust::Orient(k.x, k.a, k.b, k.c); });
}

void Exact(benchmark::State& state, InputClass c) {
  const std::vector<OrientCase>& cases = Cases(c);
  SetExactStageShares(state, cases,
                      [](const OrientCase& k) { return OrientExact(k.x, k.a, k.b, k.c).stage; });
  TimeCalls(state, cases, [](const OrientCase& k) { return OrientExact(k.x, k.a, k.b, k.c).sign; });
}

// CGAL's orientation(p, q, r, s) is the sign of det(q - p, r - p, s - p), so with p = x it is our
// Orient(x, a, b, c) with the same sign. Points are built before timing: this times the predicate.
template <class K>
void Cgal(benchmark::State& state, InputClass c) {
  const auto cases = ConvertAll(Cases(c), ToCgal<K>);
  TimeCalls(state, cases,
            [](const CgalOrientCase<K>& k) { return CGAL::orientation(k.x, k.a, k.b, k.c); });
}

}  // namespace

void RegisterOrientBenchmarks() {
  for (InputClass c : verify::kAllInputClasses) {
    Register("orient", "naive", c, Naive);
    Register("orient", "filtered", c, Filtered);
    Register("orient", "exact", c, Exact);
    Register("orient", "cgal_epeck", c, Cgal<Epeck>);
    Register("orient", "cgal_epick", c, Cgal<Epick>);
  }
}

}  // namespace nusselt::bench
