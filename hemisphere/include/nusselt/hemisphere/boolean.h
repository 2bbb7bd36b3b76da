// nusselt/hemisphere/boolean.h — exact boolean operations (intersection, difference, union) of
// general spherical regions seen from x: non-convex, with holes, in several pieces (paper §3.3,
// the Weiler–Atherton step, docs/ARCHITECTURE.md "Where other clippers break").
//
// Who uses it: embedders that need general set operations on the sphere (clipping one visible
// region by another, silhouettes, regions of several pieces), and the tests and harnesses that
// check the convex pipeline against it. The per-pixel pipeline does not: it clips convex pieces
// with ClipToHemisphere and CoverageBsp (coverage.h), whose splits by one great circle at a time
// (convex_polygon.h Split) are cheaper; both decide with the same predicates.
//
// ## Regions
//
// A Region is a set of loops. A loop is a cyclic list of (vertex, edge circle) pairs: edge i
// runs from vertices[i] to vertices[(i + 1) % n] along the great circle edges[i], in the
// direction of that circle's orientation (the travel direction at a point d is n_c x d), and is
// shorter than pi. The region lies locally on the POSITIVE side of every edge circle, i.e. to the
// left of every edge walking on the sphere's surface seen from outside (form_factor.h, S2): an
// outer boundary is counter-clockwise seen from outside, a hole is clockwise. Vertices are
// SphericalVertex values (convex_polygon.h): explicit scene points p (direction p - x) or
// implicit points s (n1 x n2) of two great circles; circles are edge circles of input points
// (GreatCircle::Edge) or planes such as the horizon (GreatCircle::Plane). No vertex is ever
// rounded for a decision.
//
// A region is VALID (IsValid checks all of this exactly) when
//   - every loop has at least 3 vertices, every edge circle is non-degenerate, both endpoints of
//     every edge lie exactly on its circle and the end lies strictly ahead of the start by less
//     than pi (so consecutive vertices are distinct and not antipodal);
//   - no two edges of the region (of the same or of different loops) cross, overlap in an arc or
//     coincide, and no vertex lies in the interior of an edge (no T-junctions inside a region);
//     vertices may coincide (loops touching at a point, a loop visiting a point twice), and
//     consecutive edges may lie on the same great circle;
//   - around every point the region's edges alternate between leaving and arriving, with no two
//     leaving in the same direction (the region is locally a union of sectors, no spikes).
// Empty loop list = empty region. Precondition of every operation (not checked; in nusselt it
// always holds, every region being seen from x above its tangent plane): all regions involved
// lie in one common closed hemisphere, so no region is the whole sphere and a full great circle
// can never lie inside a region (the point-location walk below relies on this).
//
// ## Boundary model (what the operations return)
//
// Regions are treated as closed sets that are the closure of their interior, and every result is
// REGULARISED: the closure of the interior of the exact set operation. Hence
//   - zero-area parts are dropped: the common edge of two polygons that touch from opposite
//     sides is not part of their intersection, a point contact gives nothing, a difference never
//     keeps a dangling edge or a sliver of zero width;
//   - an arc on both boundaries is kept by the direction rule: with both interiors on the same
//     side ("same direction") it bounds A∩B and A∪B (once) and neither side of A∖B; with the
//     interiors on opposite sides it bounds A∖B and neither A∩B nor A∪B (which is merged across
//     it: shapes with exactly shared sides are merged);
//   - touching vertices stay touching: every output loop is one boundary cycle of one face,
//     traced at every vertex by the "next edge clockwise" rule (the face lies left of the
//     incoming edge; the next edge is the first leaving edge met turning clockwise from the
//     incoming one's back direction). Two pieces touching at a point give two loops sharing that
//     vertex; a hole touching its outer boundary at a point gives one loop visiting the point
//     twice. Loops never cross. (Coincident vertices of one input region become one node where
//     the other boundary meets them, and always for B in A∖B, whose pieces are kept reversed;
//     elsewhere each keeps its input pairing, so inputs traced by this rule, as every output
//     is, give outputs traced by it);
//   - polygons touching the horizon are ordinary regions with vertices or edges on Plane(N);
//     HemisphereRegion(N) is the closed hemisphere itself, so clipping to the hemisphere is an
//     Intersection with it (exactly, with every degenerate contact of the kinds above);
//   - every output vertex is an input vertex or the implicit point of two input edge circles,
//     and every output edge lies on an input edge circle (possibly reversed), so the predicates
//     of the next operation stay within the closed set of robust/predicates.h (degree <= 6)
//     however many operations are chained; pieces of one input edge are re-joined where nothing
//     else meets the split point, so vertex counts do not grow needlessly;
//   - outputs are valid regions (above), i.e. valid inputs of the next operation.
//
// ## Algorithm (every decision an exact predicate)
//
// Instead of the classical Weiler–Atherton entry/exit walk, which needs special cases for every
// contact that is not a proper crossing, the operations overlay the two boundaries and classify
// pieces (the same modified point/edge and edge/edge tests of paper §3.3, made exact):
//   1. Contacts. For every edge pair, the sides of each edge's endpoints w.r.t. the other
//      edge's circle (Orient / PlaneSide / ImplicitSide) decide a proper crossing; its vertex is
//      the implicit point of the two circles with the sign fixed by those sides. Every vertex of
//      one region lying on an edge circle of the other is located along that edge (coincident
//      with its start or end, interior, outside) by side tests against circles through the
//      endpoints. Overlapping collinear edges need no extra case: the endpoints of each inside
//      the other are vertex contacts.
//   2. Split. Every edge is split at its contact points, ordered along it exactly (the side of one
//      point w.r.t. a circle through another; equivalent to robust::CompareAlongArc);
//      coincident points become one node.
//   3. Classify. A piece that starts (or ends) at a node on the other boundary is classified by
//      an exact angular test at that node: the other region's edges at the node split its
//      neighbourhood into inside and outside sectors, and the piece's direction falls into one
//      of them or coincides with one of those edges (shared, same or opposite direction). Pieces
//      without such a node inherit the class of their neighbour along the loop. A loop with no
//      contact at all is located by walking along its first edge's great circle to the first
//      point of the other boundary and applying the angular test there (no crossing parity, so
//      nothing depends on where the walk passes through vertices).
//   4. Select and stitch. Keep the pieces the operation needs (B's pieces reversed for A∖B),
//      then trace loops with the "next edge clockwise" rule.
// Angular tests at a node d compare tangent directions n_c x d of circles c through d; the sign
// of (n_c1 x n_c2) . d is read off exact component signs (d is parallel to n_c1 x n_c2), so every
// test is a sign of ImplicitSide / Orient / PlaneSide on input points and circles.
//
// Exactness: only signs of robust/ predicates on input points and circles decide. The only
// doubles computed are the differences p - x, used to pick a coordinate that is non-zero (a
// rounded difference is zero exactly when the exact one is), and probe points x with one
// coordinate replaced (exact), which only serve as second points of circles through an explicit
// vertex; any point would do, so no rounding can change an answer.
//
// Cost: O(nA nB) predicate calls for the contacts plus O(k log k) per edge with k contacts; no
// exact number ever grows with the number of chained operations. Measured (bench/, two
// overlapping random convex 8-gons): about 3 us per intersection (Nef_polyhedron_S2: 35 ms).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "nusselt/hemisphere/convex_polygon.h"
#include "nusselt/hemisphere/form_factor.h"

