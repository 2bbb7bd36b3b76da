// nusselt/hemisphere/projection.h — a planar scene polygon seen from x as a spherical polygon.
#pragma once

#include <vector>

#include "nusselt/hemisphere/convex_polygon.h"

namespace nusselt::hemisphere {

struct Projection {
  ConvexPolygon polygon;  // empty when x lies in the polygon's plane (edge-on: no solid angle)
  bool front_facing;      // x sees the front side (vertices counter-clockwise seen from x)
};

// The directions of the convex planar polygon `vertices` (in order, counter-clockwise seen from
// its front side; collinear and repeated consecutive vertices are allowed) seen from x, as a
// ConvexPolygon with its interior on the positive side of every edge circle (the vertex order is
// reversed for front faces). The orientation is decided by exact Orient signs, so a polygon is
// edge-on exactly when x lies in its plane.
// Precondition: at least three vertices, planar and convex (ScenePolygon pieces are).
Projection ProjectConvex(const Vec3& x, const std::vector<Vec3>& vertices);

}  // namespace nusselt::hemisphere
