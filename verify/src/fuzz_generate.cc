// verify/src/fuzz_generate.cc — generators of the fuzz classes (fuzz_generate.h).
//
// Geometry is built in frames (o, e1, e2) with o on 2^-3 Z^3 and e1, e2 small integer vectors:
// a point o + u e1 + v e2 with u, v on 2^-4 Z (|u|, |v| < 8) is exact in doubles, so every face is
// exactly planar and every designed coincidence is exact. Faces are counter-clockwise seen from
// the side e1 x e2 points to, then flipped at random (a face seen from behind still occludes).
#include "fuzz_generate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>

#include "nusselt/test_support/shapes.h"
#include "rng.h"

namespace nusselt::verify {
namespace {

using Rng = SplitMixStream;

constexpr std::uint64_t kTagCoplanar = 0x636f706c616e6172ULL;
constexpr std::uint64_t kTagTouching = 0x746f756368696e67ULL;
constexpr std::uint64_t kTagInterpenetrating = 0x696e746572706e74ULL;
constexpr std::uint64_t kTagNear = 0x6e656172ULL;
constexpr std::uint64_t kTagScene = 0x7363656e65ULL;

// A uniform multiple of 1/16 (1/8) in [lo/16, hi/16] ([lo/8, hi/8]): exact in doubles, so the
// generated configurations are exactly coplanar or touching where they are meant to be.
double Sixteenths(Rng& r, int lo, int hi) { return r.Int(lo, hi) * 0x1p-4; }
double Eighths(Rng& r, int lo, int hi) { return r.Int(lo, hi) * 0.125; }

struct Frame {
  Vec3 o, e1, e2;
  Vec3 P(double u, double v) const { return o + u * e1 + v * e2; }
  Vec3 N() const { return glm::cross(e1, e2); }  // exact: small integers
};

const Vec3 kAxes[3] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};

// A frame whose normal is the coordinate axis k (times s = +-1).
Frame AxisFrame(const Vec3& o, int k, int s) {
  Frame f{o, kAxes[(k + 1) % 3], kAxes[(k + 2) % 3]};
  if (s < 0) std::swap(f.e1, f.e2);
  return f;
}

Vec3 GridPoint(Rng& r, int lo, int hi) {
  return Vec3(Eighths(r, lo, hi), Eighths(r, lo, hi), Eighths(r, lo, hi));
}

Frame RandomFrame(Rng& r) {
  const Vec3 o = GridPoint(r, -16, 16);
  if (r.Chance(1, 2)) return AxisFrame(o, r.Int(0, 2), r.Chance(1, 2) ? 1 : -1);
  for (;;) {
    const Vec3 e1(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
    const Vec3 e2(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
    const Vec3 n = glm::cross(e1, e2);
    if (n != Vec3(0.0)) return Frame{o, e1, e2};
  }
}

Vec3 RandomRadiosity(Rng& r) {
  if (!r.Chance(1, 3)) return Vec3(0.0);
  return Vec3(r.Int(1, 8) * 0.25, r.Int(1, 8) * 0.25, r.Int(1, 8) * 0.25);
}

FuzzFace Face(std::vector<Vec3> v, Rng& r, bool may_flip = true) {
  if (may_flip && r.Chance(1, 2)) std::reverse(v.begin(), v.end());
  return FuzzFace{std::move(v), RandomRadiosity(r), false};
}

std::vector<Vec3> Rect(const Frame& f, double u0, double u1, double v0, double v1) {
  return {f.P(u0, v0), f.P(u1, v0), f.P(u1, v1), f.P(u0, v1)};
}

// Convex hull (counter-clockwise, no collinear points) of points (u, v) on the 2^-4 grid: the
// cross products of such small dyadics are exact.
std::vector<std::pair<double, double>> Hull(std::vector<std::pair<double, double>> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return {};
  const auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a.first - o.first) * (b.second - o.second) -
           (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h.size() >= 3 ? h : std::vector<std::pair<double, double>>{};
}

std::vector<Vec3> RandomHull(Rng& r, const Frame& f, double cu, double cv, int spread) {
  for (;;) {
    std::vector<std::pair<double, double>> p;
    const int k = r.Int(3, 7);
    for (int i = 0; i < k; ++i) {
      p.emplace_back(cu + Sixteenths(r, -spread, spread), cv + Sixteenths(r, -spread, spread));
    }
    const auto h = Hull(p);
    if (h.empty()) continue;
    std::vector<Vec3> out;
    for (const auto& [u, v] : h) out.push_back(f.P(u, v));
    return out;
  }
}

struct UvRect {
  double u0, u1, v0, v1;
};
UvRect RandomUvRect(Rng& r, int lo, int hi) {
  const double u0 = Sixteenths(r, lo, hi - 2), v0 = Sixteenths(r, lo, hi - 2);
  return UvRect{u0, u0 + Sixteenths(r, 2, hi - lo), v0, v0 + Sixteenths(r, 2, hi - lo)};
}

// A viewpoint seen from a plane frame: in the plane (h = 0) or off it on the grid, sometimes
// moved off the grid by random doubles.
Vec3 ViewpointNear(Rng& r, const Frame& f, bool in_plane) {
  Vec3 x = f.P(Sixteenths(r, -40, 40), Sixteenths(r, -40, 40));
  if (in_plane) return x;
  const double h = Eighths(r, 1, 24) * (r.Chance(1, 2) ? 1 : -1);
  x += h * f.N();
  if (r.Chance(1, 3)) x += Vec3(r.Range(-0.5, 0.5), r.Range(-0.5, 0.5), r.Range(-0.5, 0.5));
  return x;
}

// A normal: along the hint (either way), nearly along it, perpendicular-ish (small integers) or
// random doubles.
Vec3 RandomNormal(Rng& r, const Vec3& hint) {
  // A zero hint (x on the vertex it was derived from) falls through to a random normal.
  switch (hint == Vec3(0.0) ? 4 : r.Int(0, 4)) {
    case 0:
      return r.Chance(1, 2) ? hint : -hint;
    case 1:
      return hint + Vec3(r.Range(-1e-6, 1e-6), r.Range(-1e-6, 1e-6), r.Range(-1e-6, 1e-6));
    case 2:
      for (;;) {
        const Vec3 n(r.Int(-3, 3), r.Int(-3, 3), r.Int(-3, 3));
        if (n != Vec3(0.0)) return n;
      }
    default:
      for (;;) {
        const Vec3 n(r.Range(-1, 1), r.Range(-1, 1), r.Range(-1, 1));
        if (n != Vec3(0.0)) return n;
      }
  }
}

// Axis-aligned box [lo, hi], faces facing out (or in, for a room).
std::vector<std::vector<Vec3>> Box(const Vec3& lo, const Vec3& hi, bool outward) {
  return test_support::BoxQuads(lo, hi, !outward);
}

// Parallelepiped o + a e1 + b e2 + c e3 (a, b, c in [0, 1]), faces facing out.
std::vector<std::vector<Vec3>> Parallelepiped(const Vec3& o, Vec3 e1, Vec3 e2, Vec3 e3) {
  if (glm::dot(glm::cross(e1, e2), e3) < 0) std::swap(e1, e2);  // exact: small integers
  const auto p = [&](int a, int b, int c) {
    return o + double(a) * e1 + double(b) * e2 + double(c) * e3;
  };
  return {
      {p(0, 0, 0), p(0, 1, 0), p(1, 1, 0), p(1, 0, 0)},  // c = 0, normal -e3
      {p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1)},  // c = 1, normal +e3
      {p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1)},  // b = 0, normal -e2
      {p(0, 1, 0), p(0, 1, 1), p(1, 1, 1), p(1, 1, 0)},  // b = 1
      {p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), p(0, 1, 0)},  // a = 0
      {p(1, 0, 0), p(1, 1, 0), p(1, 1, 1), p(1, 0, 1)},  // a = 1
  };
}

