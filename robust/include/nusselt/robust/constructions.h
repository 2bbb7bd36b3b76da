// nusselt/robust/constructions.h — rounded constructions for measurement.
//
// The predicates decide; these functions construct. Their results feed areas, solid angles and
// form factors, never a decision: a constructed direction must not be passed back to a predicate
// as if it were an input point.
//
// Both are evaluated in double-word arithmetic from exact differences and rounded once, so each
// component is within one ulp of the exact value plus 2^-100 times the sum of the absolute values
// of its monomials (for all coordinates within [2^-120, 2^120] in magnitude, or zero; outside that
// range double-word parts may underflow and the result is only as accurate as plain double
// arithmetic). Non-finite input gives non-finite output (no exception: these are not decisions).
#pragma once

#include "nusselt/robust/predicates.h"

namespace nusselt::robust {

// The oriented normal n_c of a great circle seen from x: (a - x) x (b - x) for an edge, n for a
// plane (see GreatCircle). Not normalised.
Vec3 CircleNormal(const Vec3& x, const GreatCircle& c);

// The direction n1 x n2 of the implicit point of two circles (not normalised; zero when the
// circles coincide or one is degenerate).
Vec3 ImplicitDirection(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2);

}  // namespace nusselt::robust
