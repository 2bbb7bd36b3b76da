// octree/src/silhouette.h — the faces of a box that make its silhouette seen from x (bounds.h).
#pragma once

#include <vector>

#include "nusselt/hemisphere/convex_polygon.h"
#include "nusselt/robust/predicates.h"

namespace nusselt::octree::internal {

// The faces of box [lo, hi] whose outer side x lies strictly on, projected from x and clipped to
// the hemisphere of n (empty ones left out), appended to *faces: their union is the silhouette
// above the horizon, and they do not overlap. Returns false (and appends nothing) when x lies in
// the closed box. Every vertex is a box corner (an input point); every decision exact.
bool SilhouetteFaces(const robust::Vec3& lo, const robust::Vec3& hi, const robust::Vec3& x,
                     const robust::Vec3& n, std::vector<hemisphere::ConvexPolygon>* faces);

}  // namespace nusselt::octree::internal
