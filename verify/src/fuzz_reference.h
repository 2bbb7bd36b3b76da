// verify/src/fuzz_reference.h — independent exact references for the irradiance fuzz campaign
// (nusselt-verify fuzz): what scene::Irradiance (exact_scene.h) and the BSP's plane split
// (hemisphere::SplitByPlane, polygon_bsp.h) are compared against.
//
// Nothing here calls the hemisphere code under test (no FormFactor, no ClipToHemisphere, no
// coverage BSP): geometry is decided and constructed exactly in CGAL rationals (CGAL::Gmpq; every
// finite double converts to one without rounding), and the transcendental measures are evaluated
// from the exact rational points in MPFR with 256 bits, then rounded once to double. The
// references are therefore exact up to that final rounding (relative error ~2^-53) except where
// stated. No CGAL or MPFR type appears in this header (target nusselt_verify_fuzzref).
//
// The three references:
//   1. ReferenceLoneEmitter: the form factor and solid angle of one convex planar polygon seen
//      from x above its tangent plane (the one-face scene of exact_scene.h), with the comparison
//      rule LoneEmitterAgrees;
//   2. ReferenceParallelRectangles: the form factor of an axis-aligned rectangle partly hidden by
//      axis-aligned rectangles parallel to it (the closed form on an exact cell decomposition);
//   3. CheckSplitAgainstCgal: a hemisphere::SplitByPlane result against CGAL's exact kernel, with
//      a rigorous a-posteriori error bound on every crossing point.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "nusselt/hemisphere/polygon_bsp.h"
#include "nusselt/robust/predicates.h"

