// nusselt/scene/exact_scene.h — exact irradiance at a point by brute force (paper eq. 4): every
// face of a scene, front to back, through the exact hemisphere projection. No octree: this is the
// reference the error-bounded pass is checked against, and the exact query the octree runs over
// the patches it cannot bound.
//
//   H(x) = sum over faces A of B_s(A) * FF(x, A_vis(x))                          (eq. 4)
//
// with B_s(A) the radiosity leaving the side s of A that x sees (RGB, in the caller's units, e.g.
// W m^-2; H has the same units) and FF(x, A_vis) the form factor (eq. 3, dimensionless) of the
// part of A that x sees above its tangent plane, unoccluded by the faces in front of it. The
// visible parts come from the spherical coverage BSP (hemisphere/coverage.h) fed in the
// front-to-back order of a 3D polygon BSP (hemisphere/polygon_bsp.h): every visibility decision
// is an exact predicate; only the form factors of the visible fragments are rounded measurements
// (hemisphere/form_factor.h states their accuracy), summed with compensation.
//
// ## Faces
//
// ExactScene takes scene::Face polygons (scene.h): planar, simple, any vertex count,
// counter-clockwise seen from the front, convex or not. It reads their vertices only (their
// materials are the caller's business: the radiosities say what each side sends). It cuts each
// face into exact convex planar pieces once (hemisphere/face_decomposition.h): a convex face stays
// whole, a non-convex one is triangulated by ear clipping and merged back into convex pieces, and
// a face that is not EXACTLY planar (a quad whose decimal coordinates were rounded, or one
// accepted by a reader's planarity tolerance) is split into triangles. Pieces keep their face.
// Zero-area faces have no pieces: they are never seen.
//
// Face k of the span given is reported as id k (FaceFragment::face): a caller that builds an
// ExactScene over a subset or a refinement of a scene (the octree's patches) keeps its own map
// from k to what the face stands for.
//
// ## Sides
//
// x sees a face's front when x lies strictly on the side its counter-clockwise normal points to,
// its back when strictly on the other side; the face then sends radiosity[k].front or .back.
// A one-sided face (scene.h: back side black) has back = 0: seen from behind it occludes and
// sends nothing. With IrradianceOptions::cull_backfaces a face seen from behind is dropped
// entirely, whatever its back radiosity (the paper's optimisation, valid only when every face
// belongs to a closed solid seen from outside, or a closed room seen from inside). A face whose
// plane contains x is edge-on: it has no solid angle and is skipped.
//
// ## Coplanar faces
//
// Overlapping faces in one plane (a rug on a floor, duplicated faces) have no front-to-back order
// of their own: the one with the lower rank is in front (hemisphere::ScenePolygon::rank), ranks
// default to the face index k, and equal ranks fall back to the order given. Callers that
// reorder or refine faces and want the same answer pass the original ranks (the octree: the
// parent face's index).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "nusselt/hemisphere/polygon_bsp.h"
#include "nusselt/scene/scene.h"

namespace nusselt::scene {

// The radiosity B leaving each side of a face (RGB, >= 0 in physical use; only finiteness is
// checked). One-sided faces have back = 0 (scene.h).
struct SideRadiosity {
  Vec3 front{0.0};
  Vec3 back{0.0};
};

// Direct lighting: front = the face's emission E (Scene::Emission), back = 0, for every face of
// the scene in order (every face that does not emit only occludes). No error.
std::vector<SideRadiosity> DirectRadiosity(const Scene& scene);

// A scene prepared once for exact queries from any point: the faces' convex pieces in a
// PolygonBsp. Immutable after construction; Irradiance may be called from several threads.
class ExactScene {
 public:
  // faces[k] sends radiosity[k]; rank[k] orders it among coplanar faces (empty: rank k).
  // Throws nusselt::Error kPrecondition when radiosity (or a non-empty rank) does not have one
  // entry per face, kNonFiniteInput for a non-finite vertex or radiosity, kDegenerateInput for a
  // face that is not a simple polygon; messages name the face ("face K (FILE:LINE): ...").
  ExactScene(std::span<const Face> faces, std::span<const SideRadiosity> radiosity,
             std::span<const int> rank = {});
  // The scene's faces, in order (face k of the scene is id k).
  ExactScene(const Scene& scene, std::span<const SideRadiosity> radiosity)
      : ExactScene(std::span<const Face>(scene.faces), radiosity) {}

  std::size_t face_count() const { return radiosity_.size(); }
  // Convex pieces in the BSP (after the decomposition and the BSP's own splits).
  std::size_t piece_count() const { return bsp_.pieces().size(); }
  const hemisphere::PolygonBsp& bsp() const { return bsp_; }
  // The radiosity of face k (0 <= k < face_count()).
  const SideRadiosity& radiosity(std::size_t k) const { return radiosity_[k]; }

 private:
  std::vector<SideRadiosity> radiosity_;
  hemisphere::PolygonBsp bsp_;
};

struct IrradianceOptions {
  // false (default): a face seen from behind occludes and sends its back radiosity. true: it is
  // dropped before projection (valid for closed solids only; see the file comment).
  bool cull_backfaces = false;
  // false (default): only the totals. true: also PointIrradiance::fragments.
  bool want_fragments = false;
};

// The visible part of one side of one face seen from x: the sums over its visible fragments.
struct FaceFragment {
  int face = 0;              // k: the face's index in what the ExactScene was built from
  bool front = true;         // x sees its front side (else its back)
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
  // With want_fragments: one entry per (face, side) with a visible fragment, sorted by face,
  // front before back.
  std::vector<FaceFragment> fragments;
};

// Exact irradiance at x with normal n (n need not be unit length). Throws nusselt::Error
// kNonFiniteInput for a non-finite x or n, kDegenerateInput for n = 0.
PointIrradiance Irradiance(const ExactScene& scene, const Vec3& x, const Vec3& n,
                           const IrradianceOptions& options = {});

}  // namespace nusselt::scene
