// robust/test/stages_test.cc — each stage on its own: the triage bounds hold (checked against
// exact rational values), the triage never answers wrongly or Zero, the expansion and GMP stages
// agree with rationals, the bounds are not absurdly loose, and every stage of every public
// predicate is reached (StagesReached: one built input per stage, checked by the stage counters).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "nusselt/robust/stats.h"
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
  const Vec3 c = rng.Ulps(x + rng.Sym() * (a - x) + rng.Sym() * (b - x), ulps);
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
    const Vec3 v =
        i % 2 ? rng.Ulps(x + rng.Sym() * Vec3(n.y, -n.x, 0.0) * scale, 3) : rng.Point() * scale;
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

// ---- Each stage of each public predicate is reached, and decides right. ----
//
// Each input below is built to be decided by one named stage of the public chain (predicates.h):
// the test asserts that exactly that stage's counter moved and that the sign agrees with rational
// arithmetic. A stage that is never taken (a filter that always gives up, a dead branch) fails
// here by name.

// The counter of stage s in c.
std::uint64_t CountOf(const StageCounts& c, Stage s) {
  switch (s) {
    case Stage::kTriage:
      return c.triage;
    case Stage::kShortcut:
      return c.shortcut;
    case Stage::kRefine:
      return c.refine;
    case Stage::kExpansion:
      return c.expansion;
    case Stage::kGmp:
      return c.gmp;
  }
  return 0;
}
const char* NameOf(Stage s) {
  switch (s) {
    case Stage::kTriage:
      return "triage";
    case Stage::kShortcut:
      return "shortcut";
    case Stage::kRefine:
      return "refine";
    case Stage::kExpansion:
      return "expansion";
    case Stage::kGmp:
      return "gmp";
  }
  return "?";
}

// Runs call() once and checks that it returned want and was counted under stage s of the
// predicate that member selects, and nowhere else.
template <class Call>
void ExpectDecidedBy(StageCounts PredicateStats::*member, Stage s, Sign want, Call call,
                     const char* what) {
  ResetThreadPredicateStats();
  const Sign got = call();
  const PredicateStats after = ThreadPredicateStats();
  const StageCounts& c = after.*member;
  EXPECT_EQ(got, want) << what;
  EXPECT_EQ(CountOf(c, s), 1u) << what << ": not decided by the " << NameOf(s) << " stage";
  EXPECT_EQ(after.orient.total() + after.plane_side.total() + after.implicit_side.total() +
                after.compare_along_arc.total(),
            1u)
      << what << ": counted more than once";
}

Vec3 Scaled(const Vec3& v, int e) {
  return Vec3(std::ldexp(v.x, e), std::ldexp(v.y, e), std::ldexp(v.z, e));
}
GreatCircle ScaledCircle(const GreatCircle& c, int e) {
  return c.is_plane() ? GreatCircle::Plane(Scaled(c.n(), e))
                      : GreatCircle::Edge(Scaled(c.a(), e), Scaled(c.b(), e));
}

