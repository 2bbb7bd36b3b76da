// verify/fuzz/clipper_fuzzer.cc — libFuzzer harness for the spherical clipper: the boolean
// operations of boolean.h and the convex pipeline of coverage.h (ClipToHemisphere, CoverageBsp).
//
// ## Input
//
//   byte 0      mode: bits 0-1 the coordinate encoding (below); bit 2 a third polygon C;
//               bit 3 chain: A := A ∪ C (bit 4 clear) or A ∖ C (bit 4 set), so that A can be
//               non-convex, with holes or in pieces; bit 5 swap the roles of A and B.
//   x, n        the viewpoint and the normal (3 coordinates each);
//   polygons    for each: one byte k (3 + k % 6 vertices), then per vertex one token byte t:
//               t >= 0xC0 reuses an earlier point (shared vertices and edges), 0x80 <= t < 0xC0
//               takes the midpoint of two earlier points (collinear edges, T-junctions),
//               otherwise a new point (3 coordinates) follows.
// Encodings: 0 small integers in [-4, 4] (one byte each), 1 dyadic eighths in [-16, 16) (one
// byte), 2 raw doubles (8 bytes, any bit pattern), 3 scaled: c1 2^e1 + c2 2^e2 with dyadic c1,
// c2 and exponents e1, e2 in [-1000, 1000] read once after byte 0, then optionally moved by one
// ulp (3 bytes per coordinate). Small integers and dyadics make exact degeneracies likely
// (points on the horizon, on each other's edge circles, shared edges); raw and scaled ones reach
// huge, tiny and subnormal magnitudes and near-degeneracies. Short input is padded with zeros.
//
// ## Preconditions (filtered with the library's own exact functions)
//
// A polygon that is spherically convex (every vertex on the closed positive side of every edge
// circle, in one of its two orders, smaller than a hemisphere, no two vertices antipodal) and
// structurally valid goes through the convex pipeline: ClipToHemisphere gives its part above the
// horizon, a region in the hemisphere of n. Any other polygon is used as a region when
// IsValid(x, r, n) holds (every vertex in the closed hemisphere) and, after reversing it if its
// left side contains the directions below the horizon, Topology finds one piece and no hole;
// otherwise it is dropped. So every operand is valid and lies in the closed hemisphere of n, the
// precondition of every operation. Non-finite coordinates must make the operations throw
// nusselt::Error kNonFiniteInput.
//
// ## Checks (a violation aborts)
//
// - no exception other than the above, no sanitizer report;
// - every result is IsValid (with the hemisphere test) and is the same set whichever order the
//   operands of ∩ and ∪ are given in (same Topology, same exact point location, same area);
// - exact point location: for every vertex of the operands and results, midpoints of vertex
//   pairs, vertex centroids and implicit points of pairs of edge circles, Locate in A∩B, A∖B,
//   B∖A and A∪B agrees with Locate in A and in B under the regularised set rules (e.g. inside A
//   and inside B: inside A∩B; on both boundaries: boundary of A∩B or outside it); the same for
//   ClipToHemisphere against the polygon and the horizon, and A ∩ H(n) = A, A ∖ H(n) = ∅;
// - areas: area(A∩B) + area(A∖B) = area(A), area(A∪B) = area(A) + area(B) − area(A∩B), the
//   visible fragments of a CoverageBsp fed Q1 then Q2 measure Q1 and Q2 ∖ Q1, within the error
//   bound of form_factor.h (see AreaError);
// - the CoverageBsp fragments of Q2 are valid, contain every point inside Q2 ∖ Q1 and no point
//   outside it; FullyCovered only when Q1 ∪ Q2 measures the whole hemisphere.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>

#include "nusselt/hemisphere/boolean.h"
#include "nusselt/hemisphere/convex_polygon.h"
#include "nusselt/hemisphere/coverage.h"
#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/robust/constructions.h"
#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"
#include "nusselt/test_support/shapes.h"

namespace {

namespace h = nusselt::hemisphere;
using h::ConvexPolygon;
using h::GreatCircle;
using h::Loop;
using h::PointInRegion;
using h::Region;
using h::SphericalVertex;
using nusselt::robust::Sign;
using nusselt::robust::Vec3;

constexpr double kEps = 0x1p-53;

// The decoded input, printed with every failure (%a: exact).
std::string g_input;

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "clipper_fuzzer: %s\n%s", what.c_str(), g_input.c_str());
  std::abort();
}
void Expect(bool ok, const std::string& what) {
  if (!ok) Fail(what);
}

