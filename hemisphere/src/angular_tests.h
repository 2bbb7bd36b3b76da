// hemisphere/src/angular_tests.h — internal: the exact tests on points of great circles that
// the boolean operations of boolean.h are made of (which side, how far along a circle, which
// sector of a node a direction falls in), and the two classifications built on them: of a
// direction at a node (ClassifyDirection) and of a point w.r.t. a region (LocateByWalk). Every
// answer is a sign of a robust/ predicate on input points and circles.
//
// Notation: a point of the sphere is a SphericalVertex (its direction d from x); a circle c has
// the oriented normal n_c; the travel direction along c at a point d of c is n_c x d, and the
// positive side of c (n_c . d > 0) is to the left of it.
#pragma once

#include <cmath>
#include <span>

#include "nusselt/hemisphere/boolean.h"
#include "nusselt/robust/error.h"

namespace nusselt::hemisphere::internal {

using robust::ToInt;

constexpr Sign SignOf(int v) {
  return v > 0 ? Sign::Positive : (v < 0 ? Sign::Negative : Sign::Zero);
}
constexpr Sign SignOf(double v) {
  return v > 0 ? Sign::Positive : (v < 0 ? Sign::Negative : Sign::Zero);
}

// The coordinate plane through x with normal e_k: its side of a point is the sign of the point's
// k-th direction coordinate.
inline GreatCircle Axis(int k) {
  Vec3 n(0.0);
  n[k] = 1.0;
  return GreatCircle::Plane(n);
}

// +1 when a and b are the same GreatCircle value, -1 when one is the other reversed (Edge(b, a),
// Plane(-n)), 0 otherwise. Only a shortcut: different values may still be the same plane.
inline int Match(const GreatCircle& a, const GreatCircle& b) {
  if (a.is_plane() != b.is_plane()) return 0;
  if (a.is_plane()) {
    if (a.n() == b.n()) return 1;
    if (a.n() == -b.n()) return -1;
    return 0;
  }
  if (a.a() == b.a() && a.b() == b.b()) return 1;
  if (a.a() == b.b() && a.b() == b.a()) return -1;
  return 0;
}

// A point on a circle c, with a circle t through it that is not the plane of c, and
// tau = sign((n_t x n_c) . d): the side of t into which c's travel direction at d leads. The
// points d' of c with side(d', t) == tau form the open half circle ahead of d, those with
// side -tau the half behind, and side 0 means d' = +-d.
struct PointOnCircle {
  SphericalVertex v;
  GreatCircle t = GreatCircle::Plane(Vec3(0.0));
  Sign tau = Sign::Zero;
  int node = -1;
};

// Where a point of an edge's circle lies w.r.t. the edge (a closed arc shorter than pi): off it,
// at its start, at its end, or strictly inside.
enum class PointOnArc { kOff, kAtStart, kAtEnd, kInterior };

// A boundary arc of a region at a point d: leaving d along c, or arriving at d (then c is the
// arc's circle reversed: the direction from d back along the arc).
struct Ray {
  GreatCircle c;
  bool leaving;
};

// The class of an arc of one region w.r.t. the other region: not classified yet, inside it,
// outside it, or on its boundary with both interiors on the same side (shared, same direction)
// or on opposite sides (shared, opposite direction).
enum class ArcClass { kUnclassified, kInsideOther, kOutsideOther, kSharedSame, kSharedOpposite };

// The exact tests, all signs of robust/ predicates on input points and circles.
class AngularTests {
 public:
  explicit AngularTests(const Vec3& x) : x_(x) {
    // Probe points x + lambda e_k, exactly: the k-th coordinate set to 0 (when x_k != 0) or 1, so
    // probe_k - x is a non-zero multiple of e_k. They only define circles through an explicit
    // point (Transverse, CircleThrough); any point would do, so nothing here is rounded.
    for (int k = 0; k < 3; ++k) {
      probe_[k] = x;
      probe_[k][k] = x[k] == 0.0 ? 1.0 : 0.0;
    }
  }

  Sign Side(const SphericalVertex& v, const GreatCircle& c) const { return v.SideOf(x_, c); }

  // Sign of the k-th coordinate of the direction of v.
  Sign CompSign(const SphericalVertex& v, int k) const {
    if (v.is_explicit) return SignOf(v.p[k] > x_[k] ? 1 : (v.p[k] < x_[k] ? -1 : 0));
    return Side(v, Axis(k));
  }

