// hemisphere/src/polygon_bsp.cc
#include "nusselt/hemisphere/polygon_bsp.h"

#include <algorithm>
#include <cmath>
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

PolygonBsp::PolygonBsp(std::vector<ScenePolygon> polygons) {
  std::vector<int> ids;
  for (ScenePolygon& p : polygons) {
    if (p.vertices.size() < 3) continue;
    const std::optional<std::size_t> t = PlaneTriple(p.vertices);
    if (!t) continue;
    p.plane = {p.vertices[0], p.vertices[*t], p.vertices[*t + 1]};
    ids.push_back(static_cast<int>(pieces_.size()));
    pieces_.push_back(std::move(p));
  }
  root_ = Build(std::move(ids));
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

int PolygonBsp::Build(std::vector<int> ids) {
  if (ids.empty()) return -1;
  // Splitter: among up to kCandidates polygons spread over the list, the one whose plane splits
  // the fewest others, then balances best (a deterministic choice: the build is reproducible).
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
  for (std::size_t k = 1; k < ids.size(); ++k) {
    const int id = ids[k];
    // In the plane: a piece of the same face, or of a face whose exact plane is the same. Decided
    // on the face planes, not on the piece's vertices: a piece cut by another plane earlier has
    // rounded crossing points a few ulps off its plane, which classified it as in front of or
    // behind a coplanar splitter, so that which of two overlapping coplanar faces showed
    // depended on the input order instead of on the rank (found by the fuzz campaign: 7e-4 of
    // the hemisphere moving between two coplanar triangles).
    if (SamePlane(splitter.plane, pieces_[id].plane)) {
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
      front.push_back(id);
    } else if (!pos) {
      back.push_back(id);
    } else {
      // Split by the base plane (SplitByPlane, polygon_bsp.h).
      ++splits_;
      PlaneSplit split = SplitByPlane(v, node.p0, node.p1, node.p2);
      std::vector<Vec3>& pv = split.front;
      std::vector<Vec3>& nv = split.back;
      const int pid = static_cast<int>(pieces_.size());
      pieces_.push_back(ScenePolygon{pv, pieces_[id].id, pieces_[id].rank, pieces_[id].plane});
      pieces_.push_back(ScenePolygon{nv, pieces_[id].id, pieces_[id].rank, pieces_[id].plane});
      // Rounded crossing points may make a piece degenerate; such pieces are dropped. They may
      // also make it non-planar or non-convex by a few ulps: see Decompose().
      if (PlaneTriple(pieces_[pid].vertices)) front.push_back(pid);
      if (PlaneTriple(pieces_[pid + 1].vertices)) back.push_back(pid + 1);
    }
  }
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  const int f = Build(std::move(front));
  const int b = Build(std::move(back));
  nodes_[index].front = f;
  nodes_[index].back = b;
  return index;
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
