// robust/src/triage_inline.h — internal: the triage stages, inline so that the public
// predicates evaluate them without a call. See triage.cc for the notation (u = 2^-53, eta).
#pragma once

#include <cmath>
#include <optional>

#include "stages.h"

#if defined(__FAST_MATH__)
#error "nusselt/robust must not be compiled with -ffast-math: it breaks every error bound"
#endif

namespace nusselt::robust::internal::triage {

inline constexpr double kU = 0x1p-53;

// ---- Orient: det(d, e, f) with d = fl(a - x), e = fl(b - x), f = fl(c - x) ----
//
// Evaluated as det = (t1 + t2) + t3, t1 = d.x * (e.y f.z - e.z f.y), t2, t3 cyclically.
// Let P = sum over the six elementary products |d_i e_j f_k| (exact, of the rounded d, e, f).
// (a) Rounding the differences: each elementary product of the true differences D, E, F equals
//     d_i e_j f_k / ((1 + d1)(1 + d2)(1 + d3)), so |det(D,E,F) - det(d,e,f)| <= (3u + 7u^2) P.
// (b) Evaluating det(d,e,f): every elementary product passes through at most 5 roundings
//     (product, difference, product, two sums), so the error is <= ((1+u)^5 - 1) P
//     <= (5u + 11u^2) P.
// (c) P itself is computed as Pc = (|d.x| (|p1| + |p2|) + ...) with at most 5 roundings per
//     term, so P <= Pc (1 + 5u + 16u^2).
// Together |exact - det| <= (8u + 18u^2)(1 + 5u + 16u^2) Pc <= (8u + 59u^2) Pc; two more
// roundings while forming the bound (one product, one sum) ask for (8 + 80u) u.
// (d) Underflow: the products p may carry eta each, multiplied by |d_i| later, and each t may
//     carry eta: at most (|d.x| + |d.y| + |d.z|) 2^-1074 (1 + 5u) + 3 * 2^-1075 in total. The
//     bound adds (|d.x| + |d.y| + |d.z|) 2^-960 + 2^-1020, far more than that (the slack also
//     absorbs the eta lost in Pc); the exponents are chosen so that this term is a normal number
//     unless all differences are below 2^-60: subnormal operands cost ~100 cycles on x86, and the
//     larger term only makes values below ~1e-289 uncertain, which then go to the exact stage.
// Valid for all finite inputs as long as nothing overflows; on overflow or non-finite input Pc
// is +inf or NaN (every input coordinate enters Pc through a product), so the triage is never
// certain. Constant 8 + 80u = 8 + 5 * 2^-49 is exactly representable.
inline constexpr double kOrientErr = (8.0 + 80.0 * kU) * kU;

inline TriageValue Orient(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const double dx = a.x - x.x, dy = a.y - x.y, dz = a.z - x.z;
  const double ex = b.x - x.x, ey = b.y - x.y, ez = b.z - x.z;
  const double fx = c.x - x.x, fy = c.y - x.y, fz = c.z - x.z;
  const double p1 = ey * fz, p2 = ez * fy;
  const double p3 = ez * fx, p4 = ex * fz;
  const double p5 = ex * fy, p6 = ey * fx;
  const double det = (dx * (p1 - p2) + dy * (p3 - p4)) + dz * (p5 - p6);
  const double adx = std::fabs(dx), ady = std::fabs(dy), adz = std::fabs(dz);
  const double perm =
      (adx * (std::fabs(p1) + std::fabs(p2)) + ady * (std::fabs(p3) + std::fabs(p4))) +
      adz * (std::fabs(p5) + std::fabs(p6));
  const double tiny = ((adx + ady) + adz) * 0x1p-960 + 0x1p-1020;
  return {det, kOrientErr * perm + tiny};
}

// ---- PlaneSide: n . d with d = fl(v - x), evaluated as (n.x d.x + n.y d.y) + n.z d.z ----
//
// P = sum |n_i d_i|. Rounding d: (u + u^2) P. Evaluation: at most 3 roundings per term,
// ((1+u)^3 - 1) P <= (3u + 4u^2) P. Pc has at most 3 roundings per term: P <= Pc (1 + 3u + 7u^2).
// Total (4u + 5u^2)(1 + 3u + 7u^2) Pc <= (4u + 18u^2) Pc; with two roundings forming the bound,
// (4 + 32u) u. Underflow: three products with eta each, 3 * 2^-1075 (and the eta lost in Pc) are
// covered by 2^-1020 (normal, see (d) above). Non-finite input makes Pc +inf or NaN. 4 + 32u = 4 +
// 2^-48 is exact.
inline constexpr double kPlaneSideErr = (4.0 + 32.0 * kU) * kU;

inline TriageValue PlaneSide(const Vec3& x, const Vec3& n, const Vec3& v) {
  const double dx = v.x - x.x, dy = v.y - x.y, dz = v.z - x.z;
  const double tx = n.x * dx, ty = n.y * dy, tz = n.z * dz;
  const double s = (tx + ty) + tz;
  const double perm = (std::fabs(tx) + std::fabs(ty)) + std::fabs(tz);
  return {s, kPlaneSideErr * perm + 0x1p-1020};
}

inline std::optional<Sign> Certain(const TriageValue& t) {
  // Comparisons with NaN are false, so a NaN bound or value is never certain.
  if (t.value > t.bound) return Sign::Positive;
  if (-t.value > t.bound) return Sign::Negative;
  return std::nullopt;
}

// ---- ImplicitSide ----
//
// A side value L(v) = n_c . (v - x) of a circle c, for v - x already rounded into d: for an edge
// circle the normal is the rounded cross product n = e x f of the rounded differences of its
// endpoints (e, f), for a plane it is the plane's normal; L is evaluated as
// (d.x n.x + d.y n.y) + d.z n.z and its permanent as (|d.x| m.x + |d.y| m.y) + |d.z| m.z, where
// m holds |e_y f_z| + |e_z f_y| (etc.) for an edge and |n| for a plane.
struct CircleTerms {
  double nx, ny, nz, mx, my, mz;
};

inline CircleTerms Terms(const Vec3& x, const GreatCircle& c) {
  if (c.is_plane()) {
    const Vec3& n = c.n();
    return {n.x, n.y, n.z, std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)};
  }
  const double ex = c.a().x - x.x, ey = c.a().y - x.y, ez = c.a().z - x.z;
  const double fx = c.b().x - x.x, fy = c.b().y - x.y, fz = c.b().z - x.z;
  const double p1 = ey * fz, p2 = ez * fy;
  const double p3 = ez * fx, p4 = ex * fz;
  const double p5 = ex * fy, p6 = ey * fx;
  return {p1 - p2,
          p3 - p4,
          p5 - p6,
          std::fabs(p1) + std::fabs(p2),
          std::fabs(p3) + std::fabs(p4),
          std::fabs(p5) + std::fabs(p6)};
}

