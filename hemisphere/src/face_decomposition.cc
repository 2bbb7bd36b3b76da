// hemisphere/src/face_decomposition.cc
#include "nusselt/hemisphere/face_decomposition.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <utility>

#include "nusselt/robust/error.h"

namespace nusselt::hemisphere {
namespace {

using robust::Sign;
using Triangle = std::array<std::size_t, 3>;

// Exact sign of ((b - a) x (c - a))[axis]: the 2D orientation of a, b, c projected along `axis`
// onto the plane of the other two coordinates (u, w) = (axis + 1, axis + 2) mod 3. The axis
// component of the cross product does not involve the axis coordinates, so they are zeroed and
// the fourth point lifted by exactly 1: Orient(pa, pb, pc, pa + e_axis) = det(pb - pa, pc - pa,
// e_axis) = ((pb - pa) x (pc - pa))[axis].
Sign Orient2(const Vec3& a, const Vec3& b, const Vec3& c, int axis) {
  Vec3 pa = a, pb = b, pc = c;
  pa[axis] = pb[axis] = pc[axis] = 0.0;
  Vec3 lifted = pa;
  lifted[axis] = 1.0;
  return robust::Orient(pa, pb, pc, lifted);
}

// Exact: (b - a) x (c - a) != 0 (some component's 2D orientation is nonzero).
bool NotCollinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  for (int axis = 0; axis < 3; ++axis) {
    if (Orient2(a, b, c, axis) != Sign::Zero) return true;
  }
  return false;
}

void CheckFinite(std::span<const Vec3> v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!robust::IsFinite(v[i])) {
      throw Error(ErrorCode::kNonFiniteInput,
                  "face vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
}

// The face after dropping consecutive repeats, with its exact classification.
struct Prepared {
  std::vector<std::size_t> idx;  // indices into v, no two consecutive (cyclically) equal
  bool degenerate = true;
  bool planar = false;
  int axis = 2;  // dropped axis of the projection plane
};

Prepared Prepare(std::span<const Vec3> v) {
  CheckFinite(v);
  Prepared p;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (p.idx.empty() || v[i] != v[p.idx.back()]) p.idx.push_back(i);
  }
  while (p.idx.size() > 1 && v[p.idx.front()] == v[p.idx.back()]) p.idx.pop_back();
  if (p.idx.size() < 3) return p;
  const Vec3& a = v[p.idx[0]];
  const Vec3& b = v[p.idx[1]];  // != a
  std::size_t c = v.size();
  for (std::size_t k = 2; k < p.idx.size() && c == v.size(); ++k) {
    if (NotCollinear(a, b, v[p.idx[k]])) c = p.idx[k];
  }
  if (c == v.size()) return p;  // all vertices collinear
  p.degenerate = false;
  p.planar = true;
  for (std::size_t k : p.idx) {
    if (robust::Orient(a, b, v[c], v[k]) != Sign::Zero) {
      p.planar = false;
      break;
    }
  }
  // Newell normal (rounded; it only orders the candidate axes), as a fan from a. The edge vectors
  // are scaled by a common power of two first, so that products of tiny edges cannot underflow to
  // a zero normal, which would project a thin face edge-on (pinned by
  // verify/regressions/near-scale-ulps-not-simple.json).
  double big = 0.0;
  for (std::size_t k : p.idx) {
    const Vec3 e = v[k] - a;
    big = std::fmax(big, std::fmax(std::fabs(e.x), std::fmax(std::fabs(e.y), std::fabs(e.z))));
  }
  int scale = 0;
  if (big > 0.0 && std::isfinite(big)) std::frexp(big, &scale);
  const auto scaled = [&](const Vec3& e) {
    return Vec3(std::ldexp(e.x, -scale), std::ldexp(e.y, -scale), std::ldexp(e.z, -scale));
  };
  Vec3 n(0.0);
  for (std::size_t k = 1; k + 1 < p.idx.size(); ++k) {
    const Vec3 e1 = scaled(v[p.idx[k]] - a), e2 = scaled(v[p.idx[k + 1]] - a);
    n += Vec3(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x);
  }
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(),
                   [&](int i, int j) { return std::fabs(n[i]) > std::fabs(n[j]); });
  // The first axis along which the reference triple does not project to a line: for a planar
  // face every triple then projects without degeneracy. One exists since a, b, c are not
  // collinear.
  for (int axis : order) {
    if (Orient2(a, b, v[c], axis) != Sign::Zero) {
      p.axis = axis;
      break;
    }
  }
  return p;
}

