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

}  // namespace
}  // namespace nusselt::robust
