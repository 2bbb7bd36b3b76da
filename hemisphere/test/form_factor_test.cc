// hemisphere/test/form_factor_test.cc — form factors and solid angles of spherical polygons
// against closed forms, against a 256-bit MPFR evaluation of Lambert's formula on the same input
// doubles, and against exact identities (hemisphere, closed box, additivity, reversal, scaling).
//
// The MPFR reference is the textbook formula (normalise, cross, atan2), independent of the
// library's difference-based evaluation; 256 bits absorb every cancellation that occurs here.
// Each random class checks the header's error bound (10 + 30 kappa) eps S / (2 pi), with S and
// kappa computed in MPFR as defined there, and prints the largest error it saw.
#include "nusselt/hemisphere/form_factor.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "nusselt/robust/error.h"
#include "nusselt/test_support/mpfr_number.h"
#include "nusselt/test_support/split_mix.h"

namespace nusselt::hemisphere {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEps = 0x1p-53;

using test_support::MpfrNumber;
using test_support::MpfrVec;
using test_support::Norm;
using test_support::Pi;
using test_support::ToMpfr;
using test_support::Unit;

// ---- Reference values and the header's error scales, all in 256 bits. ----
struct Reference {
  double ff = 0.0;        // Lambert's formula
  double omega = 0.0;     // solid angle (Van Oosterom-Strackee fan from N, valid in the hemisphere)
  double ff_bound = 0.0;  // (10 + 30 kappa) eps S / (2 pi)
  double omega_bound = 0.0;
  double ff_scale = 0.0;  // eps S / (2 pi): the unit in which errors are reported
  double kappa = 1.0;     // the radial stretch
};

Reference ComputeReference(const std::vector<Vec3>& d, const Vec3& n_in) {
  Reference ref;
  const std::size_t m = d.size();
  if (m < 3) return ref;
  const MpfrVec n = Unit(ToMpfr(n_in));
  std::vector<MpfrVec> raw, a;
  for (const Vec3& v : d) {
    raw.push_back(ToMpfr(v));
    a.push_back(Unit(raw.back()));
  }
  MpfrNumber ff, omega, s_ff, s_omega_v, s_omega_n, max_uu;
  double kappa = 1.0;
  // |d_j - d_i| / (max(|d_i|, |d_j|) |a_j - a_i|)
  auto stretch = [&](std::size_t i, std::size_t j) {
    const MpfrNumber du = Norm(a[j] - a[i]);
    if (du.Sgn() == 0) return;
    const double r = std::max(Norm(raw[i]).Double(), Norm(raw[j]).Double());
    kappa = std::max(kappa, (Norm(raw[j] - raw[i]) / (MpfrNumber(r) * du)).Double());
  };
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m;
    const MpfrVec c = Cross(a[i], a[j]);
    const MpfrNumber sc = Norm(c);
    const MpfrNumber gamma = Atan2(sc, Dot(a[i], a[j]));
    if (sc.Sgn() != 0) ff = ff + gamma * Dot(n, c) / sc;
    s_ff = s_ff + (gamma - Sin(gamma));
    omega = omega + MpfrNumber(2.0) * Atan2(Dot(n, c), MpfrNumber(1.0) + Dot(n, a[i]) +
                                                           Dot(n, a[j]) + Dot(a[i], a[j]));
    s_omega_n = s_omega_n + Norm(a[j] - a[i]);
    stretch(i, j);
  }
  for (std::size_t k = 1; k + 1 < m; ++k) {
    const MpfrNumber lu = Norm(a[k] - a[0]), lv = Norm(a[k + 1] - a[0]), le = Norm(a[k + 1] - a[k]);
    MpfrNumber l[3] = {lu, lv, le};
    std::sort(l, l + 3, [](const MpfrNumber& p, const MpfrNumber& q) { return p < q; });
    s_ff = s_ff + l[0] * l[1];
    s_omega_v = s_omega_v + l[0] * l[1];
    stretch(0, k);
  }
  stretch(0, m - 1);
  for (std::size_t k = 1; k < m; ++k) {
    const MpfrNumber uu = Dot(a[k] - a[0], a[k] - a[0]);
    if (max_uu < uu) max_uu = uu;
  }
  const double two_pi = 2.0 * kPi;
  ref.ff = (ff / (MpfrNumber(2.0) * Pi())).Double();
  ref.omega = omega.Double();
  ref.ff_scale = kEps * s_ff.Double() / two_pi;
  ref.ff_bound = (10.0 + 30.0 * kappa) * ref.ff_scale;
  ref.kappa = kappa;
  // The library picks the vertex apex when max |u_k|^2 <= 1; near the switch take the larger.
  const double muu = max_uu.Double();
  const double so = muu < 1.0 - 1e-9   ? s_omega_v.Double()
                    : muu > 1.0 + 1e-9 ? s_omega_n.Double()
                                       : std::max(s_omega_v.Double(), s_omega_n.Double());
  ref.omega_bound = (10.0 + 30.0 * kappa) * kEps * so;
  return ref;
}

// ---- Seeded generator and geometry helpers. ----
// The tests' random stream with a unit-vector draw.
class Rng : public test_support::SplitMix64 {
 public:
  explicit Rng(std::uint64_t seed) : SplitMix64(seed) {}
  Vec3 UnitVector() {
    for (;;) {
      const Vec3 v(Range(-1, 1), Range(-1, 1), Range(-1, 1));
      const double l = std::sqrt(glm::dot(v, v));
      if (l > 0.1 && l <= 1.0) return v / l;
    }
  }
};

