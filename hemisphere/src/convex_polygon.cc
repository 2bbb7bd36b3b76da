// hemisphere/src/convex_polygon.cc
#include "nusselt/hemisphere/convex_polygon.h"

#include <cmath>
#include <utility>

#include "nusselt/robust/constructions.h"

namespace nusselt::hemisphere {

GreatCircle Reversed(const GreatCircle& c) {
  return c.is_plane() ? GreatCircle::Plane(-c.n()) : GreatCircle::Edge(c.b(), c.a());
}

Sign SphericalVertex::SideOf(const Vec3& x, const GreatCircle& c) const {
  if (is_explicit) return robust::CircleSide(x, c, p);
  const Sign s = robust::ImplicitSide(x, c1, c2, c);
  return sign * s;
}

namespace {

// Two edge circles through a common scene point q meet at +-(q - x), exactly: with
// n1 = s1 (q' x u1), n2 = s2 (q' x u2) (q' = q - x, u_i = the other endpoint minus x, s_i = +1
// when q is the circle's first point), n1 x n2 = s1 s2 det(q', u1, u2) q'. The rounded cross
// product of the two normals loses the direction entirely when the circles nearly coincide (three
// nearly collinear vertices of a split piece), so the shared point's direction is used instead
// (pinned by verify/regressions/closed-room-nearly-collinear-split-vertices.json). Returns false
// when the circles share no endpoint or the sign is zero.
bool SharedEndpointDirection(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2, Vec3* d) {
  if (c1.is_plane() || c2.is_plane()) return false;
  const Vec3* q = nullptr;
  int s1 = 1, s2 = 1;
  Vec3 u1, u2;
  for (int i = 0; i < 2 && !q; ++i) {
    for (int j = 0; j < 2 && !q; ++j) {
      const Vec3& p1 = i == 0 ? c1.a() : c1.b();
      const Vec3& p2 = j == 0 ? c2.a() : c2.b();
      if (p1 == p2) {
        q = &p1;
        s1 = i == 0 ? 1 : -1;
        s2 = j == 0 ? 1 : -1;
        u1 = i == 0 ? c1.b() : c1.a();
        u2 = j == 0 ? c2.b() : c2.a();
      }
    }
  }
  if (!q) return false;
  const int o = static_cast<int>(robust::Orient(x, *q, u1, u2));
  if (o == 0) return false;
  *d = (s1 * s2 * o > 0) ? *q - x : x - *q;
  return true;
}

}  // namespace

Vec3 SphericalVertex::Direction(const Vec3& x) const {
  if (is_explicit) return p - x;
  Vec3 d;
  if (SharedEndpointDirection(x, c1, c2, &d)) return sign == Sign::Negative ? -d : d;
  d = robust::ImplicitDirection(x, c1, c2);
  if (sign == Sign::Negative) d = -d;
  // Scale by a power of two (exactly) to the length scale of the circle's defining points, so
  // that the fragment's directions have comparable lengths (form_factor.h, kappa).
  const GreatCircle& c = c1.is_plane() ? c2 : c1;
  if (c.is_plane()) return d;
  const Vec3 r = c.a() - x;
  const double rm = std::fmax(std::fabs(r.x), std::fmax(std::fabs(r.y), std::fabs(r.z)));
  const double dm = std::fmax(std::fabs(d.x), std::fmax(std::fabs(d.y), std::fabs(d.z)));
  if (rm == 0.0 || dm == 0.0 || !std::isfinite(dm)) return d;
  int er, ed;
  std::frexp(rm, &er);
  std::frexp(dm, &ed);
  return Vec3(std::ldexp(d.x, er - ed), std::ldexp(d.y, er - ed), std::ldexp(d.z, er - ed));
}

std::vector<Vec3> ConvexPolygon::Directions(const Vec3& x) const {
  std::vector<Vec3> out;
  out.reserve(vertices.size());
  for (const SphericalVertex& v : vertices) out.push_back(v.Direction(x));
  return out;
}

std::vector<Vec3> MeasureDirections(const Vec3& x, const std::vector<SphericalVertex>& vertices,
                                    const std::vector<GreatCircle>& edges) {
  std::vector<Vec3> d;
  d.reserve(vertices.size());
  for (const SphericalVertex& v : vertices) d.push_back(v.Direction(x));
  if (d.size() < 2 || edges.size() != d.size()) return d;
  // Unit vector and length, scaled by a power of two first so that neither overflows nor
  // underflows (length 0 for a zero or non-finite vector).
  struct Polar {
    Vec3 unit{0.0};
    double length = 0.0;
  };
  const auto polar = [](const Vec3& v) {
    const double m = std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
    if (!(m > 0.0) || !std::isfinite(m)) return Polar{};
    int e = 0;
    std::frexp(m, &e);
    const Vec3 s(std::ldexp(v.x, -e), std::ldexp(v.y, -e), std::ldexp(v.z, -e));
    const double l = std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
    return Polar{s / l, std::ldexp(l, e)};
  };
  std::vector<Polar> u;
  u.reserve(d.size());
  for (const Vec3& v : d) u.push_back(polar(v));
  // The midpoint of every edge longer than 2 pi / 3 (cos of its length below -1/2), if any (most
  // fragments have none: then d is returned as it is).
  std::vector<std::pair<std::size_t, Vec3>> mid;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const std::size_t j = (i + 1) % d.size();
    const Vec3& ua = u[i].unit;
    const Vec3& ub = u[j].unit;
    if (!(ua.x * ub.x + ua.y * ub.y + ua.z * ub.z < -0.5)) continue;
    const Vec3 nc = polar(robust::CircleNormal(x, edges[i])).unit;
    if (nc == Vec3(0.0)) continue;
    // Walking from a with the interior (nc's side) on the left goes along nc x a; the point half
    // way to b is nc x (a - b) (unit vectors), whatever the length, pi included.
    const Vec3 w = ua - ub;
    const Vec3 m =
        polar(Vec3(nc.y * w.z - nc.z * w.y, nc.z * w.x - nc.x * w.z, nc.x * w.y - nc.y * w.x)).unit;
    if (m == Vec3(0.0)) continue;
    // About as long as its neighbours (form_factor.h: comparable lengths keep kappa small).
    const double len = 0.5 * u[i].length + 0.5 * u[j].length;
    mid.emplace_back(i, std::isfinite(len) && len > 0.0 ? m * len : m);
  }
  if (mid.empty()) return d;
  std::vector<Vec3> out;
  out.reserve(d.size() + mid.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    out.push_back(d[i]);
    if (k < mid.size() && mid[k].first == i) out.push_back(mid[k++].second);
  }
  return out;
}

