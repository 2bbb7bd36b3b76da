// octree/src/gather.cc — the exact gather over the octree (gather.h).
#include "nusselt/octree/gather.h"

#include <algorithm>

#include <glm/common.hpp>
#include <map>
#include <string>
#include <utility>

#include "nusselt/hemisphere/coverage.h"
#include "nusselt/hemisphere/form_factor.h"
#include "nusselt/hemisphere/projection.h"
#include "nusselt/robust/error.h"
#include "silhouette.h"

namespace nusselt::octree {
namespace {

// Neumaier's compensated sum.
class CompensatedSum {
 public:
  void Add(double v) {
    const double t = sum_ + v;
    comp_ += std::fabs(sum_) >= std::fabs(v) ? (sum_ - t) + v : (v - t) + sum_;
    sum_ = t;
  }
  double value() const { return sum_ + comp_; }

 private:
  double sum_ = 0.0, comp_ = 0.0;
};

}  // namespace

struct Gatherer::State {
  State(const Octree& o, const Vec3& x_, const Vec3& n_, int exclude)
      : octree(o), x(x_), n(n_), exclude_face(exclude), cover(x_, n_) {}
  const Octree& octree;
  Vec3 x, n;
  int exclude_face;
  mutable hemisphere::CoverageBsp cover;
  CompensatedSum covered, h[3];
  std::vector<hemisphere::VisibleFragment> visible;
  std::vector<hemisphere::ConvexPolygon> faces;  // ContentCovered's
  std::vector<int> cell_stack;                   // ProjectLeaf's
};

Gatherer::Gatherer(const Octree& octree, const Vec3& x, const Vec3& n, int exclude_face) {
  if (!robust::IsFinite(x) || !robust::IsFinite(n)) {
    throw Error(ErrorCode::kNonFiniteInput, "Gather: non-finite point or normal");
  }
  if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) {
    throw Error(ErrorCode::kDegenerateInput, "Gather: the normal is zero");
  }
  s_ = std::make_unique<State>(octree, x, n, exclude_face);
}

Gatherer::~Gatherer() = default;
Gatherer::Gatherer(Gatherer&&) noexcept = default;

bool Gatherer::SilhouetteCovered(int v) const {
  const Voxel& vox = s_->octree.voxels().at(static_cast<std::size_t>(v));
  if (vox.empty()) return true;
  return ContentCovered(vox.content_lo, vox.content_hi);
}

bool Gatherer::ContentCovered(const Vec3& lo, const Vec3& hi) const {
  std::vector<hemisphere::ConvexPolygon>& faces = s_->faces;
  faces.clear();
  if (!internal::SilhouetteFaces(lo, hi, s_->x, s_->n, &faces)) return false;
  for (const hemisphere::ConvexPolygon& f : faces) {
    if (!s_->cover.Covers(f)) return false;
  }
  return true;
}