  // Whether two non-degenerate circles are the same plane (either orientation).
  bool Coplanar(const GreatCircle& c, const GreatCircle& d) const {
    if (Match(c, d) != 0) return true;
    if (!d.is_plane()) {
      return robust::CircleSide(x_, c, d.a()) == Sign::Zero &&
             robust::CircleSide(x_, c, d.b()) == Sign::Zero;
    }
    if (!c.is_plane()) {
      return robust::PlaneSide(x_, d.n(), c.a()) == Sign::Zero &&
             robust::PlaneSide(x_, d.n(), c.b()) == Sign::Zero;
    }
    for (int k = 0; k < 3; ++k) {
      if (robust::ImplicitSide(x_, c, d, Axis(k)) != Sign::Zero) return false;
    }
    return true;
  }

  // sign(n_c . e_k): (e_{k+1} x e_{k+2}) . n_c as an ImplicitSide of two coordinate planes.
  Sign NormalComp(const GreatCircle& c, int k) const {
    if (c.is_plane()) return SignOf(c.n()[k]);
    return robust::ImplicitSide(x_, Axis((k + 1) % 3), Axis((k + 2) % 3), c);
  }

  // For coplanar c and d: +1 when their normals point the same way, -1 when opposite.
  int SameOrientation(const GreatCircle& c, const GreatCircle& d) const {
    const int m = Match(c, d);
    if (m != 0) return m;
    for (int k = 0; k < 3; ++k) {
      const Sign s = NormalComp(c, k);
      if (s != Sign::Zero) return ToInt(s * NormalComp(d, k));
    }
    return 0;
  }

  // sign((n_d x n_c) . q) for a point q on both circles d and c (not the same plane): q is
  // parallel to n_d x n_c, so the sign is the product of the signs of one non-zero coordinate of
  // each. Equivalently, the side of d into which c's travel direction at q points.
  Sign TangentSide(const SphericalVertex& q, const GreatCircle& d, const GreatCircle& c) const {
    if (!q.is_explicit) {
      // q = s (n_c1 x n_c2): read the answer off the definition when {c1, c2} are {d, c}.
      int m1 = Match(q.c1, d), m2 = Match(q.c2, c);
      if (m1 != 0 && m2 != 0) return q.sign * SignOf(m1 * m2);
      m1 = Match(q.c1, c);
      m2 = Match(q.c2, d);
      if (m1 != 0 && m2 != 0) return -q.sign * SignOf(m1 * m2);
      for (int k = 0; k < 3; ++k) {
        const Sign a = robust::ImplicitSide(x_, d, c, Axis(k));
        if (a != Sign::Zero) return a * CompSign(q, k);
      }
      return Sign::Zero;
    }
    // The rounded difference is zero exactly when the exact one is: pick a non-zero coordinate.
    const Vec3 r = q.p - x_;
    int k = 0;
    if (std::fabs(r[1]) > std::fabs(r[k])) k = 1;
    if (std::fabs(r[2]) > std::fabs(r[k])) k = 2;
    return robust::ImplicitSide(x_, d, c, Axis(k)) * CompSign(q, k);
  }

  // A circle through the point q (on c) that is not the plane of c.
  GreatCircle Transverse(const SphericalVertex& q, const GreatCircle& c) const {
    if (!q.is_explicit) return Coplanar(q.c1, c) ? q.c2 : q.c1;
    // q - x lies in the plane of c; a probe direction e_k outside it gives a circle through q
    // and x that is neither degenerate nor c (at most two of three axes lie in a plane).
    for (int k = 0; k < 3; ++k) {
      if (robust::CircleSide(x_, c, probe_[k]) != Sign::Zero) {
        return GreatCircle::Edge(q.p, probe_[k]);
      }
    }
    throw Error(ErrorCode::kDegenerateInput, "boolean: degenerate edge circle");
  }

  // Some non-degenerate circle through the point q.
  GreatCircle CircleThrough(const SphericalVertex& q) const {
    if (!q.is_explicit) return q.c1;
    // e_k with k the smallest coordinate of q - x is not parallel to q - x.
    const Vec3 r = q.p - x_;
    int k = 0;
    if (std::fabs(r[1]) < std::fabs(r[k])) k = 1;
    if (std::fabs(r[2]) < std::fabs(r[k])) k = 2;
    return GreatCircle::Edge(q.p, probe_[k]);
  }

