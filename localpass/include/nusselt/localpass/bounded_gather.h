// nusselt/localpass/bounded_gather.h — the error-bounded local pass of paper §4.3 (fig. 6) over
// the octree: voxels in order of decreasing view-dependent bound, every voxel that may hide the
// next one projected first, and a stop rule that decides when what is left is small enough.
//
// ## The pass (for a point x with normal n)
//
// 1. The leaves with patches are sorted by decreasing bound ⌈B(x, v)⌉ of the chosen kind
//    (octree/bounds.h: eq7, eq8 or conservative; LeavesByDecreasingBound). R, the remaining set,
//    starts as all of them.
// 2. While the stop rule does not hold, the next leaf v of R in that order is processed:
//    - if its silhouette lies in the covered region (Gatherer::SilhouetteCovered) it is dropped
//      from R without projecting its patches (the paper's "depth(v̄) < depth(polygons)" test);
//    - else SolveVisibility(v) projects, in the octree's front-to-back order from x, every
//      unprojected leaf w before v in that order whose box meets the convex hull of x and v's box
//      (and that is not itself behind the covered region), each preceded by its own
//      SolveVisibility; then v's patches are projected (Gatherer::ProjectLeaf). Every leaf
//      projected leaves R, and none is projected twice.
// 3. H is reported by the stop rule (below).
// The pass also ends, exactly, when the hemisphere is topologically covered (nothing more can be
// seen) or R is empty (everything projected): then H = H_proj, the exact value.
//
// ## Why every projected contribution is exact
//
// Claim: when a leaf u is projected, every leaf w that can hide part of u from x was projected
// before it. A point of w hiding a point q of u lies on the segment from x to q, which lies in
// hull(x, box(u)), so w meets that hull; and the octree's front-to-back order (Octree::FrontToBack)
// puts w before u. SolveVisibility(u) projects every such w. Inside a leaf the patches come in
// its BSP's front-to-back order. So the covered region, when u is projected, is exactly the part
// of the hemisphere hidden by nearer surfaces, and u's measured contribution (the visible parts
// of its patches) is its true occluded contribution C(x, u) of octree/bounds.h. A leaf skipped as
// behind the covered region has C = 0 for the same reason. Hence, with H_exact the exact
// irradiance (the exact pass over the same octree),
//     H_exact = H_proj + sum over v in R of C(x, v),     H_proj = sum of what was projected.
// The box test is a separating-axis test of the hull (x and the 8 corners) against the box on the
// 3 coordinate axes and the 24 axes e_k x (corner - x); it declares "separate" only with a margin
// of 2^-40 of the coordinates' magnitude, so rounding can only add leaves (more work, never a
// wrong order).
//
// ## Stop rules (per RGB channel; "for every channel")
//
// `guaranteed` (ours). Per channel, order the remaining leaves R by decreasing ⌈B(v)⌉ (eq. 5,
// the largest radiosity below v) as v_1, v_2, ...; let
//     U = min over j = 0..|R| of ( sum_{i <= j} ⌈B(x, v_i)⌉ + ⌈B(v_{j+1})⌉ * (1 - Covered) ),
// with ⌈B(v_{|R|+1})⌉ = 0 and Covered the form factor of the covered region (the sum of the
// visible fragments' form factors), 1 - Covered widened by 2^-30 and U by 2^-30 relative for
// rounding. (j = 0 is "the brightest remaining radiosity times the uncovered form factor", j = |R|
// the sum of all remaining bounds.) H_exact lies in [H_proj, H_proj + U] (below). The pass
// reports, of that interval, the point with the smallest worst-case RELATIVE error,
//     H = 2 H_proj (H_proj + U) / (2 H_proj + U)      (H_proj when U = 0),
// whose relative error to any value of the interval is at most U / (2 H_proj + U); it stops when
// that is <= Tolerance, i.e. when U (1 - Tolerance) <= 2 Tolerance H_proj. (The midpoint
// H_proj + U / 2 has relative error up to U / (2 H_proj); it would need U <= 2 Tolerance H_proj,
// a stricter rule for the same guarantee: 0.4 H_proj instead of 0.5 H_proj at Tolerance 0.2.)
// Theorem: with the conservative bound, |H - H_exact| <= Tolerance * H_exact.
// Proof. Every C(x, v) >= 0 (B >= 0, form factors >= 0). Fix j and split R into S = {v_1..v_j}
// and the rest. (a) C(x, v) <= ⌈B(x, v)⌉ (bounds.h: conservative is a proven bound), so
// sum_S C <= sum_S ⌈B(x, v)⌉. (b) The visible parts of the leaves of R \ S lie in the uncovered
// region (the covered region is hidden by nearer surfaces, above) and are disjoint, and each
// radiates at most ⌈B(v)⌉ <= ⌈B(v_{j+1})⌉, so sum_{R \ S} C <= ⌈B(v_{j+1})⌉ (1 - Covered).
// Hence P = H_proj <= H_exact <= P + U. With M = 2 P (P + U) / (2 P + U): M - P = P U / (2 P + U)
// and P + U - M = U (P + U) / (2 P + U). If H_exact <= M, |M - H_exact| <= M - P <= U / (2 P + U)
// * P <= U / (2 P + U) * H_exact; else |M - H_exact| <= H_exact - M = H_exact (1 - M / H_exact)
// <= H_exact (1 - M / (P + U)) = U / (2 P + U) * H_exact. And U / (2 P + U) <= Tolerance is the
// stop condition. (When the pass ends on full coverage or with R empty, U = 0 and H = H_exact.) ∎
// With eq7 (also a bound) the theorem holds too; with eq8 (not a bound, bounds.h) only the j = 0
// term is an upper bound, and the theorem does not hold. All statements are up to the rounding
// of the measured form factors (hemisphere/form_factor.h: a few ulps relative), which the exact
// pass shares.
//
// `paper`: eq. (10) as printed, B_Octree * (1 - Covered) < Tolerance * H_proj, with
// B_Octree = sum over v in R of ⌈B(x, v)⌉ (eq. 9 less the bounds of the leaves processed; the
// paper decreases it in the main loop, we also when SolveVisibility projects a leaf, as its text
// "after a voxel v has been processed" says). Covered is as above. The paper's final step,
// "H(x) += approximation of portion of B_Octree arriving at x", is not specified; we add
// B_Octree * (1 - Covered) / 2, the midpoint of [0, B_Octree * (1 - Covered)], the largest
// remainder the rule itself admits. This rule guarantees nothing: B_Octree * (1 - Covered)
// is not a bound on what is left (docs/ARCHITECTURE.md: one remaining leaf whose silhouette
// is the uncovered region contributes up to ⌈B(v)⌉ (1 - Covered), while the rule counts
// ⌈B(v)⌉ FF(v) (1 - Covered)).
//
// With Tolerance = 0 both rules run until R is empty or the hemisphere is covered: the result
// is the exact pass's up to the order of summation (bounded_gather_test.cc checks 1e-12).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "nusselt/localpass/render.h"
#include "nusselt/octree/bounds.h"
#include "nusselt/octree/octree.h"

