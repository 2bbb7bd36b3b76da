// hemisphere/src/region_validity.cc — IsValid (boolean.h): every condition of a valid region
// checked exactly, O(n^2) predicate calls.
#include <algorithm>
#include <string>
#include <vector>

#include "angular_tests.h"
#include "nusselt/hemisphere/boolean.h"

namespace nusselt::hemisphere {

using internal::AngularTests;
using internal::PointOnArc;
using internal::PointOnCircle;
using internal::Ray;
using robust::ToInt;

bool IsValid(const Vec3& x, const Region& r, std::string* why, const Vec3* n) {
  const AngularTests g(x);
  const auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  struct E {
    const SphericalVertex* from;
    const SphericalVertex* to;
    const GreatCircle* c;
    int prev;  // the edge arriving at `from`
  };
  std::vector<E> edges;
  for (std::size_t li = 0; li < r.loops.size(); ++li) {
    const Loop& l = r.loops[li];
    const std::size_t m = l.size();
    if (m < 3) return fail("loop " + std::to_string(li) + " has fewer than 3 vertices");
    if (l.edges.size() != m) return fail("loop " + std::to_string(li) + ": edge count");
    const int base = static_cast<int>(edges.size());
    for (std::size_t i = 0; i < m; ++i) {
      edges.push_back(E{&l.vertices[i], &l.vertices[(i + 1) % m], &l.edges[i],
                        base + static_cast<int>((i + m - 1) % m)});
    }
  }
  const std::size_t ne = edges.size();
  std::vector<PointOnCircle> starts(ne);
  for (std::size_t i = 0; i < ne; ++i) {
    const E& e = edges[i];
    const std::string name = "edge " + std::to_string(i);
    // A degenerate circle (zero normal) is caught by Make (no transverse circle) or by tau = 0.
    if (g.Side(*e.from, *e.c) != Sign::Zero || g.Side(*e.to, *e.c) != Sign::Zero) {
      return fail(name + ": an endpoint is not on its circle");
    }
    try {
      starts[i] = g.PlaceOnCircle(*e.from, *e.c, -1);
    } catch (const Error&) {
      return fail(name + ": degenerate circle");
    }
    if (starts[i].tau == Sign::Zero || g.Ahead(starts[i], *e.to) <= 0) {
      return fail(name + ": end not strictly less than pi ahead of start");
    }
    if (n && g.Side(*e.from, GreatCircle::Plane(*n)) == Sign::Negative) {
      return fail(name + ": start below the horizon");
    }
  }
  // Vertices on edge interiors, and coincident vertices.
  std::vector<std::vector<int>> same(ne);  // vertices (by edge index of the edge they start)
  for (std::size_t i = 0; i < ne; ++i) {
    for (std::size_t j = 0; j < ne; ++j) {
      const SphericalVertex& w = *edges[j].from;
      if (g.Side(w, *edges[i].c) != Sign::Zero) continue;
      const PointOnArc pos =
          g.Position(starts[i], g.PlaceOnCircle(w, *edges[i].c, -1), *edges[i].to);
      if (pos == PointOnArc::kInterior) {
        return fail("vertex of edge " + std::to_string(j) + " inside edge " + std::to_string(i));
      }
      if (pos == PointOnArc::kAtStart) same[i].push_back(static_cast<int>(j));
    }
  }
  // Crossings and coincident edges.
  for (std::size_t i = 0; i < ne; ++i) {
    for (std::size_t j = i + 1; j < ne; ++j) {
      const E& e = edges[i];
      const E& f = edges[j];
      const int f0 = ToInt(g.Side(*f.from, *e.c)), f1 = ToInt(g.Side(*f.to, *e.c));
      const int e0 = ToInt(g.Side(*e.from, *f.c)), e1 = ToInt(g.Side(*e.to, *f.c));
      if (f0 * f1 < 0 && e0 * e1 < 0 && (e0 > 0 ? 1 : -1) == -(f0 > 0 ? 1 : -1)) {
        return fail("edges " + std::to_string(i) + " and " + std::to_string(j) + " cross");
      }
      if (f0 == 0 && f1 == 0) {
        const PointOnArc p0 = g.Position(starts[i], g.PlaceOnCircle(*f.from, *e.c, -1), *e.to);
        const PointOnArc p1 = g.Position(starts[i], g.PlaceOnCircle(*f.to, *e.c, -1), *e.to);
        if ((p0 == PointOnArc::kAtStart && p1 == PointOnArc::kAtEnd) ||
            (p0 == PointOnArc::kAtEnd && p1 == PointOnArc::kAtStart)) {
          return fail("edges " + std::to_string(i) + " and " + std::to_string(j) + " coincide");
        }
      }
    }
  }
  // Around every point, leaving and arriving edges alternate.
  std::vector<Ray> rays;
  std::vector<int> quadrant;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < ne; ++i) {
    rays.clear();
    for (int j : same[i]) {
      rays.push_back(Ray{*edges[j].c, true});
      rays.push_back(Ray{Reversed(*edges[edges[j].prev].c), false});
    }
    const SphericalVertex& d = *edges[i].from;
    quadrant.resize(rays.size());
    order.resize(rays.size());
    for (std::size_t k = 0; k < rays.size(); ++k) {
      quadrant[k] = g.Quadrant(d, rays[0].c, rays[k].c);
      order[k] = k;
    }
    const auto less = [&](std::size_t p, std::size_t q) {
      return g.AngleLess(d, quadrant[p], rays[p].c, quadrant[q], rays[q].c);
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t p = order[k], q = order[(k + 1) % order.size()];
      if (rays[p].leaving == rays[q].leaving) {
        return fail("edges at the start of edge " + std::to_string(i) + " do not alternate");
      }
      if (k + 1 < order.size() && !less(p, q)) {
        return fail("two edges at the start of edge " + std::to_string(i) +
                    " leave in the same direction");
      }
    }
  }
  return true;
}

}  // namespace nusselt::hemisphere
