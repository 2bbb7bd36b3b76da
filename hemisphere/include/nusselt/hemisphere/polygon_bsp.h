// nusselt/hemisphere/polygon_bsp.h — a 3D BSP of planar scene polygons, built once per scene,
// giving a front-to-back order from any viewpoint x (paper §3.4: interpenetrating and cyclically
// overlapping polygons are split by each other's base plane).
//
// Splitting creates new vertices by a rounded construction (once, at build time); the pieces are
// then treated as input polygons. All classifications (which side of a base plane a vertex or
// the viewpoint lies on) are exact Orient signs. Rounding the split vertices can leave a piece a
// few ulps off its base plane; the order it implies is then exact for the pieces as built.
//
// After the build the pieces of each face are made conforming: a split vertex that lies on an
// edge of another piece of the same face (up to the rounding of split points) is inserted into
// that edge too, so that the pieces of a face share their boundaries vertex for vertex and tile
// it without gaps or overlaps (two pieces cut from the two sides of an earlier cut line met it
// at different rounded points, and the sliver between them, seen from a point 1e-6 from the
// face, left 3.5e-12 of a closed room uncovered). Then every piece that is not exactly planar and
// convex is replaced by its exact convex planar parts (face_decomposition.h), which FrontToBack
// visits in its place.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "nusselt/robust/predicates.h"

namespace nusselt::hemisphere {

using robust::Vec3;

// A convex planar piece of a scene face (scene::Face, cut by face_decomposition.h and by the
// BSP's own splits), not a face type: the scene model lives in scene/, and this layer sees only
// such pieces and the id of the face they came from.
struct ScenePolygon {
  std::vector<Vec3> vertices;  // convex, planar, counter-clockwise seen from the front
  int id;                      // the face's id (ExactScene: its index), kept by every piece
  // Tie-break between pieces in the same plane, which have no front-to-back order of their own
  // (a rug on a floor, two overlapping coplanar patches): FrontToBack visits the coplanar pieces
  // of a plane in increasing rank (equal ranks in build order), so the lower rank is in front.
  // Kept by every piece. With distinct ranks the order, hence what is visible, does not depend
  // on the order the polygons are given in.
  int rank = 0;
  // Three input points spanning the plane of the polygon as given, counter-clockwise seen from
  // its front (set by PolygonBsp from the polygon's own vertices, kept by every piece). Pieces
  // made by splitting lie in that plane only up to the rounding of their crossing points, so the
  // side x sees (front, back, or edge-on when x lies in the plane) is decided on this triple.
  std::array<Vec3, 3> plane{};
};

// The split of a polygon by the plane through p0, p1, p2 that PolygonBsp's build uses.
struct PlaneSplit {
  std::vector<Vec3> front;          // the part on the positive side (with vertices on the plane)
  std::vector<Vec3> back;           // the part on the negative side (with vertices on the plane)
  std::vector<robust::Sign> sides;  // Orient(p0, p1, p2, polygon[i]) for every input vertex
  std::size_t crossings = 0;        // edges with strictly opposite end sides (one point each)
};

// Splits `polygon` (any vertex count, in order; nothing is checked) by the plane through p0, p1,
// p2, oriented by Orient: its positive side is where (p1 - p0) x (p2 - p0) points.
//   - sides[i] is the exact sign Orient(p0, p1, p2, polygon[i]);
//   - front lists, in input order starting at polygon[0], every vertex with sides[i] >= 0 and,
//     right after vertex i, the crossing point of edge (i, i + 1) when its end sides are strictly
//     opposite (Positive / Negative); back likewise with sides[i] <= 0 and the same crossing
//     points. A vertex on the plane goes to both; a polygon entirely on one side gives the other
//     list only its vertices on the plane (possibly none).
//   - each crossing point is rounded once: q = a + t (b - a), a = polygon[i], b = polygon[i + 1],
//     t = oa / (oa - ob) clamped to [0, 1], where oa = n . (a - p0), ob = n . (b - p0) are
//     evaluated in double with n the accurately rounded normal robust::CircleNormal(p0,
//     Edge(p1, p2)) (constructions.h). q is a measurement, not an exact point: it can lie a few
//     ulps off the exact plane, on either side (verify/src/fuzz_reference.h states and checks a
//     rigorous bound on its distance from the exact crossing).
// The plane must be non-degenerate (p0, p1, p2 not collinear) for the sides to mean anything;
// with a degenerate plane every side is Zero and both lists are the polygon.
PlaneSplit SplitByPlane(std::span<const Vec3> polygon, const Vec3& p0, const Vec3& p1,
                        const Vec3& p2);

// How the build chooses each node's splitter (the order it gives is a valid front-to-back order
// either way; only the tree's shape, its build time and the number of pieces differ).
enum class SplitterChoice {
  // Default. The same scoring as kScoredSample (8 candidates spread over the set, cost 8 splits
  // + |balance| over every piece of the set), computed through a box hierarchy over the set: a
  // box on one side of a candidate's plane counts whole, and the tallies of candidates kept from
  // one node to the next are updated with the pieces that left or joined instead of recounted.
  // When the chosen plane leaves at most max(64, n / 16) of the n pieces strictly on one side
  // (the thin side: curved meshes, where every face plane has nearly everything on one side),
  // only the thin side's pieces are collected (through the boxes) and built as a subtree; the
  // rest stays one set, so such a node costs what the thin side holds and the boxes the plane
  // meets, not a pass over the set. Otherwise the set is partitioned as kScoredSample does.
  // Sets of at most 64 pieces are built as kScoredSample builds them.
  kThinSide,
  // The choice of earlier versions: among up to 8 polygons spread over the list, the one whose
  // plane splits the fewest others, then balances best, each scored against the whole list, at
  // every node (quadratic in the set size on curved meshes, where every node removes only a few
  // pieces from the set).
  kScoredSample,
};

struct PolygonBspOptions {
  SplitterChoice splitter = SplitterChoice::kThinSide;  // default kThinSide
};

class PolygonBsp {
 public:
  // Builds the tree; polygons with fewer than three distinct non-collinear vertices are dropped.
  explicit PolygonBsp(std::vector<ScenePolygon> polygons, const PolygonBspOptions& options = {});