// ---------------------------------------------------------------------------------------------
// Input decoding.

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t Byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  // Eight bytes, little endian, as the bits of a double.
  double Raw() {
    std::uint64_t u = 0;
    for (int k = 0; k < 8; ++k) u |= std::uint64_t{Byte()} << (8 * k);
    return std::bit_cast<double>(u);
  }
  bool done() const { return pos_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

struct Decoder {
  Reader& in;
  int encoding;
  int e1 = 0, e2 = 0;

  double Coordinate() {
    switch (encoding) {
      case 0:
        return static_cast<double>(in.Byte() % 9) - 4.0;
      case 1:
        return static_cast<double>(static_cast<std::int8_t>(in.Byte())) / 8.0;
      case 2:
        return in.Raw();
      default: {
        const double c1 = static_cast<double>(static_cast<std::int8_t>(in.Byte())) / 8.0;
        const std::uint8_t b = in.Byte();
        const double c2 = static_cast<double>(static_cast<std::int8_t>(b & 0xFC)) / 32.0;
        double v = std::ldexp(c1, e1) + std::ldexp(c2, e2);
        const std::uint8_t u = in.Byte();
        if (u == 1) v = std::nextafter(v, HUGE_VAL);
        if (u == 2) v = std::nextafter(v, -HUGE_VAL);
        return v;
      }
    }
  }
  Vec3 Point() {
    const double a = Coordinate(), b = Coordinate(), c = Coordinate();
    return Vec3(a, b, c);
  }
};

using nusselt::robust::IsFinite;

// Whether every non-zero coordinate lies in [2^-120, 2^120], where robust::ImplicitDirection is
// accurate (constructions.h).
bool InConstructionRange(const Vec3& v) {
  for (int k = 0; k < 3; ++k) {
    const double a = std::fabs(v[k]);
    if (a != 0.0 && (a < 0x1p-120 || a > 0x1p120)) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Regions.

const char* LocName(PointInRegion l) {
  return l == PointInRegion::kInside ? "inside"
                                     : (l == PointInRegion::kOutside ? "outside" : "boundary");
}

// The allowed locations in the regularised result, as a bit mask over PointInRegion values, from
// the locations in the operands (closed regular sets: a boundary point has interior points of its
// set and points outside it arbitrarily close).
unsigned Bit(PointInRegion l) { return 1u << static_cast<int>(l); }
unsigned ExpectIntersection(PointInRegion a, PointInRegion b) {
  if (a == PointInRegion::kOutside || b == PointInRegion::kOutside)
    return Bit(PointInRegion::kOutside);
  if (a == PointInRegion::kInside && b == PointInRegion::kInside)
    return Bit(PointInRegion::kInside);
  if (a == PointInRegion::kInside || b == PointInRegion::kInside)
    return Bit(PointInRegion::kBoundary);
  return Bit(PointInRegion::kBoundary) | Bit(PointInRegion::kOutside);
}
unsigned ExpectUnion(PointInRegion a, PointInRegion b) {
  if (a == PointInRegion::kInside || b == PointInRegion::kInside)
    return Bit(PointInRegion::kInside);
  if (a == PointInRegion::kOutside && b == PointInRegion::kOutside)
    return Bit(PointInRegion::kOutside);
  if (a == PointInRegion::kOutside || b == PointInRegion::kOutside)
    return Bit(PointInRegion::kBoundary);
  return Bit(PointInRegion::kBoundary) | Bit(PointInRegion::kInside);
}
unsigned ExpectDifference(PointInRegion a, PointInRegion b) {  // a minus b
  if (a == PointInRegion::kOutside || b == PointInRegion::kInside)
    return Bit(PointInRegion::kOutside);
  if (a == PointInRegion::kInside && b == PointInRegion::kOutside)
    return Bit(PointInRegion::kInside);
  if (a == PointInRegion::kBoundary && b == PointInRegion::kBoundary) {
    return Bit(PointInRegion::kBoundary) | Bit(PointInRegion::kOutside);
  }
  return Bit(PointInRegion::kBoundary);
}

struct Context {
  Vec3 x, n;
  bool measurable = true;  // every coordinate in the range of accurate implicit directions
  bool directions = true;  // every p - x finite (coordinates below 2^1020): areas can be measured
  std::vector<SphericalVertex> samples;
  std::size_t max_samples = 48;
};

void Valid(const Context& c, const Region& r, const std::string& what) {
  std::string why;
  Expect(h::IsValid(c.x, r, &why, &c.n), what + " is not valid: " + why);
}

// The measurement error bound of the region's solid angle (form_factor.h): per loop of m
// vertices (10 + 30 kappa) eps S with S <= 4 m (fan triangles of unit vectors, or the perimeter),
// kappa the radial stretch over every pair of directions (a bound for the pairs the evaluation
// uses), plus the error of the rounded vertex directions times the largest change of area per
// unit displacement of a vertex (2 pi, generous): 4 eps for p - x, and for an implicit vertex
// 4 eps + 2^-96 / sin, sin the product of the sines between each circle's two points and between
// the circles (constructions.h: one ulp plus 2^-100 of the sum of the monomials). Infinite when
// a rounded estimate is not trustworthy (sin below 2^-40, coordinates outside [2^-120, 2^120]).
double AreaError(const Context& c, const Region& r) {
  if (!c.directions) return HUGE_VAL;
  double total = 0.0;
  for (const Loop& l : r.loops) {
    const std::vector<Vec3> d = l.Directions(c.x);
    const std::size_t m = d.size();
    double kappa = 1.0;
    std::vector<Vec3> a(m);
    std::vector<double> len(m);
    for (std::size_t i = 0; i < m; ++i) {
      len[i] = std::hypot(d[i].x, d[i].y, d[i].z);
      a[i] = d[i] / len[i];
    }
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t j = i + 1; j < m; ++j) {
        const Vec3 e = d[j] - d[i];
        const Vec3 u = a[j] - a[i];
        const double de = std::hypot(e.x, e.y, e.z), du = std::hypot(u.x, u.y, u.z);
        if (du == 0.0) continue;
        kappa = std::max(kappa, de / (std::max(len[i], len[j]) * du));
      }
    }
    if (!std::isfinite(kappa)) return HUGE_VAL;
    double vertex = 0.0;
    for (const SphericalVertex& v : l.vertices) {
      if (v.is_explicit) {
        vertex += 4 * kEps;
        continue;
      }
      if (!c.measurable) return HUGE_VAL;
      const auto unit_normal = [&](const GreatCircle& g, double* sine) {
        if (g.is_plane()) {
          *sine = 1.0;
          const Vec3 p = g.n();
          return p / std::hypot(p.x, p.y, p.z);
        }
        Vec3 p = g.a() - c.x, q = g.b() - c.x;
        p /= std::hypot(p.x, p.y, p.z);
        q /= std::hypot(q.x, q.y, q.z);
        const Vec3 w = glm::cross(p, q);
        *sine = std::hypot(w.x, w.y, w.z);
        return w / *sine;
      };
      double s1, s2;
      const Vec3 n1 = unit_normal(v.c1, &s1), n2 = unit_normal(v.c2, &s2);
      const Vec3 w = glm::cross(n1, n2);
      const double s = s1 * s2 * std::hypot(w.x, w.y, w.z);
      if (!(s >= 0x1p-40)) return HUGE_VAL;
      vertex += 4 * kEps + 0x1p-96 / s;
    }
    total +=
        (10 + 30 * kappa) * kEps * 4.0 * static_cast<double>(m) + 2 * std::numbers::pi * vertex;
  }
  return 2.0 * total + 1e-280;
}

// Outside [2^-120, 2^120] implicit directions may overflow or underflow (boolean.h, the
// measurement limit): such regions are not measured (AreaError is infinite for them).
double Area(const Context& c, const Region& r) {
  if (!c.directions) return 0.0;
  if (!c.measurable) {
    for (const Loop& l : r.loops) {
      for (const SphericalVertex& v : l.vertices) {
        if (!v.is_explicit) return 0.0;
      }
    }
  }
  return h::SolidAngle(c.x, r, c.n);
}

void Near(double got, double want, double tol, const std::string& what) {
  if (!(tol < HUGE_VAL)) return;
  if (!(std::fabs(got - want) <= tol)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, ": %.17g vs %.17g (difference %.3g, tolerance %.3g)", got, want,
                  got - want, tol);
    Fail(what + buf);
  }
}

