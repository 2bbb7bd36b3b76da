// robust/test/expansion_test.cc — the expansion arithmetic against GMP rationals.
#include "expansion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace nusselt::robust::internal::expansion {
namespace {

using nusselt::robust::testing::Rng;

mpq_class Value(const double* e, int n) {
  mpq_class s = 0;
  for (int i = 0; i < n; ++i) s += mpq_class(e[i]);
  return s;
}

// Components nonzero, increasing in magnitude and nonoverlapping (checked loosely: each
// component smaller than half an ulp... of the next one's magnitude: |e_i| < |e_{i+1}|).
void ExpectWellFormed(const double* e, int n) {
  for (int i = 0; i < n; ++i) EXPECT_NE(e[i], 0.0);
  for (int i = 0; i + 1 < n; ++i) EXPECT_LT(std::fabs(e[i]), std::fabs(e[i + 1]));
}

double RandomDouble(Rng& rng) { return std::ldexp(rng.Sym(), rng.Int(-80, 80)); }

TEST(Expansion, TwoSumTwoProductAreErrorFree) {
  Rng rng(21);
  for (int i = 0; i < 100000; ++i) {
    const double a = RandomDouble(rng), b = RandomDouble(rng);
    double s, e;
    TwoSum(a, b, s, e);
    ASSERT_EQ(mpq_class(s) + mpq_class(e), mpq_class(a) + mpq_class(b));
    TwoDiff(a, b, s, e);
    ASSERT_EQ(mpq_class(s) + mpq_class(e), mpq_class(a) - mpq_class(b));
    TwoProduct(a, b, s, e);
    ASSERT_EQ(mpq_class(s) + mpq_class(e), mpq_class(a) * mpq_class(b));
  }
}

TEST(Expansion, SumScaleProductCompress) {
  Rng rng(22);
  for (int i = 0; i < 20000; ++i) {
    // Build two expansions from sums of random doubles.
    double e[16], f[16], t[32];
    int ne = 0, nf = 0;
    mpq_class ve = 0, vf = 0;
    for (int k = 0; k < 4; ++k) {
      double d = RandomDouble(rng), g = RandomDouble(rng);
      if (k == 2) g = -d;  // cancellations
      ve += mpq_class(d);
      vf += mpq_class(g);
      ne = Sum(e, ne, &d, 1, t);
      std::copy(t, t + ne, e);
      nf = Sum(f, nf, &g, 1, t);
      std::copy(t, t + nf, f);
    }
    ASSERT_EQ(Value(e, ne), ve);
    ExpectWellFormed(e, ne);
    double h[64], scratch[256];
    int nh = Sum(e, ne, f, nf, h);
    ASSERT_EQ(Value(h, nh), ve + vf);
    ExpectWellFormed(h, nh);
    const double b = RandomDouble(rng);
    nh = Scale(e, ne, b, h);
    ASSERT_EQ(Value(h, nh), ve * mpq_class(b));
    ExpectWellFormed(h, nh);
    nh = Product(e, ne, f, nf, h, scratch);
    ASSERT_EQ(Value(h, nh), ve * vf);
    ExpectWellFormed(h, nh);
    ASSERT_EQ(SignOf(h, nh), sgn(ve * vf));
    const int nc = Compress(h, nh);
    ASSERT_LE(nc, nh);
    ASSERT_EQ(Value(h, nc), ve * vf);
    ASSERT_EQ(SignOf(h, nc), sgn(ve * vf));
  }
}

}  // namespace
}  // namespace nusselt::robust::internal::expansion
