// robust/test/predicates_test.cc — the public predicates: closed-form cases, algebraic
// properties, exact degeneracies, extreme scales and bad input. Exact references are computed
// with GMP rationals (test_util.h) or 128-bit integers, never with the library's own stages.
#include "nusselt/robust/predicates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nusselt/robust/error.h"
#include "nusselt/robust/stats.h"
#include "test_util.h"

namespace nusselt::robust {
namespace {

using testing::Rng;

const Vec3 kO(0.0), kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

TEST(Orient, RightHandedUnitTetrahedron) {
  EXPECT_EQ(Orient(kO, kX, kY, kZ), Sign::Positive);
  EXPECT_EQ(Orient(kO, kY, kX, kZ), Sign::Negative);
  EXPECT_EQ(Orient(kO, kX, kY, -kZ), Sign::Negative);
  EXPECT_EQ(Orient(kO, kX, kY, Vec3(3, -7, 0)), Sign::Zero);
}

TEST(Orient, ExactZerosOfMeshes) {
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 x = rng.Point(), a = rng.Point(), b = rng.Point();
    EXPECT_EQ(Orient(x, a, b, a), Sign::Zero);
    EXPECT_EQ(Orient(x, a, b, b), Sign::Zero);
    EXPECT_EQ(Orient(x, a, a, b), Sign::Zero);
    EXPECT_EQ(Orient(x, a, b, x), Sign::Zero);
  }
}

TEST(Orient, PermutationsAndAgreementWithRationals) {
  Rng rng(2);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 x = rng.Point(), a = rng.Point(), b = rng.Point();
    // c nearly in the plane x, a, b: the hard case.
    const double s = rng.Sym(), t = rng.Sym();
    const Vec3 c = rng.Ulps(x + s * (a - x) + t * (b - x), 4);
    const Sign ref = testing::SignOfQ(testing::OrientValue(x, a, b, c));
    ASSERT_EQ(Orient(x, a, b, c), ref) << i;
    EXPECT_EQ(Orient(x, b, a, c), -ref);
    EXPECT_EQ(Orient(x, b, c, a), ref);
    EXPECT_EQ(Orient(x, a, c, b), -ref);
    EXPECT_EQ(Orient(a, x, b, c), -ref);
  }
}