// Sample points: the vertices of the regions, midpoints of explicit vertex pairs of one loop,
// loop centroids, implicit points of pairs of edge circles of two regions.
bool IsPoint(const Context& c, const SphericalVertex& v) {
  if (v.is_explicit) return v.p != c.x;
  for (int k = 0; k < 3; ++k) {
    Vec3 e(0.0);
    e[k] = 1.0;
    if (nusselt::robust::ImplicitSide(c.x, v.c1, v.c2, GreatCircle::Plane(e)) != Sign::Zero) {
      return true;
    }
  }
  return false;
}
void AddSample(Context& c, const SphericalVertex& v) {
  if (c.samples.size() < c.max_samples && IsPoint(c, v)) c.samples.push_back(v);
}
void AddSamples(Context& c, const Region& r) {
  for (const Loop& l : r.loops) {
    Vec3 sum(0.0);
    int count = 0;
    for (std::size_t i = 0; i < l.size(); ++i) {
      AddSample(c, l.vertices[i]);
      if (!l.vertices[i].is_explicit) continue;
      const Vec3& p = l.vertices[i].p;
      sum += p * 0.125;
      ++count;
      for (std::size_t j = i + 1; j < l.size(); ++j) {
        if (l.vertices[j].is_explicit) {
          AddSample(c, SphericalVertex::Explicit(p * 0.5 + l.vertices[j].p * 0.5));
        }
      }
    }
    if (count > 0) AddSample(c, SphericalVertex::Explicit(sum * (8.0 / count)));
  }
}
void AddCrossSamples(Context& c, const Region& a, const Region& b) {
  for (const Loop& la : a.loops) {
    for (const Loop& lb : b.loops) {
      for (const GreatCircle& ea : la.edges) {
        for (const GreatCircle& eb : lb.edges) {
          AddSample(c, SphericalVertex::Implicit(ea, eb, Sign::Positive));
          AddSample(c, SphericalVertex::Implicit(ea, eb, Sign::Negative));
        }
      }
    }
  }
}

