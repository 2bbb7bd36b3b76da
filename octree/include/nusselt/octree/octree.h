// nusselt/octree/octree.h — patches and the energy octree of paper §4.1 (eq. 5, 6), the scene
// representation the global pass (radiosity.h) and the local pass (gather.h, bounds.h) run on.
//
// ## The lattice
//
// Every cut is an axis-aligned plane of ONE dyadic lattice. Patching cuts faces at the lattice
// planes o + i s of spacing s = the largest power of two <= max_patch_size / sqrt(3); the root
// voxel is the cube [o, o + S]^3 with o = floor(min / s) * s per axis (min: the scene's smallest
// coordinates) and S = 2^e the smallest power of two with o + S >= max on every axis, so the
// root contains the scene whatever the signs of its coordinates; the octree build cuts patches
// at the mid-planes o + j S / 2^l of the voxels it subdivides, planes of the same family. Every
// such plane is a double computed exactly while l <= max_level (Build checks it, see
// "Parameters"). So a patch lies in one closed cell of spacing s (its bounding-box diagonal is
// <= s sqrt(3) <= max_patch_size) and in its leaf's closed box.
//
// ## Cuts are rounded once, and the result is a valid exact scene
//
// A cut point on an edge is the one rounded construction: q[k] = c exactly on the plane x_k = c,
// the other coordinates interpolated from the edge's two ends taken in lexicographic order, and
// always from the ends of the ORIGINAL face edge the point lies on (or, inside a face, from the
// face's plane), so every face sharing an edge computes the same point. After all cuts the patches
// are made conforming: every patch vertex that lies on another patch's edge (within the rounding
// of the cut points, 16 ulps of the coordinates) is inserted into that edge, so neighbouring
// patches, of the same face or not, share their boundaries vertex for vertex: the patches of a
// face tile it without gaps or overlaps and no T-junction leaves a crack. A patch whose rounded
// vertices are not exactly coplanar is still a valid face: scene::ExactScene splits it into exact
// planar triangles (hemisphere/face_decomposition.h). After this, the patches are input points:
// every later decision is an exact predicate on them.
//
// ## The build (eq. 5, 6)
//
// ⌈B(v)⌉ (eq. 5) is the per-channel maximum radiosity of the patches in voxel v over both sides;
// its scalar size |⌈B(v)⌉| is the largest channel. Starting from the root with all patches, a
// voxel stays a leaf when (eq. 6)
//     |⌈B(v)⌉| * diagonal(v) < energy_threshold   or   level(v) >= max_level,
// else it is split into its eight octants and its patches are cut at its three mid-planes (the
// paper writes level > maxlevel with its root at level 1; here the root is level 0 and no voxel is
// deeper than max_level). Voxels with no patch are leaves and are not subdivided.
//
// B is not known before the global pass: Build uses the emission (B = E on the front side, 0 on
// the back). After the global pass the octree is REBUILT on the solution (Rebuilt): eq. 6 is
// applied again with the solved B, voxels subdivide further, and every patch cut by the rebuild
// gives its pieces its own B (the radiosity is piecewise constant over the old patches, so the
// radiosity function on the surfaces does not change). Rebound only refreshes ⌈B(v)⌉ for a B
// given on the current patches (no new voxels).
//
// ## Parameters (bad input throws nusselt::Error kBadOption, naming the parameter)
//
// max_patch_size > 0 and energy_threshold > 0, both finite; 0 <= max_level <= 40, and the voxel
// size S / 2^max_level is at least 2^20 ulps of the largest coordinate (else the lattice planes
// are not exact doubles or the cells are noise): "max-level N is beyond what the coordinates
// allow (voxel size ... at coordinates up to ...)".
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "nusselt/scene/exact_scene.h"
#include "nusselt/scene/scene.h"

