// robust/src/constructions.cc — rounded constructions (see constructions.h).
#include "nusselt/robust/constructions.h"

#include <climits>
#include <cmath>
#include <initializer_list>

#include <gmpxx.h>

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

// The circle's normal in double-word arithmetic. *accurate is false when it cancelled so far
// that its rounding to doubles would not be accurate to about one ulp: the products are accurate
// to about 2^-103 of the largest one, so a normal below 2^-48 of it (a circle through two points
// whose directions from x differ by less than about 2^-48, such as two points an ulp apart) is
// recomputed exactly (pinned by Constructions.CircleThroughPointsAnUlpApart in
// robust/test/constructions_test.cc).
DDVec Normal(const Vec3& x, const GreatCircle& c, bool* accurate = nullptr, int* scaled = nullptr) {
  namespace dd = internal::dd;
  if (accurate) *accurate = true;
  if (scaled) *scaled = 0;
  if (c.is_plane()) {
    DD n[3] = {dd::FromDouble(c.n().x), dd::FromDouble(c.n().y), dd::FromDouble(c.n().z)};
    const int e = MaxExponent(n, 3);
    if (e != INT_MIN && (e > kRange || e < -kRange)) ScaleDown(n, 3, e);
    return {n[0], n[1], n[2]};
  }
  DD d[6] = {dd::Diff(c.a().x, x.x), dd::Diff(c.a().y, x.y), dd::Diff(c.a().z, x.z),
             dd::Diff(c.b().x, x.x), dd::Diff(c.b().y, x.y), dd::Diff(c.b().z, x.z)};
  const int e = MaxExponent(d, 6);
  if (e != INT_MIN && (e > kRange || e < -kRange)) {
    ScaleDown(d, 6, e);
    if (scaled) *scaled = e;
  }
  const DD &ex = d[0], &ey = d[1], &ez = d[2], &fx = d[3], &fy = d[4], &fz = d[5];
  const DDVec n{dd::Sub(dd::Mul(ey, fz), dd::Mul(ez, fy)),
                dd::Sub(dd::Mul(ez, fx), dd::Mul(ex, fz)),
                dd::Sub(dd::Mul(ex, fy), dd::Mul(ey, fx))};
  if (accurate) {
    const auto max3 = [](double u, double v, double w) {
      return std::fmax(std::fabs(u), std::fmax(std::fabs(v), std::fabs(w)));
    };
    const double em = max3(ex.hi, ey.hi, ez.hi), fm = max3(fx.hi, fy.hi, fz.hi);
    const double nm = max3(n.x.hi, n.y.hi, n.z.hi);
    *accurate = !(em > 0.0 && fm > 0.0) || nm > 0x1p-48 * em * fm;
  }
  return n;
}

inline double Round(const DD& v) { return v.hi + v.lo; }

// An exact rational vector scaled by the power of two nearest its largest component and rounded
// per component (zero stays zero).
Vec3 RoundScaled(const mpq_class& dx, const mpq_class& dy, const mpq_class& dz) {
  mpq_class m = abs(dx);
  if (abs(dy) > m) m = abs(dy);
  if (abs(dz) > m) m = abs(dz);
  if (m == 0) return Vec3(0.0);
  const double md = m.get_d();
  int e = 0;
  if (md > 0.0 && std::isfinite(md)) {
    std::frexp(md, &e);
  } else {
    e = static_cast<int>(mpz_sizeinbase(m.get_num_mpz_t(), 2)) -
        static_cast<int>(mpz_sizeinbase(m.get_den_mpz_t(), 2));
  }
  mpz_class p2;
  mpz_ui_pow_ui(p2.get_mpz_t(), 2, static_cast<unsigned long>(e < 0 ? -e : e));
  const mpq_class scale = e > 0 ? mpq_class(1) / mpq_class(p2) : mpq_class(p2);
  return Vec3(mpq_class(dx * scale).get_d(), mpq_class(dy * scale).get_d(),
              mpq_class(dz * scale).get_d());
}

