// nusselt/scene/validate.h — the rules every reader applies to each face it reads, so that every
// Scene a reader returns can be given to ExactScene (exact_scene.h) and the octree unchanged.
//
// A face is accepted when, decided exactly on its input doubles (hemisphere/face_decomposition.h):
// - every coordinate is finite;
// - it has at least 3 distinct vertices and visits no point twice (f 1 2 3 2, or two indices of
//   the same coordinates, is not a simple polygon);
// - it has non-zero area (not all vertices collinear);
// - it is a simple polygon in its dominant projection plane (no two edges cross or touch);
// - it is planar within the tolerance: MeasurePlanarity(v).relative() <= planarity_tolerance.
//   Faces within it that are not EXACTLY planar are accepted silently and split into exactly
//   planar triangles downstream; beyond it a face is an error unless allow_non_planar (then a
//   warning, and the same split).
// The planarity measurement is rounded (a tolerance test on a measurement, not a decision of
// topology); everything else is exact.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "nusselt/scene/load.h"
#include "nusselt/scene/scene.h"

namespace nusselt::scene {

// How far the polygon v is from planar, measured in double: the plane is the one through the
// vertex centroid with the Newell normal. For fewer than 3 vertices, or a zero Newell normal
// (e.g. all vertices collinear), deviation is 0.
struct Planarity {
  double deviation = 0.0;  // largest distance of a vertex from that plane (scene units)
  double diameter = 0.0;   // largest distance between two vertices
  std::size_t worst = 0;   // index of the vertex at that distance (0 when deviation is 0)
  // deviation / diameter; 0 when the diameter is 0.
  double relative() const { return diameter > 0.0 ? deviation / diameter : 0.0; }
};
Planarity MeasurePlanarity(std::span<const Vec3> v);

// Checks `face` (number `index` of its scene) by the rules above. Throws nusselt::Error kBadFile
// "WHERE: face INDEX: reason" (WHERE = face.where.ToString()) for a face that breaks one; appends
// "WHERE: face INDEX: not planar: ...; split into triangles" to `warnings` for a face beyond the
// planarity tolerance accepted under options.allow_non_planar. Uses only
// options.planarity_tolerance and options.allow_non_planar (the tolerance must be finite and
// positive; LoadScene checks it).
void ValidateFace(const Face& face, std::size_t index, const LoadOptions& options,
                  std::vector<std::string>& warnings);

}  // namespace nusselt::scene
