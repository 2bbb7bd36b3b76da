// nusselt/octree/bounds.h — view-dependent bounds on what a voxel contributes to the irradiance at
// a point x with normal n (paper §4.2), selectable by name, and the order of decreasing bound.
//
// The quantity bounded, per RGB channel, is the voxel's TRUE (occluded) contribution
//     C(x, v) = sum over patches A in v of B_s(A) * FF(x, A_vis(x)),
// A_vis(x) the part of A that x sees above its tangent plane with every other patch of the scene
// occluding, and B_s the radiosity of the side of A that x sees (gather.h measures it exactly).
//
// ## The silhouette
//
// The silhouette of the box [lo, hi] seen from x is the union of the projections of its faces
// whose outer side x lies strictly on (1, 2 or 3 faces, 4 or 6 silhouette vertices, paper fig. 5);
// the projections of these faces do not overlap (the box is convex). Each face is a quad of exact
// lattice points, projected (hemisphere/projection.h) and clipped to the hemisphere of n with the
// exact predicates of robust/; FF_sil(x, v) is the sum of their form factors (eq. 3). x in the
// closed box (inside, or on a face, edge or corner: no face or not all of the box is in front of
// x) gives FF_sil = 1 by definition (paper: "inside the voxel the form factor is defined to be 1"),
// which bounds any FF.
//
// ## The bounds (each a per-channel RGB value)
//
// - kEq7, paper eq. 7: ⌈B(v)⌉ * FF_sil(x, v). A bound: every A_vis lies inside the silhouette
//   and above the horizon, the A_vis are disjoint, so sum B_s FF(A_vis) <= ⌈B⌉ sum FF(A_vis) <=
//   ⌈B⌉ FF_sil. Loose: it charges the maximum radiosity to the whole silhouette.
// - kEq8, paper eq. 8 as printed: FF_sil(x, v) * max_A B_s(A) (xc . N(A)). The printed dot
//   product of the vector xc from x to A's centre with A's normal has units of length and is
//   negative for every patch x sees the front of; we read it as the cosine at the patch,
//   max(0, (x - c)/|x - c| . N_s(A)) with N_s the normal of the side x is on. It measures how
//   squarely A faces x, and it is NOT a bound: a patch filling the voxel's face seen off-axis
//   has FF(A) = FF_sil while its cosine is < 1 (bounds_test.cc shows a case; nusselt-verify's
//   `bounds` class counts how often C exceeds it).
// - kConservative (ours): min(U, ⌈B(v)⌉ * FF_sil) per channel, with
//       U = sum over patches A in v whose side s x lies strictly in front of
//           of B_s(A) * FF(x, A ∩ hemisphere(x, n))    (each patch's own UNOCCLUDED form factor).
//   Proof that it bounds C: for each A, A_vis ⊆ A ∩ hemisphere, and the form factor integrand
//   (cos at x / pi) is >= 0 over the hemisphere, so FF(A_vis) <= FF(A ∩ hemisphere); a patch
//   whose plane contains x, or that x sees from a side with B_s = 0, contributes 0 to C; summing
//   with B_s >= 0 gives C <= U. The eq. 7 argument gives C <= ⌈B⌉ FF_sil. So C <= min of the two.
//   Both are measured (form_factor.h: a few eps relative, absolute a few eps for grazing
//   polygons), and the gather measures C the same way; the bound is returned multiplied by
//   (1 + 2^-30) plus 2^-60 |⌈B⌉| so that the rounding of the two measurements never reverses the
//   inequality. It needs B >= 0 (physical radiosities).
//   Cost: one projection and clip per patch of the voxel (no coverage): far less than the gather.
//
// All three take B from Octree::patches() (the solution after Rebuilt / Rebound).
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "nusselt/octree/octree.h"

namespace nusselt::octree {

enum class BoundKind { kEq7, kEq8, kConservative };

// "eq7", "eq8", "conservative".
std::string_view BoundName(BoundKind kind);
// The kind for a name above (nullopt for any other string).
std::optional<BoundKind> ParseBoundKind(std::string_view name);

// FF_sil(x, v): form factor of box [lo, hi]'s silhouette seen from x above the horizon of n (1
// when x is in the closed box). Throws kNonFiniteInput / kDegenerateInput for a non-finite x or n
// or n = 0.
double SilhouetteFormFactor(const Vec3& lo, const Vec3& hi, const Vec3& x, const Vec3& n);

// The bound of the given kind for voxel v of the octree (any voxel, leaf or not: the patches of
// the leaves below it count), per channel.
Vec3 VoxelBound(const Octree& octree, int v, const Vec3& x, const Vec3& n, BoundKind kind);

struct LeafBound {
  int voxel = -1;
  Vec3 bound{0.0};    // per channel
  double size = 0.0;  // MaxChannel(bound): the sort key
};

// The bounds of every leaf voxel that has patches, in decreasing order of size (equal sizes in
// increasing voxel index), for the error-bounded pass (paper §4.3). Leaves with a zero bound are
// included (at the end).
std::vector<LeafBound> LeavesByDecreasingBound(const Octree& octree, const Vec3& x, const Vec3& n,
                                               BoundKind kind);

}  // namespace nusselt::octree
