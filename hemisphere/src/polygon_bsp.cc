// hemisphere/src/polygon_bsp.cc
#include "nusselt/hemisphere/polygon_bsp.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>

#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/robust/constructions.h"
#include "nusselt/robust/error.h"

namespace nusselt::hemisphere {
namespace {

using robust::Sign;

// Exact: (b - a) x (c - a) != 0. Each component of the cross product is a 2D orientation of the
// projection onto a coordinate plane, which is Orient of the projected points and the first one
// lifted by 1 along the dropped axis (that offset is exact, so the determinant is the 2D one).
bool NotCollinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 pa = a, pb = b, pc = c;
    pa[axis] = pb[axis] = pc[axis] = 0.0;
    Vec3 lifted = pa;
    lifted[axis] = 1.0;
    if (robust::Orient(pa, pb, pc, lifted) != Sign::Zero) return true;
  }
  return false;
}

// Index i such that v[0], v[i], v[i + 1] span the polygon's plane, or nullopt if none does.
std::optional<std::size_t> PlaneTriple(const std::vector<Vec3>& v) {
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    if (NotCollinear(v[0], v[i], v[i + 1])) return i;
  }
  return std::nullopt;
}

// A piece as exactly planar convex polygons (itself when it already is one; triangles when it is
// not exactly planar; face_decomposition.h). If rounding made a sliver non-simple, a fan of its
// non-degenerate triangles stands in for it (an error of the order of the rounding, at most).
std::vector<std::vector<Vec3>> CutPieces(const std::vector<Vec3>& v) {
  if (v.size() < 3 || !PlaneTriple(v)) return {};
  try {
    return ConvexPieces(v);
  } catch (const Error&) {
    std::vector<std::vector<Vec3>> fan;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      if (NotCollinear(v[0], v[i], v[i + 1])) fan.push_back({v[0], v[i], v[i + 1]});
    }
    return fan;
  }
}

// Exact: the plane through b lies in the plane through a (all three of b's points on it).
bool SamePlane(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
  if (a == b) return true;
  for (const Vec3& q : b) {
    if (robust::Orient(a[0], a[1], a[2], q) != Sign::Zero) return false;
  }
  return true;
}

}  // namespace

PlaneSplit SplitByPlane(std::span<const Vec3> polygon, const Vec3& p0, const Vec3& p1,
                        const Vec3& p2) {
  // Crossing points rounded once: p = a + t (b - a) with t = oa / (oa - ob) from the (double)
  // orientation values of the endpoints. The plane normal (p1 - p0) x (p2 - p0) is the accurately
  // rounded CircleNormal: the plain double cross product loses its direction for a nearly
  // collinear splitter triple (relative error eps / sin of its smallest angle), which can put
  // crossing points visibly off the exact plane that Orient classifies against, so that pieces
  // reach across it and the front-to-back order fails (seen with sliver splitters: 2e-6 of the
  // hemisphere credited to a hidden face). oa and ob have opposite signs, so oa - ob does not
  // cancel.
  PlaneSplit out;
  out.sides.resize(polygon.size());
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    out.sides[i] = robust::Orient(p0, p1, p2, polygon[i]);
  }
  const std::vector<Sign>& s = out.sides;
  const Vec3 normal = robust::CircleNormal(p0, robust::GreatCircle::Edge(p1, p2));
  const auto value = [&](const Vec3& q) {
    const Vec3 e = q - p0;
    return normal.x * e.x + normal.y * e.y + normal.z * e.z;
  };
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const std::size_t j = (i + 1) % polygon.size();
    if (s[i] != Sign::Negative) out.front.push_back(polygon[i]);
    if (s[i] != Sign::Positive) out.back.push_back(polygon[i]);
    if ((s[i] == Sign::Positive && s[j] == Sign::Negative) ||
        (s[i] == Sign::Negative && s[j] == Sign::Positive)) {
      const double oa = value(polygon[i]), ob = value(polygon[j]);
      double tt = oa / (oa - ob);
      if (!(tt > 0.0)) tt = 0.0;  // the signs are exact; clamp rounded magnitudes
      if (tt > 1.0) tt = 1.0;
      const Vec3 q = polygon[i] + tt * (polygon[j] - polygon[i]);
      out.front.push_back(q);
      out.back.push_back(q);
      ++out.crossings;
    }
  }
  return out;
}

