// octree/src/octree.cc — patching, the energy octree build (eq. 5, 6), conforming, traversal.
#include "nusselt/octree/octree.h"

#include <algorithm>
#include <array>

#include <cmath>
#include <glm/common.hpp>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/robust/error.h"

namespace nusselt::octree {
namespace {

// A vertex of a polygon being cut, with the line of original face vertices it lies on: a == b
// >= 0 is original vertex a; a < b: on the segment between original vertices a and b (an edge or
// a diagonal of the convex decomposition); a = -1: inside the face (on cut lines only).
struct WVertex {
  Vec3 p;
  int a = -1, b = -1;
};

struct WPolygon {
  std::vector<WVertex> v;
  int face = -1;
  std::array<Vec3, 3> plane{};  // Patch::plane: of the convex piece of the face it was cut from
  int source = -1;  // Rebuilt: the patch of the previous octree it lies in (-1: not known yet)
};

bool LexLess(const Vec3& u, const Vec3& w) {
  if (u.x != w.x) return u.x < w.x;
  if (u.y != w.y) return u.y < w.y;
  return u.z < w.z;
}

// Exact: (b - a) x (c - a) != 0. Each component of the cross product is the 2D orientation of the
// projection onto a coordinate plane: Orient of the projected points and the first one lifted by
// 1 along the dropped axis (an exact offset, so the determinant is the 2D one).
bool NotCollinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 pa = a, pb = b, pc = c;
    pa[axis] = pb[axis] = pc[axis] = 0.0;
    Vec3 lifted = pa;
    lifted[axis] = 1.0;
    if (robust::Orient(pa, pb, pc, lifted) != robust::Sign::Zero) return true;
  }
  return false;
}

// The line two vertices share (see WVertex), or {-1, -1}.
std::pair<int, int> CommonLine(const WVertex& u, const WVertex& w) {
  if (u.a < 0 || w.a < 0) return {-1, -1};
  const bool uv = u.a == u.b, wv = w.a == w.b;
  if (uv && wv) return {std::min(u.a, w.a), std::max(u.a, w.a)};
  if (uv) return (u.a == w.a || u.a == w.b) ? std::pair{w.a, w.b} : std::pair{-1, -1};
  if (wv) return (w.a == u.a || w.a == u.b) ? std::pair{u.a, u.b} : std::pair{-1, -1};
  return (u.a == w.a && u.b == w.b) ? std::pair{u.a, u.b} : std::pair{-1, -1};
}

// The crossing of segment (u, w) (strictly on opposite sides of x_k = c) with the plane: exact
// on the plane, the other coordinates interpolated between the two ends of the ORIGINAL line
// the segment lies on (or of the segment itself inside the face), taken in lexicographic order,
// clamped to the segment's range; coordinates equal at both ends are copied. Every polygon that
// has (a piece of) the same line computes the same point.
WVertex Crossing(const WVertex& u, const WVertex& w, int k, double c,
                 std::span<const Vec3> original) {
  const auto [la, lb] = CommonLine(u, w);
  Vec3 p = u.p, q = w.p;
  if (la >= 0) {
    p = original[static_cast<std::size_t>(la)];
    q = original[static_cast<std::size_t>(lb)];
  }
  if (LexLess(q, p)) std::swap(p, q);
  const double t = (c - p[k]) / (q[k] - p[k]);
  Vec3 r;
  for (int j = 0; j < 3; ++j) {
    if (j == k) {
      r[j] = c;
    } else if (u.p[j] == w.p[j]) {
      r[j] = u.p[j];
    } else {
      const double lo = std::min(u.p[j], w.p[j]), hi = std::max(u.p[j], w.p[j]);
      r[j] = std::clamp(p[j] + t * (q[j] - p[j]), lo, hi);
    }
  }
  return WVertex{r, la, lb};
}

