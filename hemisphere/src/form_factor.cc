// hemisphere/src/form_factor.cc — Lambert's formula (paper eq. 3) and solid angles of spherical
// polygons, evaluated from differences of the input directions; closed forms for rectangles.
//
// Notation as in the header: d_i the input directions, a_i = d_i / |d_i|, u_k = a_k - a_0,
// e_i = a_{i+1} - a_i. Every formula below is an identity in exact arithmetic; the comments say
// why each form is the accurate one.
#include "nusselt/hemisphere/form_factor.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "nusselt/robust/error.h"

namespace nusselt::hemisphere {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Polygons whose vertices all lie below this elevation (sine of it, as N . a) are also measured
// by the curtain sum (CurtainSum); a choice between two exact formulas, not a decision.
constexpr double kCurtainElevation = 0.25;

double Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
double MaxAbs(const Vec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }
using robust::IsFinite;
Vec3 Ldexp(const Vec3& v, int e) {
  return Vec3(std::ldexp(v.x, e), std::ldexp(v.y, e), std::ldexp(v.z, e));
}

// Euclidean length without overflow or premature underflow. In the usual range the plain
// formula is safe; outside it v is first scaled by a power of two (exact) so that its largest
// component lies in [0.5, 1). Relative error <= 2.5 eps (three products, two sums, one root).
double Length(const Vec3& v) {
  const double m = MaxAbs(v);
  if (m > 0x1p-450 && m < 0x1p450) return std::sqrt(Dot(v, v));
  if (m == 0.0) return 0.0;
  int e = 0;
  std::frexp(m, &e);
  const Vec3 s = Ldexp(v, -e);
  return std::ldexp(std::sqrt(Dot(s, s)), e);
}

// Neumaier's compensated sum: the result is as if summed in twice the precision, then rounded,
// so the error of a sum of n terms is <= 2 eps * sum |term| + eps |sum| (plus O(n eps^2)) instead
// of (n - 1) eps * sum |term|.
class Sum {
 public:
  void Add(double v) {
    const double t = s_ + v;
    c_ += std::fabs(s_) >= std::fabs(v) ? (s_ - t) + v : (v - t) + s_;
    s_ = t;
  }
  double Value() const { return s_ + c_; }