  // The point q (which must lie on c) as a point of c, tagged with the overlay node it stands for
  // (-1 when none), with its transverse circle and the side tau it leads into (PointOnCircle).
  PointOnCircle PlaceOnCircle(const SphericalVertex& q, const GreatCircle& c, int node) const {
    PointOnCircle o;
    o.v = q;
    o.t = Transverse(q, c);
    o.tau = TangentSide(q, o.t, c);
    o.node = node;
    return o;
  }

  // For b on a's circle: +1 when b lies in the open half circle ahead of a, -1 in the half
  // behind, 0 when b = +-a.
  int Ahead(const PointOnCircle& a, const SphericalVertex& b) const {
    return ToInt(Side(b, a.t) * a.tau);
  }

  // Where the point w (on the circle of the edge from u to v) lies w.r.t. that edge.
  PointOnArc Position(const PointOnCircle& u, const PointOnCircle& w,
                      const SphericalVertex& v) const {
    const int a = Ahead(u, w.v);                                         // w ahead of u?
    const int b = Ahead(w, v);                                           // v ahead of w?
    if (a == 0) return b > 0 ? PointOnArc::kAtStart : PointOnArc::kOff;  // w = u, or w = -u
    if (b == 0) return a > 0 ? PointOnArc::kAtEnd : PointOnArc::kOff;    // w = v, or w = -v
    return a > 0 && b > 0 ? PointOnArc::kInterior : PointOnArc::kOff;
  }

  // Counter-clockwise angle class of the directed circle g at the point d, relative to ref (both
  // through d): 0 (same direction), 1 (in (0, pi)), 2 (pi: opposite), 3 (in (pi, 2 pi)).
  // (TangentSide is zero exactly when the two circles through d are the same plane: otherwise
  // n_ref x n_g is a non-zero multiple of d.)
  int Quadrant(const SphericalVertex& d, const GreatCircle& ref, const GreatCircle& g) const {
    const Sign t = TangentSide(d, ref, g);
    if (t == Sign::Zero) return SameOrientation(ref, g) > 0 ? 0 : 2;
    return t == Sign::Positive ? 1 : 3;
  }
  // Whether g1 (in quadrant q1) comes strictly before g2 (in quadrant q2) counter-clockwise.
  bool AngleLess(const SphericalVertex& d, int q1, const GreatCircle& g1, int q2,
                 const GreatCircle& g2) const {
    if (q1 != q2) return q1 < q2;
    if (q1 == 0 || q1 == 2) return false;
    // Both in the same open half turn: g2 is after g1 when it points to g1's left (and at the
    // same angle when they are the same plane: TangentSide zero).
    return TangentSide(d, g1, g2) == Sign::Positive;
  }

 private:
  Vec3 x_;
  Vec3 probe_[3];
};

// The class of an arc leaving the point d in direction dir w.r.t. the region whose boundary arcs
// at d are `rays` (non-empty): the first ray met turning counter-clockwise from dir bounds the
// sector dir lies in. A leaving ray has the region on its left (counter-clockwise side), so dir
// just clockwise of it is outside; an arriving ray's back direction has the region on its right
// (clockwise side), so dir is inside. A ray in direction dir itself is a shared arc. forward:
// the classified arc leaves d (else it arrives at d and dir points back along it).
ArcClass ClassifyDirection(const AngularTests& g, const SphericalVertex& d, const GreatCircle& dir,
                           bool forward, std::span<const Ray> rays);

// The location, w.r.t. the region o, of the point p of the circle c (p not on o's boundary):
// walk along c from p to the first point z where c meets o's boundary (a vertex of o on c, or a
// proper crossing of an edge of o with c); the open arc from p to z does not meet the boundary,
// so p is where the direction from z back to p is (ClassifyDirection). If c meets no boundary at
// all it lies entirely inside or outside o, and since o lies in a closed hemisphere it is outside.
PointInRegion LocateByWalk(const AngularTests& g, const PointOnCircle& p, const GreatCircle& c,
                           std::span<const Loop> o);

}  // namespace nusselt::hemisphere::internal
