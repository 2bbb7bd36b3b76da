// hemisphere/src/boolean.cc — exact overlay, classification and stitching of spherical regions
// (see boolean.h for the boundary model and the algorithm).
//
// Notation: a point of the sphere is a SphericalVertex (its direction d from x); a circle c has
// the oriented normal n_c; the travel direction along c at a point d of c is n_c x d, and the
// positive side of c (n_c . d > 0) is to the left of it.
#include "nusselt/hemisphere/boolean.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <utility>

#include "nusselt/robust/error.h"

namespace nusselt::hemisphere {
namespace {

using robust::ToInt;

constexpr Sign SignOf(int v) {
  return v > 0 ? Sign::Positive : (v < 0 ? Sign::Negative : Sign::Zero);
}
constexpr Sign SignOf(double v) {
  return v > 0 ? Sign::Positive : (v < 0 ? Sign::Negative : Sign::Zero);
}

// The coordinate plane through x with normal e_k: its side of a point is the sign of the point's
// k-th direction coordinate.
GreatCircle Axis(int k) {
  Vec3 n(0.0);
  n[k] = 1.0;
  return GreatCircle::Plane(n);
}

// +1 when a and b are the same GreatCircle value, -1 when one is the other reversed (Edge(b, a),
// Plane(-n)), 0 otherwise. Only a shortcut: different values may still be the same plane.
int Match(const GreatCircle& a, const GreatCircle& b) {
  if (a.is_plane() != b.is_plane()) return 0;
  if (a.is_plane()) {
    if (a.n() == b.n()) return 1;
    if (a.n() == -b.n()) return -1;
    return 0;
  }
  if (a.a() == b.a() && a.b() == b.b()) return 1;
  if (a.a() == b.b() && a.b() == b.a()) return -1;
  return 0;
}

// A point on a circle c, with a circle t through it that is not the plane of c, and
// tau = sign((n_t x n_c) . d): the side of t into which c's travel direction at d leads. The
// points d' of c with side(d', t) == tau form the open half circle ahead of d, those with
// side -tau the half behind, and side 0 means d' = +-d.
struct OnCircle {
  SphericalVertex v;
  GreatCircle t = GreatCircle::Plane(Vec3(0.0));
  Sign tau = Sign::Zero;
  int node = -1;
};

// Where a point of an edge's circle lies w.r.t. the edge (a closed arc shorter than pi).
enum class Pos { kOutside, kStart, kEnd, kInterior };

// A boundary arc of a region at a point d: leaving d along c, or arriving at d (then c is the
// arc's circle reversed: the direction from d back along the arc).
struct Ray {
  GreatCircle c;
  bool leaving;
};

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

// Class of an arc w.r.t. the other region.
enum class Status { kUnknown, kInside, kOutside, kSame, kOpposite };

// The exact tests, all signs of robust/ predicates on input points and circles.
class Geometry {
 public:
  explicit Geometry(const Vec3& x) : x_(x) {
    // Probe points x + lambda e_k, exactly: the k-th coordinate set to 0 (when x_k != 0) or 1, so
    // probe_k - x is a non-zero multiple of e_k. They only define circles through an explicit
    // point (Transverse, CircleThrough); any point would do, so nothing here is rounded.
    for (int k = 0; k < 3; ++k) {
      probe_[k] = x;
      probe_[k][k] = x[k] == 0.0 ? 1.0 : 0.0;
    }
  }

  Sign Side(const SphericalVertex& v, const GreatCircle& c) const { return v.SideOf(x_, c); }

  // Sign of the k-th coordinate of the direction of v.
  Sign CompSign(const SphericalVertex& v, int k) const {
    if (v.is_explicit) return SignOf(v.p[k] > x_[k] ? 1 : (v.p[k] < x_[k] ? -1 : 0));
    return Side(v, Axis(k));
  }