namespace nusselt::hemisphere {

struct Loop {
  std::vector<SphericalVertex> vertices;
  std::vector<GreatCircle> edges;  // edges[i]: from vertices[i] to vertices[(i + 1) % n]

  std::size_t size() const { return vertices.size(); }
  // Directions of the vertices from x (for measurement only, see SphericalVertex::Direction).
  std::vector<Vec3> Directions(const Vec3& x) const;
};

struct Region {
  std::vector<Loop> loops;

  bool empty() const { return loops.empty(); }
  std::size_t vertex_count() const;
};

// ## Building regions

// The loop through the explicit points p[0], p[1], ... with edges Edge(p[i], p[i + 1]): the
// region is to the left (counter-clockwise seen from outside; for a scene polygon seen from its
// front, pass its vertices in reverse order, see form_factor.h).
Loop LoopFromPoints(std::span<const Vec3> p);
// One loop; empty when the polygon is empty.
Region RegionFromConvex(const ConvexPolygon& p);
Region RegionFromPoints(std::span<const Vec3> p);
// The closed hemisphere {d : n . d >= 0} as a region: one loop of four implicit vertices on the
// horizon Plane(n) (intersections with two coordinate planes), every edge on Plane(n).
// n must not be zero (else nusselt::Error kDegenerateInput).
Region HemisphereRegion(const Vec3& n);

// ## Operations (see the boundary model above). x is the projection centre.

enum class BooleanOp { kIntersection, kDifference, kUnion };

Region Boolean(const Vec3& x, const Region& a, const Region& b, BooleanOp op);
Region Intersection(const Vec3& x, const Region& a, const Region& b);
Region Difference(const Vec3& x, const Region& a, const Region& b);  // a minus b
Region Union(const Vec3& x, const Region& a, const Region& b);

// ## Point location (exact)

// Where a point lies w.r.t. a region: outside it, in its interior, or on its boundary.
enum class PointInRegion { kOutside, kInside, kBoundary };
// Where the point q (explicit or implicit) lies w.r.t. the valid region r.
PointInRegion Locate(const Vec3& x, const Region& r, const SphericalVertex& q);

// ## Measurement (rounded; decides nothing)

// Signed sums over the loops of form_factor.h's SolidAngle / FormFactor (holes, being clockwise,
// count negative), n the normal of the hemisphere the region lies in. For a valid region this is
// its solid angle (steradians) and form factor, with the accuracy stated in form_factor.h per
// loop, on the vertex directions of SphericalVertex::Direction. An implicit vertex's direction
// is robust::ImplicitDirection, accurate for coordinates within [2^-120, 2^120] (or zero): an
// implicit vertex of two circles that differ only below that resolution (input points moved by
// subnormal amounts off a common plane) can be measured far from its true place, so such a
// result's measured area can be wrong although its topology (decided exactly) is right.
double SolidAngle(const Vec3& x, const Region& r, const Vec3& n);
PolygonMeasure Measure(const Vec3& x, const Region& r, const Vec3& n);

// Counts of outer boundaries (pieces: faces; loops bounding a face on their left and not
// containing the directions below the horizon of n) and of holes (loops that do), decided
// exactly (a point-location walk), not from the sign of a rounded area, so slivers of any width
// count right. r must lie in the closed hemisphere of n.
struct RegionTopology {
  int pieces = 0;
  int holes = 0;
};
RegionTopology Topology(const Vec3& x, const Region& r, const Vec3& n);

// ## Validation (exact; O(n^2) predicate calls, meant for tests and verification)

// True when r is a valid region (see above); otherwise false with the reason in *why. With
// n != nullptr also checks that every vertex lies in the closed hemisphere n . d >= 0.
bool IsValid(const Vec3& x, const Region& r, std::string* why = nullptr, const Vec3* n = nullptr);

}  // namespace nusselt::hemisphere
