// hemisphere/src/projection.cc
#include "nusselt/hemisphere/projection.h"

namespace nusselt::hemisphere {

Projection ProjectConvex(const Vec3& x, const std::vector<Vec3>& vertices) {
  Projection out{ConvexPolygon{}, false};
  const std::size_t n = vertices.size();
  if (n < 3) return out;
  // For a convex planar polygon every fan triangle (v0, vi, vi+1) has the same orientation seen
  // from x, or zero when degenerate; the first nonzero one decides.
  Sign s = Sign::Zero;
  for (std::size_t i = 1; i + 1 < n && s == Sign::Zero; ++i) {
    s = robust::Orient(x, vertices[0], vertices[i], vertices[i + 1]);
  }
  if (s == Sign::Zero) return out;  // x in the plane, or a degenerate polygon
  // Orient(x, v0, v1, v2) < 0 when x is on the side the counter-clockwise winding faces.
  out.front_facing = s == Sign::Negative;
  std::vector<Vec3> v;
  v.reserve(n);
  // Drop consecutive repeated vertices: they would make zero-length edges with no circle.
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& p = out.front_facing ? vertices[n - 1 - k] : vertices[k];
    if (v.empty() || p != v.back()) v.push_back(p);
  }
  while (v.size() > 1 && v.front() == v.back()) v.pop_back();
  if (v.size() < 3) return out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    out.polygon.vertices.push_back(SphericalVertex::Explicit(v[k]));
    out.polygon.edges.push_back(GreatCircle::Edge(v[k], v[(k + 1) % v.size()]));
  }
  return out;
}

}  // namespace nusselt::hemisphere
