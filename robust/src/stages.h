// robust/src/stages.h — internal: each stage of each predicate, reachable on its own.
//
// Not installed. Tests and benchmarks link the internal target nusselt_robust_internal to reach
// the triage, exact, expansion and GMP stages separately, so that a too-tight error bound or a
// dead branch shows up. The public predicates in <nusselt/robust/predicates.h> chain them.
//
// Preconditions common to every function here: all coordinates finite (the public API checks
// this; these functions do not).
#pragma once

#include <optional>

#include "nusselt/robust/predicates.h"

namespace nusselt::robust::internal {

// Which stage decided a sign (mirrors the fields of StageCounts).
enum class Stage { kTriage, kShortcut, kRefine, kExpansion, kGmp };

struct Decided {
  Sign sign;
  Stage stage;
};

// A triage evaluation: the double value of the polynomial and a bound on its absolute error,
// |exact - value| <= bound. The sign is certain when |value| > bound. For non-finite or
// overflowing input the bound is +inf or NaN, so the triage is never certain.
struct TriageValue {
  double value;
  double bound;
};

// ---- Triage stages: certain sign or nullopt ("uncertain"). Never returns Sign::Zero. ----
TriageValue OrientTriageValue(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);
std::optional<Sign> OrientTriage(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);
TriageValue PlaneSideTriageValue(const Vec3& x, const Vec3& n, const Vec3& v);
std::optional<Sign> PlaneSideTriage(const Vec3& x, const Vec3& n, const Vec3& v);
TriageValue ImplicitSideTriageValue(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                                    const GreatCircle& c3);
std::optional<Sign> ImplicitSideTriage(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                                       const GreatCircle& c3);

// CompareAlongArc's triage: the four side values and its degree-6 determinant in one pass. A
// certain sign, or nullopt when any of the five values is uncertain or when the side values show
// that the precondition fails (the public predicate then decides or throws on its slow path).
std::optional<Sign> CompareAlongArcTriage(const Vec3& x, const Vec3& a, const Vec3& b,
                                          const GreatCircle& d1, const GreatCircle& d2);

// ---- Exact stages: shortcuts, then expansions or GMP. Exact for every finite input. ----
Decided OrientExact(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);
Decided PlaneSideExact(const Vec3& x, const Vec3& n, const Vec3& v);
Decided ImplicitSideExact(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                          const GreatCircle& c3);

// ---- Sub-stages of the exact stage. ----
// True when every coordinate involved is 0 or has magnitude in [2^-k, 2^k] for the predicate's k
// (see predicates.cc), so that expansion arithmetic can neither underflow nor overflow.
bool OrientExpansionSafe(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);
bool PlaneSideExpansionSafe(const Vec3& x, const Vec3& n, const Vec3& v);
bool ImplicitSideExpansionSafe(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                               const GreatCircle& c3);
// Refine stage: double-word evaluation with error bound 2^-100 times the permanent (refine.cc);
// precondition: the matching *ExpansionSafe() holds. Certain sign or nullopt, never Zero.
std::optional<Sign> OrientRefine(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);
std::optional<Sign> ImplicitSideRefine(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                                       const GreatCircle& c3);
// Expansion arithmetic; precondition: the matching *ExpansionSafe() holds. Returns nullopt only
// when an intermediate expansion would exceed its fixed capacity (the caller then uses GMP).
std::optional<Sign> OrientExpansion(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);
std::optional<Sign> PlaneSideExpansion(const Vec3& x, const Vec3& n, const Vec3& v);
std::optional<Sign> ImplicitSideExpansion(const Vec3& x, const GreatCircle& c1,
                                          const GreatCircle& c2, const GreatCircle& c3);
// GMP integers on the inputs scaled by a common power of two: exact for every finite input.
Sign OrientGmp(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);
Sign PlaneSideGmp(const Vec3& x, const Vec3& n, const Vec3& v);
Sign ImplicitSideGmp(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                     const GreatCircle& c3);

// ---- Naive references for benchmarks and demonstrations: plain double, no filter. ----
// These are what a program without robust predicates computes; their signs can be wrong.
double OrientNaive(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);
double PlaneSideNaive(const Vec3& x, const Vec3& n, const Vec3& v);
// Textbook form: normals n_i by cross products, then (n1 x n2) . n3.
double ImplicitSideNaive(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                         const GreatCircle& c3);

}  // namespace nusselt::robust::internal