PolygonBsp::PolygonBsp(std::vector<ScenePolygon> polygons, const PolygonBspOptions& options)
    : options_(options) {
  std::vector<int> ids;
  for (ScenePolygon& p : polygons) {
    if (p.vertices.size() < 3) continue;
    const std::optional<std::size_t> t = PlaneTriple(p.vertices);
    if (!t) continue;
    p.plane = {p.vertices[0], p.vertices[*t], p.vertices[*t + 1]};
    ids.push_back(static_cast<int>(pieces_.size()));
    pieces_.push_back(std::move(p));
  }
  root_ = options_.splitter == SplitterChoice::kScoredSample ? BuildScored(std::move(ids))
                                                             : Build(std::move(ids));
  Conform();
  Decompose();
}

namespace {

double InfNorm(const Vec3& v) {
  return std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
}

// Whether w lies strictly inside segment ab up to the rounding of split points, and where
// (t in (0, 1) along it). A construction-side test (it chooses which rounded points a piece's
// boundary passes through), not a decision about the input: split points lie within a few ulps
// of the line they were cut from, and kSlack leaves a wide margin. The points are scaled by a
// power of two first so that no product overflows or underflows at any scale.
bool OnSegment(const Vec3& a, const Vec3& b, const Vec3& w, double* t) {
  constexpr double kSlack = 128.0 * 0x1p-53;
  if (w == a || w == b) return false;
  const double scale = std::fmax(InfNorm(a), std::fmax(InfNorm(b), InfNorm(w)));
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  int k = 0;
  std::frexp(scale, &k);
  const Vec3 sa(std::ldexp(a.x, -k), std::ldexp(a.y, -k), std::ldexp(a.z, -k));
  const Vec3 sb(std::ldexp(b.x, -k), std::ldexp(b.y, -k), std::ldexp(b.z, -k));
  const Vec3 sw(std::ldexp(w.x, -k), std::ldexp(w.y, -k), std::ldexp(w.z, -k));
  const Vec3 e = sb - sa, f = sw - sa;
  const double ee = e.x * e.x + e.y * e.y + e.z * e.z;
  if (!(ee > 0.0)) return false;
  const double u = (f.x * e.x + f.y * e.y + f.z * e.z) / ee;
  if (!(u > 0.0 && u < 1.0)) return false;
  const Vec3 d = f - u * e;
  if (!(d.x * d.x + d.y * d.y + d.z * d.z <= kSlack * kSlack)) return false;
  *t = u;
  return true;
}

}  // namespace

void PolygonBsp::Conform() {
  // The pieces the nodes hold, grouped by face (ScenePolygon::id is the same for all pieces of a
  // face). Inside a face, pieces only meet along cut lines and the face's own edges, so a vertex
  // of one piece close to another piece's edge is where that edge should bend too.
  std::vector<std::vector<int>> by_face;
  for (const Node& node : nodes_) {
    for (int id : node.coplanar) {
      const int face = pieces_[id].id;
      if (face < 0) continue;
      if (static_cast<std::size_t>(face) >= by_face.size()) by_face.resize(face + 1);
      by_face[face].push_back(id);
    }
  }
  std::vector<Vec3> points;
  std::vector<std::pair<double, Vec3>> on;
  for (const std::vector<int>& ids : by_face) {
    if (ids.size() < 2) continue;
    points.clear();
    for (int id : ids) {
      points.insert(points.end(), pieces_[id].vertices.begin(), pieces_[id].vertices.end());
    }
    const auto less = [](const Vec3& p, const Vec3& q) {
      return p.x != q.x ? p.x < q.x : (p.y != q.y ? p.y < q.y : p.z < q.z);
    };
    std::sort(points.begin(), points.end(), less);
    points.erase(std::unique(points.begin(), points.end()), points.end());
    for (int id : ids) {
      const std::vector<Vec3>& v = pieces_[id].vertices;
      std::vector<Vec3> out;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const Vec3& a = v[i];
        const Vec3& b = v[(i + 1) % v.size()];
        out.push_back(a);
        // Measured along the edge from its lexicographically smaller end, so that the two pieces
        // on either side of a cut (which run along it in opposite directions) compute the same
        // parameters and order the points alike, ties included.
        const bool forward = less(a, b);
        const Vec3& lo = forward ? a : b;
        const Vec3& hi = forward ? b : a;
        on.clear();
        // Candidates: the points (sorted by x first) whose x lies within the edge's x range,
        // widened by more than OnSegment's slack (a point within it of the segment is no
        // larger than the segment's ends, up to that slack).
        const double widen = 0x1p-44 * std::fmax(InfNorm(lo), InfNorm(hi));
        const double x0 = std::fmin(lo.x, hi.x) - widen, x1 = std::fmax(lo.x, hi.x) + widen;
        auto it = std::lower_bound(points.begin(), points.end(), x0,
                                   [](const Vec3& p, double value) { return p.x < value; });
        for (; it != points.end() && it->x <= x1; ++it) {
          double t = 0.0;
          if (OnSegment(lo, hi, *it, &t)) on.emplace_back(t, *it);
        }
        std::sort(on.begin(), on.end(), [&](const auto& p, const auto& q) {
          return p.first != q.first ? p.first < q.first : less(p.second, q.second);
        });
        if (!forward) std::reverse(on.begin(), on.end());
        for (const auto& [t, w] : on) out.push_back(w);
      }
      if (out.size() != v.size()) pieces_[id].vertices = std::move(out);
    }
  }
}

