// verify/src/clip_cases.cc — the seeded polygon-pair generators of clip_cases.h.
//
// Determinism: as in cases.cc, every draw comes from a splitmix64 stream seeded from (class,
// seed, index, attempt); doubles are the top 53 bits of a draw; no std:: distribution is used;
// every draw is its own statement. Polygons are built in a plane above (or beside) x as
// x + t (u e1 + v e2 + e3) for a frame (e1, e2, e3) of coordinate axes; in the degenerate classes
// u and v lie on the grid 2^-4 Z, t is a power of two and x lies on 2^-3 Z, so every point and
// every coincidence is exact.
#include "clip_cases.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>

#include "rng.h"

namespace nusselt::verify {
namespace {

// The stream of rng.h, with this file's own stream tag (so pairs never reuse cases.cc's draws).
class Rng : public SplitMixStream {
 public:
  Rng(std::uint64_t seed, std::uint64_t index, std::uint64_t stream)
      : SplitMixStream(seed, index, stream + 0x636c6970ULL) {}
};

struct Frame {
  Vec3 e1, e2, e3;
};
// The plane w = 1 above x (the sky), and the vertical plane v = 1 (a wall north of x, with w up).
const Frame kSky{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
const Frame kWall{Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0)};

// A point of a polygon in frame coordinates (u, v) at depth t along its ray.
struct Pt {
  double u, v, t = 1.0;
};

Vec3 Lift(const Vec3& x, const Frame& f, const Pt& p) {
  return x + p.t * (p.u * f.e1 + p.v * f.e2 + f.e3);
}

double Grid(Rng& r, int lo, int hi) { return r.Int(lo, hi) * 0x1p-4; }  // 2^-4 Z in [lo, hi]/16

// Convex hull (counter-clockwise in (u, v), no collinear points) of points on the grid, with
// exact cross products (all coordinates are small multiples of 2^-4).
std::vector<Pt> Hull(std::vector<Pt> p) {
  std::sort(p.begin(), p.end(),
            [](const Pt& a, const Pt& b) { return a.u < b.u || (a.u == b.u && a.v < b.v); });
  p.erase(std::unique(p.begin(), p.end(),
                      [](const Pt& a, const Pt& b) { return a.u == b.u && a.v == b.v; }),
          p.end());
  if (p.size() < 3) return {};
  const auto cross = [](const Pt& o, const Pt& a, const Pt& b) {
    return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u);
  };
  std::vector<Pt> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Exact checks (robust::Orient).
bool ConvexCcw(const Vec3& x, const std::vector<Vec3>& b) {
  const std::size_t n = b.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (robust::Orient(x, b[i], b[(i + 1) % n], b[(i + 2) % n]) != robust::Sign::Positive) {
      return false;
    }
  }
  // Locally convex everywhere; also winding once: the polygon lies on the positive side of
  // every edge circle (no vertex strictly behind any edge).
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (robust::Orient(x, b[i], b[(i + 1) % n], b[j]) == robust::Sign::Negative) return false;
    }
  }
  return true;
}
bool FanCcw(const Vec3& x, const Vec3& c, const std::vector<Vec3>& b) {
  const std::size_t n = b.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (robust::Orient(x, c, b[i], b[(i + 1) % n]) != robust::Sign::Positive) return false;
  }
  return true;
}

// A convex polygon from its boundary (either orientation: made counter-clockwise).
std::optional<ClipPolygon> Convex(const Vec3& x, std::vector<Vec3> b) {
  if (!ConvexCcw(x, b)) {
    std::reverse(b.begin(), b.end());
    if (!ConvexCcw(x, b)) return std::nullopt;
  }
  ClipPolygon p;
  p.boundary = b;
  p.pieces = {b};
  return p;
}
// A star polygon with kernel point c (either orientation).
std::optional<ClipPolygon> StarPolygon(const Vec3& x, const Vec3& c, std::vector<Vec3> b) {
  if (!FanCcw(x, c, b)) {
    std::reverse(b.begin(), b.end());
    if (!FanCcw(x, c, b)) return std::nullopt;
  }
  ClipPolygon p;
  p.boundary = b;
  const std::size_t n = b.size();
  for (std::size_t i = 0; i < n; ++i) p.pieces.push_back({c, b[i], b[(i + 1) % n]});
  return p;
}

std::vector<Vec3> LiftAll(const Vec3& x, const Frame& f, const std::vector<Pt>& p) {
  std::vector<Vec3> out;
  for (const Pt& q : p) out.push_back(Lift(x, f, q));
  return out;
}

