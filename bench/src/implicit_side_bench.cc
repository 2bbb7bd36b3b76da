// implicit_side/<implementation>/<class>: ImplicitSide(x, c1, c2, c3) = sign det(n1, n2, n3), the
// degree-6 predicate (n_i = (a_i - x) x (b_i - x) for an edge circle, the given n for a plane).
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <array>
#include <vector>

#include "bench_common.h"

namespace nusselt::bench {
namespace {

using robust::internal::ImplicitSideExact;
using robust::internal::ImplicitSideNaive;
using verify::ImplicitSideCase;

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

const std::vector<ImplicitSideCase>& Cases(InputClass c) {
  static std::array<std::vector<ImplicitSideCase>, 4> cache;
  std::vector<ImplicitSideCase>& cases = cache[static_cast<int>(c)];
  if (cases.empty()) cases = verify::GenerateImplicitSideCases(c, kSeed, kCases);
  return cases;
}

// A great circle in CGAL terms: the endpoints of an edge circle, or the normal of a plane circle.
struct EpeckCircle {
  bool is_plane;
  Epeck::Point_3 a, b;
  Epeck::Vector_3 n;
};

struct EpeckImplicitSideCase {
  Epeck::Point_3 x;
  EpeckCircle c1, c2, c3;
};

Epeck::Point_3 ToPoint(const Vec3& p) { return Epeck::Point_3(p.x, p.y, p.z); }

EpeckCircle ToEpeck(const GreatCircle& c) {
  if (c.is_plane())
    return {true, Epeck::Point_3(), Epeck::Point_3(), Epeck::Vector_3(c.n().x, c.n().y, c.n().z)};
  return {false, ToPoint(c.a()), ToPoint(c.b()), Epeck::Vector_3()};
}

EpeckImplicitSideCase ToEpeck(const ImplicitSideCase& k) {
  return {ToPoint(k.x), ToEpeck(k.c1), ToEpeck(k.c2), ToEpeck(k.c3)};
}

// The normal of a circle through x, as a lazy exact construction.
Epeck::Vector_3 Normal(const Epeck::Point_3& x, const EpeckCircle& c) {
  return c.is_plane ? c.n : CGAL::cross_product(c.a - x, c.b - x);
}

void Naive(benchmark::State& state, InputClass c) {
  TimeCalls(state, Cases(c),
            [](const ImplicitSideCase& k) { return ImplicitSideNaive(k.x, k.c1, k.c2, k.c3); });
}

void Filtered(benchmark::State& state, InputClass c) {
  const std::vector<ImplicitSideCase>& cases = Cases(c);
  robust::ResetThreadPredicateStats();
  for (const ImplicitSideCase& k : cases) {
    benchmark::DoNotOptimize(robust::ImplicitSide(k.x, k.c1, k.c2, k.c3));
  }
  SetStageShares(state, robust::ThreadPredicateStats().implicit_side);
  TimeCalls(state, cases,
            [](const ImplicitSideCase& k) { return robust::ImplicitSide(k.x, k.c1, k.c2, k.c3); });
}

void Exact(benchmark::State& state, InputClass c) {
  const std::vector<ImplicitSideCase>& cases = Cases(c);
  SetExactStageShares(state, cases, [](const ImplicitSideCase& k) {
    return ImplicitSideExact(k.x, k.c1, k.c2, k.c3).stage;
  });
  TimeCalls(state, cases, [](const ImplicitSideCase& k) {
    return ImplicitSideExact(k.x, k.c1, k.c2, k.c3).sign;
  });
}

// CGAL's exact kernel computing the same cross products and determinant: the differences and
// cross products are lazy exact constructions and are timed (they are the computation being
// compared); the points are built from the doubles before timing.
void CgalEpeck(benchmark::State& state, InputClass c) {
  const auto cases = ConvertAll(Cases(c), [](const ImplicitSideCase& k) { return ToEpeck(k); });
  TimeCalls(state, cases, [](const EpeckImplicitSideCase& k) {
    return CGAL::sign(CGAL::determinant(Normal(k.x, k.c1), Normal(k.x, k.c2), Normal(k.x, k.c3)));
  });
}

}  // namespace

void RegisterImplicitSideBenchmarks() {
  for (InputClass c : verify::kAllInputClasses) {
    Register("implicit_side", "naive", c, Naive);
    Register("implicit_side", "filtered", c, Filtered);
    Register("implicit_side", "exact", c, Exact);
    Register("implicit_side", "cgal_epeck", c, CgalEpeck);
  }
}

}  // namespace nusselt::bench
