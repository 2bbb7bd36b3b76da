// hemisphere/src/coverage.cc
#include "nusselt/hemisphere/coverage.h"

#include <utility>

#include "nusselt/hemisphere/projection.h"
#include "nusselt/robust/error.h"

namespace nusselt::hemisphere {
namespace {

// True when the great circles c and d lie in the same plane through x, decided exactly on the
// input points: an edge circle Edge(a, b) lies in the plane of d iff a and b do (d must not be
// degenerate; a degenerate c, with a - x parallel to b - x, then counts as lying in d, which is
// harmless where it is used: such a circle bounds nothing). Two planes Plane(m), Plane(n)
// coincide iff m x n = 0, i.e. det(m, n, e_k) = Orient(0, m, n, e_k) = 0 for the three axes.
// Orientation is not compared: see Cover for why it is not needed there.
bool Coplanar(const Vec3& x, const GreatCircle& c, const GreatCircle& d) {
  using robust::CircleSide;
  if (!c.is_plane()) {
    return CircleSide(x, d, c.a()) == Sign::Zero && CircleSide(x, d, c.b()) == Sign::Zero;
  }
  if (!d.is_plane()) {
    return robust::PlaneSide(x, c.n(), d.a()) == Sign::Zero &&
           robust::PlaneSide(x, c.n(), d.b()) == Sign::Zero;
  }
  if (c.n() == d.n() || c.n() == -d.n()) return true;
  const Vec3 o(0.0);
  return robust::Orient(o, c.n(), d.n(), Vec3(1.0, 0.0, 0.0)) == Sign::Zero &&
         robust::Orient(o, c.n(), d.n(), Vec3(0.0, 1.0, 0.0)) == Sign::Zero &&
         robust::Orient(o, c.n(), d.n(), Vec3(0.0, 0.0, 1.0)) == Sign::Zero;
}

}  // namespace

CoverageBsp::CoverageBsp(const Vec3& x, const Vec3& n) : x_(x), n_(n), root_(0), empty_leaves_(1) {
  if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) {
    throw Error(ErrorCode::kDegenerateInput, "CoverageBsp: the normal is zero");
  }
  // Root: the horizon. Below it nothing is ever visible (treated as covered).
  nodes_.push_back(Node{GreatCircle::Plane(n), {kCovered, kEmpty}});
}

std::size_t CoverageBsp::Insert(const ConvexPolygon& p, int id,
                                std::vector<VisibleFragment>* visible, bool occlude) {
  if (p.empty()) return 0;
  std::vector<PathStep> path;
  std::size_t count = 0;
  Filter(Link{-1, 0}, p, id, visible, occlude, path, count);
  return count;
}

void CoverageBsp::Filter(Link link, const ConvexPolygon& p, int id,
                         std::vector<VisibleFragment>* visible, bool occlude,
                         std::vector<PathStep>& path, std::size_t& count) {
  const int at = Slot(link);
  if (at == kCovered) return;
  if (at == kEmpty) {
    ++count;
    if (visible) visible->push_back(VisibleFragment{id, p});
    if (occlude) Cover(link, p, path);
    return;
  }
  const GreatCircle circle = nodes_[at].circle;
  switch (Classify(x_, p, circle)) {
    case PolygonSide::kPositive:
      path.push_back({circle, 1});
      Filter(Link{at, 1}, p, id, visible, occlude, path, count);
      path.pop_back();
      return;
    case PolygonSide::kNegative:
      path.push_back({circle, -1});
      Filter(Link{at, 0}, p, id, visible, occlude, path, count);
      path.pop_back();
      return;
    case PolygonSide::kOnCircle:
      return;  // zero area: occludes nothing, receives nothing
    case PolygonSide::kStraddles:
      break;
  }
  ConvexPolygon pos, neg;
  Split(x_, p, circle, &pos, &neg);
  path.push_back({circle, 1});
  Filter(Link{at, 1}, pos, id, visible, occlude, path, count);
  path.back().side = -1;
  Filter(Link{at, 0}, neg, id, visible, occlude, path, count);
  path.pop_back();
}