// Right-handed orthonormal frame (t1, t2, w) with t1 x t2 = w.
struct Frame {
  Vec3 t1, t2, w;
};
Frame MakeFrame(const Vec3& w_in) {
  const Vec3 w = glm::normalize(w_in);
  const Vec3 h = std::fabs(w.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  const Vec3 t1 = glm::normalize(glm::cross(h, w));
  return {t1, glm::cross(w, t1), w};
}

// Angles around a circle, in increasing order, with gaps < pi (regular spacing with jitter).
std::vector<double> CircleAngles(Rng& rng, int m, double jitter) {
  std::vector<double> t(m);
  const double phase = rng.Range(0, 2 * kPi);
  for (int i = 0; i < m; ++i) t[i] = phase + 2 * kPi * (i + jitter * rng.Range(-0.5, 0.5)) / m;
  return t;
}

struct Case {
  std::vector<Vec3> d;
  Vec3 n;
};

// A planar star-shaped polygon seen from x: centre x + dist * c, plane normal tilted from c by
// `tilt`, m vertices at angular radius up to `size` * dist (radii in [r_min, 1] of that).
// Counter-clockwise seen from outside (the plane's normal points away from x).
std::vector<Vec3> PlanarStar(Rng& rng, const Vec3& x, const Vec3& c, double dist, double size,
                             double tilt, int m, double r_min, double jitter) {
  const Frame fc = MakeFrame(c);
  const double phi = rng.Range(0, 2 * kPi);
  const Vec3 axis = std::cos(phi) * fc.t1 + std::sin(phi) * fc.t2;
  // Rodrigues rotation of c by `tilt` about `axis` (perpendicular to c).
  const Vec3 normal = std::cos(tilt) * fc.w + std::sin(tilt) * glm::cross(axis, fc.w);
  const Frame fp = MakeFrame(normal);
  const Vec3 centre = x + dist * fc.w;
  std::vector<Vec3> d;
  for (double t : CircleAngles(rng, m, jitter)) {
    const double r = size * dist * rng.Range(r_min, 1.0);
    const Vec3 v = centre + r * (std::cos(t) * fp.t1 + std::sin(t) * fp.t2);
    d.push_back(v - x);  // rounded once, like the clipper's directions
  }
  return d;
}

bool InHemisphere(const std::vector<Vec3>& d, const Vec3& n) {
  for (const Vec3& v : d)
    if (glm::dot(v, n) < 0.0) return false;
  return true;
}

// Direction at elevation `el` above the horizon of n, azimuth `az`.
Vec3 AtElevation(const Vec3& n, double el, double az) {
  const Frame f = MakeFrame(n);
  return std::cos(el) * (std::cos(az) * f.t1 + std::sin(az) * f.t2) + std::sin(el) * f.w;
}

std::string Describe(const Case& c) {
  std::string s = "n = (" + std::to_string(c.n.x) + ", " + std::to_string(c.n.y) + ", " +
                  std::to_string(c.n.z) + "), d = {";
  char buf[128];
  for (const Vec3& v : c.d) {
    std::snprintf(buf, sizeof buf, " (%.17g, %.17g, %.17g)", v.x, v.y, v.z);
    s += buf;
  }
  return s + " }";
}

// Runs a class of random cases against the reference; checks the error bounds and (where
// `rel_tol` > 0) the relative error; prints the largest errors.
struct ClassStats {
  double max_rel_ff = 0.0, max_rel_omega = 0.0;  // relative errors
  double max_ratio_ff = 0.0;                     // error / (eps S / 2 pi)
  double max_ratio_kappa_ff = 0.0;               // error / (kappa eps S / 2 pi)
  double max_kappa = 1.0;
  double max_abs_ff = 0.0;
  int count = 0;
};

void Check(const Case& c, double rel_tol, ClassStats* st) {
  const Reference ref = ComputeReference(c.d, c.n);
  const PolygonMeasure got = Measure(c.d, c.n);
  ASSERT_EQ(got.form_factor, FormFactor(c.d, c.n)) << Describe(c);
  ASSERT_EQ(got.solid_angle, SolidAngle(c.d, c.n)) << Describe(c);
  const double eff = std::fabs(got.form_factor - ref.ff);
  const double eom = std::fabs(got.solid_angle - ref.omega);
  ASSERT_LE(eff, ref.ff_bound) << "form factor " << got.form_factor << " vs " << ref.ff << "\n"
                               << Describe(c);
  ASSERT_LE(eom, ref.omega_bound) << "solid angle " << got.solid_angle << " vs " << ref.omega
                                  << "\n"
                                  << Describe(c);
  const double rff = ref.ff != 0.0 ? eff / std::fabs(ref.ff) : eff;
  const double rom = ref.omega != 0.0 ? eom / std::fabs(ref.omega) : eom;
  if (rel_tol > 0.0) {
    ASSERT_LE(rff, rel_tol) << "form factor " << got.form_factor << " vs " << ref.ff << "\n"
                            << Describe(c);
    ASSERT_LE(rom, rel_tol) << "solid angle " << got.solid_angle << " vs " << ref.omega << "\n"
                            << Describe(c);
  }
  st->max_rel_ff = std::max(st->max_rel_ff, rff);
  st->max_rel_omega = std::max(st->max_rel_omega, rom);
  st->max_abs_ff = std::max(st->max_abs_ff, eff);
  if (ref.ff_scale > 0.0) {
    st->max_ratio_ff = std::max(st->max_ratio_ff, eff / ref.ff_scale);
    st->max_ratio_kappa_ff = std::max(st->max_ratio_kappa_ff, eff / (ref.kappa * ref.ff_scale));
  }
  st->max_kappa = std::max(st->max_kappa, ref.kappa);
  ++st->count;
}

void Print(const char* name, const ClassStats& st) {
  std::printf(
      "[ stats    ] %-20s %4d cases: max rel err FF %.3g, solid angle %.3g; max abs err FF %.3g;"
      " max err / (eps S / 2pi) %.3g, / (kappa eps S / 2pi) %.3g; max kappa %.3g\n",
      name, st.count, st.max_rel_ff, st.max_rel_omega, st.max_abs_ff, st.max_ratio_ff,
      st.max_ratio_kappa_ff, st.max_kappa);
}

// ---- Closed forms ----

// The rectangles of the closed forms, as polygons seen from the origin, counter-clockwise seen
// from outside.
std::vector<Vec3> ParallelRectangle(double a, double b, double c) {
  return {Vec3(0, 0, c), Vec3(a, 0, c), Vec3(a, b, c), Vec3(0, b, c)};
}
std::vector<Vec3> PerpendicularRectangle(double a, double b, double c) {
  return {Vec3(0, c, 0), Vec3(0, c, a), Vec3(b, c, a), Vec3(b, c, 0)};
}
const Vec3 kUp(0, 0, 1);

TEST(ClosedForm, ParallelRectangleKnownValues) {
  // Unit square at unit distance, corner above: (1/2pi) * 2 * (1/sqrt2) atan(1/sqrt2).
  EXPECT_NEAR(ParallelRectangleFormFactor(1, 1, 1),
              2.0 / std::sqrt(2.0) * std::atan(1.0 / std::sqrt(2.0)) / (2 * kPi), 1e-16);
  // Infinite plane quadrant -> 1/4; a zero side -> 0.
  EXPECT_NEAR(ParallelRectangleFormFactor(1e300, 1e300, 1), 0.25, 1e-16);
  EXPECT_EQ(ParallelRectangleFormFactor(0, 1, 1), 0.0);
  // Small rectangle: A B / (2 pi) * (1 - (A^2 + B^2)/... ) -> a b / (pi c^2) / 2 to first order.
  EXPECT_NEAR(ParallelRectangleFormFactor(1e-6, 2e-6, 1) / (2e-12 / (2 * kPi) * 2), 1.0, 1e-11);
}

TEST(ClosedForm, PerpendicularRectangleKnownValues) {
  // Infinitely high and wide wall at any distance: half the half-hemisphere's projected area,
  // (1/2pi)(pi/2 - 0) = 1/4.
  EXPECT_NEAR(PerpendicularRectangleFormFactor(1e300, 1e300, 1), 0.25, 1e-16);
  EXPECT_EQ(PerpendicularRectangleFormFactor(0, 1, 1), 0.0);
  EXPECT_EQ(PerpendicularRectangleFormFactor(1, 0, 1), 0.0);
  // Textbook form for a = b = c = 1: X = Y = 1.
  EXPECT_NEAR(PerpendicularRectangleFormFactor(1, 1, 1),
              (std::atan(1.0) - std::atan(1 / std::sqrt(2.0)) / std::sqrt(2.0)) / (2 * kPi), 1e-16);
}

TEST(ClosedForm, AgreeWithMpfrLambert) {
  Rng rng(11);
  double worst_par = 0.0, worst_perp = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double a = rng.LogRange(1e-6, 1e6), b = rng.LogRange(1e-6, 1e6), c = 1.0;
    const double par = ComputeReference(ParallelRectangle(a, b, c), kUp).ff;
    const double perp = ComputeReference(PerpendicularRectangle(a, b, c), kUp).ff;
    const double ep = std::fabs(ParallelRectangleFormFactor(a, b, c) - par) / par;
    const double eq = std::fabs(PerpendicularRectangleFormFactor(a, b, c) - perp) / perp;
    ASSERT_LE(ep, 1e-15) << a << " " << b;
    ASSERT_LE(eq, 1e-15) << a << " " << b;
    worst_par = std::max(worst_par, ep);
    worst_perp = std::max(worst_perp, eq);
  }
  std::printf("[ stats    ] closed forms vs MPFR Lambert: max rel err parallel %.3g, perp. %.3g\n",
              worst_par, worst_perp);
}

