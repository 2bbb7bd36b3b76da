// localpass/src/raycast.cc — the BVH and the watertight ray–triangle test (raycast.h).
#include "nusselt/localpass/raycast.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <string>
#include <utility>

#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/robust/error.h"
#include "nusselt/robust/predicates.h"

namespace nusselt::localpass {

// The ray in the sheared frame of Woop, Benthin and Wald: axis kz carries the largest direction
// component; (sx, sy, sz) shear and scale the ray onto +z.
struct RayFrame {
  Vec3 o, d, inv_d;
  int kx, ky, kz;
  double sx, sy, sz;
};

struct Raycaster::Candidate {
  double t = 0.0;
  int face = 0;
  std::size_t triangle = 0;
  double b0 = 0.0, b1 = 0.0, b2 = 0.0;  // barycentrics of v[0], v[1], v[2]
};

namespace {

// Relative slack of the coplanar rule (raycast.h, "Coplanar faces"): a hit with rounded t below
// Reach(t_best) is kept for the rule, and nodes entered before it are still visited.
constexpr double kCoplanarSlack = 0x1p-20;

double Reach(double t) { return t + kCoplanarSlack * std::fabs(t); }

}  // namespace

// The hits of one ray seen so far: the nearest (lower t, then lower face, then lower triangle)
// and every hit with t < Reach(nearest t), among them the nearest itself. Both are functions of
// the set of triangles offered, whatever their order, so the BVH and the brute-force loop agree.
// The near hits live in a small inline buffer (a ray rarely has more than a few) and overflow
// into a vector.
struct Raycaster::Search {
  static constexpr std::size_t kInline = 8;
  Candidate best;
  bool found = false;
  std::array<Candidate, kInline> few;
  std::size_t count = 0;  // entries of `few` in use
  std::vector<Candidate> more;

  // t beyond which no hit can change the answer.
  double Limit(double tmax) const { return found ? std::min(tmax, Reach(best.t)) : tmax; }

  void Offer(const Candidate& c) {
    if (found && !(c.t < Reach(best.t))) return;
    if (count < kInline) {
      few[count++] = c;
    } else {
      more.push_back(c);
    }
    const bool beats = !found || (c.t != best.t         ? c.t < best.t
                                  : c.face != best.face ? c.face < best.face
                                                        : c.triangle < best.triangle);
    if (!beats) return;
    best = c;
    found = true;
    const auto out = [&](const Candidate& e) { return !(e.t < Reach(best.t)); };
    count = static_cast<std::size_t>(std::remove_if(few.begin(), few.begin() + count, out) -
                                     few.begin());
    std::erase_if(more, out);
  }

  template <typename F>
  void ForEachNear(F&& f) const {
    for (std::size_t k = 0; k < count; ++k) f(few[k]);
    for (const Candidate& e : more) f(e);
  }
};

namespace {

bool Finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

constexpr int kBins = 12;
constexpr std::size_t kLeafSize = 4;

double HalfArea(const Vec3& lo, const Vec3& hi) {
  const Vec3 e = hi - lo;
  if (e.x < 0.0 || e.y < 0.0 || e.z < 0.0) return 0.0;
  return e.x * e.y + e.y * e.z + e.z * e.x;
}

RayFrame MakeFrame(const Vec3& o, const Vec3& d) {
  RayFrame r;
  r.o = o;
  r.d = d;
  for (int k = 0; k < 3; ++k) r.inv_d[k] = 1.0 / d[k];  // +-inf for a zero component
  const Vec3 a = glm::abs(d);
  r.kz = a.x >= a.y ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
  r.kx = (r.kz + 1) % 3;
  r.ky = (r.kx + 1) % 3;
  // Keep the triangle's winding in the sheared frame independent of the sign of d[kz].
  if (d[r.kz] < 0.0) std::swap(r.kx, r.ky);
  r.sx = d[r.kx] / d[r.kz];
  r.sy = d[r.ky] / d[r.kz];
  r.sz = 1.0 / d[r.kz];
  return r;
}

// Slab test against [lo, hi]; the exit distance is widened by 1 + 2^-50 so that rounding of the
// six divisions never rejects a box the ray touches (the boxes themselves are padded, raycast.h).
bool HitBox(const RayFrame& r, const Vec3& lo, const Vec3& hi, double tmin, double tmax,
            double* enter) {
  double t0 = tmin, t1 = tmax;
  for (int k = 0; k < 3; ++k) {
    double a = (lo[k] - r.o[k]) * r.inv_d[k];
    double b = (hi[k] - r.o[k]) * r.inv_d[k];
    if (std::isnan(a) || std::isnan(b)) {
      // d[k] = 0 with the origin on a slab plane: inside the slab iff lo <= o <= hi.
      if (r.o[k] < lo[k] || r.o[k] > hi[k]) return false;
      continue;
    }
    if (a > b) std::swap(a, b);
    b *= 1.0 + 0x1p-50;
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  *enter = t0;
  return true;
}

}  // namespace

Raycaster::Raycaster(std::span<const scene::Face> faces) {
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const std::vector<Vec3>& v = faces[k].vertices;
    for (const Vec3& p : v) {
      if (!Finite(p)) {
        std::string name = "face " + std::to_string(k);
        if (!faces[k].where.file.empty()) name += " (" + faces[k].where.ToString() + ")";
        throw Error(ErrorCode::kNonFiniteInput, "Raycaster: " + name + ": non-finite vertex");
      }
    }
    for (const std::array<std::size_t, 3>& t : hemisphere::TriangulateFace(v)) {
      triangles_.push_back(Triangle{{v[t[0]], v[t[1]], v[t[2]]}, static_cast<int>(k)});
    }
  }
  stats_.triangles = triangles_.size();
  if (triangles_.empty()) return;
  // Padding of every box (raycast.h): 2^-30 of the largest extent or coordinate magnitude.
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const Triangle& t : triangles_) {
    for (const Vec3& p : t.v) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  }
  const double scale =
      std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z, std::fabs(lo.x), std::fabs(lo.y),
                std::fabs(lo.z), std::fabs(hi.x), std::fabs(hi.y), std::fabs(hi.z)});
  pad_ = scale * 0x1p-30;
  nodes_.reserve(2 * triangles_.size());
  Build(0, triangles_.size(), 1);
  stats_.nodes = nodes_.size();
}

