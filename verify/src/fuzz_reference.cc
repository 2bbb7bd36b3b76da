// verify/src/fuzz_reference.cc — exact references for the fuzz campaign (see fuzz_reference.h).
//
// Exact geometry in CGAL::Gmpq rationals (and CGAL's exact kernel for the orientation signs),
// transcendental measures in MPFR with 256 bits from the exact rationals. None of hemisphere/'s
// geometry or measurement code is called; only the PlaneSplit value type is shared.
#include "fuzz_reference.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <gmp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "nusselt/robust/error.h"
#include "nusselt/test_support/mpfr_number.h"

namespace nusselt::verify {
namespace {

using Q = CGAL::Gmpq;
using robust::Sign;

constexpr double kEps = 0x1p-53;
constexpr double kTiny = 0x1p-1074;  // the smallest subnormal

// ---- exact rational vectors --------------------------------------------------------------------

struct RationalVec {
  Q x, y, z;
};
RationalVec Exact(const Vec3& v) { return {Q(v.x), Q(v.y), Q(v.z)}; }
RationalVec Sub(const RationalVec& a, const RationalVec& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
RationalVec Add(const RationalVec& a, const RationalVec& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
RationalVec Scale(const Q& s, const RationalVec& a) { return {s * a.x, s * a.y, s * a.z}; }
RationalVec Cross(const RationalVec& a, const RationalVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Q Dot(const RationalVec& a, const RationalVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
const Q& At(const RationalVec& a, int k) { return k == 0 ? a.x : (k == 1 ? a.y : a.z); }
int SignOf(const Q& q) {
  return CGAL::sign(q) == CGAL::POSITIVE ? 1 : (CGAL::sign(q) == CGAL::NEGATIVE ? -1 : 0);
}

// The exact vector area 1/2 sum v_i x v_{i+1} (times 2: the factor is irrelevant for the checks
// below, which compare vector areas computed the same way; tolerances are scaled to match).
RationalVec TwiceVectorArea(const std::vector<RationalVec>& v) {
  RationalVec s{Q(0), Q(0), Q(0)};
  for (std::size_t i = 0; i < v.size(); ++i) s = Add(s, Cross(v[i], v[(i + 1) % v.size()]));
  return s;
}

using robust::IsFinite;

std::string Format(double d) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}
std::string Format(const Vec3& v) {
  return "(" + Format(v.x) + ", " + Format(v.y) + ", " + Format(v.z) + ")";
}
std::string Format(std::span<const Vec3> p) {
  std::string s = "[";
  for (std::size_t i = 0; i < p.size(); ++i) s += (i ? ", " : "") + Format(p[i]);
  return s + "]";
}

// ---- MPFR, 256 bits (test_support/mpfr_number.h) ----------------------------------------------

using test_support::MpfrNumber;
using test_support::MpfrVec;

MpfrNumber ToMpfr(const Q& q) { return MpfrNumber(q.mpq()); }
MpfrVec ToMpfr(const RationalVec& v) { return {ToMpfr(v.x), ToMpfr(v.y), ToMpfr(v.z)}; }
MpfrNumber TwoPi() { return MpfrNumber(2.0) * test_support::Pi(); }

}  // namespace

// ---- 1. Lone emitter ---------------------------------------------------------------------------

LoneEmitterReference ReferenceLoneEmitter(const Vec3& x, const Vec3& n,
                                          std::span<const Vec3> polygon) {
  if (!IsFinite(x) || !IsFinite(n)) {
    throw Error(ErrorCode::kNonFiniteInput, "ReferenceLoneEmitter: non-finite x or n");
  }
  for (const Vec3& v : polygon) {
    if (!IsFinite(v))
      throw Error(ErrorCode::kNonFiniteInput, "ReferenceLoneEmitter: non-finite vertex");
  }
  if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) {
    throw Error(ErrorCode::kDegenerateInput, "ReferenceLoneEmitter: the normal is zero");
  }
  if (polygon.size() < 3) {
    throw Error(ErrorCode::kDegenerateInput, "ReferenceLoneEmitter: fewer than three vertices");
  }
  LoneEmitterReference out;
  const RationalVec X = Exact(x), N = Exact(n);
  std::vector<RationalVec> p;
  for (const Vec3& v : polygon) p.push_back(Exact(v));
  // Sides: the counter-clockwise normal is the direction of the vector area.
  const int side = SignOf(Dot(TwiceVectorArea(p), Sub(X, p[0])));
  out.edge_on = side == 0;
  out.front = side > 0;
  if (out.edge_on) return out;

  // The part above the tangent plane, exactly (Sutherland-Hodgman with one plane).
  std::vector<Q> s;
  for (const RationalVec& v : p) s.push_back(Dot(N, Sub(v, X)));
  std::vector<RationalVec> c;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t j = (i + 1) % p.size();
    const int si = SignOf(s[i]), sj = SignOf(s[j]);
    if (si >= 0) c.push_back(p[i]);
    if (si * sj < 0) c.push_back(Add(p[i], Scale(s[i] / (s[i] - s[j]), Sub(p[j], p[i]))));
  }
  if (c.size() < 3) return out;

  // Edges seen from x under more than pi / 2 are cut at the foot of the perpendicular from x (an
  // exact rational point of the segment): each part then subtends less than pi / 2. An edge of
  // nearly pi (a huge polygon passing 1e-150 from x, clipped to the hemisphere) has end
  // directions too close to antipodal for 256 bits once rounded: the reference measured
  // exactly pi where the truth is 2.42 sr.
  std::vector<RationalVec> e;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const RationalVec& a = c[i];
    const RationalVec& b = c[(i + 1) % c.size()];
    e.push_back(a);
    const RationalVec da = Sub(a, X), ab = Sub(b, a);
    if (SignOf(Dot(da, Sub(b, X))) >= 0) continue;
    const Q t = -Dot(da, ab) / Dot(ab, ab);
    if (CGAL::sign(t) == CGAL::POSITIVE && t < Q(1)) e.push_back(Add(a, Scale(t, ab)));
  }