PolygonSide Classify(const Vec3& x, const ConvexPolygon& p, const GreatCircle& c,
                     std::vector<Sign>* sides) {
  bool pos = false, neg = false;
  if (sides) sides->resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Sign s = p.vertices[i].SideOf(x, c);
    if (sides) (*sides)[i] = s;
    pos |= s == Sign::Positive;
    neg |= s == Sign::Negative;
  }
  if (pos && neg) return PolygonSide::kStraddles;
  if (pos) return PolygonSide::kPositive;
  if (neg) return PolygonSide::kNegative;
  return PolygonSide::kOnCircle;
}

namespace {

// One side of a split: keep vertices with side * keep >= 0, insert crossings.
void KeepSide(const ConvexPolygon& p, const std::vector<Sign>& sides, const GreatCircle& c,
              int keep, ConvexPolygon* out) {
  out->vertices.clear();
  out->edges.clear();
  const GreatCircle along = keep > 0 ? c : Reversed(c);
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const int si = robust::ToInt(sides[i]) * keep, sj = robust::ToInt(sides[j]) * keep;
    const GreatCircle& e = p.edges[i];
    if (si >= 0) {
      out->vertices.push_back(p.vertices[i]);
      // The edge from a kept vertex stays on e unless it leaves the kept side here.
      out->edges.push_back(si == 0 && sj < 0 ? along : e);
    }
    if (si > 0 && sj < 0) {
      // Leaving the kept side: the crossing (e leaves the positive side of `along`) is
      // n_e x n_along; the boundary then follows `along`.
      out->vertices.push_back(SphericalVertex::Implicit(e, along, Sign::Positive));
      out->edges.push_back(along);
    } else if (si < 0 && sj > 0) {
      // Entering: the crossing is -(n_e x n_along) = n_along x n_e; the boundary follows e.
      out->vertices.push_back(SphericalVertex::Implicit(e, along, Sign::Negative));
      out->edges.push_back(e);
    }
  }
}

}  // namespace

void Split(const Vec3& x, const ConvexPolygon& p, const GreatCircle& c, ConvexPolygon* positive,
           ConvexPolygon* negative) {
  std::vector<Sign> sides;
  const PolygonSide where = Classify(x, p, c, &sides);
  if (positive) *positive = ConvexPolygon{};
  if (negative) *negative = ConvexPolygon{};
  switch (where) {
    case PolygonSide::kPositive:
      if (positive) *positive = p;
      return;
    case PolygonSide::kNegative:
      if (negative) *negative = p;
      return;
    case PolygonSide::kOnCircle:
      return;
    case PolygonSide::kStraddles:
      break;
  }
  if (positive) KeepSide(p, sides, c, 1, positive);
  if (negative) KeepSide(p, sides, c, -1, negative);
}

}  // namespace nusselt::hemisphere