void PolygonBsp::Decompose() {
  // The pieces that splits created are in general a few ulps off one plane and may be slightly
  // non-convex; ProjectConvex needs exactly planar convex polygons (seen from a point near its
  // plane, a twisted quad need not project to a convex spherical polygon, and the coverage BSP
  // then counted regions twice: covered reached 1.5 on a 3,600-triangle room). Each piece a node
  // visits is replaced by its exact convex planar parts, after the build, so the tree itself
  // (and its termination) is unchanged; the parts of one piece are visited together, in place
  // of it.
  for (Node& node : nodes_) {
    std::vector<int> parts;
    for (int id : node.coplanar) {
      const std::vector<Vec3> v = pieces_[id].vertices;  // copy: pieces_ grows below
      const int face = pieces_[id].id, rank = pieces_[id].rank;
      const std::array<Vec3, 3> plane = pieces_[id].plane;
      std::vector<std::vector<Vec3>> cut = CutPieces(v);
      if (cut.size() == 1 && cut[0] == v) {
        parts.push_back(id);
        continue;
      }
      for (std::vector<Vec3>& c : cut) {
        parts.push_back(static_cast<int>(pieces_.size()));
        pieces_.push_back(ScenePolygon{std::move(c), face, rank, plane});
      }
    }
    // Coplanar pieces: lower rank in front (polygon_bsp.h), whatever the input order.
    std::stable_sort(parts.begin(), parts.end(),
                     [&](int a, int b) { return pieces_[a].rank < pieces_[b].rank; });
    node.coplanar = std::move(parts);
  }
}

namespace {

// A base plane (p0, p1, p2) with the exact signs of the components of its normal
// n = (p1 - p0) x (p2 - p0), so that the corner of a box where Orient(p0, p1, p2, .) is least
// (or greatest) is known exactly: Orient(p0, p1, p2, q) = n . (q - p0) is linear in q.
struct SignedPlane {
  std::array<Vec3, 3> p;
  int s[3];  // sign of n[axis]: component `axis` of n is the 2D orientation after dropping axis

  explicit SignedPlane(const std::array<Vec3, 3>& q) : p(q) {
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 a = q[0], b = q[1], c = q[2];
      a[axis] = b[axis] = c[axis] = 0.0;
      Vec3 lifted = a;
      lifted[axis] = 1.0;  // exact: a[axis] is 0
      s[axis] = robust::ToInt(robust::Orient(a, b, c, lifted));
    }
  }
  Sign Side(const Vec3& q) const { return robust::Orient(p[0], p[1], p[2], q); }
  // The corner of [lo, hi] where the side function is least (toward = -1) or greatest (+1).
  Vec3 Corner(const Vec3& lo, const Vec3& hi, int toward) const {
    Vec3 c;
    for (int axis = 0; axis < 3; ++axis) c[axis] = s[axis] * toward > 0 ? hi[axis] : lo[axis];
    return c;
  }
};

// A bounding-box hierarchy over a set of pieces (their vertices and the three points of their
// face plane, ScenePolygon::plane, so that a piece in a plane is found by its exact triple even
// when its rounded vertices are off it), for the questions the free
// splitter search asks of a plane: does any vertex lie strictly on one side, and which pieces
// touch the plane. A box lies entirely on the closed positive side of a plane exactly when its
// least corner does (one exact Orient), so whole subtrees are answered at once. The boxes are
// the exact bounds of double coordinates; nothing is rounded.
class PieceBoxes {
 public:
  PieceBoxes(const std::vector<ScenePolygon>& pieces, const std::vector<int>& ids)
      : pieces_(pieces), order_(ids) {
    if (order_.empty()) return;
    nodes_.resize(1);
    Split(0, 0, order_.size());
  }