  // Lambert's formula and the solid angle in 256 bits, every cross and dot product of the
  // directions formed exactly in rationals and rounded once.
  std::vector<RationalVec> dq;
  for (const RationalVec& v : e) dq.push_back(Sub(v, X));
  std::vector<MpfrVec> d, u;
  for (const RationalVec& v : dq) {
    d.push_back(ToMpfr(v));
    u.push_back(Unit(d.back()));
  }
  const MpfrVec nh = Unit(ToMpfr(N));
  MpfrNumber ff;
  std::vector<MpfrVec> cross;
  std::vector<MpfrNumber> dots;
  for (std::size_t i = 0; i < dq.size(); ++i) {
    const RationalVec& a = dq[i];
    const RationalVec& b = dq[(i + 1) % dq.size()];
    cross.push_back(ToMpfr(Cross(a, b)));
    dots.push_back(ToMpfr(Dot(a, b)));
    const MpfrNumber len = Sqrt(Dot(cross.back(), cross.back()));
    if (len.IsZero()) continue;  // a repeated vertex: no edge
    const MpfrNumber gamma = Atan2(len, dots.back());
    ff = ff + gamma * Dot(nh, cross.back()) / len;
  }
  ff = ff / TwoPi();
  // Fan from the apex c = the normalised sum of the unit vertex directions, which lies inside
  // the convex spherical polygon (a vertex apex can have a nearly antipodal diagonal), with
  // Omega(c, a, b) = 2 atan2(c . (a x b), |a||b| + a.b + (c.a)|b| + (c.b)|a|) (|c| = 1).
  MpfrVec sum{MpfrNumber(), MpfrNumber(), MpfrNumber()};
  for (const MpfrVec& v : u) sum = MpfrVec{sum.x + v.x, sum.y + v.y, sum.z + v.z};
  const MpfrVec apex = Unit(sum);
  MpfrNumber omega;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const std::size_t j = (i + 1) % d.size();
    const MpfrNumber la = Sqrt(Dot(d[i], d[i])), lb = Sqrt(Dot(d[j], d[j]));
    const MpfrNumber det = Dot(apex, cross[i]);
    const MpfrNumber den = la * lb + dots[i] + Dot(apex, d[i]) * lb + Dot(apex, d[j]) * la;
    const MpfrNumber half = Atan2(det, den);
    omega = omega + half + half;
  }
  out.form_factor = Abs(ff).Double();
  out.solid_angle = Abs(omega).Double();
  return out;
}

bool LoneEmitterAgrees(double ours, double reference, std::string* why) {
  const double tol = kLoneEmitterRelative * std::fabs(reference) + kLoneEmitterAbsolute;
  const double diff = std::fabs(ours - reference);
  const bool ok = std::isfinite(ours) && std::isfinite(reference) && diff <= tol;
  if (!ok && why) {
    *why = "ours " + Format(ours) + " vs reference " + Format(reference) + ": |difference| " +
           Format(diff) + " > tolerance " + Format(tol) + " (" + Format(kLoneEmitterRelative) +
           " * |reference| + " + Format(kLoneEmitterAbsolute) + ")";
  }
  return ok;
}

// ---- 2. Parallel rectangles --------------------------------------------------------------------