int Raycaster::Build(std::size_t begin, std::size_t end, int depth) {
  stats_.depth = std::max(stats_.depth, depth);
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{});
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  Vec3 clo = lo, chi = hi;  // centroid bounds
  for (std::size_t i = begin; i < end; ++i) {
    const Triangle& t = triangles_[i];
    for (const Vec3& p : t.v) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const Vec3 c = (t.v[0] + t.v[1] + t.v[2]) / 3.0;
    clo = glm::min(clo, c);
    chi = glm::max(chi, c);
  }
  nodes_[index].lo = lo - Vec3(pad_);
  nodes_[index].hi = hi + Vec3(pad_);
  const std::size_t n = end - begin;
  const auto make_leaf = [&] {
    nodes_[index].first = static_cast<int>(begin);
    nodes_[index].count = static_cast<int>(n);
    ++stats_.leaves;
    return index;
  };
  if (n <= kLeafSize) return make_leaf();

  // Binned SAH: for each axis, kBins bins of the centroid range; the cost of a split after bin
  // b is area(left) * count(left) + area(right) * count(right) (traversal cost 1 per triangle
  // relative to one node visit, the usual constant).
  int best_axis = -1, best_split = 0;
  double best_cost = HalfArea(lo, hi) * static_cast<double>(n);  // cost of a leaf
  const auto bin_of = [&](const Triangle& t, int axis) {
    const double c = (t.v[0][axis] + t.v[1][axis] + t.v[2][axis]) / 3.0;
    const double extent = chi[axis] - clo[axis];
    int b = static_cast<int>((c - clo[axis]) / extent * kBins);
    return std::clamp(b, 0, kBins - 1);
  };
  for (int axis = 0; axis < 3; ++axis) {
    if (!(chi[axis] > clo[axis])) continue;
    std::array<Vec3, kBins> blo, bhi;
    std::array<std::size_t, kBins> count{};
    blo.fill(Vec3(std::numeric_limits<double>::infinity()));
    bhi.fill(Vec3(-std::numeric_limits<double>::infinity()));
    for (std::size_t i = begin; i < end; ++i) {
      const int b = bin_of(triangles_[i], axis);
      ++count[b];
      for (const Vec3& p : triangles_[i].v) {
        blo[b] = glm::min(blo[b], p);
        bhi[b] = glm::max(bhi[b], p);
      }
    }
    // Sweep from the right for the suffix areas, then from the left.
    std::array<double, kBins> right_area{};
    std::array<std::size_t, kBins> right_count{};
    Vec3 rlo(std::numeric_limits<double>::infinity()), rhi(-rlo);
    std::size_t rc = 0;
    for (int b = kBins - 1; b > 0; --b) {
      rlo = glm::min(rlo, blo[b]);
      rhi = glm::max(rhi, bhi[b]);
      rc += count[b];
      right_area[b] = HalfArea(rlo, rhi);
      right_count[b] = rc;
    }
    Vec3 llo(std::numeric_limits<double>::infinity()), lhi(-llo);
    std::size_t lc = 0;
    for (int b = 0; b + 1 < kBins; ++b) {
      llo = glm::min(llo, blo[b]);
      lhi = glm::max(lhi, bhi[b]);
      lc += count[b];
      if (lc == 0 || right_count[b + 1] == 0) continue;
      const double cost = HalfArea(llo, lhi) * static_cast<double>(lc) +
                          right_area[b + 1] * static_cast<double>(right_count[b + 1]);
      if (cost < best_cost) {
        best_cost = cost;
        best_axis = axis;
        best_split = b;
      }
    }
  }
  if (best_axis < 0) {
    // No split pays (or all centroids coincide). Large leaves are split in the middle of the
    // triangle order so that traversal stays logarithmic.
    if (n <= 4 * kLeafSize) return make_leaf();
    best_axis = -1;
  }
  std::size_t mid;
  if (best_axis >= 0) {
    const auto it =
        std::partition(triangles_.begin() + static_cast<std::ptrdiff_t>(begin),
                       triangles_.begin() + static_cast<std::ptrdiff_t>(end),
                       [&](const Triangle& t) { return bin_of(t, best_axis) <= best_split; });
    mid = static_cast<std::size_t>(it - triangles_.begin());
  } else {
    mid = begin + n / 2;
  }
  const Vec3 extent = chi - clo;
  nodes_[index].axis = best_axis >= 0 ? best_axis
                                      : (extent.x >= extent.y ? (extent.x >= extent.z ? 0 : 2)
                                                              : (extent.y >= extent.z ? 1 : 2));
  nodes_[index].count = 0;
  Build(begin, mid, depth + 1);
  const int second = Build(mid, end, depth + 1);
  nodes_[index].first = second;
  return index;
}