// A random x on 2^-3 Z (small), normal +z.
Vec3 RandomX(Rng& r) {
  const double a = r.Int(-16, 16) * 0.125;
  const double b = r.Int(-16, 16) * 0.125;
  const double c = r.Int(-16, 16) * 0.125;
  return Vec3(a, b, c);
}

// Random convex (all radii equal) or star polygon around (cu, cv), not on a grid.
std::vector<Pt> RoundPolygon(Rng& r, int k, double cu, double cv, double radius, bool convex) {
  std::vector<Pt> p;
  for (int i = 0; i < k; ++i) {
    const double jitter = r.Range(0.3, 0.7);
    const double th = 2 * std::numbers::pi * (i + jitter) / k;
    const double ri = convex ? radius : r.Range(0.3 * radius, radius);
    // Generic positions on a fine grid (2^-20 for u, v; depths t powers of two): the exact
    // coordinates Nef_S2 computes with stay short enough for a campaign of 10^4 pairs.
    const double t = std::ldexp(1.0, r.Int(-1, 1));
    const double u = std::round((cu + ri * std::cos(th)) * 0x1p20) * 0x1p-20;
    const double v = std::round((cv + ri * std::sin(th)) * 0x1p20) * 0x1p-20;
    p.push_back(Pt{u, v, t});
  }
  return p;
}

// A grid convex polygon: hull of k random grid points in [lo, hi]^2 (units of 2^-4).
std::vector<Pt> GridHull(Rng& r, int k, int ulo, int uhi, int vlo, int vhi) {
  std::vector<Pt> p;
  for (int i = 0; i < k; ++i) {
    const double u = Grid(r, ulo, uhi);
    const double v = Grid(r, vlo, vhi);
    p.push_back(Pt{u, v, 1.0});
  }
  return Hull(p);
}

// Some points moved along their rays (t = 2 or 4): same directions, other scene points.
void RandomDepths(Rng& r, std::vector<Pt>& p) {
  for (Pt& q : p) {
    if (r.Chance(1, 3)) q.t = r.Chance(1, 2) ? 2.0 : 4.0;
  }
}

// An interior point of a convex grid polygon (dyadic): the midpoint of vertex 0 and the
// midpoint of the opposite edge.
Pt InteriorPoint(const std::vector<Pt>& h) {
  const std::size_t m = h.size() / 2;
  const Pt& a = h[m];
  const Pt& b = h[(m + 1) % h.size()];
  const double eu = 0.5 * (a.u + b.u), ev = 0.5 * (a.v + b.v);
  return Pt{0.5 * (h[0].u + eu), 0.5 * (h[0].v + ev), 1.0};
}

double Ulps(double v, int k) {
  for (; k > 0; --k) v = std::nextafter(v, std::numeric_limits<double>::infinity());
  for (; k < 0; ++k) v = std::nextafter(v, -std::numeric_limits<double>::infinity());
  return v;
}

// ---------------------------------------------------------------------------------------------
// One attempt per class; nullopt when the draw is unusable (redrawn by the caller).

using Attempt = std::optional<ClipPair>;

Attempt MakeConvex(Rng& r) {
  ClipPair p;
  p.x = RandomX(r);
  p.n = Vec3(0, 0, 1);
  const int ka = r.Int(3, 10);
  const int kb = r.Int(3, 10);
  const double ra = r.Range(0.3, 1.5);
  const double cu = r.Range(-1.2, 1.2), cv = r.Range(-1.2, 1.2);
  const double rb = r.Range(0.3, 1.5);
  auto a = Convex(p.x, LiftAll(p.x, kSky, RoundPolygon(r, ka, 0, 0, ra, true)));
  auto b = Convex(p.x, LiftAll(p.x, kSky, RoundPolygon(r, kb, cu, cv, rb, true)));
  if (!a || !b) return std::nullopt;
  p.a = *a;
  p.b = *b;
  return p;
}

Attempt MakeNonConvex(Rng& r) {
  ClipPair p;
  p.x = RandomX(r);
  p.n = Vec3(0, 0, 1);
  const int ka = r.Int(4, 12);
  const int kb = r.Int(4, 12);
  const double ra = r.Range(0.5, 1.8);
  const double cu = r.Range(-1.2, 1.2), cv = r.Range(-1.2, 1.2);
  const double rb = r.Range(0.5, 1.8);
  auto a = StarPolygon(p.x, Lift(p.x, kSky, Pt{0, 0, 1}),
                       LiftAll(p.x, kSky, RoundPolygon(r, ka, 0, 0, ra, false)));
  auto b = StarPolygon(p.x, Lift(p.x, kSky, Pt{cu, cv, 1}),
                       LiftAll(p.x, kSky, RoundPolygon(r, kb, cu, cv, rb, false)));
  if (!a || !b) return std::nullopt;
  p.a = *a;
  p.b = *b;
  return p;
}