PointInRegion Loc(const Context& c, const Region& r, const SphericalVertex& q) {
  return h::Locate(c.x, r, q);
}
PointInRegion HorizonLoc(const Context& c, const SphericalVertex& q) {
  const Sign s = q.SideOf(c.x, GreatCircle::Plane(c.n));
  return s == Sign::Positive
             ? PointInRegion::kInside
             : (s == Sign::Zero ? PointInRegion::kBoundary : PointInRegion::kOutside);
}

void ExpectLoc(PointInRegion got, unsigned allowed, PointInRegion a, PointInRegion b,
               const char* what, std::size_t sample) {
  if (Bit(got) & allowed) return;
  Fail(std::string(what) + ": sample " + std::to_string(sample) + " is " + LocName(got) +
       " (operands: " + LocName(a) + ", " + LocName(b) + ")");
}

// ---------------------------------------------------------------------------------------------
// The checks.

// A polygon decoded from the input: its points, and what it became.
struct Polygon {
  std::vector<Vec3> points;
  std::optional<ConvexPolygon> convex;  // the spherically convex polygon (counter-clockwise)
  Region region;                        // the operand (in the hemisphere of n), maybe empty
};

// Spherically convex in the given order: every point on the closed positive side of every edge
// circle and some point strictly on it (so the polygon is smaller than a hemisphere, as every
// scene polygon seen from a point off its plane is: ConvexPolygon edges are shorter than pi, and
// a whole hemisphere would clip to a lune with edges of exactly pi), and a structurally valid
// loop (no crossing, no repeated vertex, edges shorter than pi).
bool Convex(const Context& c, const std::vector<Vec3>& p) {
  const std::size_t m = p.size();
  for (std::size_t i = 0; i < m; ++i) {
    bool positive = false;
    for (std::size_t j = 0; j < m; ++j) {
      const Sign s = nusselt::robust::Orient(c.x, p[i], p[(i + 1) % m], p[j]);
      if (s == Sign::Negative) return false;
      positive = positive || s == Sign::Positive;
    }
    if (!positive) return false;
  }
  // No two vertices antipodal (x on the segment between them): a planar polygon seen from a
  // point off its plane never has such a pair, and ClipToHemisphere then makes an edge of exactly
  // pi when both lie on the horizon, outside the region model (boolean.h: every edge shorter than
  // pi); regressions/clipper/clip-antipodal-vertices pins that such polygons stay out.
  // Collinear with x: the normal (p_i - x) x (p_j - x) is zero, i.e. the side of every probe (x
  // with coordinate k replaced, exact) is zero; opposite: some coordinate of p - x (its sign is
  // exact) has opposite signs.
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      bool collinear = true;
      for (int k = 0; k < 3 && collinear; ++k) {
        Vec3 probe = c.x;
        probe[k] = c.x[k] == 0.0 ? 1.0 : 0.0;
        collinear =
            nusselt::robust::CircleSide(c.x, GreatCircle::Edge(p[i], p[j]), probe) == Sign::Zero;
      }
      if (!collinear) continue;
      for (int k = 0; k < 3; ++k) {
        const double a = p[i][k] - c.x[k], b = p[j][k] - c.x[k];
        if ((a > 0 && b < 0) || (a < 0 && b > 0)) return false;
      }
    }
  }
  return h::IsValid(c.x, h::RegionFromPoints(p));
}