bool Raycaster::HitTriangle(std::size_t i, const RayFrame& r, double tmin, double tmax,
                            Candidate* hit) const {
  const Triangle& tri = triangles_[i];
  const Vec3 a = tri.v[0] - r.o, b = tri.v[1] - r.o, c = tri.v[2] - r.o;
  const double ax = a[r.kx] - r.sx * a[r.kz], ay = a[r.ky] - r.sy * a[r.kz];
  const double bx = b[r.kx] - r.sx * b[r.kz], by = b[r.ky] - r.sy * b[r.kz];
  const double cx = c[r.kx] - r.sx * c[r.kz], cy = c[r.ky] - r.sy * c[r.kz];
  // Edge functions: u for edge bc, v for ca, w for ab (each the same two products in every
  // triangle sharing the edge, raycast.h).
  const double u = cx * by - cy * bx;
  const double v = ax * cy - ay * cx;
  const double w = bx * ay - by * ax;
  if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
  const double det = u + v + w;
  if (det == 0.0) return false;  // the ray lies in the triangle's plane
  const double az = r.sz * a[r.kz], bz = r.sz * b[r.kz], cz = r.sz * c[r.kz];
  const double t = (u * az + v * bz + w * cz) / det;
  if (!(t > tmin) || !(t < tmax)) return false;
  hit->t = t;
  hit->face = tri.face;
  hit->triangle = i;
  hit->b0 = u / det;
  hit->b1 = v / det;
  hit->b2 = w / det;
  return true;
}

bool Raycaster::Coplanar(std::size_t i, std::size_t j) const {
  const std::array<Vec3, 3>& p = triangles_[i].v;
  const std::array<Vec3, 3>& q = triangles_[j].v;
  for (const Vec3& x : p) {
    if (robust::Orient(x, q[0], q[1], q[2]) != robust::Sign::Zero) return false;
  }
  for (const Vec3& x : q) {
    if (robust::Orient(x, p[0], p[1], p[2]) != robust::Sign::Zero) return false;
  }
  return true;
}

