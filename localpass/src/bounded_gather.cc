// localpass/src/bounded_gather.cc — the error-bounded pass (bounded_gather.h) and the exact
// octree pass as Gathers.
#include "nusselt/localpass/bounded_gather.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "nusselt/octree/gather.h"
#include "nusselt/robust/error.h"

namespace nusselt::localpass {
namespace {

using octree::MaxChannel;
using octree::Voxel;

// Neumaier's compensated sum of a Vec3 (the remaining bounds are added and removed many times).
class Sum3 {
 public:
  void Add(const Vec3& v) {
    for (int k = 0; k < 3; ++k) {
      const double t = s_[k] + v[k];
      c_[k] += std::fabs(s_[k]) >= std::fabs(v[k]) ? (s_[k] - t) + v[k] : (v[k] - t) + s_[k];
      s_[k] = t;
    }
  }
  Vec3 value() const { return s_ + c_; }

 private:
  Vec3 s_{0.0}, c_{0.0};
};

// Does box [lo, hi] meet the convex hull of x and box [a, b]? A separating-axis test
// (bounded_gather.h): "no" only when some axis separates them by more than the margin.
bool MeetsHull(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  std::array<Vec3, 9> p;
  p[8] = x;
  for (int i = 0; i < 8; ++i) {
    p[i] = Vec3((i & 1) ? b.x : a.x, (i & 2) ? b.y : a.y, (i & 4) ? b.z : a.z);
  }
  double m = 0.0;
  for (const Vec3& q : p) m = std::max({m, std::fabs(q.x), std::fabs(q.y), std::fabs(q.z)});
  m = std::max({m, std::fabs(lo.x), std::fabs(lo.y), std::fabs(lo.z), std::fabs(hi.x),
                std::fabs(hi.y), std::fabs(hi.z)});
  const Vec3 centre = (lo + hi) * 0.5, half = (hi - lo) * 0.5;
  const auto separates = [&](const Vec3& axis) {
    double pmin = std::numeric_limits<double>::infinity(), pmax = -pmin;
    for (const Vec3& q : p) {
      const double d = glm::dot(axis, q);
      pmin = std::min(pmin, d);
      pmax = std::max(pmax, d);
    }
    const double c = glm::dot(axis, centre);
    const double r =
        std::fabs(axis.x) * half.x + std::fabs(axis.y) * half.y + std::fabs(axis.z) * half.z;
    const double margin = 0x1p-40 * (std::fabs(axis.x) + std::fabs(axis.y) + std::fabs(axis.z)) * m;
    return pmax < c - r - margin || pmin > c + r + margin;
  };
  for (int k = 0; k < 3; ++k) {
    Vec3 e(0.0);
    e[k] = 1.0;
    if (separates(e)) return false;
  }
  for (int k = 0; k < 3; ++k) {
    Vec3 e(0.0);
    e[k] = 1.0;
    for (int i = 0; i < 8; ++i) {
      const Vec3 axis = glm::cross(e, p[i] - x);
      if (axis == Vec3(0.0)) continue;
      if (separates(axis)) return false;
    }
  }
  return true;
}

// Per channel, the point of [P, P + U] with the smallest worst-case relative error to any value
// of the interval: 2 P (P + U) / (2 P + U), whose error is U / (2 P + U) relative
// (bounded_gather.h); P when U = 0.
Vec3 RelativeCentre(const Vec3& p, const Vec3& u) {
  Vec3 m;
  for (int k = 0; k < 3; ++k) {
    m[k] = u[k] > 0.0 ? 2.0 * p[k] * (p[k] + u[k]) / (2.0 * p[k] + u[k]) : p[k];
  }
  return m;
}

class Pass {
 public:
  Pass(const octree::Octree& tree, const Vec3& x, const Vec3& n, const BoundedOptions& o,
       int exclude_face)
      : tree_(tree), voxels_(tree.voxels()), x_(x), o_(o), gatherer_(tree, x, n, exclude_face) {
    leaves_ = octree::LeavesByDecreasingBound(tree, x, n, o.bound);
    pos_.assign(voxels_.size(), -1);
    state_.assign(leaves_.size(), kRemaining);
    for (std::size_t i = 0; i < leaves_.size(); ++i) {
      pos_[static_cast<std::size_t>(leaves_[i].voxel)] = static_cast<int>(i);
      remaining_.Add(leaves_[i].bound);
      out_.bound_total += leaves_[i].size;
      heap_.emplace(MaxChannel(voxels_[static_cast<std::size_t>(leaves_[i].voxel)].max_radiosity),
                    static_cast<int>(i));
    }
    left_ = leaves_.size();
    for (int k = 0; k < 3; ++k) {
      std::vector<int>& order = by_radiosity_[static_cast<std::size_t>(k)];
      order.resize(leaves_.size());
      for (std::size_t i = 0; i < leaves_.size(); ++i) order[i] = static_cast<int>(i);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return Radiosity(static_cast<std::size_t>(a))[k] >
               Radiosity(static_cast<std::size_t>(b))[k];
      });
    }
    // Remaining leaves below every voxel (the leaf itself included), for pruning SolveVisibility.
    under_.assign(voxels_.size(), 0);
    asked_at_.assign(voxels_.size(), kNever);
    for (const octree::LeafBound& b : leaves_) {
      for (int w = b.voxel; w >= 0; w = voxels_[static_cast<std::size_t>(w)].parent) {
        ++under_[static_cast<std::size_t>(w)];
      }
    }
  }