void AddFaces(FuzzCase& c, Rng& r, const std::vector<std::vector<Vec3>>& faces) {
  for (const auto& f : faces) c.faces.push_back(Face(f, r, false));
}

// ---------------------------------------------------------------------------------------------
// Parallel rectangles: n along a coordinate axis, an emitter facing x at distance de, occluders
// strictly between, some coplanar with each other or sharing edges; with `touching`, shadows
// that end exactly on the emitter's edges (de a power of two, so the scaled edges are exact).

void MakeParallelRectangles(Rng& r, FuzzCase& c, bool touching) {
  c.variant = touching ? "parallel_rectangles_touching" : "parallel_rectangles";
  const int k = r.Int(0, 2), s = r.Chance(1, 2) ? 1 : -1;
  c.x = GridPoint(r, -16, 16);
  c.n = kAxes[k] * double(s) * (r.Chance(1, 2) ? 1.0 : 2.0);
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  const double de = touching ? std::ldexp(1.0, r.Int(0, 2)) : Eighths(r, 8, 32);
  // A rectangle in the plane at signed distance d along n from x, bounds relative to x along the
  // axes a and b; counter-clockwise seen from +axis k (e_a x e_b = e_k), flipped to face x.
  const auto rect = [&](double d, double a0, double a1, double b0, double b1, bool face_x) {
    const auto P = [&](double u, double v) {
      Vec3 p;
      p[k] = c.x[k] + s * d;
      p[a] = c.x[a] + u;
      p[b] = c.x[b] + v;
      return p;
    };
    std::vector<Vec3> q{P(a0, b0), P(a1, b0), P(a1, b1), P(a0, b1)};
    // Facing x means the front normal is -s e_k.
    if (face_x == (s > 0)) std::reverse(q.begin(), q.end());
    return q;
  };
  const double ea0 = Sixteenths(r, -40, 8), eb0 = Sixteenths(r, -40, 8);
  const double ea1 = ea0 + Sixteenths(r, 4, 48), eb1 = eb0 + Sixteenths(r, 4, 48);
  FuzzFace e{rect(de, ea0, ea1, eb0, eb1, true), Vec3(r.Int(1, 4), r.Int(1, 4), r.Int(1, 4)),
             false};
  c.faces.push_back(e);
  c.emitter = 0;
  const int m = r.Int(1, 5);
  for (int i = 0; i < m; ++i) {
    const double d = touching ? de * std::ldexp(1.0, -r.Int(1, 2)) : Eighths(r, 1, int(de * 8) - 1);
    double a0, a1, b0, b1;
    if (touching && r.Chance(1, 2)) {
      // Shadow edges on the emitter's edges: the occluder's bounds are the emitter's scaled by
      // d / de (exact: both powers of two).
      const double q = d / de;
      a0 = ea0 * q + (r.Chance(1, 2) ? 0.0 : Sixteenths(r, -8, 8) * q);
      a1 = ea1 * q;
      b0 = eb0 * q;
      b1 = (r.Chance(1, 2) ? eb1 : eb0 + (eb1 - eb0) * 0.5) * q;
      if (a0 >= a1) a0 = ea0 * q;
    } else {
      a0 = Sixteenths(r, -48, 16), b0 = Sixteenths(r, -48, 16);
      a1 = a0 + Sixteenths(r, 2, 32), b1 = b0 + Sixteenths(r, 2, 32);
    }
    c.faces.push_back(FuzzFace{rect(d, a0, a1, b0, b1, r.Chance(1, 2)), Vec3(0.0), false});
    if (r.Chance(1, 3)) {  // a coplanar neighbour sharing an edge
      const double w = Sixteenths(r, 2, 16);
      c.faces.push_back(FuzzFace{rect(d, a1, a1 + w, b0, b1, r.Chance(1, 2)), Vec3(0.0), false});
    }
  }
  if (r.Chance(1, 3)) {  // beyond the emitter or below the horizon: cannot occlude it
    const double d = r.Chance(1, 2) ? de + Eighths(r, 1, 8) : -Eighths(r, 1, 8);
    c.faces.push_back(FuzzFace{rect(d, Sixteenths(r, -32, 0), Sixteenths(r, 1, 32),
                                    Sixteenths(r, -32, 0), Sixteenths(r, 1, 32), r.Chance(1, 2)),
                               Vec3(0.0), false});
  }
  c.parallel_rectangles = true;
}