namespace {

// The hit point is interpolated in doubles, so it can land a few ulps beyond the face's plane, on
// the side away from the ray's origin; the exact hemisphere pipeline would then see the scene from
// behind that face (in a closed room: from outside it, H = 0). Decided exactly: while x lies
// strictly on the other side of the plane of (a, b, c) than the origin, x moves towards the origin
// by doubling fractions of the distance (from 2^-53), so it ends on the plane or in front of it by
// a few ulps. An origin on the plane (an edge-on ray) leaves x as it is.
void KeepOnTheOriginsSide(const Vec3& origin, const Vec3& a, const Vec3& b, const Vec3& c,
                          Vec3* x) {
  const robust::Sign o = robust::Orient(origin, a, b, c);
  if (o == robust::Sign::Zero) return;
  const Vec3 back = origin - *x;
  for (double f = 0x1p-53; f < 0x1p-10; f *= 2.0) {
    if (robust::Orient(*x, a, b, c) != -o) return;
    *x += back * f;
  }
}

}  // namespace

std::optional<Hit> Raycaster::Finish(const Vec3& origin, const Vec3& direction,
                                     const Search& search) const {
  if (!search.found) return std::nullopt;
  // The coplanar rule (raycast.h): among the hits within the slack whose triangles lie exactly in
  // the nearest hit's plane, the lowest face wins, then its lowest t, then its lowest triangle.
  // Hits of the nearest face itself or of higher faces cannot win, so only lower faces are tested
  // (by exact predicates, which cost something only for them).
  const Candidate& nearest = search.best;
  const Candidate* win = &nearest;
  search.ForEachNear([&](const Candidate& e) {
    if (e.face >= nearest.face || !(e.t < Reach(nearest.t))) return;
    const bool lower = e.face != win->face ? e.face < win->face
                       : e.t != win->t     ? e.t < win->t
                                           : e.triangle < win->triangle;
    if (lower && Coplanar(e.triangle, nearest.triangle)) win = &e;
  });
  const Triangle& tri = triangles_[win->triangle];
  Hit h;
  h.face = win->face;
  h.t = win->t;
  h.x = win->b0 * tri.v[0] + win->b1 * tri.v[1] + win->b2 * tri.v[2];
  h.normal = glm::normalize(glm::cross(tri.v[1] - tri.v[0], tri.v[2] - tri.v[0]));
  h.front = glm::dot(direction, h.normal) < 0.0;
  KeepOnTheOriginsSide(origin, tri.v[0], tri.v[1], tri.v[2], &h.x);
  return h;
}

namespace {

void CheckRay(const Vec3& o, const Vec3& d) {
  if (!Finite(o) || !Finite(d)) {
    throw Error(ErrorCode::kNonFiniteInput, "Raycaster: non-finite ray origin or direction");
  }
  if (d.x == 0.0 && d.y == 0.0 && d.z == 0.0) {
    throw Error(ErrorCode::kDegenerateInput, "Raycaster: zero ray direction");
  }
}

}  // namespace

std::optional<Hit> Raycaster::Intersect(const Vec3& origin, const Vec3& direction, double tmin,
                                        double tmax) const {
  CheckRay(origin, direction);
  if (nodes_.empty()) return std::nullopt;
  Search search;
  Candidate hit;
  const RayFrame r = MakeFrame(origin, direction);
  // Explicit stack of node indices (a vector: the depth of a SAH tree has no useful bound).
  std::vector<int> stack;
  stack.reserve(64);
  stack.push_back(0);
  while (!stack.empty()) {
    const Node& node = nodes_[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    double enter = 0.0;
    // Pruned at Limit, not at the best t: a coplanar triangle of a lower face whose rounded t is
    // a little beyond the best one must still be seen (raycast.h, "Coplanar faces").
    if (!HitBox(r, node.lo, node.hi, tmin, search.Limit(tmax), &enter)) continue;
    if (node.count > 0) {
      for (int k = 0; k < node.count; ++k) {
        if (HitTriangle(static_cast<std::size_t>(node.first + k), r, tmin, tmax, &hit)) {
          search.Offer(hit);
        }
      }
      continue;
    }
    const int self = static_cast<int>(&node - nodes_.data());
    const int near = self + 1, far = node.first;
    // Push the far child first so the near one is visited first.
    if (direction[node.axis] >= 0.0) {
      stack.push_back(far);
      stack.push_back(near);
    } else {
      stack.push_back(near);
      stack.push_back(far);
    }
  }
  return Finish(origin, direction, search);
}

std::optional<Hit> Raycaster::IntersectBruteForce(const Vec3& origin, const Vec3& direction,
                                                  double tmin, double tmax) const {
  CheckRay(origin, direction);
  Search search;
  Candidate hit;
  const RayFrame r = MakeFrame(origin, direction);
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    if (HitTriangle(i, r, tmin, tmax, &hit)) search.Offer(hit);
  }
  return Finish(origin, direction, search);
}

}  // namespace nusselt::localpass
