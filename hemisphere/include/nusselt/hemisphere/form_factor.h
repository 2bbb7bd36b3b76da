// nusselt/hemisphere/form_factor.h — form factor (paper eq. 3) and solid angle of a spherical
// polygon seen from a point x with normal N, accurate for tiny, far, edge-on and nearly
// hemispherical polygons; closed forms for rectangles, used as references.
//
// These are measurements, never decisions: the clipper passes the constructed (rounded)
// directions of its explicit and implicit vertices, and nothing here feeds back into topology.
//
// ## The polygon
//
// A spherical polygon is the ordered list of its vertex directions d_0 .. d_{m-1} seen from x
// (x itself is not passed: d_i = v_i - x for a scene vertex v_i). Directions need not be unit
// length; only their directions matter (scaling one d_i by a positive factor changes nothing).
// Edge i is the great-circle arc from d_i to d_{i+1} (indices mod m) shorter than pi.
//
// Orientation: counter-clockwise seen from OUTSIDE the sphere (the interior lies to the left when
// walking along the edges on the sphere's surface, as in S2), i.e. clockwise seen from x. The
// interior is on the positive side of every edge circle of a convex polygon: det(d_i, d_{i+1}, d)
// > 0 for d inside. Note: a scene polygon whose vertices are counter-clockwise seen from its front
// side, seen from a point x in front of it, arrives here clockwise; pass it reversed.
//
// Preconditions (not checked; they are the clipper's job, decided exactly there):
//   - the polygon is simple (or a union of simple pieces traced as one chain, e.g. with zero-width
//     bridges; Lambert's formula is additive, so overlaps count with their winding number);
//   - it lies in the closed hemisphere N . d >= 0; vertices may lie exactly on the horizon;
//   - every edge is shorter than pi (two consecutive directions are never antipodal).
// Checked: every coordinate is finite (else nusselt::Error kNonFiniteInput), no direction and not
// N is the zero vector (else kDegenerateInput). Fewer than 3 vertices: the polygon has no area and
// both measures are 0. N need not be unit length: it is normalised.
//
// Sign: both measures are signed. The counter-clockwise polygon gives its positive measure, the
// same vertices in reverse order give the negative (useful for holes). Formally each is the
// integral over the sphere of the polygon's winding number times the integrand, the winding number
// being 0 at -N; for a simple counter-clockwise polygon that is the integral over its interior.
//
// ## Form factor (paper eq. 3, Lambert's formula; [Baum et al. 89])
//
//   FF = 1/(2 pi) * sum_i gamma_i * N . (d_i x d_{i+1}) / |d_i x d_{i+1}|,
//   gamma_i = angle between d_i and d_{i+1},
//
// the fraction of the energy leaving a differential area at x with normal N (a cosine-weighted
// solid angle / pi, dimensionless) that reaches the polygon: 0 <= FF <= 1 for a simple
// counter-clockwise polygon in the hemisphere, 1 for the whole hemisphere. Irradiance from a fully
// visible polygon of constant radiosity B is B * FF (eq. 3), and H(x) = sum B * FF (eq. 4).
//
// Beyond the preconditions the form factor needs only edges shorter than pi: for a polygon that
// reaches below the horizon it is 1/pi times the integral of N . w dw over the polygon, negative
// below the horizon (so the faces of a closed box seen from inside sum to 0 for any N). The solid
// angle needs the hemisphere.
//
// Evaluation. The edge sum cancels catastrophically for small polygons (each term is of the
// order of the polygon's angular size, their sum of its square), and normalising directions
// first loses the differences that carry the answer. With unit directions a_i and the unit edge
// normals n_i, gamma_i n_i = a_i x a_{i+1} + (gamma_i - sin gamma_i) n_i, so
//
//   2 pi FF = N . sum_{k=1}^{m-2} (u_k x u_{k+1}) + sum_i (gamma_i - sin gamma_i) N . n_i,
//   u_k = a_k - a_0   (the chord polygon's vector area, as a fan from a_0),
//
// where every difference and sum of unit vectors comes from the input difference and sum, never
// from rounded unit vectors (the longer direction is the divisor):
//   a_j -+ a_i = ((d_j -+ d_i) -+ a_i t) / |d_j|,  t = |d_j| - |d_i|
//              = (d_j - d_i) . (d_i + d_j) / (|d_i| + |d_j|).
// Each fan triangle's cross product uses its two shortest sides (u_k x u_{k+1} = u_k x e_k =
// u_{k+1} x e_k, e_k = a_{k+1} - a_k). Per edge, with e = a_{i+1} - a_i and s = a_{i+1} + a_i:
// a_i x a_{i+1} = (s x e) / 2 (two accurate orthogonal factors), gamma_i = 2 atan2(|e|, |s|)
// (accurate for every angle, near pi included; never acos of a dot product), and
// gamma - sin gamma by its Taylor series below 1. A zero edge (repeated vertex) contributes
// exactly 0: no 0/0. Sums are compensated (Neumaier). All directions are first scaled by one
// common power of two (exact), so any finite input works without overflow.
//
// Accuracy (first-order derivation in form_factor.cc; checked by form_factor_test.cc against a
// 256-bit MPFR evaluation of Lambert's formula on the same doubles, over some 17,000 random
// polygons of the classes named below):
//
//   |FF~ - FF| <= (10 + 30 kappa) * eps * S / (2 pi),   eps = 2^-53,
//   S = sum_k |p_k| |q_k| + sum_i (gamma_i - sin gamma_i),
//
// where p_k, q_k are the two shortest sides of fan triangle (a_0, a_k, a_{k+1}), and
// kappa >= 1 is the radial stretch of the differences used: the largest ratio
// |d_j - d_i| / (max(|d_i|, |d_j|) |a_j - a_i|) (1 when all |d_i| are equal; about 1/cos of the
// tilt between a small planar polygon's plane and the view direction). Measured: the error
// never exceeded 5 kappa eps S / (2 pi). Consequences:
//   - small polygons facing x: S ~ sqrt(2) 2 pi FF / cos(theta), theta the polygon's angle from
//     N, so the RELATIVE error is a few eps / cos(theta) whatever the size or distance.
//     Measured: 7.8e-16 for 1e-8 polygons at distance 1e3 (FF ~ 1e-23), 8e-15 for tiny
//     polygons down to 1 degree above the horizon, 1.8e-15 for generic polygons, 6.4e-16 against
//     the parallel-rectangle closed form over ratios 1e-6 .. 1e6;
//   - large and nearly hemispherical polygons: absolute error of a few eps (measured <= 4.5e-16);
//     the hemisphere itself gives 1, a closed box seen from its floor sums to 1, to 4.5e-16;
//   - edge-on polygons (plane through or near x): FF is tiny compared with S and only the
//     absolute bound holds (measured <= 2.5e-18 absolute).
//
// ## Polygons near the horizon
//
// Lambert's edge sum itself cancels for a polygon within h of the horizon: for a perpendicular
// rectangle of height h (relative to its distance) standing on the horizon, FF ~ h^2 while the
// two long edges' terms are O(1), a relative error of eps / h^2. When every vertex lies below
// elevation asin(1/4), the form factor is also evaluated as a sum of curtains (form_factor.cc,
// CurtainSum): 2 pi FF = sum_i T_i + 2 pi w, T_i = -int_{edge i} sin^2(elevation) d(azimuth)
// (the region between the edge and the horizon; w the winding about N), each T_i being O(h^2)
// for an edge within h of the horizon. Each T_i comes from a closed form in the edge circle's
// inclination t (delta = 1 - cos t from sin t, accurate) and the azimuths from its node, or,
// where that closed form cancels (an edge near its node), from 16-point Gauss-Legendre on the
// positive integrand; the elevations N . d_i are accurate dot products (FMA-split). Of the two
// identities the one with the smaller error scale is returned (a measurement choice, no
// decision). Measured against MPFR (256 bits, same doubles): <= 2.2e-13 relative for quads and
// triangles with vertex elevations in [0, h], h = 1e-3 .. 1e-12, up to a radian wide, N along an
// axis or random; <= 5.3e-14 for perpendicular strips of height 1e-12 .. 0.1. Not covered by
// that figure: polygons much thinner than their height above the horizon (their upper and lower
// curtains cancel, relative error ~ eps h / thickness) and edges of nearly vertical circles
// spanning far more azimuth than cos t (the quadrature stops at 512 panels).
// Results below ~1e-290 lose relative accuracy to underflow.
//
// ## Solid angle (steradians)
//
// Sum of signed triangle solid angles by the Van Oosterom-Strackee formula
//   Omega(a, b, c) = 2 atan2(det(a, b, c), 1 + a.b + a.c + b.c)   (unit a, b, c),
// with the same accurate differences. The fan's apex is a_0 when every vertex lies within a
// chord of 1 (60 degrees) of a_0: then det(a_0, a_k, a_{k+1}) = a_0 . (u_k x u_{k+1}) and the
// denominator 4 - (|u_k|^2 + |u_{k+1}|^2 + |e_k|^2) / 2 >= 1, which keeps tiny polygons
// relatively accurate. Otherwise the apex is N: no vertex in the hemisphere is antipodal to N
// (whereas a vertex fan of a polygon with horizon vertices can have antipodal diagonals), and the
// denominator N . s + |s|^2 / 2 is a sum of non-negative terms. The choice only selects between
// two exact formulas for the same value; it decides nothing.
// Accuracy: |Omega~ - Omega| <= (10 + 30 kappa) * eps * S_Omega, S_Omega = sum_k |p_k| |q_k| with
// the vertex apex, sum_i |a_{i+1} - a_i| (about the perimeter) with the apex N. Measured relative
// error: <= 1.7e-15 on generic, tiny far, nearly hemispherical and clipped polygons, 7.7e-16
// against the rectangle closed form; the hemisphere gives 2 pi to within 1e-15 relative.