Attempt MakeSharedEdge(Rng& r) {
  ClipPair p;
  p.x = RandomX(r);
  p.n = Vec3(0, 0, 1);
  std::vector<Pt> h = GridHull(r, r.Int(3, 9), -24, 24, -24, 24);
  if (h.size() < 3) return std::nullopt;
  const std::size_t i = static_cast<std::size_t>(r.Int(0, static_cast<int>(h.size()) - 1));
  Pt a = h[i], b = h[(i + 1) % h.size()];
  std::vector<Pt> ha = h;
  RandomDepths(r, ha);
  auto pa = Convex(p.x, LiftAll(p.x, kSky, ha));
  if (!pa) return std::nullopt;
  const bool same = r.Chance(1, 3);
  // B: (b, a, q...) on the far side of the edge (adjacent), or (a, b, q...) on A's side.
  std::vector<Pt> bp = same ? std::vector<Pt>{a, b} : std::vector<Pt>{b, a};
  const int extra = r.Int(1, 2);
  for (int e = 0; e < extra; ++e) bp.push_back(Pt{Grid(r, -40, 40), Grid(r, -40, 40), 1.0});
  if (r.Chance(1, 2)) bp[0].t = 2.0;  // other points on the same rays
  if (r.Chance(1, 2)) bp[1].t = 4.0;
  auto pb = Convex(p.x, LiftAll(p.x, kSky, bp));
  if (!pb) return std::nullopt;
  // (Convex may have reversed B when q fell on the other side: then the shared edge runs the
  // other way, which is the other variant of the class.)
  p.a = *pa;
  p.b = *pb;
  return p;
}

// The pair p with a and b lifted to random depths under the sky (a's depths drawn first), or
// nullopt when either is not spherically convex.
Attempt WithDepths(Rng& r, ClipPair p, std::vector<Pt>& a, std::vector<Pt>& b) {
  RandomDepths(r, a);
  RandomDepths(r, b);
  auto pa = Convex(p.x, LiftAll(p.x, kSky, a));
  auto pb = Convex(p.x, LiftAll(p.x, kSky, b));
  if (!pa || !pb) return std::nullopt;
  p.a = *pa;
  p.b = *pb;
  return p;
}

Attempt MakeSharedVertex(Rng& r) {
  ClipPair p;
  p.x = RandomX(r);
  p.n = Vec3(0, 0, 1);
  std::vector<Pt> ha = GridHull(r, r.Int(3, 9), -24, 24, -24, 24);
  std::vector<Pt> hb = GridHull(r, r.Int(3, 9), -24, 24, -24, 24);
  if (ha.size() < 3 || hb.size() < 3) return std::nullopt;
  const std::size_t i = static_cast<std::size_t>(r.Int(0, static_cast<int>(ha.size()) - 1));
  const std::size_t j = static_cast<std::size_t>(r.Int(0, static_cast<int>(hb.size()) - 1));
  const double du = ha[i].u - hb[j].u, dv = ha[i].v - hb[j].v;
  for (Pt& q : hb) {
    q.u += du;
    q.v += dv;
  }
  return WithDepths(r, p, ha, hb);
}

Attempt MakeCollinear(Rng& r) {
  ClipPair p;
  p.x = RandomX(r);
  p.n = Vec3(0, 0, 1);
  std::vector<Pt> h = GridHull(r, r.Int(3, 9), -24, 24, -24, 24);
  if (h.size() < 3) return std::nullopt;
  const std::size_t i = static_cast<std::size_t>(r.Int(0, static_cast<int>(h.size()) - 1));
  const Pt a = h[i], b = h[(i + 1) % h.size()];
  const double eu = b.u - a.u, ev = b.v - a.v;
  // Parameters along the edge line on 2^-2 Z in [-1, 2]: overlapping, inside, beyond.
  const double s = r.Int(-4, 8) * 0.25;
  double t = r.Int(-4, 8) * 0.25;
  if (t == s) t = s + 0.25;
  const double wu = Grid(r, -24, 24), wv = Grid(r, -24, 24);
  if (eu * wv - ev * wu == 0.0) return std::nullopt;
  std::vector<Pt> bp = {Pt{a.u + s * eu, a.v + s * ev, 1.0}, Pt{a.u + t * eu, a.v + t * ev, 1.0}};
  if (r.Chance(1, 2)) {
    bp.push_back(Pt{bp[1].u + wu, bp[1].v + wv, 1.0});
    bp.push_back(Pt{bp[0].u + wu, bp[0].v + wv, 1.0});
  } else {
    bp.push_back(Pt{0.5 * (bp[0].u + bp[1].u) + wu, 0.5 * (bp[0].v + bp[1].v) + wv, 1.0});
  }
  return WithDepths(r, p, h, bp);
}