void Prepare(const Context& c, Polygon& poly) {
  std::vector<Vec3> p = poly.points;
  bool convex = Convex(c, p);
  if (!convex) {
    std::reverse(p.begin(), p.end());
    convex = Convex(c, p);
  }
  if (convex) {
    ConvexPolygon cp;
    for (std::size_t i = 0; i < p.size(); ++i) {
      cp.vertices.push_back(SphericalVertex::Explicit(p[i]));
      cp.edges.push_back(GreatCircle::Edge(p[i], p[(i + 1) % p.size()]));
    }
    const ConvexPolygon q = h::ClipToHemisphere(c.x, c.n, cp);
    poly.convex = cp;
    poly.region = h::RegionFromConvex(q);
    Valid(c, poly.region, "ClipToHemisphere result");
    if (!poly.region.empty()) {
      const h::RegionTopology t = h::Topology(c.x, poly.region, c.n);
      Expect(t.pieces == 1 && t.holes == 0, "ClipToHemisphere result: not one piece");
    }
    return;
  }
  Region r = h::RegionFromPoints(poly.points);
  if (!h::IsValid(c.x, r, nullptr, &c.n)) return;
  h::RegionTopology t = h::Topology(c.x, r, c.n);
  if (t.holes == 1) {
    r = nusselt::test_support::Reversed(r);
    Valid(c, r, "reversed valid loop");
    t = h::Topology(c.x, r, c.n);
  }
  if (t.pieces == 1 && t.holes == 0) poly.region = std::move(r);
}

void CheckClip(const Context& c, const Polygon& poly) {
  if (!poly.convex) return;
  const Region p = h::RegionFromConvex(*poly.convex);
  for (std::size_t s = 0; s < c.samples.size(); ++s) {
    const SphericalVertex& q = c.samples[s];
    const PointInRegion lp = Loc(c, p, q), lh = HorizonLoc(c, q);
    ExpectLoc(Loc(c, poly.region, q), ExpectIntersection(lp, lh), lp, lh, "ClipToHemisphere", s);
  }
}

struct Results {
  Region i, d, e, u;  // a∩b, a∖b, b∖a, a∪b
};

Results Operate(const Context& c, const Region& a, const Region& b) {
  Results r;
  r.i = h::Intersection(c.x, a, b);
  r.d = h::Difference(c.x, a, b);
  r.e = h::Difference(c.x, b, a);
  r.u = h::Union(c.x, a, b);
  Valid(c, r.i, "A∩B");
  Valid(c, r.d, "A∖B");
  Valid(c, r.e, "B∖A");
  Valid(c, r.u, "A∪B");
  return r;
}

void CheckLocations(const Context& c, const Region& a, const Region& b, const Results& r) {
  for (std::size_t s = 0; s < c.samples.size(); ++s) {
    const SphericalVertex& q = c.samples[s];
    const PointInRegion la = Loc(c, a, q), lb = Loc(c, b, q);
    ExpectLoc(Loc(c, r.i, q), ExpectIntersection(la, lb), la, lb, "A∩B", s);
    ExpectLoc(Loc(c, r.d, q), ExpectDifference(la, lb), la, lb, "A∖B", s);
    ExpectLoc(Loc(c, r.e, q), ExpectDifference(lb, la), la, lb, "B∖A", s);
    ExpectLoc(Loc(c, r.u, q), ExpectUnion(la, lb), la, lb, "A∪B", s);
  }
}

void CheckSame(const Context& c, const Region& r, const Region& s, const std::string& what) {
  const h::RegionTopology tr = h::Topology(c.x, r, c.n), ts = h::Topology(c.x, s, c.n);
  Expect(tr.pieces == ts.pieces && tr.holes == ts.holes, what + ": topology differs");
  for (std::size_t k = 0; k < c.samples.size(); ++k) {
    const PointInRegion lr = Loc(c, r, c.samples[k]), ls = Loc(c, s, c.samples[k]);
    Expect(lr == ls,
           what + ": sample " + std::to_string(k) + " " + LocName(lr) + " vs " + LocName(ls));
  }
  Near(Area(c, r), Area(c, s), AreaError(c, r) + AreaError(c, s), what + ": area");
}

