// verify/src/cases.h — seeded generators of predicate inputs in four classes.
//
// Shared by the cross-check tests, `nusselt-verify predicates` and `nusselt-bench`, so that every
// tool sees the same distributions. No CGAL here: this is target nusselt_verify_cases.
//
// Classes (issue #2):
//   R  random well-conditioned: coordinates uniform in [-1, 1] (x too), generic position;
//   D  nearly degenerate: exactly coplanar / co-circular / concurrent configurations built from
//      rounded constructions and then perturbed by a few ulps, so the true sign is tiny and
//      either sign or zero can occur;
//   Z  exactly degenerate: small-integer and dyadic coordinates that are exactly coplanar,
//      shared endpoints, repeated points, a vertex that is an endpoint of the edge, repeated
//      circles, degenerate circles;
//   X  extreme magnitudes: 1e-300 ... 1e300, subnormals, mixed scales within one case.
//
// A generator is deterministic in (seed, index): case i of a given seed is the same on every
// machine and in every tool, so a disagreement is reproduced from (class, seed, index) alone.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nusselt/robust/predicates.h"

namespace nusselt::verify {

using robust::GreatCircle;
using robust::Vec3;

enum class InputClass { kRandom, kNearDegenerate, kExactDegenerate, kExtreme };
inline constexpr InputClass kAllInputClasses[] = {InputClass::kRandom, InputClass::kNearDegenerate,
                                                  InputClass::kExactDegenerate,
                                                  InputClass::kExtreme};

// "R", "D", "Z", "X".
const char* InputClassName(InputClass c);
std::optional<InputClass> ParseInputClass(std::string_view name);

struct OrientCase {
  Vec3 x, a, b, c;
};
struct PlaneSideCase {
  Vec3 x, n, v;
};
struct ImplicitSideCase {
  Vec3 x;
  GreatCircle c1, c2, c3;
};
// d1 and d2 are meant to cross the arc a -> b; generators aim for the precondition of
// robust::CompareAlongArc, but a case may violate it (checkers then expect the exception).
struct CompareAlongArcCase {
  Vec3 x, a, b;
  GreatCircle d1, d2;
};

OrientCase GenerateOrient(InputClass c, std::uint64_t seed, std::uint64_t index);
PlaneSideCase GeneratePlaneSide(InputClass c, std::uint64_t seed, std::uint64_t index);
ImplicitSideCase GenerateImplicitSide(InputClass c, std::uint64_t seed, std::uint64_t index);
CompareAlongArcCase GenerateCompareAlongArc(InputClass c, std::uint64_t seed, std::uint64_t index);

// Convenience: cases [0, count) of one seed.
std::vector<OrientCase> GenerateOrientCases(InputClass c, std::uint64_t seed, std::size_t count);
std::vector<PlaneSideCase> GeneratePlaneSideCases(InputClass c, std::uint64_t seed,
                                                  std::size_t count);
std::vector<ImplicitSideCase> GenerateImplicitSideCases(InputClass c, std::uint64_t seed,
                                                        std::size_t count);
std::vector<CompareAlongArcCase> GenerateCompareAlongArcCases(InputClass c, std::uint64_t seed,
                                                              std::size_t count);

// Exact textual form of a case (hex floats, "%a"), one line per point, for reproducer files.
std::string Describe(const OrientCase& k);
std::string Describe(const PlaneSideCase& k);
std::string Describe(const ImplicitSideCase& k);
std::string Describe(const CompareAlongArcCase& k);

}  // namespace nusselt::verify
