// hemisphere/src/region.cc — building regions (loops from points, convex polygons, the
// hemisphere) and measuring them (boolean.h).
#include <cmath>

#include "angular_tests.h"
#include "nusselt/hemisphere/boolean.h"

namespace nusselt::hemisphere {

using internal::Axis;

std::vector<Vec3> Loop::Directions(const Vec3& x) const {
  std::vector<Vec3> out;
  out.reserve(vertices.size());
  for (const SphericalVertex& v : vertices) out.push_back(v.Direction(x));
  return out;
}

std::size_t Region::vertex_count() const {
  std::size_t n = 0;
  for (const Loop& l : loops) n += l.size();
  return n;
}

Loop LoopFromPoints(std::span<const Vec3> p) {
  Loop l;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    l.vertices.push_back(SphericalVertex::Explicit(p[i]));
    l.edges.push_back(GreatCircle::Edge(p[i], p[(i + 1) % n]));
  }
  return l;
}

Region RegionFromConvex(const ConvexPolygon& p) {
  Region r;
  if (p.empty()) return r;
  r.loops.push_back(Loop{p.vertices, p.edges});
  return r;
}

Region RegionFromPoints(std::span<const Vec3> p) {
  Region r;
  if (!p.empty()) r.loops.push_back(LoopFromPoints(p));
  return r;
}

Region HemisphereRegion(const Vec3& n) {
  if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) {
    throw Error(ErrorCode::kDegenerateInput, "HemisphereRegion: the normal is zero");
  }
  if (!robust::IsFinite(n)) {
    throw Error(ErrorCode::kNonFiniteInput, "HemisphereRegion: non-finite normal");
  }
  // k3: the largest coordinate of n (non-zero); P1 = n x e_k1, P2 = n x e_k2 with (k1, k2, k3)
  // cyclic are on the horizon and independent. (P1 x P2) . n = |n|^2 n_k3, so P2 lies less than
  // pi ahead of P1 along Plane(n) exactly when n_k3 > 0.
  int k3 = 0;
  if (std::fabs(n[1]) > std::fabs(n[k3])) k3 = 1;
  if (std::fabs(n[2]) > std::fabs(n[k3])) k3 = 2;
  const int k1 = (k3 + 1) % 3, k2 = (k3 + 2) % 3;
  const GreatCircle h = GreatCircle::Plane(n);
  const Sign s = n[k3] > 0 ? Sign::Positive : Sign::Negative;
  Loop l;
  l.vertices = {SphericalVertex::Implicit(h, Axis(k1), Sign::Positive),
                SphericalVertex::Implicit(h, Axis(k2), s),
                SphericalVertex::Implicit(h, Axis(k1), Sign::Negative),
                SphericalVertex::Implicit(h, Axis(k2), -s)};
  l.edges.assign(4, h);
  Region r;
  r.loops.push_back(std::move(l));
  return r;
}

double SolidAngle(const Vec3& x, const Region& r, const Vec3& n) {
  double sum = 0.0;
  for (const Loop& l : r.loops) {
    sum += SolidAngle(std::span<const Vec3>(MeasureDirections(x, l.vertices, l.edges)), n);
  }
  return sum;
}

PolygonMeasure Measure(const Vec3& x, const Region& r, const Vec3& n) {
  PolygonMeasure sum;
  for (const Loop& l : r.loops) {
    const PolygonMeasure m =
        Measure(std::span<const Vec3>(MeasureDirections(x, l.vertices, l.edges)), n);
    sum.form_factor += m.form_factor;
    sum.solid_angle += m.solid_angle;
  }
  return sum;
}

}  // namespace nusselt::hemisphere