// With CLIPPER_FUZZER_VERBOSE set: the regions' loops (vertex directions, explicit or implicit).
void Dump(const Context& c, const Region& r, const char* name) {
  if (!std::getenv("CLIPPER_FUZZER_VERBOSE")) return;
  const h::RegionTopology t = h::Topology(c.x, r, c.n);
  std::fprintf(stderr, "%s: %zu loops, %d pieces, %d holes, area %.17g\n", name, r.loops.size(),
               t.pieces, t.holes, Area(c, r));
  for (const Loop& l : r.loops) {
    const std::vector<Vec3> d = l.Directions(c.x);
    for (std::size_t i = 0; i < d.size(); ++i) {
      std::fprintf(stderr, "  %c (%a, %a, %a)\n", l.vertices[i].is_explicit ? 'E' : 'I', d[i].x,
                   d[i].y, d[i].z);
    }
    std::fprintf(stderr, "  --\n");
  }
}

void CheckAreas(const Context& c, const Region& a, const Region& b, const Results& r) {
  Dump(c, a, "A");
  Dump(c, b, "B");
  Dump(c, r.i, "A∩B");
  Dump(c, r.d, "A∖B");
  Dump(c, r.e, "B∖A");
  Dump(c, r.u, "A∪B");
  const double aa = Area(c, a), ab = Area(c, b), ai = Area(c, r.i), ad = Area(c, r.d),
               ae = Area(c, r.e), au = Area(c, r.u);
  const double ta = AreaError(c, a), tb = AreaError(c, b), ti = AreaError(c, r.i),
               td = AreaError(c, r.d), te = AreaError(c, r.e), tu = AreaError(c, r.u);
  Near(ai + ad, aa, ti + td + ta, "area(A∩B) + area(A∖B) = area(A)");
  Near(ai + ae, ab, ti + te + tb, "area(A∩B) + area(B∖A) = area(B)");
  Near(au, aa + ab - ai, tu + ta + tb + ti, "area(A∪B) = area(A) + area(B) - area(A∩B)");
  for (const auto& [v, t, name] : {std::tuple{ai, ti, "A∩B"}, std::tuple{ad, td, "A∖B"},
                                   std::tuple{ae, te, "B∖A"}, std::tuple{au, tu, "A∪B"}}) {
    Expect(!(t < HUGE_VAL) || (v >= -t && v <= 2 * std::numbers::pi + t),
           std::string(name) + ": area " + std::to_string(v) + " out of [0, 2 pi] (tolerance " +
               std::to_string(t) + ")");
  }
}

// The hemisphere region: A ∩ H(n) = A ∪ ... = A, A ∖ H(n) = ∅, A ∪ H(n) = H(n).
void CheckHemisphere(const Context& c, const Region& a) {
  const Region hr = h::HemisphereRegion(c.n);
  Valid(c, hr, "HemisphereRegion");
  const Region i = h::Intersection(c.x, a, hr);
  Valid(c, i, "A∩H");
  CheckSame(c, i, a, "A∩H = A");
  Expect(h::Difference(c.x, a, hr).empty(), "A∖H is not empty");
  const Region u = h::Union(c.x, a, hr);
  Valid(c, u, "A∪H");
  for (std::size_t s = 0; s < c.samples.size(); ++s) {
    const PointInRegion lu = Loc(c, u, c.samples[s]), lh = HorizonLoc(c, c.samples[s]);
    Expect(lu == lh,
           "A∪H = H: sample " + std::to_string(s) + " " + LocName(lu) + " vs " + LocName(lh));
  }
}

// CoverageBsp: Q1 then Q2 inserted front to back.
void CheckCoverage(const Context& c, const Polygon& p1, const Polygon& p2) {
  if (!p1.convex || !p2.convex) return;
  const Region& q1 = p1.region;
  const Region& q2 = p2.region;
  h::CoverageBsp bsp(c.x, c.n);
  std::vector<h::VisibleFragment> vis;
  const auto convex_of = [](const Region& r) {
    ConvexPolygon p;
    if (!r.empty()) {
      p.vertices = r.loops[0].vertices;
      p.edges = r.loops[0].edges;
    }
    return p;
  };
  if (!q1.empty()) bsp.Insert(convex_of(q1), 1, &vis);
  if (!q2.empty()) bsp.Insert(convex_of(q2), 2, &vis);
  std::vector<Region> f1, f2;
  double a1 = 0.0, a2 = 0.0, t1 = 0.0, t2 = 0.0;
  for (const h::VisibleFragment& f : vis) {
    Expect(f.id == 1 || f.id == 2, "CoverageBsp: unknown fragment id");
    Region r = h::RegionFromConvex(f.polygon);
    Valid(c, r, "CoverageBsp fragment");
    (f.id == 1 ? a1 : a2) += Area(c, r);
    (f.id == 1 ? t1 : t2) += AreaError(c, r);
    (f.id == 1 ? f1 : f2).push_back(std::move(r));
  }
  const Region d = h::Difference(c.x, q2, q1);
  Near(a1, Area(c, q1), t1 + AreaError(c, q1), "CoverageBsp: fragments of Q1 measure Q1");
  Near(a2, Area(c, d), t2 + AreaError(c, d), "CoverageBsp: fragments of Q2 measure Q2∖Q1");
  for (std::size_t s = 0; s < c.samples.size(); ++s) {
    const SphericalVertex& q = c.samples[s];
    const PointInRegion ld = Loc(c, d, q);
    bool in_some = false;
    for (const Region& r : f2) {
      const PointInRegion lf = Loc(c, r, q);
      if (ld == PointInRegion::kOutside) {
        Expect(lf == PointInRegion::kOutside, "CoverageBsp: a fragment of Q2 contains sample " +
                                                  std::to_string(s) + " outside Q2∖Q1");
      }
      in_some = in_some || lf != PointInRegion::kOutside;
    }
    if (ld == PointInRegion::kInside) {
      Expect(in_some,
             "CoverageBsp: sample " + std::to_string(s) + " inside Q2∖Q1 is in no fragment");
    }
  }
  if (bsp.FullyCovered()) {
    const Region u = h::Union(c.x, q1, q2);
    const double tol = AreaError(c, u);
    Expect(!(tol < HUGE_VAL) || Area(c, u) >= 2 * std::numbers::pi - tol,
           "CoverageBsp: FullyCovered with uncovered area");
  }
}

