// robust/src/predicates.cc — the public predicates: triage, then shortcuts, then exact stages;
// per-thread stage counters.
#include "nusselt/robust/predicates.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "nusselt/robust/error.h"
#include "nusselt/robust/stats.h"
#include "stages.h"
#include "triage_inline.h"

namespace nusselt::robust {
namespace internal {
namespace {

// Counters of this thread. constinit: constant-initialised, so no TLS guard on access;
// initial-exec: one segment-relative load even in a shared library.
#if defined(__GNUC__)
[[gnu::tls_model("initial-exec")]]
#endif
constinit thread_local PredicateStats tls_stats{};

inline void Count(StageCounts& c, Stage s) {
  switch (s) {
    case Stage::kTriage:
      ++c.triage;
      break;
    case Stage::kShortcut:
      ++c.shortcut;
      break;
    case Stage::kRefine:
      ++c.refine;
      break;
    case Stage::kExpansion:
      ++c.expansion;
      break;
    case Stage::kGmp:
      ++c.gmp;
      break;
  }
}

// ---- Non-finite input: named in the error message ----

struct Named {
  const char* name;
  const Vec3* v;
};

[[noreturn]] void ThrowNonFinite(const char* predicate, const char* name, const Vec3& v) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: argument %s = (%g, %g, %g) has a NaN or infinite coordinate",
                predicate, name, v.x, v.y, v.z);
  throw Error(ErrorCode::kNonFiniteInput, buf);
}

template <std::size_t N>
void RequireFinite(const char* predicate, const Named (&args)[N]) {
  for (const Named& a : args) {
    if (!IsFinite(*a.v)) ThrowNonFinite(predicate, a.name, *a.v);
  }
}

void RequireFinite(const char* predicate, const char* name, const GreatCircle& c) {
  if (c.is_plane()) {
    if (!IsFinite(c.n())) ThrowNonFinite(predicate, name, c.n());
  } else {
    if (!IsFinite(c.a())) ThrowNonFinite(predicate, name, c.a());
    if (!IsFinite(c.b())) ThrowNonFinite(predicate, name, c.b());
  }
}

inline bool IsZero(const Vec3& v) { return v.x == 0.0 && v.y == 0.0 && v.z == 0.0; }

// ---- Grid certificate for exact zeros ----
//
// If every input is an integer multiple of 2^g, a polynomial that is homogeneous of total degree k
// in the inputs takes values that are multiples of 2^(k g). When the triage is uncertain, the
// exact value lies within |value| + bound of zero; if that is below 2^(k g), it is exactly zero.
// Meshes on a grid (integer or dyadic coordinates, common in modelled scenes and in our Z class)
// give exact zeros constantly, and this decides them in a few nanoseconds.
class Grid {
 public:
  void Note(double v) {
    if (v == 0.0) return;
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    const int e = static_cast<int>((bits >> 52) & 0x7ff);
    std::uint64_t m = bits & ((std::uint64_t{1} << 52) - 1);
    int low;
    if (e == 0) {
      low = std::countr_zero(m) - 1074;  // subnormal: m 2^-1074
    } else {
      m |= std::uint64_t{1} << 52;
      low = std::countr_zero(m) + e - 1075;  // (2^52 + m) 2^(e - 1075)
    }
    if (low < g_) g_ = low;
  }
  void Note(const Vec3& v) {
    Note(v.x);
    Note(v.y);
    Note(v.z);
  }
  void Note(const GreatCircle& c) {
    if (c.is_plane()) {
      Note(c.n());
    } else {
      Note(c.a());
      Note(c.b());
    }
  }
  // True when the exact value of a degree-k polynomial with this triage is certainly zero.
  bool CertifiesZero(const TriageValue& t, int degree) const {
    if (g_ == kNone) return true;                      // all inputs zero
    const double grid = std::ldexp(1.0, degree * g_);  // 0 on underflow: never certifies
    // fl(|v| + b) (1 + 4u) rounds to above |v| + b.
    return (std::fabs(t.value) + t.bound) * (1.0 + 0x1p-51) < grid;
  }