namespace {

struct Rect {
  Q h;               // coordinate along the axis k
  Q u0, u1, v0, v1;  // along the axes (k + 1) % 3 and (k + 2) % 3, u0 < u1, v0 < v1
};

bool ParseRect(const std::vector<Vec3>& f, int k, Rect* r, std::string* why) {
  if (f.size() != 4) {
    *why = "has " + std::to_string(f.size()) + " vertices, not 4";
    return false;
  }
  const int ku = (k + 1) % 3, kv = (k + 2) % 3;
  for (const Vec3& v : f) {
    if (!IsFinite(v)) {
      *why = "has a non-finite vertex";
      return false;
    }
    if (v[k] != f[0][k]) {
      *why = "is not perpendicular to axis " + std::to_string(k);
      return false;
    }
  }
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec3& a = f[i];
    const Vec3& b = f[(i + 1) % 4];
    if ((a[ku] != b[ku]) == (a[kv] != b[kv])) {
      *why = "has an edge that is not parallel to a coordinate axis (or has zero length)";
      return false;
    }
  }
  const double u0 = std::min({f[0][ku], f[1][ku], f[2][ku], f[3][ku]});
  const double u1 = std::max({f[0][ku], f[1][ku], f[2][ku], f[3][ku]});
  const double v0 = std::min({f[0][kv], f[1][kv], f[2][kv], f[3][kv]});
  const double v1 = std::max({f[0][kv], f[1][kv], f[2][kv], f[3][kv]});
  for (const double u : {u0, u1}) {
    for (const double v : {v0, v1}) {
      const bool present =
          std::any_of(f.begin(), f.end(), [&](const Vec3& w) { return w[ku] == u && w[kv] == v; });
      if (!present) {
        *why = "is not a rectangle (corner missing)";
        return false;
      }
    }
  }
  if (!(u0 < u1) || !(v0 < v1)) {
    *why = "has zero area";
    return false;
  }
  *r = Rect{Q(f[0][k]), Q(u0), Q(u1), Q(v0), Q(v1)};
  return true;
}

// 2 pi F(a, b) for the element below a corner of [0, a] x [0, b] at height c (form_factor.h),
// extended oddly to negative a, b (the formula itself is odd in A and in B).
MpfrNumber TwoPiCornerF(const Q& a, const Q& b, const Q& c) {
  const MpfrNumber A = ToMpfr(a / c), B = ToMpfr(b / c);
  const MpfrNumber ra = Sqrt(MpfrNumber(1.0) + A * A), rb = Sqrt(MpfrNumber(1.0) + B * B);
  return A / ra * Atan(B / ra) + B / rb * Atan(A / rb);
}

}  // namespace

std::optional<double> ReferenceParallelRectangles(const Vec3& x, const Vec3& n,
                                                  std::span<const std::vector<Vec3>> faces,
                                                  std::size_t emitter, std::string* why_not) {
  std::string scratch;
  std::string& why = why_not ? *why_not : scratch;
  if (!IsFinite(x) || !IsFinite(n)) {
    why = "x or n is not finite";
    return std::nullopt;
  }
  int k = -1, nonzero = 0;
  for (int i = 0; i < 3; ++i) {
    if (n[i] != 0.0) k = i, ++nonzero;
  }
  if (nonzero != 1) {
    why = "n = " + Format(n) + " is not a non-zero multiple of a coordinate axis";
    return std::nullopt;
  }
  if (emitter >= faces.size()) {
    why = "emitter index " + std::to_string(emitter) + " out of range (" +
          std::to_string(faces.size()) + " faces)";
    return std::nullopt;
  }
  const Q up = n[k] > 0.0 ? Q(1) : Q(-1);
  std::vector<Rect> r(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    std::string w;
    if (!ParseRect(faces[i], k, &r[i], &w)) {
      why = "face " + std::to_string(i) + " " + w;
      return std::nullopt;
    }
  }
  // Coordinates relative to x: heights along n, and (u, v) relative to x's foot point.
  const int ku = (k + 1) % 3, kv = (k + 2) % 3;
  const Q xk(x[k]), xu(x[ku]), xv(x[kv]);
  const Rect& re = r[emitter];
  const Q ze = up * (re.h - xk);
  if (SignOf(ze) <= 0) {
    why = "the emitter's plane is not strictly above x (on the side n points to)";
    return std::nullopt;
  }
  const Rect e{ze, re.u0 - xu, re.u1 - xu, re.v0 - xv, re.v1 - xv};
  std::vector<Rect> occ;  // projections onto the emitter's plane, clipped to the emitter
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (i == emitter) continue;
    const Q zo = up * (r[i].h - xk);
    if (zo == ze) {
      if (r[i].u0 < re.u1 && re.u0 < r[i].u1 && r[i].v0 < re.v1 && re.v0 < r[i].v1) {
        why = "face " + std::to_string(i) + " lies in the emitter's plane and overlaps it";
        return std::nullopt;
      }
      continue;
    }
    if (SignOf(zo) <= 0 || zo > ze) continue;  // cannot hide any part of the emitter
    const Q s = ze / zo;
    Rect o{ze, (r[i].u0 - xu) * s, (r[i].u1 - xu) * s, (r[i].v0 - xv) * s, (r[i].v1 - xv) * s};
    o.u0 = std::max(o.u0, e.u0), o.u1 = std::min(o.u1, e.u1);
    o.v0 = std::max(o.v0, e.v0), o.v1 = std::min(o.v1, e.v1);
    if (o.u0 < o.u1 && o.v0 < o.v1) occ.push_back(o);
  }
  // The grid of every distinct coordinate; cells are either inside an occluder or outside all.
  std::vector<Q> us{e.u0, e.u1}, vs{e.v0, e.v1};
  for (const Rect& o : occ) {
    us.push_back(o.u0), us.push_back(o.u1);
    vs.push_back(o.v0), vs.push_back(o.v1);
  }
  std::sort(us.begin(), us.end());
  us.erase(std::unique(us.begin(), us.end()), us.end());
  std::sort(vs.begin(), vs.end());
  vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
  const auto hidden = [&](std::size_t i, std::size_t j) {
    return std::any_of(occ.begin(), occ.end(), [&](const Rect& o) {
      return o.u0 <= us[i] && us[i + 1] <= o.u1 && o.v0 <= vs[j] && vs[j + 1] <= o.v1;
    });
  };
  MpfrNumber sum;
  for (std::size_t j = 0; j + 1 < vs.size(); ++j) {
    std::size_t i = 0;
    while (i + 1 < us.size()) {
      if (hidden(i, j)) {
        ++i;
        continue;
      }
      std::size_t end = i + 1;  // the run of visible cells [us[i], us[end]] in row j
      while (end + 1 < us.size() && !hidden(end, j)) ++end;
      const Q &x0 = us[i], &x1 = us[end], &y0 = vs[j], &y1 = vs[j + 1];
      sum = sum + TwoPiCornerF(x1, y1, ze) - TwoPiCornerF(x0, y1, ze) - TwoPiCornerF(x1, y0, ze) +
            TwoPiCornerF(x0, y0, ze);
      i = end;
    }
  }
  return (sum / TwoPi()).Double();
}