TEST(ClosedForm, RejectsBadArguments) {
  EXPECT_THROW(ParallelRectangleFormFactor(1, 1, 0), Error);
  EXPECT_THROW(ParallelRectangleFormFactor(-1, 1, 1), Error);
  EXPECT_THROW(PerpendicularRectangleFormFactor(1, NAN, 1), Error);
  EXPECT_THROW(PerpendicularRectangleFormFactor(1, 1, INFINITY), Error);
}

TEST(FormFactor, ParallelRectangles) {
  Rng rng(1);
  double worst = 0.0, worst_omega = 0.0;
  for (int i = 0; i < 5000; ++i) {
    // Sizes and distances over many decades (the form factor only depends on the ratios, the
    // magnitudes exercise the scaling).
    const double c = rng.LogRange(1e-3, 1e3);
    const double a = c * rng.LogRange(1e-6, 1e6), b = c * rng.LogRange(1e-6, 1e6);
    const double want = ParallelRectangleFormFactor(a, b, c);
    const std::vector<Vec3> d = ParallelRectangle(a, b, c);
    const double got = FormFactor(d, kUp);
    const double rel = std::fabs(got - want) / want;
    ASSERT_LE(rel, 1e-14) << "a " << a << " b " << b << " c " << c;
    worst = std::max(worst, rel);
    // Solid angle of the same rectangle: atan(a b / (c sqrt(a^2 + b^2 + c^2))).
    const double omega = std::atan2(a * b, c * std::sqrt(a * a + b * b + c * c));
    const double rel_o = std::fabs(SolidAngle(d, kUp) - omega) / omega;
    ASSERT_LE(rel_o, 1e-14) << "a " << a << " b " << b << " c " << c;
    worst_omega = std::max(worst_omega, rel_o);
  }
  std::printf("[ stats    ] parallel rectangles: max rel err FF %.3g, solid angle %.3g\n", worst,
              worst_omega);
}