// The implicit direction in exact rationals (every double is one), scaled by a power of two and
// rounded per component: the fallback when the double-word cross product of the two normals has
// cancelled below its error (nearly coincident circles, whose rounded cross product can be the
// zero vector).
Vec3 ExactImplicitDirection(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2) {
  struct QVec {
    mpq_class x, y, z;
  };
  const auto q = [](double v) { return mpq_class(v); };
  const auto cross = [](const QVec& a, const QVec& b) {
    return QVec{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  };
  const auto normal = [&](const GreatCircle& c) {
    if (c.is_plane()) return QVec{q(c.n().x), q(c.n().y), q(c.n().z)};
    const QVec a{q(c.a().x) - q(x.x), q(c.a().y) - q(x.y), q(c.a().z) - q(x.z)};
    const QVec b{q(c.b().x) - q(x.x), q(c.b().y) - q(x.y), q(c.b().z) - q(x.z)};
    return cross(a, b);
  };
  const QVec d = cross(normal(c1), normal(c2));
  return RoundScaled(d.x, d.y, d.z);
}

}  // namespace

Vec3 CircleNormal(const Vec3& x, const GreatCircle& c) {
  bool accurate = true;
  int scaled = 0;
  const DDVec n = Normal(x, c, &accurate, &scaled);
  if (accurate) return Vec3(Round(n.x), Round(n.y), Round(n.z));
  // Cancelled (see Normal): the same vector (the inputs' differences times the same 2^-scaled)
  // in exact rationals, rounded once per component.
  const auto q = [&](double v, double o) {
    mpq_class r = mpq_class(v) - mpq_class(o);
    if (scaled > 0) r /= mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(scaled));
    if (scaled < 0) r *= mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(-scaled));
    return r;
  };
  const mpq_class ax = q(c.a().x, x.x), ay = q(c.a().y, x.y), az = q(c.a().z, x.z);
  const mpq_class bx = q(c.b().x, x.x), by = q(c.b().y, x.y), bz = q(c.b().z, x.z);
  return Vec3(mpq_class(ay * bz - az * by).get_d(), mpq_class(az * bx - ax * bz).get_d(),
              mpq_class(ax * by - ay * bx).get_d());
}

Vec3 ImplicitDirection(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2) {
  namespace dd = internal::dd;
  bool accurate1 = true, accurate2 = true;
  DDVec a = Normal(x, c1, &accurate1), b = Normal(x, c2, &accurate2);
  if (!accurate1 || !accurate2) return ExactImplicitDirection(x, c1, c2);
  // A normal can be far smaller than its (scaled) inputs (an edge from a point 1e178 away to one
  // at distance 1), and the cross product of two such normals must not underflow to a zero
  // direction: each normal far outside [2^-240, 2^240] is scaled by its own power of two (pinned
  // by verify/regressions/near-huge-close-order.json).
  for (DDVec* v : {&a, &b}) {
    DD parts[3] = {v->x, v->y, v->z};
    const int e = MaxExponent(parts, 3);
    if (e != INT_MIN && (e > 2 * kRange || e < -2 * kRange)) {
      ScaleDown(parts, 3, e);
      *v = DDVec{parts[0], parts[1], parts[2]};
    }
  }
  const Vec3 d(Round(dd::Sub(dd::Mul(a.y, b.z), dd::Mul(a.z, b.y))),
               Round(dd::Sub(dd::Mul(a.z, b.x), dd::Mul(a.x, b.z))),
               Round(dd::Sub(dd::Mul(a.x, b.y), dd::Mul(a.y, b.x))));
  // Cancellation check: the double-word products are accurate to about 2^-100 of the largest
  // monomial; a result below 2^-47 of it (or zero) would keep fewer than 53 bits: recomputed
  // exactly.
  const double am = std::fmax(std::fabs(a.x.hi), std::fmax(std::fabs(a.y.hi), std::fabs(a.z.hi)));
  const double bm = std::fmax(std::fabs(b.x.hi), std::fmax(std::fabs(b.y.hi), std::fabs(b.z.hi)));
  const double dm = std::fmax(std::fabs(d.x), std::fmax(std::fabs(d.y), std::fabs(d.z)));
  if (std::isfinite(am) && std::isfinite(bm) && am > 0.0 && bm > 0.0 && !(dm > 0x1p-47 * am * bm)) {
    return ExactImplicitDirection(x, c1, c2);
  }
  return d;
}

}  // namespace nusselt::robust
