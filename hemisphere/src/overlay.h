// hemisphere/src/overlay.h — internal: the overlay of the boundaries of two regions, the
// working state of every boolean operation of boolean.h (steps 1-4 of its algorithm). Building
// it (overlay.cc) finds the contacts and splits every edge at them; classifying and stitching it
// (arc_classification.cc) decides each piece's class and traces the result's loops.
#pragma once

#include <algorithm>
#include <span>
#include <vector>

#include "angular_tests.h"
#include "nusselt/hemisphere/boolean.h"

namespace nusselt::hemisphere::internal {

// Items grouped by node in one array (counting sort): the arcs leaving a node, say.
class Adjacency {
 public:
  template <class Key>
  void Build(std::size_t nodes, std::size_t items, Key key) {
    start_.assign(nodes + 1, 0);
    for (std::size_t i = 0; i < items; ++i) ++start_[key(i) + 1];
    for (std::size_t n = 0; n < nodes; ++n) start_[n + 1] += start_[n];
    items_.resize(items);
    for (std::size_t i = 0; i < items; ++i) items_[start_[key(i)]++] = static_cast<int>(i);
    for (std::size_t n = nodes; n > 0; --n) start_[n] = start_[n - 1];
    start_[0] = 0;
  }
  std::span<const int> operator[](int node) const {
    return std::span<const int>(items_.data() + start_[node], items_.data() + start_[node + 1]);
  }

 private:
  std::vector<int> start_, items_;
};

// The overlay of the boundaries of two regions, split at every mutual contact.
//
// One Overlay per thread is reused by every operation (Boolean): Run clears its vectors but keeps
// their capacity, so an operation allocates only its result. Nothing survives between runs but
// capacity (the input pointers it keeps are not used after Select).
class Overlay {
 public:
  Overlay() : g_(Vec3(0.0)) {}
  // merge_b: also identify coincident vertices of b among themselves (needed when b's arcs are
  // kept reversed, see MergeCoincident).
  void Run(const Vec3& x, const Region& a, const Region& b, bool merge_b) {
    g_ = AngularTests(x);
    in_[0] = &a;
    in_[1] = &b;
    const std::size_t na = a.vertex_count(), nb = b.vertex_count();
    for (int r = 0; r < 2; ++r) {
      vertex_[r].clear();
      edges_[r].clear();
      loops_[r].clear();
    }
    nodes_.clear();
    parent_.clear();
    crossings_.clear();
    starts_.clear();
    splits_.clear();
    arcs_.clear();
    starts_.reserve(na + nb);  // Start() hands out references: no reallocation
    for (int r = 0; r < 2; ++r) Flatten(r);
    ComputeSides();
    FindCrossings();
    FindVertexContacts();
    if (merge_b) MergeCoincident(1);
    SplitEdges();
    Connect();
    Classify(0);
    Classify(1);
  }

  Region Select(BooleanOp op);

 private:
  struct Edge {
    int loop = 0;          // index into loops_[region]
    int fv = 0, tv = 0;    // flattened indices of the start and end vertices
    int from = 0, to = 0;  // their nodes
    const GreatCircle* c = nullptr;
    int start = -1;  // index into starts_ of the start vertex on c (when needed)
  };
  // A contact point strictly inside edge `edge` of region `region`.
  struct Split {
    int region, edge;
    PointOnCircle at;
  };
  struct Crossing {
    int i, j, se;
  };
  struct Kept {
    int from, to;
    GreatCircle c;
    int key;  // the input edge it is a piece of
  };
  struct Arc {
    int region, edge;
    int from, to;  // nodes (union-find roots after Connect)
    ArcClass kind = ArcClass::kUnclassified;
  };
  struct LoopRange {
    int first_edge, edges;  // flattened edge range
    int first_arc = 0, arcs = 0;
  };

  const SphericalVertex& Vertex(int r, int i) const { return *vertex_[r][i]; }
  const PointOnCircle& Start(int r, int e) {
    Edge& ed = edges_[r][e];
    if (ed.start < 0) {
      ed.start = static_cast<int>(starts_.size());
      starts_.push_back(g_.PlaceOnCircle(Vertex(r, ed.fv), *ed.c, ed.from));
    }
    return starts_[ed.start];
  }
  // v must outlive the overlay (an input vertex, or an element of crossings_).
  int NewNode(const SphericalVertex* v) {
    nodes_.push_back(v);
    parent_.push_back(static_cast<int>(parent_.size()));
    return static_cast<int>(nodes_.size()) - 1;
  }
  int Find(int a) const {
    while (parent_[a] != a) a = parent_[a];
    return a;
  }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
    // Prefer an explicit representative: later predicates on it are cheaper.
    if (!nodes_[a]->is_explicit && nodes_[b]->is_explicit) nodes_[a] = nodes_[b];
  }
  // Side of vertex i of region r w.r.t. the circle of edge j of the other region. For b's
  // vertices all are computed up front; for a's only those FindCrossings needs (kUnknown else).
  static constexpr signed char kUnknown = 2;
  // (Stored edge by edge: the sides of all vertices of r w.r.t. one edge are contiguous.)
  signed char& SideSlot(int r, int i, int j) {
    return side_[r][static_cast<std::size_t>(j) * vertex_[r].size() + i];
  }
  int SideOf(int r, int i, int j) {
    signed char& s = SideSlot(r, i, j);
    if (s == kUnknown)
      s = static_cast<signed char>(ToInt(g_.Side(Vertex(r, i), *edges_[1 - r][j].c)));
    return s;
  }

  void Flatten(int r);
  void ComputeSides();
  void FindCrossings();
  void FindVertexContacts();
  void MergeCoincident(int r);
  void SplitEdges();
  void Connect();
  void Classify(int r);
  void RaysAt(int node, int region, std::vector<Ray>* rays) const;

  AngularTests g_;
  const Region* in_[2] = {nullptr, nullptr};
  std::vector<const SphericalVertex*> vertex_[2];
  std::vector<Edge> edges_[2];
  std::vector<LoopRange> loops_[2];
  std::vector<signed char> side_[2];
  std::vector<const SphericalVertex*> nodes_;  // a representative of each node
  std::vector<SphericalVertex> crossings_;     // the implicit vertices of proper crossings
  std::vector<PointOnCircle> starts_;
  std::vector<Split> splits_;
  std::vector<Crossing> found_;
  std::vector<Ray> rays_;
  std::vector<Kept> kept_;
  Adjacency outs_;
  std::vector<char> used_;
  std::vector<int> seq_;
  std::vector<int> parent_;
  std::vector<Arc> arcs_;
  Adjacency out_, in_arcs_;     // arcs leaving / arriving per node
  std::vector<char> touch_[2];  // node lies on region r's boundary
};

}  // namespace nusselt::hemisphere::internal