// D = L2(A) L3(B) - L2(B) L3(A), evaluated as fl(fl(l2a l3b) - fl(l2b l3a)).
//
// Every monomial of D is a product of six differences (A_i, e_j, f_k, B_i', e'_j', f'_k'), each
// rounded once, and passes through at most 5 operations inside each of its two side values
// (product, difference, product, two sums), the product of the two side values and the final
// difference: 6 + 5 + 5 + 1 + 1 = 18 roundings, so |D - fl(D)| <= gamma_18 P with P the sum of
// the absolute values of the monomials in the exact differences (forward error analysis of a
// fixed evaluation, e.g. Higham, "Accuracy and Stability of Numerical Algorithms", 3.1).
// P <= Pc (1 - u)^-16 for the Pc computed below from the rounded differences (six factor
// roundings, at most ten roundings in forming Pc), so gamma_18 (1 - u)^-16 <= 18u + 620u^2;
// with two roundings forming the bound, (18 + 1024u) u. 18 + 1024u = 18 + 2^-43 is exact.
// Underflow: each side value carries at most the eta terms bounded for Orient (d), below
// tA = |A|_1 2^-960 + 2^-1020 (tB likewise); multiplied by the other side value (at most its
// permanent, below pB3 = |B|_1 M3 and so on, see below) and added to the eta of the two final
// products, they are covered by 2 (tA ((pB3 + pB2) + tB) + tB (pA2 + pA3)) + 2^-1020 (tA tB folded
// into the first product: the factor 2 covers the roundings of this term). A product in this term
// that underflows is below 2^-1074, inside the constant. The term is written so that for inputs
// of ordinary size no product in it underflows: tA tB alone (about 2^-1918 for unit inputs) would,
// and an underflowing product takes a slow microcode path on some cores (on the AMD EPYC 7002
// series it more than doubled the time of the whole triage).
inline constexpr double kImplicitSideErr = (18.0 + 1024.0 * kU) * kU;