TEST(FormFactor, PerpendicularRectangles) {
  Rng rng(2);
  double worst = 0.0;
  for (int i = 0; i < 5000; ++i) {
    // Heights from 1/10 to 10 times the distance, widths over many decades.
    const double c = rng.LogRange(1e-3, 1e3);
    const double a = c * rng.LogRange(0.1, 10), b = c * rng.LogRange(1e-6, 1e6);
    const double want = PerpendicularRectangleFormFactor(a, b, c);
    const double got = FormFactor(PerpendicularRectangle(a, b, c), kUp);
    const double rel = std::fabs(got - want) / want;
    ASSERT_LE(rel, 1e-13) << "a " << a << " b " << b << " c " << c;
    worst = std::max(worst, rel);
  }
  std::printf("[ stats    ] perpendicular rectangles: max rel err %.3g\n", worst);
}

TEST(FormFactor, ThinStripsOnTheHorizon) {
  // A perpendicular rectangle of height h = a / c << 1 is a strip hugging the horizon: FF ~ h^2
  // while Lambert's edge terms are O(1) and cancel; the curtain sum keeps the relative error at a
  // few eps for every h (header).
  Rng rng(4);
  double worst = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const double c = rng.LogRange(1e-3, 1e3);
    const double h = rng.LogRange(1e-12, 0.1);
    const double a = c * h, b = c * rng.LogRange(1e-3, 1e6);
    const double want = PerpendicularRectangleFormFactor(a, b, c);
    const double got = FormFactor(PerpendicularRectangle(a, b, c), kUp);
    const double rel = std::fabs(got - want) / want;
    ASSERT_LE(rel, 1e-13) << "a " << a << " b " << b << " c " << c;
    worst = std::max(worst, rel);
  }
  std::printf("[ stats    ] thin horizon strips: max rel err %.3g\n", worst);
}

TEST(FormFactorVsMpfr, PolygonsWithinHOfTheHorizon) {
  // Polygons whose vertices all lie within h of the horizon (elevations in [0, h], h = 1e-3 ..
  // 1e-12), against Lambert's formula in 256 bits on the same doubles: relative error <= 1e-12.
  // Quads (two low vertices, two high ones) and triangles, up to a radian wide, for N along z
  // (elevations exactly 0 possible) and for random N (every elevation rounded into the doubles).
  Rng rng(41);
  double worst = 0.0;
  int cases = 0;
  for (int e = 3; e <= 12; ++e) {
    const double h = std::pow(10.0, -e);
    for (int i = 0; i < 60; ++i) {
      const bool axis = i % 2 == 0;
      const Frame f = MakeFrame(axis ? kUp : rng.UnitVector());
      const Vec3 n = axis ? kUp : f.w;
      const double dist = rng.LogRange(1e-2, 1e2);
      const auto dir = [&](double phi, double elev) {
        return dist * (std::cos(elev) * (std::cos(phi) * f.t1 + std::sin(phi) * f.t2) +
                       std::sin(elev) * f.w);
      };
      const double phi0 = rng.Range(0, 2 * kPi), width = rng.LogRange(1e-2, 1.0);
      // The low side's arc rises to at most lo / cos(width / 2) < 0.35 h: below the high side.
      const double lo0 = axis && i % 4 == 0 ? 0.0 : 0.3 * h * rng.Range(0, 1);
      const double lo1 = axis && i % 4 == 0 ? 0.0 : 0.3 * h * rng.Range(0, 1);
      const double hi0 = h * rng.Range(0.7, 1.0), hi1 = h * rng.Range(0.7, 1.0);
      std::vector<Vec3> d;
      if (i % 3 == 2) {
        d = {dir(phi0, lo0), dir(phi0 + width, lo1), dir(phi0 + 0.5 * width, hi0)};
      } else {
        d = {dir(phi0, lo0), dir(phi0 + width, lo1), dir(phi0 + width, hi1), dir(phi0, hi0)};
      }
      if (axis && i % 4 == 0) {
        for (Vec3& v : d) {
          if (std::fabs(v.z) < 0.1 * h * dist) v.z = 0.0;  // exactly on the horizon
        }
      }
      Reference ref = ComputeReference(d, n);
      if (ref.ff < 0) {
        std::reverse(d.begin(), d.end());
        ref = ComputeReference(d, n);
      }
      ASSERT_GT(ref.ff, 0.0);
      const double got = FormFactor(d, n);
      const double rel = std::fabs(got - ref.ff) / ref.ff;
      ASSERT_LE(rel, 1e-12) << "h " << h << " case " << i << " ff " << ref.ff << " got " << got;
      worst = std::max(worst, rel);
      ++cases;
    }
  }
  std::printf("[ stats    ] %d polygons within 1e-3 .. 1e-12 of the horizon: max rel err %.3g\n",
              cases, worst);
}