bool HasRepeatedVertex(std::span<const Vec3> v, const std::vector<std::size_t>& idx) {
  std::vector<Vec3> s;
  s.reserve(idx.size());
  for (std::size_t k : idx) s.push_back(v[k]);
  const auto less = [](const Vec3& a, const Vec3& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
  };
  std::sort(s.begin(), s.end(), less);
  return std::adjacent_find(s.begin(), s.end()) != s.end();
}

// Exact convexity of a planar, non-degenerate prepared face: no repeated vertex, and all vertices
// on one side (or on the line) of every edge.
bool IsConvex(std::span<const Vec3> v, const Prepared& p) {
  if (p.degenerate || !p.planar) return false;
  const std::size_t m = p.idx.size();
  if (m == 3) return true;
  if (HasRepeatedVertex(v, p.idx)) return false;
  Sign side = Sign::Zero;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3& a = v[p.idx[i]];
    const Vec3& b = v[p.idx[(i + 1) % m]];
    for (std::size_t j = 0; j < m; ++j) {
      if (j == i || j == (i + 1) % m) continue;
      const Sign t = Orient2(a, b, v[p.idx[j]], p.axis);
      if (t == Sign::Zero) continue;
      if (side == Sign::Zero) {
        side = t;
      } else if (t != side) {
        return false;
      }
    }
  }
  return side != Sign::Zero;
}

// Closed segments ab and cd of the projection touch or cross (exact).
bool SegmentsTouch(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int axis) {
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  const auto within = [&](const Vec3& p, const Vec3& q, const Vec3& r) {  // r in box(p, q)
    return std::min(p[u], q[u]) <= r[u] && r[u] <= std::max(p[u], q[u]) &&
           std::min(p[w], q[w]) <= r[w] && r[w] <= std::max(p[w], q[w]);
  };
  const Sign o1 = Orient2(a, b, c, axis), o2 = Orient2(a, b, d, axis);
  const Sign o3 = Orient2(c, d, a, axis), o4 = Orient2(c, d, b, axis);
  if (o1 * o2 == Sign::Negative && o3 * o4 == Sign::Negative) return true;
  return (o1 == Sign::Zero && within(a, b, c)) || (o2 == Sign::Zero && within(a, b, d)) ||
         (o3 == Sign::Zero && within(c, d, a)) || (o4 == Sign::Zero && within(c, d, b));
}

// Throws kDegenerateInput unless the projected closed polyline idx is simple: non-adjacent edges
// share no point (adjacent edges never overlap here: zero turns were removed before).
void CheckSimple(std::span<const Vec3> v, const std::vector<std::size_t>& idx, int axis) {
  const std::size_t m = idx.size();
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 2; j < m; ++j) {
      if (i == 0 && j == m - 1) continue;  // adjacent through the wrap-around
      if (SegmentsTouch(v[idx[i]], v[idx[(i + 1) % m]], v[idx[j]], v[idx[(j + 1) % m]], axis)) {
        throw Error(ErrorCode::kDegenerateInput,
                    "the face is not a simple polygon: its edges from vertex " +
                        std::to_string(idx[i]) + " and from vertex " + std::to_string(idx[j]) +
                        " touch or cross");
      }
    }
  }
}

struct Triangulation {
  std::vector<Triangle> triangles;  // in the face's vertex order
  Sign orientation = Sign::Zero;    // of the projected face
};

