// nusselt/hemisphere/irradiance.h — exact irradiance at a point by brute force (paper eq. 4):
// every polygon of the scene, front to back, through the exact hemisphere projection. No octree:
// this is the reference the error-bounded pass is checked against.
//
//   H(x) = sum over faces A of B(A) * FF(x, A_vis(x))                         (eq. 4)
//
// with B(A) the face's radiosity (RGB, in the caller's units, e.g. W m^-2; H has the same units)
// and FF(x, A_vis) the form factor (eq. 3, dimensionless) of the part of A that x sees above its
// tangent plane, unoccluded by the faces in front of it. The visible parts come from the spherical
// coverage BSP (coverage.h) fed in the front-to-back order of a 3D polygon BSP (polygon_bsp.h):
// every visibility decision is an exact predicate; only the form factors of the visible
// fragments are rounded measurements (form_factor.h states their accuracy), summed with
// compensation.
//
// ## Faces
//
// A face is a planar polygon of any vertex count, counter-clockwise seen from its front side,
// convex or not (it must be simple). ExactScene cuts each face into exact convex planar pieces
// once (face_decomposition.h): a convex face stays whole, a non-convex one is triangulated by ear
// clipping and merged back into convex pieces, and a face that is not EXACTLY planar (a quad whose
// decimal coordinates were rounded, or one accepted by the loader's planarity tolerance) is split
// into triangles. Pieces keep their face. Zero-area faces are dropped.
//
// Sides: x sees a face's front when x lies strictly on the side its counter-clockwise normal
// points to. A face seen from behind still occludes but emits nothing (its fragments count in
// `covered` and are reported with front = false); with IrradianceOptions::cull_backfaces it is
// dropped entirely (the paper's optimisation, valid only when every face belongs to a closed
// solid seen from outside, or a closed room seen from inside). A face whose plane contains x is
// edge-on: it has no solid angle and is skipped.
#pragma once

#include <cstddef>
#include <vector>

#include "nusselt/hemisphere/polygon_bsp.h"
#include "nusselt/robust/predicates.h"

namespace nusselt::hemisphere {

using robust::Vec3;

struct SceneFace {
  std::vector<Vec3> vertices;  // planar, simple, counter-clockwise seen from the front
  int id = 0;                  // caller's id (e.g. OBJ face index), reported in fragments
  Vec3 radiosity{0.0};         // B, RGB; 0 for faces that only occlude
};

// A scene prepared once for exact queries from any point: the faces' convex pieces in a
// PolygonBsp. Immutable after construction; Irradiance may be called from several threads.
class ExactScene {
 public:
  // Throws nusselt::Error kNonFiniteInput for a non-finite vertex or radiosity, kDegenerateInput
  // for a face that is not a simple polygon (message names the face id).
  explicit ExactScene(std::vector<SceneFace> faces);

  std::size_t face_count() const { return ids_.size(); }
  // Convex pieces in the BSP (after the decomposition and the BSP's own splits).
  std::size_t piece_count() const { return bsp_.pieces().size(); }
  const PolygonBsp& bsp() const { return bsp_; }
  // Id and radiosity of face k (0 <= k < face_count(), in the order given).
  int id(std::size_t k) const { return ids_[k]; }
  const Vec3& radiosity(std::size_t k) const { return radiosity_[k]; }

 private:
  std::vector<int> ids_;
  std::vector<Vec3> radiosity_;
  PolygonBsp bsp_;
};

struct IrradianceOptions {
  // false (default): faces seen from behind occlude but emit nothing. true: they are dropped
  // before projection (valid for closed solids only; see the file comment).
  bool cull_backfaces = false;
  // false (default): only the totals. true: also PointIrradiance::fragments.
  bool want_fragments = false;
};

// The visible part of one face seen from x: the sums over its visible fragments.
struct FaceFragment {
  int face = 0;              // the face's id
  bool front = true;         // x sees its front side (else it emits nothing)
  double solid_angle = 0.0;  // steradians
  double form_factor = 0.0;  // dimensionless, eq. 3
};

struct PointIrradiance {
  Vec3 H{0.0};           // eq. 4, RGB, units of the radiosities
  double covered = 0.0;  // sum of the form factors of everything visible (1 when the hemisphere
                         // is entirely covered)
  // Convex pieces taken from the front-to-back order (projected, or dropped as culled, edge-on or
  // below the horizon) before the hemisphere was topologically covered or the scene ended.
  std::size_t patches_projected = 0;
  bool fully_covered = false;  // coverage.h FullyCovered(): no empty cell left above the horizon
  // With want_fragments: one entry per (face id, side) with a visible fragment, sorted by face id,
  // front before back.
  std::vector<FaceFragment> fragments;
};

// Exact irradiance at x with normal n (n need not be unit length). Throws nusselt::Error
// kNonFiniteInput for a non-finite x or n, kDegenerateInput for n = 0.
PointIrradiance Irradiance(const ExactScene& scene, const Vec3& x, const Vec3& n,
                           const IrradianceOptions& options = {});

}  // namespace nusselt::hemisphere