  // Whether two non-degenerate circles are the same plane (either orientation).
  bool Coplanar(const GreatCircle& c, const GreatCircle& d) const {
    if (Match(c, d) != 0) return true;
    if (!d.is_plane()) {
      return robust::CircleSide(x_, c, d.a()) == Sign::Zero &&
             robust::CircleSide(x_, c, d.b()) == Sign::Zero;
    }
    if (!c.is_plane()) {
      return robust::PlaneSide(x_, d.n(), c.a()) == Sign::Zero &&
             robust::PlaneSide(x_, d.n(), c.b()) == Sign::Zero;
    }
    for (int k = 0; k < 3; ++k) {
      if (robust::ImplicitSide(x_, c, d, Axis(k)) != Sign::Zero) return false;
    }
    return true;
  }

  // sign(n_c . e_k): (e_{k+1} x e_{k+2}) . n_c as an ImplicitSide of two coordinate planes.
  Sign NormalComp(const GreatCircle& c, int k) const {
    if (c.is_plane()) return SignOf(c.n()[k]);
    return robust::ImplicitSide(x_, Axis((k + 1) % 3), Axis((k + 2) % 3), c);
  }

  // For coplanar c and d: +1 when their normals point the same way, -1 when opposite.
  int SameOrientation(const GreatCircle& c, const GreatCircle& d) const {
    const int m = Match(c, d);
    if (m != 0) return m;
    for (int k = 0; k < 3; ++k) {
      const Sign s = NormalComp(c, k);
      if (s != Sign::Zero) return ToInt(s * NormalComp(d, k));
    }
    return 0;
  }

  // sign((n_d x n_c) . q) for a point q on both circles d and c (not the same plane): q is
  // parallel to n_d x n_c, so the sign is the product of the signs of one non-zero coordinate of
  // each. Equivalently, the side of d into which c's travel direction at q points.
  Sign TangentSide(const SphericalVertex& q, const GreatCircle& d, const GreatCircle& c) const {
    if (!q.is_explicit) {
      // q = s (n_c1 x n_c2): read the answer off the definition when {c1, c2} are {d, c}.
      int m1 = Match(q.c1, d), m2 = Match(q.c2, c);
      if (m1 != 0 && m2 != 0) return SignOf(q.sign * m1 * m2);
      m1 = Match(q.c1, c);
      m2 = Match(q.c2, d);
      if (m1 != 0 && m2 != 0) return SignOf(-q.sign * m1 * m2);
      for (int k = 0; k < 3; ++k) {
        const Sign a = robust::ImplicitSide(x_, d, c, Axis(k));
        if (a != Sign::Zero) return a * CompSign(q, k);
      }
      return Sign::Zero;
    }
    // The rounded difference is zero exactly when the exact one is: pick a non-zero coordinate.
    const Vec3 r = q.p - x_;
    int k = 0;
    if (std::fabs(r[1]) > std::fabs(r[k])) k = 1;
    if (std::fabs(r[2]) > std::fabs(r[k])) k = 2;
    return robust::ImplicitSide(x_, d, c, Axis(k)) * CompSign(q, k);
  }

  // A circle through the point q (on c) that is not the plane of c.
  GreatCircle Transverse(const SphericalVertex& q, const GreatCircle& c) const {
    if (!q.is_explicit) return Coplanar(q.c1, c) ? q.c2 : q.c1;
    // q - x lies in the plane of c; a probe direction e_k outside it gives a circle through q
    // and x that is neither degenerate nor c (at most two of three axes lie in a plane).
    for (int k = 0; k < 3; ++k) {
      if (robust::CircleSide(x_, c, probe_[k]) != Sign::Zero) {
        return GreatCircle::Edge(q.p, probe_[k]);
      }
    }
    throw Error(ErrorCode::kDegenerateInput, "boolean: degenerate edge circle");
  }