// Splits a convex polygon by the plane x_k = c (exact comparisons of coordinates). A part with no
// vertex strictly on its side is empty (no zero-area slivers).
void Cut(const WPolygon& in, int k, double c, std::span<const Vec3> original, WPolygon* below,
         WPolygon* above) {
  below->v.clear();
  above->v.clear();
  below->face = above->face = in.face;
  below->plane = above->plane = in.plane;
  below->source = above->source = in.source;
  const std::size_t m = in.v.size();
  bool any_below = false, any_above = false;
  for (std::size_t i = 0; i < m; ++i) {
    const WVertex& u = in.v[i];
    const WVertex& w = in.v[(i + 1) % m];
    const double su = u.p[k] - c, sw = w.p[k] - c;  // exact sign of the comparison
    if (su <= 0) below->v.push_back(u);
    if (su >= 0) above->v.push_back(u);
    any_below |= su < 0;
    any_above |= su > 0;
    if ((su < 0 && sw > 0) || (su > 0 && sw < 0)) {
      const WVertex r = Crossing(u, w, k, c, original);
      below->v.push_back(r);
      above->v.push_back(r);
    }
  }
  if (!any_below) below->v.clear();
  if (!any_above) above->v.clear();
}

// Removes consecutive repeated points (a crossing can round onto a vertex).
void DropRepeats(std::vector<WVertex>& v) {
  std::vector<WVertex> out;
  for (const WVertex& w : v) {
    if (out.empty() || out.back().p != w.p) out.push_back(w);
  }
  while (out.size() > 1 && out.front().p == out.back().p) out.pop_back();
  v = std::move(out);
}

Vec3 NewellNormal(std::span<const Vec3> v) {
  Vec3 n(0.0);
  const Vec3 o = v[0];
  for (std::size_t i = 1; i + 1 < v.size(); ++i) {
    const Vec3 a = v[i] - o, b = v[i + 1] - o;
    n += Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
  }
  return n;
}

