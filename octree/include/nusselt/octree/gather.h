// nusselt/octree/gather.h — the exact local gather of paper fig. 4 over the octree: the exact
// irradiance H(x) (eq. 4) at a point x with normal n, projecting voxels front to back and
// stopping as soon as the hemisphere is covered.
//
//   H(x) = sum over patches A of B_s(A) * FF(x, A_vis(x))                               (eq. 4)
//
// Leaves are taken in Octree::FrontToBack order (a voxel never before one that can hide it); in a
// leaf its culling cells (octree.h) in the same octant order, and in a cell its patches in the
// front-to-back order of the cell's PolygonBsp.
// Each convex piece is projected, clipped to the hemisphere and filtered through ONE CoverageBsp
// for the whole point (hemisphere/coverage.h), exactly as scene::Irradiance does over all faces
// (same side rules: x strictly in front of a face's plane sees its front, strictly behind its
// back, in the plane nothing). Two shortcuts, both exact:
//   - a voxel, or a culling cell of a leaf, whose content box (Voxel::content_lo/hi: the bounding
//     box of its patches) has a silhouette that is covered (CoverageBsp::Covers of each
//     silhouette face) is skipped with everything below it: none of its patches could show a
//     fragment;
//   - the traversal stops when CoverageBsp::FullyCovered() (no empty cell above the horizon).
// So the result equals scene::Irradiance over the patches as faces (and over the scene's faces,
// up to the rounding of the cut points and the measurement of more, smaller fragments): the
// octree is only an order and a way to skip, never an approximation.
//
// Gatherer exposes the same machine one voxel at a time for the error-bounded pass (fig. 6): the
// caller chooses which leaves to project; the result is exact only for leaves projected in a
// front-to-back order (a leaf projected after one it hides may have its visible part taken).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "nusselt/octree/octree.h"

namespace nusselt::octree {

struct GatherOptions {
  // false (default): whole traversal. true: skip voxels whose silhouette is covered (exact).
  bool skip_covered_voxels = true;
  // Patches of this scene face are not projected (-1: none). The global pass gathers at points
  // on a face: a planar face cannot see itself, and x, a rounded centroid, may lie an ulp off
  // the face's plane.
  int exclude_face = -1;
  // Also GatherResult::voxels (one entry per projected leaf).
  bool want_voxels = false;
  // Also GatherResult::patches (one entry per visible (patch, side)).
  bool want_patches = false;
};

struct VoxelContribution {
  int voxel = -1;            // leaf index in Octree::voxels()
  Vec3 H{0.0};               // sum of B_s FF of its visible fragments: C(x, v) of bounds.h
  double form_factor = 0.0;  // sum of FF of its visible fragments
  // Patches (of Octree::patches()) with at least one convex piece taken from the leaf's BSP
  // (projected, culled as back-facing or edge-on), and the pieces taken. A patch lies in one
  // leaf, so the patch counts of different leaves add up to distinct patches.
  std::size_t patches_projected = 0;
  std::size_t pieces_projected = 0;
};

struct PatchContribution {
  int patch = -1;            // index in Octree::patches()
  bool front = true;         // x sees its front (else its back)
  double form_factor = 0.0;  // FF(x, A_vis), eq. 3
};

struct GatherResult {
  Vec3 H{0.0};                             // eq. 4, RGB, units of B
  double covered = 0.0;                    // sum of the form factors of all visible fragments
  std::size_t patches_projected = 0;       // distinct patches taken (VoxelContribution)
  std::size_t pieces_projected = 0;        // their convex pieces taken
  std::size_t voxels_projected = 0;        // leaves whose pieces were taken
  std::size_t voxels_skipped = 0;          // voxels (any level) skipped as covered
  bool fully_covered = false;              // the hemisphere was topologically covered
  std::vector<VoxelContribution> voxels;   // with want_voxels, in projection order
  std::vector<PatchContribution> patches;  // with want_patches, sorted by (patch, front first)
};

// Exact irradiance at x with normal n (need not be unit length). Throws kNonFiniteInput for a
// non-finite x or n, kDegenerateInput for n = 0. Thread-safe on a const Octree.
GatherResult Gather(const Octree& octree, const Vec3& x, const Vec3& n,
                    const GatherOptions& options = {});

// The covered region of one point's hemisphere, fed voxel by voxel.
class Gatherer {
 public:
  // Same errors as Gather.
  Gatherer(const Octree& octree, const Vec3& x, const Vec3& n, int exclude_face = -1);
  ~Gatherer();
  Gatherer(Gatherer&&) noexcept;

  // True when nothing of voxel v (any voxel) can be visible: it has no patch, or the silhouette
  // of its content box has no part in an uncovered cell; false when x is in the content box.
  bool SilhouetteCovered(int v) const;
  // Projects leaf v's patches front to back into the covered region and returns what they
  // contributed (visible parts not hidden by anything projected before). Precondition: v is a
  // leaf (kPrecondition). A leaf without patches contributes nothing.
  VoxelContribution ProjectLeaf(int v, std::vector<PatchContribution>* patches = nullptr);

  bool FullyCovered() const;
  double covered() const;  // sum of the form factors of everything projected
  Vec3 H() const;          // sum of the contributions so far

 private:
  // True when every point of box [lo, hi] (may be flat) is hidden from x or below the horizon;
  // false when x is in the closed box.
  bool ContentCovered(const Vec3& lo, const Vec3& hi) const;
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace nusselt::octree