namespace nusselt::octree {

using robust::Vec3;
using scene::SideRadiosity;

struct OctreeParams {
  // Defaults chosen for builtin:living-room (1,245 faces): 2,970 patches, 449 voxels, depth 6
  // (`nusselt info builtin:living-room`), near the paper's 2,985 patches for its room.
  // Largest bounding-box diagonal of a patch, in scene units (metres for the built-in scenes).
  double max_patch_size = 1.0;
  // EnergyThreshold of eq. 6, in units of radiosity times length (W m^-1).
  double energy_threshold = 20.0;
  // Deepest level (root = 0).
  int max_level = 8;
};

// Throws nusselt::Error kBadOption for parameters outside the ranges above (not the coordinate
// check, which needs the scene: Build does it).
void ValidateParams(const OctreeParams& params);

struct Patch {
  // Closed polygon, counter-clockwise seen from the front of its face; neighbours' vertices on
  // its edges are included (see the file comment). Not necessarily exactly planar.
  std::vector<Vec3> vertices;
  int face = -1;  // the scene face it is part of (its index in Scene::faces)
  // Three INPUT vertices of the face (of the exactly planar convex piece of it,
  // face_decomposition.h ConvexPieces, that the patch was cut from), spanning its plane,
  // counter-clockwise seen from the front: the plane scene::Irradiance decides the side of the face
  // on. The patch's own cut vertices are rounded, so its plane is off the face's by a few ulps; the
  // gather decides which side x sees (front, back, or edge-on in the plane) on this triple, like
  // brute force, and so a point on the face a few ulps in front of it is not behind its patches
  // (gather.h).
  std::array<Vec3, 3> plane{};
  Vec3 centre{0.0};           // area centroid (a measurement), on the face up to rounding
  Vec3 normal{0.0};           // unit normal of the face's front side (a measurement)
  double area = 0.0;          // scene units squared (a measurement)
  Vec3 reflectance{0.0};      // rho of the front side (Scene::Reflectance)
  Vec3 emission{0.0};         // E of the front side (Scene::Emission)
  bool two_sided = false;     // the back side reflects too (Scene::TwoSided)
  SideRadiosity radiosity{};  // B leaving each side (Build: E / 0; Rebuilt / Rebound: given)
};

struct Voxel {
  Vec3 lo{0.0}, hi{0.0};  // the closed box [lo, hi]; exact lattice points
  int level = 0;          // root 0
  int parent = -1;        // -1 for the root
  // Children by octant: bit 0 set = upper half in x, bit 1 = in y, bit 2 = in z; -1 for a leaf.
  std::array<int, 8> children{-1, -1, -1, -1, -1, -1, -1, -1};
  std::vector<int> patches;  // leaves only: indices into Octree::patches(), increasing
  Vec3 max_radiosity{0.0};   // ⌈B(v)⌉ (eq. 5) per channel over the patches below, both sides
  // The bounding box of the patch vertices below (inside [lo, hi]; may be flat); content_lo >
  // content_hi on every axis when there is no patch below. Whatever is hidden of this box from
  // x is hidden of the voxel's patches: the gather's skip tests it rather than [lo, hi].
  Vec3 content_lo{1.0}, content_hi{0.0};
  bool empty() const { return !(content_lo.x <= content_hi.x); }
  bool leaf() const { return children[0] < 0; }
  Vec3 centre() const { return (lo + hi) * 0.5; }
};

// What a front-to-back visit says after each voxel.
enum class Visit {
  kDescend,  // go on (into the voxel's children when it has some)
  kSkip,     // do not enter this voxel's children; go on with the next voxel
  kStop,     // end the traversal
};

class Octree {
 public:
  // Patches the scene's faces and builds the octree on the emission (see the file comment).
  // Throws kBadOption for bad parameters, and what scene::ExactScene throws for faces it cannot
  // take (the scene's readers already refuse those).
  static Octree Build(const scene::Scene& scene, const OctreeParams& params);

  // The octree rebuilt on b (b[i] = B of patches()[i]; see the file comment). Throws
  // kPrecondition when b does not have one entry per patch, kNonFiniteInput for a non-finite B.
  Octree Rebuilt(std::span<const SideRadiosity> b) const;