 private:
  double s_ = 0.0, c_ = 0.0;
};

// gamma - sin(gamma) for gamma in [0, pi), with relative error <= 2 eps below 1 (Taylor series
// gamma^3/6 - gamma^5/120 + ..., each term the previous times -gamma^2 / ((2k+2)(2k+3)); the
// omitted terms are below 1e-19 relative at gamma = 1) and <= 13 eps above (the direct
// difference cancels at most by (1 + sin 1) / (1 - sin 1) there).
double GammaMinusSin(double g) {
  if (g < 1.0) {
    const double g2 = g * g;
    double s = 1.0 - g2 / 420.0;
    s = 1.0 - g2 / 342.0 * s;
    s = 1.0 - g2 / 272.0 * s;
    s = 1.0 - g2 / 210.0 * s;
    s = 1.0 - g2 / 156.0 * s;
    s = 1.0 - g2 / 110.0 * s;
    s = 1.0 - g2 / 72.0 * s;
    s = 1.0 - g2 / 42.0 * s;
    s = 1.0 - g2 / 20.0 * s;
    return g * g2 / 6.0 * s;
  }
  return g - std::sin(g);
}

// One vertex of the polygon, after the common power-of-two scaling.
struct Dir {
  Vec3 p;    // the scaled direction
  double r;  // |p|
  Vec3 a;    // p / r, rounded (used only where an absolute error of eps is harmless)
};

// factor = 2^scale when that is a normal double (the product is then exact unless it is
// subnormal, exactly as with ldexp), else 0 and ldexp is used.
Dir MakeDir(const Vec3& d, int scale, double factor) {
  Dir v;
  v.p = factor != 0.0 ? d * factor : Ldexp(d, scale);
  v.r = Length(v.p);
  if (v.r == 0.0) {
    throw Error(ErrorCode::kDegenerateInput,
                "form factor: a vertex direction is the zero vector (vertex at the centre x)");
  }
  v.a = v.p / v.r;
  return v;
}

// The difference and the sum of two unit directions, from the input difference and sum, never
// from the rounded unit vectors (which carry an absolute error of eps, fatal for close or nearly
// antipodal directions):
//   a_j - a_i = (p_j - p_i)/r_j + a_i (r_i - r_j)/r_j = ((p_j - p_i) - a_i t) / r_j,
//   a_j + a_i = (p_j + p_i)/r_j + a_i (r_j - r_i)/r_j = ((p_j + p_i) + a_i t) / r_j,
//   t = r_j - r_i = (p_j - p_i) . (p_i + p_j) / (r_i + r_j),
// divided by the LONGER of the two directions (for r_i > r_j the roles swap), so that the one
// rounding per component of p_j -+ p_i is never amplified: the error of the difference is about
// 10 eps |p_j - p_i| / max(r_i, r_j) (at most 20 eps, proportionally less for close directions
// of similar length; the radial stretch kappa of the header relates it to |a_j - a_i|), and
// likewise for the sum.
struct DiffSum {
  Vec3 e;  // a_j - a_i
  Vec3 s;  // a_j + a_i
};
DiffSum UnitDiffSum(const Dir& i, const Dir& j) {
  const bool swap = i.r > j.r;
  const Dir& lo = swap ? j : i;  // the shorter direction
  const Dir& hi = swap ? i : j;  // the longer one, the divisor
  const Vec3 dp = hi.p - lo.p, sp = hi.p + lo.p;
  const double t = Dot(dp, sp) / (lo.r + hi.r);
  const Vec3 e = (dp - lo.a * t) / hi.r, s = (sp + lo.a * t) / hi.r;
  return {swap ? -e : e, s};
}
Vec3 UnitDifference(const Dir& i, const Dir& j) {  // the e of UnitDiffSum alone
  const bool swap = i.r > j.r;
  const Dir& lo = swap ? j : i;
  const Dir& hi = swap ? i : j;
  const Vec3 dp = hi.p - lo.p;
  const double t = Dot(dp, hi.p + lo.p) / (lo.r + hi.r);
  const Vec3 e = (dp - lo.a * t) / hi.r;
  return swap ? -e : e;
}

// u x v for the fan triangle (a_0, a_0 + u, a_0 + v) with third side e = v - u, as the cross
// product of its two shortest sides (u x v = u x e = v x e): the rounding error of a cross
// product is proportional to the product of its factors' lengths.
Vec3 TriangleCross(const Vec3& u, const Vec3& e, const Vec3& v, double uu, double ee, double vv) {
  if (vv >= uu && vv >= ee) return Cross(u, e);
  if (uu >= ee) return Cross(v, e);
  return Cross(u, v);
}

void Validate(std::span<const Vec3> d, const Vec3& n) {
  if (!IsFinite(n)) throw Error(ErrorCode::kNonFiniteInput, "form factor: normal is not finite");
  if (MaxAbs(n) == 0.0) throw Error(ErrorCode::kDegenerateInput, "form factor: zero normal");
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!IsFinite(d[i])) {
      throw Error(ErrorCode::kNonFiniteInput,
                  "form factor: direction " + std::to_string(i) + " is not finite");
    }
  }
}

// N . v with a relative error of a few eps however much the three products cancel: each product
// is split exactly by an FMA (an explicit call: the build's -ffp-contract=off only stops the
// compiler from inventing them) and the six parts summed compensated.
double AccurateDot(const Vec3& n, const Vec3& v) {
  Sum sum;
  for (int k = 0; k < 3; ++k) {
    const double p = n[k] * v[k];
    sum.Add(p);
    sum.Add(std::fma(n[k], v[k], -p));
  }
  return sum.Value();
}

