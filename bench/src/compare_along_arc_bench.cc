// compare_along_arc/<implementation>/<class>: CompareAlongArc(x, a, b, d1, d2) = sign(t1 - t2),
// t_i = (n_i . A) / (n_i . A - n_i . B) with A = a - x, B = b - x, n_i the normal of d_i.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <glm/geometric.hpp>

#include <array>
#include <stdexcept>
#include <vector>

#include "bench_common.h"

namespace nusselt::bench {
namespace {

using robust::internal::ImplicitSideExact;
using robust::internal::OrientExact;
using robust::internal::PlaneSideExact;
using verify::CompareAlongArcCase;

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

// The circle d crosses or touches the closed arc a -> b without containing it: the precondition
// of CompareAlongArc. Decided with the public (exact) CircleSide.
bool CrossesArc(const Vec3& x, const Vec3& a, const Vec3& b, const GreatCircle& d) {
  return robust::CircleSide(x, d, a) != robust::CircleSide(x, d, b);
}

// The first kCases generated cases (in index order) that satisfy the precondition, so every
// implementation times the same valid inputs and none throws.
const std::vector<CompareAlongArcCase>& Cases(InputClass c) {
  static std::array<std::vector<CompareAlongArcCase>, 4> cache;
  std::vector<CompareAlongArcCase>& cases = cache[static_cast<int>(c)];
  if (!cases.empty()) return cases;
  constexpr std::uint64_t kMaxTries = 64 * kCases;
  for (std::uint64_t i = 0; i < kMaxTries && cases.size() < kCases; ++i) {
    CompareAlongArcCase k = verify::GenerateCompareAlongArc(c, kSeed, i);
    if (CrossesArc(k.x, k.a, k.b, k.d1) && CrossesArc(k.x, k.a, k.b, k.d2)) cases.push_back(k);
  }
  if (cases.size() < kCases) {
    cases.clear();
    throw std::runtime_error("compare_along_arc: too few generated cases satisfy the precondition");
  }
  return cases;
}

// Calls `body(state, cases)` or marks the benchmark as failed when the cases cannot be generated.
template <class Body>
void WithCases(benchmark::State& state, InputClass c, Body body) {
  const std::vector<CompareAlongArcCase>* cases = nullptr;
  try {
    cases = &Cases(c);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    for ([[maybe_unused]] auto _ : state) {
    }
    return;
  }
  body(state, *cases);
}

// ---- naive: the textbook double computation of t1 - t2 ----
Vec3 NaiveNormal(const Vec3& x, const GreatCircle& d) {
  return d.is_plane() ? d.n() : glm::cross(d.a() - x, d.b() - x);
}

double CompareAlongArcNaive(const CompareAlongArcCase& k) {
  const Vec3 a = k.a - k.x, b = k.b - k.x;
  const Vec3 n1 = NaiveNormal(k.x, k.d1), n2 = NaiveNormal(k.x, k.d2);
  const double t1 = glm::dot(n1, a) / (glm::dot(n1, a) - glm::dot(n1, b));
  const double t2 = glm::dot(n2, a) / (glm::dot(n2, a) - glm::dot(n2, b));
  return t1 - t2;
}

// ---- exact: the exact stages only, chained as predicates.h documents ----
// sign(t1 - t2) = s1 * s2 * ImplicitSide(x, Edge(a, b), d2, d1), s_i = sign(n_i . A - n_i . B).
// Under the precondition n_i . A and n_i . B are not both zero and differ in sign, so s_i is the
// exact sign of n_i . A, or minus that of n_i . B when n_i . A = 0.
Sign SideExact(const Vec3& x, const GreatCircle& d, const Vec3& v) {
  return d.is_plane() ? PlaneSideExact(x, d.n(), v).sign : OrientExact(x, d.a(), d.b(), v).sign;
}

Sign DenominatorSignExact(const CompareAlongArcCase& k, const GreatCircle& d) {
  const Sign sa = SideExact(k.x, d, k.a);
  return sa != Sign::Zero ? sa : -SideExact(k.x, d, k.b);
}

Sign CompareAlongArcExact(const CompareAlongArcCase& k) {
  const Sign s = DenominatorSignExact(k, k.d1) * DenominatorSignExact(k, k.d2);
  return s * ImplicitSideExact(k.x, GreatCircle::Edge(k.a, k.b), k.d2, k.d1).sign;
}

// ---- cgal_epeck: the same t1 - t2 in CGAL's exact kernel ----
struct EpeckCircle {
  bool is_plane;
  Epeck::Point_3 a, b;
  Epeck::Vector_3 n;
};

struct EpeckCompareCase {
  Epeck::Point_3 x, a, b;
  EpeckCircle d1, d2;
};

Epeck::Point_3 ToPoint(const Vec3& p) { return Epeck::Point_3(p.x, p.y, p.z); }

EpeckCircle ToEpeck(const GreatCircle& c) {
  if (c.is_plane()) {
    return {true, Epeck::Point_3(), Epeck::Point_3(), Epeck::Vector_3(c.n().x, c.n().y, c.n().z)};
  }
  return {false, ToPoint(c.a()), ToPoint(c.b()), Epeck::Vector_3()};
}

EpeckCompareCase ToEpeck(const CompareAlongArcCase& k) {
  return {ToPoint(k.x), ToPoint(k.a), ToPoint(k.b), ToEpeck(k.d1), ToEpeck(k.d2)};
}

Epeck::Vector_3 Normal(const Epeck::Point_3& x, const EpeckCircle& c) {
  return c.is_plane ? c.n : CGAL::cross_product(c.a - x, c.b - x);
}

// t = (n . A) / (n . A - n . B) as a lazy exact rational (the denominator is non-zero under the
// precondition); then the exact comparison of t1 and t2.
CGAL::Comparison_result CompareAlongArcEpeck(const EpeckCompareCase& k) {
  const Epeck::Vector_3 a = k.a - k.x, b = k.b - k.x;
  const Epeck::Vector_3 n1 = Normal(k.x, k.d1), n2 = Normal(k.x, k.d2);
  const Epeck::FT n1a = n1 * a, n2a = n2 * a;
  const Epeck::FT t1 = n1a / (n1a - n1 * b);
  const Epeck::FT t2 = n2a / (n2a - n2 * b);
  return CGAL::compare(t1, t2);
}

void Naive(benchmark::State& state, InputClass c) {
  WithCases(state, c, [](benchmark::State& s, const std::vector<CompareAlongArcCase>& cases) {
    TimeCalls(s, cases, CompareAlongArcNaive);
  });
}

void Filtered(benchmark::State& state, InputClass c) {
  WithCases(state, c, [](benchmark::State& s, const std::vector<CompareAlongArcCase>& cases) {
    robust::ResetThreadPredicateStats();
    for (const CompareAlongArcCase& k : cases) {
      benchmark::DoNotOptimize(robust::CompareAlongArc(k.x, k.a, k.b, k.d1, k.d2));
    }
    SetStageShares(s, robust::ThreadPredicateStats().compare_along_arc);
    TimeCalls(s, cases, [](const CompareAlongArcCase& k) {
      return robust::CompareAlongArc(k.x, k.a, k.b, k.d1, k.d2);
    });
  });
}

void Exact(benchmark::State& state, InputClass c) {
  WithCases(state, c, [](benchmark::State& s, const std::vector<CompareAlongArcCase>& cases) {
    TimeCalls(s, cases, CompareAlongArcExact);
  });
}

void CgalEpeck(benchmark::State& state, InputClass c) {
  WithCases(state, c, [](benchmark::State& s, const std::vector<CompareAlongArcCase>& cases) {
    const auto epeck = ConvertAll(cases, [](const CompareAlongArcCase& k) { return ToEpeck(k); });
    TimeCalls(s, epeck, CompareAlongArcEpeck);
  });
}

}  // namespace

void RegisterCompareAlongArcBenchmarks() {
  for (InputClass c : verify::kAllInputClasses) {
    Register("compare_along_arc", "naive", c, Naive);
    Register("compare_along_arc", "filtered", c, Filtered);
    Register("compare_along_arc", "exact", c, Exact);
    Register("compare_along_arc", "cgal_epeck", c, CgalEpeck);
  }
}

}  // namespace nusselt::bench
