// robust/test/stages_test.cc — each stage on its own: the triage bounds hold (checked against
// exact rational values), the triage never answers wrongly or Zero, the expansion and GMP stages
// agree with rationals, and the bounds are not absurdly loose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stages.h"
#include "test_util.h"

namespace nusselt::robust::internal {
namespace {

using testing::Rng;

// |exact - value| <= bound, checked in rationals; returns |exact - value| / bound as a double.
double CheckBound(const mpq_class& exact, const TriageValue& t) {
  const mpq_class err = abs(exact - mpq_class(t.value));
  EXPECT_LE(cmp(err, mpq_class(t.bound)), 0) << "value " << t.value << " bound " << t.bound;
  return err.get_d() / t.bound;
}

struct OrientInput {
  Vec3 x, a, b, c;
};

OrientInput NearCoplanar(Rng& rng, int ulps, double scale) {
  const Vec3 x = rng.Point() * scale, a = rng.Point() * scale, b = rng.Point() * scale;
  const Vec3 c = rng.Ulps(x + rng.Symmetric() * (a - x) + rng.Symmetric() * (b - x), ulps);
  return {x, a, b, c};
}

TEST(OrientStages, TriageBoundHoldsAndIsTight) {
  Rng rng(11);
  double worst = 0;
  for (int i = 0; i < 50000; ++i) {
    const double scale = std::ldexp(1.0, rng.Int(-60, 60));
    const OrientInput in = i % 2 ? NearCoplanar(rng, 3, scale)
                                 : OrientInput{rng.Point(), rng.Point(), rng.Point(), rng.Point()};
    const TriageValue t = OrientTriageValue(in.x, in.a, in.b, in.c);
    const mpq_class exact = testing::OrientValue(in.x, in.a, in.b, in.c);
    worst = std::max(worst, CheckBound(exact, t));
    const auto s = OrientTriage(in.x, in.a, in.b, in.c);
    if (s) {
      ASSERT_NE(*s, Sign::Zero);
      ASSERT_EQ(*s, testing::SignOfQ(exact));
    }
  }
  std::printf("orient: worst observed error / bound = %.3g\n", worst);
  EXPECT_GT(worst, 1e-3) << "bound much looser than the errors it must cover";
}

TEST(OrientStages, ExpansionAndGmpAgreeWithRationals) {
  Rng rng(12);
  int refined = 0;
  for (int i = 0; i < 20000; ++i) {
    OrientInput in = NearCoplanar(rng, i % 5, std::ldexp(1.0, rng.Int(-200, 200)));
    if (i % 7 == 0) in.c = in.a + (in.b - in.a) * 0.5;  // exactly coplanar often
    const Sign ref = testing::SignOfQ(testing::OrientValue(in.x, in.a, in.b, in.c));
    ASSERT_EQ(OrientGmp(in.x, in.a, in.b, in.c), ref) << i;
    ASSERT_EQ(OrientExact(in.x, in.a, in.b, in.c).sign, ref) << i;
    if (OrientExpansionSafe(in.x, in.a, in.b, in.c)) {
      ASSERT_EQ(OrientExpansion(in.x, in.a, in.b, in.c), ref) << i;
      if (const auto r = OrientRefine(in.x, in.a, in.b, in.c)) {
        ASSERT_NE(*r, Sign::Zero);
        ASSERT_EQ(*r, ref) << i;
        ++refined;
      }
    }
  }
  EXPECT_GT(refined, 10000);  // the refine stage really decides nearly degenerate inputs
}

TEST(PlaneSideStages, TriageBoundAndExactStages) {
  Rng rng(13);
  double worst = 0;
  for (int i = 0; i < 50000; ++i) {
    const double scale = std::ldexp(1.0, rng.Int(-100, 100));
    const Vec3 x = rng.Point() * scale, n = rng.Point();
    const Vec3 v = i % 2 ? rng.Ulps(x + rng.Symmetric() * Vec3(n.y, -n.x, 0.0) * scale, 3)
                         : rng.Point() * scale;
    const mpq_class exact = testing::PlaneSideValue(x, n, v);
    worst = std::max(worst, CheckBound(exact, PlaneSideTriageValue(x, n, v)));
    const Sign ref = testing::SignOfQ(exact);
    if (const auto s = PlaneSideTriage(x, n, v)) {
      ASSERT_EQ(*s, ref);
    }
    ASSERT_EQ(PlaneSideGmp(x, n, v), ref);
    ASSERT_EQ(PlaneSideExact(x, n, v).sign, ref);
    if (PlaneSideExpansionSafe(x, n, v)) {
      ASSERT_EQ(PlaneSideExpansion(x, n, v), ref);
    }
  }
  std::printf("plane_side: worst observed error / bound = %.3g\n", worst);
  EXPECT_GT(worst, 1e-3);
}

struct ImplicitInput {
  Vec3 x;
  GreatCircle c1, c2, c3;
};

Vec3 NormalD(const Vec3& x, const GreatCircle& c) {
  if (c.is_plane()) return c.n();
  const Vec3 p = c.a() - x, q = c.b() - x;
  return Vec3(p.y * q.z - p.z * q.y, p.z * q.x - p.x * q.z, p.x * q.y - p.y * q.x);
}

ImplicitInput NearConcurrent(Rng& rng, double scale) {
  const Vec3 x = rng.Point() * scale;
  const GreatCircle c1 = GreatCircle::Edge(rng.Point() * scale, rng.Point() * scale);
  const GreatCircle c2 = rng.Int(0, 3) ? GreatCircle::Edge(rng.Point() * scale, rng.Point() * scale)
                                       : GreatCircle::Plane(rng.Point());
  const Vec3 n1 = NormalD(x, c1), n2 = NormalD(x, c2);
  Vec3 dir(n1.y * n2.z - n1.z * n2.y, n1.z * n2.x - n1.x * n2.z, n1.x * n2.y - n1.y * n2.x);
  const double m = std::max({std::fabs(dir.x), std::fabs(dir.y), std::fabs(dir.z)});
  if (m > 0) dir = dir * (scale / m);
  return {x, c1, c2, GreatCircle::Edge(rng.Ulps(x + dir, 2), rng.Point() * scale)};
}

TEST(ImplicitSideStages, TriageBoundHoldsAndIsTight) {
  Rng rng(14);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const double scale = std::ldexp(1.0, rng.Int(-40, 40));
    const ImplicitInput in = NearConcurrent(rng, scale);
    const mpq_class exact = testing::ImplicitSideValue(in.x, in.c1, in.c2, in.c3);
    worst = std::max(worst, CheckBound(exact, ImplicitSideTriageValue(in.x, in.c1, in.c2, in.c3)));
    if (const auto s = ImplicitSideTriage(in.x, in.c1, in.c2, in.c3)) {
      ASSERT_NE(*s, Sign::Zero);
      ASSERT_EQ(*s, testing::SignOfQ(exact)) << i;
    }
  }
  std::printf("implicit_side: worst observed error / bound = %.3g\n", worst);
  EXPECT_GT(worst, 1e-4);
}

TEST(ImplicitSideStages, ExactSubStagesAgreeWithRationals) {
  Rng rng(15);
  int expansion_used = 0, refined = 0;
  for (int i = 0; i < 5000; ++i) {
    const ImplicitInput in = NearConcurrent(rng, std::ldexp(1.0, rng.Int(-100, 100)));
    const Sign ref = testing::SignOfQ(testing::ImplicitSideValue(in.x, in.c1, in.c2, in.c3));
    ASSERT_EQ(ImplicitSideGmp(in.x, in.c1, in.c2, in.c3), ref) << i;
    ASSERT_EQ(ImplicitSideExact(in.x, in.c1, in.c2, in.c3).sign, ref) << i;
    if (ImplicitSideExpansionSafe(in.x, in.c1, in.c2, in.c3)) {
      const auto s = ImplicitSideExpansion(in.x, in.c1, in.c2, in.c3);
      ASSERT_TRUE(s.has_value());
      ASSERT_EQ(*s, ref) << i;
      ++expansion_used;
      if (const auto r = ImplicitSideRefine(in.x, in.c1, in.c2, in.c3)) {
        ASSERT_NE(*r, Sign::Zero);
        ASSERT_EQ(*r, ref) << i;
        ++refined;
      }
    }
  }
  EXPECT_GT(expansion_used, 1000);
  EXPECT_GT(refined, 1000);
}

TEST(Stages, TriageIsNeverCertainOnOverflow) {
  const double big = 0x1p1020;
  const Vec3 x(-big, -big, -big), a(big, 0, 0), b(0, big, 0), c(0, 0, big);
  EXPECT_FALSE(OrientTriage(x, a, b, c).has_value());
  EXPECT_EQ(OrientExact(x, a, b, c).stage, Stage::kGmp);
}

}  // namespace
}  // namespace nusselt::robust::internal