TEST(FormFactor, RectanglesSeenFromAnOffsetPoint) {
  // Same configurations with x away from the origin: the directions are rounded once, so the
  // closed form applies only up to that rounding; the MPFR reference on the rounded directions
  // is exact, and the closed form agrees to the rounding's effect.
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    const Vec3 x(rng.Range(-10, 10), rng.Range(-10, 10), rng.Range(-10, 10));
    const double a = rng.LogRange(0.1, 10), b = rng.LogRange(0.1, 10), c = rng.LogRange(0.1, 10);
    std::vector<Vec3> d;
    for (const Vec3& v : ParallelRectangle(a, b, c)) d.push_back((x + v) - x);
    EXPECT_NEAR(FormFactor(d, kUp) / ParallelRectangleFormFactor(a, b, c), 1.0, 1e-12);
    d.clear();
    for (const Vec3& v : PerpendicularRectangle(a, b, c)) d.push_back((x + v) - x);
    EXPECT_NEAR(FormFactor(d, kUp) / PerpendicularRectangleFormFactor(a, b, c), 1.0, 1e-12);
  }
}

// ---- Random classes against MPFR ----

TEST(FormFactorVsMpfr, GenericStarPolygons) {
  Rng rng(100);
  ClassStats st;
  while (st.count < 3000) {
    Case c;
    c.n = rng.UnitVector();
    const Vec3 x(rng.Range(-10, 10), rng.Range(-10, 10), rng.Range(-10, 10));
    const Vec3 dir = AtElevation(c.n, rng.Range(0.2, 1.5707), rng.Range(0, 2 * kPi));
    c.d = PlanarStar(rng, x, dir, rng.LogRange(0.5, 20), rng.LogRange(0.01, 1.0), rng.Range(0, 1.2),
                     rng.Int(3, 12), rng.Range(0.2, 1.0), 0.9);
    if (!InHemisphere(c.d, c.n)) continue;
    Check(c, 0.0, &st);
    if (HasFatalFailure()) return;
  }
  Print("generic", st);
}

TEST(FormFactorVsMpfr, TinyFarPolygons) {
  // 1e-8 wide polygons at distance 1e3: FF ~ 1e-23, solid angle ~ 1e-22.
  Rng rng(101);
  ClassStats st;
  while (st.count < 3000) {
    Case c;
    c.n = rng.UnitVector();
    const Vec3 x(rng.Range(-1, 1), rng.Range(-1, 1), rng.Range(-1, 1));
    const Vec3 dir = AtElevation(c.n, rng.Range(0.3, 1.5707), rng.Range(0, 2 * kPi));
    c.d = PlanarStar(rng, x, dir, 1e3, 1e-11, rng.Range(0, 1.0), rng.Int(3, 10),
                     rng.Range(0.5, 1.0), 0.5);
    if (!InHemisphere(c.d, c.n)) continue;
    Check(c, 2e-15, &st);
    if (HasFatalFailure()) return;
  }
  Print("tiny far", st);
}

TEST(FormFactorVsMpfr, TinyNonConvexPolygonsNearTheHorizon) {
  // Star-shaped non-convex tiny polygons down to 1 degree above the horizon: relative accuracy
  // degrades like 1 / cos(theta) (theta from N), the bound holds throughout.
  Rng rng(102);
  ClassStats st;
  while (st.count < 2000) {
    Case c;
    c.n = rng.UnitVector();
    const Vec3 x(rng.Range(-1, 1), rng.Range(-1, 1), rng.Range(-1, 1));
    const Vec3 dir = AtElevation(c.n, rng.Range(0.0175, 0.3), rng.Range(0, 2 * kPi));
    c.d = PlanarStar(rng, x, dir, rng.LogRange(1, 1e4), rng.LogRange(1e-12, 1e-4),
                     rng.Range(0, 1.0), rng.Int(5, 14), 0.2, 0.9);
    if (!InHemisphere(c.d, c.n)) continue;
    Check(c, 1e-13, &st);
    if (HasFatalFailure()) return;
  }
  Print("tiny near horizon", st);
}

TEST(FormFactorVsMpfr, EdgeOnPolygons) {
  // Polygons whose plane nearly contains x: tilt pi/2 - 10^-k; only the absolute bound holds.
  Rng rng(103);
  ClassStats st;
  while (st.count < 2000) {
    Case c;
    c.n = rng.UnitVector();
    const Vec3 x(rng.Range(-5, 5), rng.Range(-5, 5), rng.Range(-5, 5));
    const Vec3 dir = AtElevation(c.n, rng.Range(0.3, 1.5707), rng.Range(0, 2 * kPi));
    const double tilt = kPi / 2 - std::pow(10.0, -rng.Range(2, 12));
    c.d = PlanarStar(rng, x, dir, rng.LogRange(1, 100), rng.LogRange(1e-6, 0.3), tilt,
                     rng.Int(3, 10), 0.3, 0.9);
    if (!InHemisphere(c.d, c.n)) continue;
    Check(c, 0.0, &st);
    if (HasFatalFailure()) return;
  }
  Print("edge-on", st);
}

TEST(FormFactorVsMpfr, ExactlyEdgeOnPolygonsHaveZeroMeasure) {
  // All directions in the plane y = 0 through x: the polygon is an arc traced back and forth.
  Rng rng(104);
  ClassStats st;
  for (int i = 0; i < 1000; ++i) {
    Case c;
    c.n = glm::normalize(Vec3(rng.Range(-0.5, 0.5), rng.Range(-1, 1), 1.0));
    const int m = rng.Int(3, 8);
    for (int k = 0; k < m; ++k) {
      const double t = rng.Range(0.1, kPi - 0.1);  // keeps z > 0: inside N's hemisphere here
      c.d.push_back(rng.LogRange(0.1, 10) * Vec3(std::cos(t), 0.0, std::sin(t)));
    }
    if (!InHemisphere(c.d, c.n)) continue;
    Check(c, 0.0, &st);
    if (HasFatalFailure()) return;
    EXPECT_LE(std::fabs(FormFactor(c.d, c.n)), 1e-15);
  }
  Print("exactly edge-on", st);
}