  BoundedResult Run() {
    for (std::size_t i = 0; i < leaves_.size(); ++i) {
      if (gatherer_.FullyCovered()) {
        out_.fully_covered = true;
        break;
      }
      if (Stops()) break;
      if (state_[i] != kRemaining) continue;
      const int v = leaves_[i].voxel;
      if (gatherer_.SilhouetteCovered(v)) {
        DropCovered(v);
        continue;
      }
      SolveVisibility(v);
      Project(v);
    }
    if (gatherer_.FullyCovered()) out_.fully_covered = true;
    out_.exhausted = left_ == 0;
    out_.H_proj = gatherer_.H();
    out_.covered = gatherer_.covered();
    if (out_.fully_covered || out_.exhausted) {
      out_.remaining = Vec3(0.0);
      out_.H = out_.H_proj;
    } else {
      out_.remaining =
          o_.stop == StopRule::kGuaranteed ? GuaranteedRemainder() : Remainder(ExactRemainingSum());
      out_.H = o_.stop == StopRule::kGuaranteed ? RelativeCentre(out_.H_proj, out_.remaining)
                                                : out_.H_proj + 0.5 * out_.remaining;
    }
    return out_;
  }

 private:
  enum State : unsigned char { kRemaining, kProjected, kCovered };

  // 1 - Covered, widened by 2^-30 for its rounding (bounded_gather.h), never negative.
  double Uncovered() const { return std::max(0.0, 1.0 - gatherer_.covered() + 0x1p-30); }

  // The largest ⌈B(v)⌉ (largest channel) over the remaining leaves; heap entries of leaves that
  // left are dropped lazily.
  double MaxRemainingRadiosity() {
    while (!heap_.empty() && state_[static_cast<std::size_t>(heap_.top().second)] != kRemaining) {
      heap_.pop();
    }
    return heap_.empty() ? 0.0 : heap_.top().first;
  }

  const Vec3& Radiosity(std::size_t i) const {
    return voxels_[static_cast<std::size_t>(leaves_[i].voxel)].max_radiosity;
  }

  // What the rule counts as left, from the sum of the remaining bounds.
  Vec3 Remainder(const Vec3& sum) {
    if (o_.stop == StopRule::kPaper) return glm::max(sum, Vec3(0.0)) * (1.0 - gatherer_.covered());
    const double cap = MaxRemainingRadiosity() * Uncovered();
    return glm::min(glm::max(sum, Vec3(0.0)), Vec3(cap));
  }

  // U of the guaranteed rule (bounded_gather.h), per channel k: the smallest, over j, of the
  // j brightest remaining leaves' bounds summed plus the (j+1)-th largest ⌈B(v)⌉_k times the
  // uncovered form factor; j = 0 and j = |R| are the two terms of the plain min. Widened by
  // 2^-30 relative for the rounding of the sums.
  Vec3 GuaranteedRemainder() const {
    const double uncovered = Uncovered();
    Vec3 u(0.0);
    for (int k = 0; k < 3; ++k) {
      double prefix = 0.0, best = std::numeric_limits<double>::infinity();
      for (int i : by_radiosity_[static_cast<std::size_t>(k)]) {
        if (state_[static_cast<std::size_t>(i)] != kRemaining) continue;
        best = std::min(best, prefix + Radiosity(static_cast<std::size_t>(i))[k] * uncovered);
        prefix += std::max(0.0, leaves_[static_cast<std::size_t>(i)].bound[k]);
        if (prefix >= best) break;  // the prefix only grows
      }
      best = std::min(best, prefix);
      u[k] = best * (1.0 + 0x1p-30);
    }
    return u;
  }