// ---- 3. Plane split ----------------------------------------------------------------------------
//
// Derivation of the crossing bound (notation of fuzz_reference.h; eps = 2^-53, round to
// nearest; fl(s) = s (1 + delta), |delta| <= eps, and |fl(s) - s| <= eps |fl(s)|; gradual
// underflow adds at most 2^-1075 absolute per product or quotient, sums and differences of
// subnormals are exact). SplitByPlane computes, for the edge a -> b:
//   (1) n~ = CircleNormal(p0, Edge(p1, p2)): |n~_k - N_k| <= eta_k = 2 eps |N_k| + 2^-100 M_k
//       (one ulp <= 2 eps |N_k|, plus constructions.h's double-word error; M_k = |u_y w_z| +
//       |u_z w_y| etc., u = p1 - p0, w = p2 - p0, for coordinates in [2^-120, 2^120] or zero;
//       outside that range only plain double accuracy, taken as 8 eps M_k);
//   (2) oa~ = fl(n~ . fl(a - p0)), three products and two sums: with e~ = fl(ea) = ea (1 + d),
//       |fl(sum n~_k e~_k) - sum n~_k e~_k| <= gamma_3 sum |n~_k| |e~_k|, gamma_3 = 3 eps /
//       (1 - 3 eps), and n~_k e~_k - N_k ea_k = (n~_k - N_k) e~_k + N_k (e~_k - ea_k), so
//         |oa~ - A| <= sum eta_k |ea_k| + (1 + 3.0001 (1 + eps)) eps sum (|N_k| + eta_k) |ea_k|
//                   + 3 * 2^-1075 <= DA;
//   (3) t_c = oa~ / (oa~ - ob~) exactly: with oa~ = A + alpha, ob~ = B + beta,
//         t_c - t* = (A beta - B alpha) / ((oa~ - ob~)(A - B)),
//       so |t_c - t*| <= tau = (|A| DB + |B| DA) / (|A - B| (|A - B| - DA - DB)) when
//       |A - B| > DA + DB (then oa~ - ob~ != 0); t~ = fl(oa~ / fl(oa~ - ob~)) = t_c (1 + d2) /
//       (1 + d1) (+ 2^-1075), |t~ - t_c| <= 2.01 eps |t_c| <= 2.01 eps (t* + tau). Clamping to
//       [0, 1] (NaN to 0) cannot move t~ away from t* in [0, 1], and leaves it in [0, 1], so
//         |t - t*| <= dt = min(max(t*, 1 - t*), tau + 2.01 eps (t* + tau) + 2^-1074);
//   (4) q_k = fl(a_k + fl(t fl(b_k - a_k))): fl(b_k - a_k) = d_k (1 + d3), the product adds
//       (1 + d4), so a_k + fl(t d~_k) - (a_k + t d_k) is at most (2 eps + eps^2) t |d_k| +
//       2^-1075 <= 2.01 eps |d_k| + 2^-1075 (t <= 1); the last sum adds eps |q_k|; and
//       a_k + t d_k - P*_k = (t - t*) d_k. Altogether
//         |q_k - P*_k| <= dt |d_k| + 2.01 eps |d_k| + eps |q_k| + 2^-1074.
// The bound is evaluated in double from the exact quantities (each rounded to nearest, relative
// error <= eps) with a few dozen roundings, so it is inflated by (1 + 2^-20); the gap
// |A - B| - DA - DB is used only when it exceeds 2^-26 |A - B| (so its rounding stays below
// 2^-26 relative), else tau counts as infinite. Underflow in the evaluation of the bound can
// only make it smaller (a stricter check, never a missed error).
//
// Area conservation: replacing one rounded crossing point q~ = P* + delta of a closed chain by
// P* changes its (twice) vector area sum v_i x v_{i+1} by exactly delta x (next - prev) (prev and
// next its neighbours in the chain, in their current state), of norm <= |delta| (|next - prev|),
// and |next - prev| <= |next~ - prev~| + |beta_prev| + |beta_next| whichever of them were already
// replaced, beta the bound vector of a crossing (0 for an input vertex). Replacing every crossing
// of front and back one by one gives front* and back*, the exact split, whose total (twice)
// vector area is VA2(polygon) + R exactly: an exact crossing lies on its edge, so a -> P* -> b
// has the vector area of a -> b, and the chords between crossings close a polygon of exact
// crossing points, R, which is zero when there are two crossings (the chord is traversed once in
// each direction) or when the polygon is exactly planar (the crossings are collinear). Hence
//   |VA2(front) + VA2(back) - VA2(polygon) - R| <= T = sum over crossings of both chains of
//       |beta_c| (|next~ - prev~| + |beta_prev| + |beta_next|),
// evaluated in double and inflated like the crossing bound.