// Puts an edge circle first: det(n1, n2, n3) = sign * det(e, o2, o3) with e an edge circle.
// Returns false when all three circles are planes.
inline bool EdgeFirst(const GreatCircle& c1, const GreatCircle& c2, const GreatCircle& c3,
                      const GreatCircle*& e, const GreatCircle*& o2, const GreatCircle*& o3,
                      int& sign) {
  if (!c1.is_plane()) {
    e = &c1, o2 = &c2, o3 = &c3, sign = 1;
  } else if (!c2.is_plane()) {
    e = &c2, o2 = &c1, o3 = &c3, sign = -1;  // det(n2, n1, n3) = -det(n1, n2, n3)
  } else if (!c3.is_plane()) {
    e = &c3, o2 = &c1, o3 = &c2, sign = 1;  // det(n3, n1, n2) = det(n1, n2, n3)
  } else {
    return false;
  }
  return true;
}

// Always inlined: GCC's size heuristic otherwise keeps it out of line, and the call (arguments
// spilled, the pair returned through registers) is a measurable part of a 20-ns predicate.
[[gnu::always_inline]] inline TriageValue ImplicitSide(const Vec3& x, const GreatCircle& c1,
                                                       const GreatCircle& c2,
                                                       const GreatCircle& c3) {
  const GreatCircle *e, *o2, *o3;
  int sign;
  if (!EdgeFirst(c1, c2, c3, e, o2, o3, sign)) {
    // Three planes: det(n1, n2, n3) is Orient with x = 0 (the differences n - 0 are exact).
    return Orient(Vec3(0.0), c1.n(), c2.n(), c3.n());
  }
  const double ax = e->a().x - x.x, ay = e->a().y - x.y, az = e->a().z - x.z;
  const double bx = e->b().x - x.x, by = e->b().y - x.y, bz = e->b().z - x.z;
  const CircleTerms t2 = Terms(x, *o2), t3 = Terms(x, *o3);
  const double l2a = (ax * t2.nx + ay * t2.ny) + az * t2.nz;
  const double l3b = (bx * t3.nx + by * t3.ny) + bz * t3.nz;
  const double l2b = (bx * t2.nx + by * t2.ny) + bz * t2.nz;
  const double l3a = (ax * t3.nx + ay * t3.ny) + az * t3.nz;
  const double d = l2a * l3b - l2b * l3a;
  // The permanent of each side value is at most |A|_1 M_k (resp. |B|_1 M_k), M_k = sum_i m_k,i:
  // four products instead of four absolute dot products, at most ~3 times larger each. They are
  // the sizes of the side values, so grouping the bound by them keeps every intermediate within
  // the range of the value computation (a grouping like |A|_1 |B|_1 could underflow while the
  // result does not). Sums, not fmax: a NaN must reach the bound.
  const double sa = (std::fabs(ax) + std::fabs(ay)) + std::fabs(az);
  const double sb = (std::fabs(bx) + std::fabs(by)) + std::fabs(bz);
  const double m2 = (t2.mx + t2.my) + t2.mz;
  const double m3 = (t3.mx + t3.my) + t3.mz;
  const double pa2 = sa * m2, pb3 = sb * m3, pb2 = sb * m2, pa3 = sa * m3;
  const double perm = pa2 * pb3 + pb2 * pa3;
  const double ta = sa * 0x1p-960 + 0x1p-1020;
  const double tb = sb * 0x1p-960 + 0x1p-1020;
  const double tiny = 2.0 * (ta * ((pb3 + pb2) + tb) + tb * (pa2 + pa3)) + 0x1p-1020;
  // d is finite exactly when nothing overflowed in its evaluation (an infinity never turns
  // finite again without a NaN). The grouped permanent need not overflow with it, so
  // (d - d), NaN for an infinite d and 0 otherwise, makes such a triage uncertain.
  return {sign < 0 ? -d : d, (kImplicitSideErr * perm + tiny) + (d - d)};
}