// The 16 Gauss-Legendre nodes and weights on [-1, 1], computed once by Newton's iteration on
// P_16 (no table to mistype); accurate to a few eps.
struct GaussLegendre16 {
  double x[16], w[16];
  GaussLegendre16() {
    constexpr int kN = 16;
    for (int i = 0; i < kN; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (kN + 0.5)), dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int k = 2; k <= kN; ++k) {
          const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kN * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-17) break;
      }
      x[i] = z;
      w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

// int_{psi0}^{psi1} s^2 sin^2 psi / (c^2 + s^2 sin^2 psi) d psi (s = sin t, c = cos t), the
// curtain integrand, by composite 16-point Gauss-Legendre. Its poles nearest the real axis are
// at imaginary distance asinh(c / s); panels no wider than half of that make the rule's error
// about 4^-32 relative, for a positive integrand, so the sum has no cancellation. At most
// kPanels panels (nearly vertical circles over a wide azimuth are then less accurate).
double CurtainQuadrature(double s, double c, double psi0, double psi1) {
  static const GaussLegendre16 gl;
  constexpr int kPanels = 512;
  const double width = psi1 - psi0;
  const double reach = 0.5 * std::asinh(c / s);
  const int panels =
      reach > 0.0 ? std::clamp(static_cast<int>(std::ceil(width / reach)), 1, kPanels) : kPanels;
  const double h = width / panels;
  Sum sum;
  for (int k = 0; k < panels; ++k) {
    const double mid = psi0 + (k + 0.5) * h;
    for (int i = 0; i < 16; ++i) {
      const double sp = std::sin(mid + 0.5 * h * gl.x[i]);
      const double q = s * s * sp * sp;
      sum.Add(0.5 * h * gl.w[i] * q / (c * c + q));
    }
  }
  return sum.Value();
}

