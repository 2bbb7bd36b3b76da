// nusselt/robust/predicates.h — exact spherical predicates seen from a projection centre x.
//
// The hemisphere above a point x is where nusselt projects the scene. Directions are never
// normalised for decisions: a scene point v stands for the direction v - x, and every decision is
// the exact sign of a polynomial in the input doubles. Each predicate chains
//
//   1. a triage stage: double evaluation with a rigorous error bound (semi-static filter); it
//      answers only when the sign is certain;
//   2. shortcuts for exact zeros that meshes produce all the time: combinatorial ones (shared
//      endpoints, a vertex that is an endpoint of an edge, a repeated circle), a grid
//      certificate (inputs on a common dyadic grid 2^g make the value a multiple of 2^(k g), so
//      an uncertain triage below that step proves zero), and for ImplicitSide the exact signs of
//      its four degree-3 factors when they decide the 2x2 determinant;
//   3. for Orient and ImplicitSide, a refine stage: the same polynomial in double-word
//      arithmetic with exact differences and an error bound of ~64 u^2 times the permanent
//      (u = 2^-53), which decides nearly degenerate inputs without exact arithmetic;
//   4. an exact stage: floating-point expansion arithmetic (error-free sums and products) when
//      every input lies in a range where no intermediate can underflow or overflow;
//   5. otherwise GMP integer arithmetic on the inputs scaled by a common power of two.
//
// The answer never depends on which stage produced it. Counters of how many calls each stage
// resolved are in <nusselt/robust/stats.h>.
//
// ## The closed set of objects
//
// - explicit point: a scene point v (direction v - x);
// - great circle through x: either the plane through x, a and b (GreatCircle::Edge(a, b), normal
//   (a - x) x (b - x)), or the plane through x with a given normal n (GreatCircle::Plane(n); the
//   horizon of x is Plane(N));
// - implicit point: the direction n1 x n2 of the intersection of two great circles.
//
// A spherical clipper that only splits by circles of this kind (patch edges and the horizon) only
// ever creates implicit points of two such circles, and all its decisions are
//   - the side of an explicit point w.r.t. a circle       -> Orient / PlaneSide / CircleSide,
//   - the side of an implicit point w.r.t. a circle       -> ImplicitSide (degree <= 6),
//   - the order of two implicit points along an edge arc  -> CompareAlongArc (reduces to
//     ImplicitSide),
// so the set is closed: no predicate is ever evaluated on a constructed (rounded) point and the
// degree never grows beyond 6, however many operations are chained. Equality of two implicit
// points, or whether an implicit point lies on an arc, are combinations of these signs.
//
// ## Input
//
// All functions take plain doubles. Every coordinate must be finite: a NaN or an infinity is
// rejected by throwing nusselt::Error with code kNonFiniteInput (never a wrong sign). Finite
// inputs of any magnitude, subnormals included, are handled exactly.
//
// ## Orientation convention
//
// Right-handed: Orient(x, a, b, c) is Positive when c - x points to the side of the plane through
// x, a, b into which (a - x) x (b - x) points, i.e. det(a - x, b - x, c - x) > 0. Seen from x,
// with c on the positive side, the directions to a and b turn counter-clockwise from a to b.
#pragma once

#include <cmath>

#include <glm/vec3.hpp>

#include "nusselt/robust/sign.h"

