// hemisphere/src/coverage.cc
#include "nusselt/hemisphere/coverage.h"

#include "nusselt/robust/error.h"

namespace nusselt::hemisphere {
namespace {

bool SameOrientedCircle(const GreatCircle& c, const GreatCircle& d) {
  if (c.is_plane() != d.is_plane()) return false;
  if (c.is_plane()) return c.n() == d.n();
  return c.a() == d.a() && c.b() == d.b();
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
  // them it is covered. Edges that lie on a circle of the path (with the same orientation as the
  // side taken) already bound the cell and are skipped, so they leave no zero-area empty cells.
  --empty_leaves_;
  Link cur = link;
  for (const GreatCircle& e : fragment.edges) {
    bool bounded = false;
    for (const PathStep& s : path) {
      if (SameOrientedCircle(e, s.side > 0 ? s.circle : Reversed(s.circle))) {
        bounded = true;
        break;
      }
    }
    if (bounded) continue;
    nodes_.push_back(Node{e, {kEmpty, kEmpty}});
    ++empty_leaves_;  // the negative side of e
    Slot(cur) = static_cast<int>(nodes_.size()) - 1;
    cur = Link{static_cast<int>(nodes_.size()) - 1, 1};
  }
  Slot(cur) = kCovered;
}

ConvexPolygon ClipToHemisphere(const Vec3& x, const Vec3& n, const ConvexPolygon& p) {
  ConvexPolygon above;
  Split(x, p, GreatCircle::Plane(n), &above, nullptr);
  return above;
}

}  // namespace nusselt::hemisphere
