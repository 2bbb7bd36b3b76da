// hemisphere/src/angular_tests.cc — the two classifications of angular_tests.h: a direction at
// a node against the boundary arcs there, and a point against a region by a walk along a circle.
#include "angular_tests.h"

#include <optional>
#include <vector>

namespace nusselt::hemisphere::internal {

ArcClass ClassifyDirection(const AngularTests& g, const SphericalVertex& d, const GreatCircle& dir,
                           bool forward, std::span<const Ray> rays) {
  std::size_t best = 0;
  int best_q = g.Quadrant(d, dir, rays[0].c);
  for (std::size_t i = 1; i < rays.size() && best_q != 0; ++i) {
    const int q = g.Quadrant(d, dir, rays[i].c);
    if (g.AngleLess(d, q, rays[i].c, best_q, rays[best].c)) {
      best = i;
      best_q = q;
    }
  }
  const Ray& r = rays[best];
  if (best_q == 0) return r.leaving == forward ? ArcClass::kSharedSame : ArcClass::kSharedOpposite;
  return r.leaving ? ArcClass::kOutsideOther : ArcClass::kInsideOther;
}

PointInRegion LocateByWalk(const AngularTests& g, const PointOnCircle& p, const GreatCircle& c,
                           std::span<const Loop> o) {
  std::optional<PointOnCircle> best;
  int best_half = 0;  // 0: in (0, pi) ahead of p, 1: at pi (-p), 2: in (pi, 2 pi)
  const auto consider = [&](const PointOnCircle& q) {
    const int h = g.Ahead(p, q.v);
    const int half = h > 0 ? 0 : (h == 0 ? 1 : 2);
    if (!best || half < best_half || (half == best_half && half != 1 && g.Ahead(q, best->v) > 0)) {
      best = q;
      best_half = half;
    }
  };
  std::vector<Sign> sides;
  for (const Loop& l : o) {
    const std::size_t n = l.size();
    sides.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      sides[i] = g.Side(l.vertices[i], c);
      if (sides[i] == Sign::Zero) consider(g.PlaceOnCircle(l.vertices[i], c, -1));
    }
    for (std::size_t i = 0; i < n; ++i) {
      const int s0 = ToInt(sides[i]), s1 = ToInt(sides[(i + 1) % n]);
      if (s0 * s1 >= 0) continue;
      // The edge leaves the positive side of c at n_e x n_c (enters it at the opposite point).
      const int s = s0 > 0 ? 1 : -1;
      PointOnCircle z;
      z.v = SphericalVertex::Implicit(l.edges[i], c, SignOf(s));
      z.t = l.edges[i];
      z.tau = SignOf(s);  // (n_e x n_c) . s (n_e x n_c)
      consider(z);
    }
  }
  if (!best) return PointInRegion::kOutside;
  std::vector<Ray> rays;
  for (const Loop& l : o) {
    const std::size_t n = l.size();
    for (std::size_t i = 0; i < n; ++i) {
      const GreatCircle& e = l.edges[i];
      if (g.Side(best->v, e) != Sign::Zero) continue;
      const PointOnArc pos = g.Position(g.PlaceOnCircle(l.vertices[i], e, -1),
                                        g.PlaceOnCircle(best->v, e, -1), l.vertices[(i + 1) % n]);
      if (pos == PointOnArc::kAtStart || pos == PointOnArc::kInterior) rays.push_back(Ray{e, true});
      if (pos == PointOnArc::kAtEnd || pos == PointOnArc::kInterior)
        rays.push_back(Ray{Reversed(e), false});
    }
  }
  if (rays.empty()) {
    throw Error(ErrorCode::kPrecondition, "boolean: invalid region (boundary point without edge)");
  }
  const ArcClass st = ClassifyDirection(g, best->v, Reversed(c), true, rays);
  if (st == ArcClass::kInsideOther) return PointInRegion::kInside;
  if (st == ArcClass::kOutsideOther) return PointInRegion::kOutside;
  throw Error(ErrorCode::kPrecondition, "boolean: invalid region (walk ran along an edge)");
}

}  // namespace nusselt::hemisphere::internal