  // Some non-degenerate circle through the point q.
  GreatCircle CircleThrough(const SphericalVertex& q) const {
    if (!q.is_explicit) return q.c1;
    // e_k with k the smallest coordinate of q - x is not parallel to q - x.
    const Vec3 r = q.p - x_;
    int k = 0;
    if (std::fabs(r[1]) < std::fabs(r[k])) k = 1;
    if (std::fabs(r[2]) < std::fabs(r[k])) k = 2;
    return GreatCircle::Edge(q.p, probe_[k]);
  }

  OnCircle Make(const SphericalVertex& q, const GreatCircle& c, int node) const {
    OnCircle o;
    o.v = q;
    o.t = Transverse(q, c);
    o.tau = TangentSide(q, o.t, c);
    o.node = node;
    return o;
  }

  // For b on a's circle: +1 when b lies in the open half circle ahead of a, -1 in the half
  // behind, 0 when b = +-a.
  int Ahead(const OnCircle& a, const SphericalVertex& b) const {
    return ToInt(Side(b, a.t) * a.tau);
  }

  // Where the point w (on the circle of the edge from u to v) lies w.r.t. that edge.
  Pos Position(const OnCircle& u, const OnCircle& w, const SphericalVertex& v) const {
    const int a = Ahead(u, w.v);                             // w ahead of u?
    const int b = Ahead(w, v);                               // v ahead of w?
    if (a == 0) return b > 0 ? Pos::kStart : Pos::kOutside;  // w = u, or w = -u
    if (b == 0) return a > 0 ? Pos::kEnd : Pos::kOutside;    // w = v, or w = -v
    return a > 0 && b > 0 ? Pos::kInterior : Pos::kOutside;
  }

  // Counter-clockwise angle class of the directed circle g at the point d, relative to ref (both
  // through d): 0 (same direction), 1 (in (0, pi)), 2 (pi: opposite), 3 (in (pi, 2 pi)).
  // (TangentSide is zero exactly when the two circles through d are the same plane: otherwise
  // n_ref x n_g is a non-zero multiple of d.)
  int Quadrant(const SphericalVertex& d, const GreatCircle& ref, const GreatCircle& g) const {
    const Sign t = TangentSide(d, ref, g);
    if (t == Sign::Zero) return SameOrientation(ref, g) > 0 ? 0 : 2;
    return t == Sign::Positive ? 1 : 3;
  }
  // Whether g1 (in quadrant q1) comes strictly before g2 (in quadrant q2) counter-clockwise.
  bool AngleLess(const SphericalVertex& d, int q1, const GreatCircle& g1, int q2,
                 const GreatCircle& g2) const {
    if (q1 != q2) return q1 < q2;
    if (q1 == 0 || q1 == 2) return false;
    // Both in the same open half turn: g2 is after g1 when it points to g1's left (and at the
    // same angle when they are the same plane: TangentSide zero).
    return TangentSide(d, g1, g2) == Sign::Positive;
  }