// ---------------------------------------------------------------------------------------------
// coplanar

void MakeCoplanar(Rng& r, FuzzCase& c) {
  const int v = r.Int(0, 3);
  if (v == 3) return MakeParallelRectangles(r, c, false);
  const char* names[] = {"overlap", "shared_edges", "nested"};
  c.variant = names[v];
  const Frame f = RandomFrame(r);
  const int m = r.Int(2, 5);
  UvRect prev = RandomUvRect(r, -32, 32);
  for (int i = 0; i < m; ++i) {
    std::vector<Vec3> poly;
    if (v == 0) {
      poly = r.Chance(1, 2) ? RandomHull(r, f, Sixteenths(r, -16, 16), Sixteenths(r, -16, 16), 24)
                            : [&] {
                                const UvRect q = RandomUvRect(r, -32, 32);
                                return Rect(f, q.u0, q.u1, q.v0, q.v1);
                              }();
    } else if (v == 1) {
      // A strip of rectangles sharing edges (sometimes only part of an edge).
      UvRect q = prev;
      if (i > 0) {
        q.u0 = prev.u1;
        q.u1 = q.u0 + Sixteenths(r, 2, 24);
        if (r.Chance(1, 2)) {
          q.v0 = prev.v0 + Sixteenths(r, -8, 8);
          q.v1 = q.v0 + Sixteenths(r, 2, 24);
        }
      }
      poly = Rect(f, q.u0, q.u1, q.v0, q.v1);
      prev = q;
    } else {
      // Each inside the previous (touching its boundary sometimes).
      UvRect q = prev;
      if (i > 0) {
        const double w = prev.u1 - prev.u0, h = prev.v1 - prev.v0;
        q.u0 = prev.u0 + (r.Chance(1, 3) ? 0.0 : w * 0.25);
        q.u1 = prev.u1 - (r.Chance(1, 3) ? 0.0 : w * 0.25);
        q.v0 = prev.v0 + (r.Chance(1, 3) ? 0.0 : h * 0.25);
        q.v1 = prev.v1 - (r.Chance(1, 3) ? 0.0 : h * 0.25);
      }
      poly = Rect(f, q.u0, q.u1, q.v0, q.v1);
      prev = q;
    }
    c.faces.push_back(Face(poly, r));
  }
  c.x = ViewpointNear(r, f, r.Chance(1, 4));
  c.n = RandomNormal(r, f.N());
}

