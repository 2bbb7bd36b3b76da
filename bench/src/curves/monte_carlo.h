// bench/src/curves/monte_carlo.h — the Monte Carlo gather: the baseline a user would otherwise
// pick for H(x), on the same global solution and the same primary hits as the exact and
// error-bounded passes (it is a localpass::Gather, so localpass::Render gives it the same x, N).
//
// ## The estimator
//
//   H(x) = integral over the hemisphere of n of B(x, w) cos(theta) / pi dw          (paper eq. 4)
//
// with B(x, w) the radiosity leaving the first patch the ray from x in direction w meets, on the
// side the ray arrives at (Patch::radiosity.front when Hit::front, else .back). Directions are
// drawn with the density cos(theta) / pi, so each sample's weight is 1 and the estimate is the mean
// of B over the N rays: unbiased, variance O(1 / N) (standard error O(N^-1/2); stratification
// only lowers it). A ray that meets nothing reads B = 0 (in a closed scene none does).
//
// ## Directions
//
// N = m^2 rays per point (m >= 1): the unit square is cut into an m x m grid, one jittered point
// (u1, u2) per cell, mapped to the unit disk by Shirley and Chiu's concentric map (area
// preserving, so the strata stay equal-area) and lifted to the hemisphere, z = sqrt(1 - r^2)
// (Malley's method: uniform on the disk is cos-weighted on the hemisphere). The frame (t, b, n) is
// Duff et al.'s branchless orthonormal basis of n. The jitters come from SplitMix64 of a hash of
// the bits of x and n and the ray index: a point's estimate depends only on the point, not on
// threads or pixel order.
//
// ## The rays
//
// Rays are cast through localpass::Raycaster built over the octree's PATCHES as faces (so the face
// index of a hit is the patch index and B is read without locating anything). The origin is x
// itself, on its own surface: a ray leaving into the hemisphere can meet its own plane only at
// t ~ 0 (x is a few ulps off it), so hits with t <= kSelfHitT * (scene extent) are not taken
// (tmin). No real surface lies that close in a scene of axis-aligned boxes on a 1/1024 m grid.
//
// ## Coplanar faces
//
// Overlapping faces in one plane (the living room's rug on its floor) are ordered by rank, as
// in the exact pass: the lower rank is in front (scene/exact_scene.h, "Coplanar faces"; a
// patch's rank is its scene face, Patch::face, as octree/gather.h passes it). The ray caster
// cannot see that order: its "lower t wins" compares the t of the same point computed in two
// different triangles, which differ by rounding, so behind the rug it picked the rug or a floor
// plank at random (40 % of the rays there read the floor: a bias of 13 % in the quick report's
// worst pixel that no N removes). So each patch keeps the patches of lower rank that are
// coincident with it (plane normals within 2^-40, offsets within 2^-40 of the scene's extent,
// bounding boxes overlapping), and a hit on a patch is given to the lowest-ranked of those
// whose polygon contains the hit point (a crossing test in the plane of its two minor axes; the
// hit point's own error is a few ulps), read on the side the ray arrives at. A hit on a
// patch's boundary may go either way: a set of directions of measure zero.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "nusselt/localpass/raycast.h"
#include "nusselt/localpass/render.h"
#include "nusselt/octree/octree.h"

namespace nusselt::bench {

using robust::Vec3;

class MonteCarloGather final : public localpass::Gather {
 public:
  // Self-hit margin relative to the largest extent of the scene's bounding box.
  static constexpr double kSelfHitT = 1e-9;

  // rays = m^2 for some m >= 1 (else nusselt::Error kBadOption naming the count). The octree must
  // outlive the gather; its patches' radiosities are what is read.
  MonteCarloGather(std::shared_ptr<const octree::Octree> octree, int rays, std::uint64_t seed = 1);

  // The estimate at x with normal n (unit). GatherStats: patches_projected = 0 (no projection),
  // covered = fraction of rays that met a patch. Thread-safe.
  localpass::GatherResult Irradiance(const Vec3& x, const Vec3& n, int face) const override;
  std::string name() const override { return "monte-carlo"; }

  int rays() const { return rays_; }

  // The direction of stratum (i, j) of an m x m grid with jitter (ju, jv) in [0, 1)^2, in the frame
  // whose z axis is n (unit): cos-weighted (see the file comment). For tests.
  static Vec3 Direction(const Vec3& n, int m, int i, int j, double ju, double jv);

 private:
  std::shared_ptr<const octree::Octree> octree_;
  // Whether the (near-planar) polygon of patch p contains point q, seen along its normal.
  bool Contains(int p, const Vec3& q) const;

  std::unique_ptr<localpass::Raycaster> raycaster_;
  // coincident_[p]: the patches of lower rank coincident with patch p (see "Coplanar faces"),
  // by increasing (rank, patch index).
  std::vector<std::vector<int>> coincident_;
  int rays_ = 0, m_ = 0;
  std::uint64_t seed_ = 1;
  double tmin_ = 0.0;
};

}  // namespace nusselt::bench