// The decoded input: viewpoint, normal, polygons (their points in input order too).
struct Input {
  std::uint8_t mode = 0;
  Vec3 x, n;
  std::vector<Polygon> polys;
  std::vector<Vec3> points;
};

Input Decode(const std::uint8_t* data, std::size_t size) {
  Reader in(data, size);
  Input input;
  input.mode = in.Byte();
  Decoder dec{in, input.mode & 3};
  if (dec.encoding == 3) {
    dec.e1 = std::clamp(static_cast<int>(static_cast<std::int8_t>(in.Byte())) * 8, -1000, 1000);
    dec.e2 = std::clamp(static_cast<int>(static_cast<std::int8_t>(in.Byte())) * 8, -1000, 1000);
  }
  input.x = dec.Point();
  input.n = dec.Point();
  input.polys.resize((input.mode & 4) ? 3 : 2);
  std::vector<Vec3>& points = input.points;
  for (Polygon& p : input.polys) {
    const int m = 3 + in.Byte() % 6;
    for (int k = 0; k < m; ++k) {
      const std::uint8_t t = in.Byte();
      Vec3 q;
      if (t >= 0xC0 && !points.empty()) {
        q = points[t % points.size()];
      } else if (t >= 0x80 && points.size() >= 2) {
        const std::size_t i = t % points.size(), j = (t / 7) % points.size();
        q = points[i] * 0.5 + points[j] * 0.5;
      } else {
        q = dec.Point();
      }
      points.push_back(q);
      p.points.push_back(q);
    }
  }
  return input;
}

// Non-finite input: the operations must refuse it (the predicates throw). Intersection of the
// polygon holding the first non-finite point (or any, if x is) with another one; HemisphereRegion
// when only n is.
void CheckNonFiniteRefused(const Input& input) {
  std::size_t k = 0;
  while (k < input.polys.size() && IsFinite(input.x)) {
    bool ok = true;
    for (const Vec3& q : input.polys[k].points) ok = ok && IsFinite(q);
    if (!ok) break;
    ++k;
  }
  try {
    if (k == input.polys.size()) {
      (void)h::HemisphereRegion(input.n);
    } else {
      (void)h::Intersection(input.x, h::RegionFromPoints(input.polys[k].points),
                            h::RegionFromPoints(input.polys[k == 0 ? 1 : 0].points));
    }
  } catch (const nusselt::Error& e) {
    Expect(e.code() == nusselt::ErrorCode::kNonFiniteInput,
           std::string("non-finite input: wrong error: ") + e.what());
    return;
  }
  Fail("non-finite input accepted");
}