  // Calls leaf(id, box) for every piece in a box that has a point where the side of the plane
  // times `toward` (+1 or -1) is >= 0 (strictly > 0 when strict) and still holds a live piece,
  // until leaf returns false; returns false when it was stopped.
  template <class Leaf>
  bool Visit(const SignedPlane& plane, int toward, bool strict, Leaf&& leaf) const {
    if (nodes_.empty()) return true;
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const int at = stack.back();
      const Box& b = nodes_[at];
      stack.pop_back();
      if (b.live == 0) continue;
      const int side = robust::ToInt(plane.Side(plane.Corner(b.lo, b.hi, toward))) * toward;
      if (strict ? side <= 0 : side < 0) continue;
      if (b.left < 0) {
        for (std::size_t i = b.begin; i < b.end; ++i) {
          if (!leaf(order_[i], at)) return false;
        }
      } else {
        stack.push_back(b.left);
        stack.push_back(b.left + 1);
      }
    }
    return true;
  }

  // One piece of leaf box `box` is removed from the set.
  void Remove(int box) {
    for (int b = box; b >= 0; b = nodes_[b].parent) --nodes_[b].live;
  }

  // BuildScored's tallies for the plane over the live pieces (live(id) true) except `skip` and
  // those in the plane `same` (SamePlane): `pos` pieces with a vertex strictly on the positive
  // side, `neg` with vertices strictly on the negative side only, `split` with both. A box on
  // one side (its least corner positive, or its greatest negative) is counted whole.
  template <class Live>
  void Tally(const SignedPlane& plane, int skip, const std::array<Vec3, 3>& same, Live&& live,
             long* pos, long* neg, long* split) const {
    if (nodes_.empty()) return;
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const Box& b = nodes_[stack.back()];
      stack.pop_back();
      if (b.live == 0) continue;
      if (plane.Side(plane.Corner(b.lo, b.hi, -1)) == Sign::Positive) {
        *pos += b.live;
        continue;
      }
      if (plane.Side(plane.Corner(b.lo, b.hi, 1)) == Sign::Negative) {
        *neg += b.live;
        continue;
      }
      if (b.left >= 0) {
        stack.push_back(b.left);
        stack.push_back(b.left + 1);
        continue;
      }
      for (std::size_t i = b.begin; i < b.end; ++i) {
        const int q = order_[i];
        if (q == skip || !live(q)) continue;
        Classify(plane, same, q, pos, neg, split);
      }
    }
  }
  void Classify(const SignedPlane& plane, const std::array<Vec3, 3>& same, int q, long* pos,
                long* neg, long* split) const {
    bool p = false, n = false;
    for (const Vec3& v : pieces_[q].vertices) {
      const Sign o = plane.Side(v);
      p |= o == Sign::Positive;
      n |= o == Sign::Negative;
    }
    if (!(p || n) || SamePlane(same, pieces_[q].plane)) return;
    *pos += p ? 1 : 0;
    *neg += n && !p ? 1 : 0;
    *split += p && n ? 1 : 0;
  }

 private:
  struct Box {
    Vec3 lo, hi;
    int left = -1;  // children left, left + 1; -1 for a leaf of order_[begin, end)
    int parent = -1;
    long live = 0;  // pieces in the box not yet removed (Remove)
    std::size_t begin = 0, end = 0;
  };
  static constexpr std::size_t kLeaf = 8;

  void Bound(std::size_t begin, std::size_t end, Vec3* lo, Vec3* hi) const {
    *lo = *hi = pieces_[order_[begin]].vertices[0];
    for (std::size_t i = begin; i < end; ++i) {
      const ScenePolygon& q = pieces_[order_[i]];
      const auto add = [&](const Vec3& v) {
        for (int axis = 0; axis < 3; ++axis) {
          (*lo)[axis] = std::fmin((*lo)[axis], v[axis]);
          (*hi)[axis] = std::fmax((*hi)[axis], v[axis]);
        }
      };
      for (const Vec3& v : q.vertices) add(v);
      for (const Vec3& v : q.plane) add(v);
    }
  }
  // Fills nodes_[index] with the box of order_[begin, end) and, above kLeaf pieces, two children.
  void Split(std::size_t index, std::size_t begin, std::size_t end) {
    Vec3 lo, hi;
    Bound(begin, end, &lo, &hi);
    nodes_[index].lo = lo;
    nodes_[index].hi = hi;
    nodes_[index].begin = begin;
    nodes_[index].end = end;
    nodes_[index].live = static_cast<long>(end - begin);
    if (end - begin <= kLeaf) return;
    // Median split of the first vertices along the longest side (a shape choice only).
    const Vec3 d = hi - lo;
    const int axis = d.x >= d.y && d.x >= d.z ? 0 : (d.y >= d.z ? 1 : 2);
    const std::size_t mid = begin + (end - begin) / 2;
    const auto at = [&](std::size_t k) { return order_.begin() + static_cast<std::ptrdiff_t>(k); };
    std::nth_element(at(begin), at(mid), at(end), [&](int a, int b) {
      const double ca = pieces_[a].vertices[0][axis];
      const double cb = pieces_[b].vertices[0][axis];
      return ca != cb ? ca < cb : a < b;
    });
    const int left = static_cast<int>(nodes_.size());
    nodes_[index].left = left;
    nodes_.resize(nodes_.size() + 2);
    nodes_[left].parent = nodes_[left + 1].parent = static_cast<int>(index);
    Split(left, begin, mid);
    Split(left + 1, mid, end);
  }

  const std::vector<ScenePolygon>& pieces_;
  std::vector<int> order_;
  std::vector<Box> nodes_;
};

}  // namespace