namespace nusselt::verify {

using robust::Vec3;

// ---- 1. Lone emitter ---------------------------------------------------------------------------

struct LoneEmitterReference {
  bool edge_on = false;      // x lies in the polygon's plane (exactly): no solid angle, FF = 0
  bool front = false;        // x lies strictly on the side the counter-clockwise normal points to
  double form_factor = 0.0;  // |FF| (eq. 3) of the part above x's tangent plane, dimensionless
  double solid_angle = 0.0;  // |Omega| of the same part, steradians
};

// The polygon `polygon` (planar, convex, at least three vertices, counter-clockwise seen from its
// front: a scene face of exact_scene.h) seen from x with normal n (any length > 0). x must not lie
// on the polygon. Computed:
//   - front / edge_on from the exact sign of V . (x - polygon[0]), V = sum_i v_i x v_{i+1} the
//     exact vector area (twice the area times the counter-clockwise unit normal);
//   - the part P+ = polygon ∩ {p : n . (p - x) >= 0}, clipped exactly in rationals (vertices with
//     n . (v - x) >= 0 are kept, each edge with strictly opposite end signs contributes its exact
//     crossing point v_i + s_i / (s_i - s_j) (v_j - v_i));
//   - every edge of P+ that x sees under more than pi / 2 cut at the foot of the perpendicular
//     from x (exact), so that no two consecutive directions are nearly antipodal;
//   - Lambert's formula (form_factor.h, paper eq. 3) on P+, in MPFR 256 bits from the exact
//     rational vertices: FF = 1/(2 pi) sum_i gamma_i N^ . (d_i x d_{i+1}) / |d_i x d_{i+1}|,
//     d_i = p_i - x, gamma_i = atan2(|d_i x d_{i+1}|, d_i . d_{i+1}) (zero edges contribute 0),
//     with d_i x d_{i+1} and d_i . d_{i+1} exact rationals rounded once;
//   - the solid angle of P+ as a fan from the normalised sum c of its unit vertex directions (an
//     interior direction) by the Van Oosterom-Strackee formula, Omega(c, a, b) =
//     2 atan2(c . (a x b), |a||b| + a.b + (c.a)|b| + (c.b)|a|) for |c| = 1.
// Both are returned as magnitudes (the sign only says which way the polygon was traversed).
// Irradiance() of a one-face scene with radiosity B gives B * form_factor when front and 0
// otherwise (a face seen from behind emits nothing); its fragment (want_fragments) has this
// form_factor and solid_angle in either case; an edge-on face has no fragment.
// Throws nusselt::Error kNonFiniteInput for non-finite input, kDegenerateInput for n = 0 or fewer
// than three vertices.
LoneEmitterReference ReferenceLoneEmitter(const Vec3& x, const Vec3& n,
                                          std::span<const Vec3> polygon);

// The comparison rule for the lone-emitter campaign:
//
//   |ours - reference| <= kLoneEmitterRelative * |reference| + kLoneEmitterAbsolute.
//
// Derivation, from form_factor.h's accuracy statement: the form factor of the rounded clipped
// spherical polygon is within (10 + 30 kappa) eps S / (2 pi) of the exact one on the same
// directions; for polygons facing x that is a few eps / cos(theta) RELATIVE (measured <= 8e-15
// down to 1 degree above the horizon), and the pipeline adds one rounding per direction
// (v - x rounded in ConvexPolygon::Directions, implicit horizon points accurately rounded), a
// relative perturbation of eps * distance / size of the polygon's shape. kLoneEmitterRelative =
// 1e-12 leaves a factor >= 100 over the measured relative errors for polygons of angular size
// >= ~1e-3 rad. For large and nearly hemispherical polygons, and for polygons hugging the horizon
// (edge-on, standing on or straddling the tangent plane, where Lambert's sum itself cancels: FF
// ~ h^2 with O(1) edge terms), only the ABSOLUTE bound of a few eps holds (measured <= 4.5e-16
// large, <= 6.3e-17 horizon); kLoneEmitterAbsolute = 32 eps = 2^-48 ~ 3.6e-15 is about 8 times
// the largest measured absolute error, and the relative term covers everything above FF ~ 4e-3.
// Not covered: tiny polygons (angular size < ~1e-4) at generic (non-dyadic) positions, where
// rounding v - x alone can exceed 1e-12 relative; generate those with x at a dyadic grid point
// shared with the vertices, or compare them with a looser relative tolerance.
inline constexpr double kLoneEmitterRelative = 1e-12;
inline constexpr double kLoneEmitterAbsolute = 0x1p-48;

// True when `ours` agrees with `reference` by the rule above (both must be finite). On
// disagreement, *why (if not null) gets both values, the difference and the tolerance.
bool LoneEmitterAgrees(double ours, double reference, std::string* why);

// ---- 2. Parallel rectangles --------------------------------------------------------------------

// The form factor from x with normal n of the part of faces[emitter] that the other faces do not
// hide, for axis-aligned rectangles parallel to x's tangent plane.
//
// Preconditions, checked (nullopt and *why_not, if not null, says which failed):
//   - x, n and every vertex finite; n = s * e_k for a coordinate axis k and a factor s != 0
//     (exactly one non-zero component): "up" is the direction of n;
//   - every face is an axis-aligned rectangle perpendicular to axis k: four vertices with the
//     same k-coordinate, consecutive vertices differing in exactly one of the other two
//     coordinates, all of {u0, u1} x {v0, v1} with u0 < u1, v0 < v1 present (either orientation);
//   - emitter < faces.size() and the emitter's plane lies strictly above x (on n's side);
//   - no other face lies in the emitter's plane overlapping it in positive area (coplanar
//     overlapping faces have no defined visibility order).
// Other faces whose plane lies strictly between x's plane and the emitter's are the occluders;
// faces in x's plane, below it or above the emitter (decided exactly) cannot hide any part of the
// emitter and are ignored, as are faces in the emitter's plane that do not overlap it.
// The orientation of the faces is ignored: the value is the form factor of the visible part of
// the emitter. Irradiance() reports it as B * value only when the emitter's counter-clockwise
// side faces x (its front normal is -n); otherwise the emitter emits nothing.
//
// Evaluation: every occluder at height zo above x (the emitter at ze) is projected centrally from
// x onto the emitter's plane, exactly (coordinates relative to x's foot point scaled by ze / zo,
// rational); the emitter rectangle minus the union of the projections is decomposed into the
// cells of the grid of all their distinct (sorted, exact) coordinates; a cell is visible when its
// centre lies in no projected occluder (the grid contains every occluder's boundary, so a cell is
// either inside one or outside all); visible cells are merged into runs along each row, and each
// run [x0, x1] x [y0, y1] contributes the signed corner sum F(x1, y1) - F(x0, y1) - F(x1, y0) +
// F(x0, y0) of the closed form of form_factor.h (a differential element parallel to a rectangle
// with one corner above it), odd in a and in b:
//   F(a, b) = 1/(2 pi) [A/sqrt(1+A^2) atan(B/sqrt(1+A^2)) + B/sqrt(1+B^2) atan(A/sqrt(1+B^2))],
//   A = a / ze, B = b / ze,
// in MPFR 256 bits from the exact rationals, summed in MPFR and rounded once.
std::optional<double> ReferenceParallelRectangles(const Vec3& x, const Vec3& n,
                                                  std::span<const std::vector<Vec3>> faces,
                                                  std::size_t emitter, std::string* why_not);

// ---- 3. Plane split ----------------------------------------------------------------------------

struct SplitCheck {
  bool agrees = false;
  std::string detail;                   // empty when agrees; else the first failure, with inputs
  double worst_error_over_bound = 0.0;  // max over crossing points and coordinates, see below
};

// Checks `ours` = hemisphere::SplitByPlane(polygon, p0, p1, p2) with CGAL's exact kernel
// (Exact_predicates_exact_constructions_kernel, rationals):
//   sides: ours.sides[i] == CGAL::orientation(p0, p1, p2, polygon[i]) for every i;
//   lists: ours.front is, up to a cyclic rotation, the sequence over i = 0 .. m-1 of polygon[i]
//          when its side >= 0 (bit-identical), followed, when the sides of i and i+1 are strictly
//          opposite, by one crossing point; ours.back likewise with side <= 0;
//          ours.crossings = the number of such edges;
//   crossing points: each within the bound below of the EXACT intersection P* of its edge with
//          the exact plane through p0, p1, p2, coordinate by coordinate;
//   area:  |VA(front) + VA(back) - VA(polygon) - R| <= T (see fuzz_reference.cc), VA the exact
//          vector area 1/2 sum v_i x v_{i+1}, R the exact residual of the exact split (the vector
//          area of the polygon its chords close; 0 with at most two points on the plane, i.e.
//          vertices with side 0 plus crossings, and for an exactly planar polygon), T the
//          effect of the bounded crossing errors (rigorous, not first order: each error enters
//          the vector area linearly).
//
// Crossing bound (derived in fuzz_reference.cc from the evaluation order of SplitByPlane), per
// coordinate k, for the edge a -> b, d = b - a, eps = 2^-53:
//   |q_k - P*_k| <= dt |d_k| + 2.01 eps |d_k| + eps |q_k| + 2^-1074,
//   dt = min(max(t*, 1 - t*), tau + 2.01 eps (t* + tau)),
//   tau = (|A| DB + |B| DA) / (|A - B| (|A - B| - DA - DB))   (infinite unless |A - B| > DA + DB),
//   DA = sum_k eta_k |ea_k| + 4.01 eps sum_k (|N_k| + eta_k) |ea_k| + 4 * 2^-1074,
//   eta_k = 2 eps |N_k| + 2^-100 M_k (CircleNormal's accuracy, constructions.h), M_k = the sum of
//           the absolute values of the two products in N_k (8 eps M_k outside CircleNormal's
//           range [2^-120, 2^120]),
// with N = (p1 - p0) x (p2 - p0), ea = a - p0, A = N . ea, B = N . (b - p0), t* = A / (A - B), all
// exact (DB likewise with b). worst_error_over_bound is the largest |q_k - P*_k| / bound_k (< 1
// when the bound holds; the bound is evaluated in double and inflated by 2^-20 relative).
SplitCheck CheckSplitAgainstCgal(std::span<const Vec3> polygon, const Vec3& p0, const Vec3& p1,
                                 const Vec3& p2, const hemisphere::PlaneSplit& ours);

// Frees MPFR's caches of the calling thread (constants such as pi, used by the references above).
// Worker threads call it before they end, or LeakSanitizer reports the caches.
void ReleaseReferenceCaches();

}  // namespace nusselt::verify