Attempt MakeContainment(Rng& r) {
  ClipPair p;
  p.x = RandomX(r);
  p.n = Vec3(0, 0, 1);
  const bool star = r.Chance(1, 2);
  // mode 0: the small polygon inside the big one (B inside A), 1: A inside B, 2: far apart.
  const int mode = r.Int(0, 2);
  const double shift = mode == 2 ? 6.0 : 0.0;
  std::optional<ClipPolygon> outer, inner;
  if (star) {
    // A star and a smaller copy scaled about its kernel point (inside: the star is star-shaped
    // w.r.t. that point and the copy shrinks towards it).
    std::vector<Pt> s;
    const int k = r.Int(4, 10);
    for (int i = 0; i < k; ++i) {
      const double th = 2 * std::numbers::pi * (i + r.Range(0.3, 0.7)) / k;
      const double rad = r.Int(8, 32);
      s.push_back(Pt{std::round(rad * std::cos(th)) * 0x1p-4,
                     std::round(rad * std::sin(th)) * 0x1p-4, 1.0});
    }
    std::vector<Pt> small = s;
    const double f = r.Chance(1, 2) ? 0.5 : 0.25;
    for (Pt& q : small) {
      q.u = f * q.u + shift;
      q.v *= f;
    }
    RandomDepths(r, s);
    RandomDepths(r, small);
    outer = StarPolygon(p.x, Lift(p.x, kSky, Pt{0, 0, 1}), LiftAll(p.x, kSky, s));
    inner = StarPolygon(p.x, Lift(p.x, kSky, Pt{shift, 0, 1}), LiftAll(p.x, kSky, small));
  } else {
    std::vector<Pt> h = GridHull(r, r.Int(3, 9), -32, 32, -32, 32);
    if (h.size() < 3) return std::nullopt;
    const Pt c = InteriorPoint(h);
    const double f = r.Chance(1, 2) ? 0.5 : (r.Chance(1, 2) ? 0.25 : 0.75);
    std::vector<Pt> small = h;
    for (Pt& q : small) {
      q.u = c.u + f * (q.u - c.u) + shift;
      q.v = c.v + f * (q.v - c.v);
    }
    RandomDepths(r, h);
    RandomDepths(r, small);
    outer = Convex(p.x, LiftAll(p.x, kSky, h));
    inner = Convex(p.x, LiftAll(p.x, kSky, small));
  }
  if (!outer || !inner) return std::nullopt;
  if (mode == 1) {
    p.a = *inner;
    p.b = *outer;
  } else {
    p.a = *outer;
    p.b = *inner;
  }
  return p;
}

Attempt MakeHorizon(Rng& r) {
  ClipPair p;
  p.x = RandomX(r);
  p.n = Vec3(0, 0, 1);
  // Walls in the plane v = 1 north of x; w (height) on the grid in [-1, 2], often exactly 0.
  const auto wall = [&]() -> std::optional<ClipPolygon> {
    std::vector<Pt> q;
    const int k = r.Int(3, 8);
    for (int i = 0; i < k; ++i) {
      const double u = Grid(r, -32, 32);
      const double w = r.Chance(1, 3) ? 0.0 : Grid(r, -16, 32);
      q.push_back(Pt{u, w, 1.0});
    }
    std::vector<Pt> h = Hull(q);
    if (h.size() < 3) return std::nullopt;
    RandomDepths(r, h);
    return Convex(p.x, LiftAll(p.x, kWall, h));
  };
  auto a = wall();
  auto b = wall();
  if (!a || !b) return std::nullopt;
  a->clip_to_horizon = true;
  b->clip_to_horizon = true;
  p.a = *a;
  p.b = *b;
  return p;
}

// A polygon with every coordinate of its vertices moved by up to 3 ulps with probability 1/2;
// rebuilt (convex) and re-checked by the caller. Zeros move too: one ulp of 0 is the smallest
// subnormal, so edges on a common line come apart by subnormal amounts, whose crossings
// robust::ImplicitDirection places exactly (Constructions.CirclesDifferingBySubnormalAmounts).
std::vector<Vec3> Perturb(Rng& r, std::vector<Vec3> b) {
  for (Vec3& v : b) {
    for (int k = 0; k < 3; ++k) {
      if (r.Chance(1, 2)) v[k] = Ulps(v[k], r.Int(-3, 3));
    }
  }
  return b;
}