// Small integers give exact degeneracies all the time; 128-bit integers are an exact reference.
__extension__ typedef __int128 Int128;
Int128 Det3(long long a[3], long long b[3], long long c[3]) {
  return static_cast<Int128>(a[0]) *
             (static_cast<Int128>(b[1]) * c[2] - static_cast<Int128>(b[2]) * c[1]) -
         static_cast<Int128>(a[1]) *
             (static_cast<Int128>(b[0]) * c[2] - static_cast<Int128>(b[2]) * c[0]) +
         static_cast<Int128>(a[2]) *
             (static_cast<Int128>(b[0]) * c[1] - static_cast<Int128>(b[1]) * c[0]);
}
int SignI(Int128 v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

TEST(ImplicitSide, SmallIntegersAgainstInt128) {
  Rng rng(3);
  int zeros = 0;
  for (int i = 0; i < 20000; ++i) {
    const int r = i % 2 ? 2 : 50;
    Vec3 p[7];
    for (Vec3& v : p) v = rng.IntPoint(-r, r);
    const Vec3& x = p[0];
    const GreatCircle c1 = GreatCircle::Edge(p[1], p[2]), c2 = GreatCircle::Edge(p[3], p[4]);
    const GreatCircle c3 = i % 3 ? GreatCircle::Edge(p[5], p[6]) : GreatCircle::Plane(p[6]);
    long long n[3][3];
    const GreatCircle* cs[3] = {&c1, &c2, &c3};
    for (int k = 0; k < 3; ++k) {
      if (cs[k]->is_plane()) {
        n[k][0] = static_cast<long long>(cs[k]->n().x);
        n[k][1] = static_cast<long long>(cs[k]->n().y);
        n[k][2] = static_cast<long long>(cs[k]->n().z);
      } else {
        const Vec3 u = cs[k]->a() - x, v = cs[k]->b() - x;
        const long long ux = static_cast<long long>(u.x), uy = static_cast<long long>(u.y),
                        uz = static_cast<long long>(u.z);
        const long long vx = static_cast<long long>(v.x), vy = static_cast<long long>(v.y),
                        vz = static_cast<long long>(v.z);
        n[k][0] = uy * vz - uz * vy;
        n[k][1] = uz * vx - ux * vz;
        n[k][2] = ux * vy - uy * vx;
      }
    }
    const int ref = SignI(Det3(n[0], n[1], n[2]));
    zeros += ref == 0;
    ASSERT_EQ(ToInt(ImplicitSide(x, c1, c2, c3)), ref) << i;
    ASSERT_EQ(ToInt(ImplicitSide(x, c2, c1, c3)), -ref) << i;
    ASSERT_EQ(ToInt(ImplicitSide(x, c3, c1, c2)), ref) << i;
  }
  EXPECT_GT(zeros, 1000);  // the generator really produces exact degeneracies
}

TEST(ImplicitSide, ClosedForm) {
  // The equator (z = 0) and the meridian x = 0 meet at (0, +-1, 0): n1 x n2 with n1 = z-axis
  // (Edge(X, Y)) and n2 = x-axis (Edge(Y, Z)) is z x x = +y.
  const GreatCircle eq = GreatCircle::Edge(kX, kY), mer = GreatCircle::Edge(kY, kZ);
  EXPECT_EQ(ImplicitSide(kO, eq, mer, GreatCircle::Plane(kY)), Sign::Positive);
  EXPECT_EQ(ImplicitSide(kO, eq, mer, GreatCircle::Plane(-kY)), Sign::Negative);
  EXPECT_EQ(ImplicitSide(kO, eq, mer, GreatCircle::Plane(Vec3(1, 0, 1))), Sign::Zero);
  EXPECT_EQ(ImplicitSide(kO, mer, eq, GreatCircle::Plane(kY)), Sign::Negative);
  // Repeated and degenerate circles.
  EXPECT_EQ(ImplicitSide(kO, eq, eq, mer), Sign::Zero);
  EXPECT_EQ(ImplicitSide(kO, eq, GreatCircle::Edge(kY, kX), mer), Sign::Zero);
  EXPECT_EQ(ImplicitSide(kO, eq, GreatCircle::Edge(kY, kY), mer), Sign::Zero);
  EXPECT_EQ(ImplicitSide(kO, eq, GreatCircle::Plane(Vec3(0.0)), mer), Sign::Zero);
  // Three planes.
  EXPECT_EQ(
      ImplicitSide(kO, GreatCircle::Plane(kX), GreatCircle::Plane(kY), GreatCircle::Plane(kZ)),
      Sign::Positive);
}

TEST(ImplicitSide, NearDegenerateAgainstRationals) {
  Rng rng(4);
  for (int i = 0; i < 5000; ++i) {
    const Vec3 x = rng.Point();
    const GreatCircle c1 = GreatCircle::Edge(rng.Point(), rng.Point());
    const GreatCircle c2 =
        i % 4 ? GreatCircle::Edge(rng.Point(), rng.Point()) : GreatCircle::Plane(rng.Point());
    // c3 through (a rounding of) the intersection point.
    const auto nrm = [&](const GreatCircle& c) {
      if (c.is_plane()) return c.n();
      const Vec3 p = c.a() - x, q = c.b() - x;
      return Vec3(p.y * q.z - p.z * q.y, p.z * q.x - p.x * q.z, p.x * q.y - p.y * q.x);
    };
    const Vec3 n1 = nrm(c1), n2 = nrm(c2);
    const Vec3 dir(n1.y * n2.z - n1.z * n2.y, n1.z * n2.x - n1.x * n2.z, n1.x * n2.y - n1.y * n2.x);
    const Vec3 on =
        rng.Ulps(x + dir / std::max({std::fabs(dir.x), std::fabs(dir.y), std::fabs(dir.z)}), 2);
    const GreatCircle c3 = GreatCircle::Edge(on, rng.Point());
    const Sign ref = testing::SignOfQ(testing::ImplicitSideValue(x, c1, c2, c3));
    ASSERT_EQ(ImplicitSide(x, c1, c2, c3), ref) << i;
    ASSERT_EQ(ImplicitSide(x, c1, c3, c2), -ref) << i;
  }
}

TEST(PlaneSide, HorizonAndZeros) {
  EXPECT_EQ(PlaneSide(kO, kZ, Vec3(5, -3, 1e-300)), Sign::Positive);
  EXPECT_EQ(PlaneSide(kO, kZ, Vec3(5, -3, -1e-300)), Sign::Negative);
  EXPECT_EQ(PlaneSide(kO, kZ, Vec3(5, -3, 0)), Sign::Zero);
  EXPECT_EQ(PlaneSide(kX, Vec3(0.0), kY), Sign::Zero);
  Rng rng(5);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 x = rng.Point(), n = rng.Point();
    const Vec3 t = Vec3(n.y, -n.x, 0.0);  // orthogonal to n
    const Vec3 v = rng.Ulps(x + rng.Sym() * t, 3);
    ASSERT_EQ(PlaneSide(x, n, v), testing::SignOfQ(testing::PlaneSideValue(x, n, v))) << i;
    ASSERT_EQ(PlaneSide(x, -n, v), -testing::SignOfQ(testing::PlaneSideValue(x, n, v))) << i;
  }
}

