// nusselt/robust/constructions.h — rounded constructions for measurement.
//
// The predicates decide; these functions construct. Their results feed areas, solid angles and
// form factors, never a decision: a constructed direction must not be passed back to a predicate
// as if it were an input point.
//
// Both are evaluated in double-word arithmetic from exact differences and rounded once, so each
// component is within one ulp of the exact value plus 2^-100 times the sum of the absolute values
// of its monomials. Scale: when the largest difference v - x of a circle (or the largest
// component of a plane normal) lies outside [2^-120, 2^120] in magnitude, that circle's inputs
// are first multiplied by a power of two (exactly), so the result is the stated vector times a
// positive power of two (its direction is what the callers use) and nothing overflows or
// underflows at any finite scale; the accuracy statement then holds relative to the largest
// difference (components far smaller than it may lose relative accuracy to underflow of their
// low parts). Inside that range no scaling takes place. Non-finite input gives non-finite output
// (no exception: these are not decisions).
#pragma once

#include "nusselt/robust/predicates.h"

namespace nusselt::robust {

// The oriented normal n_c of a great circle seen from x: (a - x) x (b - x) for an edge, n for a
// plane (see GreatCircle), times 2^k (k = 0 unless the inputs are out of range, see above). Not
// normalised. When the double-word cross product cancels below 2^-48 of its largest product (an
// edge whose end directions from x differ by less than about 2^-48, e.g. two points an ulp
// apart), it is recomputed in exact rationals and rounded once per component, so every
// component is within one ulp of the exact (scaled) value; zero exactly when a, b and x are
// collinear.
Vec3 CircleNormal(const Vec3& x, const GreatCircle& c);

// The direction n1 x n2 of the implicit point of two circles, times a positive power of two (not
// normalised; zero when the circles coincide or one is degenerate). When the double-word result
// cancels below 2^-47 of its largest monomial (nearly coincident circles), or either circle's
// normal cancels as in CircleNormal, it is recomputed in exact rationals and rounded once per
// component, so its direction is always accurate to about one ulp per component.
Vec3 ImplicitDirection(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2);

}  // namespace nusselt::robust