namespace {

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

// Euclidean norm without overflow or underflow of the squares (scaled by the largest component).
double Norm(const Vec3& v) {
  const double m = std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
  if (m == 0.0 || !std::isfinite(m)) return m;
  const Vec3 u = v / m;
  return m * std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
}

struct CrossingBound {
  Vec3 beta;          // per-coordinate bound on |q - P*|
  RationalVec exact;  // P*
};

// The exact crossing P* of the edge a -> b (strictly opposite sides) and the bound of the
// derivation above for a crossing point computed from it (q is needed for the eps |q_k| term).
// N, mag_n and eta are in units scaled by 2^-2s and the differences are scaled by 2^-s here
// (exactly), so that A, B and their bounds DA, DB, all scaled by 2^-3s, stay finite at every
// magnitude; tau and t are invariant under this scaling (SplitReference::ComputeBounds).
CrossingBound BoundFor(const RationalVec& N, const Vec3& mag_n, const Vec3& eta, int s,
                       const Vec3& p0, const Vec3& a, const Vec3& b, const Vec3& q) {
  const RationalVec P0 = Exact(p0), Aq = Exact(a), Bq = Exact(b);
  const Q unit(std::ldexp(1.0, -s));
  const RationalVec ea = Scale(unit, Sub(Aq, P0)), eb = Scale(unit, Sub(Bq, P0));
  const Q A = Dot(N, ea), B = Dot(N, eb);
  const Q ts = A / (A - B);
  CrossingBound out;
  out.exact = Add(Aq, Scale(ts, Sub(Bq, Aq)));  // unscaled
  const auto delta = [&](const RationalVec& e) {
    double s1 = 0.0, s2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double ek = std::fabs(CGAL::to_double(At(e, k)));
      s1 += eta[k] * ek;
      s2 += (mag_n[k] + eta[k]) * ek;
    }
    // 4 kTiny unscaled: the underflow terms of the computation, which scaling only shrinks.
    return s1 + 4.01 * kEps * s2 + 4.0 * kTiny;
  };
  const double da = delta(ea), db = delta(eb);
  const double fa = std::fabs(CGAL::to_double(A)), fb = std::fabs(CGAL::to_double(B));
  const double fd = std::fabs(CGAL::to_double(A - B));
  const double t = CGAL::to_double(ts);
  const double trivial = std::max(t, 1.0 - t);
  double dt = trivial;
  const double gap = fd - da - db;
  if (gap > 0x1p-26 * fd) {
    // Divided by fd first: fd * gap overflowed for coordinates near 1e52 (|A - B| ~ 1e155), made
    // tau 0, and the bound too tight (a split found outside it at 3 times the "bound").
    const double tau = ((fa / fd) * db + (fb / fd) * da) / gap;
    dt = std::min(trivial, tau + 2.01 * kEps * (t + tau) + kTiny);
  }
  for (int k = 0; k < 3; ++k) {
    const double dk = std::fabs(b[k] - a[k]);
    out.beta[k] = (dt * dk + 2.01 * kEps * dk + kEps * std::fabs(q[k]) + kTiny) * (1.0 + 0x1p-20);
  }
  return out;
}

