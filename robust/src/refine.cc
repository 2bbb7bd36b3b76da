// robust/src/refine.cc — the refine stage: a second filter in double-word arithmetic.
//
// Nearly degenerate inputs (a point a few ulps off a plane, a circle a few ulps off an implicit
// point) defeat the double triage, whose error is ~u times the permanent, but their true value
// is still far above the u^2 level. This stage evaluates the same polynomial with exact
// differences and double-word products and sums (double_double.h), with the error bound
// ((1 + 8u^2)^k - 1) P <= 64 u^2 Pc = 2^-100 Pc, where k <= 7 is the depth of the evaluation tree
// (see below), P the permanent in the exact differences and Pc the permanent computed in double
// from the rounded differences (P <= Pc (1 + 20u), far inside the slack from 57u^2 to 64u^2).
// It is certain when the double-word result exceeds twice the bound. Only exact zeros and values
// within ~1e-30 relative are left to the expansion stage.
//
// Precondition of both functions: the inputs are expansion-safe (stages.h), so that no
// double-word operation underflows or overflows.
#include <cmath>

#include "double_double.h"
#include "stages.h"
#include "triage_inline.h"

namespace nusselt::robust::internal {
namespace {

using dd::DD;

constexpr double kRefineErr = 0x1p-100;  // 64 u^2

struct DDVec {
  DD x, y, z;
};

inline DDVec DiffV(const Vec3& a, const Vec3& b) {
  return {dd::Diff(a.x, b.x), dd::Diff(a.y, b.y), dd::Diff(a.z, b.z)};
}

// Normal of a circle in double-word plus, per component, the sum of the absolute values of its
// monomials (in double). Depth: edge components are e_j f_k - e_k f_j (2 operations).
struct DDNormal {
  DD c[3];
  double m[3];
};

DDNormal Normal(const Vec3& x, const GreatCircle& c) {
  DDNormal r;
  if (c.is_plane()) {
    const Vec3& n = c.n();
    r.c[0] = dd::FromDouble(n.x), r.c[1] = dd::FromDouble(n.y), r.c[2] = dd::FromDouble(n.z);
    r.m[0] = std::fabs(n.x), r.m[1] = std::fabs(n.y), r.m[2] = std::fabs(n.z);
    return r;
  }
  const DDVec e = DiffV(c.a(), x), f = DiffV(c.b(), x);
  r.c[0] = dd::Sub(dd::Mul(e.y, f.z), dd::Mul(e.z, f.y));
  r.c[1] = dd::Sub(dd::Mul(e.z, f.x), dd::Mul(e.x, f.z));
  r.c[2] = dd::Sub(dd::Mul(e.x, f.y), dd::Mul(e.y, f.x));
  r.m[0] = std::fabs(e.y.hi * f.z.hi) + std::fabs(e.z.hi * f.y.hi);
  r.m[1] = std::fabs(e.z.hi * f.x.hi) + std::fabs(e.x.hi * f.z.hi);
  r.m[2] = std::fabs(e.x.hi * f.y.hi) + std::fabs(e.y.hi * f.x.hi);
  return r;
}

// d . n (3 more levels: product, two sums) and its permanent.
struct DDValue {
  DD v;
  double perm;
};

DDValue Dot(const DDVec& d, const DDNormal& n) {
  const DD s = dd::Add(dd::Add(dd::Mul(d.x, n.c[0]), dd::Mul(d.y, n.c[1])), dd::Mul(d.z, n.c[2]));
  const double perm =
      (std::fabs(d.x.hi) * n.m[0] + std::fabs(d.y.hi) * n.m[1]) + std::fabs(d.z.hi) * n.m[2];
  return {s, perm};
}

inline std::optional<Sign> Decide(const DD& v, double perm) {
  const double bound = kRefineErr * perm;
  if (std::fabs(v.hi) > 2.0 * bound) return v.hi > 0.0 ? Sign::Positive : Sign::Negative;
  return std::nullopt;
}

}  // namespace

std::optional<Sign> OrientRefine(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  // det(a - x, b - x, c - x) = (a - x) . ((b - x) x (c - x)): depth 5.
  const DDValue r = Dot(DiffV(a, x), Normal(x, GreatCircle::Edge(b, c)));
  return Decide(r.v, r.perm);
}

std::optional<Sign> ImplicitSideRefine(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                                       const GreatCircle& c3) {
  const GreatCircle *e, *o2, *o3;
  int sign;
  if (!triage::EdgeFirst(c1, c2, c3, e, o2, o3, sign)) {
    return OrientRefine(Vec3(0.0), c1.n(), c2.n(), c3.n());
  }
  // L2(A) L3(B) - L2(B) L3(A): depth 5 + 2 = 7.
  const DDVec da = DiffV(e->a(), x), db = DiffV(e->b(), x);
  const DDNormal n2 = Normal(x, *o2), n3 = Normal(x, *o3);
  const DDValue l2a = Dot(da, n2), l3b = Dot(db, n3), l2b = Dot(db, n2), l3a = Dot(da, n3);
  const DD d = dd::Sub(dd::Mul(l2a.v, l3b.v), dd::Mul(l2b.v, l3a.v));
  const double perm = l2a.perm * l3b.perm + l2b.perm * l3a.perm;
  const std::optional<Sign> s = Decide(d, perm);
  if (!s) return std::nullopt;
  return sign < 0 ? -*s : *s;
}

}  // namespace nusselt::robust::internal