 private:
  static constexpr int kNone = 1 << 20;
  int g_ = kNone;
};

inline int CircleDegree(const GreatCircle& c) { return c.is_plane() ? 1 : 2; }

// ---- Chains without counting (used inside other predicates) ----

Decided OrientChain(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  if (const auto s = triage::Certain(triage::Orient(x, a, b, c))) return {*s, Stage::kTriage};
  RequireFinite("robust::Orient", {{"x", &x}, {"a", &a}, {"b", &b}, {"c", &c}});
  return OrientExact(x, a, b, c);
}

Decided PlaneSideChain(const Vec3& x, const Vec3& n, const Vec3& v) {
  if (const auto s = triage::Certain(triage::PlaneSide(x, n, v))) return {*s, Stage::kTriage};
  RequireFinite("robust::PlaneSide", {{"x", &x}, {"n", &n}, {"v", &v}});
  return PlaneSideExact(x, n, v);
}

Sign SideSign(const Vec3& x, const GreatCircle& c, const Vec3& v) {
  return c.is_plane() ? PlaneSideChain(x, c.n(), v).sign : OrientChain(x, c.a(), c.b(), v).sign;
}

// Same circle up to orientation, decided combinatorially (exact equality of inputs).
bool SameCircle(const GreatCircle& c, const GreatCircle& d) {
  if (c.is_plane() != d.is_plane()) return false;
  if (c.is_plane()) return c.n() == d.n() || c.n() == -d.n();
  return (c.a() == d.a() && c.b() == d.b()) || (c.a() == d.b() && c.b() == d.a());
}

// Degenerate circle, decided combinatorially: n = 0 for these inputs whatever the arithmetic.
bool ObviouslyDegenerate(const Vec3& x, const GreatCircle& c) {
  if (c.is_plane()) return IsZero(c.n());
  return c.a() == c.b() || c.a() == x || c.b() == x;
}

Decided ImplicitSideChain(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                          const GreatCircle& c3) {
  if (const auto s = triage::Certain(triage::ImplicitSide(x, c1, c2, c3))) {
    return {*s, Stage::kTriage};
  }
  if (!IsFinite(x)) ThrowNonFinite("robust::ImplicitSide", "x", x);
  RequireFinite("robust::ImplicitSide", "c1", c1);
  RequireFinite("robust::ImplicitSide", "c2", c2);
  RequireFinite("robust::ImplicitSide", "c3", c3);
  return ImplicitSideExact(x, c1, c2, c3);
}

}  // namespace

// ---- Exact stages ----

Decided OrientExact(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Two equal points among x, a, b, c give a zero row or two equal rows: exactly zero. Meshes
  // produce these constantly (shared endpoints, a vertex of the edge itself).
  if (a == b || a == c || b == c || a == x || b == x || c == x)
    return {Sign::Zero, Stage::kShortcut};
  Grid grid;
  grid.Note(x), grid.Note(a), grid.Note(b), grid.Note(c);
  if (grid.CertifiesZero(triage::Orient(x, a, b, c), 3)) return {Sign::Zero, Stage::kShortcut};
  if (OrientExpansionSafe(x, a, b, c)) {
    if (const auto s = OrientRefine(x, a, b, c)) return {*s, Stage::kRefine};
    if (const auto s = OrientExpansion(x, a, b, c)) return {*s, Stage::kExpansion};
  }
  return {OrientGmp(x, a, b, c), Stage::kGmp};
}

Decided PlaneSideExact(const Vec3& x, const Vec3& n, const Vec3& v) {
  if (v == x || IsZero(n)) return {Sign::Zero, Stage::kShortcut};
  Grid grid;
  grid.Note(x), grid.Note(n), grid.Note(v);
  if (grid.CertifiesZero(triage::PlaneSide(x, n, v), 2)) return {Sign::Zero, Stage::kShortcut};
  if (PlaneSideExpansionSafe(x, n, v)) {
    if (const auto s = PlaneSideExpansion(x, n, v)) return {*s, Stage::kExpansion};
  }
  return {PlaneSideGmp(x, n, v), Stage::kGmp};
}

Decided ImplicitSideExact(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                          const GreatCircle& c3) {
  // A repeated or degenerate circle gives two dependent rows or a zero row.
  if (SameCircle(c1, c2) || SameCircle(c1, c3) || SameCircle(c2, c3) ||
      ObviouslyDegenerate(x, c1) || ObviouslyDegenerate(x, c2) || ObviouslyDegenerate(x, c3)) {
    return {Sign::Zero, Stage::kShortcut};
  }
  Grid grid;
  grid.Note(x), grid.Note(c1), grid.Note(c2), grid.Note(c3);
  if (grid.CertifiesZero(triage::ImplicitSide(x, c1, c2, c3),
                         CircleDegree(c1) + CircleDegree(c2) + CircleDegree(c3))) {
    return {Sign::Zero, Stage::kShortcut};
  }
  const GreatCircle *e, *o2, *o3;
  int sign;
  if (triage::EdgeFirst(c1, c2, c3, e, o2, o3, sign)) {
    // det = L2(A) L3(B) - L2(B) L3(A): when a product is exactly zero, or the two products have
    // opposite signs, the exact signs of the four side values decide.
    const Sign s2a = SideSign(x, *o2, e->a()), s3b = SideSign(x, *o3, e->b());
    const Sign s2b = SideSign(x, *o2, e->b()), s3a = SideSign(x, *o3, e->a());
    const Sign p = s2a * s3b, q = s2b * s3a;
    const Sign s = static_cast<Sign>(sign);
    if (q == Sign::Zero) return {s * p, Stage::kShortcut};
    if (p == Sign::Zero || p != q) return {s * (-q), Stage::kShortcut};
  }
  if (ImplicitSideExpansionSafe(x, c1, c2, c3)) {
    if (const auto s = ImplicitSideRefine(x, c1, c2, c3)) return {*s, Stage::kRefine};
    if (const auto s = ImplicitSideExpansion(x, c1, c2, c3)) return {*s, Stage::kExpansion};
  }
  return {ImplicitSideGmp(x, c1, c2, c3), Stage::kGmp};
}

}  // namespace internal