void CoverageBsp::Cover(Link link, const ConvexPolygon& fragment,
                        const std::vector<PathStep>& path) {
  // Chain the fragment's edge circles: outside each edge the cell stays empty, inside all of
  // them it is covered. An edge whose circle lies in the plane of a circle that already bounds the
  // cell (one of the path, or an edge chained before it) is skipped: the region it would cut off
  // has zero area. Without this a T-junction mesh (two edges on one line with different
  // endpoints, hence two GreatCircle values of one plane) leaves an empty cell of zero area that
  // no later polygon can fill, and FullyCovered() never fires.
  //
  // Why the orientation need not be compared: the fragment has positive area, lies on the side
  // s.side of every path circle and on the positive side of each of its edges; two closed
  // half-spheres bounded by the same plane that share a set of positive area are the same one.
  // Every path circle is non-degenerate (a polygon only passes a node on which some vertex has a
  // non-zero side), so the coplanarity test is meaningful.
  //
  // Every empty leaf made here has positive area: the cell K before edge e (the cell intersected
  // with the positive sides of the edges chained so far) is convex and contains e's arc, of
  // positive length; if K had no area on e's negative side, that arc would lie on K's boundary,
  // and a boundary arc of positive length lies on one of K's bounding circles, i.e. e would be
  // coplanar with a path circle or an earlier edge and skipped. The argument needs every edge to
  // have positive length, which holds for ProjectConvex output (distinct consecutive points of a
  // polygon whose plane misses x) and is kept by Split (a crossing lies strictly inside its edge);
  // a positive-length arc also makes the edge's circle non-degenerate. So an empty cell always
  // means uncovered area of positive measure and FullyCovered() fires exactly when the covered
  // region is the whole hemisphere.
  --empty_leaves_;
  Link cur = link;
  std::vector<GreatCircle> chained;
  chained.reserve(fragment.edges.size());
  const std::size_t n = fragment.edges.size();
  for (std::size_t i = 0; i < n; ++i) {
    const GreatCircle& e = fragment.edges[i];
    bool bounded = false;
    for (const PathStep& s : path) {
      if (Coplanar(x_, e, s.circle)) {
        bounded = true;
        break;
      }
    }
    for (std::size_t k = 0; k < chained.size() && !bounded; ++k) {
      bounded = Coplanar(x_, e, chained[k]);
    }
    if (bounded) continue;
    chained.push_back(e);
    nodes_.push_back(Node{e, {kEmpty, kEmpty}});
    ++empty_leaves_;  // the negative side of e
    Slot(cur) = static_cast<int>(nodes_.size()) - 1;
    cur = Link{static_cast<int>(nodes_.size()) - 1, 1};
  }
  Slot(cur) = kCovered;
}

bool CoverageBsp::Covers(const ConvexPolygon& p) const {
  if (p.empty()) return true;
  // Depth-first over (node, piece); a piece is split only towards children that are not covered.
  std::vector<std::pair<int, ConvexPolygon>> stack;
  stack.emplace_back(root_, p);
  while (!stack.empty()) {
    const int at = stack.back().first;
    ConvexPolygon piece = std::move(stack.back().second);
    stack.pop_back();
    if (at == kCovered) continue;
    if (at == kEmpty) return false;  // a piece of positive area in an empty cell
    const Node& node = nodes_[at];
    switch (Classify(x_, piece, node.circle)) {
      case PolygonSide::kPositive:
        stack.emplace_back(node.child[1], std::move(piece));
        continue;
      case PolygonSide::kNegative:
        stack.emplace_back(node.child[0], std::move(piece));
        continue;
      case PolygonSide::kOnCircle:
        continue;  // zero area
      case PolygonSide::kStraddles:
        break;
    }
    for (int side = 0; side < 2; ++side) {
      if (node.child[side] == kCovered) continue;
      ConvexPolygon part;
      if (side == 1) {
        Split(x_, piece, node.circle, &part, nullptr);
      } else {
        Split(x_, piece, node.circle, nullptr, &part);
      }
      if (!part.empty()) stack.emplace_back(node.child[side], std::move(part));
    }
  }
  return true;
}

bool CoverageBsp::CoversBox(const Vec3& lo, const Vec3& hi) const {
  // Face k of the box: axis k / 2 at lo (k even) or hi (k odd); x lies strictly outside it when
  // x[axis] < lo[axis] (resp. > hi[axis]), exactly.
  const auto coord = [](const Vec3& v, int a) { return a == 0 ? v.x : a == 1 ? v.y : v.z; };
  bool outside[6];
  bool any_outside = false;
  for (int k = 0; k < 6; ++k) {
    const int a = k / 2;
    outside[k] = (k % 2 == 0) ? coord(x_, a) < coord(lo, a) : coord(x_, a) > coord(hi, a);
    any_outside |= outside[k];
  }
  for (int k = 0; k < 6; ++k) {
    if (any_outside && !outside[k]) continue;
    const int a = k / 2, b = (a + 1) % 3, c = (a + 2) % 3;
    const double w = coord(k % 2 == 0 ? lo : hi, a);
    std::vector<Vec3> quad(4);
    const double ub[2] = {coord(lo, b), coord(hi, b)}, uc[2] = {coord(lo, c), coord(hi, c)};
    const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int i = 0; i < 4; ++i) {
      double v[3];
      v[a] = w;
      v[b] = ub[corner[i][0]];
      v[c] = uc[corner[i][1]];
      quad[i] = Vec3(v[0], v[1], v[2]);
    }
    const Projection pr = ProjectConvex(x_, quad);
    if (!pr.polygon.empty() && !Covers(pr.polygon)) return false;
  }
  return true;
}

ConvexPolygon ClipToHemisphere(const Vec3& x, const Vec3& n, const ConvexPolygon& p) {
  ConvexPolygon above;
  Split(x, p, GreatCircle::Plane(n), &above, nullptr);
  return above;
}

}  // namespace nusselt::hemisphere