  // Sets every patch's B to b and recomputes ⌈B(v)⌉; the voxels stay as they are.
  void Rebound(std::span<const SideRadiosity> b);

  const OctreeParams& params() const { return params_; }
  const std::vector<Patch>& patches() const { return patches_; }
  const std::vector<Voxel>& voxels() const { return voxels_; }  // voxels()[0] is the root
  std::size_t leaf_count() const;
  int depth() const;                                      // deepest level of a voxel
  std::size_t face_count() const { return face_count_; }  // faces of the scene it was built from
  double patch_cell() const { return patch_cell_; }       // s of the file comment

  // The exact scene of leaf voxel v's patches, for exact queries: its face k is patch
  // voxels()[v].patches[k]; ranks are the patches' faces (coplanar patches of different faces keep
  // the scene's order). Its radiosities are zero: B is read from patches(). Precondition: v is a
  // leaf with patches (else kPrecondition).
  const scene::ExactScene& LeafScene(int v) const;
  // The convex pieces of patch i, whose union is the patch (pieces of its convex decomposition,
  // split further by the BSP of the culling cell it lies in; ids are not meaningful).
  const std::vector<hemisphere::ScenePolygon>& PatchPieces(int i) const {
    return patch_pieces_.at(static_cast<std::size_t>(i));
  }

  // Calls visit(v) for voxels front to back from x: every voxel before every voxel that can hide
  // part of it from x (octant order: in each voxel the children are taken as c = i XOR s for
  // i = 0 .. 7, s the octant of x; a segment from x into child c can only cross children c' whose
  // far bits are a subset of c's, which come earlier). A voxel is visited before its children;
  // kSkip leaves them out, kStop ends.
  void FrontToBack(const Vec3& x, const std::function<Visit(int)>& visit) const;

 private:
  // The culling cells of a leaf: the gather's finer grouping of a leaf's patches below eq. 6
  // (which keeps the leaves, their bounds and their patches). The leaf's box is cell 0; a cell
  // with more than kCellPatches patches is split at its mid-planes into octant cells, down to
  // cells of size 2 s (mid-planes then are patch-lattice planes, which no patch crosses), and
  // only when every one of its patches lies in one octant's closed box; so the octant order
  // from x (FrontToBack's) is a front-to-back order of the cells too, and each cell leaf's
  // patches are ordered by the cell's own PolygonBsp. Cells without patches are left out.
  struct CullCell {
    Vec3 mid{0.0};                          // the mid-point of the cell's box (octant order)
    Vec3 content_lo{0.0}, content_hi{0.0};  // the bounding box of its patch vertices
    std::array<int, 8> children{-1, -1, -1, -1, -1, -1, -1, -1};  // indices in the leaf's cells
    bool leaf = true;
    std::vector<int> patches;  // cell leaves: indices into patches(), increasing
    std::shared_ptr<const scene::ExactScene> scene;  // cell leaves: face k is patches[k]
  };
  static constexpr std::size_t kCellPatches = 4;
  const std::vector<CullCell>& Cells(int v) const { return cells_[static_cast<std::size_t>(v)]; }

  OctreeParams params_;
  std::vector<Patch> patches_;
  std::vector<Voxel> voxels_;
  std::vector<std::vector<CullCell>> cells_;  // per voxel; empty but for leaves with patches
  std::vector<std::shared_ptr<const scene::ExactScene>> leaf_scene_;  // per voxel; null if none
  std::size_t face_count_ = 0;
  double patch_cell_ = 0.0;
  std::vector<std::vector<hemisphere::ScenePolygon>> patch_pieces_;
  std::shared_ptr<const scene::Scene> scene_;  // a copy of the scene built from (for Rebuilt)

  friend class OctreeBuilder;
  friend class Gatherer;
};

// Scalar size of an RGB radiosity: its largest channel.
inline double MaxChannel(const Vec3& b) { return std::max(b.x, std::max(b.y, b.z)); }

}  // namespace nusselt::octree