#pragma once

#include <span>

#include "nusselt/robust/predicates.h"

namespace nusselt::hemisphere {

using robust::Vec3;

// Both measures of one polygon from one pass over its vertices (what a visible fragment records).
struct PolygonMeasure {
  double form_factor = 0.0;  // dimensionless; in [-1, 1] under the preconditions
  double solid_angle = 0.0;  // steradians; in [-2 pi, 2 pi] under the preconditions
};

// Form factor from a differential area at x with normal n to the spherical polygon with vertex
// directions d (see the file comment for conventions, preconditions and accuracy).
double FormFactor(std::span<const Vec3> d, const Vec3& n);

// Signed solid angle of the same polygon, in steradians. n is the normal of the hemisphere the
// polygon lies in; it fixes which of the two regions bounded by the polygon is meant (see Sign).
double SolidAngle(std::span<const Vec3> d, const Vec3& n);

// Both of the above at once, sharing the work.
PolygonMeasure Measure(std::span<const Vec3> d, const Vec3& n);

// ## Closed forms (references for tests and verification)
//
// Both follow from Lambert's formula and match the tables of configuration factors for a planar
// differential element and a finite rectangle (J. R. Howell, "A Catalog of Radiation Heat
// Transfer Configuration Factors"; Siegel & Howell, "Thermal Radiation Heat Transfer"). They are
// written without cancellation and evaluated on inputs scaled by a common power of two, so they
// hold for every finite positive size and are accurate to a few eps relative (measured < 1e-15
// against MPFR). Arguments: a, b >= 0 and c > 0, finite (else nusselt::Error kPrecondition or
// kNonFiniteInput); a zero side gives 0.

// Element at the origin with normal +z; rectangle [0, a] x [0, b] in the plane z = c (parallel
// to the element, one corner straight above it). With A = a / c, B = b / c:
//   F = 1/(2 pi) [ A/sqrt(1+A^2) atan(B/sqrt(1+A^2)) + B/sqrt(1+B^2) atan(A/sqrt(1+B^2)) ].
double ParallelRectangleFormFactor(double a, double b, double c);

// Element at the origin with normal +z; rectangle in the plane y = c (perpendicular to the
// element's plane), spanning x in [0, b] and z in [0, a]: one side of length b lies on the
// element's horizon with a corner at (0, c, 0), the height a runs along the normal. With
// X = a / b, Y = c / b:
//   F = 1/(2 pi) [ atan(1/Y) - Y/sqrt(X^2+Y^2) atan(1/sqrt(X^2+Y^2)) ],
// evaluated as, with R = sqrt(a^2 + c^2), R - c = a^2 / (R + c) (both terms positive):
//   F = 1/(2 pi) [ atan2(b (R - c), c R + b^2) + (R - c)/R atan2(b, R) ].
double PerpendicularRectangleFormFactor(double a, double b, double c);

}  // namespace nusselt::hemisphere
