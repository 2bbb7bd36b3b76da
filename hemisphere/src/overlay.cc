// hemisphere/src/overlay.cc — building the overlay of two regions (overlay.h): flatten the
// loops, find proper crossings and vertex contacts, merge coincident nodes, split every edge at
// its contact points in exact order along it, and connect the arcs at their nodes.
#include "overlay.h"

#include <utility>

namespace nusselt::hemisphere::internal {

void Overlay::Flatten(int r) {
  for (const Loop& l : in_[r]->loops) {
    const int n = static_cast<int>(l.size());
    if (n < 3 || l.edges.size() != l.vertices.size()) {
      throw Error(ErrorCode::kPrecondition,
                  "boolean: a loop needs at least 3 vertices and one edge per vertex");
    }
    const int base = static_cast<int>(vertex_[r].size());
    LoopRange range;
    range.first_edge = base;
    range.edges = n;
    const int loop = static_cast<int>(loops_[r].size());
    loops_[r].push_back(range);
    for (int i = 0; i < n; ++i) {
      vertex_[r].push_back(&l.vertices[i]);
      NewNode(&l.vertices[i]);
    }
    for (int i = 0; i < n; ++i) {
      Edge e;
      e.loop = loop;
      e.fv = base + i;
      e.tv = base + (i + 1) % n;
      e.c = &l.edges[i];
      edges_[r].push_back(std::move(e));
    }
  }
}

// Node ids: the vertices of A, then those of B, then crossings, so vertex i of region r is node
// i (+ |A| for B).
void Overlay::ComputeSides() {
  const int nodes_a = static_cast<int>(vertex_[0].size());
  for (int r = 0; r < 2; ++r) {
    for (Edge& e : edges_[r]) {
      e.from = e.fv + (r == 1 ? nodes_a : 0);
      e.to = e.tv + (r == 1 ? nodes_a : 0);
    }
  }
  side_[0].assign(vertex_[0].size() * edges_[1].size(), kUnknown);
  side_[1].resize(vertex_[1].size() * edges_[0].size());
  std::size_t k = 0;
  for (const Edge& e : edges_[0]) {
    for (const SphericalVertex* v : vertex_[1]) {
      side_[1][k++] = static_cast<signed char>(ToInt(g_.Side(*v, *e.c)));
    }
  }
}

// Proper crossings: the interiors of an edge e of A and an edge f of B meet in one point. Then
// the endpoints of each lie strictly on opposite sides of the other's circle (an arc shorter than
// pi meets another great circle at most once, and if it meets it in its interior without lying
// on it, it crosses it). The crossing on e is s_e (n_e x n_f) with s_e = +1 when e leaves the
// positive side of f; on f it is s_f (n_f x n_e); both are the same point when s_e = -s_f.
//
// The sides of a's endpoints w.r.t. f are evaluated only when f does not lie strictly on one
// side of e's circle. That is all FindVertexContacts needs: if a vertex u of a lies on the closed
// arc f, then for the edge e of a starting at u either f lies in e's plane, or u is an endpoint
// of f, or f crosses e's circle at u (it meets that circle nowhere else); in each case f is not
// strictly on one side, so side(u, f) is known.
void Overlay::FindCrossings() {
  std::vector<Crossing>& found = found_;
  found.clear();
  for (std::size_t i = 0; i < edges_[0].size(); ++i) {
    for (std::size_t j = 0; j < edges_[1].size(); ++j) {
      Edge& e = edges_[0][i];
      Edge& f = edges_[1][j];
      const int f0 = SideOf(1, f.fv, static_cast<int>(i));
      const int f1 = SideOf(1, f.tv, static_cast<int>(i));
      if (f0 * f1 > 0) continue;
      const int e0 = SideOf(0, e.fv, static_cast<int>(j));
      const int e1 = SideOf(0, e.tv, static_cast<int>(j));
      if (f0 * f1 == 0 || e0 * e1 >= 0) continue;
      const int se = e0 > 0 ? 1 : -1;
      const int sf = f0 > 0 ? 1 : -1;
      if (se != -sf) continue;  // the arcs reach antipodal points of the two circles
      found.push_back(Crossing{static_cast<int>(i), static_cast<int>(j), se});
    }
  }
  crossings_.reserve(found.size());  // nodes_ point into it: no reallocation
  for (const Crossing& k : found) {
    Edge& e = edges_[0][k.i];
    Edge& f = edges_[1][k.j];
    crossings_.push_back(SphericalVertex::Implicit(*e.c, *f.c, SignOf(k.se)));
    const SphericalVertex& v = crossings_.back();
    const int node = NewNode(&v);
    // tau on e: (n_f x n_e) . se (n_e x n_f) has sign -se; on f: (n_e x n_f) . v has sign se.
    splits_.push_back(Split{0, k.i, PointOnCircle{v, *f.c, SignOf(-k.se), node}});
    splits_.push_back(Split{1, k.j, PointOnCircle{v, *e.c, SignOf(k.se), node}});
  }
}

// Vertices of one region on an edge circle of the other: located along the edge; coincidence
// with an endpoint merges the nodes, an interior point splits the edge.
void Overlay::FindVertexContacts() {
  const int nodes_a = static_cast<int>(vertex_[0].size());
  for (int r = 0; r < 2; ++r) {
    const int o = 1 - r;
    const std::size_t nv = vertex_[o].size();
    for (std::size_t i = 0; i < edges_[r].size(); ++i) {
      const signed char* row = side_[o].data() + i * nv;  // vertices of o w.r.t. edge i of r
      for (std::size_t j = 0; j < nv; ++j) {
        // (an unknown side of a vertex of a is not zero, see FindCrossings)
        if (row[j] != 0) continue;
        const int node = static_cast<int>(j) + (o == 1 ? nodes_a : 0);
        const PointOnCircle& u = Start(r, static_cast<int>(i));
        Edge& e = edges_[r][i];
        PointOnCircle w = g_.PlaceOnCircle(Vertex(o, static_cast<int>(j)), *e.c, node);
        switch (g_.Position(u, w, Vertex(r, e.tv))) {
          case PointOnArc::kAtStart:
            Unite(e.from, node);
            break;
          case PointOnArc::kAtEnd:
            Unite(e.to, node);
            break;
          case PointOnArc::kInterior:
            splits_.push_back(Split{r, static_cast<int>(i), std::move(w)});
            break;
          case PointOnArc::kOff:
            break;
        }
      }
    }
  }
}

// Coincident vertices of one region (loops touching at a point, a loop visiting a point twice)
// are distinct nodes unless the other region's boundary meets the point. That is harmless for
// arcs kept as they are (each node keeps its input pairing of arriving and leaving arcs), but
// arcs kept reversed (b in a∖b) bound the complementary sectors, whose pairing is the other one;
// so for them the point must be one node, traced by the clockwise rule.
void Overlay::MergeCoincident(int r) {
  const int base = r == 1 ? static_cast<int>(vertex_[0].size()) : 0;
  for (std::size_t i = 0; i < edges_[r].size(); ++i) {
    for (std::size_t j = 0; j < vertex_[r].size(); ++j) {
      const Edge& e = edges_[r][i];
      if (static_cast<int>(j) == e.fv || static_cast<int>(j) == e.tv) continue;
      const SphericalVertex& w = Vertex(r, static_cast<int>(j));
      if (g_.Side(w, *e.c) != Sign::Zero) continue;
      const PointOnCircle& u = Start(r, static_cast<int>(i));
      const PointOnCircle wc = g_.PlaceOnCircle(w, *edges_[r][i].c, -1);
      if (g_.Position(u, wc, Vertex(r, edges_[r][i].tv)) == PointOnArc::kAtStart) {
        Unite(edges_[r][i].from, base + static_cast<int>(j));
      }
    }
  }
}

// Orders each edge's contact points along it (all lie in its open arc, shorter than pi, so "b is
// less than pi ahead of a" is a strict order) and cuts the edge into arcs.
void Overlay::SplitEdges() {
  // By region, then edge (the flattened order of the loops), then along the edge.
  std::sort(splits_.begin(), splits_.end(), [&](const Split& p, const Split& q) {
    if (p.region != q.region) return p.region < q.region;
    if (p.edge != q.edge) return p.edge < q.edge;
    return g_.Ahead(p.at, q.at.v) > 0;
  });
  std::size_t next = 0;
  for (int r = 0; r < 2; ++r) {
    for (LoopRange& range : loops_[r]) {
      range.first_arc = static_cast<int>(arcs_.size());
      for (int ei = range.first_edge; ei < range.first_edge + range.edges; ++ei) {
        const Edge& e = edges_[r][ei];
        int prev = e.from;
        const PointOnCircle* last = nullptr;
        for (; next < splits_.size() && splits_[next].region == r && splits_[next].edge == ei;
             ++next) {
          const PointOnCircle& at = splits_[next].at;
          if (last && g_.Ahead(*last, at.v) == 0) {
            Unite(last->node, at.node);  // the same point twice
            continue;
          }
          arcs_.push_back(Arc{r, ei, prev, at.node});
          prev = at.node;
          last = &at;
        }
        arcs_.push_back(Arc{r, ei, prev, e.to});
      }
      range.arcs = static_cast<int>(arcs_.size()) - range.first_arc;
    }
  }
}

void Overlay::Connect() {
  const std::size_t n = nodes_.size();
  touch_[0].assign(n, 0);
  touch_[1].assign(n, 0);
  for (std::size_t k = 0; k < arcs_.size(); ++k) {
    Arc& a = arcs_[k];
    a.from = Find(a.from);
    a.to = Find(a.to);
    touch_[a.region][a.from] = 1;
    touch_[a.region][a.to] = 1;
  }
  out_.Build(n, arcs_.size(), [&](std::size_t k) { return arcs_[k].from; });
  in_arcs_.Build(n, arcs_.size(), [&](std::size_t k) { return arcs_[k].to; });
}

}  // namespace nusselt::hemisphere::internal