  // Calls visit(piece) for every piece, front to back as seen from x: a piece is visited before
  // every piece it can hide (pieces coplanar with each other come in increasing rank). Stops early
  // when visit returns false.
  void FrontToBack(const Vec3& x, const std::function<bool(const ScenePolygon&)>& visit) const;

  const std::vector<ScenePolygon>& pieces() const { return pieces_; }
  std::size_t split_count() const { return splits_; }

 private:
  struct Node {
    Vec3 p0, p1, p2;            // base plane (three vertices of the splitter)
    std::vector<int> coplanar;  // pieces in the plane
    int front = -1, back = -1;  // subtrees: positive / negative side of Orient(p0, p1, p2, .)
  };
  int Build(std::vector<int> ids);
  int BuildScored(std::vector<int> ids);
  std::size_t ChooseScored(const std::vector<int>& ids) const;
  void SplitPiece(int id, const Node& node, int* front, int* back);
  void Partition(Node& node, const std::vector<int>& ids, std::size_t first,
                 std::vector<int>* front, std::vector<int>* back);
  void Conform();
  void Decompose();
  bool Visit(int node, const Vec3& x, const std::function<bool(const ScenePolygon&)>& visit) const;

  std::vector<ScenePolygon> pieces_;
  std::vector<Node> nodes_;
  int root_ = -1;
  std::size_t splits_ = 0;
  PolygonBspOptions options_;
  std::vector<char> alive_;  // Build's scratch: 1 for the pieces in a pool being built
};

}  // namespace nusselt::hemisphere