TEST(StagesReached, Orient) {
  const Vec3 o(0.0), ex(1, 0, 0), ey(0, 1, 0);
  const auto orient = [](const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
    return [=] { return Orient(x, a, b, c); };
  };
  const auto ref = [](const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
    return testing::SignOfQ(testing::OrientValue(x, a, b, c));
  };
  // Well away from the plane: the double evaluation is certain.
  const Vec3 c0(0.3, 0.2, 0.5);
  ExpectDecidedBy(&PredicateStats::orient, Stage::kTriage, ref(o, ex, ey, c0),
                  orient(o, ex, ey, c0), "orient triage");
  // A repeated point (combinatorial zero), and integer points on one plane (grid certificate).
  ExpectDecidedBy(&PredicateStats::orient, Stage::kShortcut, Sign::Zero, orient(o, ex, ey, ex),
                  "orient shortcut (repeated point)");
  ExpectDecidedBy(&PredicateStats::orient, Stage::kShortcut, Sign::Zero,
                  orient(o, ex, ey, Vec3(3, -2, 0)), "orient shortcut (grid)");
  // c = a + b (exact) moved up by one ulp: det ~ -3e-17, below the triage bound (~8e-16), far
  // above the refine bound (~1e-30); the ulp puts the grid step at 2^-159, so no certificate.
  const Vec3 a1(0.375, 0.625, 0.125), b1(0.5, -0.25, 0.75);
  const Vec3 c1(0.875, 0.375, std::nextafter(0.875, 1.0));
  const Sign s1 = ref(o, a1, b1, c1);
  ASSERT_NE(s1, Sign::Zero);
  ExpectDecidedBy(&PredicateStats::orient, Stage::kRefine, s1, orient(o, a1, b1, c1),
                  "orient refine");
  // An exact zero off any coarse grid (b = 2a, so x, a, b are collinear): the refine stage can
  // never be certain of zero, the expansion decides it.
  const Vec3 a2(0.1, 0.2, 0.3), b2(0.2, 0.4, 0.6), c2(0.7, 0.1, 0.3);
  ExpectDecidedBy(&PredicateStats::orient, Stage::kExpansion, Sign::Zero, orient(o, a2, b2, c2),
                  "orient expansion");
  // The same inputs scaled by 2^310 (exactly): outside the expansion-safe range [2^-300, 2^300].
  ExpectDecidedBy(&PredicateStats::orient, Stage::kGmp, Sign::Zero,
                  orient(o, Scaled(a2, 310), Scaled(b2, 310), Scaled(c2, 310)), "orient gmp zero");
  ExpectDecidedBy(&PredicateStats::orient, Stage::kGmp, s1,
                  orient(o, Scaled(a1, 310), Scaled(b1, 310), Scaled(c1, 310)),
                  "orient gmp non-zero");
}

TEST(StagesReached, PlaneSide) {
  const Vec3 o(0.0);
  const auto side = [](const Vec3& x, const Vec3& n, const Vec3& v) {
    return [=] { return PlaneSide(x, n, v); };
  };
  const Vec3 n0(0, 0, 1), v0(0.1, 0.2, 0.3);
  ExpectDecidedBy(&PredicateStats::plane_side, Stage::kTriage, Sign::Positive, side(o, n0, v0),
                  "plane_side triage");
  ExpectDecidedBy(&PredicateStats::plane_side, Stage::kShortcut, Sign::Zero, side(o, n0, o),
                  "plane_side shortcut (v = x)");
  ExpectDecidedBy(&PredicateStats::plane_side, Stage::kShortcut, Sign::Zero,
                  side(o, Vec3(1, 2, 0), Vec3(2, -1, 5)), "plane_side shortcut (grid)");
  // n . v = 0.1 * 0.2 - 0.2 * 0.1 = 0 exactly, off any coarse grid (PlaneSide has no refine
  // stage).
  const Vec3 n1(0.1, 0.2, 0.0), v1(0.2, -0.1, 0.7);
  ASSERT_EQ(testing::SignOfQ(testing::PlaneSideValue(o, n1, v1)), Sign::Zero);
  ExpectDecidedBy(&PredicateStats::plane_side, Stage::kExpansion, Sign::Zero, side(o, n1, v1),
                  "plane_side expansion");
  ExpectDecidedBy(&PredicateStats::plane_side, Stage::kGmp, Sign::Zero,
                  side(o, Scaled(n1, 400), Scaled(v1, -400)), "plane_side gmp");
}

// Three circles through x = 0 whose planes all contain the z axis (their normals are horizontal,
// so det(n1, n2, n3) = 0 exactly), none through another's input point, on no coarse grid. With
// `nudge`, the last point moves by one ulp in x: det becomes ~1e-17, decided by the refine stage.
struct Concurrent {
  GreatCircle c1, c2, c3;
};
Concurrent VerticalCircles(bool nudge) {
  const double q = nudge ? std::nextafter(0.3, 1.0) : 0.3;
  return {GreatCircle::Edge(Vec3(0.1, 0.3, 0.7), Vec3(0.1, 0.3, -0.2)),
          GreatCircle::Edge(Vec3(0.7, 0.2, 0.5), Vec3(0.7, 0.2, -0.3)),
          GreatCircle::Edge(Vec3(0.3, -0.9, 0.1), Vec3(q, -0.9, 0.6))};
}

