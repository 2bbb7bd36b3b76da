// verify/src/reference.h — independent exact evaluation of every predicate (CGAL rationals).
//
// Each function evaluates the textbook formula of the predicate in CGAL's exact arithmetic
// (CGAL::Mpzf for the polynomials, CGAL::Gmpq rationals for divisions; a double converts to both
// without rounding), without any of robust/'s identities, filters or shortcuts:
//   Orient        sign det(a - x, b - x, c - x)
//   PlaneSide     sign n . (v - x)
//   CircleSide    sign n_c . (v - x), n_c = (a - x) x (b - x) for edges, n for planes
//   ImplicitSide  sign (n1 x n2) . n3
//   CompareAlongArc  t_i = (n_i . A) / (n_i . A - n_i . B) as exact rationals, sign(t1 - t2),
//                    after checking the precondition sign(n_i . A) != sign(n_i . B).
// No CGAL type appears here, so the header is cheap to include (target nusselt_verify_reference).
#pragma once

#include <string>

#include "cases.h"
#include "nusselt/robust/sign.h"

namespace nusselt::verify {

using robust::Sign;

Sign ReferenceOrient(const OrientCase& k);
Sign ReferencePlaneSide(const PlaneSideCase& k);
Sign ReferenceCircleSide(const Vec3& x, const GreatCircle& c, const Vec3& v);
Sign ReferenceImplicitSide(const ImplicitSideCase& k);

struct CompareAlongArcReference {
  bool precondition_holds;  // both d_i cross or touch the arc without containing it
  Sign sign;                // sign(t1 - t2); Zero when the precondition fails
};
CompareAlongArcReference ReferenceCompareAlongArc(const CompareAlongArcCase& k);

// The same formulas evaluated entirely in CGAL::Gmpq rationals: slower, used to test the
// functions above.
Sign ReferenceOrientGmpq(const OrientCase& k);
Sign ReferencePlaneSideGmpq(const PlaneSideCase& k);
Sign ReferenceImplicitSideGmpq(const ImplicitSideCase& k);
CompareAlongArcReference ReferenceCompareAlongArcGmpq(const CompareAlongArcCase& k);

// Check of a triage error bound: does |exact - value| <= bound hold, where exact is the exact
// value of the predicate's polynomial (det(a - x, b - x, c - x), n . (v - x) or
// (n1 x n2) . n3)? A NaN bound never holds; an infinite bound always holds; a non-finite value
// holds only with an infinite bound.
struct ErrorBoundCheck {
  bool holds;
  double error;             // |exact - value|, rounded to double
  double error_over_bound;  // |exact - value| / bound, rounded (0 when the error is 0)
  double exact;             // the exact value, rounded to double
};
ErrorBoundCheck CheckOrientErrorBound(const OrientCase& k, double value, double bound);
ErrorBoundCheck CheckPlaneSideErrorBound(const PlaneSideCase& k, double value, double bound);
ErrorBoundCheck CheckImplicitSideErrorBound(const ImplicitSideCase& k, double value, double bound);

// CGAL's own exact kernel (Exact_predicates_exact_constructions_kernel) on the orientation of
// the tetrahedron (x, a, b, c): a second, independent reference used to test the first.
Sign EpeckOrient(const OrientCase& k);

}  // namespace nusselt::verify
