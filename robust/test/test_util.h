// robust/test/test_util.h — helpers shared by the robust unit tests: a seeded generator and
// exact rational evaluation of the predicate polynomials with GMP (independent of the library's
// stages: plain textbook formulas on mpq_class).
#pragma once

#include <gmpxx.h>

#include <cmath>
#include <cstdint>

#include "nusselt/robust/predicates.h"
#include "nusselt/test_support/split_mix.h"

namespace nusselt::robust::testing {

// The tests' random stream (test_support/split_mix.h) with the point helpers they use.
class Rng : public test_support::SplitMix64 {
 public:
  explicit Rng(std::uint64_t seed) : SplitMix64(seed) {}
  Vec3 Point() { return Vec3(Sym(), Sym(), Sym()); }
  Vec3 IntPoint(int lo, int hi) { return Vec3(Int(lo, hi), Int(lo, hi), Int(lo, hi)); }
  // v moved by up to k ulps per coordinate.
  Vec3 Ulps(const Vec3& v, int k) { return Vec3(Ulp(v.x, k), Ulp(v.y, k), Ulp(v.z, k)); }
  double Ulp(double v, int k) {
    const int steps = Int(-k, k);
    for (int i = 0; i < std::abs(steps); ++i)
      v = std::nextafter(v, steps > 0 ? INFINITY : -INFINITY);
    return v;
  }
};

struct QVec {
  mpq_class x, y, z;
};
inline QVec Q(const Vec3& v) { return {mpq_class(v.x), mpq_class(v.y), mpq_class(v.z)}; }
inline QVec Sub(const QVec& a, const QVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline QVec Cross(const QVec& a, const QVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline mpq_class Dot(const QVec& a, const QVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

inline mpq_class OrientValue(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const QVec qx = Q(x);
  return Dot(Cross(Sub(Q(a), qx), Sub(Q(b), qx)), Sub(Q(c), qx));
}
inline mpq_class PlaneSideValue(const Vec3& x, const Vec3& n, const Vec3& v) {
  return Dot(Q(n), Sub(Q(v), Q(x)));
}
inline QVec NormalQ(const Vec3& x, const GreatCircle& c) {
  if (c.is_plane()) return Q(c.n());
  return Cross(Sub(Q(c.a()), Q(x)), Sub(Q(c.b()), Q(x)));
}
inline mpq_class ImplicitSideValue(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                                   const GreatCircle& c3) {
  return Dot(Cross(NormalQ(x, c1), NormalQ(x, c2)), NormalQ(x, c3));
}
inline Sign SignOfQ(const mpq_class& v) { return static_cast<Sign>(sgn(v)); }

}  // namespace nusselt::robust::testing