  // The stop test on a remainder, in every channel: paper, remainder < T H_proj; guaranteed,
  // U (1 - T) <= 2 T H_proj, i.e. U / (2 H_proj + U) <= T (bounded_gather.h).
  bool Holds(const Vec3& remainder) const {
    const Vec3 h = gatherer_.H();
    const double t = o_.tolerance;
    for (int k = 0; k < 3; ++k) {
      const bool ok = o_.stop == StopRule::kPaper ? remainder[k] < t * h[k]
                                                  : remainder[k] * (1.0 - t) <= 2.0 * t * h[k];
      if (!ok) return false;
    }
    return true;
  }

  Vec3 ExactRemainingSum() const {
    Sum3 s;
    for (std::size_t i = 0; i < leaves_.size(); ++i) {
      if (state_[i] == kRemaining) s.Add(leaves_[i].bound);
    }
    return s.value();
  }

  // The stop rule: a cheap test on the running sum, confirmed on a fresh sum (which then
  // replaces the running one).
  bool Stops() {
    if (o_.stop == StopRule::kGuaranteed) return Holds(GuaranteedRemainder());
    if (!Holds(Remainder(remaining_.value()))) return false;
    const Vec3 fresh = ExactRemainingSum();
    remaining_ = Sum3();
    remaining_.Add(fresh);
    return Holds(Remainder(fresh));
  }

  void Remove(std::size_t i, State s) {
    state_[i] = s;
    remaining_.Add(-leaves_[i].bound);
    --left_;
    for (int w = leaves_[i].voxel; w >= 0; w = voxels_[static_cast<std::size_t>(w)].parent) {
      --under_[static_cast<std::size_t>(w)];
    }
  }

  // Gatherer::SilhouetteCovered(w), asked again only once the number of projected leaves has
  // doubled (plus 8) since it last said "not covered". Skipping a test only skips a shortcut:
  // an uncovered answer that is out of date costs projections, never correctness.
  bool CoveredNow(int w) {
    std::size_t& asked = asked_at_[static_cast<std::size_t>(w)];
    if (asked != kNever && out_.voxels_projected < 2 * asked + 8) return false;
    if (gatherer_.SilhouetteCovered(w)) return true;
    asked = out_.voxels_projected;
    return false;
  }

  // Drops every remaining leaf below voxel w, whose silhouette is covered: the covered region
  // only grows, so none of them can ever show a fragment.
  void DropCovered(int w) {
    const Voxel& vw = voxels_[static_cast<std::size_t>(w)];
    if (under_[static_cast<std::size_t>(w)] == 0) return;
    if (vw.leaf()) {
      const int i = pos_[static_cast<std::size_t>(w)];
      if (i >= 0 && state_[static_cast<std::size_t>(i)] == kRemaining) {
        Remove(static_cast<std::size_t>(i), kCovered);
        ++out_.voxels_covered;
      }
      return;
    }
    for (int c : vw.children) {
      if (c >= 0) DropCovered(c);
    }
  }

  void Project(int v) {
    const int i = pos_[static_cast<std::size_t>(v)];
    const octree::VoxelContribution c = gatherer_.ProjectLeaf(v);
    out_.patches_projected += c.patches_projected;
    ++out_.voxels_projected;
    if (i < 0) return;  // a leaf without patches (not in the bound list)
    const octree::LeafBound& b = leaves_[static_cast<std::size_t>(i)];
    Remove(static_cast<std::size_t>(i), kProjected);
    out_.bound_projected += b.size;
    out_.contributed += MaxChannel(c.H);
    if (c.H.x > b.bound.x || c.H.y > b.bound.y || c.H.z > b.bound.z) ++out_.bound_violations;
  }