void PolygonBsp::SplitPiece(int id, const Node& node, int* front, int* back) {
  // Split by the base plane (SplitByPlane, polygon_bsp.h).
  ++splits_;
  const std::vector<Vec3> v = pieces_[id].vertices;  // copy: pieces_ grows below
  PlaneSplit split = SplitByPlane(v, node.p0, node.p1, node.p2);
  const int pid = static_cast<int>(pieces_.size());
  const ScenePolygon& p = pieces_[id];
  const int face = p.id, rank = p.rank;
  const std::array<Vec3, 3> plane = p.plane;
  pieces_.push_back(ScenePolygon{std::move(split.front), face, rank, plane});
  pieces_.push_back(ScenePolygon{std::move(split.back), face, rank, plane});
  // Rounded crossing points may make a piece degenerate; such pieces are dropped. They may also
  // make it non-planar or non-convex by a few ulps: see Decompose().
  *front = PlaneTriple(pieces_[pid].vertices) ? pid : -1;
  *back = PlaneTriple(pieces_[pid + 1].vertices) ? pid + 1 : -1;
}

void PolygonBsp::Partition(Node& node, const std::vector<int>& ids, std::size_t first,
                           std::vector<int>* front, std::vector<int>* back) {
  // Every piece ids[first..] goes to node.coplanar, front or back; a piece with vertices strictly
  // on both sides is split by the base plane (SplitByPlane, polygon_bsp.h) into two new pieces.
  const std::array<Vec3, 3> plane = {node.p0, node.p1, node.p2};
  for (std::size_t k = first; k < ids.size(); ++k) {
    const int id = ids[k];
    // In the plane: a piece of the same face, or of a face whose exact plane is the same. Decided
    // on the face planes, not on the piece's vertices: a piece cut by another plane earlier has
    // rounded crossing points a few ulps off its plane, which classified it as in front of or
    // behind a coplanar splitter, so that which of two overlapping coplanar faces showed
    // depended on the input order instead of on the rank (found by the fuzz campaign: 7e-4 of
    // the hemisphere moving between two coplanar triangles).
    if (SamePlane(plane, pieces_[id].plane)) {
      node.coplanar.push_back(id);
      continue;
    }
    const std::vector<Vec3> v = pieces_[id].vertices;  // copy: pieces_ may grow below
    std::vector<Sign> s(v.size());
    bool pos = false, neg = false;
    for (std::size_t i = 0; i < v.size(); ++i) {
      s[i] = robust::Orient(node.p0, node.p1, node.p2, v[i]);
      pos |= s[i] == Sign::Positive;
      neg |= s[i] == Sign::Negative;
    }
    if (!pos && !neg) {
      node.coplanar.push_back(id);
    } else if (!neg) {
      front->push_back(id);
    } else if (!pos) {
      back->push_back(id);
    } else {
      int f = -1, b = -1;
      SplitPiece(id, node, &f, &b);
      if (f >= 0) front->push_back(f);
      if (b >= 0) back->push_back(b);
    }
  }
}