 private:
  Vec3 x_;
  Vec3 probe_[3];
};

// The class of an arc leaving the point d in direction dir w.r.t. the region whose boundary arcs
// at d are `rays` (non-empty): the first ray met turning counter-clockwise from dir bounds the
// sector dir lies in. A leaving ray has the region on its left (counter-clockwise side), so dir
// just clockwise of it is outside; an arriving ray's back direction has the region on its right
// (clockwise side), so dir is inside. A ray in direction dir itself is a shared arc. forward:
// the classified arc leaves d (else it arrives at d and dir points back along it).
Status ClassifyAt(const Geometry& g, const SphericalVertex& d, const GreatCircle& dir, bool forward,
                  std::span<const Ray> rays) {
  std::size_t best = 0;
  int best_q = g.Quadrant(d, dir, rays[0].c);
  for (std::size_t i = 1; i < rays.size() && best_q != 0; ++i) {
    const int q = g.Quadrant(d, dir, rays[i].c);
    if (g.AngleLess(d, q, rays[i].c, best_q, rays[best].c)) {
      best = i;
      best_q = q;
    }
  }
  const Ray& r = rays[best];
  if (best_q == 0) return r.leaving == forward ? Status::kSame : Status::kOpposite;
  return r.leaving ? Status::kOutside : Status::kInside;
}

// The location, w.r.t. the region o, of the point p of the circle c (p not on o's boundary):
// walk along c from p to the first point z where c meets o's boundary (a vertex of o on c, or a
// proper crossing of an edge of o with c); the open arc from p to z does not meet the boundary,
// so p is where the direction from z back to p is (ClassifyAt). If c meets no boundary at all it
// lies entirely inside or outside o, and since o lies in a closed hemisphere it is outside.
Location Walk(const Geometry& g, const OnCircle& p, const GreatCircle& c, std::span<const Loop> o) {
  std::optional<OnCircle> best;
  int best_half = 0;  // 0: in (0, pi) ahead of p, 1: at pi (-p), 2: in (pi, 2 pi)
  const auto consider = [&](const OnCircle& q) {
    const int h = g.Ahead(p, q.v);
    const int half = h > 0 ? 0 : (h == 0 ? 1 : 2);
    if (!best || half < best_half || (half == best_half && half != 1 && g.Ahead(q, best->v) > 0)) {
      best = q;
      best_half = half;
    }
  };
  std::vector<Sign> sides;
  for (const Loop& l : o) {
    const std::size_t n = l.size();
    sides.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      sides[i] = g.Side(l.vertices[i], c);
      if (sides[i] == Sign::Zero) consider(g.Make(l.vertices[i], c, -1));
    }
    for (std::size_t i = 0; i < n; ++i) {
      const int s0 = ToInt(sides[i]), s1 = ToInt(sides[(i + 1) % n]);
      if (s0 * s1 >= 0) continue;
      // The edge leaves the positive side of c at n_e x n_c (enters it at the opposite point).
      const int s = s0 > 0 ? 1 : -1;
      OnCircle z;
      z.v = SphericalVertex::Implicit(l.edges[i], c, s);
      z.t = l.edges[i];
      z.tau = SignOf(s);  // (n_e x n_c) . s (n_e x n_c)
      consider(z);
    }
  }
  if (!best) return Location::kOutside;
  std::vector<Ray> rays;
  for (const Loop& l : o) {
    const std::size_t n = l.size();
    for (std::size_t i = 0; i < n; ++i) {
      const GreatCircle& e = l.edges[i];
      if (g.Side(best->v, e) != Sign::Zero) continue;
      const Pos pos =
          g.Position(g.Make(l.vertices[i], e, -1), g.Make(best->v, e, -1), l.vertices[(i + 1) % n]);
      if (pos == Pos::kStart || pos == Pos::kInterior) rays.push_back(Ray{e, true});
      if (pos == Pos::kEnd || pos == Pos::kInterior) rays.push_back(Ray{Reversed(e), false});
    }
  }
  if (rays.empty()) {
    throw Error(ErrorCode::kPrecondition, "boolean: invalid region (boundary point without edge)");
  }
  const Status st = ClassifyAt(g, best->v, Reversed(c), true, rays);
  if (st == Status::kInside) return Location::kInside;
  if (st == Status::kOutside) return Location::kOutside;
  throw Error(ErrorCode::kPrecondition, "boolean: invalid region (walk ran along an edge)");
}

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
    g_ = Geometry(x);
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
    OnCircle at;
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
    Status status = Status::kUnknown;
  };
  struct LoopRange {
    int first_edge, edges;  // flattened edge range
    int first_arc = 0, arcs = 0;
  };

  const SphericalVertex& Vertex(int r, int i) const { return *vertex_[r][i]; }
  const OnCircle& Start(int r, int e) {
    Edge& ed = edges_[r][e];
    if (ed.start < 0) {
      ed.start = static_cast<int>(starts_.size());
      starts_.push_back(g_.Make(Vertex(r, ed.fv), *ed.c, ed.from));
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

  Geometry g_;
  const Region* in_[2] = {nullptr, nullptr};
  std::vector<const SphericalVertex*> vertex_[2];
  std::vector<Edge> edges_[2];
  std::vector<LoopRange> loops_[2];
  std::vector<signed char> side_[2];
  std::vector<const SphericalVertex*> nodes_;  // a representative of each node
  std::vector<SphericalVertex> crossings_;     // the implicit vertices of proper crossings
  std::vector<OnCircle> starts_;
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
    crossings_.push_back(SphericalVertex::Implicit(*e.c, *f.c, k.se));
    const SphericalVertex& v = crossings_.back();
    const int node = NewNode(&v);
    // tau on e: (n_f x n_e) . se (n_e x n_f) has sign -se; on f: (n_e x n_f) . v has sign se.
    splits_.push_back(Split{0, k.i, OnCircle{v, *f.c, SignOf(-k.se), node}});
    splits_.push_back(Split{1, k.j, OnCircle{v, *e.c, SignOf(k.se), node}});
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
        const OnCircle& u = Start(r, static_cast<int>(i));
        Edge& e = edges_[r][i];
        OnCircle w = g_.Make(Vertex(o, static_cast<int>(j)), *e.c, node);
        switch (g_.Position(u, w, Vertex(r, e.tv))) {
          case Pos::kStart:
            Unite(e.from, node);
            break;
          case Pos::kEnd:
            Unite(e.to, node);
            break;
          case Pos::kInterior:
            splits_.push_back(Split{r, static_cast<int>(i), std::move(w)});
            break;
          case Pos::kOutside:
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
      const OnCircle& u = Start(r, static_cast<int>(i));
      const OnCircle wc = g_.Make(w, *edges_[r][i].c, -1);
      if (g_.Position(u, wc, Vertex(r, edges_[r][i].tv)) == Pos::kStart) {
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
        const OnCircle* last = nullptr;
        for (; next < splits_.size() && splits_[next].region == r && splits_[next].edge == ei;
             ++next) {
          const OnCircle& at = splits_[next].at;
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
        a.status = ClassifyAt(g_, *nodes_[a.from], c, true, rays);
      } else if (touch_[o][a.to]) {
        RaysAt(a.to, o, &rays);
        a.status = ClassifyAt(g_, *nodes_[a.to], Reversed(c), false, rays);
      }
      if (a.status != Status::kUnknown && known < 0) known = k;
    }
    if (known < 0) {
      const OnCircle& p = Start(r, range.first_edge);
      const Location at = Walk(g_, p, *edges_[r][range.first_edge].c, in_[o]->loops);
      const Status st = at == Location::kInside ? Status::kInside : Status::kOutside;
      for (int k = range.first_arc; k < range.first_arc + range.arcs; ++k) arcs_[k].status = st;
      continue;
    }
    Status cur = arcs_[known].status;
    for (int step = 1; step < range.arcs; ++step) {
      Arc& a = arcs_[range.first_arc + (known - range.first_arc + step) % range.arcs];
      if (a.status == Status::kUnknown) {
        a.status = cur;
      } else {
        cur = a.status;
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
        keep = a.status == Status::kInside || (a.region == 0 && a.status == Status::kSame);
        break;
      case BooleanOp::kUnion:
        keep = a.status == Status::kOutside || (a.region == 0 && a.status == Status::kSame);
        break;
      case BooleanOp::kDifference:
        if (a.region == 0) {
          keep = a.status == Status::kOutside || a.status == Status::kOpposite;
        } else {
          keep = reverse = a.status == Status::kInside;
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

}  // namespace

std::vector<Vec3> Loop::Directions(const Vec3& x) const {
  std::vector<Vec3> out;
  out.reserve(vertices.size());
  for (const SphericalVertex& v : vertices) out.push_back(v.Direction(x));
  return out;
}

std::size_t Region::vertex_count() const {
  std::size_t n = 0;
  for (const Loop& l : loops) n += l.size();
  return n;
}

Loop LoopFromPoints(std::span<const Vec3> p) {
  Loop l;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    l.vertices.push_back(SphericalVertex::Explicit(p[i]));
    l.edges.push_back(GreatCircle::Edge(p[i], p[(i + 1) % n]));
  }
  return l;
}

Region RegionFromConvex(const ConvexPolygon& p) {
  Region r;
  if (p.empty()) return r;
  r.loops.push_back(Loop{p.vertices, p.edges});
  return r;
}

Region RegionFromPoints(std::span<const Vec3> p) {
  Region r;
  if (!p.empty()) r.loops.push_back(LoopFromPoints(p));
  return r;
}

Region HemisphereRegion(const Vec3& n) {
  if (n.x == 0.0 && n.y == 0.0 && n.z == 0.0) {
    throw Error(ErrorCode::kDegenerateInput, "HemisphereRegion: the normal is zero");
  }
  if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) {
    throw Error(ErrorCode::kNonFiniteInput, "HemisphereRegion: non-finite normal");
  }
  // k3: the largest coordinate of n (non-zero); P1 = n x e_k1, P2 = n x e_k2 with (k1, k2, k3)
  // cyclic are on the horizon and independent. (P1 x P2) . n = |n|^2 n_k3, so P2 lies less than
  // pi ahead of P1 along Plane(n) exactly when n_k3 > 0.
  int k3 = 0;
  if (std::fabs(n[1]) > std::fabs(n[k3])) k3 = 1;
  if (std::fabs(n[2]) > std::fabs(n[k3])) k3 = 2;
  const int k1 = (k3 + 1) % 3, k2 = (k3 + 2) % 3;
  const GreatCircle h = GreatCircle::Plane(n);
  const int s = n[k3] > 0 ? 1 : -1;
  Loop l;
  l.vertices = {
      SphericalVertex::Implicit(h, Axis(k1), 1), SphericalVertex::Implicit(h, Axis(k2), s),
      SphericalVertex::Implicit(h, Axis(k1), -1), SphericalVertex::Implicit(h, Axis(k2), -s)};
  l.edges.assign(4, h);
  Region r;
  r.loops.push_back(std::move(l));
  return r;
}

Region Boolean(const Vec3& x, const Region& a, const Region& b, BooleanOp op) {
  if (a.empty() || b.empty()) {
    switch (op) {
      case BooleanOp::kIntersection:
        return Region{};
      case BooleanOp::kDifference:
        return a;
      case BooleanOp::kUnion:
        return a.empty() ? b : a;
    }
  }
  thread_local Overlay overlay;
  overlay.Run(x, a, b, op == BooleanOp::kDifference);
  return overlay.Select(op);
}

Region Intersection(const Vec3& x, const Region& a, const Region& b) {
  return Boolean(x, a, b, BooleanOp::kIntersection);
}
Region Difference(const Vec3& x, const Region& a, const Region& b) {
  return Boolean(x, a, b, BooleanOp::kDifference);
}
Region Union(const Vec3& x, const Region& a, const Region& b) {
  return Boolean(x, a, b, BooleanOp::kUnion);
}

Location Locate(const Vec3& x, const Region& r, const SphericalVertex& q) {
  const Geometry g(x);
  for (const Loop& l : r.loops) {
    const std::size_t n = l.size();
    for (std::size_t i = 0; i < n; ++i) {
      const GreatCircle& e = l.edges[i];
      if (g.Side(q, e) != Sign::Zero) continue;
      if (g.Position(g.Make(l.vertices[i], e, -1), g.Make(q, e, -1), l.vertices[(i + 1) % n]) !=
          Pos::kOutside) {
        return Location::kBoundary;
      }
    }
  }
  const GreatCircle c = g.CircleThrough(q);
  return Walk(g, g.Make(q, c, -1), c, r.loops);
}

double SolidAngle(const Vec3& x, const Region& r, const Vec3& n) {
  double sum = 0.0;
  for (const Loop& l : r.loops) {
    sum += SolidAngle(std::span<const Vec3>(MeasureDirections(x, l.vertices, l.edges)), n);
  }
  return sum;
}

PolygonMeasure Measure(const Vec3& x, const Region& r, const Vec3& n) {
  PolygonMeasure sum;
  for (const Loop& l : r.loops) {
    const PolygonMeasure m =
        Measure(std::span<const Vec3>(MeasureDirections(x, l.vertices, l.edges)), n);
    sum.form_factor += m.form_factor;
    sum.solid_angle += m.solid_angle;
  }
  return sum;
}

// A loop of a valid region in the closed hemisphere of n bounds a hole exactly when the region
// to its left (the loop alone, by the left rule) contains the points below the horizon. Test one:
// on a circle c through a vertex of the loop (not the horizon), the implicit point of c and a
// coordinate plane that lies strictly below the horizon; c meets the loop, so the walk along it
// ends on the loop (the "no contact" case, which needs a region in a hemisphere, cannot occur).
RegionTopology Topology(const Vec3& x, const Region& r, const Vec3& n) {
  const Geometry g(x);
  const GreatCircle h = GreatCircle::Plane(n);
  RegionTopology t;
  for (const Loop& l : r.loops) {
    if (l.size() == 0) continue;
    GreatCircle c = g.CircleThrough(l.vertices[0]);
    if (g.Coplanar(c, h)) c = g.Transverse(l.vertices[0], h);  // the vertex is on the horizon
    std::optional<SphericalVertex> below;
    for (int k = 0; k < 3 && !below; ++k) {
      const SphericalVertex p = SphericalVertex::Implicit(c, Axis(k), 1);
      const Sign s = g.Side(p, h);
      if (s != Sign::Zero)
        below = SphericalVertex::Implicit(c, Axis(k), s == Sign::Positive ? -1 : 1);
    }
    if (!below) throw Error(ErrorCode::kDegenerateInput, "Topology: degenerate circle");
    const Location at = Walk(g, g.Make(*below, c, -1), c, std::span<const Loop>(&l, 1));
    if (at == Location::kInside) {
      ++t.holes;
    } else {
      ++t.pieces;
    }
  }
  return t;
}

bool IsValid(const Vec3& x, const Region& r, std::string* why, const Vec3* n) {
  const Geometry g(x);
  const auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  struct E {
    const SphericalVertex* from;
    const SphericalVertex* to;
    const GreatCircle* c;
    int prev;  // the edge arriving at `from`
  };
  std::vector<E> edges;
  for (std::size_t li = 0; li < r.loops.size(); ++li) {
    const Loop& l = r.loops[li];
    const std::size_t m = l.size();
    if (m < 3) return fail("loop " + std::to_string(li) + " has fewer than 3 vertices");
    if (l.edges.size() != m) return fail("loop " + std::to_string(li) + ": edge count");
    const int base = static_cast<int>(edges.size());
    for (std::size_t i = 0; i < m; ++i) {
      edges.push_back(E{&l.vertices[i], &l.vertices[(i + 1) % m], &l.edges[i],
                        base + static_cast<int>((i + m - 1) % m)});
    }
  }
  const std::size_t ne = edges.size();
  std::vector<OnCircle> starts(ne);
  for (std::size_t i = 0; i < ne; ++i) {
    const E& e = edges[i];
    const std::string name = "edge " + std::to_string(i);
    // A degenerate circle (zero normal) is caught by Make (no transverse circle) or by tau = 0.
    if (g.Side(*e.from, *e.c) != Sign::Zero || g.Side(*e.to, *e.c) != Sign::Zero) {
      return fail(name + ": an endpoint is not on its circle");
    }
    try {
      starts[i] = g.Make(*e.from, *e.c, -1);
    } catch (const Error&) {
      return fail(name + ": degenerate circle");
    }
    if (starts[i].tau == Sign::Zero || g.Ahead(starts[i], *e.to) <= 0) {
      return fail(name + ": end not strictly less than pi ahead of start");
    }
    if (n && g.Side(*e.from, GreatCircle::Plane(*n)) == Sign::Negative) {
      return fail(name + ": start below the horizon");
    }
  }
  // Vertices on edge interiors, and coincident vertices.
  std::vector<std::vector<int>> same(ne);  // vertices (by edge index of the edge they start)
  for (std::size_t i = 0; i < ne; ++i) {
    for (std::size_t j = 0; j < ne; ++j) {
      const SphericalVertex& w = *edges[j].from;
      if (g.Side(w, *edges[i].c) != Sign::Zero) continue;
      const Pos pos = g.Position(starts[i], g.Make(w, *edges[i].c, -1), *edges[i].to);
      if (pos == Pos::kInterior) {
        return fail("vertex of edge " + std::to_string(j) + " inside edge " + std::to_string(i));
      }
      if (pos == Pos::kStart) same[i].push_back(static_cast<int>(j));
    }
  }
  // Crossings and coincident edges.
  for (std::size_t i = 0; i < ne; ++i) {
    for (std::size_t j = i + 1; j < ne; ++j) {
      const E& e = edges[i];
      const E& f = edges[j];
      const int f0 = ToInt(g.Side(*f.from, *e.c)), f1 = ToInt(g.Side(*f.to, *e.c));
      const int e0 = ToInt(g.Side(*e.from, *f.c)), e1 = ToInt(g.Side(*e.to, *f.c));
      if (f0 * f1 < 0 && e0 * e1 < 0 && (e0 > 0 ? 1 : -1) == -(f0 > 0 ? 1 : -1)) {
        return fail("edges " + std::to_string(i) + " and " + std::to_string(j) + " cross");
      }
      if (f0 == 0 && f1 == 0) {
        const Pos p0 = g.Position(starts[i], g.Make(*f.from, *e.c, -1), *e.to);
        const Pos p1 = g.Position(starts[i], g.Make(*f.to, *e.c, -1), *e.to);
        if ((p0 == Pos::kStart && p1 == Pos::kEnd) || (p0 == Pos::kEnd && p1 == Pos::kStart)) {
          return fail("edges " + std::to_string(i) + " and " + std::to_string(j) + " coincide");
        }
      }
    }
  }
  // Around every point, leaving and arriving edges alternate.
  std::vector<Ray> rays;
  std::vector<int> quadrant;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < ne; ++i) {
    rays.clear();
    for (int j : same[i]) {
      rays.push_back(Ray{*edges[j].c, true});
      rays.push_back(Ray{Reversed(*edges[edges[j].prev].c), false});
    }
    const SphericalVertex& d = *edges[i].from;
    quadrant.resize(rays.size());
    order.resize(rays.size());
    for (std::size_t k = 0; k < rays.size(); ++k) {
      quadrant[k] = g.Quadrant(d, rays[0].c, rays[k].c);
      order[k] = k;
    }
    const auto less = [&](std::size_t p, std::size_t q) {
      return g.AngleLess(d, quadrant[p], rays[p].c, quadrant[q], rays[q].c);
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t p = order[k], q = order[(k + 1) % order.size()];
      if (rays[p].leaving == rays[q].leaving) {
        return fail("edges at the start of edge " + std::to_string(i) + " do not alternate");
      }
      if (k + 1 < order.size() && !less(p, q)) {
        return fail("two edges at the start of edge " + std::to_string(i) +
                    " leave in the same direction");
      }
    }
  }
  return true;
}

}  // namespace nusselt::hemisphere
