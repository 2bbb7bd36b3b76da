// nusselt/localpass/raycast.h — primary visibility: the first face a ray meets, through a
// bounding volume hierarchy over the scene's faces.
//
// ## Why our own BVH
//
// The renderer casts one ray per pixel sample (160 x 120 x spp rays for the must-show frames);
// the hemisphere projection behind each hit costs thousands of times more, so the ray caster has
// to be correct and deterministic far more than fast. Embree (Debian's libembree) is the fastest
// choice but intersects in single precision with its own rounding, so a hit point could lie a
// float ulp off the face (the exact gather then sees its own face edge-on from the wrong side),
// and it would be a new dependency of the core for a negligible share of the time. CGAL's AABB
// tree is exact with its exact kernel but CGAL is a verification-only dependency of this project
// (docs/ARCHITECTURE.md: the core never needs it). A few hundred lines give a double-precision
// BVH (binned SAH build, 12 bins per axis, at most 4 triangles per leaf) whose every answer is
// reproducible and equal to a brute-force loop over all triangles (raycast_test.cc checks it on
// random rays and scenes).
//
// ## Triangles and watertightness
//
// Every face is cut into triangles by hemisphere::TriangulateFace (ear clipping; a convex face
// becomes a fan), whose corners are the face's own input vertices, so faces that share vertices
// share triangle edges bit for bit. The ray–triangle test is the watertight test of Woop, Benthin
// and Wald (JCGT 2013): vertices are translated to the ray origin, permuted so the ray's largest
// direction component is z, and sheared so the ray is the +z axis; the three edge functions are
// 2D cross products of the same transformed vertices in every triangle that uses them. A ray
// through a shared edge gets exactly opposite edge values in the two triangles (the same two
// rounded products subtracted in the other order, and IEEE subtraction is antisymmetric), and a
// zero edge value counts as inside for both, so a ray cannot slip between them. A ray through an
// edge or a vertex therefore hits at least one of the triangles there (possibly several: then the
// lower t wins, ties go to the lower face index, then to the lower triangle, so the answer does
// not depend on the BVH's layout; coplanar faces are the exception, below). Node boxes are widened
// by 2^-30 of the scene's extent so that a triangle the rounded test accepts is never hidden by a
// box the rounded slab test rejects.
//
// ## Coplanar faces
//
// Faces that overlap in one plane (the living room's rug, face 0, on its floor planks) have no
// front-to-back order of their own; the project's rule (scene/exact_scene.h, "Coplanar faces") is
// that the LOWER face index is in front, and the exact passes follow it. The ray caster does too,
// where "lower t wins" alone would not: the ray meets both triangles at the same point, but its t
// is rounded differently in each (different vertices, different edge functions), so the winner
// would change from pixel to pixel. The rule, as a function of the set of triangles the rounded
// test accepts:
//   1. the nearest hit N is the lowest (t, face, triangle), as above;
//   2. among the hits with t < t_N + 2^-20 |t_N| whose triangle lies EXACTLY in N's plane
//      (robust::Orient of each triangle's vertices against the other's three is Zero; exact
//      coplanarity, never a tolerance on planes), together with N, the lowest face wins, then
//      its lowest t, then its lowest triangle; that triangle gives Hit::t, x, normal and front
//      (its own orientation: coplanar faces may face opposite ways).
// Faces that are nearly but not exactly coplanar (a picture 1 mm off its wall) keep "lower t
// wins": they have a real order, which the exact passes see as well. The slack 2^-20 only bounds
// how far the coplanar triangle's rounded t may lie beyond t_N; the relative rounding of t for
// one point in two triangles is a few ulps divided by the sine of the ray's angle with the plane
// (the edge functions' absolute errors over a determinant that shrinks with that sine), so only a
// ray within about 2^-30 rad of grazing the plane can lose the rule, and then it gets a face of
// that plane by the lower t. The BVH prunes a node only when the ray enters it beyond
// t_N + 2^-20 |t_N| (not beyond t_N), so it sees every such hit and agrees with the brute-force
// loop for every ray. A ray through an edge shared by two different planes (floor and wall) hits
// both and step 1 picks one: both are right there. Regression inputs: raycast_test.cc,
// LowerOfCoplanarOverlappingFacesWins (a square inside a larger one in a tilted plane) and
// LivingRoomRugCoversTheFloor (every camera ray at the rug reports face 0).
//
// ## The hit
//
// Hit::t is the ray parameter (origin + t * direction; the direction need not be unit length).
// Hit::x is interpolated from the triangle's vertices with the hit's barycentrics (not
// origin + t * direction): its error is a few ulps of the vertex coordinates, not of the ray's
// length. Hit::normal is the unit geometric normal of the hit triangle's front side (the face's
// counter-clockwise normal, scene.h), and Hit::front says whether the ray came from that side
// (direction . normal < 0). A ray parallel to a triangle's plane never hits it.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "nusselt/scene/scene.h"