  // Projects every unprojected leaf that may hide leaf v, front to back, each after its own
  // occluders (bounded_gather.h).
  void SolveVisibility(int v) {
    const Voxel& target = voxels_[static_cast<std::size_t>(v)];
    tree_.FrontToBack(x_, [&](int w) {
      if (w == v) return octree::Visit::kStop;
      // Nothing left below w (no patches, or all projected or dropped): nothing to do there.
      if (under_[static_cast<std::size_t>(w)] == 0) return octree::Visit::kSkip;
      const Voxel& vw = voxels_[static_cast<std::size_t>(w)];
      if (!MeetsHull(x_, target.lo, target.hi, vw.lo, vw.hi)) return octree::Visit::kSkip;
      if (CoveredNow(w)) {
        DropCovered(w);
        return octree::Visit::kSkip;
      }
      if (!vw.leaf()) return octree::Visit::kDescend;
      SolveVisibility(w);
      Project(w);
      return octree::Visit::kSkip;
    });
  }

  const octree::Octree& tree_;
  const std::vector<Voxel>& voxels_;
  Vec3 x_;
  BoundedOptions o_;
  octree::Gatherer gatherer_;
  std::vector<octree::LeafBound> leaves_;
  std::vector<int> pos_;  // voxel -> index in leaves_ (-1: not a leaf with patches)
  std::vector<State> state_;
  std::vector<int> under_;  // per voxel: remaining leaves below it (itself for a leaf)
  static constexpr std::size_t kNever = static_cast<std::size_t>(-1);
  std::vector<std::size_t> asked_at_;  // per voxel: voxels_projected at its last "not covered"
  std::size_t left_ = 0;
  Sum3 remaining_;
  std::priority_queue<std::pair<double, int>> heap_;  // (⌈B(v)⌉ size, index in leaves_)
  // Per channel k: indices in leaves_ by decreasing ⌈B(v)⌉_k (for GuaranteedRemainder).
  std::array<std::vector<int>, 3> by_radiosity_;
  BoundedResult out_;
};

GatherStats Stats(const BoundedResult& r) {
  GatherStats s;
  s.patches_projected = static_cast<double>(r.patches_projected);
  s.voxels_projected = static_cast<double>(r.voxels_projected);
  s.voxels_covered = static_cast<double>(r.voxels_covered);
  s.covered = r.covered;
  s.fully_covered = r.fully_covered;
  s.bound_total = r.bound_total;
  s.bound_projected = r.bound_projected;
  s.contributed = r.contributed;
  s.bound_violations = static_cast<double>(r.bound_violations);
  return s;
}

}  // namespace

std::string_view StopRuleName(StopRule rule) {
  return rule == StopRule::kPaper ? "paper" : "guaranteed";
}

std::optional<StopRule> ParseStopRule(std::string_view name) {
  if (name == "paper") return StopRule::kPaper;
  if (name == "guaranteed") return StopRule::kGuaranteed;
  return std::nullopt;
}

BoundedResult BoundedIrradiance(const octree::Octree& tree, const Vec3& x, const Vec3& n,
                                const BoundedOptions& options, int exclude_face) {
  if (!std::isfinite(options.tolerance) || options.tolerance < 0.0) {
    throw Error(ErrorCode::kBadOption,
                "the tolerance must be finite and >= 0, not " + std::to_string(options.tolerance));
  }
  Pass pass(tree, x, n, options, exclude_face);
  return pass.Run();
}

BoundedGather::BoundedGather(std::shared_ptr<const octree::Octree> tree,
                             const BoundedOptions& options)
    : octree_(std::move(tree)), options_(options) {
  if (!std::isfinite(options.tolerance) || options.tolerance < 0.0) {
    throw Error(ErrorCode::kBadOption,
                "the tolerance must be finite and >= 0, not " + std::to_string(options.tolerance));
  }
}

GatherResult BoundedGather::Irradiance(const Vec3& x, const Vec3& n, int face) const {
  const BoundedResult r = BoundedIrradiance(*octree_, x, n, options_, face);
  return GatherResult{r.H, Stats(r)};
}

GatherResult OctreeGather::Irradiance(const Vec3& x, const Vec3& n, int face) const {
  octree::GatherOptions go;
  go.exclude_face = face;
  const octree::GatherResult r = octree::Gather(*octree_, x, n, go);
  GatherResult g;
  g.H = r.H;
  g.stats.patches_projected = static_cast<double>(r.patches_projected);
  g.stats.voxels_projected = static_cast<double>(r.voxels_projected);
  g.stats.voxels_covered = static_cast<double>(r.voxels_skipped);
  g.stats.covered = r.covered;
  g.stats.fully_covered = r.fully_covered;
  return g;
}

}  // namespace nusselt::localpass