Triangulation EarClip(std::span<const Vec3> v, const Prepared& p) {
  Triangulation out;
  if (p.degenerate) return out;
  std::vector<std::size_t> l = p.idx;
  const int axis = p.axis;
  const auto turn = [&](std::size_t a, std::size_t b, std::size_t c) {
    return Orient2(v[a], v[b], v[c], axis);
  };
  // A vertex where the projected boundary goes straight on or doubles back encloses no area in
  // the projection. Planar face: it encloses none in 3D either and is dropped. Non-planar face:
  // if it is off the line in 3D, its sliver triangle keeps the surface closed.
  const auto drop_flat = [&](std::size_t a, std::size_t b, std::size_t c) {
    if (!p.planar && NotCollinear(v[a], v[b], v[c])) out.triangles.push_back({a, b, c});
  };
  const auto prev = [&](std::size_t i) { return (i + l.size() - 1) % l.size(); };
  const auto next = [&](std::size_t i) { return (i + 1) % l.size(); };
  // Erases position i; drops a repeat that closing the gap creates.
  const auto erase = [&](std::size_t i) {
    l.erase(l.begin() + static_cast<std::ptrdiff_t>(i));
    if (l.size() >= 2) {
      const std::size_t j = i % l.size();
      if (v[l[prev(j)]] == v[l[j]]) l.erase(l.begin() + static_cast<std::ptrdiff_t>(j));
    }
  };
  for (std::size_t i = 0; l.size() >= 3 && i < l.size();) {
    const std::size_t a = l[prev(i)], b = l[i], c = l[next(i)];
    if (turn(a, b, c) == Sign::Zero) {
      drop_flat(a, b, c);
      erase(i);
      i = i > 0 ? i - 1 : 0;
    } else {
      ++i;
    }
  }
  if (l.size() < 3) return out;
  // Orientation: the lexicographically lowest projected vertex is a strictly convex corner of a
  // simple polygon (no zero turns are left).
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  std::size_t low = 0;
  for (std::size_t i = 1; i < l.size(); ++i) {
    const Vec3& q = v[l[i]];
    const Vec3& r = v[l[low]];
    if (q[u] < r[u] || (q[u] == r[u] && q[w] < r[w])) low = i;
  }
  const Sign s = turn(l[prev(low)], l[low], l[next(low)]);
  out.orientation = s;
  CheckSimple(v, l, axis);
  const auto is_ear = [&](std::size_t a, std::size_t b, std::size_t c) {
    for (std::size_t r : l) {
      if (r == a || r == b || r == c) continue;
      if (s * turn(a, b, r) != Sign::Negative && s * turn(b, c, r) != Sign::Negative &&
          s * turn(c, a, r) != Sign::Negative) {
        return false;
      }
    }
    return true;
  };
  std::size_t i = 0, misses = 0;
  while (l.size() > 3) {
    i %= l.size();
    const std::size_t a = l[prev(i)], b = l[i], c = l[next(i)];
    const Sign t = s * turn(a, b, c);
    if (t == Sign::Zero) {
      drop_flat(a, b, c);
    } else if (t == Sign::Positive && is_ear(a, b, c)) {
      out.triangles.push_back({a, b, c});
    } else {
      ++i;
      if (++misses > l.size()) {
        throw Error(ErrorCode::kDegenerateInput,
                    "the face is not a simple polygon: ear clipping found no ear");
      }
      continue;
    }
    erase(i);
    misses = 0;
    i = i > 0 ? i - 1 : 0;
  }
  if (l.size() == 3) {
    const Sign t = s * turn(l[0], l[1], l[2]);
    if (t == Sign::Positive) {
      out.triangles.push_back({l[0], l[1], l[2]});
    } else if (t == Sign::Zero) {
      drop_flat(l[0], l[1], l[2]);
    } else {
      throw Error(ErrorCode::kDegenerateInput,
                  "the face is not a simple polygon: its last triangle turns the other way");
    }
  }
  return out;
}

