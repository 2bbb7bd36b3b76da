// robust/test/constructions_test.cc — rounded constructions against exact rationals.
#include "nusselt/robust/constructions.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace nusselt::robust {
namespace {

using testing::Rng;

// |computed - exact| per component, relative to the largest exact component.
double RelativeError(const Vec3& got, const testing::QVec& want) {
  const mpq_class w[3] = {want.x, want.y, want.z};
  const double g[3] = {got.x, got.y, got.z};
  mpq_class m = 0, e = 0;
  for (int i = 0; i < 3; ++i) {
    if (abs(w[i]) > m) m = abs(w[i]);
    const mpq_class d = abs(mpq_class(g[i]) - w[i]);
    if (d > e) e = d;
  }
  return m == 0 ? (e == 0 ? 0.0 : INFINITY) : mpq_class(e / m).get_d();
}

TEST(Constructions, ImplicitDirectionIsAccurate) {
  Rng rng(31);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 x = rng.Point();
    const GreatCircle c1 = GreatCircle::Edge(rng.Point(), rng.Point());
    const GreatCircle c2 =
        i % 3 ? GreatCircle::Edge(rng.Point(), rng.Point()) : GreatCircle::Plane(rng.Point());
    const testing::QVec exact = testing::Cross(testing::NormalQ(x, c1), testing::NormalQ(x, c2));
    worst = std::max(worst, RelativeError(ImplicitDirection(x, c1, c2), exact));
    ASSERT_LT(RelativeError(CircleNormal(x, c1), testing::NormalQ(x, c1)), 1.2e-16) << i;
  }
  // One rounding of the largest component plus the double-word error relative to it.
  EXPECT_LT(worst, 1e-15);
  std::printf("ImplicitDirection: worst relative error %.3g\n", worst);
}

// The same for a result that is the exact vector times an unknown positive factor: both are
// divided by their largest component first (exactly, in rationals), so only the direction counts.
double DirectionError(const Vec3& got, const testing::QVec& want) {
  const mpq_class w[3] = {want.x, want.y, want.z};
  const mpq_class g[3] = {mpq_class(got.x), mpq_class(got.y), mpq_class(got.z)};
  int iw = 0, ig = 0;
  for (int i = 1; i < 3; ++i) {
    if (abs(w[i]) > abs(w[iw])) iw = i;
    if (abs(g[i]) > abs(g[ig])) ig = i;
  }
  if (w[iw] == 0 || g[ig] == 0) return w[iw] == g[ig] ? 0.0 : INFINITY;
  mpq_class e = 0;
  for (int i = 0; i < 3; ++i) {
    const mpq_class d = abs(g[i] / abs(g[ig]) - w[i] / abs(w[iw]));
    if (d > e) e = d;
  }
  return e.get_d();
}

// Far outside [2^-120, 2^120] the inputs are scaled by a power of two first: the directions keep
// the in-range accuracy (and never overflow to infinity or underflow to zero), for differences
// from 2^-1000 to 2^1000 (at 2^+-600 an unscaled evaluation gives zero or infinite directions).
TEST(Constructions, ExtremeScalesKeepTheDirection) {
  Rng rng(77);
  double worst = 0;
  for (int i = 0; i < 6000; ++i) {
    const int k = (i % 2 ? 1 : -1) * (130 + (i * 37) % 870);
    const auto p = [&] {
      const Vec3 q = rng.Point();
      return Vec3(std::ldexp(q.x, k), std::ldexp(q.y, k), std::ldexp(q.z, k));
    };
    const Vec3 x = p();
    const GreatCircle c1 = GreatCircle::Edge(p(), p());
    const GreatCircle c2 = i % 3 ? GreatCircle::Edge(p(), p()) : GreatCircle::Plane(p());
    const testing::QVec exact = testing::Cross(testing::NormalQ(x, c1), testing::NormalQ(x, c2));
    const Vec3 d = ImplicitDirection(x, c1, c2);
    const Vec3 n = CircleNormal(x, c1);
    ASSERT_TRUE(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z)) << i << " k " << k;
    ASSERT_NE(d, Vec3(0.0)) << i << " k " << k;
    ASSERT_LT(DirectionError(n, testing::NormalQ(x, c1)), 2.5e-16) << i << " k " << k;
    worst = std::max(worst, DirectionError(d, exact));
  }
  EXPECT_LT(worst, 2e-15);
  std::printf("ImplicitDirection at extreme scales: worst direction error %.3g\n", worst);
}

// Nearly coincident circles (two split edges a few ulps apart, 1e170 away): the double-word
// cross product of the normals cancels to zero; the exact fallback gives the direction.
TEST(Constructions, NearlyCoincidentCirclesFallBackToExact) {
  const Vec3 x(0.75, 4.0, 0.625);
  const GreatCircle c1 =
      GreatCircle::Edge(Vec3(1.6102239679238576e+170, 0, 6.4408958716954302e+170),
                        Vec3(0, -4.8306719037715729e+170, 9.6613438075431459e+170));
  const GreatCircle c3 =
      GreatCircle::Edge(Vec3(0, -2.4153359518857865e+170, 4.8306719037715729e+170),
                        Vec3(1.6102239679238578e+170, 0, 6.4408958716954313e+170));
  const testing::QVec exact = testing::Cross(testing::NormalQ(x, c1), testing::NormalQ(x, c3));
  const Vec3 d = ImplicitDirection(x, c1, c3);
  ASSERT_NE(d, Vec3(0.0));
  EXPECT_LT(DirectionError(d, exact), 1e-15);
  // And a generic family: c2 is c1 with one endpoint moved by k ulps.
  Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    const Vec3 xx = rng.Point(), a = rng.Point(), b = rng.Point();
    Vec3 b2 = b;
    for (int k = 0; k <= i % 4; ++k) b2.y = std::nextafter(b2.y, 2.0);
    const GreatCircle e1 = GreatCircle::Edge(a, b), e2 = GreatCircle::Edge(a, b2);
    const testing::QVec q = testing::Cross(testing::NormalQ(xx, e1), testing::NormalQ(xx, e2));
    if (q.x == 0 && q.y == 0 && q.z == 0) continue;
    EXPECT_LT(DirectionError(ImplicitDirection(xx, e1, e2), q), 1e-15) << i;
  }
}