// ---- CompareAlongArc: four side values and the degree-6 determinant in one pass ----
//
// CompareAlongArc(x, a, b, d1, d2) = s1 s2 sign(D) with D = L2(A) L1(B) - L2(B) L1(A) (the
// ImplicitSide determinant of Edge(a, b), d2, d1 with the arc's circle first) and s_i the exact
// sign of L_i(A) = n_i . A when it is not zero. The four side values are exactly the ones that
// D is made of, so one evaluation gives both the signs and D:
// (1) Each side value L(v) = (v.x n.x + v.y n.y) + v.z n.z is a 3x3 determinant (edge circle) or
//     a dot product (plane circle) evaluated as in Orient or PlaneSide (the row of v outermost);
//     its permanent is computed as Q = (|v.x| m.x + |v.y| m.y) + |v.z| m.z, and
//     kOrientErr Q + t(v), t(v) = |v|_1 2^-960 + 2^-1020, bounds its error for both kinds
//     (kOrientErr >= kPlaneSideErr, t(v) >= 2^-1020): Orient's derivation (a)-(d).
// (2) D is evaluated as in ImplicitSide with the permanents Q in place of |A|_1 M_k: Q is the
//     permanent of the side value itself, computed in 5 roundings from the rounded differences,
//     and the bound of D needs at most ten (ImplicitSide's derivation), so kImplicitSideErr and
//     the same underflow term hold.
// The triage is certain only when all four side values and D are; with certain side values the
// precondition is s(L_i(A)) != s(L_i(B)), which is checked here (the slow path throws otherwise).
struct CompareAlongArcTriage {
  bool certain;
  Sign sign;
};

[[gnu::always_inline]] inline CompareAlongArcTriage CompareAlongArc(const Vec3& x, const Vec3& a,
                                                                    const Vec3& b,
                                                                    const GreatCircle& d1,
                                                                    const GreatCircle& d2) {
  const double ax = a.x - x.x, ay = a.y - x.y, az = a.z - x.z;
  const double bx = b.x - x.x, by = b.y - x.y, bz = b.z - x.z;
  const CircleTerms t1 = Terms(x, d1), t2 = Terms(x, d2);
  const double l1a = (ax * t1.nx + ay * t1.ny) + az * t1.nz;
  const double l1b = (bx * t1.nx + by * t1.ny) + bz * t1.nz;
  const double l2a = (ax * t2.nx + ay * t2.ny) + az * t2.nz;
  const double l2b = (bx * t2.nx + by * t2.ny) + bz * t2.nz;
  const double aax = std::fabs(ax), aay = std::fabs(ay), aaz = std::fabs(az);
  const double abx = std::fabs(bx), aby = std::fabs(by), abz = std::fabs(bz);
  const double q1a = (aax * t1.mx + aay * t1.my) + aaz * t1.mz;
  const double q1b = (abx * t1.mx + aby * t1.my) + abz * t1.mz;
  const double q2a = (aax * t2.mx + aay * t2.my) + aaz * t2.mz;
  const double q2b = (abx * t2.mx + aby * t2.my) + abz * t2.mz;
  const double ta = ((aax + aay) + aaz) * 0x1p-960 + 0x1p-1020;
  const double tb = ((abx + aby) + abz) * 0x1p-960 + 0x1p-1020;
  const double d = l2a * l1b - l2b * l1a;
  const double perm = q2a * q1b + q2b * q1a;
  const double tiny = 2.0 * (ta * ((q1b + q2b) + tb) + tb * (q2a + q1a)) + 0x1p-1020;
  // d - d: NaN when d overflowed (see ImplicitSide).
  const double bound = (kImplicitSideErr * perm + tiny) + (d - d);
  // Side values: the sign bits of L_i(A) and L_i(B) must differ (the circle crosses the arc).
  const bool sides =
      std::fabs(l1a) > kOrientErr * q1a + ta && std::fabs(l1b) > kOrientErr * q1b + tb &&
      std::fabs(l2a) > kOrientErr * q2a + ta && std::fabs(l2b) > kOrientErr * q2b + tb &&
      std::signbit(l1a) != std::signbit(l1b) && std::signbit(l2a) != std::signbit(l2b);
  // s1 s2 sign(D): the three sign bits combined.
  const bool negative = std::signbit(l1a) ^ std::signbit(l2a) ^ std::signbit(d);
  return {sides && std::fabs(d) > bound, negative ? Sign::Negative : Sign::Positive};
}

}  // namespace nusselt::robust::internal::triage
