// robust/src/exact_gmp.cc — the GMP exact stage, for inputs outside the expansion-safe range
// (huge, tiny or subnormal coordinates, mixed scales).
//
// Every predicate is a homogeneous polynomial in its inputs (each group of inputs — points and
// the centre, plane normals — enters homogeneously), so multiplying all inputs by one power of
// two 2^-e0 multiplies the value by a positive factor and keeps its sign. With e0 the smallest
// exponent of a lowest mantissa bit among the nonzero inputs, every scaled input is an integer,
// converted to GMP without rounding; the polynomial is then evaluated in integers.
#include <gmpxx.h>

#include <climits>
#include <cmath>

#include "stages.h"
#include "triage_inline.h"

namespace nusselt::robust::internal {
namespace {

class Scaler {
 public:
  void Note(double v) {
    if (v == 0.0) return;
    int e;
    std::frexp(v, &e);  // v = f 2^e, 0.5 <= |f| < 1, so v = (f 2^53) 2^(e-53)
    if (e - 53 < e0_) e0_ = e - 53;
  }
  void Note(const Vec3& v) {
    Note(v.x);
    Note(v.y);
    Note(v.z);
  }
  void Note(const GreatCircle& c) {
    if (c.is_plane()) {
      Note(c.n());
    } else {
      Note(c.a());
      Note(c.b());
    }
  }

  // v * 2^-e0 as an integer (exact).
  mpz_class Z(double v) const {
    if (v == 0.0) return mpz_class(0);
    int e;
    const double f = std::frexp(v, &e);
    mpz_class z(std::ldexp(f, 53));  // an integer below 2^53 in magnitude: exact
    mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(e - 53 - e0_));
    return z;
  }

 private:
  int e0_ = INT_MAX;
};

struct ZVec {
  mpz_class x, y, z;
};

ZVec Z(const Scaler& s, const Vec3& v) { return {s.Z(v.x), s.Z(v.y), s.Z(v.z)}; }
ZVec Sub(const ZVec& a, const ZVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
ZVec Cross(const ZVec& a, const ZVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
mpz_class Dot(const ZVec& a, const ZVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

ZVec Normal(const Scaler& s, const ZVec& zx, const GreatCircle& c) {
  if (c.is_plane()) return Z(s, c.n());
  return Cross(Sub(Z(s, c.a()), zx), Sub(Z(s, c.b()), zx));
}

inline Sign SignOf(const mpz_class& v) { return static_cast<Sign>(sgn(v)); }

}  // namespace

Sign OrientGmp(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  Scaler s;
  s.Note(x), s.Note(a), s.Note(b), s.Note(c);
  const ZVec zx = Z(s, x);
  const ZVec d = Sub(Z(s, a), zx), e = Sub(Z(s, b), zx), f = Sub(Z(s, c), zx);
  return SignOf(Dot(d, Cross(e, f)));
}

Sign PlaneSideGmp(const Vec3& x, const Vec3& n, const Vec3& v) {
  Scaler s;
  s.Note(x), s.Note(n), s.Note(v);
  return SignOf(Dot(Z(s, n), Sub(Z(s, v), Z(s, x))));
}

Sign ImplicitSideGmp(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                     const GreatCircle& c3) {
  Scaler s;
  s.Note(x), s.Note(c1), s.Note(c2), s.Note(c3);
  const ZVec zx = Z(s, x);
  const GreatCircle *e, *o2, *o3;
  int sign;
  if (!triage::EdgeFirst(c1, c2, c3, e, o2, o3, sign)) {
    return SignOf(Dot(Z(s, c1.n()), Cross(Z(s, c2.n()), Z(s, c3.n()))));
  }
  // det(n1, n2, n3) = L2(A) L3(B) - L2(B) L3(A) (see predicates.h).
  const ZVec za = Sub(Z(s, e->a()), zx), zb = Sub(Z(s, e->b()), zx);
  const ZVec n2 = Normal(s, zx, *o2), n3 = Normal(s, zx, *o3);
  const mpz_class d = Dot(n2, za) * Dot(n3, zb) - Dot(n2, zb) * Dot(n3, za);
  return static_cast<Sign>(sign * sgn(d));
}

}  // namespace nusselt::robust::internal