// Sutherland-Hodgman clip of a direction polygon by n . d >= 0 with n an axis (so that the new
// vertices lie exactly on the horizon: their n-component is set to 0).
std::vector<Vec3> ClipToHorizon(const std::vector<Vec3>& d, int axis, double sign) {
  auto h = [&](const Vec3& v) { return sign * v[axis]; };
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const Vec3& p = d[i];
    const Vec3& q = d[(i + 1) % d.size()];
    if (h(p) >= 0) out.push_back(p);
    if ((h(p) > 0 && h(q) < 0) || (h(p) < 0 && h(q) > 0)) {
      const double t = h(p) / (h(p) - h(q));
      Vec3 r = p + t * (q - p);
      r[axis] = 0.0;
      out.push_back(r);
    }
  }
  return out;
}

TEST(FormFactorVsMpfr, StraddlingTheHorizonAfterClipping) {
  Rng rng(105);
  ClassStats st;
  while (st.count < 3000) {
    Case c;
    const int axis = rng.Int(0, 2);
    const double sign = rng.Int(0, 1) ? 1.0 : -1.0;
    c.n = Vec3(0.0);
    c.n[axis] = sign;
    const Vec3 x(rng.Range(-5, 5), rng.Range(-5, 5), rng.Range(-5, 5));
    const Vec3 dir = AtElevation(c.n, rng.Range(-0.6, 0.6), rng.Range(0, 2 * kPi));
    // Convex (all radii equal), so the clipped polygon is convex and simple.
    const std::vector<Vec3> full =
        PlanarStar(rng, x, dir, rng.LogRange(0.5, 50), rng.LogRange(1e-4, 1.0), rng.Range(0, 1.2),
                   rng.Int(3, 12), 1.0, 0.9);
    c.d = ClipToHorizon(full, axis, sign);
    if (c.d.size() < 3 || !InHemisphere(c.d, c.n)) continue;
    Check(c, 0.0, &st);
    if (HasFatalFailure()) return;
  }
  Print("straddling horizon", st);
}

TEST(FormFactorVsMpfr, NearlyHemisphericalPolygons) {
  // m vertices at height h above the horizon and distance 1 from the axis: FF -> 1 as h -> 0.
  Rng rng(106);
  ClassStats st;
  while (st.count < 2000) {
    Case c;
    c.n = rng.UnitVector();
    const Frame f = MakeFrame(c.n);
    const double h = std::pow(10.0, -rng.Range(1, 12));
    for (double t : CircleAngles(rng, rng.Int(4, 16), 0.5)) {
      c.d.push_back(rng.LogRange(0.1, 10) *
                    (std::cos(t) * f.t1 + std::sin(t) * f.t2 + h * rng.Range(0.5, 1) * f.w));
    }
    if (!InHemisphere(c.d, c.n)) continue;
    Check(c, 1e-14, &st);
    if (HasFatalFailure()) return;
  }
  Print("near hemisphere", st);
}

// ---- Exact identities ----

TEST(FormFactor, HemisphereFromHorizonVertices) {
  Rng rng(200);
  for (int i = 0; i < 2000; ++i) {
    const int axis = rng.Int(0, 2);
    const double sign = rng.Int(0, 1) ? 1.0 : -1.0;
    Vec3 n(0.0);
    n[axis] = sign;
    const int m = i == 0 ? 4 : rng.Int(4, 20);
    const std::vector<double> t =
        i == 0 ? std::vector<double>{0, kPi / 2, kPi, 3 * kPi / 2} : CircleAngles(rng, m, 0.8);
    std::vector<Vec3> d;
    for (double a : t) {
      // Counter-clockwise seen from outside above the horizon: (cos, sin) in the frame (u, v)
      // with u x v = n.
      const int iu = (axis + 1) % 3, iv = (axis + 2) % 3;
      Vec3 v(0.0);
      v[iu] = std::cos(a) * sign;
      v[iv] = std::sin(a);
      d.push_back(rng.LogRange(1e-3, 1e3) * v);
    }
    const PolygonMeasure got = Measure(d, n);
    ASSERT_NEAR(got.form_factor, 1.0, 1e-15) << i;
    ASSERT_NEAR(got.solid_angle / (2 * kPi), 1.0, 1e-15) << i;
    std::reverse(d.begin(), d.end());
    const PolygonMeasure rev = Measure(d, n);
    ASSERT_NEAR(rev.form_factor, -1.0, 1e-15) << i;
    ASSERT_NEAR(rev.solid_angle / (2 * kPi), -1.0, 1e-15) << i;
  }
}

TEST(FormFactor, HemisphereSplitThroughTheZenith) {
  const Vec3 n(0, 0, 1), ex(1, 0, 0), ey(0, 1, 0);
  const std::vector<Vec3> half1 = {ex, ey, -ex, n}, half2 = {-ex, -ey, ex, n};
  const PolygonMeasure m1 = Measure(half1, n), m2 = Measure(half2, n);
  EXPECT_NEAR(m1.form_factor, 0.5, 1e-16);
  EXPECT_NEAR(m2.form_factor, 0.5, 1e-16);
  EXPECT_NEAR(m1.solid_angle, kPi, 4e-16);
  EXPECT_NEAR(m1.form_factor + m2.form_factor, 1.0, 1e-16);
  EXPECT_NEAR(m1.solid_angle + m2.solid_angle, 2 * kPi, 1e-15);
  // An octant: solid angle pi/2, form factor 1/4 (a quarter of the hemisphere's projected disc).
  const std::vector<Vec3> octant = {ex, ey, n};
  EXPECT_NEAR(FormFactor(octant, n), 0.25, 1e-16);
  EXPECT_NEAR(SolidAngle(octant, n), kPi / 2, 4e-16);
}

