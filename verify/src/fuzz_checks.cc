// verify/src/fuzz_checks.cc — the checks of the fuzz campaign (fuzz_checks.h).
#include "fuzz_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <utility>

#include <glm/geometric.hpp>

#include "cases.h"
#include "clip_campaign.h"
#include "fuzz_reference.h"
#include "nef_check.h"
#include "nusselt/hemisphere/face_decomposition.h"
#include "nusselt/hemisphere/polygon_bsp.h"
#include "nusselt/octree/bounds.h"
#include "nusselt/octree/octree.h"
#include "nusselt/robust/constructions.h"
#include "nusselt/robust/error.h"
#include "nusselt/scene/exact_scene.h"
#include "predicate_campaign.h"
#include "rng.h"

namespace nusselt::verify {
namespace {

using robust::GreatCircle;
using robust::Sign;

constexpr double kEps = 0x1p-53;
constexpr double kVisibilityTolerance = 1e-12;  // form factors (absolute), H (relative)
constexpr double kMeasureRelative = 1e-12;
constexpr double kMeasurePerimeter = 64 * kEps;
constexpr std::size_t kKeepDetails = 3;  // disagreement messages kept per check and case

void Disagree(CheckResult& r, std::string what) {
  ++r.disagreement_count;
  if (r.disagreements.size() < kKeepDetails) r.disagreements.push_back(std::move(what));
}

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string ErrorText(const std::exception& e) {
  if (const auto* ne = dynamic_cast<const Error*>(&e)) {
    return std::string("nusselt::Error ") + ErrorCodeName(ne->code()) + ": " + e.what();
  }
  return std::string("exception: ") + e.what();
}

// The per-check stream of a case: deterministic in (seed, index, check).
SplitMixStream Stream(const FuzzCase& c, std::uint64_t tag) {
  return SplitMixStream(c.seed, c.index, tag);
}

struct Edge {
  Vec3 a, b;
};

std::vector<Vec3> Points(const FuzzCase& c) {
  std::vector<Vec3> p;
  for (const FuzzFace& f : c.faces)
    p.insert(p.end(), f.face.vertices.begin(), f.face.vertices.end());
  return p;
}
std::vector<Edge> Edges(const FuzzCase& c) {
  std::vector<Edge> e;
  for (const FuzzFace& f : c.faces) {
    const std::vector<Vec3>& v = f.face.vertices;
    for (std::size_t i = 0; i < v.size(); ++i) e.push_back(Edge{v[i], v[(i + 1) % v.size()]});
  }
  return e;
}

// Calls fn(i) for every i < n when n <= k, else for k indices drawn from r.
template <class Fn>
void ForSample(SplitMixStream& r, std::size_t n, std::size_t k, Fn fn) {
  if (n == 0) return;
  if (n <= k) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
  } else {
    for (std::size_t j = 0; j < k; ++j) fn(static_cast<std::size_t>(r.Next() % n));
  }
}

// ---------------------------------------------------------------------------------------------
// predicates

CheckResult CheckPredicates(const FuzzCase& c, const CheckOptions&) {
  CheckResult r;
  r.name = "predicates";
  const std::vector<Vec3> pts = Points(c);
  const std::vector<Edge> edges = Edges(c);
  if (pts.empty()) return r;
  r.applied = true;
  SplitMixStream s = Stream(c, 0x70726564ULL);
  const auto compare = [&](const char* name, const std::string& verdict, const std::string& text) {
    ++r.comparisons;
    if (!verdict.empty()) Disagree(r, std::string(name) + ": " + verdict + "\n" + text);
  };
  // Orient(x, a, b, q): which side of an edge's great circle a point lies on.
  ForSample(s, edges.size() * pts.size(), 48, [&](std::size_t i) {
    const Edge& e = edges[i / pts.size()];
    const OrientCase k{c.x, e.a, e.b, pts[i % pts.size()]};
    compare("orient", CheckPredicateCase(k), Describe(k));
  });
  // Orient(p0, p1, p2, q): the 3D BSP's plane side of a vertex (and of x).
  ForSample(s, c.faces.size() * (pts.size() + 1), 24, [&](std::size_t i) {
    const FuzzFace& f = c.faces[i / (pts.size() + 1)];
    const std::size_t j = i % (pts.size() + 1);
    const std::vector<Vec3>& v = f.face.vertices;
    const OrientCase k{v[0], v[1], v[2], j == pts.size() ? c.x : pts[j]};
    compare("orient", CheckPredicateCase(k), Describe(k));
  });
  ForSample(s, pts.size(), 32, [&](std::size_t i) {
    const PlaneSideCase k{c.x, c.n, pts[i]};
    compare("plane_side", CheckPredicateCase(k), Describe(k));
  });
  // Circles: the edges' and the horizon.
  std::vector<GreatCircle> circles;
  for (const Edge& e : edges) circles.push_back(GreatCircle::Edge(e.a, e.b));
  circles.push_back(GreatCircle::Plane(c.n));
  const std::size_t nc = circles.size();
  ForSample(s, nc * nc * nc, 32, [&](std::size_t i) {
    const ImplicitSideCase k{c.x, circles[i % nc], circles[(i / nc) % nc], circles[i / (nc * nc)]};
    compare("implicit_side", CheckPredicateCase(k), Describe(k));
  });
  ForSample(s, edges.size() * nc * nc, 24, [&](std::size_t i) {
    const Edge& e = edges[i / (nc * nc)];
    const CompareAlongArcCase k{c.x, e.a, e.b, circles[i % nc], circles[(i / nc) % nc]};
    compare("compare_along_arc", CheckPredicateCase(k), Describe(k));
  });
  return r;
}

// ---------------------------------------------------------------------------------------------
// split

std::string PolygonText(std::span<const Vec3> p) {
  std::string out;
  for (const Vec3& v : p)
    out += "  " + HexDouble(v.x) + " " + HexDouble(v.y) + " " + HexDouble(v.z) + "\n";
  return out;
}

CheckResult CheckSplit(const FuzzCase& c, const CheckOptions&) {
  CheckResult r;
  r.name = "split";
  SplitMixStream s = Stream(c, 0x73706c74ULL);
  const std::size_t m = c.faces.size();
  int done = 0;
  for (int tries = 0; tries < 64 && done < 4 && m >= 2; ++tries) {
    const std::size_t i = s.Next() % m, j = s.Next() % m;
    if (i == j) continue;
    const std::vector<Vec3>& poly = c.faces[i].face.vertices;
    const std::vector<Vec3>& pl = c.faces[j].face.vertices;
    bool pos = false, neg = false;
    for (const Vec3& v : poly) {
      const Sign o = robust::Orient(pl[0], pl[1], pl[2], v);
      pos |= o == Sign::Positive;
      neg |= o == Sign::Negative;
    }
    if (!pos || !neg) continue;
    ++done;
    r.applied = true;
    ++r.comparisons;
    try {
      const hemisphere::PlaneSplit ours = hemisphere::SplitByPlane(poly, pl[0], pl[1], pl[2]);
      const SplitCheck k = CheckSplitAgainstCgal(poly, pl[0], pl[1], pl[2], ours);
      if (!k.agrees) {
        Disagree(r, "face " + std::to_string(i) + " split by the plane of face " +
                        std::to_string(j) + ": " + k.detail);
      }
    } catch (const std::exception& e) {
      Disagree(r, "face " + std::to_string(i) + " by face " + std::to_string(j) + ": " +
                      ErrorText(e) + "\n" + PolygonText(poly));
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// clip_nef

CheckResult CheckClipNef(const FuzzCase& c, const CheckOptions& options) {
  CheckResult r;
  r.name = "clip_nef";
  if (!options.nef || c.faces.size() < 2) return r;
  SplitMixStream s = Stream(c, 0x6e6566ULL);
  const std::size_t m = c.faces.size();
  for (int tries = 0; tries < 16; ++tries) {
    const std::size_t i = s.Next() % m, j = s.Next() % m;
    if (i == j) continue;
    auto a = ConvexClipPolygon(c.x, c.faces[i].face.vertices);
    auto b = ConvexClipPolygon(c.x, c.faces[j].face.vertices);
    if (!a || !b) continue;
    a->clip_to_horizon = b->clip_to_horizon = true;
    ClipPair pair{c.x, c.n, *a, *b};
    r.applied = true;
    ++r.comparisons;
    const ClipCheck k = CheckAgainstNef(pair);
    const std::string verdict = NefDisagreement(k);
    if (!verdict.empty()) {
      Disagree(r, "faces " + std::to_string(i) + " and " + std::to_string(j) + ":\n" + verdict +
                      Describe(pair));
    }
    break;
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// visibility

// The case's faces in some order: face j is c.faces[original[j]], with that face's index as its
// rank (so that coplanar faces keep their order whatever the order given).
struct OrderedFaces {
  std::vector<scene::Face> faces;
  std::vector<scene::SideRadiosity> radiosity;
  std::vector<int> original;
};

OrderedFaces InOrder(const FuzzCase& c, std::vector<int> order) {
  OrderedFaces o;
  for (int k : order) {
    const FuzzFace& f = c.faces[static_cast<std::size_t>(k)];
    o.faces.push_back(f.face);
    o.radiosity.push_back(scene::SideRadiosity{f.radiosity, Vec3(0.0)});
  }
  o.original = std::move(order);
  return o;
}
OrderedFaces AsGiven(const FuzzCase& c) {
  std::vector<int> order(c.faces.size());
  std::iota(order.begin(), order.end(), 0);
  return InOrder(c, std::move(order));
}

// Irradiance over the faces; fragments report the original face index.
scene::PointIrradiance IrradianceOf(const OrderedFaces& o, const FuzzCase& c,
                                    const scene::IrradianceOptions& options) {
  const scene::ExactScene exact(o.faces, o.radiosity, o.original);
  scene::PointIrradiance p = scene::Irradiance(exact, c.x, c.n, options);
  for (scene::FaceFragment& f : p.fragments) f.face = o.original[static_cast<std::size_t>(f.face)];
  return p;
}

using FragmentMap = std::map<std::pair<int, bool>, double>;
FragmentMap Fragments(const scene::PointIrradiance& p) {
  FragmentMap m;
  for (const scene::FaceFragment& f : p.fragments) m[{f.face, f.front}] += f.form_factor;
  return m;
}

void Invariants(CheckResult& r, const scene::PointIrradiance& p, bool closed, const char* run) {
  const std::string tag = std::string(" (") + run + ")";
  ++r.comparisons;
  if (!(p.covered >= -kVisibilityTolerance && p.covered <= 1.0 + kVisibilityTolerance)) {
    Disagree(r, "covered = " + Num(p.covered) + " outside [0, 1]" + tag);
  }
  double sum = 0.0;
  for (const scene::FaceFragment& f : p.fragments) {
    sum += f.form_factor;
    ++r.comparisons;
    if (!(f.form_factor >= -kVisibilityTolerance) || !(f.solid_angle >= -kVisibilityTolerance)) {
      Disagree(r, "face " + std::to_string(f.face) + ": negative fragment (form factor " +
                      Num(f.form_factor) + ", solid angle " + Num(f.solid_angle) + ")" + tag);
    }
  }
  ++r.comparisons;
  if (!(std::fabs(sum - p.covered) <= kVisibilityTolerance)) {
    Disagree(r, "covered = " + Num(p.covered) + " but the fragments sum to " + Num(sum) + tag);
  }
  if (closed) {
    ++r.comparisons;
    if (!(std::fabs(p.covered - 1.0) <= kVisibilityTolerance)) {
      Disagree(r, "closed scene: covered = " + Num(p.covered) +
                      ", |covered - 1| = " + Num(std::fabs(p.covered - 1.0)) + " > 1e-12" + tag);
    }
  }
}

// The answers for two orders of the same faces: the same covered and per-face form factors to
// 1e-12, the same H to 1e-12 relative (plus 1e-12 times the largest radiosity).
void CompareOrders(CheckResult& r, const FuzzCase& c, const scene::PointIrradiance& p1,
                   const scene::PointIrradiance& p2, const char* how) {
  const std::string after = std::string(" (given order vs ") + how + ")";
  ++r.comparisons;
  if (!(std::fabs(p1.covered - p2.covered) <= kVisibilityTolerance)) {
    Disagree(r, "order dependence: covered " + Num(p1.covered) + " vs " + Num(p2.covered) + after);
  }
  const FragmentMap f1 = Fragments(p1), f2 = Fragments(p2);
  FragmentMap all = f1;
  all.insert(f2.begin(), f2.end());
  for (const auto& entry : all) {
    const auto& key = entry.first;
    const auto a = f1.find(key), b = f2.find(key);
    const double va = a == f1.end() ? 0.0 : a->second, vb = b == f2.end() ? 0.0 : b->second;
    ++r.comparisons;
    if (!(std::fabs(va - vb) <= kVisibilityTolerance)) {
      Disagree(r, "order dependence: face " + std::to_string(key.first) +
                      (key.second ? " (front)" : " (back)") + " form factor " + Num(va) + " vs " +
                      Num(vb) + after);
    }
  }
  double bmax = 0.0;
  for (const FuzzFace& f : c.faces) {
    bmax = std::max({bmax, f.radiosity.x, f.radiosity.y, f.radiosity.z});
  }
  for (int k = 0; k < 3; ++k) {
    ++r.comparisons;
    const double h1 = p1.H[k], h2 = p2.H[k];
    const double tol = kVisibilityTolerance * (std::max(std::fabs(h1), std::fabs(h2)) + bmax);
    if (!(std::fabs(h1 - h2) <= tol)) {
      Disagree(r, "order dependence: H[" + std::to_string(k) + "] " + Num(h1) + " vs " + Num(h2) +
                      after);
    }
  }
}

// Exactly planar: every vertex on the plane of some non-collinear vertex triple (robust::Orient
// decides both; a triple is collinear when it has zero orientation with three points off it in
// independent directions).
bool ExactlyPlanar(const std::vector<Vec3>& v) {
  for (std::size_t t = 1; t + 1 < v.size(); ++t) {
    bool collinear = true;
    for (int k = 0; k < 3 && collinear; ++k) {
      Vec3 q = v[0];
      q[k] += std::max(1.0, std::fabs(q[k]));
      collinear = robust::Orient(v[0], v[t], v[t + 1], q) == Sign::Zero;
    }
    if (collinear) continue;
    for (const Vec3& q : v) {
      if (robust::Orient(v[0], v[t], v[t + 1], q) != Sign::Zero) return false;
    }
    return true;
  }
  return false;
}

// How much the 3D BSP's rounded splits can move geometry, relative to x's distance from the
// split face: the largest, over faces i whose vertices the plane of a face j strictly separates
// (what the BSP may split), of delta / dist(x, plane of i), delta a first-order estimate of the
// position error of a crossing point (the error of t = A / (A - B) from the rounding of A and B,
// times the edge length, plus the rounding of the point). Where it exceeds 1e-12 the pieces as
// built differ from the faces by more than the order comparisons' tolerance as seen from x —
// nearly parallel planes (a few ulps apart) or huge faces close to x — and visibility compares
// no orders (the design rounds split points once, polygon_bsp.h); 0 when nothing is split.
double SplitConditioning(const FuzzCase& c) {
  const auto inf_norm = [](const Vec3& v) {
    return std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z)));
  };
  // The exact planar convex pieces the scene is built from (exact_scene.h): non-planar faces are
  // split into triangles there, and the BSP splits pieces by pieces' planes.
  std::vector<std::vector<Vec3>> pieces;
  for (const FuzzFace& f : c.faces) {
    try {
      for (std::vector<Vec3>& q : hemisphere::ConvexPieces(f.face.vertices))
        pieces.push_back(std::move(q));
    } catch (const std::exception&) {
      // Visibility reports the face; nothing to estimate here.
    }
  }
  double worst = 0.0;
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    const std::vector<Vec3>& pl = pieces[j];
    const Vec3 nj = robust::CircleNormal(pl[0], GreatCircle::Edge(pl[1], pl[2]));
    if (nj == Vec3(0.0)) continue;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (i == j) continue;
      const std::vector<Vec3>& v = pieces[i];
      std::vector<Sign> s(v.size());
      bool pos = false, neg = false;
      for (std::size_t k = 0; k < v.size(); ++k) {
        s[k] = robust::Orient(pl[0], pl[1], pl[2], v[k]);
        pos |= s[k] == Sign::Positive;
        neg |= s[k] == Sign::Negative;
      }
      // A vertex off the plane (exactly) but within rounding distance of it: the rounded split
      // points elsewhere in the scene move geometry by as much as this separation, so which of
      // the two nearly coincident pieces is in front is not decided by the input any more (two
      // faces a few ulps apart). Exact coincidences (Orient zero) are handled exactly.
      const Vec3 nju = nj / inf_norm(nj);
      const double njl = glm::length(nju);
      for (std::size_t k = 0; k < v.size(); ++k) {
        if (s[k] == Sign::Zero) continue;
        const double d = std::fabs(glm::dot(nju, v[k] - pl[0])) / njl;
        if (d < 1024 * kEps * std::fmax(inf_norm(v[k]), inf_norm(pl[0]))) {
          return std::numeric_limits<double>::infinity();
        }
      }
      if (!pos || !neg) continue;
      // x in the piece's plane: its pieces are edge-on (exact).
      if (robust::Orient(v[0], v[1], v[2], c.x) == Sign::Zero) continue;
      // Distance of x from the piece's plane, measured from its vertex nearest to x (the
      // dot product's rounding is then relative to that distance, not to the coordinates).
      std::size_t near = 0;
      for (std::size_t k = 1; k < v.size(); ++k) {
        if (inf_norm(v[k] - c.x) < inf_norm(v[near] - c.x)) near = k;
      }
      const Vec3 ni = robust::CircleNormal(v[0], GreatCircle::Edge(v[1], v[2]));
      const Vec3 nu = ni / inf_norm(ni);
      const double dist = std::fmax(std::fabs(glm::dot(nu, c.x - v[near])) / glm::length(nu),
                                    std::numeric_limits<double>::min());
      for (std::size_t k = 0; k < v.size(); ++k) {
        const std::size_t l = (k + 1) % v.size();
        if (s[k] == Sign::Zero || s[l] == Sign::Zero || s[k] == s[l]) continue;
        const Vec3 ea = v[k] - pl[0], eb = v[l] - pl[0];
        const double a = glm::dot(nj, ea), b = glm::dot(nj, eb);
        const Vec3 an = glm::abs(nj);
        const double da = 4 * kEps * glm::dot(an, glm::abs(ea)) + kEps * std::fabs(a);
        const double db = 4 * kEps * glm::dot(an, glm::abs(eb)) + kEps * std::fabs(b);
        const double gap = std::fabs(a - b);
        const double dt = gap > da + db ? (da + db) / (gap - da - db) : 1.0;
        const double delta = std::fmin(dt, 1.0) * inf_norm(v[l] - v[k]) +
                             2 * kEps * std::fmax(inf_norm(v[k]), inf_norm(v[l]));
        worst = std::fmax(worst, delta / dist);
      }
    }
  }
  return worst;
}

CheckResult CheckVisibility(const FuzzCase& c, const CheckOptions&) {
  CheckResult r;
  r.name = "visibility";
  if (c.faces.empty()) return r;
  r.applied = true;
  scene::IrradianceOptions opt;
  opt.want_fragments = true;
  scene::PointIrradiance p1, p2;
  try {
    p1 = IrradianceOf(AsGiven(c), c, opt);
  } catch (const std::exception& e) {
    ++r.comparisons;
    Disagree(r, "Irradiance threw on a valid case: " + ErrorText(e));
    return r;
  }
  // Two other orders: reversed (which survives the minimiser's removal of unrelated faces) and
  // shuffled, each with every exactly planar face's vertex list rotated by one or by a random
  // amount.
  Invariants(r, p1, c.closed, "as given");
  const bool compare_orders = !(SplitConditioning(c) > kVisibilityTolerance);
  if (!compare_orders) ++r.skipped;
  SplitMixStream s = Stream(c, 0x73687566ULL);
  for (int variant = 0; variant < 2; ++variant) {
    std::vector<int> order(c.faces.size());
    std::iota(order.begin(), order.end(), 0);
    if (variant == 0) {
      std::reverse(order.begin(), order.end());
    } else {
      for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[s.Next() % i]);
    }
    OrderedFaces other = InOrder(c, std::move(order));
    for (scene::Face& f : other.faces) {
      const std::size_t k = variant == 0 ? 1 : s.Next() % f.vertices.size();
      // A face that is not exactly planar has no surface of its own: the scene triangulates it
      // from its vertex list (exact_scene.h), so rotating the list changes the geometry.
      if (!ExactlyPlanar(f.vertices)) continue;
      std::rotate(f.vertices.begin(), f.vertices.begin() + static_cast<long>(k), f.vertices.end());
    }
    const char* how = variant == 0 ? "reversed" : "shuffled";
    try {
      p2 = IrradianceOf(other, c, opt);
    } catch (const std::exception& e) {
      ++r.comparisons;
      Disagree(r, std::string("Irradiance threw on the ") + how + " case: " + ErrorText(e));
      return r;
    }
    Invariants(r, p2, c.closed, how);
    if (compare_orders) CompareOrders(r, c, p1, p2, how);
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// lone_emitter, parallel_rectangles

bool MeasureAgrees(double ours, double ref, double perimeter, std::string* why) {
  const double tol = kMeasureRelative * std::fabs(ref) + kMeasurePerimeter * perimeter;
  if (std::fabs(ours - ref) <= tol) return true;
  if (why) {
    *why = "ours " + Num(ours) + ", reference " + Num(ref) + ", difference " +
           Num(std::fabs(ours - ref)) + " > tolerance " + Num(tol);
  }
  return false;
}

CheckResult CheckLoneEmitter(const FuzzCase& c, const CheckOptions&) {
  CheckResult r;
  r.name = "lone_emitter";
  SplitMixStream s = Stream(c, 0x6c6f6e65ULL);
  const std::size_t m = c.faces.size();
  int done = 0;
  for (int tries = 0; tries < 8 && done < 3 && m > 0; ++tries) {
    const std::size_t i = s.Next() % m;
    const std::vector<Vec3>& v = c.faces[i].face.vertices;
    if (!ExactlyPlanar(v)) continue;
    LoneEmitterReference ref;
    try {
      ref = ReferenceLoneEmitter(c.x, c.n, v);
    } catch (const std::exception&) {
      continue;  // outside the reference's preconditions
    }
    if (!ref.edge_on && !ConvexClipPolygon(c.x, v)) continue;  // the reference needs convexity
    ++done;
    r.applied = true;
    const std::string face = "face " + std::to_string(i) + " alone: ";
    scene::PointIrradiance p;
    try {
      scene::IrradianceOptions opt;
      opt.want_fragments = true;
      const std::vector<scene::Face> alone{scene::Face{v}};
      const std::vector<scene::SideRadiosity> b{{Vec3(1.0), Vec3(0.0)}};
      p = scene::Irradiance(scene::ExactScene(alone, b), c.x, c.n, opt);
    } catch (const std::exception& e) {
      ++r.comparisons;
      Disagree(r, face + "Irradiance threw: " + ErrorText(e));
      continue;
    }
    const double perimeter = AngularPerimeter(c.x, v);
    double ff = 0.0, sa = 0.0;
    bool front = ref.front;
    for (const scene::FaceFragment& f : p.fragments) {
      ff += f.form_factor;
      sa += f.solid_angle;
      front = f.front;
    }
    std::string why;
    r.comparisons += 4;
    if (ref.edge_on) {
      if (!p.fragments.empty() || p.H != Vec3(0.0)) {
        Disagree(r, face + "edge-on, but ours has a fragment (form factor " + Num(ff) + ")");
      }
      continue;
    }
    if (!p.fragments.empty() && front != ref.front) {
      std::string what = face;
      what += front ? "ours sees its front, the reference its back"
                    : "ours sees its back, the reference its front";
      Disagree(r, what);
    }
    if (!MeasureAgrees(ff, ref.form_factor, perimeter, &why))
      Disagree(r, face + "form factor: " + why);
    if (!MeasureAgrees(sa, ref.solid_angle, perimeter, &why))
      Disagree(r, face + "solid angle: " + why);
    const double h = ref.front ? ref.form_factor : 0.0;
    if (!MeasureAgrees(p.H.x, h, perimeter, &why)) Disagree(r, face + "H: " + why);
  }
  return r;
}

CheckResult CheckParallelRectangles(const FuzzCase& c, const CheckOptions&) {
  CheckResult r;
  r.name = "parallel_rectangles";
  if (!c.parallel_rectangles) return r;
  r.applied = true;
  ++r.comparisons;
  std::vector<std::vector<Vec3>> faces;
  double perimeter = 0.0;
  for (const FuzzFace& f : c.faces) {
    faces.push_back(f.face.vertices);
    perimeter += AngularPerimeter(c.x, f.face.vertices);
  }
  std::string why_not;
  const std::optional<double> ref =
      ReferenceParallelRectangles(c.x, c.n, faces, c.emitter, &why_not);
  if (!ref) {
    Disagree(r, "the case is marked parallel_rectangles but the reference's preconditions fail: " +
                    why_not);
    return r;
  }
  double ours = 0.0;
  try {
    scene::IrradianceOptions opt;
    opt.want_fragments = true;
    const scene::PointIrradiance p = IrradianceOf(AsGiven(c), c, opt);
    for (const scene::FaceFragment& f : p.fragments) {
      if (f.face == static_cast<int>(c.emitter) && f.front) ours += f.form_factor;
    }
  } catch (const std::exception& e) {
    Disagree(r, "Irradiance threw: " + ErrorText(e));
    return r;
  }
  std::string why;
  if (!MeasureAgrees(ours, *ref, perimeter, &why))
    Disagree(r, "visible emitter form factor: " + why);
  return r;
}

// ---------------------------------------------------------------------------------------------
// bounds

// The octree of the case's faces (one-sided, B of each patch = its face's FuzzFace::radiosity
// on the front, rebuilt on that B), and at each point (x, and 8 patch centres), for every leaf:
// its exact occluded contribution C(x, v) = sum over its patches A of B(A) FF(x, A_vis), by brute
// force (scene::Irradiance over all patches as faces of one ExactScene: visibility against the
// whole scene, no octree), against VoxelBound's conservative bound:
//   C <= bound + 1e-9 bound + 1e-14 ⌈B(v)⌉   per channel.
// The slack is the measurements' error: relative for fragments facing x, but only absolute for
// edge-on and horizon-hugging slivers (form_factor.h: measured <= 6.3e-17 of FF each), times
// ⌈B(v)⌉. Also counted (not disagreements): pairs with C > 0, eq8 bounds below C, and the sums
// of C / bound for each bound (largest channel).
CheckResult CheckBounds(const FuzzCase& c, const CheckOptions&) {
  const auto HexVec = [](const Vec3& v) {
    return "(" + HexDouble(v.x) + ", " + HexDouble(v.y) + ", " + HexDouble(v.z) + ")";
  };
  CheckResult r;
  r.name = "bounds";
  if (c.faces.empty()) return r;
  r.applied = true;
  scene::Scene s;
  s.source = "fuzz:bounds";
  for (const FuzzFace& f : c.faces) s.faces.push_back(scene::Face{f.face.vertices, -1, {}});
  octree::OctreeParams params;
  params.max_patch_size = 1.0;
  params.energy_threshold = 0.5;
  params.max_level = 5;
  octree::Octree o;
  try {
    const octree::Octree first = octree::Octree::Build(s, params);
    std::vector<scene::SideRadiosity> b(first.patches().size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      b[i].front = c.faces[static_cast<std::size_t>(first.patches()[i].face)].radiosity;
    }
    o = first.Rebuilt(b);
  } catch (const std::exception& e) {
    ++r.comparisons;
    Disagree(r, "the octree build threw: " + ErrorText(e));
    return r;
  }
  std::vector<scene::Face> faces;
  std::vector<scene::SideRadiosity> rad;
  std::vector<int> rank;
  std::vector<int> leaf_of(o.patches().size(), -1);
  for (std::size_t v = 0; v < o.voxels().size(); ++v) {
    for (int id : o.voxels()[v].patches)
      leaf_of[static_cast<std::size_t>(id)] = static_cast<int>(v);
  }
  for (const octree::Patch& p : o.patches()) {
    faces.push_back(scene::Face{p.vertices, -1, {}});
    rad.push_back(p.radiosity);
    rank.push_back(p.face);
  }
  // The points: the case's x, and the centres of 8 patches spread over the list with their
  // normals (points on surfaces, as the global pass and the renderer take them).
  std::vector<std::pair<Vec3, Vec3>> points{{c.x, c.n}};
  for (std::size_t k = 0; k < 8 && !o.patches().empty(); ++k) {
    const octree::Patch& p = o.patches()[k * o.patches().size() / 8];
    points.emplace_back(p.centre, p.normal);
  }
  double pairs = 0, eq8_exceeded = 0;
  double ratio[3] = {0, 0, 0};
  const octree::BoundKind kinds[3] = {octree::BoundKind::kEq7, octree::BoundKind::kEq8,
                                      octree::BoundKind::kConservative};
  std::unique_ptr<scene::ExactScene> exact;
  try {
    exact = std::make_unique<scene::ExactScene>(faces, rad, rank);
  } catch (const std::exception& e) {
    ++r.comparisons;
    Disagree(r, "the patches' ExactScene threw: " + ErrorText(e));
    return r;
  }
  for (const auto& [x, n] : points) {
    std::map<int, Vec3> contribution;
    try {
      scene::IrradianceOptions opt;
      opt.want_fragments = true;
      const scene::PointIrradiance p = scene::Irradiance(*exact, x, n, opt);
      for (const scene::FaceFragment& f : p.fragments) {
        const scene::SideRadiosity& b = rad[static_cast<std::size_t>(f.face)];
        contribution[leaf_of[static_cast<std::size_t>(f.face)]] +=
            (f.front ? b.front : b.back) * f.form_factor;
      }
    } catch (const std::exception& e) {
      ++r.comparisons;
      Disagree(r, "the brute-force irradiance threw: " + ErrorText(e));
      return r;
    }
    for (const auto& [v, C] : contribution) {
      Vec3 bound[3];
      for (int k = 0; k < 3; ++k) bound[k] = octree::VoxelBound(o, v, x, n, kinds[k]);
      ++r.comparisons;
      for (int ch = 0; ch < 3; ++ch) {
        const double slack =
            1e-9 * bound[2][ch] + 1e-14 * o.voxels()[static_cast<std::size_t>(v)].max_radiosity[ch];
        if (C[ch] > bound[2][ch] + slack) {
          Disagree(r, "voxel " + std::to_string(v) + " channel " + std::to_string(ch) +
                          ": exact contribution " + Num(C[ch]) + " > conservative bound " +
                          Num(bound[2][ch]) + " at x " + HexVec(x) + " n " + HexVec(n));
          break;
        }
      }
      const double m = octree::MaxChannel(C);
      if (!(m > 0)) continue;
      ++pairs;
      bool over8 = false;
      for (int ch = 0; ch < 3; ++ch) over8 |= C[ch] > bound[1][ch];
      eq8_exceeded += over8;
      for (int k = 0; k < 3; ++k) {
        const double bk = octree::MaxChannel(bound[k]);
        ratio[k] += bk > 0 ? std::min(m / bk, 1e300) : 0.0;
      }
    }
  }
  r.sums["points"] = static_cast<double>(points.size());
  r.sums["pairs"] = pairs;
  r.sums["eq8_exceeded"] = eq8_exceeded;
  r.sums["ratio_sum:eq7"] = ratio[0];
  r.sums["ratio_sum:eq8"] = ratio[1];
  r.sums["ratio_sum:conservative"] = ratio[2];
  return r;
}

constexpr CheckSpec kChecks[] = {
    {"predicates", CheckPredicates},
    {"split", CheckSplit},
    {"clip_nef", CheckClipNef},
    {"visibility", CheckVisibility},
    {"lone_emitter", CheckLoneEmitter},
    {"parallel_rectangles", CheckParallelRectangles},
    {"bounds", CheckBounds},
};

}  // namespace

std::span<const CheckSpec> AllChecks() { return kChecks; }

const CheckSpec* FindCheck(std::string_view name) {
  for (const CheckSpec& k : kChecks) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

double AngularPerimeter(const Vec3& x, std::span<const Vec3> polygon) {
  const std::size_t m = polygon.size();
  std::vector<Vec3> d(m);
  double big = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    d[i] = polygon[i] - x;
    big = std::max({big, std::fabs(d[i].x), std::fabs(d[i].y), std::fabs(d[i].z)});
  }
  if (!(big > 0.0) || !std::isfinite(big)) return 0.0;
  int e = 0;
  std::frexp(big, &e);
  double p = 0.0;
  for (Vec3& v : d) v = Vec3(std::ldexp(v.x, -e), std::ldexp(v.y, -e), std::ldexp(v.z, -e));
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3& a = d[i];
    const Vec3& b = d[(i + 1) % m];
    p += std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
  }
  return p;
}

}  // namespace nusselt::verify