bool InAccurateRange(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  for (const Vec3* v : {&p0, &p1, &p2}) {
    for (int k = 0; k < 3; ++k) {
      const double a = std::fabs((*v)[k]);
      if (a != 0.0 && (a < 0x1p-120 || a > 0x1p120)) return false;
    }
  }
  return true;
}

// The exact reference of one split (CheckSplitAgainstCgal): the polygon, the plane through
// p0, p1, p2 with its exact normal N = (p1 - p0) x (p2 - p0), each vertex's exact side, and the
// bound on each coordinate of CircleNormal's rounded normal (constructions.h).
struct SplitReference {
  std::span<const Vec3> polygon;
  Vec3 p0, p1, p2;
  RationalVec P0, U, W, N;
  std::vector<Sign> side;
  std::size_t crossings = 0;
  Vec3 mag_n, eta;          // of N scaled by 2^-2 bound_exp (ComputeBounds)
  RationalVec N_scaled;     // N 2^-2 bound_exp, exact
  int bound_exp = 0;        // max(0, e) with 2^e above every |coordinate| (see BoundFor)
  double area_scale = 1.0;  // 2^-e with 2^e above every |coordinate| of polygon and plane points

  // The input vertex i (crossing = false) or the crossing of edge (i, i + 1) of one side's chain.
  struct Slot {
    bool crossing;
    std::size_t i;
  };
  // One side's chain as SplitByPlane returned it, matched against the exact one.
  struct Chain {
    std::vector<Slot> slots;
    std::vector<CrossingBound> bounds;  // per position, for crossings
    std::size_t rotation = 0;           // list[p] stands for slots[(p + rotation) % l]
    double worst = 0.0;                 // largest |error| / bound of its crossings
  };

  SplitReference(std::span<const Vec3> poly, const Vec3& a, const Vec3& b, const Vec3& c)
      : polygon(poly),
        p0(a),
        p1(b),
        p2(c),
        P0(Exact(a)),
        U(Sub(Exact(b), P0)),
        W(Sub(Exact(c), P0)),
        N(Cross(U, W)) {}