TEST(StagesReached, ImplicitSide) {
  const Vec3 o(0.0);
  const auto side = [o](const GreatCircle& c1, const GreatCircle& c2, const GreatCircle& c3) {
    return [=] { return ImplicitSide(o, c1, c2, c3); };
  };
  const auto ref = [o](const GreatCircle& c1, const GreatCircle& c2, const GreatCircle& c3) {
    return testing::SignOfQ(testing::ImplicitSideValue(o, c1, c2, c3));
  };
  const GreatCircle g1 = GreatCircle::Edge(Vec3(1, 0, 0.1), Vec3(0, 1, 0.2));
  const GreatCircle g2 = GreatCircle::Edge(Vec3(0.5, 0.5, 1), Vec3(-0.3, 0.2, 0.9));
  const GreatCircle g3 = GreatCircle::Plane(Vec3(1, 0.2, 0.3));
  ASSERT_NE(ref(g1, g2, g3), Sign::Zero);
  ExpectDecidedBy(&PredicateStats::implicit_side, Stage::kTriage, ref(g1, g2, g3), side(g1, g2, g3),
                  "implicit_side triage");
  ExpectDecidedBy(&PredicateStats::implicit_side, Stage::kShortcut, Sign::Zero, side(g1, g1, g3),
                  "implicit_side shortcut (repeated circle)");
  // Three circles through the common point d: its side w.r.t. each is zero, so the four side
  // signs decide the 2x2 determinant.
  const Vec3 d(0.3, 0.1, 0.7);
  ExpectDecidedBy(&PredicateStats::implicit_side, Stage::kShortcut, Sign::Zero,
                  side(GreatCircle::Edge(Vec3(0.1, 0.9, 0.2), d), GreatCircle::Edge(d, g2.a()),
                       GreatCircle::Edge(g2.b(), d)),
                  "implicit_side shortcut (side signs)");
  const Concurrent near = VerticalCircles(true), exact = VerticalCircles(false);
  const Sign s_near = ref(near.c1, near.c2, near.c3);
  ASSERT_NE(s_near, Sign::Zero);
  ASSERT_EQ(ref(exact.c1, exact.c2, exact.c3), Sign::Zero);
  ExpectDecidedBy(&PredicateStats::implicit_side, Stage::kRefine, s_near,
                  side(near.c1, near.c2, near.c3), "implicit_side refine");
  ExpectDecidedBy(&PredicateStats::implicit_side, Stage::kExpansion, Sign::Zero,
                  side(exact.c1, exact.c2, exact.c3), "implicit_side expansion");
  // Scaled by 2^130: outside the expansion-safe range [2^-120, 2^120] of the degree-6 form.
  ExpectDecidedBy(
      &PredicateStats::implicit_side, Stage::kGmp, Sign::Zero,
      side(ScaledCircle(exact.c1, 130), ScaledCircle(exact.c2, 130), ScaledCircle(exact.c3, 130)),
      "implicit_side gmp zero");
  ExpectDecidedBy(
      &PredicateStats::implicit_side, Stage::kGmp, s_near,
      side(ScaledCircle(near.c1, 130), ScaledCircle(near.c2, 130), ScaledCircle(near.c3, 130)),
      "implicit_side gmp non-zero");
}

// sign(t1 - t2) with t_i = (n_i . A) / (n_i . A - n_i . B), A = a - x, B = b - x (predicates.h).
Sign CompareAlongArcRef(const Vec3& x, const Vec3& a, const Vec3& b, const GreatCircle& d1,
                        const GreatCircle& d2) {
  const testing::QVec qa = testing::Sub(testing::Q(a), testing::Q(x));
  const testing::QVec qb = testing::Sub(testing::Q(b), testing::Q(x));
  const auto t = [&](const GreatCircle& d) {
    const testing::QVec n = testing::NormalQ(x, d);
    const mpq_class na = testing::Dot(n, qa);
    return mpq_class(na / (na - testing::Dot(n, qb)));
  };
  return testing::SignOfQ(t(d1) - t(d2));
}

