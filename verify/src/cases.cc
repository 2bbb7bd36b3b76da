// verify/src/cases.cc — the seeded case generators of cases.h.
//
// Determinism: every case is a function of (class, seed, index) alone. The random stream is
// splitmix64 seeded from a mix of the seed, the index and a per-(predicate, class) stream number;
// doubles come from the top 53 bits of a draw, integers from a draw modulo the range. No
// std:: distribution is used (their output differs between standard libraries), every random
// draw is its own statement (argument evaluation order is unspecified in C++), and the
// constructions use only correctly rounded IEEE operations (+, -, *, /, ldexp, nextafter), which
// this target compiles with -ffp-contract=off, so the cases are the same on every machine.
//
// Structure: each predicate has one builder per class. The R and D builders draw their points
// from a Sampler (uniform in [-1, 1] for R and D; random binary exponents per point or per
// coordinate for X), so class X reuses the R, D and Z constructions at extreme and mixed scales,
// and adds whole-case scalings by 2^k, subnormal cases and tiny configurations far from the
// origin. A construction that would leave the finite range is redrawn (see IsFinite()).
#include "cases.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "rng.h"

namespace nusselt::verify {
namespace {

// ---------------------------------------------------------------------------------------------
// Random stream.

using Rng = SplitMixStream;  // rng.h

// ---------------------------------------------------------------------------------------------
// Vector helpers (written out so that no library decides the operation order).

Vec3 Cross(const Vec3& u, const Vec3& v) {
  return Vec3(u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x);
}
double Dot(const Vec3& u, const Vec3& v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
double MaxAbs(const Vec3& v) {
  return std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
}
Vec3 Ldexp(const Vec3& v, int k) {
  return Vec3(std::ldexp(v.x, k), std::ldexp(v.y, k), std::ldexp(v.z, k));
}
// Binary exponent of the largest coordinate (0 for the zero vector).
int MaxExponent(const Vec3& v) {
  const double m = MaxAbs(v);
  return m == 0.0 || !std::isfinite(m) ? 0 : std::ilogb(m);
}
// v scaled by a power of two so that its largest coordinate lies in [1, 2) (0 stays 0). Used for
// constructions only, so that cross products of points at extreme scales stay finite.
Vec3 Normalized(const Vec3& v) { return Ldexp(v, -MaxExponent(v)); }
using robust::IsFinite;
bool IsFinite(const GreatCircle& c) {
  return c.is_plane() ? IsFinite(c.n()) : IsFinite(c.a()) && IsFinite(c.b());
}

// v moved by k ulps (k > 0 up, k < 0 down).
double Ulps(double v, int k) {
  for (; k > 0; --k) v = std::nextafter(v, std::numeric_limits<double>::infinity());
  for (; k < 0; ++k) v = std::nextafter(v, -std::numeric_limits<double>::infinity());
  return v;
}
// Each coordinate, with probability 1/2, moved by up to max_ulps ulps. Zero coordinates are left
// alone (one ulp of 0 is a subnormal, which belongs to class X).
Vec3 Jitter(Rng& r, Vec3 p, int max_ulps) {
  for (int i = 0; i < 3; ++i) {
    if (p[i] != 0.0 && r.Chance(1, 2)) {
      const int k = r.Int(-max_ulps, max_ulps);
      p[i] = Ulps(p[i], k);
    }
  }
  return p;
}

// A random real in [lo, hi] (lo < hi), rounded.
double Between(Rng& r, double lo, double hi) {
  const double u = r.Unit();
  return lo + u * (hi - lo);
}
// A random nonzero factor: magnitude in [lo, hi], random sign.
double SignedBetween(Rng& r, double lo, double hi) {
  const double m = Between(r, lo, hi);
  return r.Chance(1, 2) ? -m : m;
}

// ---------------------------------------------------------------------------------------------
// Point sources.

// Draws the points of the R and D constructions. Uniform in [-1, 1]^3 by default; for class X
// each point (or each coordinate) gets its own binary exponent in [lo, hi].
struct Sampler {
  enum class Mode { kUniform, kPerPoint, kPerCoordinate };
  Mode mode = Mode::kUniform;
  int lo = 0;
  int hi = 0;

  Vec3 Point(Rng& r) const {
    Vec3 p;
    int k = 0;
    if (mode == Mode::kPerPoint) k = r.Int(lo, hi);
    for (int i = 0; i < 3; ++i) {
      if (mode == Mode::kPerCoordinate) k = r.Int(lo, hi);
      const double s = r.Sym();
      p[i] = std::ldexp(s, k);
    }
    return p;
  }
  // A power of two typical of the points (for scaling unit-size constructed directions).
  int Scale(Rng& r) const { return mode == Mode::kUniform ? 0 : r.Int(lo, hi); }
};

const Sampler kUniform{};

// Small dyadic coordinates for class Z: integers in [-4, 4] divided by 1, 2 or 4. Every sum,
// difference and product the Z constructions form stays exact in double.
double SmallDyadic(Rng& r) {
  const int n = r.Int(-4, 4);
  const int k = r.Int(0, 2);
  return std::ldexp(static_cast<double>(n), -k);
}
Vec3 SmallDyadicPoint(Rng& r) {
  const double u = SmallDyadic(r);
  const double v = SmallDyadic(r);
  const double w = SmallDyadic(r);
  return Vec3(u, v, w);
}
// Small integers in [-3, 3], for exact multipliers and normals.
Vec3 SmallIntVector(Rng& r) {
  const int u = r.Int(-3, 3);
  const int v = r.Int(-3, 3);
  const int w = r.Int(-3, 3);
  return Vec3(u, v, w);
}

template <class T, std::size_t N>
void Shuffle(Rng& r, std::array<T, N>& v) {
  for (std::size_t i = N - 1; i > 0; --i) {
    const auto j = static_cast<std::size_t>(r.Int(0, static_cast<int>(i)));
    std::swap(v[i], v[j]);
  }
}

GreatCircle Reversed(const GreatCircle& c) {
  return c.is_plane() ? GreatCircle::Plane(-c.n()) : GreatCircle::Edge(c.b(), c.a());
}
// Reverses the circle with probability 1/2 (edges) or 1/4 (planes: the horizon normal mostly
// keeps its orientation).
GreatCircle MaybeReversed(Rng& r, const GreatCircle& c) {
  return r.Chance(1, c.is_plane() ? 4 : 2) ? Reversed(c) : c;
}
GreatCircle JitterCircle(Rng& r, const GreatCircle& c, int max_ulps) {
  if (c.is_plane()) return GreatCircle::Plane(Jitter(r, c.n(), max_ulps));
  const Vec3 a = Jitter(r, c.a(), max_ulps);
  const Vec3 b = Jitter(r, c.b(), max_ulps);
  return GreatCircle::Edge(a, b);
}
// Unit-size direction of the circle's normal as seen from x (constructions only).
Vec3 NormalDirection(const Vec3& x, const GreatCircle& c) {
  if (c.is_plane()) return Normalized(c.n());
  return Normalized(Cross(Normalized(c.a() - x), Normalized(c.b() - x)));
}
GreatCircle RandomEdge(Rng& r, const Sampler& s) {
  const Vec3 a = s.Point(r);
  const Vec3 b = s.Point(r);
  return GreatCircle::Edge(a, b);
}
// A horizon-like plane circle: a random normal, at a random scale for class X (its sign does not
// depend on the scale).
GreatCircle RandomPlane(Rng& r, const Sampler& s) { return GreatCircle::Plane(s.Point(r)); }

// Applies f to every position and g to every plane normal of a circle.
template <class F, class G>
GreatCircle MapCircle(const GreatCircle& c, F&& f, G&& g) {
  if (c.is_plane()) return GreatCircle::Plane(g(c.n()));
  const Vec3 a = f(c.a());
  const Vec3 b = f(c.b());
  return GreatCircle::Edge(a, b);
}

// ---------------------------------------------------------------------------------------------
// Cases as uniform structures, so that class X can transform any of them.

template <class F, class G>
OrientCase Map(const OrientCase& k, F&& f, G&&) {
  return {f(k.x), f(k.a), f(k.b), f(k.c)};
}
template <class F, class G>
PlaneSideCase Map(const PlaneSideCase& k, F&& f, G&& g) {
  return {f(k.x), g(k.n), f(k.v)};
}
template <class F, class G>
ImplicitSideCase Map(const ImplicitSideCase& k, F&& f, G&& g) {
  return {f(k.x), MapCircle(k.c1, f, g), MapCircle(k.c2, f, g), MapCircle(k.c3, f, g)};
}
template <class F, class G>
CompareAlongArcCase Map(const CompareAlongArcCase& k, F&& f, G&& g) {
  return {f(k.x), f(k.a), f(k.b), MapCircle(k.d1, f, g), MapCircle(k.d2, f, g)};
}

// Largest binary exponent over all positions of a case (normals excluded).
template <class Case>
int MaxPositionExpo(const Case& k) {
  int e = std::numeric_limits<int>::min();
  auto f = [&](const Vec3& v) {
    if (MaxAbs(v) != 0.0) e = std::max(e, MaxExponent(v));
    return v;
  };
  auto g = [](const Vec3& v) { return v; };
  (void)Map(k, f, g);
  return e == std::numeric_limits<int>::min() ? 0 : e;
}

bool IsFinite(const OrientCase& k) {
  return IsFinite(k.x) && IsFinite(k.a) && IsFinite(k.b) && IsFinite(k.c);
}
bool IsFinite(const PlaneSideCase& k) { return IsFinite(k.x) && IsFinite(k.n) && IsFinite(k.v); }
bool IsFinite(const ImplicitSideCase& k) {
  return IsFinite(k.x) && IsFinite(k.c1) && IsFinite(k.c2) && IsFinite(k.c3);
}
bool IsFinite(const CompareAlongArcCase& k) {
  return IsFinite(k.x) && IsFinite(k.a) && IsFinite(k.b) && IsFinite(k.d1) && IsFinite(k.d2);
}

// ---------------------------------------------------------------------------------------------
// Orient.

OrientCase OrientR(Rng& r, const Sampler& s) {
  const Vec3 x = s.Point(r);
  const Vec3 a = s.Point(r);
  const Vec3 b = s.Point(r);
  const Vec3 c = s.Point(r);
  return {x, a, b, c};
}

// Four points on (or near) one plane or line, from rounded constructions, then moved by a few
// ulps, in random roles.
OrientCase OrientD(Rng& r, const Sampler& s) {
  std::array<Vec3, 4> p;
  switch (r.Int(0, 5)) {
    case 0: {  // p3 = p0 + u (p1 - p0) + v (p2 - p0)
      p[0] = s.Point(r);
      p[1] = s.Point(r);
      p[2] = s.Point(r);
      const double u = 2.0 * r.Sym();
      const double v = 2.0 * r.Sym();
      p[3] = p[0] + u * (p[1] - p[0]) + v * (p[2] - p[0]);
      break;
    }
    case 1: {  // three nearly collinear points: p2 = p0 + t (p1 - p0)
      p[0] = s.Point(r);
      p[1] = s.Point(r);
      const double t = 3.0 * r.Sym();
      p[2] = p[0] + t * (p[1] - p[0]);
      p[3] = s.Point(r);
      break;
    }
    case 2: {  // all four on the plane o + span(e1, e2)
      const Vec3 o = s.Point(r);
      const Vec3 e1 = s.Point(r);
      const Vec3 e2 = s.Point(r);
      for (Vec3& q : p) {
        const double u = r.Sym();
        const double v = r.Sym();
        q = o + u * e1 + v * e2;
      }
      break;
    }
    case 3: {  // a small planar cluster around o (spread 2^-5 .. 2^-40 of |o|)
      const Vec3 o = s.Point(r);
      const int k = MaxExponent(o) - r.Int(5, 40);
      const Vec3 e1 = Ldexp(kUniform.Point(r), k);
      const Vec3 e2 = Ldexp(kUniform.Point(r), k);
      for (Vec3& q : p) {
        const double u = r.Sym();
        const double v = r.Sym();
        q = o + (u * e1 + v * e2);
      }
      break;
    }
    case 4: {  // two nearly coincident points
      p[0] = s.Point(r);
      p[1] = Jitter(r, p[0], 4);
      p[2] = s.Point(r);
      p[3] = s.Point(r);
      break;
    }
    default: {  // four nearly collinear points: the determinant is of the order of ulp^2, beyond
                // double-word precision, so the expansion stage has work
      const Vec3 o = s.Point(r);
      const Vec3 e = s.Point(r);
      for (Vec3& q : p) {
        const double t = 2.0 * r.Sym();
        q = o + t * e;
      }
      break;
    }
  }
  if (r.Chance(3, 4)) {
    for (Vec3& q : p) q = Jitter(r, q, 3);
  }
  Shuffle(r, p);
  return {p[0], p[1], p[2], p[3]};
}

// Exactly degenerate small dyadic configurations (and some generic small ones, so that all three
// signs occur).
OrientCase OrientZ(Rng& r) {
  std::array<Vec3, 4> p;
  for (Vec3& q : p) q = SmallDyadicPoint(r);
  switch (r.Int(0, 5)) {
    case 0: {  // p3 = p0 + u (p1 - p0) + v (p2 - p0), u, v in {-2, -1.5, ..., 2}: exact
      const double u = 0.5 * r.Int(-4, 4);
      const double v = 0.5 * r.Int(-4, 4);
      p[3] = p[0] + u * (p[1] - p[0]) + v * (p[2] - p[0]);
      break;
    }
    case 1: {  // a repeated point
      const int i = r.Int(0, 3);
      const int j = (i + r.Int(1, 3)) % 4;
      p[static_cast<std::size_t>(j)] = p[static_cast<std::size_t>(i)];
      break;
    }
    case 2: {  // all on an axis plane (one coordinate shared)
      const int axis = r.Int(0, 2);
      const double v = SmallDyadic(r);
      for (Vec3& q : p) q[axis] = v;
      break;
    }
    case 3: {  // collinear: p1 = p0 + t (p2 - p0)
      const double t = 0.5 * r.Int(-4, 4);
      p[1] = p[0] + t * (p[2] - p[0]);
      break;
    }
    case 4: {  // integer lattice points on the plane k . p = const
      const Vec3 n = SmallIntVector(r);
      const Vec3 e1 = Cross(n, SmallIntVector(r));
      const Vec3 e2 = Cross(n, e1);
      const Vec3 o = SmallDyadicPoint(r);
      for (Vec3& q : p) {
        const double u = r.Int(-2, 2);
        const double v = r.Int(-2, 2);
        q = o + u * e1 + v * e2;
      }
      break;
    }
    default:  // generic small dyadic points
      break;
  }
  Shuffle(r, p);
  return {p[0], p[1], p[2], p[3]};
}

// ---------------------------------------------------------------------------------------------
// PlaneSide.

PlaneSideCase PlaneSideR(Rng& r, const Sampler& s) {
  const Vec3 x = s.Point(r);
  const Vec3 n = s.Point(r);
  const Vec3 v = s.Point(r);
  return {x, n, v};
}

PlaneSideCase PlaneSideD(Rng& r, const Sampler& s) {
  Vec3 x = s.Point(r);
  Vec3 n = s.Point(r);
  Vec3 v;
  switch (r.Int(0, 3)) {
    case 0: {  // v on the plane: x + u e1 + w e2, e1, e2 orthogonal to n (rounded)
      const Vec3 e1 = Normalized(Cross(Normalized(n), Normalized(kUniform.Point(r))));
      const Vec3 e2 = Normalized(Cross(Normalized(n), e1));
      const int k = s.Scale(r);
      const double u = r.Sym();
      const double w = r.Sym();
      v = x + Ldexp(u * e1 + w * e2, k);
      break;
    }
    case 1:  // v next to x
      v = Jitter(r, x, 4);
      break;
    case 2: {  // v next to x and n nearly orthogonal to v - x: the value is of the order ulp^2
      v = Jitter(r, x, 4);
      const Vec3 m = Cross(Normalized(v - x), Normalized(kUniform.Point(r)));
      n = Ldexp(Normalized(m), s.Scale(r));
      break;
    }
    default: {  // n nearly orthogonal to v - x
      v = s.Point(r);
      const Vec3 m = Cross(Normalized(v - x), Normalized(kUniform.Point(r)));
      n = Ldexp(Normalized(m), s.Scale(r));
      break;
    }
  }
  if (r.Chance(3, 4)) {
    x = Jitter(r, x, 3);
    n = Jitter(r, n, 3);
    v = Jitter(r, v, 3);
  }
  return {x, n, v};
}

PlaneSideCase PlaneSideZ(Rng& r) {
  const Vec3 x = SmallDyadicPoint(r);
  Vec3 n = SmallIntVector(r);
  Vec3 v = SmallDyadicPoint(r);
  switch (r.Int(0, 4)) {
    case 0: {  // v = x + t (n x w): exactly on the plane
      const double t = 0.5 * r.Int(-2, 2);
      v = x + t * Cross(n, SmallIntVector(r));
      break;
    }
    case 1:
      v = x;
      break;
    case 2:
      n = Vec3(0.0);
      break;
    case 3: {  // axis normal, v at the height of x
      const int axis = r.Int(0, 2);
      n = Vec3(0.0);
      n[axis] = r.Chance(1, 2) ? 1.0 : -2.0;
      v[axis] = x[axis];
      break;
    }
    default:
      break;
  }
  return {x, n, v};
}

// ---------------------------------------------------------------------------------------------
// ImplicitSide.

// Mostly edges; with probability 1/4 one of the three circles is a plane (a horizon normal).
std::array<GreatCircle, 3> RandomCircles(Rng& r, const Sampler& s) {
  const int plane = r.Int(0, 7);
  std::array<GreatCircle, 3> c = {GreatCircle::Plane(Vec3(0.0)), GreatCircle::Plane(Vec3(0.0)),
                                  GreatCircle::Plane(Vec3(0.0))};
  for (int i = 0; i < 3; ++i) {
    c[static_cast<std::size_t>(i)] =
        i == plane && r.Chance(2, 3) ? RandomPlane(r, s) : RandomEdge(r, s);
  }
  return c;
}

ImplicitSideCase ImplicitSideR(Rng& r, const Sampler& s) {
  const Vec3 x = s.Point(r);
  const std::array<GreatCircle, 3> c = RandomCircles(r, s);
  return {x, c[0], c[1], c[2]};
}

// A circle through x and (approximately) the direction d (unit size), as an edge from a point on
// the ray to a random point, or as a plane containing d.
GreatCircle CircleThrough(Rng& r, const Sampler& s, const Vec3& x, const Vec3& d, bool plane) {
  if (plane) {
    const Vec3 w = Normalized(kUniform.Point(r));
    return GreatCircle::Plane(Ldexp(Normalized(Cross(d, w)), s.Scale(r)));
  }
  const int k = s.mode == Sampler::Mode::kUniform ? 0 : std::max(MaxExponent(x), s.Scale(r));
  const double lambda = SignedBetween(r, 0.25, 1.0);
  const Vec3 a = x + Ldexp(lambda * d, k);
  const Vec3 b = s.Point(r);
  return r.Chance(1, 2) ? GreatCircle::Edge(a, b) : GreatCircle::Edge(b, a);
}

ImplicitSideCase ImplicitSideD(Rng& r, const Sampler& s) {
  const Vec3 x = s.Point(r);
  std::array<GreatCircle, 3> c = RandomCircles(r, s);
  switch (r.Int(0, 5)) {
    case 0:  // c3 through the intersection of c1 and c2 (edge or plane)
    case 1: {
      if (c[2].is_plane()) std::swap(c[2], c[0]);
      const Vec3 p = Normalized(Cross(NormalDirection(x, c[0]), NormalDirection(x, c[1])));
      c[2] = CircleThrough(r, s, x, p, r.Chance(1, 4));
      break;
    }
    case 2: {  // three edges from nearly the same point
      const Vec3 e = s.Point(r);
      for (GreatCircle& ci : c) {
        const Vec3 b = s.Point(r);
        const Vec3 a = Jitter(r, e, 2);
        ci = GreatCircle::Edge(a, b);
      }
      if (r.Chance(1, 2)) {  // ... or the third one from a point on the ray x -> e
        const double mu = Between(r, 0.5, 2.0);
        const Vec3 a = x + mu * (e - x);
        const Vec3 b = s.Point(r);
        c[2] = GreatCircle::Edge(a, b);
      }
      break;
    }
    case 3: {  // c3 nearly the plane of c1 (so the implicit point is nearly on c3)
      if (c[0].is_plane()) std::swap(c[0], c[1]);
      if (c[0].is_plane()) c[0] = RandomEdge(r, s);
      const double t = 2.0 * r.Sym();
      const double mu = SignedBetween(r, 0.5, 2.0);
      const Vec3 a = c[0].a() + t * (c[0].b() - c[0].a());
      const Vec3 b = x + mu * (c[0].a() - x);
      c[2] = GreatCircle::Edge(a, b);
      break;
    }
    case 4: {  // c2 nearly equal to c1: the implicit point itself is tiny
      c[1] = JitterCircle(r, c[0], 3);
      break;
    }
    default: {  // three nearly equal circles: the value is of the order ulp^2 (expansion stage)
      if (c[0].is_plane()) std::swap(c[0], c[1]);
      c[1] = JitterCircle(r, c[0], 2);
      c[2] = JitterCircle(r, c[0], 2);
      if (r.Chance(1, 4)) c[2] = GreatCircle::Plane(Ldexp(NormalDirection(x, c[0]), s.Scale(r)));
      break;
    }
  }
  if (r.Chance(3, 4)) {
    for (GreatCircle& ci : c) ci = JitterCircle(r, ci, 2);
  }
  for (GreatCircle& ci : c) ci = MaybeReversed(r, ci);
  Shuffle(r, c);
  return {x, c[0], c[1], c[2]};
}

ImplicitSideCase ImplicitSideZ(Rng& r) {
  const Vec3 x = SmallDyadicPoint(r);
  std::array<GreatCircle, 3> c = {GreatCircle::Plane(Vec3(0.0)), GreatCircle::Plane(Vec3(0.0)),
                                  GreatCircle::Plane(Vec3(0.0))};
  for (GreatCircle& ci : c) {
    const Vec3 a = SmallDyadicPoint(r);
    const Vec3 b = SmallDyadicPoint(r);
    ci = GreatCircle::Edge(a, b);
  }
  switch (r.Int(0, 7)) {
    case 0: {  // three edges sharing an endpoint (or from a point on its ray)
      const Vec3 e = SmallDyadicPoint(r);
      for (GreatCircle& ci : c) ci = GreatCircle::Edge(e, ci.b());
      if (r.Chance(1, 2)) c[2] = GreatCircle::Edge(x + 2.0 * (e - x), c[2].b());
      break;
    }
    case 1:  // a repeated circle (maybe reversed)
      c[static_cast<std::size_t>(r.Int(1, 2))] = c[0];
      break;
    case 2: {  // a degenerate circle: a == b, a == x, or x, a, b collinear, or a zero plane
      const auto i = static_cast<std::size_t>(r.Int(0, 2));
      switch (r.Int(0, 3)) {
        case 0:
          c[i] = GreatCircle::Edge(c[i].a(), c[i].a());
          break;
        case 1:
          c[i] = GreatCircle::Edge(x, c[i].b());
          break;
        case 2:
          c[i] = GreatCircle::Edge(c[i].a(), x + 0.5 * r.Int(-4, 4) * (c[i].a() - x));
          break;
        default:
          c[i] = GreatCircle::Plane(Vec3(0.0));
          break;
      }
      break;
    }
    case 3: {  // c3 through the exact intersection p = n1 x n2 (integers, exact)
      if (r.Chance(1, 3)) c[1] = GreatCircle::Plane(SmallIntVector(r));
      const Vec3 n1 = Cross(c[0].a() - x, c[0].b() - x);
      const Vec3 n2 = c[1].is_plane() ? c[1].n() : Cross(c[1].a() - x, c[1].b() - x);
      const Vec3 p = Cross(n1, n2);
      if (r.Chance(1, 3)) {
        c[2] = GreatCircle::Plane(Cross(p, SmallIntVector(r)));
      } else {
        const double mu = r.Chance(1, 2) ? 1.0 : -0.5;
        c[2] = GreatCircle::Edge(x + mu * p, c[2].b());
      }
      break;
    }
    case 4: {  // horizon plane with an axis normal and edges lying in it
      const int axis = r.Int(0, 2);
      Vec3 n(0.0);
      n[axis] = r.Chance(1, 2) ? 1.0 : -1.0;
      c[0] = GreatCircle::Plane(n);
      const auto j = static_cast<std::size_t>(r.Int(1, 2));
      Vec3 a = c[j].a();
      Vec3 b = c[j].b();
      a[axis] = x[axis];
      b[axis] = x[axis];
      c[j] = GreatCircle::Edge(a, b);
      break;
    }
    case 5: {  // c1 and c2 share an endpoint: the implicit point is that vertex
      c[1] = GreatCircle::Edge(c[0].a(), c[1].b());
      if (r.Chance(1, 2)) c[2] = GreatCircle::Edge(c[2].a(), c[0].b());
      break;
    }
    case 6: {  // small-integer planes
      for (GreatCircle& ci : c) {
        if (r.Chance(1, 2)) ci = GreatCircle::Plane(SmallIntVector(r));
      }
      break;
    }
    default:  // generic small dyadic edges
      break;
  }
  for (GreatCircle& ci : c) ci = MaybeReversed(r, ci);
  Shuffle(r, c);
  return {x, c[0], c[1], c[2]};
}

// ---------------------------------------------------------------------------------------------
// CompareAlongArc.

// A circle crossing the arc at the point p (p on the segment a b, rounded).
GreatCircle CrossingAt(Rng& r, const Sampler& s, const Vec3& x, const Vec3& p, bool plane) {
  GreatCircle d = GreatCircle::Plane(Vec3(0.0));
  if (plane) {
    const Vec3 w = Normalized(kUniform.Point(r));
    d = GreatCircle::Plane(Ldexp(Normalized(Cross(Normalized(p - x), w)), s.Scale(r)));
  } else {
    const Vec3 q = s.Point(r);
    d = GreatCircle::Edge(p, q);
  }
  return MaybeReversed(r, d);
}

CompareAlongArcCase CompareR(Rng& r, const Sampler& s) {
  const Vec3 x = s.Point(r);
  const Vec3 a = s.Point(r);
  const Vec3 b = s.Point(r);
  const double t1 = Between(r, 0.02, 0.98);
  const double t2 = Between(r, 0.02, 0.98);
  const Vec3 p1 = a + t1 * (b - a);
  const Vec3 p2 = a + t2 * (b - a);
  const GreatCircle d1 = CrossingAt(r, s, x, p1, r.Chance(1, 5));
  const GreatCircle d2 = CrossingAt(r, s, x, p2, r.Chance(1, 5));
  return {x, a, b, d1, d2};
}

CompareAlongArcCase CompareD(Rng& r, const Sampler& s) {
  const Vec3 x = s.Point(r);
  const Vec3 a = s.Point(r);
  const Vec3 b = s.Point(r);
  const double t = Between(r, 0.02, 0.98);
  Vec3 p1 = a + t * (b - a);
  GreatCircle d1 = CrossingAt(r, s, x, p1, r.Chance(1, 5));
  GreatCircle d2 = d1;
  switch (r.Int(0, 4)) {
    case 0: {  // both through (nearly) the same point of the segment
      Vec3 p2 = Jitter(r, p1, 3);
      if (r.Chance(1, 2)) {
        const double mu = Between(r, 0.5, 2.0);
        p2 = x + mu * (p1 - x);
      }
      d2 = CrossingAt(r, s, x, p2, r.Chance(1, 5));
      break;
    }
    case 1: {  // d2 through the (rounded) intersection of d1 with the arc's circle
      const Vec3 nab = Normalized(Cross(Normalized(a - x), Normalized(b - x)));
      Vec3 m = Normalized(Cross(nab, NormalDirection(x, d1)));
      if (Dot(m, Normalized(a - x) + Normalized(b - x)) < 0.0) m = -m;
      const int k = s.mode == Sampler::Mode::kUniform ? 0 : MaxExponent(a - x);
      const double mu = Between(r, 0.5, 2.0);
      const Vec3 p2 = x + Ldexp(mu * m, k);
      d2 = CrossingAt(r, s, x, p2, r.Chance(1, 5));
      break;
    }
    case 2: {  // both near the endpoint a (the precondition may fail here)
      p1 = Jitter(r, a, 3);
      d1 = CrossingAt(r, s, x, p1, false);
      const Vec3 p2 = Jitter(r, a, 3);
      d2 = CrossingAt(r, s, x, p2, r.Chance(1, 5));
      break;
    }
    case 3: {  // crossings a tiny parameter distance apart
      const double m = SignedBetween(r, 1.0, 2.0);
      const double dt = std::ldexp(m, -r.Int(30, 52));
      const Vec3 p2 = a + (t + dt) * (b - a);
      d2 = CrossingAt(r, s, x, p2, r.Chance(1, 5));
      break;
    }
    default: {  // two nearly equal edges from the same rounded point p1 of the segment: both
                // planes contain p1 - x, which is one rounding off the arc's plane, and are one
                // rounding apart, so the value is of the order ulp^2 (expansion stage)
      const Vec3 q = s.Point(r);
      d1 = GreatCircle::Edge(p1, q);
      d2 = GreatCircle::Edge(p1, Jitter(r, q, 3));
      if (r.Chance(1, 2)) std::swap(d1, d2);
      d1 = MaybeReversed(r, d1);
      d2 = MaybeReversed(r, d2);
      return {x, a, b, d1, d2};
    }
  }
  if (r.Chance(1, 2)) {
    d1 = JitterCircle(r, d1, 2);
    d2 = JitterCircle(r, d2, 2);
  }
  return {x, a, b, d1, d2};
}

CompareAlongArcCase CompareZ(Rng& r) {
  const Vec3 x = SmallDyadicPoint(r);
  const Vec3 a = SmallDyadicPoint(r);
  const Vec3 b = SmallDyadicPoint(r);
  // Points of the segment at t = k / 4: exact (k = 0 and 4 are the endpoints).
  auto at = [&](int k) { return a + (0.25 * k) * (b - a); };
  auto edge_through = [&](const Vec3& p) {
    const Vec3 q = SmallDyadicPoint(r);
    return GreatCircle::Edge(p, q);
  };
  const int k1 = r.Int(0, 4);
  const Vec3 p1 = at(k1);
  GreatCircle d1 = edge_through(p1);
  GreatCircle d2 = d1;
  switch (r.Int(0, 6)) {
    case 0:  // the same crossing point, another circle
      d2 = edge_through(p1);
      break;
    case 1:  // the same crossing point, seen along the ray x -> p1
      d2 = edge_through(x + 2.0 * (p1 - x));
      break;
    case 2:  // the same circle, maybe reversed
      d2 = r.Chance(1, 2) ? d1 : Reversed(d1);
      break;
    case 3:  // another crossing point
      d2 = edge_through(at(r.Int(0, 4)));
      break;
    case 4: {  // small-integer planes through the crossing points
      d1 = GreatCircle::Plane(Cross(p1 - x, SmallIntVector(r)));
      const Vec3 p2 = at(r.Int(0, 4));
      d2 = GreatCircle::Plane(Cross(p2 - x, SmallIntVector(r)));
      break;
    }
    case 5:  // a circle containing the arc, or a degenerate one: the precondition fails
      d2 = r.Chance(1, 2) ? GreatCircle::Edge(a, b) : GreatCircle::Edge(p1, p1);
      break;
    default:  // generic small circles (may or may not cross)
      d2 = edge_through(SmallDyadicPoint(r));
      break;
  }
  d1 = MaybeReversed(r, d1);
  d2 = MaybeReversed(r, d2);
  if (r.Chance(1, 2)) std::swap(d1, d2);
  return {x, a, b, d1, d2};
}

// ---------------------------------------------------------------------------------------------
// Class X: the constructions above at extreme and mixed scales.

// Scales all positions by 2^k and all normals by 2^kn. A whole-case power-of-two scaling keeps
// the sign (and exact degeneracies, unless the result underflows into the subnormals, where it
// rounds; that is still a valid case).
template <class Case>
Case ScaleCase(const Case& k, int kp, int kn) {
  auto f = [kp](const Vec3& v) { return Ldexp(v, kp); };
  auto g = [kn](const Vec3& v) { return Ldexp(v, kn); };
  return Map(k, f, g);
}

// A scale exponent that puts the largest position coordinate of k near 2^target.
template <class Case>
int ScaleTo(const Case& k, int target) {
  return target - MaxPositionExpo(k);
}

// One X case, given builders for the R, D and Z constructions with a sampler.
template <class Case, class BuildR, class BuildD, class BuildZ>
Case ExtremeCase(Rng& r, BuildR build_r, BuildD build_d, BuildZ build_z) {
  auto base = [&]() -> Case {
    switch (r.Int(0, 2)) {
      case 0:
        return build_r(r, kUniform);
      case 1:
        return build_d(r, kUniform);
      default:
        return build_z(r);
    }
  };
  switch (r.Int(0, 6)) {
    case 0: {  // whole case scaled by 2^k, k in [-990, 990]; normals at their own scale
      const Case k = base();
      const int kp = std::min(r.Int(-990, 990), ScaleTo(k, 1015));
      const int kn = r.Int(-990, 990);
      return ScaleCase(k, kp, kn);
    }
    case 1: {  // subnormal: the largest coordinate near 2^-1074 .. 2^-1000
      const Case k = base();
      const int kn = r.Int(-1070, 0);
      return ScaleCase(k, ScaleTo(k, r.Int(-1072, -1000)), kn);
    }
    case 2: {  // huge: the largest coordinate near 1e300 .. DBL_MAX / 4
      const Case k = base();
      const int kn = r.Int(0, 1000);
      return ScaleCase(k, ScaleTo(k, r.Int(990, 1020)), kn);
    }
    case 3: {  // each point at its own scale
      const int lo = r.Int(-1000, 0);
      const int hi = r.Int(0, 1000);
      const Sampler s{Sampler::Mode::kPerPoint, lo, hi};
      return r.Chance(1, 2) ? build_r(r, s) : build_d(r, s);
    }
    case 4: {  // each coordinate at its own scale (subnormal to huge)
      const int lo = r.Int(-1074, -900);
      const int hi = r.Int(900, 1000);
      const Sampler s{Sampler::Mode::kPerCoordinate, lo, hi};
      return r.Chance(1, 2) ? build_r(r, s) : build_d(r, s);
    }
    case 5: {  // points near 1e-300 or 1e300, one scale per point from a narrow band
      const int c = r.Chance(1, 2) ? -1000 : 990;
      const Sampler s{Sampler::Mode::kPerPoint, c, c + 20};
      return r.Chance(1, 2) ? build_r(r, s) : build_d(r, s);
    }
    default: {  // a tiny configuration far away: p -> o + 2^k2 p with |o| ~ 2^k1, k2 < k1
      const Case k = base();
      const int k1 = r.Int(-900, 900);
      const int k2 = k1 - r.Int(1, 50) - MaxPositionExpo(k);
      const Vec3 o = Ldexp(kUniform.Point(r), k1);
      auto f = [&](const Vec3& v) { return o + Ldexp(v, k2); };
      auto g = [](const Vec3& v) { return v; };
      Case t = Map(k, f, g);
      if (r.Chance(1, 3)) {  // x far away
        const Vec3 y = kUniform.Point(r);
        t.x = Ldexp(y, r.Int(-900, 900));
      }
      return t;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Dispatch.

enum class PredicateStream : std::uint64_t { kOrient = 1, kPlaneSide, kImplicitSide, kCompare };

std::uint64_t Stream(PredicateStream p, InputClass c, int attempt) {
  return (static_cast<std::uint64_t>(p) << 16) ^ (static_cast<std::uint64_t>(c) << 8) ^
         (static_cast<std::uint64_t>(attempt) << 24);
}

// Draws one case; a draw whose construction left the finite range is redrawn from the next
// stream (at most a few times; the last resort is class R, always finite).
template <class Case, class BuildR, class BuildD, class BuildZ>
Case Generate(PredicateStream p, InputClass c, std::uint64_t seed, std::uint64_t index,
              BuildR build_r, BuildD build_d, BuildZ build_z) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    Rng r(seed, index, Stream(p, c, attempt));
    auto build = [&]() -> Case {
      switch (c) {
        case InputClass::kRandom:
          return build_r(r, kUniform);
        case InputClass::kNearDegenerate:
          return build_d(r, kUniform);
        case InputClass::kExactDegenerate:
          return build_z(r);
        case InputClass::kExtreme:
          break;
      }
      return ExtremeCase<Case>(r, build_r, build_d, build_z);
    };
    const Case k = build();
    if (IsFinite(k)) return k;
  }
  Rng r(seed, index, Stream(p, InputClass::kRandom, 99));
  return build_r(r, kUniform);
}

template <class Case, class Gen>
std::vector<Case> GenerateMany(InputClass c, std::uint64_t seed, std::size_t count, Gen gen) {
  std::vector<Case> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(gen(c, seed, i));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Describe.

void Line(std::string& out, const char* name, const Vec3& v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %a %a %a\n", name, v.x, v.y, v.z);
  out += buf;
}
void Circle(std::string& out, const char* name, const GreatCircle& c) {
  const std::string n(name);
  if (c.is_plane()) {
    Line(out, (n + ".n").c_str(), c.n());
  } else {
    Line(out, (n + ".a").c_str(), c.a());
    Line(out, (n + ".b").c_str(), c.b());
  }
}

}  // namespace

const char* InputClassName(InputClass c) {
  switch (c) {
    case InputClass::kRandom:
      return "R";
    case InputClass::kNearDegenerate:
      return "D";
    case InputClass::kExactDegenerate:
      return "Z";
    case InputClass::kExtreme:
      return "X";
  }
  return "?";
}

std::optional<InputClass> ParseInputClass(std::string_view name) {
  for (InputClass c : kAllInputClasses) {
    if (name == InputClassName(c)) return c;
  }
  return std::nullopt;
}

OrientCase GenerateOrient(InputClass c, std::uint64_t seed, std::uint64_t index) {
  return Generate<OrientCase>(PredicateStream::kOrient, c, seed, index, OrientR, OrientD, OrientZ);
}
PlaneSideCase GeneratePlaneSide(InputClass c, std::uint64_t seed, std::uint64_t index) {
  return Generate<PlaneSideCase>(PredicateStream::kPlaneSide, c, seed, index, PlaneSideR,
                                 PlaneSideD, PlaneSideZ);
}
ImplicitSideCase GenerateImplicitSide(InputClass c, std::uint64_t seed, std::uint64_t index) {
  return Generate<ImplicitSideCase>(PredicateStream::kImplicitSide, c, seed, index, ImplicitSideR,
                                    ImplicitSideD, ImplicitSideZ);
}
CompareAlongArcCase GenerateCompareAlongArc(InputClass c, std::uint64_t seed, std::uint64_t index) {
  return Generate<CompareAlongArcCase>(PredicateStream::kCompare, c, seed, index, CompareR,
                                       CompareD, CompareZ);
}

std::vector<OrientCase> GenerateOrientCases(InputClass c, std::uint64_t seed, std::size_t count) {
  return GenerateMany<OrientCase>(c, seed, count, GenerateOrient);
}
std::vector<PlaneSideCase> GeneratePlaneSideCases(InputClass c, std::uint64_t seed,
                                                  std::size_t count) {
  return GenerateMany<PlaneSideCase>(c, seed, count, GeneratePlaneSide);
}
std::vector<ImplicitSideCase> GenerateImplicitSideCases(InputClass c, std::uint64_t seed,
                                                        std::size_t count) {
  return GenerateMany<ImplicitSideCase>(c, seed, count, GenerateImplicitSide);
}
std::vector<CompareAlongArcCase> GenerateCompareAlongArcCases(InputClass c, std::uint64_t seed,
                                                              std::size_t count) {
  return GenerateMany<CompareAlongArcCase>(c, seed, count, GenerateCompareAlongArc);
}

std::string Describe(const OrientCase& k) {
  std::string out;
  Line(out, "x", k.x);
  Line(out, "a", k.a);
  Line(out, "b", k.b);
  Line(out, "c", k.c);
  return out;
}
std::string Describe(const PlaneSideCase& k) {
  std::string out;
  Line(out, "x", k.x);
  Line(out, "n", k.n);
  Line(out, "v", k.v);
  return out;
}
std::string Describe(const ImplicitSideCase& k) {
  std::string out;
  Line(out, "x", k.x);
  Circle(out, "c1", k.c1);
  Circle(out, "c2", k.c2);
  Circle(out, "c3", k.c3);
  return out;
}
std::string Describe(const CompareAlongArcCase& k) {
  std::string out;
  Line(out, "x", k.x);
  Line(out, "a", k.a);
  Line(out, "b", k.b);
  Circle(out, "d1", k.d1);
  Circle(out, "d2", k.d2);
  return out;
}

}  // namespace nusselt::verify