namespace nusselt::localpass {

using robust::Vec3;

struct Hit {
  int face = -1;      // index of the face hit in the span given to the Raycaster
  double t = 0.0;     // ray parameter of the hit, > tmin
  Vec3 x{0.0};        // the hit point (see the file comment)
  Vec3 normal{0.0};   // unit geometric normal of the face's front side
  bool front = true;  // the ray arrived from the front side (direction . normal < 0)
};

// Statistics of a build, for reports.
struct RaycastStats {
  std::size_t triangles = 0;
  std::size_t nodes = 0;
  std::size_t leaves = 0;
  int depth = 0;
};

struct RayFrame;  // a ray prepared for the watertight test (raycast.cc)

class Raycaster {
 public:
  // Triangulates the faces (zero-area faces have no triangles and are never hit) and builds the
  // BVH. Throws nusselt::Error kNonFiniteInput for a non-finite vertex, naming the face.
  explicit Raycaster(std::span<const scene::Face> faces);

  // The first hit along origin + t * direction with tmin < t < tmax, or nothing. Thread-safe.
  // Throws nusselt::Error kNonFiniteInput for a non-finite origin or direction,
  // kDegenerateInput for a zero direction.
  std::optional<Hit> Intersect(const Vec3& origin, const Vec3& direction, double tmin = 0.0,
                               double tmax = std::numeric_limits<double>::infinity()) const;

  // The same answer by testing every triangle (the reference of the tests; O(triangles)).
  std::optional<Hit> IntersectBruteForce(
      const Vec3& origin, const Vec3& direction, double tmin = 0.0,
      double tmax = std::numeric_limits<double>::infinity()) const;

  const RaycastStats& stats() const { return stats_; }

 private:
  struct Triangle {
    std::array<Vec3, 3> v;
    int face;
  };
  struct Node {
    Vec3 lo, hi;  // bounds of everything below
    int first;    // leaf: first triangle; inner: index of the second child (first is +1)
    int count;    // leaf: number of triangles (> 0); inner: 0
    int axis;     // inner: the split axis (children visited nearer first)
  };
  struct Candidate;  // one triangle's hit (raycast.cc)
  struct Search;     // the hits of one ray that can still win (raycast.cc)

  int Build(std::size_t begin, std::size_t end, int depth);
  // The watertight test of triangle i: true and *hit filled when tmin < t < tmax.
  bool HitTriangle(std::size_t i, const RayFrame& ray, double tmin, double tmax,
                   Candidate* hit) const;
  // Triangles i and j lie in one plane, decided exactly (robust::Orient of each one's vertices
  // against the other's three).
  bool Coplanar(std::size_t i, std::size_t j) const;
  // The winner of the hits found (the coplanar rule, the file comment) as a Hit.
  std::optional<Hit> Finish(const Vec3& origin, const Vec3& direction, const Search& search) const;

  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
  double pad_ = 0.0;  // widening of every node box (see the file comment)
  RaycastStats stats_;
};

}  // namespace nusselt::localpass