// 2 pi FF as a sum of curtains, for polygons near the horizon (header: "Polygons near the
// horizon"). The curtain of edge a -> b is the region between its arc and the horizon, bounded by
// the meridians through a and b; Lambert's formula on it has only the arc's term and the horizon
// arc's -phi (meridian arcs lie in planes through N), and the curtains of all edges add up to the
// polygon plus the horizon loop, whose term is -sum phi_i = -2 pi w (w the polygon's winding
// about N). So 2 pi FF = sum_i T_i + 2 pi w with
//   T_i = -int_{a -> b} sin^2(elevation) d(azimuth),
// which is O(h^2) for an edge within h of the horizon, where Lambert's own terms are O(1) and
// cancel. For an edge whose circle has unit normal n with cos t = N . n >= 0 (counter-clockwise
// about N; otherwise the edge is reversed and the integral negated), inclination t and ascending
// node m = N x n / |N x n|, the elevation e at azimuth psi from m satisfies tan e = tan t sin psi,
// and with delta = 1 - cos t = sin^2 t / (1 + cos t),
//   int sin^2 e d psi = delta psi - cos t atan(X(psi)),  X = delta sin psi cos psi /
//                                                            (1 - delta cos^2 psi),
// (from psi - cos t atan(tan psi / cos t), with psi - atan(tan psi / cos t) = -atan X; the right
// side is smooth for every psi). Every quantity that carries the answer is O(delta) and computed
// with a relative error of a few eps: the elevations z_i = N . a_i by AccurateDot, N x (a x b) =
// a z_b - b z_a from them, delta from sin t; the azimuths need only an absolute error of eps.
// *magnitude receives sum |T_i|, the scale of the absolute error (a few eps times it).
double CurtainSum(std::span<const Vec3> d, const Vec3& n_in, double* magnitude) {
  const std::size_t m = d.size();
  int ne = 0;
  std::frexp(MaxAbs(n_in), &ne);
  const Vec3 ns = Ldexp(n_in, -ne);  // exact: |N| in [0.5, 1.75), no product overflows
  const double nl = Length(ns);
  const Vec3 n = ns / nl;
  std::vector<Dir> a;
  std::vector<double> z(m);
  a.reserve(m);
  for (std::size_t i = 0; i < m; ++i) {
    a.push_back(MakeDir(d[i], 0, 1.0));
    // N . d / (|N| |d|): the dot product is accurate, the two divisions add 2 eps.
    z[i] = AccurateDot(ns, a[i].p) / nl / a[i].r;
  }
  Sum total, winding;
  double mag = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m;
    // a_i x a_j = (s x e) / 2 from the accurate difference e and sum s (UnitDiffSum): its error
    // is eps times its own length, so N . (a_i x a_j) and the inclination are accurate even for
    // a short edge on a nearly vertical circle, where they are tiny.
    const DiffSum es = UnitDiffSum(a[i], a[j]);
    Vec3 c = 0.5 * Cross(es.s, es.e);
    Vec3 e = es.e;
    Vec3 p = a[i].a;
    double zp = z[i], zq = z[j];
    const double nc = Dot(n, c);
    // Signed azimuth from a_i to a_j: atan2(N . (a x b), a_h . b_h), a_h . b_h = a . b - z_a z_b
    // with a . b = (|s|^2 - |e|^2) / 4.
    const double ab = 0.25 * (Dot(es.s, es.s) - Dot(es.e, es.e));
    const double phi = std::atan2(nc, ab - zp * zq);
    winding.Add(phi);
    double sign = -1.0;  // T = -integral
    if (nc < 0.0) {      // integrate along b -> a, counter-clockwise about N
      c = -c;
      e = -e;
      p = a[j].a;
      std::swap(zp, zq);
      sign = 1.0;
    }
    // N x (p x q) = p (N . q) - q (N . p) = p (z_q - z_p) - e z_p, with e = q - p.
    const Vec3 w = p * (zq - zp) - e * zp;
    const double lw = Length(w), lc = Length(c);
    if (!(lw > 0.0) || !(lc > 0.0)) continue;  // on the horizon (or a zero edge): T = 0
    const double sin_t = lw / lc;
    const double cos_t = std::fabs(nc) / lc;
    const double delta = sin_t * sin_t / (1.0 + cos_t);
    // Azimuth psi from the node nearer to p: the ascending one mu, or the descending one -mu
    // (X has period pi, so the integral is the same), so that psi near 0 keeps its relative
    // accuracy (psi near pi would carry an absolute error of ulp(pi), fatal on a short edge of a
    // nearly vertical circle, whose X swings over psi ~ cos t).
    Vec3 mu = w / lw;
    double node = 1.0;  // +1: from the ascending node, -1: from the descending one
    if (Dot(p, mu) < 0.0) mu = -mu, node = -1.0;
    const Vec3 nu = Cross(n, mu);  // 90 degrees further counter-clockwise
    double psi_p = std::atan2(Dot(p, nu), Dot(p, mu));
    // Near the node psi comes from p's accurate elevation instead (tan e = tan t sin psi, sign
    // by the node): the rounded p carries an absolute error of eps in psi, against which the
    // integrand of a nearly vertical circle changes over psi ~ cos t.
    const double tan_e = zp / std::sqrt((1.0 - zp) * (1.0 + zp));
    const double sin_psi = tan_e * cos_t / sin_t;
    if (std::fabs(sin_psi) < 0.5) psi_p = node * std::asin(sin_psi);
    const double psi_q = psi_p + std::fabs(phi);
    // 1 - delta cos^2 psi = sin^2 psi + cos t cos^2 psi (no cancellation when delta ~ 1); zero
    // only on a vertical circle (cos t = 0), whose atan terms are multiplied by 0.
    const auto x = [&](double psi) {
      const double sp = std::sin(psi), cp = std::cos(psi);
      const double den = sp * sp + cos_t * cp * cp;
      return den > 0.0 ? delta * sp * cp / den : 0.0;
    };
    // delta (psi_q - psi_p) - cos t (atan X(psi_q) - atan X(psi_p)).
    Sum integral;
    integral.Add(delta * std::fabs(phi));
    integral.Add(-cos_t * std::atan(x(psi_q)));
    integral.Add(cos_t * std::atan(x(psi_p)));
    double value = integral.Value();
    double scale = std::fabs(delta * phi) + 2.0 * std::fabs(cos_t * std::atan(x(psi_q)));
    // The closed form cancels where the integrand is small against delta (an edge near its
    // node: relative loss ~ (delta |phi| / value)); there the positive integrand is summed.
    if (16.0 * std::fabs(value) < std::fabs(delta * phi)) {
      value = CurtainQuadrature(sin_t, cos_t, psi_p, psi_q);
      scale = 4.0 * std::fabs(value);
    }
    const double t = sign * value;
    total.Add(t);
    // w = N x (p x q) errs by about eps max(|z_p|, |z_q|) (the elevations' difference and e z_p),
    // relative to |w|; delta, hence T, twice that: large for a short edge far above the horizon.
    mag += scale * (1.0 + std::max(std::fabs(zp), std::fabs(zq)) / lw);
  }
  const double w = std::nearbyint(winding.Value() / kTwoPi);
  total.Add(kTwoPi * w);
  *magnitude = mag + std::fabs(kTwoPi * w);
  return total.Value();
}

