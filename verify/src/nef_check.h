// verify/src/nef_check.h — our boolean operations (hemisphere/boolean.h) against CGAL's
// Nef_polyhedron_S2 with an exact kernel, on the generated pairs of clip_cases.h.
//
// The reference side never sees our loops: each polygon is built in Nef_S2 from its convex
// pieces as the union of intersections of half-spheres, with circle normals computed exactly
// (CGAL::Homogeneous<CGAL::Gmpz>: a direction p - x of doubles is an exact dyadic rational,
// scaled to integers; an edge normal is the integer cross product of two such directions), then
// intersected with the half-sphere above x when the polygon is to be clipped. Results are
// regularised (Nef_S2's regularization(): closure of the interior), as ours are.
//
// Compared per operation (intersection, difference A∖B, union):
//   topology: pieces = number of faces of the result (ours: loops of positive solid angle),
//             holes = sum over faces of (boundary cycles - 1) (ours: loops of negative solid
//             angle); both trace each face's boundary cycles the same way (a face whose hole
//             touches its outer boundary at a point has one cycle);
//   area:     the solid angle of the result, ours from our loops, Nef's from the vertices of
//             its face cycles converted to doubles (form_factor.h's SolidAngle on each cycle,
//             measured w.r.t. the normal at x), to 1e-12;
//   validity: every output of ours passes hemisphere::IsValid.
// No CGAL type appears in this header (target nusselt_verify_nef).
#pragma once

#include <memory>
#include <string>

#include "clip_cases.h"
#include "nusselt/hemisphere/boolean.h"

namespace nusselt::verify {

struct RegionSummary {
  int pieces = 0;
  int holes = 0;
  double area = 0.0;  // steradians
};

// A polygon as a Nef_polyhedron_S2 (opaque; cheap to copy: CGAL shares the representation).
class NefRegion {
 public:
  struct Impl;
  NefRegion();
  explicit NefRegion(std::shared_ptr<Impl> impl);
  ~NefRegion();
  NefRegion(const NefRegion&);
  NefRegion& operator=(const NefRegion&);
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

NefRegion BuildNef(const ClipPair& pair, const ClipPolygon& p);
// Set operations, regularised (closure of the interior) unless regularize is false.
NefRegion NefBoolean(const NefRegion& a, const NefRegion& b, hemisphere::BooleanOp op,
                     bool regularize = true);
RegionSummary Summarize(const NefRegion& r, const Vec3& n);
// Size of the Nef result (vertices + edges), and the largest bit length of any of its vertex
// coordinates (to show the growth of exact numbers).
std::size_t NefComplexity(const NefRegion& r);
std::size_t NefMaxCoordinateBits(const NefRegion& r);

// Our side: the polygon as a region, intersected with HemisphereRegion(n) when clipped.
hemisphere::Region BuildOurs(const ClipPair& pair, const ClipPolygon& p);
RegionSummary Summarize(const Vec3& x, const hemisphere::Region& r, const Vec3& n);

struct OpCheck {
  RegionSummary ours, nef;
  bool ours_valid = true;
  std::string invalid_reason;
  bool topology_agrees() const { return ours.pieces == nef.pieces && ours.holes == nef.holes; }
};

struct ClipCheck {
  OpCheck op[3];  // indexed by hemisphere::BooleanOp
  bool inputs_valid = true;
  std::string error;  // an exception from either side (then the rest is not meaningful)
  double ours_seconds = 0.0, nef_seconds = 0.0;  // the three operations, construction excluded
};

ClipCheck CheckAgainstNef(const ClipPair& pair);

// "intersection", "difference", "union".
const char* BooleanOpName(hemisphere::BooleanOp op);

}  // namespace nusselt::verify