// Hertel–Mehlhorn: removes diagonals between two pieces whose union stays convex (checked at the
// diagonal's two endpoints, which is sufficient for two convex pieces sharing an edge).
std::vector<std::vector<std::size_t>> MergeConvex(std::span<const Vec3> v, const Triangulation& t,
                                                  int axis) {
  std::vector<std::vector<std::size_t>> pieces;
  std::map<std::pair<std::size_t, std::size_t>, int> owner;  // directed edge -> triangle
  for (const Triangle& tri : t.triangles) {
    const int id = static_cast<int>(pieces.size());
    pieces.push_back({tri[0], tri[1], tri[2]});
    for (int k = 0; k < 3; ++k) owner[{tri[k], tri[(k + 1) % 3]}] = id;
  }
  std::vector<int> parent(pieces.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const auto position = [](const std::vector<std::size_t>& poly, std::size_t a, std::size_t b) {
    for (std::size_t k = 0; k < poly.size(); ++k) {
      if (poly[k] == a && poly[(k + 1) % poly.size()] == b) return static_cast<long>(k);
    }
    return -1L;
  };
  for (const auto& [edge, piece] : owner) {
    const auto [a, b] = edge;
    if (a > b) continue;  // each diagonal once
    const auto other = owner.find({b, a});
    if (other == owner.end()) continue;  // a boundary edge
    const int ra = find(piece), rb = find(other->second);
    if (ra == rb) continue;
    const std::vector<std::size_t>& pa = pieces[ra];
    const std::vector<std::size_t>& pb = pieces[rb];
    const long ia = position(pa, a, b), ib = position(pb, b, a);
    if (ia < 0 || ib < 0) continue;
    const std::size_t na = pa.size(), nb = pb.size();
    const auto at_a = [&](long k) {
      return pa[static_cast<std::size_t>(k % long(na) + long(na)) % na];
    };
    const auto at_b = [&](long k) {
      return pb[static_cast<std::size_t>(k % long(nb) + long(nb)) % nb];
    };
    // pa: ... at_a(ia - 1), a, b, at_a(ia + 2) ...; pb: ... at_b(ib - 1), b, a, at_b(ib + 2) ...
    const bool convex_a =
        t.orientation * Orient2(v[at_a(ia - 1)], v[a], v[at_b(ib + 2)], axis) != Sign::Negative;
    const bool convex_b =
        t.orientation * Orient2(v[at_b(ib - 1)], v[b], v[at_a(ia + 2)], axis) != Sign::Negative;
    if (!convex_a || !convex_b) continue;
    std::vector<std::size_t> merged;
    merged.reserve(na + nb - 2);
    for (long k = 1; k <= long(na); ++k) merged.push_back(at_a(ia + k));  // b .. a
    for (long k = 2; k < long(nb); ++k) merged.push_back(at_b(ib + k));   // after a .. before b
    pieces[ra] = std::move(merged);
    pieces[rb].clear();
    parent[rb] = ra;
  }
  std::vector<std::vector<std::size_t>> out;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (find(static_cast<int>(k)) == static_cast<int>(k)) out.push_back(std::move(pieces[k]));
  }
  return out;
}

}  // namespace

FaceShape AnalyzeFace(std::span<const Vec3> v) {
  const Prepared p = Prepare(v);
  FaceShape s;
  s.degenerate = p.degenerate;
  s.planar = !p.degenerate && p.planar;
  s.convex = IsConvex(v, p);
  return s;
}

std::vector<std::array<std::size_t, 3>> TriangulateFace(std::span<const Vec3> v) {
  return EarClip(v, Prepare(v)).triangles;
}

std::vector<std::vector<Vec3>> ConvexPieces(std::span<const Vec3> v) {
  const Prepared p = Prepare(v);
  std::vector<std::vector<Vec3>> out;
  if (p.degenerate) return out;
  const auto gather = [&](const std::vector<std::size_t>& idx) {
    std::vector<Vec3> piece;
    piece.reserve(idx.size());
    for (std::size_t k : idx) piece.push_back(v[k]);
    return piece;
  };
  if (IsConvex(v, p)) {
    out.push_back(gather(p.idx));
    return out;
  }
  const Triangulation t = EarClip(v, p);
  if (p.planar) {
    for (const std::vector<std::size_t>& piece : MergeConvex(v, t, p.axis)) {
      out.push_back(gather(piece));
    }
  } else {
    for (const Triangle& tri : t.triangles) out.push_back({v[tri[0]], v[tri[1]], v[tri[2]]});
  }
  return out;
}

}  // namespace nusselt::hemisphere
