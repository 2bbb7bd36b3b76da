// hemisphere/src/arc_classification.cc — the last two steps of a boolean operation on the
// overlay (overlay.h): classify every arc against the other region (angular test at a node on
// the other boundary, inheritance along the loop, a walk for loops without contact), keep the
// arcs the operation needs and stitch them into loops by the "next edge clockwise" rule.
#include <utility>

#include "overlay.h"

namespace nusselt::hemisphere::internal {

void Overlay::RaysAt(int node, int region, std::vector<Ray>* rays) const {
  rays->clear();
  for (int k : out_[node]) {
    if (arcs_[k].region == region) rays->push_back(Ray{*edges_[region][arcs_[k].edge].c, true});
  }
  for (int k : in_arcs_[node]) {
    if (arcs_[k].region == region) {
      rays->push_back(Ray{Reversed(*edges_[region][arcs_[k].edge].c), false});
    }
  }
}

// Arcs of region r against region o: by the angular test at an endpoint on o's boundary, else
// inherited along the loop (the class changes only at points of o's boundary), else (no contact
// on the whole loop) by a walk.
void Overlay::Classify(int r) {
  const int o = 1 - r;
  std::vector<Ray>& rays = rays_;
  for (std::size_t li = 0; li < loops_[r].size(); ++li) {
    const LoopRange& range = loops_[r][li];
    int known = -1;
    for (int k = range.first_arc; k < range.first_arc + range.arcs; ++k) {
      Arc& a = arcs_[k];
      const GreatCircle& c = *edges_[r][a.edge].c;
      if (touch_[o][a.from]) {
        RaysAt(a.from, o, &rays);
        a.kind = ClassifyDirection(g_, *nodes_[a.from], c, true, rays);
      } else if (touch_[o][a.to]) {
        RaysAt(a.to, o, &rays);
        a.kind = ClassifyDirection(g_, *nodes_[a.to], Reversed(c), false, rays);
      }
      if (a.kind != ArcClass::kUnclassified && known < 0) known = k;
    }
    if (known < 0) {
      const PointOnCircle& p = Start(r, range.first_edge);
      const PointInRegion at = LocateByWalk(g_, p, *edges_[r][range.first_edge].c, in_[o]->loops);
      const ArcClass st =
          at == PointInRegion::kInside ? ArcClass::kInsideOther : ArcClass::kOutsideOther;
      for (int k = range.first_arc; k < range.first_arc + range.arcs; ++k) arcs_[k].kind = st;
      continue;
    }
    ArcClass cur = arcs_[known].kind;
    for (int step = 1; step < range.arcs; ++step) {
      Arc& a = arcs_[range.first_arc + (known - range.first_arc + step) % range.arcs];
      if (a.kind == ArcClass::kUnclassified) {
        a.kind = cur;
      } else {
        cur = a.kind;
      }
    }
  }
}

Region Overlay::Select(BooleanOp op) {
  std::vector<Kept>& kept = kept_;
  kept.clear();
  const int edges_a = static_cast<int>(edges_[0].size());
  for (const Arc& a : arcs_) {
    const GreatCircle& c = *edges_[a.region][a.edge].c;
    const int key = a.region * edges_a + a.edge;
    bool keep = false, reverse = false;
    switch (op) {
      case BooleanOp::kIntersection:
        keep =
            a.kind == ArcClass::kInsideOther || (a.region == 0 && a.kind == ArcClass::kSharedSame);
        break;
      case BooleanOp::kUnion:
        keep =
            a.kind == ArcClass::kOutsideOther || (a.region == 0 && a.kind == ArcClass::kSharedSame);
        break;
      case BooleanOp::kDifference:
        if (a.region == 0) {
          keep = a.kind == ArcClass::kOutsideOther || a.kind == ArcClass::kSharedOpposite;
        } else {
          keep = reverse = a.kind == ArcClass::kInsideOther;
        }
        break;
    }
    if (!keep) continue;
    if (reverse) {
      kept.push_back(Kept{a.to, a.from, Reversed(c), key});
    } else {
      kept.push_back(Kept{a.from, a.to, c, key});
    }
  }

  Adjacency& outs = outs_;
  outs.Build(nodes_.size(), kept.size(), [&](std::size_t k) { return kept[k].from; });

  Region result;
  std::vector<char>& used = used_;
  used.assign(kept.size(), 0);
  std::vector<int>& seq = seq_;
  for (std::size_t k0 = 0; k0 < kept.size(); ++k0) {
    if (used[k0]) continue;
    seq.assign(1, static_cast<int>(k0));
    used[k0] = 1;
    int cur = static_cast<int>(k0);
    for (;;) {
      const int q = kept[cur].to;
      const std::span<const int> candidates = outs[q];
      if (candidates.empty()) {
        throw Error(ErrorCode::kPrecondition, "boolean: invalid input region (open boundary)");
      }
      int next = candidates[0];
      if (candidates.size() > 1) {
        // The next edge clockwise: the leaving edge with the largest counter-clockwise angle from
        // the incoming edge's back direction.
        const SphericalVertex& d = *nodes_[q];
        const GreatCircle back = Reversed(kept[cur].c);
        int next_q = g_.Quadrant(d, back, kept[next].c);
        for (std::size_t i = 1; i < candidates.size(); ++i) {
          const int cand = candidates[i];
          const int cq = g_.Quadrant(d, back, kept[cand].c);
          if (g_.AngleLess(d, next_q, kept[next].c, cq, kept[cand].c)) {
            next = cand;
            next_q = cq;
          }
        }
      }
      if (next == static_cast<int>(k0)) break;
      if (used[next]) {
        throw Error(ErrorCode::kPrecondition, "boolean: invalid input region (boundary branches)");
      }
      used[next] = 1;
      seq.push_back(next);
      cur = next;
    }
    // Re-join consecutive pieces of one input edge where nothing else meets the split point.
    Loop loop;
    const std::size_t n = seq.size();
    loop.vertices.reserve(n);
    loop.edges.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Kept& k = kept[seq[i]];
      const Kept& prev = kept[seq[(i + n - 1) % n]];
      if (prev.key == k.key && outs[k.from].size() == 1) continue;
      loop.vertices.push_back(*nodes_[k.from]);
      loop.edges.push_back(k.c);
    }
    if (loop.size() < 3) {
      throw Error(ErrorCode::kPrecondition, "boolean: invalid input region (degenerate loop)");
    }
    result.loops.push_back(std::move(loop));
  }
  return result;
}

}  // namespace nusselt::hemisphere::internal