  // Sides by CGAL's exact kernel, checked against the exact normal (a self-check of the
  // reference's own algebra, which the crossing points use) and against ours. Empty when all
  // agree, else what differs.
  std::string ComputeSides(const hemisphere::PlaneSplit& ours) {
    const std::size_t m = polygon.size();
    if (ours.sides.size() != m) {
      return "sides has " + std::to_string(ours.sides.size()) + " entries for " +
             std::to_string(m) + " vertices";
    }
    const Epeck::Point_3 e0(p0.x, p0.y, p0.z), e1(p1.x, p1.y, p1.z), e2(p2.x, p2.y, p2.z);
    side.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      const CGAL::Orientation o =
          CGAL::orientation(e0, e1, e2, Epeck::Point_3(polygon[i].x, polygon[i].y, polygon[i].z));
      side[i] = o == CGAL::POSITIVE ? Sign::Positive
                                    : (o == CGAL::NEGATIVE ? Sign::Negative : Sign::Zero);
      if (static_cast<int>(side[i]) != SignOf(Dot(N, Sub(Exact(polygon[i]), P0)))) {
        return "internal: CGAL::orientation disagrees with the exact normal at vertex " +
               std::to_string(i);
      }
      if (ours.sides[i] != side[i]) {
        return "side of vertex " + std::to_string(i) + " " + Format(polygon[i]) + ": ours " +
               robust::SignName(ours.sides[i]) + ", CGAL " + robust::SignName(side[i]);
      }
    }
    for (std::size_t i = 0; i < m; ++i) {
      const int si = static_cast<int>(side[i]), sj = static_cast<int>(side[(i + 1) % m]);
      if (si * sj < 0) ++crossings;
    }
    if (ours.crossings != crossings) {
      return "crossings: ours " + std::to_string(ours.crossings) + ", exact " +
             std::to_string(crossings);
    }
    return "";
  }

  // CircleNormal's accuracy (constructions.h), from the exact normal; and the area scale.
  //
  // The bound is formed in units scaled by 2^-bound_exp per coordinate (2^-2 bound_exp for N):
  // unscaled, N reaches 1e308 at coordinates near 1e154 and the side values A = N . (a - p0) at
  // coordinates near 1e103, and their overflow made the check vacuous beyond that. Every term of
  // eta is homogeneous of degree 2 except kTiny (underflow), which is kept unscaled (it only
  // matters for tiny coordinates, where no scaling takes place).
  void ComputeBounds() {
    const bool accurate = InAccurateRange(p0, p1, p2);
    double mc = 0.0;
    for (const Vec3& v : polygon)
      mc = std::fmax(mc, std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z))));
    for (const Vec3* v : {&p0, &p1, &p2})
      mc = std::fmax(mc, std::fmax(std::fabs(v->x), std::fmax(std::fabs(v->y), std::fabs(v->z))));
    int e = 0;
    if (mc > 0.0) std::frexp(mc, &e);
    area_scale = std::ldexp(1.0, -e);
    bound_exp = std::max(0, e);
    const Q unit(std::ldexp(1.0, -bound_exp));
    const RationalVec us = Scale(unit, U), ws = Scale(unit, W);
    N_scaled = Cross(us, ws);
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      const double mk = std::fabs(CGAL::to_double(At(us, a) * At(ws, b))) +
                        std::fabs(CGAL::to_double(At(us, b) * At(ws, a)));
      mag_n[k] = std::fabs(CGAL::to_double(At(N_scaled, k)));
      eta[k] = 2.0 * kEps * mag_n[k] + (accurate ? 0x1p-100 : 8.0 * kEps) * mk + kTiny;
    }
  }

  // The slots of the chain that keeps side `keep` (+1 front, -1 back), in input order.
  std::vector<Slot> Slots(int keep) const {
    const std::size_t m = polygon.size();
    std::vector<Slot> slots;
    for (std::size_t i = 0; i < m; ++i) {
      const int si = static_cast<int>(side[i]), sj = static_cast<int>(side[(i + 1) % m]);
      if (si * keep >= 0) slots.push_back({false, i});
      if (si * sj < 0) slots.push_back({true, i});
    }
    return slots;
  }

  // Whether `list` (one side of ours) is the chain `slots` starting at rotation r: input vertices
  // equal, crossings within their bound. Fills bounds and *worst; on a mismatch at rotation 0,
  // *mismatch says where.
  bool MatchesAt(const std::vector<Vec3>& list, const char* name, const std::vector<Slot>& slots,
                 std::size_t r, std::vector<CrossingBound>& bounds, double* worst,
                 std::string* mismatch) const {
    const std::size_t l = slots.size(), m = polygon.size();
    double w = 0.0;
    for (std::size_t p = 0; p < l; ++p) {
      const Slot& s = slots[(p + r) % l];
      const Vec3& q = list[p];
      const std::string at = std::string(name) + "[" + std::to_string(p) + "]";
      if (!s.crossing) {
        if (q == polygon[s.i]) continue;
        if (r == 0) {
          *mismatch = at + " = " + Format(q) + ", expected input vertex " + std::to_string(s.i) +
                      " " + Format(polygon[s.i]);
        }
        return false;
      }
      const std::size_t j = (s.i + 1) % m;
      if (!IsFinite(q)) {
        if (r == 0) *mismatch = at + " is not finite";
        return false;
      }
      CrossingBound cb = BoundFor(N_scaled, mag_n, eta, bound_exp, p0, polygon[s.i], polygon[j], q);
      for (int k = 0; k < 3; ++k) {
        const double err = std::fabs(CGAL::to_double(Q(q[k]) - At(cb.exact, k)));
        const double ratio = cb.beta[k] > 0.0
                                 ? err / cb.beta[k]
                                 : (err > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
        w = std::max(w, ratio);
        if (!(ratio <= 1.0)) {
          if (r == 0) {
            *mismatch = at + " = " + Format(q) + ", crossing of edge " + std::to_string(s.i) +
                        " -> " + std::to_string(j) + ": coordinate " + std::to_string(k) +
                        " off the exact crossing by " + Format(err) + " > bound " +
                        Format(cb.beta[k]) + " (ratio " + Format(ratio) + ")";
          }
          return false;
        }
      }
      bounds[p] = std::move(cb);
    }
    *worst = w;
    return true;
  }

  // Matches one side's list against its exact chain, trying every rotation (0 first:
  // SplitByPlane starts at vertex 0). Empty when it matches, else what differs (rotation 0's
  // first mismatch when no rotation matches).
  std::string MatchChain(const std::vector<Vec3>& list, int keep, Chain* chain) const {
    const char* name = keep > 0 ? "front" : "back";
    chain->slots = Slots(keep);
    const std::size_t l = chain->slots.size();
    if (list.size() != l) {
      return std::string(name) + " has " + std::to_string(list.size()) + " vertices, expected " +
             std::to_string(l);
    }
    chain->bounds.assign(l, CrossingBound{});
    std::string first_mismatch;
    for (std::size_t r = 0; r < l; ++r) {
      if (MatchesAt(list, name, chain->slots, r, chain->bounds, &chain->worst, &first_mismatch)) {
        chain->rotation = r;
        return "";
      }
    }
    if (l == 0) return "";
    return first_mismatch.empty() ? std::string(name) + ": no rotation matches" : first_mismatch;
  }

  // The area tolerance a matched chain contributes: each crossing's bound times the length of
  // the chord through it, scaled by 2^-2e (area_scale) so that products of two lengths at
  // |coordinates| up to 2^1023 stay finite.
  double AreaTolerance(const std::vector<Vec3>& list, const Chain& chain) const {
    const std::size_t l = chain.slots.size();
    const auto crossing_at = [&](std::size_t p) {
      return chain.slots[(p + chain.rotation) % l].crossing;
    };
    const auto beta_norm = [&](std::size_t p) {
      return crossing_at(p) ? Norm(chain.bounds[p].beta) : 0.0;
    };
    double tol = 0.0;
    for (std::size_t p = 0; p < l; ++p) {
      if (!crossing_at(p)) continue;
      const std::size_t pp = (p + l - 1) % l, pn = (p + 1) % l;
      tol += (Norm(chain.bounds[p].beta) * area_scale) *
             ((Norm(list[pn] - list[pp]) + beta_norm(pp) + beta_norm(pn)) * area_scale);
    }
    return tol;
  }
};

}  // namespace