namespace nusselt::robust {

using Vec3 = glm::dvec3;

// True when no coordinate of v is a NaN or an infinity: what every predicate requires of its
// arguments (the library's one finiteness test; predicates throw kNonFiniteInput otherwise).
inline bool IsFinite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A great circle through the projection centre x (the centre is passed to each predicate, so one
// GreatCircle value means the same plane for every x only in the Plane case).
//
// Its oriented normal n is (a - x) x (b - x) for Edge(a, b) and n for Plane(n); its positive side
// holds the directions d with n . d > 0. Edge(b, a) is Edge(a, b) with the opposite orientation.
// A circle is degenerate when n = 0 (a == b, a or b equal to x, or x, a, b collinear; or a zero
// plane normal): every predicate involving a degenerate circle returns Sign::Zero.
class GreatCircle {
 public:
  static GreatCircle Edge(const Vec3& a, const Vec3& b) { return GreatCircle(false, a, b); }
  static GreatCircle Plane(const Vec3& n) { return GreatCircle(true, n, Vec3(0.0)); }

  bool is_plane() const { return is_plane_; }
  // Edge endpoints (only for edge circles).
  const Vec3& a() const { return p_; }
  const Vec3& b() const { return q_; }
  // Plane normal (only for plane circles).
  const Vec3& n() const { return p_; }

 private:
  GreatCircle(bool is_plane, const Vec3& p, const Vec3& q) : is_plane_(is_plane), p_(p), q_(q) {}
  bool is_plane_;
  Vec3 p_, q_;
};

// Orient(x, a, b, c) = sign det(a - x, b - x, c - x) = sign(((a - x) x (b - x)) . (c - x)).
//
// The side of the explicit point c w.r.t. the great circle Edge(a, b) seen from x; equivalently the
// orientation of the tetrahedron (x, a, b, c). Degree 3 in the inputs.
// Properties: swapping any two of a, b, c negates it; cyclic permutations of (a, b, c) keep it;
// Orient(x, a, b, c) = -Orient(a, x, b, c) (it is orient3d with x as the fourth point).
// Zero exactly when x, a, b, c are coplanar, in particular when two of them coincide.
Sign Orient(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);

// PlaneSide(x, n, v) = sign(n . (v - x)).
//
// The side of the explicit point v w.r.t. the plane through x with normal n; with n = N this is the
// horizon test: Positive above the tangent plane of x, Zero on it. Degree 2 (1 in n, 1 in v, x).
// Properties: negating n negates it. Zero exactly when v - x is orthogonal to n, when v == x, or
// when n = 0. n need not be unit length.
Sign PlaneSide(const Vec3& x, const Vec3& n, const Vec3& v);

// CircleSide(x, c, v) = sign(n_c . (v - x)): Orient(x, c.a(), c.b(), v) for an edge circle,
// PlaneSide(x, c.n(), v) for a plane. Inline: the clippers call it in their innermost loops, and
// the dispatch is all it adds to the two predicates.
inline Sign CircleSide(const Vec3& x, const GreatCircle& c, const Vec3& v);

// ImplicitSide(x, c1, c2, c3) = sign det(n1, n2, n3) = sign((n1 x n2) . n3).
//
// The side, w.r.t. c3, of the implicit point n1 x n2 (the one of the two antipodal intersection
// points of c1 and c2 that n1 x n2 points to; the other one has the opposite side). Degree 6 when
// all three circles are edges (each normal is of degree 2), lower with planes.
// Properties: alternating in (c1, c2, c3): swapping two circles negates it, cyclic permutations
// keep it; reversing one edge (Edge(b, a)) negates it.
// Zero exactly when the three planes share a line through x: the implicit point lies on c3; in
// particular when two circles are the same plane, or when a circle is degenerate.
//
// Exact evaluation uses the identity, for c1 = Edge(a1, b1) with A = a1 - x, B = b1 - x,
//   det(n1, n2, n3) = (n2 . A)(n3 . B) - (n2 . B)(n3 . A),
// a 2x2 determinant of four degree-3 side values, so exact zeros of any of them (a1 an endpoint of
// c2, say) are decided by the signs alone.
Sign ImplicitSide(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                  const GreatCircle& c3);

// CompareAlongArc(x, a, b, d1, d2): the order in which the circles d1 and d2 cross the arc from a
// to b (the shorter arc; its plane is Edge(a, b)).
//
// Each crossing point is a + t_i (b - a) seen from x, with t_i = (n_i . A) / (n_i . A - n_i . B),
// A = a - x, B = b - x; the function returns sign(t1 - t2): Negative when d1 crosses first
// (nearer to a), Zero when both cross at the same point, Positive when d2 crosses first.
// Properties: swapping d1 and d2 negates it; reversing the arc (b, a) negates it; reversing the
// orientation of d1 or d2 does not change it.
// Precondition: for each d_i, CircleSide(x, d_i, a) != CircleSide(x, d_i, b), i.e. the circle
// crosses or touches the closed arc and does not contain it; otherwise throws nusselt::Error with
// code kPrecondition. The crossing t_i then lies in [0, 1].
// Evaluated as s1 * s2 * ImplicitSide(x, Edge(a, b), d2, d1) with s_i = sign(n_i . A - n_i . B).
Sign CompareAlongArc(const Vec3& x, const Vec3& a, const Vec3& b, const GreatCircle& d1,
                     const GreatCircle& d2);

inline Sign CircleSide(const Vec3& x, const GreatCircle& c, const Vec3& v) {
  return c.is_plane() ? PlaneSide(x, c.n(), v) : Orient(x, c.a(), c.b(), v);
}

}  // namespace nusselt::robust
