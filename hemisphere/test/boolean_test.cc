// hemisphere/test/boolean_test.cc — exact boolean operations on spherical regions: every
// degenerate contact of docs/ARCHITECTURE.md "Where other clippers break", area identities,
// validity of every output as the next input, and agreement with the exact convex clipper.
//
// Most cases are polygons in the plane z = 1 above x (directions (u, v, 1)): the central
// projection maps lines of that plane to great circles, so planar intuition (squares sharing
// edges, collinear overlaps, touching corners) carries over exactly, and the expected results are
// themselves polygons whose solid angle form_factor.h measures. Coordinates are small dyadic
// numbers, so every point x + d is exact and the degeneracies are exact.
#include "nusselt/hemisphere/boolean.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "nusselt/hemisphere/coverage.h"
#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/test_support/shapes.h"
#include "nusselt/test_support/split_mix.h"

namespace nusselt::hemisphere {
namespace {

const Vec3 kX(0.25, -0.5, 0.125);  // projection centre (not the origin: differences are exercised)
const Vec3 kN(0.0, 0.0, 1.0);
constexpr double kTol = 1e-12;

// The scene point seen from kX in direction (u, v, w) (exact for dyadic inputs).
Vec3 P(double u, double v, double w = 1.0) { return kX + Vec3(u, v, w); }

Region Poly(std::vector<Vec3> pts) { return RegionFromPoints(pts); }
// Axis-aligned rectangle [u0, u1] x [v0, v1] in the plane w (default 1), counter-clockwise.
Region Rect(double u0, double v0, double u1, double v1, double w = 1.0) {
  return Poly(
      {P(u0 * w, v0 * w, w), P(u1 * w, v0 * w, w), P(u1 * w, v1 * w, w), P(u0 * w, v1 * w, w)});
}
// The point p with coordinate `axis` moved to the next double toward `toward`.
Vec3 Nudge(Vec3 p, int axis, double toward) {
  p[axis] = std::nextafter(p[axis], toward);
  return p;
}
// A wall in the plane v = 1, [u0, u1] x [w0, w1] (w: height above x), counter-clockwise from
// outside the sphere.
Region Wall(double u0, double u1, double w0, double w1) {
  return RegionFromPoints(
      std::vector<Vec3>{P(u1, 1, w0), P(u0, 1, w0), P(u0, 1, w1), P(u1, 1, w1)});
}

Region Join(const Region& a, const Region& b) {
  Region r = a;
  r.loops.insert(r.loops.end(), b.loops.begin(), b.loops.end());
  return r;
}

double Area(const Region& r) { return SolidAngle(kX, r, kN); }
double PolyArea(std::vector<Vec3> pts) {
  std::vector<Vec3> d;
  for (const Vec3& p : pts) d.push_back(p - kX);
  return SolidAngle(std::span<const Vec3>(d), kN);
}

std::string Describe(const Region& r) {
  std::ostringstream s;
  s.precision(17);
  for (std::size_t li = 0; li < r.loops.size(); ++li) {
    s << "loop " << li << ":";
    for (const Vec3& d : r.loops[li].Directions(kX))
      s << " (" << d.x << "," << d.y << "," << d.z << ")";
    s << "\n";
  }
  return s.str();
}

::testing::AssertionResult Valid(const Region& r) {
  std::string why;
  if (IsValid(kX, r, &why)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << why << "\n" << Describe(r);
}

// All three operations on (a, b), with validity and the area identities checked.
struct Ops {
  Region i, d, e, u;  // a∩b, a∖b, b∖a, a∪b
};
Ops Check(const Region& a, const Region& b) {
  Ops o;
  o.i = Intersection(kX, a, b);
  o.d = Difference(kX, a, b);
  o.e = Difference(kX, b, a);
  o.u = Union(kX, a, b);
  EXPECT_TRUE(Valid(o.i)) << "A∩B\nA:\n" << Describe(a) << "B:\n" << Describe(b);
  EXPECT_TRUE(Valid(o.d)) << "A∖B\nA:\n" << Describe(a) << "B:\n" << Describe(b);
  EXPECT_TRUE(Valid(o.e)) << "B∖A\nA:\n" << Describe(a) << "B:\n" << Describe(b);
  EXPECT_TRUE(Valid(o.u)) << "A∪B\nA:\n" << Describe(a) << "B:\n" << Describe(b);
  const double aa = Area(a), ab = Area(b), ai = Area(o.i), ad = Area(o.d), ae = Area(o.e),
               au = Area(o.u);
  EXPECT_NEAR(ai + ad, aa, kTol) << "A:\n" << Describe(a) << "B:\n" << Describe(b);
  EXPECT_NEAR(ai + ae, ab, kTol) << "A:\n" << Describe(a) << "B:\n" << Describe(b);
  EXPECT_NEAR(ad + ae + 2 * ai, aa + ab, kTol) << "A:\n" << Describe(a) << "B:\n" << Describe(b);
  EXPECT_NEAR(au, ad + ae + ai, kTol) << "A:\n" << Describe(a) << "B:\n" << Describe(b);
  EXPECT_GE(ai, -kTol);
  EXPECT_GE(ad, -kTol);
  EXPECT_GE(ae, -kTol);
  return o;
}

RegionTopology Topo(const Region& r) { return Topology(kX, r, kN); }

// ---------------------------------------------------------------------------------------------
// Construction and basic cases.

TEST(BooleanTest, InputsAreValid) {
  EXPECT_TRUE(Valid(Rect(0, 0, 1, 1)));
  EXPECT_TRUE(Valid(HemisphereRegion(kN)));
  EXPECT_TRUE(Valid(HemisphereRegion(Vec3(-0.3, 2.0, -0.7))));
  // The reversed square is structurally valid too (the rest of the sphere).
  EXPECT_TRUE(Valid(test_support::Reversed(Rect(0, 0, 1, 1))));
  // Two loops sharing an edge are not a valid region (they should be merged by Union).
  std::string why;
  EXPECT_FALSE(IsValid(kX, Join(Rect(0, 0, 1, 1), Rect(1, 0, 2, 1)), &why));
  // A T-junction: a vertex of one loop inside an edge of the other.
  EXPECT_FALSE(IsValid(kX, Join(Rect(0, 0, 1, 1), Rect(1, 0.25, 2, 0.75)), &why));
  // Crossing loops.
  EXPECT_FALSE(IsValid(kX, Join(Rect(0, 0, 1, 1), Rect(0.5, 0.5, 2, 2)), &why));
  // A spike: the boundary runs out and back along one arc.
  EXPECT_FALSE(IsValid(kX, Poly({P(0, 0), P(1, 0), P(2, 0), P(1, 0), P(1, 1)}), &why));
}

TEST(BooleanTest, HemisphereArea) {
  for (const Vec3& n : {kN, Vec3(1, 0, 0), Vec3(-0.3, 2.0, -0.7), Vec3(0, -1, 0)}) {
    EXPECT_NEAR(SolidAngle(kX, HemisphereRegion(n), n), 2 * std::numbers::pi, 1e-14);
  }
}

TEST(BooleanTest, EmptyOperands) {
  const Region a = Rect(0, 0, 1, 1);
  EXPECT_TRUE(Intersection(kX, a, Region{}).empty());
  EXPECT_TRUE(Intersection(kX, Region{}, a).empty());
  EXPECT_EQ(Difference(kX, a, Region{}).loops.size(), 1u);
  EXPECT_TRUE(Difference(kX, Region{}, a).empty());
  EXPECT_EQ(Union(kX, Region{}, a).loops.size(), 1u);
}

TEST(BooleanTest, DisjointSquares) {
  const Region a = Rect(0, 0, 1, 1), b = Rect(2, 0, 3, 1);
  const Ops o = Check(a, b);
  EXPECT_TRUE(o.i.empty());
  EXPECT_EQ(o.d.loops.size(), 1u);
  EXPECT_EQ(o.u.loops.size(), 2u);
  EXPECT_EQ(Topo(o.u).pieces, 2);
}

TEST(BooleanTest, OverlappingSquares) {
  const Region a = Rect(0, 0, 2, 2), b = Rect(1, 1, 3, 3);
  const Ops o = Check(a, b);
  ASSERT_EQ(o.i.loops.size(), 1u);
  EXPECT_NEAR(Area(o.i), PolyArea({P(1, 1), P(2, 1), P(2, 2), P(1, 2)}), 1e-15);
  EXPECT_EQ(o.i.vertex_count(), 4u);
  EXPECT_EQ(o.d.loops.size(), 1u);
  EXPECT_EQ(o.d.vertex_count(), 6u);
  EXPECT_EQ(o.u.vertex_count(), 8u);
  // The crossing vertices are implicit points of the two squares' edge circles.
  int implicit = 0;
  for (const SphericalVertex& v : o.i.loops[0].vertices) implicit += v.is_explicit ? 0 : 1;
  EXPECT_EQ(implicit, 2);
}

TEST(BooleanTest, IdenticalRegions) {
  const Region a = Poly({P(0, 0), P(2, 0), P(2, 2), P(1, 0.5), P(0, 2)});
  const Ops o = Check(a, a);
  EXPECT_NEAR(Area(o.i), Area(a), 1e-15);
  EXPECT_TRUE(o.d.empty());
  EXPECT_TRUE(o.e.empty());
  EXPECT_NEAR(Area(o.u), Area(a), 1e-15);
  // The same region with different defining points (scaled along the rays: same directions).
  const Region b = Poly({P(0, 0), kX + 2.0 * Vec3(2, 0, 1), kX + 0.5 * Vec3(2, 2, 1),
                         kX + 4.0 * Vec3(1, 0.5, 1), kX + 2.0 * Vec3(0, 2, 1)});
  const Ops p = Check(a, b);
  EXPECT_TRUE(p.d.empty());
  EXPECT_TRUE(p.e.empty());
  EXPECT_NEAR(Area(p.i), Area(a), 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Shared edges (Hipparchus #21, Clipper2 #970).

TEST(BooleanTest, SharedEdgeOppositeDirection) {
  const Region a = Rect(0, 0, 1, 1), b = Rect(1, 0, 2, 1);
  const Ops o = Check(a, b);
  EXPECT_TRUE(o.i.empty()) << Describe(o.i);  // a common edge has no area
  EXPECT_NEAR(Area(o.d), Area(a), 1e-15);
  ASSERT_EQ(o.u.loops.size(), 1u);  // merged across the shared side
  EXPECT_EQ(Topo(o.u).pieces, 1);
  EXPECT_NEAR(Area(o.u), PolyArea({P(0, 0), P(2, 0), P(2, 1), P(0, 1)}), 1e-15);
}

TEST(BooleanTest, SharedEdgeSameDirection) {
  const Region a = Rect(0, 0, 1, 1);
  const Region b = Poly({P(0, 0), P(1, 0), P(0.5, 2)});  // shares a's bottom edge, same way
  const Ops o = Check(a, b);
  ASSERT_EQ(o.i.loops.size(), 1u);
  EXPECT_NEAR(Area(o.i), PolyArea({P(0, 0), P(1, 0), P(0.75, 1), P(0.25, 1)}), 1e-15);
  EXPECT_EQ(Topo(o.d).pieces, 2);  // two corners of the square
  EXPECT_EQ(Topo(o.e).pieces, 1);  // the tip of the triangle
}

TEST(BooleanTest, SharedEdgeDifferentDefiningPoints) {
  // b's edge lies on the same great circle as a's but is defined by points at other depths.
  const Region a = Rect(0, 0, 1, 1);
  const Region b = Poly({kX + 2.0 * Vec3(1, 0, 1), kX + 3.0 * Vec3(0, 0, 1), P(0, -1)});
  const Ops o = Check(a, b);
  EXPECT_TRUE(o.i.empty()) << Describe(o.i);
  ASSERT_EQ(o.u.loops.size(), 1u);
  EXPECT_NEAR(Area(o.u), Area(a) + Area(b), kTol);
}

// ---------------------------------------------------------------------------------------------
// Collinear overlapping edges (Clipper2 #1084).

TEST(BooleanTest, CollinearOverlapSameDirection) {
  const Region a = Rect(0, 0, 2, 1), b = Rect(1, 0, 3, 1);
  const Ops o = Check(a, b);
  ASSERT_EQ(o.i.loops.size(), 1u);
  EXPECT_NEAR(Area(o.i), PolyArea({P(1, 0), P(2, 0), P(2, 1), P(1, 1)}), 1e-15);
  EXPECT_EQ(o.i.vertex_count(), 4u);
  EXPECT_EQ(o.u.loops.size(), 1u);
  EXPECT_NEAR(Area(o.u), PolyArea({P(0, 0), P(3, 0), P(3, 1), P(0, 1)}), 1e-14);
}

TEST(BooleanTest, CollinearOverlapOppositeDirection) {
  const Region a = Rect(0, 0, 2, 1), b = Rect(1, -1, 3, 0);
  const Ops o = Check(a, b);
  EXPECT_TRUE(o.i.empty()) << Describe(o.i);
  EXPECT_NEAR(Area(o.d), Area(a), 1e-15);
  ASSERT_EQ(o.u.loops.size(), 1u);
  EXPECT_NEAR(Area(o.u), Area(a) + Area(b), kTol);
}

TEST(BooleanTest, CollinearContainedEdge) {
  // b's edge lies strictly inside a's edge (no shared endpoint), b on the same side.
  const Region a = Rect(0, 0, 4, 1), b = Poly({P(1, 0), P(2, 0), P(1.5, 2)});
  const Ops o = Check(a, b);
  ASSERT_EQ(o.i.loops.size(), 1u);
  EXPECT_NEAR(Area(o.i), PolyArea({P(1, 0), P(2, 0), P(1.75, 1), P(1.25, 1)}), 1e-15);
  EXPECT_EQ(Topo(o.d).pieces, 2);  // the triangle cuts the strip in two
  EXPECT_EQ(Topo(o.d).holes, 0);
  // ... and on the other side: a notch-free union, no intersection.
  const Region c = Poly({P(2, 0), P(1, 0), P(1.5, -2)});
  const Ops p = Check(a, c);
  EXPECT_TRUE(p.i.empty());
  EXPECT_EQ(p.u.loops.size(), 1u);
}

TEST(BooleanTest, ManyCollinearEdgesOnOneCircle) {
  // A comb: many teeth standing on a's top edge (Clipper2 #1084: collinear edges exhausting the
  // stack); each touches a along a collinear segment of the same great circle.
  Region teeth;
  for (int i = 0; i < 40; ++i) {
    const double u = 0.125 * i;
    teeth = Union(kX, teeth, Poly({P(u, 1), P(u + 0.0625, 1), P(u + 0.03125, 1.5)}));
    ASSERT_TRUE(Valid(teeth));
  }
  const Region a = Rect(0, 0, 5, 1);
  const Ops o = Check(a, teeth);
  EXPECT_TRUE(o.i.empty());
  ASSERT_EQ(o.u.loops.size(), 1u);
  EXPECT_NEAR(Area(o.u), Area(a) + Area(teeth), kTol);
}

// ---------------------------------------------------------------------------------------------
// Touching vertices and points on edges (Clipper2 #282).

TEST(BooleanTest, TouchingCorners) {
  const Region a = Rect(0, 0, 1, 1), b = Rect(1, 1, 2, 2);
  const Ops o = Check(a, b);
  EXPECT_TRUE(o.i.empty());
  ASSERT_EQ(o.u.loops.size(), 2u);  // two pieces sharing a vertex
  EXPECT_EQ(Topo(o.u).pieces, 2);
  // The union (loops touching at a point) is a valid input: cut it by a square over the point.
  const Region c = Rect(0.5, 0.5, 1.5, 1.5);
  const Ops p = Check(o.u, c);
  EXPECT_EQ(Topo(p.i).pieces, 2);
  EXPECT_EQ(Topo(p.d).pieces, 2);
  EXPECT_EQ(Topo(p.e).pieces, 2) << Describe(p.e);
  EXPECT_EQ(Topo(p.u).pieces, 1);
}

TEST(BooleanTest, TouchingCornersAlongOneRay) {
  // The touching vertices are different scene points on the same ray from x.
  const Region a = Rect(0, 0, 1, 1), b = Rect(1, 1, 2, 2, 2.0);
  const Ops o = Check(a, b);
  EXPECT_TRUE(o.i.empty());
  EXPECT_EQ(Topo(o.u).pieces, 2);
}

TEST(BooleanTest, VertexOnEdge) {
  // b's vertex lies exactly on a's edge, b outside: no intersection (not an empty answer by
  // accident: the point contact has no area), a single piece for the union.
  const Region a = Rect(0, 0, 2, 2), b = Poly({P(1, 2), P(2, 3), P(0, 3)});
  const Ops o = Check(a, b);
  EXPECT_TRUE(o.i.empty());
  EXPECT_EQ(Topo(o.u).pieces, 2);  // two faces meeting at a point (one connected closed set)
  // b's vertex on a's edge from inside, the rest crossing out.
  const Region c = Poly({P(1, 0), P(3, 1), P(1, 1.5)});
  const Ops p = Check(a, c);
  EXPECT_NEAR(Area(p.i), PolyArea({P(1, 0), P(2, 0.5), P(2, 1.25), P(1, 1.5)}), 1e-15);
}

TEST(BooleanTest, PointOnEdgeIntersection) {
  // Clipper2 #282: a triangle whose apex touches the other polygon's edge from inside still
  // intersects it in the whole triangle.
  const Region a = Rect(0, 0, 2, 2), b = Poly({P(0.5, 0.5), P(1.5, 0.5), P(1, 2)});
  const Ops o = Check(a, b);
  EXPECT_NEAR(Area(o.i), Area(b), 1e-15);
  EXPECT_TRUE(o.e.empty());
  // a∖b: the triangle touches a's boundary at its apex: one loop visiting that point twice.
  ASSERT_EQ(o.d.loops.size(), 1u);
  EXPECT_EQ(Topo(o.d).pieces, 1);
  EXPECT_EQ(Topo(o.d).holes, 0);
  EXPECT_NEAR(Area(o.d), Area(a) - Area(b), kTol);
  // That loop is a valid input: intersect it with a square over the touching point.
  const Ops p = Check(o.d, Rect(0.75, 1.5, 1.25, 2.5));
  EXPECT_EQ(Topo(p.i).pieces, 2);
}

TEST(BooleanTest, CrossingThroughVertices) {
  // b's edges pass exactly through a's vertices (diamond inscribed through the corners).
  const Region a = Rect(0, 0, 2, 2), b = Poly({P(1, -1), P(3, 1), P(1, 3), P(-1, 1)});
  const Ops o = Check(a, b);
  EXPECT_NEAR(Area(o.i), Area(a), 1e-14);
  EXPECT_TRUE(o.d.empty()) << Describe(o.d);
  EXPECT_EQ(Topo(o.e).pieces, 4);
}

// ---------------------------------------------------------------------------------------------
// Containment (exact point location, no crossings).

TEST(BooleanTest, Containment) {
  const Region a = Rect(0, 0, 4, 4), b = Poly({P(1, 1), P(3, 1), P(2, 3)});
  const Ops o = Check(a, b);
  EXPECT_NEAR(Area(o.i), Area(b), 1e-15);
  EXPECT_TRUE(o.e.empty());
  EXPECT_EQ(Topo(o.d).pieces, 1);
  EXPECT_EQ(Topo(o.d).holes, 1);
  EXPECT_NEAR(Area(o.u), Area(a), 1e-15);
  // The ring is a valid input: a∖b∖(inner triangle) and (a∖b)∩b.
  const Ops p = Check(o.d, b);
  EXPECT_TRUE(p.i.empty());
  EXPECT_EQ(p.u.loops.size(), 1u);
  const Ops q = Check(o.d, Rect(1.5, 1.5, 2.5, 2.5));  // crosses the hole
  EXPECT_EQ(Topo(q.d).holes, 1);
  // Nested rings.
  const Region ring2 = Difference(kX, Rect(1.25, 1.25, 2.75, 2.75), Rect(1.5, 1.5, 2.5, 2.5));
  const Ops r = Check(Difference(kX, a, Rect(1, 1, 3, 3)), ring2);
  EXPECT_TRUE(r.i.empty());
  EXPECT_EQ(Topo(r.u).pieces, 2);
  EXPECT_EQ(Topo(r.u).holes, 2);
}

TEST(BooleanTest, TouchingLoopsInsideAnotherRegion) {
  // b: two squares touching at a corner, strictly inside a (no contact with a's boundary).
  const Region b = Union(kX, Rect(1, 1, 2, 2), Rect(2, 2, 3, 3));
  ASSERT_EQ(b.loops.size(), 2u);
  const Region a = Rect(0, 0, 4, 4);
  const Ops o = Check(a, b);
  // a∖b: one face whose hole boundary visits the touching point twice (one hole cycle).
  EXPECT_EQ(Topo(o.d).pieces, 1);
  EXPECT_EQ(Topo(o.d).holes, 1);
  EXPECT_EQ(o.d.loops.size(), 2u);
  EXPECT_EQ(Topo(o.i).pieces, 2);
  // ... and cut through the touching point.
  const Ops p = Check(o.d, Rect(1.5, 1.5, 2.5, 2.5));
  EXPECT_EQ(Topo(p.e).pieces, 2);
  EXPECT_EQ(Topo(p.d).holes, 1);
}

TEST(BooleanTest, GridOfCellsMergesIntoOne) {
  // Shapes with exactly shared sides are merged (Clipper2 #970), in any order.
  Region all;
  const int order[16] = {5, 0, 15, 10, 1, 3, 12, 7, 9, 14, 2, 8, 13, 4, 11, 6};
  for (int k : order) {
    const double u = k % 4, v = k / 4;
    all = Union(kX, all, Rect(u * 0.5, v * 0.5, u * 0.5 + 0.5, v * 0.5 + 0.5));
    ASSERT_TRUE(Valid(all)) << k;
  }
  ASSERT_EQ(all.loops.size(), 1u);
  EXPECT_NEAR(Area(all), Area(Rect(0, 0, 2, 2)), 1e-14);
  EXPECT_TRUE(Difference(kX, all, Rect(0, 0, 2, 2)).empty());
  EXPECT_TRUE(Difference(kX, Rect(0, 0, 2, 2), all).empty());
}

TEST(BooleanTest, CapAgainstRotatedHalfSphere) {
  // Boost.Geometry #1063: a half-sphere whose boundary (the great circle u = 0, a GreatCircle
  // Plane) contains an edge of the cap, or passes through two of its vertices.
  const Region k = HemisphereRegion(Vec3(1, 0, 0));
  const Region half = Rect(0, -1, 1, 1);  // left edge exactly on the circle
  EXPECT_NEAR(Area(Intersection(kX, half, k)), Area(half), 1e-15);
  EXPECT_TRUE(Difference(kX, half, k).empty());
  const Region diamond = Poly({P(0, -1), P(1, 0), P(0, 1), P(-1, 0)});
  const Region right = Intersection(kX, diamond, k);
  ASSERT_TRUE(Valid(right));
  EXPECT_NEAR(Area(right), PolyArea({P(0, -1), P(1, 0), P(0, 1)}), 1e-15);
  const Region left = Difference(kX, diamond, k);
  ASSERT_TRUE(Valid(left));
  EXPECT_NEAR(Area(left), PolyArea({P(0, 1), P(-1, 0), P(0, -1)}), 1e-15);
  EXPECT_EQ(Locate(kX, k, SphericalVertex::Explicit(P(0, 0.5))), PointInRegion::kBoundary);
  EXPECT_EQ(Locate(kX, k, SphericalVertex::Explicit(P(0.5, 0))), PointInRegion::kInside);
}

TEST(BooleanTest, ContainmentOfImplicitLoop) {
  // A loop with only implicit vertices (the intersection of two rotated squares) inside another.
  const Region c =
      Intersection(kX, Rect(1, 1, 3, 3), Poly({P(2, 0.5), P(3.5, 2), P(2, 3.5), P(0.5, 2)}));
  for (const SphericalVertex& v : c.loops.at(0).vertices) ASSERT_FALSE(v.is_explicit);
  const Region a = Rect(0, 0, 4, 4);
  const Ops o = Check(a, c);
  EXPECT_EQ(Topo(o.d).holes, 1);
  EXPECT_NEAR(Area(o.i), Area(c), 1e-15);
  const Ops p = Check(c, Rect(5, 5, 6, 6));
  EXPECT_TRUE(p.i.empty());
}

TEST(BooleanTest, LocateExact) {
  const Region a = Rect(0, 0, 2, 2);
  EXPECT_EQ(Locate(kX, a, SphericalVertex::Explicit(P(1, 1))), PointInRegion::kInside);
  EXPECT_EQ(Locate(kX, a, SphericalVertex::Explicit(P(3, 1))), PointInRegion::kOutside);
  EXPECT_EQ(Locate(kX, a, SphericalVertex::Explicit(P(2, 1))), PointInRegion::kBoundary);
  EXPECT_EQ(Locate(kX, a, SphericalVertex::Explicit(P(2, 2))), PointInRegion::kBoundary);
  EXPECT_EQ(Locate(kX, a, SphericalVertex::Explicit(kX + 5.0 * Vec3(2, 1, 1))),
            PointInRegion::kBoundary);
  // One ulp inside and outside the edge u = 2.
  EXPECT_EQ(Locate(kX, a, SphericalVertex::Explicit(Nudge(P(2, 1), 0, 0.0))),
            PointInRegion::kInside);
  EXPECT_EQ(Locate(kX, a, SphericalVertex::Explicit(Nudge(P(2, 1), 0, 9.0))),
            PointInRegion::kOutside);
  // Directions below the horizon and behind x.
  EXPECT_EQ(Locate(kX, a, SphericalVertex::Explicit(kX + Vec3(1, 1, -1))), PointInRegion::kOutside);
  // Implicit points: the crossing of the diagonals of a (inside), of two edge lines (a corner).
  const SphericalVertex centre = SphericalVertex::Implicit(
      GreatCircle::Edge(P(0, 0), P(2, 2)), GreatCircle::Edge(P(2, 0), P(0, 2)), Sign::Positive);
  const PointInRegion lc = Locate(kX, a, centre);
  const SphericalVertex anti = SphericalVertex::Implicit(
      GreatCircle::Edge(P(0, 0), P(2, 2)), GreatCircle::Edge(P(2, 0), P(0, 2)), Sign::Negative);
  EXPECT_NE(lc, PointInRegion::kBoundary);
  EXPECT_NE(lc, Locate(kX, a, anti));  // one of the antipodal pair is the centre, inside
  EXPECT_TRUE(lc == PointInRegion::kInside || Locate(kX, a, anti) == PointInRegion::kInside);
  // Inside a region with a hole: in the hole is outside.
  const Region ring = Difference(kX, Rect(0, 0, 4, 4), Rect(1, 1, 3, 3));
  EXPECT_EQ(Locate(kX, ring, SphericalVertex::Explicit(P(2, 2))), PointInRegion::kOutside);
  EXPECT_EQ(Locate(kX, ring, SphericalVertex::Explicit(P(0.5, 2))), PointInRegion::kInside);
  EXPECT_EQ(Locate(kX, ring, SphericalVertex::Explicit(P(1, 2))), PointInRegion::kBoundary);
}

// ---------------------------------------------------------------------------------------------
// Several pieces, holes from unions.

TEST(BooleanTest, DifferenceInSeveralPieces) {
  const Region a = Rect(0, 0, 4, 1), b = Rect(1, -1, 2, 2);
  const Ops o = Check(a, b);
  EXPECT_EQ(Topo(o.d).pieces, 2);
  EXPECT_EQ(Topo(o.e).pieces, 2);
  EXPECT_EQ(Topo(o.u).pieces, 1);
}

TEST(BooleanTest, UnionClosingAHole) {
  const Region u = Poly({P(0, 0), P(3, 0), P(3, 3), P(2, 3), P(2, 1), P(1, 1), P(1, 3), P(0, 3)});
  const Region bar = Rect(0.5, 2, 2.5, 3);
  const Ops o = Check(u, bar);
  EXPECT_EQ(Topo(o.u).pieces, 1);
  EXPECT_EQ(Topo(o.u).holes, 1);
  // Shared top side: the bar's top edge is collinear with the U's arms' tops.
  const Region lid = Rect(0, 2.5, 3, 3);
  const Ops p = Check(u, lid);
  EXPECT_EQ(Topo(p.u).pieces, 1);
  EXPECT_EQ(Topo(p.u).holes, 1);
  EXPECT_EQ(Topo(p.i).pieces, 2);
}

// ---------------------------------------------------------------------------------------------
// The horizon (Boost.Geometry #1063: a clip circle through an edge or vertex).

TEST(BooleanTest, QuarterSphereFromTwoHemispheres) {
  const Region h = HemisphereRegion(kN), k = HemisphereRegion(Vec3(1, 0, 0));
  const Region q = Intersection(kX, h, k);
  ASSERT_TRUE(Valid(q));
  EXPECT_NEAR(Area(q), std::numbers::pi, 1e-14);
  const Region d = Difference(kX, h, k);
  ASSERT_TRUE(Valid(d));
  EXPECT_NEAR(Area(d), std::numbers::pi, 1e-14);
  EXPECT_TRUE(Intersection(kX, h, HemisphereRegion(-kN)).empty());
  EXPECT_TRUE(Difference(kX, h, h).empty());
}

TEST(BooleanTest, PolygonWithEdgeOnTheHorizon) {
  // A wall in the plane v = 1 standing on x's tangent plane (w = 0 is exactly the horizon).
  const Region h = HemisphereRegion(kN);
  const Region wall = Wall(-1, 1, 0, 1);
  ASSERT_TRUE(Valid(wall));
  ASSERT_TRUE(IsValid(kX, wall, nullptr, &kN));
  const Ops o = Check(wall, h);
  EXPECT_NEAR(Area(o.i), Area(wall), 1e-15);
  EXPECT_TRUE(o.d.empty()) << Describe(o.d);
  // The same wall reaching below the horizon, clipped: the exact convex clipper agrees.
  const Region low = Wall(-1, 1, -0.5, 1);
  const Ops p = Check(low, h);
  ConvexPolygon cp;
  const Loop& l = low.loops[0];
  cp.vertices = l.vertices;
  cp.edges = l.edges;
  const ConvexPolygon clipped = ClipToHemisphere(kX, kN, cp);
  EXPECT_NEAR(Area(p.i), SolidAngle(std::span<const Vec3>(clipped.Directions(kX)), kN), 1e-15);
  EXPECT_NEAR(Area(p.i), Area(wall), 1e-15);  // the part above is exactly the wall
  EXPECT_TRUE(IsValid(kX, p.i, nullptr, &kN));
  // Touching the horizon at one vertex only.
  const Region tri = Poly({P(0, 1, 0), P(-1, 1, 1), P(1, 1, 1)});
  ASSERT_TRUE(Valid(tri));
  const Ops t = Check(tri, h);
  EXPECT_NEAR(Area(t.i), Area(tri), 1e-15);
  EXPECT_TRUE(t.d.empty());
}

TEST(BooleanTest, HorizonVerticesAsInputs) {
  // Regions with implicit vertices on the horizon (outputs of a clip) as inputs of the next op.
  const Region h = HemisphereRegion(kN);
  const Region a = Intersection(kX, Wall(-1, 1, -1, 1), h);
  const Region b = Intersection(kX, Wall(0, 2, -1, 1), h);
  ASSERT_TRUE(Valid(a));
  ASSERT_TRUE(Valid(b));
  const Ops o = Check(a, b);
  EXPECT_NEAR(Area(o.i), Area(Wall(0, 1, 0, 1)), 1e-15);
  EXPECT_EQ(Topo(o.u).pieces, 1);
  EXPECT_NEAR(Area(o.u), Area(Wall(-1, 2, 0, 1)), 1e-14);
}

// ---------------------------------------------------------------------------------------------
// Nearly degenerate inputs: exact answers on both sides of every degeneracy.

TEST(BooleanTest, NearlyDegenerate) {
  const Region a = Rect(0, 0, 1, 1);
  for (double t : {std::nextafter(1.0, 0.0), 1.0, std::nextafter(1.0, 2.0)}) {
    // b's left edge at u = t: overlapping by one ulp, touching, or one ulp apart.
    const Vec3 b0 = t < 1.0 ? Nudge(P(1, 0), 0, 0.0) : (t > 1.0 ? Nudge(P(1, 0), 0, 9.0) : P(1, 0));
    const Vec3 b1 = t < 1.0 ? Nudge(P(1, 1), 0, 0.0) : (t > 1.0 ? Nudge(P(1, 1), 0, 9.0) : P(1, 1));
    const Region b = Poly({b0, P(2, 0), P(2, 1), b1});
    const Ops o = Check(a, b);
    if (t < 1.0) {
      EXPECT_EQ(o.i.loops.size(), 1u);
      EXPECT_GT(Area(o.i), 0.0);
    } else {
      EXPECT_TRUE(o.i.empty());
    }
    EXPECT_EQ(Topo(o.u).pieces, t > 1.0 ? 2 : 1);
  }
  // A vertex one ulp off the other's edge, on either side.
  for (double toward : {0.0, 9.0}) {
    const Region c = Poly({Nudge(P(0.5, 1), 1, toward), P(1, 2), P(0, 2)});
    const Ops o = Check(a, c);
    EXPECT_EQ(o.i.empty(), toward > 1.0);
    EXPECT_EQ(Topo(o.u).pieces, toward > 1.0 ? 2 : 1);
  }
  // Tiny polygon near x's zenith, tiny overlap.
  const double e = 0x1p-30;
  const Ops o = Check(Rect(0, 0, e, e), Rect(e / 2, e / 2, 2 * e, 2 * e));
  EXPECT_GT(Area(o.i), 0.0);
}

TEST(BooleanTest, TopologyOfSliversIsExact) {
  // A triangle one ulp high: its rounded solid angle may have either sign, its topology not.
  const Region sliver = Poly({P(0, 0), P(2, 0), Nudge(P(1, 0), 1, 9.0)});
  ASSERT_TRUE(Valid(sliver));
  EXPECT_EQ(Topo(sliver).pieces, 1);
  EXPECT_EQ(Topo(sliver).holes, 0);
  const Region ring = Difference(kX, Rect(-1, -1, 3, 3), sliver);
  ASSERT_TRUE(Valid(ring));
  EXPECT_EQ(Topo(ring).pieces, 1);
  EXPECT_EQ(Topo(ring).holes, 1);
  EXPECT_EQ(Topo(HemisphereRegion(kN)).pieces, 1);
  EXPECT_EQ(Topo(Difference(kX, HemisphereRegion(kN), Rect(0, 0, 1, 1))).holes, 1);
}

TEST(BooleanTest, SubnormalOffsetsKeepTopologyExact) {
  // From `nusselt-verify clip` (near_degenerate, seed 1, pair 7283, before that class stopped
  // moving zero coordinates into subnormals): an edge of b lies on the line of an edge of a up to
  // subnormal offsets, so the two circles cross at a point only exact arithmetic can place. The
  // decisions stay exact (valid outputs, right topology); the rounded direction of that crossing,
  // and so the measured area, need not be accurate (boolean.h, Measurement).
  const Vec3 x(-0x1.cp+0, 0x1p+1, -0x1p+0);
  const Region a = RegionFromPoints(
      std::vector<Vec3>{Vec3(-0x1.98p+1, 0x1.3p+0, 0x0p+0), Vec3(-0x1.7p+1, 0x1p-1, 0x0p+0),
                        Vec3(-0x1.ep+0, 0x1.4p-1, 0x0p+0), Vec3(-0x1.1p+0, 0x1.9p+1, 0x0p+0),
                        Vec3(-0x1.ep+2, 0x1.6p+2, 0x1.8p+1)});
  const Region b = RegionFromPoints(
      std::vector<Vec3>{Vec3(-0x1.dc00000000003p+1, 0x1.9p-1, 0x0.0000000000002p-1022),
                        Vec3(-0x1.1cp+2, -0x1.98p+1, 0x1.0000000000002p+0),
                        Vec3(-0x1.5cp+1, 0x1.4p-3, 0x0.0000000000003p-1022),
                        Vec3(-0x1.acp+1, 0x1.88p+0, -0x0.0000000000003p-1022)});
  for (BooleanOp op : {BooleanOp::kIntersection, BooleanOp::kDifference, BooleanOp::kUnion}) {
    const Region r = Boolean(x, a, b, op);
    std::string why;
    EXPECT_TRUE(IsValid(x, r, &why)) << why;
    const RegionTopology t = Topology(x, r, kN);
    EXPECT_EQ(t.pieces, 1);  // as Nef_polyhedron_S2 finds (the intersection is a sliver)
    EXPECT_EQ(t.holes, 0);
  }
  EXPECT_EQ(Topology(x, Difference(x, b, a), kN).pieces, 1);
}

// ---------------------------------------------------------------------------------------------
// Randomised: star polygons, chains of operations, the convex clipper as a reference.

using Rng = test_support::SplitMix64;

// A star polygon around (cu, cv) with k vertices; snap > 0 rounds coordinates to multiples of
// snap (so that many vertices and edges coincide exactly between polygons).
std::vector<Vec3> Star(Rng& rng, int k, double cu, double cv, double r0, double r1, double snap,
                       bool convex) {
  std::vector<Vec3> pts;
  const double r = rng.Range(r0, r1);
  for (int i = 0; i < k; ++i) {
    const double t = 2 * std::numbers::pi * (i + rng.Range(0.1, 0.9)) / k;
    const double ri = convex ? r : rng.Range(r0, r1);
    double u = cu + ri * std::cos(t), v = cv + ri * std::sin(t);
    if (snap > 0) {
      u = std::round(u / snap) * snap;
      v = std::round(v / snap) * snap;
    }
    pts.push_back(P(u, v));
  }
  return pts;
}

TEST(BooleanTest, RandomStarPairs) {
  Rng rng(12345);
  for (int trial = 0; trial < 300; ++trial) {
    const double snap = trial % 3 == 0 ? 0.25 : 0.0;
    const std::vector<Vec3> pa = Star(rng, 3 + trial % 9, 0, 0, 0.5, 2, snap, false);
    const std::vector<Vec3> pb =
        Star(rng, 3 + trial % 7, rng.Range(-1, 1), rng.Range(-1, 1), 0.5, 2, snap, false);
    const Region a = Poly(pa), b = Poly(pb);
    std::string why;
    if (!IsValid(kX, a, &why) || !IsValid(kX, b, &why)) continue;  // snapping made it degenerate
    SCOPED_TRACE("trial " + std::to_string(trial));
    Check(a, b);
  }
}

TEST(BooleanTest, RandomConvexAgainstConvexClipper) {
  Rng rng(777);
  for (int trial = 0; trial < 200; ++trial) {
    const double snap = 0.0;  // snapping could break convexity
    const std::vector<Vec3> pa = Star(rng, 3 + trial % 10, 0, 0, 0.5, 2, snap, true);
    const std::vector<Vec3> pb =
        Star(rng, 3 + trial % 8, rng.Range(-1.5, 1.5), rng.Range(-1.5, 1.5), 0.5, 2, snap, true);
    const Region a = Poly(pa), b = Poly(pb);
    std::string why;
    if (!IsValid(kX, a, &why) || !IsValid(kX, b, &why)) continue;
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Ops o = Check(a, b);
    // Reference: clip a by every edge circle of b with the exact convex splitter.
    ConvexPolygon c;
    for (std::size_t i = 0; i < pa.size(); ++i) {
      c.vertices.push_back(SphericalVertex::Explicit(pa[i]));
      c.edges.push_back(GreatCircle::Edge(pa[i], pa[(i + 1) % pa.size()]));
    }
    for (std::size_t j = 0; j < pb.size() && !c.empty(); ++j) {
      ConvexPolygon pos;
      Split(kX, c, GreatCircle::Edge(pb[j], pb[(j + 1) % pb.size()]), &pos, nullptr);
      c = pos;
    }
    const double ref = c.empty() ? 0.0 : SolidAngle(std::span<const Vec3>(c.Directions(kX)), kN);
    EXPECT_NEAR(Area(o.i), ref, kTol);
    EXPECT_LE(o.i.loops.size(), 1u);
  }
}

TEST(BooleanTest, RandomChainsStayValidAndClosed) {
  // Long chains of operations on snapped stars: every output is a valid input, and every vertex
  // stays an input point or an implicit point of two input circles (no growth of the degree).
  Rng rng(4242);
  std::set<std::tuple<double, double, double>> inputs;
  const auto add = [&](const std::vector<Vec3>& pts) {
    for (const Vec3& p : pts) inputs.insert({p.x, p.y, p.z});
    return Poly(pts);
  };
  const auto is_input_circle = [&](const GreatCircle& c) {
    if (c.is_plane()) return true;
    return inputs.count({c.a().x, c.a().y, c.a().z}) && inputs.count({c.b().x, c.b().y, c.b().z});
  };
  const Region clip = add({P(-2.5, -2.5), P(2.5, -2.5), P(2.5, 2.5), P(-2.5, 2.5)});
  for (int chain = 0; chain < 10; ++chain) {
    Region acc = add(Star(rng, 8, 0, 0, 1, 2.5, 0.125, false));
    if (!IsValid(kX, acc)) continue;
    double expected = Area(acc);
    for (int step = 0; step < 12; ++step) {
      const Region b = add(Star(rng, 3 + step % 6, rng.Range(-2, 2), rng.Range(-2, 2), 0.5, 1.5,
                                step % 2 ? 0.125 : 0.0, false));
      if (!IsValid(kX, b)) continue;
      const int op = step % 3;
      const Region next = op == 0 ? Union(kX, acc, b)
                          : op == 1
                              ? Difference(kX, acc, b)
                              : Intersection(kX, Union(kX, acc, b), Rect(-2.5, -2.5, 2.5, 2.5));
      ASSERT_TRUE(Valid(next)) << "chain " << chain << " step " << step;
      // area identity along the chain
      const double ai = Area(Intersection(kX, acc, b));
      if (op == 0) expected = expected + Area(b) - ai;
      if (op == 1) expected = expected - ai;
      if (op == 2) expected = Area(next);
      EXPECT_NEAR(Area(next), expected, 1e-11) << "chain " << chain << " step " << step;
      for (const Loop& l : next.loops) {
        for (const SphericalVertex& v : l.vertices) {
          if (v.is_explicit) {
            EXPECT_TRUE(inputs.count({v.p.x, v.p.y, v.p.z}));
          } else {
            EXPECT_TRUE(is_input_circle(v.c1) && is_input_circle(v.c2));
          }
        }
        for (const GreatCircle& c : l.edges) EXPECT_TRUE(is_input_circle(c));
      }
      acc = next;
      expected = Area(acc);
    }
  }
}

}  // namespace
}  // namespace nusselt::hemisphere