SplitCheck CheckSplitAgainstCgal(std::span<const Vec3> polygon, const Vec3& p0, const Vec3& p1,
                                 const Vec3& p2, const hemisphere::PlaneSplit& ours) {
  SplitCheck out;
  const std::string inputs = " [polygon " + Format(polygon) + ", plane " + Format(p0) + ", " +
                             Format(p1) + ", " + Format(p2) + "]";
  const auto fail = [&](const std::string& what) {
    out.agrees = false;
    out.detail = what + inputs;
    return out;
  };
  if (!IsFinite(p0) || !IsFinite(p1) || !IsFinite(p2)) return fail("non-finite plane point");
  for (const Vec3& v : polygon) {
    if (!IsFinite(v)) return fail("non-finite polygon vertex");
  }
  SplitReference ref(polygon, p0, p1, p2);
  if (const std::string why = ref.ComputeSides(ours); !why.empty()) return fail(why);
  ref.ComputeBounds();

  // Each side's chain matched, its vector area (ours, and with the exact crossings) summed.
  RationalVec va_residual{Q(0), Q(0), Q(0)};  // VA2(front*) + VA2(back*)
  RationalVec va_ours{Q(0), Q(0), Q(0)};      // VA2(front) + VA2(back)
  double tol = 0.0;
  for (const int keep : {1, -1}) {
    const std::vector<Vec3>& list = keep > 0 ? ours.front : ours.back;
    SplitReference::Chain chain;
    if (const std::string why = ref.MatchChain(list, keep, &chain); !why.empty()) return fail(why);
    const std::size_t l = chain.slots.size();
    if (l == 0) continue;
    out.worst_error_over_bound = std::max(out.worst_error_over_bound, chain.worst);
    std::vector<RationalVec> chain_ours, chain_exact;
    for (std::size_t p = 0; p < l; ++p) {
      const bool crossing = chain.slots[(p + chain.rotation) % l].crossing;
      chain_ours.push_back(Exact(list[p]));
      chain_exact.push_back(crossing ? chain.bounds[p].exact : Exact(list[p]));
    }
    va_ours = Add(va_ours, TwiceVectorArea(chain_ours));
    va_residual = Add(va_residual, TwiceVectorArea(chain_exact));
    tol += ref.AreaTolerance(list, chain);
  }
  // R = VA2(front*) + VA2(back*) - VA2(polygon), exactly: the chords between the points on the
  // plane (vertices with side 0 and crossings) close a polygon of such points; with at most two
  // of them it is traversed back and forth and R = 0 (a self-check of the reference).
  std::vector<RationalVec> poly;
  for (const Vec3& v : polygon) poly.push_back(Exact(v));
  const RationalVec residual = Sub(va_residual, TwiceVectorArea(poly));
  const std::size_t on_plane = ref.crossings + static_cast<std::size_t>(std::count(
                                                   ref.side.begin(), ref.side.end(), Sign::Zero));
  if (on_plane <= 2 &&
      (SignOf(residual.x) != 0 || SignOf(residual.y) != 0 || SignOf(residual.z) != 0)) {
    return fail("internal: the exact split does not conserve the vector area");
  }
  // |VA2(front) + VA2(back) - VA2(polygon) - R| <= T (derivation above).
  RationalVec diff = Sub(va_ours, va_residual);
  const Q scale2 = Q(ref.area_scale) * Q(ref.area_scale);
  diff = RationalVec{diff.x * scale2, diff.y * scale2, diff.z * scale2};
  const double dn =
      Norm(Vec3(CGAL::to_double(diff.x), CGAL::to_double(diff.y), CGAL::to_double(diff.z)));
  tol = tol * (1.0 + 0x1p-20) + kTiny;
  if (!(dn <= tol)) {
    return fail("area: |VA(front) + VA(back) - VA(polygon) - R| = " + Format(dn / 2.0) +
                " > tolerance " + Format(tol / 2.0));
  }
  out.agrees = true;
  return out;
}

void ReleaseReferenceCaches() { mpfr_free_cache(); }

}  // namespace nusselt::verify