// ---- Public predicates ----

namespace internal {
// v != 0 (certain triage): the sign bit alone decides, without comparisons.
inline Sign SignOfCertain(double v) {
  return static_cast<Sign>(1 - 2 * static_cast<int>(std::signbit(v)));
}
}  // namespace internal

namespace {
// The slow paths are kept out of line so that the triage stays small enough to inline.
[[gnu::noinline]] Sign OrientSlow(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  internal::RequireFinite("robust::Orient", {{"x", &x}, {"a", &a}, {"b", &b}, {"c", &c}});
  const internal::Decided d = internal::OrientExact(x, a, b, c);
  internal::Count(internal::tls_stats.orient, d.stage);
  return d.sign;
}

[[gnu::noinline]] Sign PlaneSideSlow(const Vec3& x, const Vec3& n, const Vec3& v) {
  internal::RequireFinite("robust::PlaneSide", {{"x", &x}, {"n", &n}, {"v", &v}});
  const internal::Decided d = internal::PlaneSideExact(x, n, v);
  internal::Count(internal::tls_stats.plane_side, d.stage);
  return d.sign;
}
[[gnu::noinline]] Sign ImplicitSideSlow(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                                        const GreatCircle& c3) {
  const internal::Decided d = internal::ImplicitSideChain(x, c1, c2, c3);
  internal::Count(internal::tls_stats.implicit_side, d.stage);
  return d.sign;
}
}  // namespace

Sign Orient(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const internal::TriageValue t = internal::triage::Orient(x, a, b, c);
  // One well-predicted branch; the sign itself is computed without a branch (random signs would
  // otherwise cost a misprediction per call).
  if (std::fabs(t.value) > t.bound) [[likely]] {
    ++internal::tls_stats.orient.triage;
    return internal::SignOfCertain(t.value);
  }
  return OrientSlow(x, a, b, c);
}

Sign PlaneSide(const Vec3& x, const Vec3& n, const Vec3& v) {
  const internal::TriageValue t = internal::triage::PlaneSide(x, n, v);
  // One well-predicted branch; the sign itself is computed without a branch (random signs would
  // otherwise cost a misprediction per call).
  if (std::fabs(t.value) > t.bound) [[likely]] {
    ++internal::tls_stats.plane_side.triage;
    return internal::SignOfCertain(t.value);
  }
  return PlaneSideSlow(x, n, v);
}

Sign ImplicitSide(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                  const GreatCircle& c3) {
  const internal::TriageValue t = internal::triage::ImplicitSide(x, c1, c2, c3);
  if (std::fabs(t.value) > t.bound) [[likely]] {
    ++internal::tls_stats.implicit_side.triage;
    return internal::SignOfCertain(t.value);
  }
  return ImplicitSideSlow(x, c1, c2, c3);
}

namespace {
[[gnu::noinline]] Sign CompareAlongArcSlow(const Vec3& x, const Vec3& a, const Vec3& b,
                                           const GreatCircle& d1, const GreatCircle& d2) {
  // The side tests also reject non-finite input (every argument enters one of them).
  const Sign s1a = internal::SideSign(x, d1, a), s1b = internal::SideSign(x, d1, b);
  const Sign s2a = internal::SideSign(x, d2, a), s2b = internal::SideSign(x, d2, b);
  if (s1a == s1b || s2a == s2b) {
    throw Error(ErrorCode::kPrecondition,
                std::string("robust::CompareAlongArc: circle ") + (s1a == s1b ? "d1" : "d2") +
                    " does not cross the arc a -> b (both endpoints on the same side, or on it)");
  }
  // sign(n_i . A - n_i . B): the side of a if a is off the circle, else minus the side of b.
  const Sign sigma1 = s1a != Sign::Zero ? s1a : -s1b;
  const Sign sigma2 = s2a != Sign::Zero ? s2a : -s2b;
  const internal::Decided d = internal::ImplicitSideChain(x, GreatCircle::Edge(a, b), d2, d1);
  internal::Count(internal::tls_stats.compare_along_arc, d.stage);
  return sigma1 * sigma2 * d.sign;
}
}  // namespace

Sign CompareAlongArc(const Vec3& x, const Vec3& a, const Vec3& b, const GreatCircle& d1,
                     const GreatCircle& d2) {
  // One pass over the side values and the determinant (triage_inline.h); everything else,
  // including the precondition's error, is on the slow path.
  const internal::triage::CompareAlongArcTriage t =
      internal::triage::CompareAlongArc(x, a, b, d1, d2);
  if (t.certain) [[likely]] {
    ++internal::tls_stats.compare_along_arc.triage;
    return t.sign;
  }
  return CompareAlongArcSlow(x, a, b, d1, d2);
}

PredicateStats ThreadPredicateStats() { return internal::tls_stats; }
void ResetThreadPredicateStats() { internal::tls_stats = PredicateStats{}; }

}  // namespace nusselt::robust