// Error bound of the header, to first order in eps (eps = 2^-53, every operation rounded to
// nearest, no FMA: the target is built with -ffp-contract=off).
//  - Each fan side u_k, e_k comes from UnitDiffSum with an error of about 10 eps |d_j - d_i| /
//    max(|d_i|, |d_j|) = 10 kappa_ij eps |a_j - a_i| (one rounding per component of the input
//    difference, t's dot product and division, the subtraction, the division by r_j, and the
//    rounded a_i and r_j, each with the magnitude it multiplies).
//  - The cross product of the two shortest sides p, q of a fan triangle then errs by
//    (10 kappa (|p| |q| + |q| |p|) + 2 |p| |q|) eps, the dot product with the rounded N by 3 more
//    |p| |q| eps; the compensated sum adds 2 eps per term. Altogether <= (25 kappa + 7) eps
//    |p| |q| per triangle.
//  - Per edge: c = (s x e)/2 and gamma = 2 atan2(|e|, |s|) carry relative errors of about
//    10 kappa eps (the factors) + 3 eps; gamma - sin gamma triples gamma's relative error and adds
//    2 eps (series) or 13 eps (direct, gamma >= 1); N . c / |c| adds 4 eps. Per edge
//    <= (30 kappa + 10) eps (gamma - sin gamma).
// Summing gives the header's (10 + 30 kappa) eps S / (2 pi); the tests measure at most
// 5 kappa eps S / (2 pi), the bound being a worst case over all roundings. The solid angle's
// bound follows the same way: atan2 of a numerator with the fan's error and a denominator >= 1
// (vertex apex) or >= |s|^2 / 2 (apex N) of relative error ~5 eps.
PolygonMeasure Evaluate(std::span<const Vec3> d_in, const Vec3& n_in, bool want_ff, bool want_sa) {
  Validate(d_in, n_in);
  const std::size_t m = d_in.size();
  if (m < 3) return {};
  // Directions whose magnitudes span more than 2^400: after the common scaling below the short
  // ones would lose their low bits (and their squares underflow), so each is first scaled by its
  // own power of two (only directions matter). Within that span nothing changes, and the
  // differences of nearby directions stay the inputs' (pinned by
  // verify/regressions/near-huge-close-lone-emitter-form-factor.json).
  std::vector<Vec3> rescaled;
  std::span<const Vec3> d = d_in;
  {
    int lo = INT_MAX, hi = INT_MIN;
    for (const Vec3& v : d_in) {
      int e = 0;
      std::frexp(MaxAbs(v), &e);
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    if (hi - lo > 400) {
      rescaled.reserve(m);
      for (const Vec3& v : d_in) {
        int e = 0;
        std::frexp(MaxAbs(v), &e);
        rescaled.push_back(Ldexp(v, -e));
      }
      d = rescaled;
    }
  }
  const Vec3 n = n_in / Length(n_in);

  // One common power of two for all directions (an exact scaling: differences and sums of the
  // scaled directions are those of the inputs, scaled) brings all magnitudes to at most 1.
  double big = 0.0;
  for (const Vec3& v : d) big = std::max(big, MaxAbs(v));
  int scale = 0;
  std::frexp(big, &scale);
  scale = -scale;
  const double factor = scale > -1000 && scale < 1000 ? std::ldexp(1.0, scale) : 0.0;

  Sum fan;      // N . sum_k u_k x u_{k+1}
  Sum arcs;     // sum_i (gamma_i - sin gamma_i) N . n_i
  Sum omega_v;  // solid angle, fan from a_0
  Sum omega_n;  // solid angle, fan from N
  double max_uu = 0.0;
  double lambert_scale = 0.0;  // sum of |terms| of fan and arcs: the scale of their error
  double max_z = -1.0;         // largest elevation N . a_i (rounded: it only picks a formula)

  // Edge i -> j with e = a_j - a_i, s = a_j + a_i (orthogonal, |e|^2 + |s|^2 = 4): the arc
  // correction of Lambert's formula and the triangle (N, a_i, a_j).
  auto edge = [&](const DiffSum& es, double ee) {
    // a_i x a_j = (s x e) / 2: a cross product of two accurate orthogonal vectors, so its
    // direction and its length sin(gamma) are accurate for every angle, near pi included.
    const Vec3 c = 0.5 * Cross(es.s, es.e);
    const double nc = Dot(n, c);
    const double ss = Dot(es.s, es.s);
    if (want_ff) {
      const double sc = Length(c);
      if (sc > 0.0) {
        const double gamma = 2.0 * std::atan2(std::sqrt(ee), std::sqrt(ss));
        const double term = GammaMinusSin(gamma) * (nc / sc);
        arcs.Add(term);
        lambert_scale += std::fabs(term);
      }
    }
    if (want_sa) {
      // Van Oosterom-Strackee with apex N: 1 + N.a_i + N.a_j + a_i.a_j = N.s + |s|^2 / 2 (as
      // 1 + a_i.a_j = |s|^2 / 2), a sum of non-negative terms in the hemisphere, positive unless
      // a_i, a_j are antipodal (excluded: edges are shorter than pi).
      omega_n.Add(2.0 * std::atan2(nc, Dot(n, es.s) + 0.5 * ss));
    }
  };

  const Dir d0 = MakeDir(d[0], scale, factor);
  max_z = Dot(n, d0.a);
  Dir prev = d0;
  Vec3 u_prev(0.0);  // u_{k-1}
  double uu_prev = 0.0;
  for (std::size_t k = 1; k < m; ++k) {
    const Dir cur = MakeDir(d[k], scale, factor);
    max_z = std::max(max_z, Dot(n, cur.a));
    const DiffSum es = UnitDiffSum(prev, cur);  // a_k -+ a_{k-1}
    const Vec3& e = es.e;
    const double ee = Dot(e, e);
    edge(es, ee);
    const Vec3 u = k == 1 ? e : UnitDifference(d0, cur);  // a_k - a_0
    const double uu = Dot(u, u);
    max_uu = std::max(max_uu, uu);
    if (k >= 2) {  // fan triangle (a_0, a_{k-1}, a_k)
      const Vec3 x = TriangleCross(u_prev, e, u, uu_prev, ee, uu);
      if (want_ff) {
        const double term = Dot(n, x);
        fan.Add(term);
        lambert_scale += std::fabs(term);
      }
      if (want_sa) {
        // det(a_0, a_{k-1}, a_k) = a_0 . (u_{k-1} x u_k); denominator
        // 1 + a_0.a_{k-1} + a_0.a_k + a_{k-1}.a_k = 4 - (|u_{k-1}|^2 + |u_k|^2 + |e|^2) / 2.
        omega_v.Add(2.0 * std::atan2(Dot(d0.a, x), 4.0 - 0.5 * (uu_prev + uu + ee)));
      }
    }
    prev = cur;
    u_prev = u;
    uu_prev = uu;
  }
  {  // closing edge m-1 -> 0
    const DiffSum es = UnitDiffSum(prev, d0);
    edge(es, Dot(es.e, es.e));
  }

  PolygonMeasure out;
  if (want_ff) {
    Sum total = fan;
    total.Add(arcs.Value());
    out.form_factor = total.Value() / kTwoPi;
    // Near the horizon Lambert's terms cancel (FF ~ h^2, terms O(1)); the curtain sum's terms
    // are O(h^2) themselves. Both are identities; the one with the smaller error scale is kept.
    if (max_z <= kCurtainElevation) {
      std::vector<Vec3> scaled;
      scaled.reserve(m);
      for (const Vec3& v : d) scaled.push_back(factor != 0.0 ? v * factor : Ldexp(v, scale));
      double curtain_scale = 0.0;
      const double curtain = CurtainSum(scaled, n_in, &curtain_scale);
      if (curtain_scale < lambert_scale) out.form_factor = curtain / kTwoPi;
    }
  }
  // Vertex apex while every diagonal from a_0 is shorter than 60 degrees (chord 1): the
  // denominators then stay >= 1 and no diagonal is near antipodal; otherwise apex N.
  if (want_sa) out.solid_angle = max_uu <= 1.0 ? omega_v.Value() : omega_n.Value();
  return out;
}

void CheckRectangle(double a, double b, double c, const char* what) {
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c)) {
    throw Error(ErrorCode::kNonFiniteInput, std::string(what) + ": non-finite size");
  }
  if (!(a >= 0.0) || !(b >= 0.0) || !(c > 0.0)) {
    throw Error(ErrorCode::kPrecondition,
                std::string(what) + ": needs sides a, b >= 0 and distance c > 0");
  }
}

