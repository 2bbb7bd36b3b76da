// nusselt/hemisphere/polygon_bsp.h — a 3D BSP of planar scene polygons, built once per scene,
// giving a front-to-back order from any viewpoint x (paper §3.4: interpenetrating and cyclically
// overlapping polygons are split by each other's base plane).
//
// Splitting creates new vertices by a rounded construction (once, at build time); the pieces are
// then treated as input polygons. All classifications (which side of a base plane a vertex or
// the viewpoint lies on) are exact Orient signs. Rounding the split vertices can leave a piece a
// few ulps off its base plane; the order it implies is then exact for the pieces as built. After
// the build every piece that is not exactly planar and convex is replaced by its exact convex
// planar parts (face_decomposition.h), which FrontToBack visits in its place.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "nusselt/robust/predicates.h"

namespace nusselt::hemisphere {

using robust::Vec3;

struct ScenePolygon {
  std::vector<Vec3> vertices;  // convex, planar, counter-clockwise seen from the front
  int id;                      // caller's id (e.g. the OBJ face index), kept by every piece
};

class PolygonBsp {
 public:
  // Builds the tree; polygons with fewer than three distinct non-collinear vertices are dropped.
  explicit PolygonBsp(std::vector<ScenePolygon> polygons);

  // Calls visit(piece) for every piece, front to back as seen from x: a piece is visited before
  // every piece it can hide (pieces coplanar with each other come in build order). Stops early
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
  void Decompose();
  bool Visit(int node, const Vec3& x, const std::function<bool(const ScenePolygon&)>& visit) const;

  std::vector<ScenePolygon> pieces_;
  std::vector<Node> nodes_;
  int root_ = -1;
  std::size_t splits_ = 0;
};

}  // namespace nusselt::hemisphere