// ---------------------------------------------------------------------------------------------
// touching

void MakeTouching(Rng& r, FuzzCase& c) {
  const int v = r.Int(0, 5);
  const Frame f = RandomFrame(r);
  switch (v) {
    case 0: {  // two rows of rectangles with different splits: T-junctions
      c.variant = "t_junctions";
      const double v0 = Sixteenths(r, -24, 0), v1 = v0 + Sixteenths(r, 4, 16),
                   v2 = v1 + Sixteenths(r, 4, 16);
      for (int row = 0; row < 2; ++row) {
        double u = Sixteenths(r, -24, -8);
        const int cells = r.Int(1, 4);
        for (int i = 0; i < cells; ++i) {
          const double w = Sixteenths(r, 2, 12);
          c.faces.push_back(
              Face(row == 0 ? Rect(f, u, u + w, v0, v1) : Rect(f, u, u + w, v1, v2), r, false));
          u += w;
        }
      }
      if (r.Chance(1, 2)) {
        for (FuzzFace& q : c.faces) std::reverse(q.face.vertices.begin(), q.face.vertices.end());
      }
      c.x = ViewpointNear(r, f, r.Chance(1, 6));
      c.n = RandomNormal(r, f.N());
      return;
    }
    case 1: {  // roof: faces sharing an edge at an angle, and one sharing only a vertex
      c.variant = "roof";
      const Vec3 p = f.P(Sixteenths(r, -8, 0), Sixteenths(r, -8, 0)),
                 q = f.P(Sixteenths(r, 1, 16), Sixteenths(r, 1, 16));
      const Vec3 w1(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2)),
          w2(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
      if (glm::cross(q - p, w1) == Vec3(0.0) || glm::cross(q - p, w2) == Vec3(0.0)) {
        c.faces.push_back(Face(Rect(f, 0, 1, 0, 1), r));
      } else {
        if (r.Chance(1, 2)) {
          c.faces.push_back(Face({p, q, q + w1, p + w1}, r));
          c.faces.push_back(Face({q, p, p + w2, q + w2}, r));
        } else {
          c.faces.push_back(Face({p, q, p + w1}, r));
          c.faces.push_back(Face({q, p, q + w2}, r));
        }
        const Vec3 w3(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
        if (glm::cross(w3, w1 + w2) != Vec3(0.0))
          c.faces.push_back(Face({p, p - w3, p - w1 - w2}, r));
      }
      c.x = GridPoint(r, -24, 24);
      if (r.Chance(1, 3)) c.x += Vec3(r.Range(-1, 1), r.Range(-1, 1), r.Range(-1, 1));
      c.n = RandomNormal(r, f.N());
      return;
    }
    case 2: {  // a vertex of B on A's face, edge or vertex
      c.variant = "vertex_on_face";
      const UvRect a = RandomUvRect(r, -24, 24);
      c.faces.push_back(Face(Rect(f, a.u0, a.u1, a.v0, a.v1), r));
      const int where = r.Int(0, 2);
      const double u = where == 2 ? a.u0 : (a.u0 + a.u1) * 0.5;
      const double w = where == 0 ? (a.v0 + a.v1) * 0.5 : a.v0;
      const Vec3 apex = f.P(u, w);
      for (int i = r.Int(1, 2); i > 0; --i) {
        const Vec3 d1(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2)),
            d2(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
        if (glm::cross(d1, d2) == Vec3(0.0)) continue;
        c.faces.push_back(Face({apex, apex + d1, apex + d2}, r));
      }
      c.x = ViewpointNear(r, f, r.Chance(1, 8));
      c.n = RandomNormal(r, f.N());
      return;
    }
    case 3: {  // walls on, across and under the horizon; a patch in the horizon plane
      c.variant = "horizon";
      const int k = r.Int(0, 2), s = r.Chance(1, 2) ? 1 : -1;
      c.x = GridPoint(r, -8, 8);
      c.n = kAxes[k] * double(s);
      const int a = (k + 1) % 3;
      const int b = (k + 2) % 3;
      for (int i = r.Int(1, 4); i > 0; --i) {
        // A wall perpendicular to axis a (vertical w.r.t. n) at offset w, spanning [l0, l1]
        // along b and heights [h0, h1] along n: standing on the horizon, crossing it, or hanging
        // below it with its top edge on it.
        const double w = Eighths(r, 1, 16) * (r.Chance(1, 2) ? 1 : -1);
        const int kind = r.Int(0, 2);
        const double h0 =
            kind == 0 ? 0.0 : (kind == 1 ? -Sixteenths(r, 1, 16) : -Sixteenths(r, 4, 16));
        const double h1 = kind == 2 ? 0.0 : Sixteenths(r, 1, 24);
        const double l0 = Sixteenths(r, -24, 0), l1 = l0 + Sixteenths(r, 2, 32);
        const auto P = [&](double l, double h) {
          Vec3 p;
          p[a] = c.x[a] + w;
          p[b] = c.x[b] + l;
          p[k] = c.x[k] + s * h;
          return p;
        };
        c.faces.push_back(Face({P(l0, h0), P(l1, h0), P(l1, h1), P(l0, h1)}, r));
      }
      if (r.Chance(1, 2)) {  // lying in the horizon plane (edge-on) or tilted onto it
        const Frame hf = AxisFrame(c.x, k, 1);
        const UvRect q = RandomUvRect(r, -24, 24);
        if (r.Chance(1, 2)) {
          c.faces.push_back(Face(Rect(hf, q.u0, q.u1, q.v0, q.v1), r));
        } else {
          Vec3 top = hf.P(q.u0, q.v0);
          top[k] += s * Sixteenths(r, 4, 16);
          c.faces.push_back(Face({hf.P(q.u0, q.v1), hf.P(q.u1, q.v1), top}, r));
        }
      }
      return;
    }
    case 4: {  // B's edge and vertices on rays through A's: x + 2 (a - x)
      c.variant = "line_of_sight";
      c.x = GridPoint(r, -8, 8);
      const std::vector<Vec3> a = RandomHull(r, f, Sixteenths(r, -8, 8), Sixteenths(r, -8, 8), 16);
      c.faces.push_back(Face(a, r));
      const double t = r.Chance(1, 2) ? 2.0 : 0.5;
      const Vec3 b0 = c.x + t * (a[0] - c.x), b1 = c.x + t * (a[1] - c.x);
      const Vec3 d(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
      if (glm::cross(b1 - b0, d) != Vec3(0.0)) {
        c.faces.push_back(Face({b0, b1, b1 + d, b0 + d}, r));
      }
      if (a.size() > 2 && r.Chance(1, 2)) {
        const Vec3 b2 = c.x + 4.0 * (a[2] - c.x);
        const Vec3 e(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2)),
            g(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
        if (glm::cross(e, g) != Vec3(0.0)) c.faces.push_back(Face({b2, b2 + e, b2 + g}, r));
      }
      c.n = RandomNormal(r, c.x - a[0]);
      return;
    }
    default:
      return MakeParallelRectangles(r, c, true);
  }
}

// ---------------------------------------------------------------------------------------------
// interpenetrating

void MakeInterpenetrating(Rng& r, FuzzCase& c) {
  const int v = r.Int(0, 3);
  switch (v) {
    case 0: {  // an edge of B pierces A
      c.variant = "pierce";
      const Frame f = RandomFrame(r);
      const std::vector<Vec3> a = RandomHull(r, f, 0, 0, 24);
      c.faces.push_back(Face(a, r));
      // q: the midpoint of vertex 0 and the midpoint of vertex 1 and 2 (inside or on the hull).
      const Vec3 m = 0.5 * (a[1] + a[2]);
      const Vec3 q = 0.5 * (a[0] + m);
      const Vec3 w(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2)),
          t(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
      if (glm::cross(w, t) != Vec3(0.0) && glm::dot(w, f.N()) != 0.0) {
        c.faces.push_back(Face({q - w, q + w, q + w + t, q - w + t}, r));
      }
      c.x = ViewpointNear(r, f, r.Chance(1, 8));
      c.n = RandomNormal(r, f.N());
      return;
    }
    case 1: {  // two polygons crossing along a segment
      c.variant = "cross";
      const Frame f1 = RandomFrame(r);
      const UvRect a = RandomUvRect(r, -24, 24);
      c.faces.push_back(Face(Rect(f1, a.u0, a.u1, a.v0, a.v1), r));
      const Vec3 w(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
      if (glm::dot(w, f1.N()) != 0.0) {
        const Frame f2{f1.P(0, (a.v0 + a.v1) * 0.5), f1.e1, w};
        const double u0 = Sixteenths(r, -32, 8), u1 = u0 + Sixteenths(r, 2, 32);
        c.faces.push_back(Face(Rect(f2, u0, u1, -Sixteenths(r, 1, 16), Sixteenths(r, 1, 16)), r));
      }
      c.x = ViewpointNear(r, f1, r.Chance(1, 8));
      c.n = RandomNormal(r, f1.N());
      return;
    }
    case 2: {  // boxes and parallelepipeds through each other
      c.variant = "boxes";
      for (int i = r.Int(2, 3); i > 0; --i) {
        const Vec3 lo = GridPoint(r, -12, 4);
        if (r.Chance(2, 3)) {
          const Vec3 hi = lo + Vec3(Eighths(r, 1, 12), Eighths(r, 1, 12), Eighths(r, 1, 12));
          AddFaces(c, r, Box(lo, hi, true));
        } else {
          const Vec3 e1(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2)),
              e2(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2)),
              e3(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
          if (glm::dot(glm::cross(e1, e2), e3) != 0.0)
            AddFaces(c, r, Parallelepiped(lo, e1, e2, e3));
        }
      }
      for (FuzzFace& q : c.faces) q.radiosity = RandomRadiosity(r);
      c.x = GridPoint(r, -16, 16);
      if (r.Chance(1, 3)) c.x += Vec3(r.Range(-1, 1), r.Range(-1, 1), r.Range(-1, 1));
      c.n = RandomNormal(r, Vec3(0, 0, 1));
      return;
    }
    default: {  // pinwheel: plank k over plank k + 1 (mod 4); steeper slopes make them cross
      c.variant = "cyclic";
      const double slope = r.Chance(1, 2) ? 0.125 : 0.5;
      const double z0 = Eighths(r, 4, 12);
      const double lo = Sixteenths(r, 12, 20), hi = lo + Sixteenths(r, 4, 12),
                   len = hi + Sixteenths(r, 4, 16);
      // Plank k lies along axis (k even: x, k odd: y); its height rises along it.
      for (int k = 0; k < 4; ++k) {
        const double sg = k < 2 ? 1.0 : -1.0;
        std::vector<Vec3> p;
        if (k % 2 == 0) {
          const double y0 = k == 0 ? -hi : lo, y1 = k == 0 ? -lo : hi;
          for (const auto& [xx, yy] : {std::pair{-len, y0}, {len, y0}, {len, y1}, {-len, y1}}) {
            p.emplace_back(xx, yy, z0 + sg * slope * xx);
          }
        } else {
          const double x0 = k == 1 ? lo : -hi, x1 = k == 1 ? hi : -lo;
          for (const auto& [xx, yy] : {std::pair{x0, -len}, {x1, -len}, {x1, len}, {x0, len}}) {
            p.emplace_back(xx, yy, z0 + sg * slope * yy);
          }
        }
        c.faces.push_back(Face(p, r));
      }
      c.x = Vec3(Sixteenths(r, -8, 8), Sixteenths(r, -8, 8),
                 r.Chance(3, 4) ? z0 + Eighths(r, 8, 32) : z0 - Eighths(r, 8, 32));
      c.n = RandomNormal(r, Vec3(0, 0, c.x.z > z0 ? -1 : 1));
      return;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// scene: a closed room with furniture.

void SubdividedWall(FuzzCase& c, Rng& r, const std::vector<Vec3>& q) {
  // q: a rectangle p0 p1 p2 p3 (counter-clockwise from inside); split into a x b cells on the
  // 2^-4 grid of its edge parameters, one cell sometimes split again (a T-junction).
  const int a = r.Int(1, 3), b = r.Int(1, 3);
  const Vec3 du = q[1] - q[0], dv = q[3] - q[0];
  std::vector<double> us{0.0}, vs{0.0};
  for (int i = 1; i < a; ++i) us.push_back(double(i) / a);
  for (int i = 1; i < b; ++i) vs.push_back(double(i) / b);
  us.push_back(1.0);
  vs.push_back(1.0);
  // Round the cuts to 2^-4 of the edge so points stay exact (du, dv are grid vectors).
  for (double& u : us) u = std::round(u * 16) / 16;
  for (double& v : vs) v = std::round(v * 16) / 16;
  const int tj = r.Chance(1, 2) ? r.Int(0, a * b - 1) : -1;
  int cell = 0;
  for (std::size_t i = 0; i + 1 < us.size(); ++i) {
    for (std::size_t j = 0; j + 1 < vs.size(); ++j, ++cell) {
      const auto P = [&](double u, double v) { return q[0] + u * du + v * dv; };
      const double u0 = us[i], u1 = us[i + 1], v0 = vs[j], v1 = vs[j + 1];
      if (cell == tj && u1 - u0 >= 0.125) {
        const double um = std::round((u0 + u1) * 8) / 16;
        c.faces.push_back(FuzzFace{{P(u0, v0), P(um, v0), P(um, v1), P(u0, v1)}, Vec3(0.0), true});
        c.faces.push_back(FuzzFace{{P(um, v0), P(u1, v0), P(u1, v1), P(um, v1)}, Vec3(0.0), true});
      } else {
        c.faces.push_back(FuzzFace{{P(u0, v0), P(u1, v0), P(u1, v1), P(u0, v1)}, Vec3(0.0), true});
      }
    }
  }
}

void MakeScene(Rng& r, FuzzCase& c) {
  c.variant = "room";
  const Vec3 room(Eighths(r, 16, 48), Eighths(r, 16, 48), Eighths(r, 16, 40));
  for (const auto& w : Box(Vec3(0.0), room, false)) SubdividedWall(c, r, w);
  // A light: one ceiling cell emits.
  for (FuzzFace& f : c.faces) {
    bool ceiling = true;
    for (const Vec3& p : f.face.vertices) ceiling &= p.z == room.z;
    if (ceiling) {
      f.radiosity = Vec3(r.Int(1, 8), r.Int(1, 8), r.Int(1, 8));
      break;
    }
  }
  const auto inside = [&](int margin) {
    return Vec3(Eighths(r, margin, int(room.x * 8) - margin),
                Eighths(r, margin, int(room.y * 8) - margin),
                Eighths(r, margin, int(room.z * 8) - margin));
  };
  std::vector<std::pair<Vec3, Vec3>> tops;  // top faces of furniture, for viewpoints on them
  for (int i = r.Int(0, 4); i > 0; --i) {
    switch (r.Int(0, 4)) {
      case 0: {  // a box standing on the floor, or anywhere (through a wall sometimes)
        Vec3 lo = inside(1);
        if (r.Chance(1, 2)) lo.z = 0.0;
        const Vec3 hi = lo + Vec3(Eighths(r, 2, 16), Eighths(r, 2, 16), Eighths(r, 2, 16));
        AddFaces(c, r, Box(lo, hi, true));
        tops.emplace_back(lo, hi);
        break;
      }
      case 1: {  // a table: a slab on four legs touching it
        const Vec3 lo = inside(2);
        const double w = Eighths(r, 4, 12), d = Eighths(r, 4, 12),
                     h = std::min(Eighths(r, 4, 12), room.z - 0.25);
        const double t = 0.125, l = 0.125;
        AddFaces(c, r, Box(Vec3(lo.x, lo.y, h - t), Vec3(lo.x + w, lo.y + d, h), true));
        for (int k = 0; k < 4; ++k) {
          const double x0 = k % 2 ? lo.x + w - l : lo.x, y0 = k / 2 ? lo.y + d - l : lo.y;
          AddFaces(c, r, Box(Vec3(x0, y0, 0.0), Vec3(x0 + l, y0 + l, h - t), true));
        }
        tops.emplace_back(Vec3(lo.x, lo.y, h - t), Vec3(lo.x + w, lo.y + d, h));
        break;
      }
      case 2: {  // a plate: one polygon, no thickness
        const Frame f = RandomFrame(r);
        const Frame g{inside(2), f.e1, f.e2};
        c.faces.push_back(Face(RandomHull(r, g, 0, 0, 12), r));
        break;
      }
      case 3: {  // a rug: coplanar with the floor, facing up
        const Vec3 lo = inside(1);
        const double w = Eighths(r, 2, 16), d = Eighths(r, 2, 16);
        c.faces.push_back(FuzzFace{{Vec3(lo.x, lo.y, 0), Vec3(lo.x + w, lo.y, 0),
                                    Vec3(lo.x + w, lo.y + d, 0), Vec3(lo.x, lo.y + d, 0)},
                                   RandomRadiosity(r),
                                   false});
        break;
      }
      default: {  // a parallelepiped through a wall or another piece
        const Vec3 e1(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2)),
            e2(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2)),
            e3(r.Int(-2, 2), r.Int(-2, 2), r.Int(-2, 2));
        if (glm::dot(glm::cross(e1, e2), e3) != 0.0)
          AddFaces(c, r, Parallelepiped(inside(0), e1, e2, e3));
        break;
      }
    }
  }
  // The viewpoint: strictly inside the room.
  const int where = r.Int(0, 5);
  if (where == 0) {  // 1e-6 from a wall, normal nearly parallel to it
    c.x = inside(1);
    const int k = r.Int(0, 2);
    const bool low = r.Chance(1, 2);
    c.x[k] = low ? 1e-6 : room[k] - 1e-6;
    Vec3 n(0.0);
    n[(k + 1) % 3] = 1.0;
    n[k] = (low ? 1.0 : -1.0) * (r.Chance(1, 2) ? 1e-6 : -1e-6);
    c.n = n;
    c.variant = "room_near_wall";
  } else if (where == 1 && !tops.empty()) {  // on a piece of furniture's top
    const auto& [lo, hi] = tops[r.Next() % tops.size()];
    c.x = Vec3(std::clamp(0.5 * (lo.x + hi.x), 0.125, room.x - 0.125),
               std::clamp(0.5 * (lo.y + hi.y), 0.125, room.y - 0.125), hi.z);
    if (!(c.x.z > 0.0 && c.x.z < room.z)) c.x.z = 0.5 * room.z;
    c.n = RandomNormal(r, Vec3(0, 0, 1));
    c.variant = "room_on_furniture";
  } else {
    c.x = inside(1);
    if (r.Chance(1, 2)) {
      c.x += Vec3(r.Range(-0.1, 0.1), r.Range(-0.1, 0.1), r.Range(-0.1, 0.1));
    }
    c.n = RandomNormal(r, Vec3(0, 0, 1));
  }
  c.closed = true;
}

// ---------------------------------------------------------------------------------------------
// near: a case of another class, moved by ulps or scaled.

double Ulps(double v, int k) {
  for (; k > 0; --k) v = std::nextafter(v, std::numeric_limits<double>::infinity());
  for (; k < 0; ++k) v = std::nextafter(v, -std::numeric_limits<double>::infinity());
  return v;
}

// Coordinates moved by up to 3 ulps with probability 1/2, zeros included: one ulp of 0 is the
// smallest subnormal, so faces on a common plane through the origin come apart by subnormal
// amounts (robust::ImplicitDirection and the references place such crossings exactly).
Vec3 Perturb(Rng& r, Vec3 p) {
  for (int k = 0; k < 3; ++k) {
    if (r.Chance(1, 2)) p[k] = Ulps(p[k], r.Int(-3, 3));
  }
  return p;
}

void MakeNear(Rng& r, FuzzCase& c) {
  const int base = r.Int(0, 6);
  if (base <= 1) {
    MakeCoplanar(r, c);
  } else if (base <= 3) {
    MakeTouching(r, c);
  } else if (base <= 5) {
    MakeInterpenetrating(r, c);
  } else {
    MakeScene(r, c);
  }
  const int t = r.Int(0, 4);
  const auto all = [&](auto&& fn) {
    for (FuzzFace& f : c.faces) {
      for (Vec3& p : f.face.vertices) p = fn(p);
    }
  };
  if (t == 0 || t == 4) {  // ulps (after an exact scaling for t == 4)
    if (t == 4) {
      const double s = std::ldexp(1.0, r.Int(-660, 660));
      all([&](const Vec3& p) { return p * s; });
      c.x *= s;
    }
    all([&](const Vec3& p) { return Perturb(r, p); });
    c.x = Perturb(r, c.x);
    c.n = Perturb(r, c.n);
    c.closed = false;
    c.parallel_rectangles = false;
    c.variant += t == 4 ? "+scale+ulps" : "+ulps";
  } else if (t == 1) {  // exact scaling by 2^k about the origin: every relation is kept
    const int e = r.Int(-660, 660);
    const double s = std::ldexp(1.0, e);
    all([&](const Vec3& p) { return p * s; });
    c.x *= s;
    c.variant += "+scale";
  } else if (t == 2) {  // tiny polygons far away: each face shrunk about its first vertex
    const double shrink = std::ldexp(1.0, -r.Int(10, 300));
    const double far = std::ldexp(1.0, r.Int(10, 300));
    for (FuzzFace& f : c.faces) {
      const Vec3 a = c.x + far * (f.face.vertices[0] - c.x);
      const Vec3 o = f.face.vertices[0];
      for (Vec3& p : f.face.vertices) p = a + shrink * (p - o);
    }
    c.closed = false;
    c.parallel_rectangles = false;
    c.variant += "+tiny_far";
  } else {  // huge polygons close by: each face blown up about its vertex nearest to x
    const double grow = std::ldexp(1.0, r.Int(10, 600));
    for (FuzzFace& f : c.faces) {
      Vec3 o = f.face.vertices[0];
      for (const Vec3& p : f.face.vertices) {
        if (glm::dot(p - c.x, p - c.x) < glm::dot(o - c.x, o - c.x)) o = p;
      }
      for (Vec3& p : f.face.vertices) p = o + grow * (p - o);
    }
    c.closed = false;
    c.parallel_rectangles = false;
    c.variant += "+huge_close";
  }
}

template <class Fn>
FuzzCase Make(const char* cls, std::uint64_t tag, std::uint64_t seed, std::uint64_t index, Fn fn) {
  Rng r(seed, index, tag);
  FuzzCase c;
  c.cls = cls;
  c.seed = seed;
  c.index = index;
  fn(r, c);
  // Faces with fewer than three vertices never come out of the generators; drop any a
  // degenerate draw produced (e.g. collinear integer vectors) to keep the case valid.
  std::erase_if(c.faces, [](const FuzzFace& f) { return f.face.vertices.size() < 3; });
  return c;
}

}  // namespace

FuzzCase GenerateCoplanar(std::uint64_t seed, std::uint64_t index) {
  return Make("coplanar", kTagCoplanar, seed, index, MakeCoplanar);
}
FuzzCase GenerateTouching(std::uint64_t seed, std::uint64_t index) {
  return Make("touching", kTagTouching, seed, index, MakeTouching);
}
FuzzCase GenerateInterpenetrating(std::uint64_t seed, std::uint64_t index) {
  return Make("interpenetrating", kTagInterpenetrating, seed, index, MakeInterpenetrating);
}
FuzzCase GenerateNear(std::uint64_t seed, std::uint64_t index) {
  return Make("near", kTagNear, seed, index, MakeNear);
}
FuzzCase GenerateScene(std::uint64_t seed, std::uint64_t index) {
  return Make("scene", kTagScene, seed, index, MakeScene);
}
FuzzCase GenerateBounds(std::uint64_t seed, std::uint64_t index) {
  return Make("bounds", kTagScene ^ 0x626f756e6473ULL, seed, index, MakeScene);
}

}  // namespace nusselt::verify
