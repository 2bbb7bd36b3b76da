// robust/src/constructions.cc — rounded constructions (see constructions.h).
#include "nusselt/robust/constructions.h"

#include <climits>
#include <cmath>
#include <initializer_list>

#include "double_double.h"

namespace nusselt::robust {
namespace {

using internal::dd::DD;

struct DDVec {
  DD x, y, z;
};

// Binary exponent of the largest |hi| (frexp convention), INT_MIN when all are zero or one is
// not finite (then nothing is scaled).
int MaxExponent(const DD* v, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i].hi)) return INT_MIN;
    m = std::fmax(m, std::fabs(v[i].hi));
  }
  if (m == 0.0) return INT_MIN;
  int e = 0;
  std::frexp(m, &e);
  return e;
}

// Multiplies every part by 2^-e (exact unless a low part falls below the normal range, where it
// is negligible against the largest value).
void ScaleDown(DD* v, int n, int e) {
  for (int i = 0; i < n; ++i) v[i] = DD{std::ldexp(v[i].hi, -e), std::ldexp(v[i].lo, -e)};
}

// Inputs are scaled by a power of two when their largest magnitude leaves [2^-kRange, 2^kRange],
// so products of two (and, in ImplicitDirection, of four) stay far from overflow and underflow.
constexpr int kRange = 120;

DDVec Normal(const Vec3& x, const GreatCircle& c) {
  namespace dd = internal::dd;
  if (c.is_plane()) {
    DD n[3] = {dd::FromDouble(c.n().x), dd::FromDouble(c.n().y), dd::FromDouble(c.n().z)};
    const int e = MaxExponent(n, 3);
    if (e != INT_MIN && (e > kRange || e < -kRange)) ScaleDown(n, 3, e);
    return {n[0], n[1], n[2]};
  }
  DD d[6] = {dd::Diff(c.a().x, x.x), dd::Diff(c.a().y, x.y), dd::Diff(c.a().z, x.z),
             dd::Diff(c.b().x, x.x), dd::Diff(c.b().y, x.y), dd::Diff(c.b().z, x.z)};
  const int e = MaxExponent(d, 6);
  if (e != INT_MIN && (e > kRange || e < -kRange)) ScaleDown(d, 6, e);
  const DD &ex = d[0], &ey = d[1], &ez = d[2], &fx = d[3], &fy = d[4], &fz = d[5];
  return {dd::Sub(dd::Mul(ey, fz), dd::Mul(ez, fy)), dd::Sub(dd::Mul(ez, fx), dd::Mul(ex, fz)),
          dd::Sub(dd::Mul(ex, fy), dd::Mul(ey, fx))};
}

inline double Round(const DD& v) { return v.hi + v.lo; }

}  // namespace

Vec3 CircleNormal(const Vec3& x, const GreatCircle& c) {
  const DDVec n = Normal(x, c);
  return Vec3(Round(n.x), Round(n.y), Round(n.z));
}

Vec3 ImplicitDirection(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2) {
  namespace dd = internal::dd;
  DDVec a = Normal(x, c1), b = Normal(x, c2);
  // A normal can be far smaller than its (scaled) inputs: an edge from a point 1e178 away to one
  // at distance 1 (the fuzz campaign: the cross product of two such normals underflowed to a
  // zero direction). Each normal far outside [2^-240, 2^240] is scaled by its own power of two.
  for (DDVec* v : {&a, &b}) {
    DD parts[3] = {v->x, v->y, v->z};
    const int e = MaxExponent(parts, 3);
    if (e != INT_MIN && (e > 2 * kRange || e < -2 * kRange)) {
      ScaleDown(parts, 3, e);
      *v = DDVec{parts[0], parts[1], parts[2]};
    }
  }
  return Vec3(Round(dd::Sub(dd::Mul(a.y, b.z), dd::Mul(a.z, b.y))),
              Round(dd::Sub(dd::Mul(a.z, b.x), dd::Mul(a.x, b.z))),
              Round(dd::Sub(dd::Mul(a.x, b.y), dd::Mul(a.y, b.x))));
}

}  // namespace nusselt::robust
