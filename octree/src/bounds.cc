// octree/src/bounds.cc — voxel silhouettes and the bounds eq7, eq8, conservative (bounds.h).
#include "nusselt/octree/bounds.h"

#include <algorithm>

#include <cmath>
#include <glm/common.hpp>

#include "nusselt/hemisphere/coverage.h"
#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/hemisphere/projection.h"
#include "nusselt/robust/error.h"
#include "silhouette.h"

namespace nusselt::octree {

namespace internal {

bool SilhouetteFaces(const Vec3& lo, const Vec3& hi, const Vec3& x, const Vec3& n,
                     std::vector<hemisphere::ConvexPolygon>* faces) {
  bool inside = true;
  for (int k = 0; k < 3; ++k) inside &= lo[k] <= x[k] && x[k] <= hi[k];
  if (inside) return false;
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    for (int up = 0; up < 2; ++up) {
      // x strictly outside the face's plane, on its outer side.
      if (up ? !(x[k] > hi[k]) : !(x[k] < lo[k])) continue;
      Vec3 q[4];
      for (Vec3& p : q) p[k] = up ? hi[k] : lo[k];
      // Counter-clockwise seen from outside: -k face lo, +k2, +k1 +k2, +k1 (normal e_k2 x e_k1 =
      // -e_k); the +k face in the reverse order.
      const double a1[4] = {lo[k1], lo[k1], hi[k1], hi[k1]};
      const double a2[4] = {lo[k2], hi[k2], hi[k2], lo[k2]};
      for (int i = 0; i < 4; ++i) {
        const int j = up ? 3 - i : i;
        q[i][k1] = a1[j];
        q[i][k2] = a2[j];
      }
      const std::vector<Vec3> quad(q, q + 4);
      // A degenerate (flat) box face has no area: ProjectConvex needs a real polygon.
      if (lo[k1] == hi[k1] || lo[k2] == hi[k2]) continue;
      const hemisphere::Projection pr = hemisphere::ProjectConvex(x, quad);
      if (pr.polygon.empty()) continue;
      hemisphere::ConvexPolygon above = hemisphere::ClipToHemisphere(x, n, pr.polygon);
      if (!above.empty()) faces->push_back(std::move(above));
    }
  }
  return true;
}

}  // namespace internal

namespace {

void CheckPoint(const Vec3& x, const Vec3& n) {
  if (!robust::IsFinite(x) || !robust::IsFinite(n)) {
    throw Error(ErrorCode::kNonFiniteInput, "bound: non-finite point or normal");
  }
  if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) {
    throw Error(ErrorCode::kDegenerateInput, "bound: the normal is zero");
  }
}

double Measure(const Vec3& x, const Vec3& n, const hemisphere::ConvexPolygon& p) {
  return hemisphere::FormFactor(hemisphere::MeasureDirections(x, p.vertices, p.edges), n);
}

// Calls f(patch id) for every patch in the leaves below voxel v.
template <class F>
void ForPatches(const Octree& o, int v, F&& f) {
  std::vector<int> stack{v};
  while (!stack.empty()) {
    const Voxel& vox = o.voxels()[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    if (vox.leaf()) {
      for (int id : vox.patches) f(id);
    } else {
      for (int c : vox.children) stack.push_back(c);
    }
  }
}

}  // namespace

std::string_view BoundName(BoundKind kind) {
  switch (kind) {
    case BoundKind::kEq7:
      return "eq7";
    case BoundKind::kEq8:
      return "eq8";
    case BoundKind::kConservative:
      return "conservative";
  }
  return "?";
}

std::optional<BoundKind> ParseBoundKind(std::string_view name) {
  for (BoundKind k : {BoundKind::kEq7, BoundKind::kEq8, BoundKind::kConservative}) {
    if (BoundName(k) == name) return k;
  }
  return std::nullopt;
}

double SilhouetteFormFactor(const Vec3& lo, const Vec3& hi, const Vec3& x, const Vec3& n) {
  CheckPoint(x, n);
  std::vector<hemisphere::ConvexPolygon> faces;
  if (!internal::SilhouetteFaces(lo, hi, x, n, &faces)) return 1.0;
  double ff = 0.0;
  for (const hemisphere::ConvexPolygon& f : faces) ff += Measure(x, n, f);
  return std::min(1.0, ff);
}

Vec3 VoxelBound(const Octree& o, int v, const Vec3& x, const Vec3& n, BoundKind kind) {
  CheckPoint(x, n);
  const Voxel& vox = o.voxels().at(static_cast<std::size_t>(v));
  const double sil = SilhouetteFormFactor(vox.lo, vox.hi, x, n);
  const Vec3 eq7 = vox.max_radiosity * sil;
  if (kind == BoundKind::kEq7) return eq7;
  if (kind == BoundKind::kEq8) {
    // The cosine at the patch: max(0, unit(x - c) . N_s), N_s the normal of the side x is on.
    Vec3 best(0.0);
    ForPatches(o, v, [&](int id) {
      const Patch& p = o.patches()[static_cast<std::size_t>(id)];
      const Vec3 d = x - p.centre;
      const double len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
      if (!(len > 0)) return;
      const double c = (d.x * p.normal.x + d.y * p.normal.y + d.z * p.normal.z) / len;
      const Vec3& b = c >= 0 ? p.radiosity.front : p.radiosity.back;
      best = glm::max(best, b * std::fabs(c));
    });
    return best * sil;
  }
  // Conservative: min(sum of B_s * own unoccluded FF, eq7), inflated for measurement rounding.
  Vec3 u(0.0);
  ForPatches(o, v, [&](int id) {
    const Patch& p = o.patches()[static_cast<std::size_t>(id)];
    if (p.radiosity.front == Vec3(0.0) && p.radiosity.back == Vec3(0.0)) return;
    // Every convex piece of the patch, as the gather takes them.
    for (const hemisphere::ScenePolygon& piece : o.PatchPieces(id)) {
      const robust::Sign side = robust::Orient(piece.plane[0], piece.plane[1], piece.plane[2], x);
      if (side == robust::Sign::Zero) continue;
      const hemisphere::Projection pr = hemisphere::ProjectConvex(x, piece.vertices);
      if (pr.polygon.empty() || pr.front_facing != (side == robust::Sign::Positive)) continue;
      const Vec3& b = side == robust::Sign::Positive ? p.radiosity.front : p.radiosity.back;
      if (b == Vec3(0.0)) continue;
      const hemisphere::ConvexPolygon above = hemisphere::ClipToHemisphere(x, n, pr.polygon);
      if (above.empty()) continue;
      u += b * std::max(0.0, Measure(x, n, above));
    }
  });
  const Vec3 m = glm::min(u, eq7);
  return m * (1.0 + 0x1p-30) + Vec3(0x1p-60 * MaxChannel(vox.max_radiosity));
}

std::vector<LeafBound> LeavesByDecreasingBound(const Octree& o, const Vec3& x, const Vec3& n,
                                               BoundKind kind) {
  std::vector<LeafBound> out;
  for (std::size_t v = 0; v < o.voxels().size(); ++v) {
    const Voxel& vox = o.voxels()[v];
    if (!vox.leaf() || vox.patches.empty()) continue;
    LeafBound b;
    b.voxel = static_cast<int>(v);
    b.bound = VoxelBound(o, b.voxel, x, n, kind);
    b.size = MaxChannel(b.bound);
    out.push_back(b);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const LeafBound& a, const LeafBound& b) { return a.size > b.size; });
  return out;
}

}  // namespace nusselt::octree