double Length(const Vec3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void ValidateParams(const OctreeParams& p) {
  if (!std::isfinite(p.max_patch_size) || !(p.max_patch_size > 0)) {
    throw Error(ErrorCode::kBadOption,
                "max-patch-size must be a positive finite number, got " + Num(p.max_patch_size));
  }
  if (!std::isfinite(p.energy_threshold) || !(p.energy_threshold > 0)) {
    throw Error(ErrorCode::kBadOption, "energy-threshold must be a positive finite number, got " +
                                           Num(p.energy_threshold));
  }
  if (p.max_level < 0 || p.max_level > 40) {
    throw Error(ErrorCode::kBadOption,
                "max-level must be in [0, 40], got " + std::to_string(p.max_level));
  }
}

// The build, shared by Build and Rebuilt.
class OctreeBuilder {
 public:
  OctreeBuilder(std::shared_ptr<const scene::Scene> scene, const OctreeParams& params,
                const Octree* previous)
      : scene_(std::move(scene)), params_(params), previous_(previous) {}

  Octree Run() {
    ValidateParams(params_);
    const scene::Scene& sc = *scene_;
    out_.params_ = params_;
    out_.face_count_ = sc.faces.size();
    out_.scene_ = scene_;
    // The root cube.
    Vec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    double max_abs = 0.0;
    for (const scene::Face& f : sc.faces) {
      for (const Vec3& p : f.vertices) {
        if (!robust::IsFinite(p)) {
          throw Error(ErrorCode::kNonFiniteInput,
                      "face at " + f.where.ToString() + ": non-finite vertex");
        }
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
        max_abs = std::max({max_abs, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
      }
    }
    if (sc.faces.empty() || !(lo.x <= hi.x)) lo = hi = Vec3(0.0);
    // Patch lattice spacing s: the largest power of two <= max_patch_size / sqrt(3), not finer
    // than the coordinates allow (a lattice plane must be an exact double).
    const double target = params_.max_patch_size / std::sqrt(3.0);
    int es = std::ilogb(target);
    double s = std::ldexp(1.0, es);
    if (s > target) s = std::ldexp(1.0, es - 1);
    s = std::max(
        s, std::ldexp(std::max(max_abs, std::numeric_limits<double>::min() * 0x1p60), -52 + 20));
    // The root cube: origin o = floor(lo / s) * s per axis (a multiple of s, so every lattice
    // plane o + i s and every voxel plane o + j S / 2^l is a multiple of a power of two and
    // exact while the check below holds), S the smallest power of two with o + S >= hi on every
    // axis. (An origin that is a multiple of S itself cannot work for a scene on both sides of a
    // coordinate plane through 0: such a cube ends at 0.)
    Vec3 origin;
    for (int k = 0; k < 3; ++k) origin[k] = std::floor(lo[k] / s) * s;
    double reach = std::numeric_limits<double>::min() * 0x1p60;
    for (int k = 0; k < 3; ++k) reach = std::max(reach, hi[k] - origin[k]);
    int e = std::ilogb(reach);
    if (std::ldexp(1.0, e) < reach) ++e;
    double size = std::ldexp(1.0, e);
    for (int k = 0; k < 3; ++k) {
      while (origin[k] + size < hi[k]) size *= 2;  // the rounding of hi - o, at most once
    }
    // Voxels of level max_level must be lattice cells of exact doubles, far above the ulps.
    const double finest = std::ldexp(size, -params_.max_level);
    const double coord =
        std::max({max_abs, std::fabs(origin.x), std::fabs(origin.y), std::fabs(origin.z), size});
    if (finest < std::ldexp(coord, -52 + 20)) {
      throw Error(ErrorCode::kBadOption, "max-level " + std::to_string(params_.max_level) +
                                             " is beyond what the coordinates allow (voxel size " +
                                             Num(finest) + " at coordinates up to " + Num(coord) +
                                             "; at most 2^32 voxels per side)");
    }
    out_.patch_cell_ = s;
    tol_ = 64 * std::ldexp(coord, -52);

    // Faces -> convex pieces -> patches (cut at the planes of spacing s).
    std::vector<WPolygon> work;
    for (std::size_t fi = 0; fi < sc.faces.size(); ++fi) {
      const scene::Face& f = sc.faces[fi];
      std::vector<std::vector<Vec3>> pieces;
      try {
        pieces = hemisphere::ConvexPieces(f.vertices);
      } catch (const Error& err) {
        throw Error(err.code(),
                    "face " + std::to_string(fi) + " (" + f.where.ToString() + "): " + err.what());
      }
      for (const std::vector<Vec3>& piece : pieces) {
        WPolygon w;
        w.face = static_cast<int>(fi);
        // Patch::plane: the first triple v0, vi, vi+1 of the piece that is not collinear (as
        // PolygonBsp picks a ScenePolygon's, so the side rule is scene::Irradiance's). A convex
        // piece of ConvexPieces has one: it is not degenerate.
        for (std::size_t i = 1; i + 1 < piece.size(); ++i) {
          if (NotCollinear(piece[0], piece[i], piece[i + 1])) {
            w.plane = {piece[0], piece[i], piece[i + 1]};
            break;
          }
        }
        for (const Vec3& p : piece) {
          // Its index among the face's vertices (pieces use input vertices only).
          const auto it = std::find(f.vertices.begin(), f.vertices.end(), p);
          const int idx = static_cast<int>(it - f.vertices.begin());
          w.v.push_back(WVertex{p, idx, idx});
        }
        std::vector<WPolygon> parts{std::move(w)};
        for (int k = 0; k < 3; ++k) {
          std::vector<WPolygon> next;
          for (WPolygon& q : parts) CutAtLattice(std::move(q), k, origin[k], s, next);
          parts = std::move(next);
        }
        for (WPolygon& q : parts) work.push_back(std::move(q));
      }
    }
    if (previous_ != nullptr) {
      // The rebuild retraces the first build: below a leaf of the previous octree its work
      // polygons are that leaf's patches, in order.
    }
    out_.voxels_.push_back(Voxel{});
    out_.voxels_[0].lo = origin;
    out_.voxels_[0].hi = origin + Vec3(size);
    BuildNode(0, std::move(work), previous_ != nullptr ? 0 : -1);
    Conform();
    FinishPatches();
    out_.Rebound(BoundsOfPatches());
    BuildLeafScenes();
    return std::move(out_);
  }

 private:
  // Cuts q at every plane origin + i s of axis k strictly inside its range.
  void CutAtLattice(WPolygon q, int k, double origin, double s, std::vector<WPolygon>& out) {
    double lo = q.v[0].p[k], hi = lo;
    for (const WVertex& w : q.v) {
      lo = std::min(lo, w.p[k]);
      hi = std::max(hi, w.p[k]);
    }
    double i = std::floor((lo - origin) / s) + 1;
    const std::span<const Vec3> orig = scene_->faces[static_cast<std::size_t>(q.face)].vertices;
    while (true) {
      const double c = origin + i * s;
      if (!(c < hi)) break;
      if (c > lo) {
        WPolygon below, above;
        Cut(q, k, c, orig, &below, &above);
        DropRepeats(below.v);
        DropRepeats(above.v);
        if (below.v.size() >= 3) out.push_back(std::move(below));
        if (above.v.size() < 3) return;
        q = std::move(above);
      }
      i += 1;
    }
    out.push_back(std::move(q));
  }

  // B of a work polygon during the build: the previous octree's patch once known, else the
  // emission of its face.
  SideRadiosity WorkRadiosity(const WPolygon& w) const {
    if (w.source >= 0) return previous_->patches()[static_cast<std::size_t>(w.source)].radiosity;
    const scene::Face& f = scene_->faces[static_cast<std::size_t>(w.face)];
    return SideRadiosity{scene_->Emission(f), Vec3(0.0)};
  }

  void BuildNode(int node, std::vector<WPolygon> work, int prev) {
    const Voxel box = out_.voxels_[static_cast<std::size_t>(node)];
    bool prev_leaf = false;
    if (prev >= 0) {
      const Voxel& pv = previous_->voxels()[static_cast<std::size_t>(prev)];
      if (pv.leaf()) {
        prev_leaf = true;
        // The same cuts as the previous build: the same polygons, in the same order.
        if (pv.patches.size() != work.size()) {
          throw Error(ErrorCode::kPrecondition,
                      "Octree::Rebuilt: the rebuild did not retrace "
                      "the build (patch counts differ in a voxel)");
        }
        for (std::size_t i = 0; i < work.size(); ++i) work[i].source = pv.patches[i];
      }
    }
    Vec3 bmax(0.0);
    for (const WPolygon& w : work) {
      const SideRadiosity r = WorkRadiosity(w);
      bmax = glm::max(bmax, glm::max(r.front, r.back));
    }
    const double diagonal = Length(box.hi - box.lo);
    bool leaf = work.empty() || box.level >= params_.max_level ||
                MaxChannel(bmax) * diagonal < params_.energy_threshold;  // eq. 6
    if (prev >= 0 && !prev_leaf) leaf = false;  // retrace the previous subdivision
    if (leaf) {
      std::vector<int>& ids = out_.voxels_[static_cast<std::size_t>(node)].patches;
      for (WPolygon& w : work) {
        ids.push_back(static_cast<int>(work_patches_.size()));
        work_patches_.push_back(std::move(w));
      }
      return;
    }
    const Vec3 mid = box.centre();
    std::array<std::vector<WPolygon>, 8> parts;
    for (WPolygon& w : work) {
      std::vector<WPolygon> pieces{std::move(w)};
      for (int k = 0; k < 3; ++k) {
        std::vector<WPolygon> next;
        const std::span<const Vec3> orig =
            scene_->faces[static_cast<std::size_t>(pieces[0].face)].vertices;
        for (WPolygon& q : pieces) {
          bool below = false, above = false;
          for (const WVertex& v : q.v) {
            below |= v.p[k] < mid[k];
            above |= v.p[k] > mid[k];
          }
          if (below && above) {
            WPolygon b, a;
            Cut(q, k, mid[k], orig, &b, &a);
            DropRepeats(b.v);
            DropRepeats(a.v);
            if (b.v.size() >= 3) next.push_back(std::move(b));
            if (a.v.size() >= 3) next.push_back(std::move(a));
          } else {
            next.push_back(std::move(q));
          }
        }
        pieces = std::move(next);
      }
      for (WPolygon& q : pieces) {
        int octant = 0;
        for (int k = 0; k < 3; ++k) {
          for (const WVertex& v : q.v) {
            if (v.p[k] > mid[k]) {
              octant |= 1 << k;
              break;
            }
          }
        }
        parts[static_cast<std::size_t>(octant)].push_back(std::move(q));
      }
    }
    for (int c = 0; c < 8; ++c) {
      Voxel child;
      child.level = box.level + 1;
      child.parent = node;
      for (int k = 0; k < 3; ++k) {
        const bool up = (c >> k) & 1;
        child.lo[k] = up ? mid[k] : box.lo[k];
        child.hi[k] = up ? box.hi[k] : mid[k];
      }
      const int id = static_cast<int>(out_.voxels_.size());
      out_.voxels_[static_cast<std::size_t>(node)].children[static_cast<std::size_t>(c)] = id;
      out_.voxels_.push_back(child);
    }
    for (int c = 0; c < 8; ++c) {
      const int id =
          out_.voxels_[static_cast<std::size_t>(node)].children[static_cast<std::size_t>(c)];
      int prev_child = -1;
      if (prev >= 0 && !prev_leaf) {
        prev_child = previous_->voxels()[static_cast<std::size_t>(prev)]
                         .children[static_cast<std::size_t>(c)];
      }
      // Below a previous leaf the sources are already set: no more retracing.
      BuildNode(id, std::move(parts[static_cast<std::size_t>(c)]), prev_leaf ? -1 : prev_child);
    }
  }

  // Inserts into every patch edge the vertices of other patches that lie on it (within tol_ of
  // the open segment, farther than tol_ from its ends), sorted along the edge; see octree.h.
  void Conform() {
    const double s = out_.patch_cell_;
    const Vec3 o = out_.voxels_[0].lo;
    auto key = [&](const Vec3& p) {
      std::array<std::int64_t, 3> k;
      for (int j = 0; j < 3; ++j) k[j] = static_cast<std::int64_t>(std::floor((p[j] - o[j]) / s));
      return k;
    };
    auto hash = [](const std::array<std::int64_t, 3>& k) {
      return static_cast<std::uint64_t>(k[0]) * 0x9E3779B97F4A7C15ull ^
             static_cast<std::uint64_t>(k[1]) * 0xC2B2AE3D27D4EB4Full ^
             static_cast<std::uint64_t>(k[2]) * 0x165667B19E3779F9ull;
    };
    std::unordered_map<std::uint64_t, std::vector<Vec3>> grid;
    for (const WPolygon& w : work_patches_) {
      for (const WVertex& v : w.v) grid[hash(key(v.p))].push_back(v.p);
    }
    for (auto& [k, pts] : grid) {
      std::sort(pts.begin(), pts.end(), LexLess);
      pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    }
    const double tol2 = tol_ * tol_;
    for (WPolygon& w : work_patches_) {
      std::vector<WVertex> out;
      const std::size_t m = w.v.size();
      for (std::size_t i = 0; i < m; ++i) {
        const Vec3 u = w.v[i].p, x = w.v[(i + 1) % m].p;
        out.push_back(w.v[i]);
        const Vec3 d = x - u;
        const double dd = d.x * d.x + d.y * d.y + d.z * d.z;
        if (dd <= 4 * tol2) continue;
        const auto ku = key(glm::min(u, x)), kx = key(glm::max(u, x));
        std::vector<std::pair<double, Vec3>> on;
        for (auto a = ku[0]; a <= kx[0]; ++a) {
          for (auto b = ku[1]; b <= kx[1]; ++b) {
            for (auto c = ku[2]; c <= kx[2]; ++c) {
              const auto it = grid.find(hash({a, b, c}));
              if (it == grid.end()) continue;
              for (const Vec3& p : it->second) {
                const Vec3 e = p - u;
                const double t = (e.x * d.x + e.y * d.y + e.z * d.z) / dd;
                if (!(t > 0 && t < 1)) continue;
                const Vec3 f = p - (u + t * d);
                if (f.x * f.x + f.y * f.y + f.z * f.z > tol2) continue;
                const Vec3 g = p - x;
                if (e.x * e.x + e.y * e.y + e.z * e.z <= tol2) continue;
                if (g.x * g.x + g.y * g.y + g.z * g.z <= tol2) continue;
                on.emplace_back(t, p);
              }
            }
          }
        }
        std::sort(on.begin(), on.end(), [](const auto& l, const auto& r) {
          return l.first != r.first ? l.first < r.first : LexLess(l.second, r.second);
        });
        on.erase(std::unique(on.begin(), on.end(),
                             [](const auto& l, const auto& r) { return l.second == r.second; }),
                 on.end());
        for (const auto& [t, p] : on) out.push_back(WVertex{p, -1, -1});
      }
      DropRepeats(out);
      w.v = std::move(out);
    }
  }

  void FinishPatches() {
    const scene::Scene& sc = *scene_;
    out_.patches_.reserve(work_patches_.size());
    for (const WPolygon& w : work_patches_) {
      Patch p;
      for (const WVertex& v : w.v) p.vertices.push_back(v.p);
      p.face = w.face;
      p.plane = w.plane;
      const scene::Face& f = sc.faces[static_cast<std::size_t>(w.face)];
      const Vec3 fn = NewellNormal(f.vertices);
      p.normal = fn / Length(fn);
      // Area centroid by the fan from vertex 0 (a measurement).
      Vec3 c(0.0);
      double area = 0.0;
      for (std::size_t i = 1; i + 1 < p.vertices.size(); ++i) {
        const Vec3 a = p.vertices[i] - p.vertices[0], b = p.vertices[i + 1] - p.vertices[0];
        const Vec3 cr(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
        const double t = 0.5 * (cr.x * p.normal.x + cr.y * p.normal.y + cr.z * p.normal.z);
        area += t;
        c += t * (p.vertices[0] + p.vertices[i] + p.vertices[i + 1]) / 3.0;
      }
      p.area = area;
      if (area > 0) {
        p.centre = c / area;
      } else {
        for (const Vec3& v : p.vertices) p.centre += v;
        p.centre /= static_cast<double>(p.vertices.size());
      }
      p.reflectance = sc.Reflectance(f);
      p.emission = sc.Emission(f);
      p.two_sided = sc.TwoSided(f);
      out_.patches_.push_back(std::move(p));
    }
  }

  std::vector<SideRadiosity> BoundsOfPatches() const {
    std::vector<SideRadiosity> b;
    for (const WPolygon& w : work_patches_) b.push_back(WorkRadiosity(w));
    return b;
  }

  void BuildLeafScenes() {
    out_.leaf_scene_.assign(out_.voxels_.size(), nullptr);
    out_.cells_.assign(out_.voxels_.size(), {});
    out_.patch_pieces_.assign(out_.patches_.size(), {});
    for (std::size_t v = 0; v < out_.voxels_.size(); ++v) {
      const Voxel& vox = out_.voxels_[v];
      if (!vox.leaf() || vox.patches.empty()) continue;
      std::vector<scene::Face> faces;
      std::vector<int> rank;
      for (int id : vox.patches) {
        const Patch& p = out_.patches_[static_cast<std::size_t>(id)];
        scene::Face f;
        f.vertices = p.vertices;
        f.where = scene_->faces[static_cast<std::size_t>(p.face)].where;
        faces.push_back(std::move(f));
        rank.push_back(p.face);
      }
      const std::vector<SideRadiosity> zero(faces.size());
      out_.leaf_scene_[v] = std::make_shared<const scene::ExactScene>(faces, zero, rank);
      std::vector<Octree::CullCell>& cells = out_.cells_[v];
      MakeCell(vox.lo, vox.hi, vox.patches, cells);
      for (const Octree::CullCell& c : cells) {
        if (!c.leaf) continue;
        // The pieces FrontToBack visits (pieces() also keeps those replaced by their convex
        // parts); from any point it visits them all.
        c.scene->bsp().FrontToBack(vox.centre(), [&](const hemisphere::ScenePolygon& q) {
          out_.patch_pieces_[static_cast<std::size_t>(c.patches[static_cast<std::size_t>(q.id)])]
              .push_back(q);
          return true;
        });
      }
    }
  }

  // Appends the culling cell of box [lo, hi] holding `ids` (and its cells below) to *cells;
  // returns its index (see Octree::CullCell).
  int MakeCell(const Vec3& lo, const Vec3& hi, const std::vector<int>& ids,
               std::vector<Octree::CullCell>& cells) {
    const int at = static_cast<int>(cells.size());
    cells.emplace_back();
    {
      Octree::CullCell& c = cells.back();
      c.mid = (lo + hi) * 0.5;
      c.content_lo = Vec3(std::numeric_limits<double>::infinity());
      c.content_hi = -c.content_lo;
      for (int id : ids) {
        for (const Vec3& q : out_.patches_[static_cast<std::size_t>(id)].vertices) {
          c.content_lo = glm::min(c.content_lo, q);
          c.content_hi = glm::max(c.content_hi, q);
        }
      }
    }
    const Vec3 mid = (lo + hi) * 0.5;
    std::array<std::vector<int>, 8> parts;
    bool split = ids.size() > Octree::kCellPatches && hi.x - lo.x >= 2 * out_.patch_cell_;
    for (std::size_t i = 0; i < ids.size() && split; ++i) {
      const std::vector<Vec3>& vs = out_.patches_[static_cast<std::size_t>(ids[i])].vertices;
      int octant = 0;
      for (int k = 0; k < 3; ++k) {
        bool below = false, above = false;
        for (const Vec3& q : vs) {
          below |= q[k] < mid[k];
          above |= q[k] > mid[k];
        }
        if (below && above) split = false;  // crosses a mid-plane: keep the cell whole
        if (above) octant |= 1 << k;
      }
      parts[static_cast<std::size_t>(octant)].push_back(ids[i]);
    }
    if (!split) {
      std::vector<scene::Face> faces;
      std::vector<int> rank;
      for (int id : ids) {
        const Patch& p = out_.patches_[static_cast<std::size_t>(id)];
        scene::Face f;
        f.vertices = p.vertices;
        f.where = scene_->faces[static_cast<std::size_t>(p.face)].where;
        faces.push_back(std::move(f));
        rank.push_back(p.face);
      }
      const std::vector<SideRadiosity> zero(faces.size());
      cells[static_cast<std::size_t>(at)].patches = ids;
      cells[static_cast<std::size_t>(at)].scene =
          std::make_shared<const scene::ExactScene>(faces, zero, rank);
      return at;
    }
    cells[static_cast<std::size_t>(at)].leaf = false;
    for (int c = 0; c < 8; ++c) {
      if (parts[static_cast<std::size_t>(c)].empty()) continue;
      Vec3 clo, chi;
      for (int k = 0; k < 3; ++k) {
        const bool up = (c >> k) & 1;
        clo[k] = up ? mid[k] : lo[k];
        chi[k] = up ? hi[k] : mid[k];
      }
      const int child = MakeCell(clo, chi, parts[static_cast<std::size_t>(c)], cells);
      cells[static_cast<std::size_t>(at)].children[static_cast<std::size_t>(c)] = child;
    }
    return at;
  }

  std::shared_ptr<const scene::Scene> scene_;
  OctreeParams params_;
  const Octree* previous_;
  double tol_ = 0.0;
  std::vector<WPolygon> work_patches_;
  Octree out_;
};

Octree Octree::Build(const scene::Scene& scene, const OctreeParams& params) {
  return OctreeBuilder(std::make_shared<const scene::Scene>(scene), params, nullptr).Run();
}

Octree Octree::Rebuilt(std::span<const SideRadiosity> b) const {
  if (b.size() != patches_.size()) {
    throw Error(ErrorCode::kPrecondition, "Octree::Rebuilt: " + std::to_string(b.size()) +
                                              " radiosities for " +
                                              std::to_string(patches_.size()) + " patches");
  }
  Octree lit = *this;
  lit.Rebound(b);
  return OctreeBuilder(scene_, params_, &lit).Run();
}

void Octree::Rebound(std::span<const SideRadiosity> b) {
  if (b.size() != patches_.size()) {
    throw Error(ErrorCode::kPrecondition, "Octree::Rebound: " + std::to_string(b.size()) +
                                              " radiosities for " +
                                              std::to_string(patches_.size()) + " patches");
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!robust::IsFinite(b[i].front) || !robust::IsFinite(b[i].back)) {
      throw Error(ErrorCode::kNonFiniteInput,
                  "Octree::Rebound: non-finite radiosity of patch " + std::to_string(i));
    }
    patches_[i].radiosity = b[i];
  }
  // Children have larger indices than their parents: one backward pass.
  const Vec3 none_lo(std::numeric_limits<double>::infinity()), none_hi(-none_lo);
  for (std::size_t v = voxels_.size(); v-- > 0;) {
    Voxel& vox = voxels_[v];
    vox.max_radiosity = Vec3(0.0);
    Vec3 lo = none_lo, hi = none_hi;
    if (vox.leaf()) {
      for (int id : vox.patches) {
        const Patch& p = patches_[static_cast<std::size_t>(id)];
        vox.max_radiosity =
            glm::max(vox.max_radiosity, glm::max(p.radiosity.front, p.radiosity.back));
        for (const Vec3& q : p.vertices) {
          lo = glm::min(lo, q);
          hi = glm::max(hi, q);
        }
      }
    } else {
      for (int c : vox.children) {
        const Voxel& child = voxels_[static_cast<std::size_t>(c)];
        vox.max_radiosity = glm::max(vox.max_radiosity, child.max_radiosity);
        if (!child.empty()) {
          lo = glm::min(lo, child.content_lo);
          hi = glm::max(hi, child.content_hi);
        }
      }
    }
    vox.content_lo = lo;
    vox.content_hi = hi;
  }
}

std::size_t Octree::leaf_count() const {
  return static_cast<std::size_t>(
      std::count_if(voxels_.begin(), voxels_.end(), [](const Voxel& v) { return v.leaf(); }));
}

int Octree::depth() const {
  int d = 0;
  for (const Voxel& v : voxels_) d = std::max(d, v.level);
  return d;
}

const scene::ExactScene& Octree::LeafScene(int v) const {
  if (v < 0 || static_cast<std::size_t>(v) >= voxels_.size() ||
      !leaf_scene_[static_cast<std::size_t>(v)]) {
    throw Error(ErrorCode::kPrecondition,
                "Octree::LeafScene: voxel " + std::to_string(v) + " is not a leaf with patches");
  }
  return *leaf_scene_[static_cast<std::size_t>(v)];
}

void Octree::FrontToBack(const Vec3& x, const std::function<Visit(int)>& visit) const {
  if (voxels_.empty()) return;
  // Explicit stack of (voxel); children pushed in reverse visiting order.
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    const Visit r = visit(v);
    if (r == Visit::kStop) return;
    const Voxel& vox = voxels_[static_cast<std::size_t>(v)];
    if (r == Visit::kSkip || vox.leaf()) continue;
    const Vec3 mid = vox.centre();
    int s = 0;
    for (int k = 0; k < 3; ++k) {
      if (x[k] > mid[k]) s |= 1 << k;
    }
    for (int i = 7; i >= 0; --i) stack.push_back(vox.children[static_cast<std::size_t>(i ^ s)]);
  }
}

}  // namespace nusselt::octree