// Scales a, b, c by one power of two so that the largest is in [0.5, 1): exact, and the form
// factor is scale invariant.
void ScaleTogether(double& a, double& b, double& c) {
  int e = 0;
  std::frexp(std::max({a, b, c}), &e);
  a = std::ldexp(a, -e);
  b = std::ldexp(b, -e);
  c = std::ldexp(c, -e);
}

}  // namespace

double FormFactor(std::span<const Vec3> d, const Vec3& n) {
  return Evaluate(d, n, true, false).form_factor;
}

double SolidAngle(std::span<const Vec3> d, const Vec3& n) {
  return Evaluate(d, n, false, true).solid_angle;
}

PolygonMeasure Measure(std::span<const Vec3> d, const Vec3& n) {
  return Evaluate(d, n, true, true);
}

double ParallelRectangleFormFactor(double a, double b, double c) {
  CheckRectangle(a, b, c, "ParallelRectangleFormFactor");
  ScaleTogether(a, b, c);
  // A / sqrt(1 + A^2) = a / hypot(a, c) and B / sqrt(1 + A^2) = b / hypot(a, c).
  const double ra = std::hypot(a, c), rb = std::hypot(b, c);
  return (a / ra * std::atan2(b, ra) + b / rb * std::atan2(a, rb)) / kTwoPi;
}

double PerpendicularRectangleFormFactor(double a, double b, double c) {
  CheckRectangle(a, b, c, "PerpendicularRectangleFormFactor");
  ScaleTogether(a, b, c);
  // atan(b/c) - (c/R) atan(b/R) = [atan(b/c) - atan(b/R)] + (1 - c/R) atan(b/R), with
  // atan(b/c) - atan(b/R) = atan2(b (R - c), c R + b^2) and R - c = a^2 / (R + c).
  const double r = std::hypot(a, c);
  const double r_minus_c = a / (r + c) * a;
  return (std::atan2(b * r_minus_c, c * r + b * b) + r_minus_c / r * std::atan2(b, r)) / kTwoPi;
}

}  // namespace nusselt::hemisphere