std::size_t PolygonBsp::ChooseScored(const std::vector<int>& ids) const {
  // Among up to kCandidates polygons spread over the list, the one whose plane splits the fewest
  // others, then balances best (a deterministic choice: the build is reproducible).
  constexpr std::size_t kCandidates = 8;
  std::size_t best = 0;
  if (ids.size() > 2) {
    long best_cost = -1;
    const std::size_t step = std::max<std::size_t>(1, ids.size() / kCandidates);
    for (std::size_t c = 0; c < ids.size() && c / step < kCandidates; c += step) {
      const std::array<Vec3, 3>& sp = pieces_[ids[c]].plane;
      long splits = 0, balance = 0;
      for (std::size_t k = 0; k < ids.size(); ++k) {
        if (k == c || SamePlane(sp, pieces_[ids[k]].plane)) continue;
        bool pos = false, neg = false;
        for (const Vec3& q : pieces_[ids[k]].vertices) {
          const Sign o = robust::Orient(sp[0], sp[1], sp[2], q);
          pos |= o == Sign::Positive;
          neg |= o == Sign::Negative;
        }
        if (pos && neg) ++splits;
        balance += pos ? 1 : (neg ? -1 : 0);
      }
      const long cost = 8 * splits + (balance < 0 ? -balance : balance);
      if (best_cost < 0 || cost < best_cost) best_cost = cost, best = c;
    }
  }
  return best;
}

int PolygonBsp::BuildScored(std::vector<int> ids) {
  // SplitterChoice::kScoredSample: ChooseScored's splitter at every node.
  if (ids.empty()) return -1;
  const std::size_t best = ChooseScored(ids);
  std::swap(ids[0], ids[best]);
  // The node's plane is the splitter's FACE plane (three input points, ScenePolygon::plane), not
  // a triple of the splitter's own vertices: after splits those are rounded crossing points, and
  // three of them that are nearly collinear (a sliver) span a plane turned far from the face's,
  // which ordered pieces wrongly (found by the fuzz campaign: 3e-4 of the hemisphere credited to
  // a hidden face). Pieces of the same face lie in that plane up to rounding and are coplanar.
  const ScenePolygon splitter = pieces_[ids[0]];
  Node node;
  node.p0 = splitter.plane[0];
  node.p1 = splitter.plane[1];
  node.p2 = splitter.plane[2];
  node.coplanar.push_back(ids[0]);
  std::vector<int> front, back;
  Partition(node, ids, 1, &front, &back);
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  const int f = BuildScored(std::move(front));
  const int b = BuildScored(std::move(back));
  nodes_[index].front = f;
  nodes_[index].back = b;
  return index;
}

