// nusselt/hemisphere/convex_polygon.h — convex spherical polygons seen from x, with exact
// vertices, and their exact splitting by great circles.
//
// A vertex is either an explicit scene point p (direction p - x) or an implicit point: the
// direction s * (n1 x n2) of the intersection of two great circles (robust/predicates.h). No
// vertex is ever rounded for a decision: which side of a circle a vertex lies on is an exact
// predicate (Orient / PlaneSide for explicit vertices, ImplicitSide for implicit ones), and since
// every circle is an edge circle of input points or a horizon, the predicates never exceed
// degree 6 however many splits are chained.
//
// Boundary model: a ConvexPolygon lists its vertices in counter-clockwise order seen from
// outside the sphere, i.e. its interior lies on the positive side of every edge circle; edge i
// runs from vertex i to vertex i + 1 on circle edges[i], and is shorter than pi. Vertices may
// coincide with one another or lie on the circle of a non-adjacent edge (T-junctions, shared
// edges), but the polygon has positive area. Split() keeps vertices that lie exactly on the
// splitting circle in both parts and reports an empty part when the polygon has no vertex
// strictly on that side, so results never contain zero-area slivers created by the split, and
// outputs are always valid inputs of the next split.
#pragma once

#include <vector>

#include "nusselt/robust/predicates.h"

namespace nusselt::hemisphere {

using robust::GreatCircle;
using robust::Sign;
using robust::Vec3;

// A great circle with its orientation reversed (Edge(b, a), or Plane(-n)).
GreatCircle Reversed(const GreatCircle& c);

struct SphericalVertex {
  // Explicit point: the scene point p. Implicit point: sign * (n_c1 x n_c2).
  static SphericalVertex Explicit(const Vec3& p) {
    SphericalVertex v;
    v.p = p;
    return v;
  }
  static SphericalVertex Implicit(const GreatCircle& c1, const GreatCircle& c2, Sign sign) {
    SphericalVertex v;
    v.is_explicit = false;
    v.c1 = c1;
    v.c2 = c2;
    v.sign = sign;
    return v;
  }

  bool is_explicit = true;
  Vec3 p{0.0};
  GreatCircle c1 = GreatCircle::Plane(Vec3(0.0));
  GreatCircle c2 = GreatCircle::Plane(Vec3(0.0));
  Sign sign = Sign::Positive;  // of an implicit point: which of the two intersections (never Zero)

  // Exact side of this vertex w.r.t. circle c seen from x.
  Sign SideOf(const Vec3& x, const GreatCircle& c) const;
  // Direction from x (not normalised: p - x, or the implicit direction scaled by a power of two
  // to the length of its circle's points), constructed for measurement only.
  Vec3 Direction(const Vec3& x) const;
};

struct ConvexPolygon {
  std::vector<SphericalVertex> vertices;
  std::vector<GreatCircle> edges;  // edges[i]: from vertices[i] to vertices[(i + 1) % n]

  bool empty() const { return vertices.empty(); }
  std::size_t size() const { return vertices.size(); }
  // Directions of the vertices from x (for measurement, see SphericalVertex::Direction).
  std::vector<Vec3> Directions(const Vec3& x) const;
};

// The directions to measure a polygon with (form_factor.h): the vertex directions from x, and on
// every edge longer than 2 pi / 3 one more direction, the midpoint of the arc placed on the edge's
// own circle. Measure and SolidAngle rebuild each edge's great circle from its two end directions,
// which loses the circle as they approach antipodal (relative error about eps / sin of the edge's
// length); the midpoint comes from the circle's accurately rounded normal instead, so both halves
// are well-conditioned (pinned by verify/regressions/near-ulps-room-covered-1.0088.json and the
// test Irradiance.HugePolygonGrazingXIsALune). `edges[i]`
// runs from vertices[i] to vertices[i + 1] with the interior on its positive side (as in
// ConvexPolygon and boolean.h's Loop).
std::vector<Vec3> MeasureDirections(const Vec3& x, const std::vector<SphericalVertex>& vertices,
                                    const std::vector<GreatCircle>& edges);

// Which sides of a great circle a polygon has vertices strictly on: only the positive one, only
// the negative one, both (the circle cuts it), or neither (every vertex on the circle).
enum class PolygonSide { kPositive, kNegative, kStraddles, kOnCircle };

// Classifies the polygon by the exact sides of its vertices: kPositive when no vertex is strictly
// negative and one is strictly positive, kNegative symmetrically, kStraddles when vertices lie
// strictly on both sides, kOnCircle when all lie on the circle (a zero-area polygon).
PolygonSide Classify(const Vec3& x, const ConvexPolygon& p, const GreatCircle& c,
                     std::vector<Sign>* sides = nullptr);

// Splits p by circle c into the part on its positive side and the part on its negative side
// (either may be empty). The new vertices are implicit points edge x c; the new edges lie on c
// (in the positive part) or on Reversed(c) (in the negative part).
void Split(const Vec3& x, const ConvexPolygon& p, const GreatCircle& c, ConvexPolygon* positive,
           ConvexPolygon* negative);

}  // namespace nusselt::hemisphere