struct Box {
  Vec3 lo, hi;
};
// The six faces of a box, each counter-clockwise around its outward normal: seen from a point
// inside they are counter-clockwise seen from outside the sphere, as FormFactor expects.
std::vector<std::vector<Vec3>> BoxFaces(const Box& b) {
  const Vec3 l = b.lo, h = b.hi;
  auto p = [&](int i, int j, int k) { return Vec3(i ? h.x : l.x, j ? h.y : l.y, k ? h.z : l.z); };
  return {
      {p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1)},  // top, +z
      {p(0, 0, 0), p(0, 1, 0), p(1, 1, 0), p(1, 0, 0)},  // bottom, -z
      {p(1, 0, 0), p(1, 1, 0), p(1, 1, 1), p(1, 0, 1)},  // +x
      {p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), p(0, 1, 0)},  // -x
      {p(0, 1, 0), p(0, 1, 1), p(1, 1, 1), p(1, 1, 0)},  // +y
      {p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1)},  // -y
  };
}

TEST(FormFactor, ClosedBoxSeenFromTheFloorSumsToOne) {
  Rng rng(300);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Box box = i == 0 ? Box{Vec3(0), Vec3(1)}
                           : Box{Vec3(rng.Range(-3, 0), rng.Range(-3, 0), rng.Range(-3, 3)),
                                 Vec3(rng.Range(0.01, 3), rng.Range(0.01, 3), 0)};
    Box b = box;
    if (i != 0) b.hi.z = b.lo.z + rng.LogRange(1e-3, 1e3);
    // x on the floor (exactly: same z), normal up; the walls' bottom edges lie on the horizon.
    const Vec3 x = i == 0 ? Vec3(0.5, 0.5, 0.0)
                          : Vec3(rng.Range(b.lo.x, b.hi.x), rng.Range(b.lo.y, b.hi.y), b.lo.z);
    if (x.x <= b.lo.x || x.x >= b.hi.x || x.y <= b.lo.y || x.y >= b.hi.y) continue;
    const std::vector<std::vector<Vec3>> faces = BoxFaces(b);
    double ff = 0.0, omega = 0.0;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (f == 1) continue;  // the floor, containing x
      std::vector<Vec3> d;
      for (const Vec3& v : faces[f]) d.push_back(v - x);
      const PolygonMeasure m = Measure(d, Vec3(0, 0, 1));
      ASSERT_GE(m.form_factor, 0.0);
      ff += m.form_factor;
      omega += m.solid_angle;
    }
    ASSERT_NEAR(ff, 1.0, 1e-14) << i;
    ASSERT_NEAR(omega / (2 * kPi), 1.0, 1e-14) << i;
    worst = std::max(worst, std::fabs(ff - 1.0));
  }
  std::printf("[ stats    ] closed box from the floor: max |sum FF - 1| %.3g\n", worst);
}

TEST(FormFactor, ClosedBoxSeenFromInside) {
  // x strictly inside, a random unit normal: the faces straddle the horizon, so only the
  // Lambert integral over the whole sphere applies: sum over all faces of the signed FF
  // integrand is the integral of cos over the sphere, 0; and the sum of solid angles is not
  // meaningful without clipping. This checks the signed additivity of Lambert's formula over
  // faces that are not clipped (a documented property beyond the preconditions).
  Rng rng(301);
  for (int i = 0; i < 500; ++i) {
    const Box b{Vec3(-1, -2, -0.5), Vec3(2, 1, 0.5)};
    const Vec3 x(rng.Range(-0.9, 1.9), rng.Range(-1.9, 0.9), rng.Range(-0.4, 0.4));
    const Vec3 n = rng.UnitVector();
    double ff = 0.0;
    for (const std::vector<Vec3>& face : BoxFaces(b)) {
      std::vector<Vec3> d;
      for (const Vec3& v : face) d.push_back(v - x);
      ff += FormFactor(d, n);
    }
    ASSERT_NEAR(ff, 0.0, 1e-14) << i;
  }
}

TEST(FormFactor, AdditivityAlongADiagonal) {
  Rng rng(400);
  double worst_rel = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 n = rng.UnitVector();
    const Vec3 x(rng.Range(-1, 1), rng.Range(-1, 1), rng.Range(-1, 1));
    const bool tiny = i % 2 == 1;
    const Vec3 dir = AtElevation(n, rng.Range(0.2, 1.5707), rng.Range(0, 2 * kPi));
    // Convex polygons (equal radii): every diagonal splits them into two simple polygons.
    const std::vector<Vec3> d =
        PlanarStar(rng, x, dir, tiny ? 1e3 : rng.LogRange(0.5, 5), tiny ? 1e-11 : 0.7,
                   rng.Range(0, 1.0), rng.Int(4, 12), 1.0, 0.9);
    if (!InHemisphere(d, n)) continue;
    const std::size_t j = static_cast<std::size_t>(rng.Int(2, static_cast<int>(d.size()) - 2));
    const std::vector<Vec3> p1(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(j) + 1);
    std::vector<Vec3> p2(d.begin() + static_cast<std::ptrdiff_t>(j), d.end());
    p2.push_back(d[0]);
    const PolygonMeasure whole = Measure(d, n), m1 = Measure(p1, n), m2 = Measure(p2, n);
    const double rel = std::fabs(m1.form_factor + m2.form_factor - whole.form_factor) /
                       std::fabs(whole.form_factor);
    const double rel_o = std::fabs(m1.solid_angle + m2.solid_angle - whole.solid_angle) /
                         std::fabs(whole.solid_angle);
    ASSERT_LE(rel, 1e-14) << i;
    ASSERT_LE(rel_o, 1e-14) << i;
    worst_rel = std::max({worst_rel, rel, rel_o});
  }
  std::printf("[ stats    ] additivity: max rel defect %.3g\n", worst_rel);
}

