// hemisphere/src/point_location.cc — exact point location in a region and the count of its
// pieces and holes (boolean.h), both by a walk along a great circle to the region's boundary.
#include <optional>
#include <span>

#include "angular_tests.h"
#include "nusselt/hemisphere/boolean.h"

namespace nusselt::hemisphere {

using internal::AngularTests;
using internal::Axis;
using internal::PointOnArc;

PointInRegion Locate(const Vec3& x, const Region& r, const SphericalVertex& q) {
  const AngularTests g(x);
  for (const Loop& l : r.loops) {
    const std::size_t n = l.size();
    for (std::size_t i = 0; i < n; ++i) {
      const GreatCircle& e = l.edges[i];
      if (g.Side(q, e) != Sign::Zero) continue;
      if (g.Position(g.PlaceOnCircle(l.vertices[i], e, -1), g.PlaceOnCircle(q, e, -1),
                     l.vertices[(i + 1) % n]) != PointOnArc::kOff) {
        return PointInRegion::kBoundary;
      }
    }
  }
  const GreatCircle c = g.CircleThrough(q);
  return LocateByWalk(g, g.PlaceOnCircle(q, c, -1), c, r.loops);
}

// A loop of a valid region in the closed hemisphere of n bounds a hole exactly when the region
// to its left (the loop alone, by the left rule) contains the points below the horizon. Test one:
// on a circle c through a vertex of the loop (not the horizon), the implicit point of c and a
// coordinate plane that lies strictly below the horizon; c meets the loop, so the walk along it
// ends on the loop (the "no contact" case, which needs a region in a hemisphere, cannot occur).
RegionTopology Topology(const Vec3& x, const Region& r, const Vec3& n) {
  const AngularTests g(x);
  const GreatCircle h = GreatCircle::Plane(n);
  RegionTopology t;
  for (const Loop& l : r.loops) {
    if (l.size() == 0) continue;
    GreatCircle c = g.CircleThrough(l.vertices[0]);
    if (g.Coplanar(c, h)) c = g.Transverse(l.vertices[0], h);  // the vertex is on the horizon
    std::optional<SphericalVertex> below;
    for (int k = 0; k < 3 && !below; ++k) {
      const SphericalVertex p = SphericalVertex::Implicit(c, Axis(k), Sign::Positive);
      const Sign s = g.Side(p, h);
      if (s != Sign::Zero) below = SphericalVertex::Implicit(c, Axis(k), -s);
    }
    if (!below) throw Error(ErrorCode::kDegenerateInput, "Topology: degenerate circle");
    const PointInRegion at =
        LocateByWalk(g, g.PlaceOnCircle(*below, c, -1), c, std::span<const Loop>(&l, 1));
    if (at == PointInRegion::kInside) {
      ++t.holes;
    } else {
      ++t.pieces;
    }
  }
  return t;
}

}  // namespace nusselt::hemisphere
