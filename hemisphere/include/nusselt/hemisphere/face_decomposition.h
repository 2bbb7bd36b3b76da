// nusselt/hemisphere/face_decomposition.h — scene faces of any vertex count as the convex planar
// pieces that PolygonBsp and ProjectConvex take, decided by exact predicates.
//
// A face is the closed polygon v_0 .. v_{m-1} (edge i from v_i to v_{i+1 mod m}), counter-clockwise
// seen from its front side (the OBJ convention). Consecutive repeated vertices (also v_{m-1} ==
// v_0) are dropped first; they add nothing.
//
// ## Exact notions
//
// - degenerate: fewer than three distinct consecutive vertices, or all vertices collinear: zero
//   area (exact: no triple (b - a) x (c - a) != 0).
// - planar: all vertices lie exactly in the plane of one non-collinear triple (exact Orient == 0).
//   A quad whose decimal coordinates were rounded to doubles is in general NOT exactly planar,
//   even when it is planar to 1e-16: such faces are split into triangles, each exactly planar.
// - convex: planar, no vertex repeated, and every vertex on or to the left of every edge in the
//   face's orientation (exact).
//
// All orientation decisions are made in the face's dominant projection plane: the coordinate
// plane that drops the axis of the largest component of the face's Newell normal (a rounded
// measurement; it only picks among equally exact projections and is checked to be
// non-degenerate). The 2D orientation of projected points is exact: it is
// sign(((b - a) x (c - a))[axis]), evaluated as robust::Orient of the points with the dropped
// coordinate zeroed and a fourth point lifted by 1 along the dropped axis.
//
// ## Pieces
//
// ConvexPieces returns the face itself (consecutive repeats dropped) when it is convex. Otherwise
// it triangulates by ear clipping in the projection plane, keeping the face's vertex order in
// every triangle (so each piece faces the same way as the face), and, for a planar face, merges
// triangles across diagonals while the union stays convex (Hertel–Mehlhorn: at most four times the
// minimum number of convex pieces). Vertices where the projected boundary goes straight on (or
// doubles back) are dropped from the triangulation; for a non-planar face such a vertex, if it is
// off the line in 3D, becomes its own (sliver) triangle, so the pieces cover exactly the face's
// triangulated surface and share its boundary edges: no crack opens next to a neighbouring face.
// No new vertex is ever constructed: pieces use the input doubles only.
//
// Cost: O(m^2) exact orientations for the checks and O(m^2) to O(m^3) for ear clipping; faces
// from meshes have a handful of vertices.
//
// Errors: a non-finite coordinate throws nusselt::Error kNonFiniteInput; a face whose projected
// boundary is not a simple polygon (two edges cross or touch, a vertex repeated non-consecutively,
// a non-planar face that folds over in its projection) throws kDegenerateInput naming the edges.
// A degenerate face is not an error: it has no pieces.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "nusselt/robust/predicates.h"

namespace nusselt::hemisphere {

using robust::Vec3;

struct FaceShape {
  bool degenerate = true;  // zero area (see above); then planar and convex are false
  bool planar = false;     // exactly planar
  bool convex = false;     // exactly planar and convex
};

// Exact classification of the face v (throws kNonFiniteInput on a non-finite coordinate).
FaceShape AnalyzeFace(std::span<const Vec3> v);

// Triangles of the face v by ear clipping, as index triples into v, each in the face's vertex
// order (see the file comment; a convex face is triangulated too). Empty for a degenerate face.
std::vector<std::array<std::size_t, 3>> TriangulateFace(std::span<const Vec3> v);

// Convex planar pieces of the face v, each counter-clockwise seen from the face's front side, as
// PolygonBsp expects (see the file comment). Empty for a degenerate face.
std::vector<std::vector<Vec3>> ConvexPieces(std::span<const Vec3> v);

}  // namespace nusselt::hemisphere