// The context of a finite input with a non-zero normal: what can be measured, and the input as
// printed with every failure.
Context MakeContext(const Input& input) {
  Context c;
  c.x = input.x;
  c.n = input.n;
  c.measurable = InConstructionRange(c.x) && InConstructionRange(c.n);
  for (const Vec3& p : input.points) c.measurable = c.measurable && InConstructionRange(p);
  const auto small = [](const Vec3& v) {
    return std::fabs(v.x) < 0x1p1020 && std::fabs(v.y) < 0x1p1020 && std::fabs(v.z) < 0x1p1020;
  };
  c.directions = small(c.x);
  for (const Vec3& p : input.points) c.directions = c.directions && small(p);
  // Directions of any lengths are measured: form_factor.cc scales each direction by its own
  // power of two when their lengths span more than 2^400 (pinned by
  // regressions/clipper/solid-angle-wrong-mixed-lengths and solid-angle-direction-underflow).
  // Extreme magnitudes go to the slow exact stages: fewer sample points.
  c.max_samples = c.measurable ? 48 : 16;

  const auto show = [](const char* name, const Vec3& v) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %s (%a, %a, %a)\n", name, v.x, v.y, v.z);
    return std::string(buf);
  };
  g_input = "input (mode " + std::to_string(input.mode) + "):\n" + show("x", c.x) + show("n", c.n);
  for (std::size_t k = 0; k < input.polys.size(); ++k) {
    g_input += "  polygon " + std::to_string(k) + ":\n";
    for (const Vec3& q : input.polys[k].points) g_input += show("  ", q);
  }
  return c;
}

// With mode bit 3 and a third polygon C: the chained operand A ∪ C or A ∖ C checked by point
// location against A and C.
void CheckChained(const Context& c, const std::vector<Polygon>& polys, std::uint8_t mode,
                  const Region& a, const Region& b) {
  if (polys.size() != 3 || !(mode & 8) || polys[0].region.empty() || polys[2].region.empty()) {
    return;
  }
  const Region& a0 = polys[0].region;
  const Region& cr = polys[2].region;
  for (std::size_t s = 0; s < c.samples.size(); ++s) {
    const PointInRegion l0 = Loc(c, a0, c.samples[s]), l2 = Loc(c, cr, c.samples[s]);
    const unsigned allowed = (mode & 16) ? ExpectDifference(l0, l2) : ExpectUnion(l0, l2);
    ExpectLoc(Loc(c, (mode & 32) ? b : a, c.samples[s]), allowed, l0, l2, "chained A", s);
  }
}

void Run(const std::uint8_t* data, std::size_t size) {
  Input input = Decode(data, size);
  bool finite = IsFinite(input.x) && IsFinite(input.n);
  for (const Vec3& q : input.points) finite = finite && IsFinite(q);
  if (!finite) return CheckNonFiniteRefused(input);
  if (input.n == Vec3(0.0)) {
    try {
      (void)h::HemisphereRegion(input.n);
    } catch (const nusselt::Error& e) {
      Expect(e.code() == nusselt::ErrorCode::kDegenerateInput, "zero normal: wrong error code");
      return;
    }
    Fail("zero normal accepted by HemisphereRegion");
  }
  Context c = MakeContext(input);
  std::vector<Polygon>& polys = input.polys;
  const std::uint8_t mode = input.mode;
  for (Polygon& p : polys) Prepare(c, p);

  // The operands: A (possibly chained with C), B; swapped with mode bit 5.
  Region a = polys[0].region, b = polys[1].region;
  if (polys.size() == 3 && (mode & 8) && !a.empty() && !polys[2].region.empty()) {
    const Region& cr = polys[2].region;
    a = (mode & 16) ? h::Difference(c.x, a, cr) : h::Union(c.x, a, cr);
    Valid(c, a, "chained A");
  }
  if (mode & 32) std::swap(a, b);

  for (const Polygon& p : polys) {
    if (p.convex) AddSamples(c, h::RegionFromConvex(*p.convex));
  }
  AddSamples(c, a);
  AddSamples(c, b);
  AddCrossSamples(c, a, b);

  for (const Polygon& p : polys) CheckClip(c, p);
  CheckChained(c, polys, mode, a, b);
  if (a.empty() && b.empty()) return;

  const Results r = Operate(c, a, b);
  c.max_samples = c.samples.size() + (c.measurable ? 24 : 8);  // room for the results' vertices
  for (const Region* o : {&r.i, &r.d, &r.e, &r.u}) AddSamples(c, *o);
  CheckLocations(c, a, b, r);
  CheckAreas(c, a, b, r);
  CheckSame(c, r.i, h::Intersection(c.x, b, a), "A∩B = B∩A");
  CheckSame(c, r.u, h::Union(c.x, b, a), "A∪B = B∪A");
  if (!a.empty()) CheckHemisphere(c, a);
  CheckCoverage(c, polys[0], polys[1]);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    Run(data, size);
  } catch (const nusselt::Error& e) {
    Fail(std::string("unexpected nusselt::Error on valid input: ") + e.what());
  } catch (const std::exception& e) {
    Fail(std::string("unexpected exception: ") + e.what());
  }
  return 0;
}