TEST(CircleSide, Dispatches) {
  EXPECT_EQ(CircleSide(kO, GreatCircle::Edge(kX, kY), kZ), Sign::Positive);
  EXPECT_EQ(CircleSide(kO, GreatCircle::Plane(kZ), -kZ), Sign::Negative);
}

TEST(CompareAlongArc, OrderOfCrossings) {
  // Arc from X to Y in the plane z = 0; planes through the z-axis cross it at angle phi.
  const auto through = [](double px, double py) { return GreatCircle::Edge(kZ, Vec3(px, py, 0)); };
  const GreatCircle at30 = through(std::cos(0.5), std::sin(0.5));
  const GreatCircle at60 = through(std::cos(1.0), std::sin(1.0));
  EXPECT_EQ(CompareAlongArc(kO, kX, kY, at30, at60), Sign::Negative);
  EXPECT_EQ(CompareAlongArc(kO, kX, kY, at60, at30), Sign::Positive);
  EXPECT_EQ(CompareAlongArc(kO, kY, kX, at30, at60), Sign::Positive);
  EXPECT_EQ(CompareAlongArc(kO, kX, kY, GreatCircle::Edge(Vec3(cos(0.5), sin(0.5), 0), kZ), at60),
            Sign::Negative);
  EXPECT_EQ(CompareAlongArc(kO, kX, kY, at30, at30), Sign::Zero);
  // Touching at the endpoint a: t = 0 comes first.
  EXPECT_EQ(CompareAlongArc(kO, kX, kY, through(1, 0), at30), Sign::Negative);
  EXPECT_EQ(CompareAlongArc(kO, kX, kY, through(1, 0), GreatCircle::Plane(kY)), Sign::Zero);
}

TEST(CompareAlongArc, PreconditionIsChecked) {
  const GreatCircle misses =
      GreatCircle::Edge(kZ, Vec3(-1, 1, 0));  // x + y = 0 plane: X, Y same side
  const GreatCircle ok = GreatCircle::Edge(kZ, Vec3(1, 1, 0));
  try {
    CompareAlongArc(kO, kX, kY, misses, ok);
    FAIL() << "expected a precondition error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kPrecondition);
  }
  // The circle containing the arc does not cross it either.
  EXPECT_THROW(CompareAlongArc(kO, kX, kY, ok, GreatCircle::Plane(kZ)), Error);
}

TEST(Predicates, ScaleByPowersOfTwo) {
  // Multiplying every input by 2^k keeps every sign: exercises the GMP stage at extreme scales
  // against the expansion stage at ordinary ones.
  Rng rng(6);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 x = rng.Point(), a = rng.Point(), b = rng.Point();
    const Vec3 c = rng.Ulps(x + rng.Sym() * (a - x) + rng.Sym() * (b - x), 2);
    const Vec3 d = rng.Point(), e = rng.Point();
    const Sign so = Orient(x, a, b, c);
    const Sign si =
        ImplicitSide(x, GreatCircle::Edge(a, b), GreatCircle::Edge(c, d), GreatCircle::Edge(e, c));
    const int k = rng.Int(-1000, 1000);
    const auto s = [k](const Vec3& v) {
      return Vec3(std::ldexp(v.x, k), std::ldexp(v.y, k), std::ldexp(v.z, k));
    };
    // ldexp may round subnormal results: only compare when scaling was exact.
    const auto exact = [&](const Vec3& v) {
      return std::ldexp(s(v).x, -k) == v.x && std::ldexp(s(v).y, -k) == v.y &&
             std::ldexp(s(v).z, -k) == v.z;
    };
    if (!(exact(x) && exact(a) && exact(b) && exact(c) && exact(d) && exact(e))) continue;
    ASSERT_EQ(Orient(s(x), s(a), s(b), s(c)), so) << i << " k=" << k;
    ASSERT_EQ(ImplicitSide(s(x), GreatCircle::Edge(s(a), s(b)), GreatCircle::Edge(s(c), s(d)),
                           GreatCircle::Edge(s(e), s(c))),
              si)
        << i << " k=" << k;
  }
}