int PolygonBsp::Build(std::vector<int> ids) {
  // SplitterChoice::kThinSide (polygon_bsp.h). The set is kept as a pool: a box hierarchy over
  // its pieces with a count of live pieces per box, a mark per live piece (alive_), and the
  // pieces added since the hierarchy was built (members[boxed..], looked at one by one). Each
  // round costs kCandidates splitters exactly as BuildScored does (8 splits + |balance|), but
  // through the boxes: a box on one side of the plane counts whole. When the best one leaves at
  // most thin_limit pieces strictly on one side (the thin side), its node is a link of a chain: the
  // thin side's pieces (straddlers split, their thin part) become a subtree built on their own,
  // and the other side stays in the pool. Otherwise the pool is partitioned by it as BuildScored
  // would. Each piece's side is decided as Partition decides it (exact Orient on its vertices,
  // SamePlane pieces in the node), so the tree is one Partition would build with the same
  // splitters; the work per round is that of the boxes the plane meets and of the thin side.
  // kSmall: sets this small go to BuildScored (its passes are cheap there); thin_limit (below):
  // max(kSmall, n / 16) pieces of the pool.
  constexpr std::size_t kSmall = 64, kCandidates = 8;
  if (ids.size() <= kSmall) return BuildScored(std::move(ids));
  if (alive_.size() < pieces_.size()) alive_.resize(pieces_.size(), 0);
  for (int id : ids) alive_[id] = 1;
  std::vector<int> members = std::move(ids);
  std::size_t alive = members.size();
  auto boxes = std::make_unique<PieceBoxes>(pieces_, members);
  std::size_t boxed = members.size();
  const auto live = [&](int q) { return alive_[q] != 0; };
  int head = -1, last = -1, last_side = 0;
  int chosen = -1;  // the splitter of the full partition that ends the chain, if any
  // The next chain link hangs on the side of the last node opposite to its thin side.
  const auto link = [&](int index) {
    if (last < 0) {
      head = index;
    } else if (last_side > 0) {
      nodes_[last].back = index;
    } else {
      nodes_[last].front = index;
    }
  };
  struct Tally {
    int id;
    SignedPlane plane;
    long pos, neg, split;
  };
  std::vector<Tally> tallies;
  // A piece leaves (sign -1) or joins (+1) the pool: every kept tally follows.
  const auto retally = [&](int q, long sign) {
    for (Tally& t : tallies) {
      if (t.id == q) continue;
      long pos = 0, neg = 0, split = 0;
      boxes->Classify(t.plane, pieces_[t.id].plane, q, &pos, &neg, &split);
      t.pos += sign * pos;
      t.neg += sign * neg;
      t.split += sign * split;
    }
  };
  while (alive > kSmall) {
    const std::size_t thin_limit = std::max(kSmall, alive / 16);
    // Candidates: the first live piece at or after each of kCandidates evenly spaced places.
    std::vector<int> candidates;
    const std::size_t step = std::max<std::size_t>(1, members.size() / kCandidates);
    for (std::size_t c = 0; c < members.size() && candidates.size() < kCandidates; c += step) {
      std::size_t at = c;
      while (at < members.size() && !alive_[members[at]]) ++at;
      if (at < members.size() &&
          std::find(candidates.begin(), candidates.end(), members[at]) == candidates.end()) {
        candidates.push_back(members[at]);
      }
    }
    // Tallies are kept from round to round and updated with the pieces that leave or join the
    // pool, so that only a new candidate is tallied through the boxes.
    std::vector<Tally> next_tallies;
    for (int id : candidates) {
      const auto it =
          std::find_if(tallies.begin(), tallies.end(), [&](const Tally& t) { return t.id == id; });
      if (it != tallies.end()) {
        next_tallies.push_back(*it);
        continue;
      }
      const ScenePolygon& p = pieces_[id];
      const SignedPlane plane(p.plane);
      Tally t{id, plane, 0, 0, 0};
      boxes->Tally(plane, id, p.plane, live, &t.pos, &t.neg, &t.split);
      for (std::size_t k = boxed; k < members.size(); ++k) {
        const int q = members[k];
        if (q != id && alive_[q]) boxes->Classify(plane, p.plane, q, &t.pos, &t.neg, &t.split);
      }
      next_tallies.push_back(t);
    }
    tallies = std::move(next_tallies);
    long best_cost = -1;
    int best = -1, best_side = 0;
    for (const Tally& t : tallies) {
      const long cost = 8 * t.split + std::abs(t.pos - t.neg);
      if (best_cost < 0 || cost < best_cost) {
        best_cost = cost;
        best = t.id;
        // Pieces strictly on the positive side: pos; on the negative side: neg + split.
        const long front = t.pos, back = t.neg + t.split;
        best_side =
            std::min(front, back) > static_cast<long>(thin_limit) ? 0 : (front <= back ? 1 : -1);
      }
    }
    if (best_side == 0) {
      chosen = best;
      break;  // a full partition below
    }
    const std::array<Vec3, 3> plane_points = pieces_[best].plane;
    const SignedPlane plane(plane_points);
    const int side = best_side;
    Node node;
    node.p0 = plane_points[0];
    node.p1 = plane_points[1];
    node.p2 = plane_points[2];
    // The pieces in the plane (Partition's rule: SamePlane, or every vertex on it) and those with
    // a vertex strictly on the thin side, in increasing id (reproducible); their boxes reach the
    // thin side or the plane.
    std::vector<int> in_plane{best}, thin;
    std::vector<int> removed_boxes;
    const auto take = [&](int q, int box) {
      if (q == best) {
        if (box >= 0) removed_boxes.push_back(box);
        return true;
      }
      bool on = false, off = false;
      for (const Vec3& v : pieces_[q].vertices) {
        const int sv = robust::ToInt(plane.Side(v)) * side;
        on |= sv > 0;
        off |= sv != 0;
      }
      if (SamePlane(plane_points, pieces_[q].plane) || !off) {
        in_plane.push_back(q);
      } else if (on) {
        thin.push_back(q);
      } else {
        return true;
      }
      if (box >= 0) removed_boxes.push_back(box);
      return true;
    };
    boxes->Visit(plane, side, false, [&](int q, int box) { return !alive_[q] || take(q, box); });
    for (std::size_t k = boxed; k < members.size(); ++k) {
      if (alive_[members[k]]) take(members[k], -1);
    }
    for (int b : removed_boxes) boxes->Remove(b);
    std::sort(in_plane.begin(), in_plane.end());
    std::sort(thin.begin(), thin.end());
    for (int q : in_plane) alive_[q] = 0;
    for (int q : thin) alive_[q] = 0;
    alive -= in_plane.size() + thin.size();
    std::erase_if(tallies, [&](const Tally& t) { return !alive_[t.id]; });
    for (int q : in_plane) retally(q, -1);
    for (int q : thin) retally(q, -1);
    node.coplanar = in_plane;
    // Straddlers are split (as in Partition); their other part stays in the pool.
    std::vector<int> thin_set;
    for (int q : thin) {
      bool other = false;
      for (const Vec3& v : pieces_[q].vertices) other |= robust::ToInt(plane.Side(v)) * side < 0;
      if (!other) {
        thin_set.push_back(q);
        continue;
      }
      int front = -1, back = -1;
      SplitPiece(q, node, &front, &back);
      const int on_thin = side > 0 ? front : back, rest = side > 0 ? back : front;
      if (on_thin >= 0) thin_set.push_back(on_thin);
      if (rest >= 0) {
        if (alive_.size() < pieces_.size()) alive_.resize(pieces_.size(), 0);
        alive_[rest] = 1;
        members.push_back(rest);
        ++alive;
        retally(rest, 1);
      }
    }
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back(std::move(node));
    link(index);
    last = index;
    last_side = side;
    // The thin side's subtree (its pieces are no longer in the pool, so their marks are free).
    const int sub = Build(std::move(thin_set));
    if (side > 0) {
      nodes_[index].front = sub;
    } else {
      nodes_[index].back = sub;
    }
    // Rebuild the hierarchy when half the boxed pieces are gone or many were added.
    if (2 * alive < boxed || members.size() - boxed > std::max(kSmall, alive / 8)) {
      std::vector<int> kept;
      kept.reserve(alive);
      for (int q : members) {
        if (alive_[q]) kept.push_back(q);
      }
      members = std::move(kept);
      boxes = std::make_unique<PieceBoxes>(pieces_, members);
      boxed = members.size();
    }
  }
  // What is left of the pool, in order, marks cleared.
  std::vector<int> rest;
  rest.reserve(alive);
  for (int q : members) {
    if (alive_[q]) rest.push_back(q);
    alive_[q] = 0;
  }
  boxes.reset();
  if (chosen < 0) {
    const int tail = BuildScored(std::move(rest));
    if (last < 0) return tail;
    link(tail);
    return head;
  }
  // The best candidate has no thin side: a full partition by it.
  std::swap(rest[0], *std::find(rest.begin(), rest.end(), chosen));
  const ScenePolygon& splitter = pieces_[rest[0]];
  Node node;
  node.p0 = splitter.plane[0];
  node.p1 = splitter.plane[1];
  node.p2 = splitter.plane[2];
  node.coplanar.push_back(rest[0]);
  std::vector<int> front, back;
  Partition(node, rest, 1, &front, &back);
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  link(index);
  const int f = Build(std::move(front));
  const int b = Build(std::move(back));
  nodes_[index].front = f;
  nodes_[index].back = b;
  return last < 0 ? index : head;
}

void PolygonBsp::FrontToBack(const Vec3& x,
                             const std::function<bool(const ScenePolygon&)>& visit) const {
  Visit(root_, x, visit);
}

bool PolygonBsp::Visit(int index, const Vec3& x,
                       const std::function<bool(const ScenePolygon&)>& visit) const {
  if (index < 0) return true;
  const Node& node = nodes_[index];
  const Sign s = robust::Orient(node.p0, node.p1, node.p2, x);
  const int near = s == Sign::Negative ? node.back : node.front;
  const int far = s == Sign::Negative ? node.front : node.back;
  if (!Visit(near, x, visit)) return false;
  for (int id : node.coplanar) {
    if (!visit(pieces_[id])) return false;
  }
  return Visit(far, x, visit);
}

}  // namespace nusselt::hemisphere
