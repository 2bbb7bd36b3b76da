// nusselt/hemisphere/coverage.h — the covered region of the hemisphere above x as a spherical
// BSP (paper §3.3, docs/ARCHITECTURE.md "hemisphere/").
//
// Polygons are inserted front to back. Each is filtered down the tree of splitting circles
// (edges of the polygons inserted before it, and the horizon); the pieces that reach empty cells
// are its visible fragments. A visible fragment then turns its cell into a chain of nodes on its
// own edge circles, with the fragment's interior covered and the rest of the cell still empty.
// Every decision is an exact predicate on input points (convex_polygon.h), so the result does
// not depend on rounding: touching, shared and collinear edges are classified exactly.
//
// "Fully covered" is decided topologically: no empty cell is left above the horizon. A fragment
// edge that lies in the plane of a circle already bounding its cell (two patch edges on one line
// with different endpoints: T-junctions, the split patches of an octree) is recognised exactly
// (its endpoints lie on that circle: two Orient signs) and adds no node, so no cell of zero area
// is ever made: every empty cell has positive area, and FullyCovered() is true exactly when the
// covered region is the whole hemisphere above the horizon.
#pragma once

#include <cstddef>
#include <vector>

#include "nusselt/hemisphere/convex_polygon.h"

namespace nusselt::hemisphere {

struct VisibleFragment {
  int id;                 // caller's polygon id
  ConvexPolygon polygon;  // the visible piece
};

class CoverageBsp {
 public:
  // The hemisphere above x with normal n (n need not be unit length; it must not be zero).
  CoverageBsp(const Vec3& x, const Vec3& n);

  const Vec3& x() const { return x_; }
  const Vec3& n() const { return n_; }

  // Inserts polygon p (already on or above the horizon, e.g. clipped by ClipToHemisphere) and
  // appends its visible fragments to *visible (when not null). Returns how many were appended.
  // With occlude = false the fragments are reported but the covered region is not changed.
  std::size_t Insert(const ConvexPolygon& p, int id, std::vector<VisibleFragment>* visible,
                     bool occlude = true);

  // True when no empty cell is left above the horizon: exactly when the covered region is the
  // whole open hemisphere (see the header comment).
  bool FullyCovered() const { return empty_leaves_ == 0; }

  // True when every point of p above the horizon is covered, i.e. inserting p now would yield no
  // visible fragment (parts of p on or below the horizon count as covered: nothing is visible
  // there). Exact, and it changes nothing; cheaper than Insert with occlude = false because it
  // splits p only towards cells that are not covered and stops at the first empty cell it
  // reaches. A shared boundary is not a gap: p equal to a covered fragment is covered.
  // Precondition: p is a ConvexPolygon as convex_polygon.h describes (positive area).
  bool Covers(const ConvexPolygon& p) const;

  // True when the whole axis-aligned box [lo, hi] (lo <= hi componentwise, finite) is hidden:
  // Covers() holds for the projection of every face of the box that x lies strictly outside of
  // (those faces' projections are the box's silhouette, the box being convex), or of every face
  // when x is inside or on the box. Edge-on faces (x in their plane) have no area and are skipped.
  // This is the test that lets a front-to-back traversal skip an octree voxel without projecting
  // its patches.
  bool CoversBox(const Vec3& lo, const Vec3& hi) const;
  std::size_t empty_cells() const { return empty_leaves_; }
  std::size_t node_count() const { return nodes_.size(); }

 private:
  static constexpr int kCovered = -1;
  static constexpr int kEmpty = -2;
  struct Node {
    GreatCircle circle;
    int child[2];  // [0]: negative side, [1]: positive side; kCovered / kEmpty for leaves
  };
  struct PathStep {
    GreatCircle circle;
    int side;  // +1 positive, -1 negative
  };

  // A reference to a child slot (node, side) or to the root (node = -1); indices stay valid
  // while nodes_ grows.
  struct Link {
    int node;
    int side;
  };
  int& Slot(Link l) { return l.node < 0 ? root_ : nodes_[l.node].child[l.side]; }

  void Filter(Link link, const ConvexPolygon& p, int id, std::vector<VisibleFragment>* visible,
              bool occlude, std::vector<PathStep>& path, std::size_t& count);
  void Cover(Link link, const ConvexPolygon& fragment, const std::vector<PathStep>& path);

  Vec3 x_, n_;
  std::vector<Node> nodes_;
  int root_;
  std::size_t empty_leaves_;
};

// The part of p on the positive side of the horizon Plane(n) seen from x (empty if none).
ConvexPolygon ClipToHemisphere(const Vec3& x, const Vec3& n, const ConvexPolygon& p);

}  // namespace nusselt::hemisphere