Attempt MakeNearDegenerate(Rng& r) {
  const int base = r.Int(0, 3);
  Attempt p = base == 0   ? MakeSharedEdge(r)
              : base == 1 ? MakeSharedVertex(r)
              : base == 2 ? MakeCollinear(r)
                          : MakeContainment(r);
  if (!p) return std::nullopt;
  if (p->b.pieces.size() != 1) return std::nullopt;  // perturb convex polygons only
  auto b = Convex(p->x, Perturb(r, p->b.boundary));
  if (!b) return std::nullopt;
  p->b = *b;
  return p;
}

Attempt MakeOne(ClipClass c, Rng& r) {
  switch (c) {
    case ClipClass::kConvex:
      return MakeConvex(r);
    case ClipClass::kNonConvex:
      return MakeNonConvex(r);
    case ClipClass::kSharedEdge:
      return MakeSharedEdge(r);
    case ClipClass::kSharedVertex:
      return MakeSharedVertex(r);
    case ClipClass::kCollinear:
      return MakeCollinear(r);
    case ClipClass::kContainment:
      return MakeContainment(r);
    case ClipClass::kHorizon:
      return MakeHorizon(r);
    case ClipClass::kNearDegenerate:
      return MakeNearDegenerate(r);
  }
  return std::nullopt;
}

void Line(std::string& out, const char* name, const Vec3& v) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s %a %a %a\n", name, v.x, v.y, v.z);
  out += buf;
}
void PolygonText(std::string& out, const char* name, const ClipPolygon& p) {
  out += std::string(name) + (p.clip_to_horizon ? " clipped to the hemisphere\n" : "\n");
  for (const Vec3& v : p.boundary) Line(out, "  v", v);
  for (std::size_t i = 0; i < p.pieces.size(); ++i) {
    out += "  piece " + std::to_string(i) + "\n";
    for (const Vec3& v : p.pieces[i]) Line(out, "    v", v);
  }
}

}  // namespace

const char* ClipClassName(ClipClass c) {
  switch (c) {
    case ClipClass::kConvex:
      return "convex";
    case ClipClass::kNonConvex:
      return "nonconvex";
    case ClipClass::kSharedEdge:
      return "shared_edge";
    case ClipClass::kSharedVertex:
      return "shared_vertex";
    case ClipClass::kCollinear:
      return "collinear";
    case ClipClass::kContainment:
      return "containment";
    case ClipClass::kHorizon:
      return "horizon";
    case ClipClass::kNearDegenerate:
      return "near_degenerate";
  }
  return "?";
}

std::optional<ClipClass> ParseClipClass(std::string_view name) {
  for (ClipClass c : kAllClipClasses) {
    if (name == ClipClassName(c)) return c;
  }
  return std::nullopt;
}

ClipPair GenerateClipPair(ClipClass c, std::uint64_t seed, std::uint64_t index) {
  for (std::uint64_t attempt = 0;; ++attempt) {
    Rng r(seed, index, static_cast<std::uint64_t>(c) * 1000003ULL + attempt);
    if (Attempt p = MakeOne(c, r)) return *p;
  }
}

ClipPair GenerateConvexPair(int k, std::uint64_t seed, std::uint64_t index) {
  for (std::uint64_t attempt = 0;; ++attempt) {
    Rng r(seed, index, 0xbe9c4ULL * 1000003ULL + static_cast<std::uint64_t>(k) * 7919ULL + attempt);
    ClipPair p;
    p.x = RandomX(r);
    p.n = Vec3(0, 0, 1);
    const double cu = r.Range(-0.6, 0.6), cv = r.Range(-0.6, 0.6);
    auto a = Convex(p.x, LiftAll(p.x, kSky, RoundPolygon(r, k, 0, 0, 1.0, true)));
    auto b = Convex(p.x, LiftAll(p.x, kSky, RoundPolygon(r, k, cu, cv, 1.0, true)));
    if (!a || !b) continue;
    p.a = *a;
    p.b = *b;
    return p;
  }
}

std::string Describe(const ClipPair& p) {
  std::string out;
  Line(out, "x", p.x);
  Line(out, "n", p.n);
  PolygonText(out, "A", p.a);
  PolygonText(out, "B", p.b);
  return out;
}

std::optional<ClipPolygon> ConvexClipPolygon(const Vec3& x, std::vector<Vec3> b) {
  return Convex(x, std::move(b));
}

}  // namespace nusselt::verify