TEST(StagesReached, CompareAlongArc) {
  const Vec3 o(0.0);
  const auto compare = [o](const Vec3& a, const Vec3& b, const GreatCircle& d1,
                           const GreatCircle& d2) {
    return [=] { return CompareAlongArc(o, a, b, d1, d2); };
  };
  const Vec3 ex(1, 0, 0), ey(0, 1, 0);
  const GreatCircle p1 = GreatCircle::Plane(Vec3(1, -0.5, 0.1));
  const GreatCircle p2 = GreatCircle::Plane(Vec3(1, -2, 0.1));
  ExpectDecidedBy(&PredicateStats::compare_along_arc, Stage::kTriage,
                  CompareAlongArcRef(o, ex, ey, p1, p2), compare(ex, ey, p1, p2),
                  "compare_along_arc triage");
  ExpectDecidedBy(&PredicateStats::compare_along_arc, Stage::kShortcut, Sign::Zero,
                  compare(ex, ey, p1, p1), "compare_along_arc shortcut (same circle)");
  // The arc from a over the top to b (opposite horizontal directions) crosses the two vertical
  // circles of VerticalCircles() at the same point, the z axis; nudged, one ulp apart.
  const Vec3 a(0.1, 0.3, 0.7), b(-0.1, -0.3, 0.7);
  const Concurrent near = VerticalCircles(true), exact = VerticalCircles(false);
  const Sign s_near = CompareAlongArcRef(o, a, b, near.c2, near.c3);
  ASSERT_NE(s_near, Sign::Zero);
  ASSERT_EQ(CompareAlongArcRef(o, a, b, exact.c2, exact.c3), Sign::Zero);
  ExpectDecidedBy(&PredicateStats::compare_along_arc, Stage::kRefine, s_near,
                  compare(a, b, near.c2, near.c3), "compare_along_arc refine");
  ExpectDecidedBy(&PredicateStats::compare_along_arc, Stage::kExpansion, Sign::Zero,
                  compare(a, b, exact.c2, exact.c3), "compare_along_arc expansion");
  ExpectDecidedBy(&PredicateStats::compare_along_arc, Stage::kGmp, s_near,
                  compare(Scaled(a, 130), Scaled(b, 130), ScaledCircle(near.c2, 130),
                          ScaledCircle(near.c3, 130)),
                  "compare_along_arc gmp");
}

// CompareAlongArc's one-pass triage: certain only with the right sign and the precondition met,
// on arcs crossed near one point (tiny determinant) and near an endpoint (tiny side value), at
// scales 2^-40 ... 2^40, edges and planes.
TEST(CompareAlongArcStages, TriageCertainOnlyWhenRight) {
  Rng rng(16);
  int certain = 0, uncertain = 0;
  for (int i = 0; i < 20000; ++i) {
    const double scale = std::ldexp(1.0, rng.Int(-40, 40));
    const Vec3 x = rng.Point() * scale, a = rng.Point() * scale, b = rng.Point() * scale;
    const auto crossing = [&](double t) {
      const Vec3 p = rng.Ulps(a + t * (b - a), 2);
      if (rng.Int(0, 3) == 0) {
        const Vec3 d = p - x, w = rng.Point();
        return GreatCircle::Plane(
            Vec3(d.y * w.z - d.z * w.y, d.z * w.x - d.x * w.z, d.x * w.y - d.y * w.x));
      }
      return GreatCircle::Edge(p, rng.Point() * scale);
    };
    const double t = i % 3 == 0 ? std::ldexp(1.0, rng.Int(-50, -1)) : 0.5 * (rng.Sym() + 1.0);
    const GreatCircle d1 = crossing(t), d2 = crossing(i % 2 ? t : 0.5 * (rng.Sym() + 1.0));
    const auto side = [&](const GreatCircle& d, const Vec3& v) {
      return testing::SignOfQ(
          testing::Dot(testing::NormalQ(x, d), testing::Sub(testing::Q(v), testing::Q(x))));
    };
    const bool precondition = side(d1, a) != side(d1, b) && side(d2, a) != side(d2, b);
    const auto s = CompareAlongArcTriage(x, a, b, d1, d2);
    if (!s) {
      ++uncertain;
      continue;
    }
    ++certain;
    ASSERT_TRUE(precondition) << i;
    ASSERT_NE(*s, Sign::Zero);
    ASSERT_EQ(*s, CompareAlongArcRef(x, a, b, d1, d2)) << i;
  }
  std::printf("compare_along_arc triage: %d certain, %d uncertain\n", certain, uncertain);
  EXPECT_GT(certain, 1000);
  EXPECT_GT(uncertain, 100);
}

TEST(Stages, TriageIsNeverCertainOnOverflow) {
  const double big = 0x1p1020;
  const Vec3 x(-big, -big, -big), a(big, 0, 0), b(0, big, 0), c(0, 0, big);
  EXPECT_FALSE(OrientTriage(x, a, b, c).has_value());
  EXPECT_EQ(OrientExact(x, a, b, c).stage, Stage::kGmp);
}

}  // namespace
}  // namespace nusselt::robust::internal