// Circles that differ by subnormal amounts: points on the plane z = 0 (x on it or not) whose zero
// z coordinates are moved by a few units of 2^-1074 ... 2^-850, at unit scale and at scales
// 2^121 ... 2^260 where the differences are scaled down first (constructions.h), so two circles'
// normals differ only in components made of tiny products and their crossing is placed only by
// those. The cancellation checks send these to the exact fallback: both constructions keep the
// in-range accuracy (the fuzz campaign's near class draws such offsets).
TEST(Constructions, CirclesDifferingBySubnormalAmounts) {
  Rng rng(41);
  const auto nudge = [&](double v) {
    return v != 0.0 ? v : std::ldexp(static_cast<double>(rng.Int(-3, 3)), rng.Int(-1074, -850));
  };
  double scale = 1.0;
  const auto flat = [&] { return Vec3(rng.Sym() * scale, rng.Sym() * scale, 0.0); };
  double worst = 0;
  for (int i = 0; i < 4000; ++i) {
    scale = std::ldexp(1.0, (i / 4) % 4 == 0 ? 2 : rng.Int(121, 260));
    const Vec3 x = i % 2 ? Vec3(rng.Sym() * scale, rng.Sym() * scale, 0.0) : rng.Point() * scale;
    const auto moved = [&](const Vec3& p) {
      return Vec3(p.x, p.y, rng.Int(0, 1) ? nudge(p.z) : p.z);
    };
    const GreatCircle c1 = GreatCircle::Edge(moved(flat()), moved(flat()));
    const GreatCircle c2 = i % 5 == 0 ? GreatCircle::Plane(Vec3(nudge(0.0), nudge(0.0), 1.0))
                                      : GreatCircle::Edge(moved(flat()), moved(flat()));
    const testing::QVec exact = testing::Cross(testing::NormalQ(x, c1), testing::NormalQ(x, c2));
    if (exact.x == 0 && exact.y == 0 && exact.z == 0) continue;
    const double e = DirectionError(ImplicitDirection(x, c1, c2), exact);
    worst = std::max(worst, e);
    EXPECT_LT(e, 1e-15) << i;
    EXPECT_LT(DirectionError(CircleNormal(x, c1), testing::NormalQ(x, c1)), 1e-15) << i;
  }
  std::printf("subnormal offsets: worst direction error %.3g\n", worst);
}

// A circle through two points whose directions from x differ by an ulp or two: its normal is
// about 2^-106 of the products it is made of, below double-word accuracy, so a double-word
// evaluation can round it to zero (a fragment vertex with a zero direction). CircleNormal and
// ImplicitDirection then recompute exactly.
TEST(Constructions, CircleThroughPointsAnUlpApart) {
  const Vec3 x(0x1.0c6f7a0b5ed8bp-20, 0x1.ep+1, 0x1.fffffffffffffp+1);
  const GreatCircle tiny =
      GreatCircle::Edge(Vec3(2.875, 0x1.5800000000002p+2, 0x1.5c47711dc4765p-52),
                        Vec3(2.875, 0x1.5800000000002p+2, 0x1.5c47711dc4764p-52));
  const GreatCircle other = GreatCircle::Edge(Vec3(0x1.6fffffffffffep+1, 2.6875, 0),
                                              Vec3(2.875, 0x1.5800000000003p+2, 0));
  EXPECT_LT(RelativeError(CircleNormal(x, tiny), testing::NormalQ(x, tiny)), 1.2e-16);
  const testing::QVec exact = testing::Cross(testing::NormalQ(x, other), testing::NormalQ(x, tiny));
  const Vec3 d = ImplicitDirection(x, other, tiny);
  ASSERT_NE(d, Vec3(0.0));
  EXPECT_LT(DirectionError(d, exact), 1e-15);
  // A family: b is a moved by k ulps in one coordinate, for points at several scales.
  Rng rng(11);
  for (int i = 0; i < 2000; ++i) {
    const double s = std::ldexp(1.0, (i % 9 - 4) * 30);
    const Vec3 xx = s * rng.Point(), a = s * rng.Point();
    Vec3 b = a;
    double& c = i % 3 == 0 ? b.x : (i % 3 == 1 ? b.y : b.z);
    for (int k = 0; k <= i % 3; ++k) c = std::nextafter(c, INFINITY);
    const GreatCircle e = GreatCircle::Edge(a, b);
    const testing::QVec qn = testing::NormalQ(xx, e);
    ASSERT_LT(DirectionError(CircleNormal(xx, e), qn), 1e-15) << i;  // times 2^k out of range
    const GreatCircle f = GreatCircle::Edge(s * rng.Point(), s * rng.Point());
    const testing::QVec q = testing::Cross(testing::NormalQ(xx, f), qn);
    if (q.x == 0 && q.y == 0 && q.z == 0) continue;
    ASSERT_LT(DirectionError(ImplicitDirection(xx, f, e), q), 1e-15) << i;
  }
}

}  // namespace
}  // namespace nusselt::robust