VoxelContribution Gatherer::ProjectLeaf(int v, std::vector<PatchContribution>* patches) {
  const Octree& octree = s_->octree;
  if (v < 0 || static_cast<std::size_t>(v) >= octree.voxels().size() ||
      !octree.voxels()[static_cast<std::size_t>(v)].leaf()) {
    throw Error(ErrorCode::kPrecondition,
                "Gatherer::ProjectLeaf: voxel " + std::to_string(v) + " is not a leaf");
  }
  VoxelContribution out;
  out.voxel = v;
  const Voxel& vox = octree.voxels()[static_cast<std::size_t>(v)];
  if (vox.patches.empty()) return out;
  const Vec3& x = s_->x;
  const Vec3& n = s_->n;
  CompensatedSum ff, h[3];
  std::map<std::pair<int, int>, CompensatedSum> per_patch;
  const std::vector<Octree::CullCell>& cells = octree.Cells(v);
  // The cells front to back (octree.h: CullCell), those whose content is hidden skipped.
  std::vector<int> taken;  // patch ids of the pieces taken (counted once each below)
  std::vector<int>& stack = s_->cell_stack;
  stack.assign(1, 0);
  while (!stack.empty() && !s_->cover.FullyCovered()) {
    const Octree::CullCell& cell = cells[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    if (&cell != &cells[0] && ContentCovered(cell.content_lo, cell.content_hi)) continue;
    if (!cell.leaf) {
      int s = 0;
      for (int k = 0; k < 3; ++k) {
        if (x[k] > cell.mid[k]) s |= 1 << k;
      }
      for (int i = 7; i >= 0; --i) {
        const int c = cell.children[static_cast<std::size_t>(i ^ s)];
        if (c >= 0) stack.push_back(c);
      }
      continue;
    }
    cell.scene->bsp().FrontToBack(x, [&](const hemisphere::ScenePolygon& piece) {
      ++out.pieces_projected;
      const int id = cell.patches[static_cast<std::size_t>(piece.id)];
      taken.push_back(id);
      const Patch& patch = octree.patches()[static_cast<std::size_t>(id)];
      if (patch.face == s_->exclude_face) return true;
      // The side rules of scene::Irradiance (exact_scene.cc): the side x sees is decided on the
      // plane of the scene face's input points (Patch::plane), not on the piece's (whose triple
      // is made of the patch's rounded cut vertices): x in that plane sees the piece edge-on, and
      // a piece whose own vertices put x on the other side (x within rounding distance of it) is
      // skipped. Deciding on the piece's plane made a hit point a few ulps in front of a face
      // see the back of a coincident face's patch (CornellBox-Original.obj's tall box repeats
      // its front face) covering the whole hemisphere: H = 0 where brute force sees the lamp.
      // A piece with a vertex at x is edge-on too.
      const robust::Sign side = robust::Orient(patch.plane[0], patch.plane[1], patch.plane[2], x);
      if (side == robust::Sign::Zero) return true;
      if (std::find(piece.vertices.begin(), piece.vertices.end(), x) != piece.vertices.end()) {
        return true;
      }
      const hemisphere::Projection pr = hemisphere::ProjectConvex(x, piece.vertices);
      if (pr.polygon.empty() || pr.front_facing != (side == robust::Sign::Positive)) return true;
      const hemisphere::ConvexPolygon above = hemisphere::ClipToHemisphere(x, n, pr.polygon);
      if (above.empty()) return true;
      s_->visible.clear();
      s_->cover.Insert(above, id, &s_->visible);
      const Vec3& b = pr.front_facing ? patch.radiosity.front : patch.radiosity.back;
      for (const hemisphere::VisibleFragment& f : s_->visible) {
        const std::vector<Vec3> d =
            hemisphere::MeasureDirections(x, f.polygon.vertices, f.polygon.edges);
        const double m = hemisphere::FormFactor(d, n);
        ff.Add(m);
        s_->covered.Add(m);
        for (int c = 0; c < 3; ++c) {
          h[c].Add(b[c] * m);  // eq. 4
          s_->h[c].Add(b[c] * m);
        }
        if (patches != nullptr) per_patch[{id, pr.front_facing ? 0 : 1}].Add(m);
      }
      return !s_->cover.FullyCovered();
    });
  }
  std::sort(taken.begin(), taken.end());
  out.patches_projected =
      static_cast<std::size_t>(std::unique(taken.begin(), taken.end()) - taken.begin());
  out.form_factor = ff.value();
  out.H = Vec3(h[0].value(), h[1].value(), h[2].value());
  if (patches != nullptr) {
    for (const auto& [key, sum] : per_patch) {
      patches->push_back(PatchContribution{key.first, key.second == 0, sum.value()});
    }
  }
  return out;
}

bool Gatherer::FullyCovered() const { return s_->cover.FullyCovered(); }
double Gatherer::covered() const { return s_->covered.value(); }
Vec3 Gatherer::H() const { return Vec3(s_->h[0].value(), s_->h[1].value(), s_->h[2].value()); }

GatherResult Gather(const Octree& octree, const Vec3& x, const Vec3& n,
                    const GatherOptions& options) {
  Gatherer g(octree, x, n, options.exclude_face);
  GatherResult out;
  std::vector<PatchContribution> patches;
  octree.FrontToBack(x, [&](int v) {
    if (g.FullyCovered()) return Visit::kStop;
    const Voxel& vox = octree.voxels()[static_cast<std::size_t>(v)];
    if (vox.leaf() && vox.patches.empty()) return Visit::kSkip;
    if (options.skip_covered_voxels && g.SilhouetteCovered(v)) {
      ++out.voxels_skipped;
      return Visit::kSkip;
    }
    if (!vox.leaf()) return Visit::kDescend;
    const VoxelContribution c = g.ProjectLeaf(v, options.want_patches ? &patches : nullptr);
    ++out.voxels_projected;
    out.patches_projected += c.patches_projected;
    out.pieces_projected += c.pieces_projected;
    if (options.want_voxels) out.voxels.push_back(c);
    return g.FullyCovered() ? Visit::kStop : Visit::kDescend;
  });
  out.H = g.H();
  out.covered = g.covered();
  out.fully_covered = g.FullyCovered();
  if (options.want_patches) {
    std::sort(patches.begin(), patches.end(), [](const auto& a, const auto& b) {
      return a.patch != b.patch ? a.patch < b.patch : a.front > b.front;
    });
    out.patches = std::move(patches);
  }
  return out;
}

}  // namespace nusselt::octree