namespace nusselt::localpass {

enum class StopRule { kPaper, kGuaranteed };
std::string_view StopRuleName(StopRule rule);                  // "paper", "guaranteed"
std::optional<StopRule> ParseStopRule(std::string_view name);  // nullopt for other names

struct BoundedOptions {
  double tolerance = 0.2;  // finite, >= 0
  octree::BoundKind bound = octree::BoundKind::kConservative;
  StopRule stop = StopRule::kGuaranteed;
};

struct BoundedResult {
  Vec3 H{0.0};          // what the stop rule reports (see the file comment)
  Vec3 H_proj{0.0};     // sum of the projected leaves' contributions (a lower bound of H_exact)
  Vec3 remaining{0.0};  // U (guaranteed) or B_Octree (1 - Covered) (paper) at the stop
  double covered = 0.0;
  std::size_t patches_projected = 0;
  std::size_t voxels_projected = 0;
  std::size_t voxels_covered = 0;  // leaves dropped as behind the covered region
  bool fully_covered = false;      // ended on topological full coverage
  bool exhausted = false;          // ended with R empty
  // Sizes (MaxChannel) of: all leaves' bounds, the projected leaves' bounds, what the projected
  // leaves contributed; leaves whose contribution exceeded their bound in some channel.
  double bound_total = 0.0, bound_projected = 0.0, contributed = 0.0;
  std::size_t bound_violations = 0;
};

// Throws nusselt::Error kBadOption for a tolerance that is negative or not finite; what
// octree::Gatherer throws for x, n.
// exclude_face: a scene face whose patches the pass leaves out (Gather::Irradiance), or -1.
BoundedResult BoundedIrradiance(const octree::Octree& octree, const Vec3& x, const Vec3& n,
                                const BoundedOptions& options, int exclude_face = -1);

// The error-bounded pass as a Gather for Render (name "bounded").
class BoundedGather final : public Gather {
 public:
  BoundedGather(std::shared_ptr<const octree::Octree> octree, const BoundedOptions& options);
  GatherResult Irradiance(const Vec3& x, const Vec3& n, int face) const override;
  std::string name() const override { return "bounded"; }

 private:
  std::shared_ptr<const octree::Octree> octree_;
  BoundedOptions options_;
};

// The exact pass over the octree (paper fig. 4, octree::Gather) as a Gather (name "exact").
class OctreeGather final : public Gather {
 public:
  explicit OctreeGather(std::shared_ptr<const octree::Octree> octree)
      : octree_(std::move(octree)) {}
  GatherResult Irradiance(const Vec3& x, const Vec3& n, int face) const override;
  std::string name() const override { return "exact"; }

 private:
  std::shared_ptr<const octree::Octree> octree_;
};

}  // namespace nusselt::localpass