TEST(Predicates, ExtremeAndSubnormalInputs) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double big = std::numeric_limits<double>::max();
  EXPECT_EQ(Orient(kO, Vec3(tiny, 0, 0), Vec3(0, tiny, 0), Vec3(0, 0, tiny)), Sign::Positive);
  EXPECT_EQ(Orient(kO, Vec3(big, 0, 0), Vec3(0, big, 0), Vec3(0, 0, big)), Sign::Positive);
  EXPECT_EQ(Orient(Vec3(big, big, big), Vec3(-big, 0, 0), Vec3(0, -big, 0), Vec3(0, 0, -big)),
            testing::SignOfQ(testing::OrientValue(Vec3(big, big, big), Vec3(-big, 0, 0),
                                                  Vec3(0, -big, 0), Vec3(0, 0, -big))));
  EXPECT_EQ(PlaneSide(kO, Vec3(big, big, 0), Vec3(big, -big, tiny)), Sign::Zero);
  EXPECT_EQ(PlaneSide(kO, Vec3(big, big, big), Vec3(big, -big, tiny)), Sign::Positive);
  const GreatCircle c1 = GreatCircle::Edge(Vec3(big, 0, 0), Vec3(0, tiny, 0));
  const GreatCircle c2 = GreatCircle::Edge(Vec3(0, 0, tiny), Vec3(big, big, 0));
  const GreatCircle c3 = GreatCircle::Edge(Vec3(tiny, 0, tiny), Vec3(-big, tiny, big));
  EXPECT_EQ(ImplicitSide(kO, c1, c2, c3),
            testing::SignOfQ(testing::ImplicitSideValue(kO, c1, c2, c3)));
}

TEST(Predicates, NonFiniteInputIsRejected) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double v : bad) {
    for (int arg = 0; arg < 4; ++arg) {
      for (int coord = 0; coord < 3; ++coord) {
        Vec3 p[4] = {kO, kX, kY, kZ};
        p[arg][coord] = v;
        try {
          Orient(p[0], p[1], p[2], p[3]);
          ADD_FAILURE() << "Orient accepted " << v << " in argument " << arg;
        } catch (const Error& e) {
          EXPECT_EQ(e.code(), ErrorCode::kNonFiniteInput);
        }
        EXPECT_THROW(ImplicitSide(p[0], GreatCircle::Edge(p[1], p[2]),
                                  GreatCircle::Edge(p[3], kX + kY), GreatCircle::Plane(kZ)),
                     Error);
        EXPECT_THROW(ImplicitSide(kO, GreatCircle::Edge(kX, kY), GreatCircle::Plane(kZ),
                                  GreatCircle::Edge(p[arg], p[(arg + 1) % 4])),
                     Error);
        EXPECT_THROW(CompareAlongArc(p[0], p[1], p[2], GreatCircle::Edge(p[3], kZ),
                                     GreatCircle::Plane(kX - kY)),
                     Error);
        if (arg < 3) {
          EXPECT_THROW(PlaneSide(p[0], p[1], p[2]), Error);
        }
      }
    }
  }
}

TEST(Stats, EveryCallIsCountedOnce) {
  ResetThreadPredicateStats();
  Rng rng(7);
  for (int i = 0; i < 100; ++i) {
    const Vec3 a = rng.Point(), b = rng.Point();
    Orient(kO, a, b, rng.Point());
    Orient(kO, a, b, a);  // shortcut
    PlaneSide(kO, a, b);
    ImplicitSide(kO, GreatCircle::Edge(a, b), GreatCircle::Edge(b, kX), GreatCircle::Plane(kZ));
  }
  const PredicateStats s = ThreadPredicateStats();
  EXPECT_EQ(s.orient.total(), 200u);
  EXPECT_GE(s.orient.shortcut, 100u);
  EXPECT_EQ(s.plane_side.total(), 100u);
  EXPECT_EQ(s.implicit_side.total(), 100u);
  ResetThreadPredicateStats();
  EXPECT_EQ(ThreadPredicateStats().orient.total(), 0u);
}

}  // namespace
}  // namespace nusselt::robust
