// verify/src/clip_cases.h — seeded generators of polygon pairs for the boolean operations of
// hemisphere/boolean.h, in the classes of issue #3.
//
// Shared by `nusselt-verify clip` (cross-check against CGAL Nef_polyhedron_S2) and
// `nusselt-bench` (clip_intersection/...). No CGAL and no hemisphere/ here (target
// nusselt_verify_cases): a pair is plain scene points.
//
// Every polygon is a simple polygon of explicit scene points, counter-clockwise seen from
// outside the sphere around x (interior on the positive side of its edge circles, boolean.h),
// together with a decomposition into convex pieces of the same points (the polygon itself, or
// for a star polygon the fan of triangles from its kernel point). Independent references build
// the polygon from its pieces as intersections of half-spheres, so they do not rely on our loop
// semantics. Exact validity (convexity, positive fan triangles) is checked with robust::Orient
// when a polygon is generated; a failed draw is redrawn from the next sub-stream, so a pair is a
// deterministic function of (class, seed, index) alone.
//
// Classes:
//   convex           random convex k-gons (k in [3, 10]), vertices at random depths;
//   nonconvex        random star polygons (k in [4, 12]);
//   shared_edge      an edge of A used by B in the opposite (adjacent polygons) or the same
//                    direction, sometimes through other points on the same rays;
//   shared_vertex    B translated so that one of its vertices is one of A's (or on its ray);
//   collinear        B has an edge on the great circle of one of A's edges, overlapping it
//                    partially, inside it, or beyond it;
//   containment      one polygon strictly inside the other (holes in the difference), or far
//                    apart;
//   horizon          walls standing on or crossing x's tangent plane (vertices and edges exactly
//                    on the horizon), both first clipped to the hemisphere above x;
//   near_degenerate  a degenerate pair of the classes above with B's coordinates moved by a few
//                    ulps.
// Degenerate classes use small dyadic coordinates, so every coincidence is exact. The random
// classes draw generic positions on a fine grid (2^-20), which keeps Nef_S2's exact numbers short.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nusselt/robust/predicates.h"

namespace nusselt::verify {

using robust::Vec3;

enum class ClipClass {
  kConvex,
  kNonConvex,
  kSharedEdge,
  kSharedVertex,
  kCollinear,
  kContainment,
  kHorizon,
  kNearDegenerate
};
inline constexpr ClipClass kAllClipClasses[] = {ClipClass::kConvex,     ClipClass::kNonConvex,
                                                ClipClass::kSharedEdge, ClipClass::kSharedVertex,
                                                ClipClass::kCollinear,  ClipClass::kContainment,
                                                ClipClass::kHorizon,    ClipClass::kNearDegenerate};

const char* ClipClassName(ClipClass c);
std::optional<ClipClass> ParseClipClass(std::string_view name);

struct ClipPolygon {
  std::vector<Vec3> boundary;             // counter-clockwise from outside
  std::vector<std::vector<Vec3>> pieces;  // convex, counter-clockwise, union = the polygon
  bool clip_to_horizon = false;           // used clipped to the hemisphere above x
};

struct ClipPair {
  Vec3 x;  // projection centre
  Vec3 n;  // normal at x (the hemisphere all regions lie in)
  ClipPolygon a, b;
};

ClipPair GenerateClipPair(ClipClass c, std::uint64_t seed, std::uint64_t index);

// Two random convex k-gons (k >= 3) that overlap, for benchmarks.
ClipPair GenerateConvexPair(int k, std::uint64_t seed, std::uint64_t index);

// Exact textual form (hex floats), for reproducer files.
std::string Describe(const ClipPair& p);

// The convex spherical polygon of the points b seen from x, made counter-clockwise (either
// orientation accepted); nullopt unless it is strictly convex seen from x (decided with
// robust::Orient). Its only piece is itself.
std::optional<ClipPolygon> ConvexClipPolygon(const Vec3& x, std::vector<Vec3> b);

}  // namespace nusselt::verify