TEST(FormFactor, ReversalNegates) {
  Rng rng(500);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 n = rng.UnitVector();
    const Vec3 x(rng.Range(-1, 1), rng.Range(-1, 1), rng.Range(-1, 1));
    const Vec3 dir = AtElevation(n, rng.Range(0.2, 1.5707), rng.Range(0, 2 * kPi));
    std::vector<Vec3> d = PlanarStar(rng, x, dir, i % 2 ? 1e3 : 2.0, i % 2 ? 1e-11 : 0.5,
                                     rng.Range(0, 1.0), rng.Int(3, 12), 0.3, 0.9);
    if (!InHemisphere(d, n)) continue;
    const PolygonMeasure fwd = Measure(d, n);
    ASSERT_GT(fwd.form_factor, 0.0);
    ASSERT_GT(fwd.solid_angle, 0.0);
    std::reverse(d.begin(), d.end());
    const PolygonMeasure rev = Measure(d, n);
    ASSERT_NEAR(rev.form_factor / fwd.form_factor, -1.0, 1e-14) << i;
    ASSERT_NEAR(rev.solid_angle / fwd.solid_angle, -1.0, 1e-14) << i;
    // Rotating the vertex list changes nothing beyond rounding either.
    std::rotate(d.begin(), d.begin() + 1, d.end());
    ASSERT_NEAR(FormFactor(d, n) / fwd.form_factor, -1.0, 1e-14) << i;
  }
}

TEST(FormFactor, PowerOfTwoScalingIsExact) {
  Rng rng(600);
  for (int i = 0; i < 500; ++i) {
    const Vec3 n = rng.UnitVector();
    const Vec3 dir = AtElevation(n, rng.Range(0.2, 1.5707), rng.Range(0, 2 * kPi));
    const std::vector<Vec3> d =
        PlanarStar(rng, Vec3(0.3, 0.1, -0.2), dir, 5.0, 0.3, 0.5, rng.Int(3, 9), 0.3, 0.9);
    if (!InHemisphere(d, n)) continue;
    const PolygonMeasure base = Measure(d, n);
    for (int e : {-1000, -300, -1, 1, 300, 1000}) {
      std::vector<Vec3> s;
      for (const Vec3& v : d)
        s.push_back(Vec3(std::ldexp(v.x, e), std::ldexp(v.y, e), std::ldexp(v.z, e)));
      const PolygonMeasure got = Measure(s, std::ldexp(1.0, e / 2) * n);
      EXPECT_EQ(got.form_factor, base.form_factor) << e;
      EXPECT_EQ(got.solid_angle, base.solid_angle) << e;
    }
    // Per-vertex powers of two change the differences, not the polygon: equal to rounding.
    std::vector<Vec3> s;
    for (const Vec3& v : d) s.push_back(std::ldexp(1.0, rng.Int(-20, 20)) * v);
    EXPECT_NEAR(FormFactor(s, n), base.form_factor, 1e-15);
  }
}

TEST(FormFactor, DegenerateAndBadInput) {
  const Vec3 n(0, 0, 1);
  // Fewer than three vertices: no area.
  EXPECT_EQ(FormFactor(std::vector<Vec3>{}, n), 0.0);
  EXPECT_EQ(SolidAngle(std::vector<Vec3>{Vec3(1, 0, 1), Vec3(0, 1, 1)}, n), 0.0);
  // Repeated vertices contribute nothing (no 0/0).
  const std::vector<Vec3> tri = {Vec3(1, 0, 1), Vec3(0, 1, 1), Vec3(0, 0, 1)};
  const std::vector<Vec3> rep = {Vec3(1, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1), Vec3(0, 2, 2),
                                 Vec3(0, 0, 1)};
  EXPECT_NEAR(FormFactor(rep, n), FormFactor(tri, n), 1e-16);
  EXPECT_NEAR(SolidAngle(rep, n), SolidAngle(tri, n), 1e-16);
  const std::vector<Vec3> point = {Vec3(1, 2, 3), Vec3(2, 4, 6), Vec3(0.5, 1, 1.5)};
  EXPECT_NEAR(FormFactor(point, n), 0.0, 1e-28);
  EXPECT_NEAR(SolidAngle(point, n), 0.0, 1e-28);
  // The normal need not be unit length.
  EXPECT_EQ(FormFactor(tri, 8.0 * n), FormFactor(tri, n));
  // Bad input.
  EXPECT_THROW(FormFactor(std::vector<Vec3>{Vec3(1, 0, 1), Vec3(NAN, 1, 1), Vec3(0, 0, 1)}, n),
               Error);
  EXPECT_THROW(FormFactor(tri, Vec3(0, 0, INFINITY)), Error);
  EXPECT_THROW(FormFactor(tri, Vec3(0.0)), Error);
  try {
    FormFactor(std::vector<Vec3>{Vec3(1, 0, 1), Vec3(0.0), Vec3(0, 0, 1)}, n);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kDegenerateInput);
  }
}

}  // namespace
}  // namespace nusselt::hemisphere
