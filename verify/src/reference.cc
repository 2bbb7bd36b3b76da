// verify/src/reference.cc — the textbook formulas in CGAL's exact number types.
//
// The polynomial values are computed in CGAL::Mpzf, CGAL's exact multiprecision binary floating
// point (sums, differences and products of doubles are exact in it, and it is about eight times
// faster than rationals on these inputs); the same templates are also instantiated with
// CGAL::Gmpq, and the tests check that both agree. The crossing parameters of CompareAlongArc are
// divided as CGAL::Gmpq rationals.
#include "reference.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Mpzf.h>

#include <cmath>
#include <limits>

namespace nusselt::verify {
namespace {

using Q = CGAL::Gmpq;

template <class NT>
struct V {
  NT x, y, z;
};

// Exact: both types represent every finite double (subnormals included) without rounding.
template <class NT>
V<NT> Exact(const Vec3& v) {
  return {NT(v.x), NT(v.y), NT(v.z)};
}
template <class NT>
V<NT> Sub(const V<NT>& u, const V<NT>& v) {
  return {u.x - v.x, u.y - v.y, u.z - v.z};
}
template <class NT>
V<NT> Cross(const V<NT>& u, const V<NT>& v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}
template <class NT>
NT Dot(const V<NT>& u, const V<NT>& v) {
  return u.x * v.x + u.y * v.y + u.z * v.z;
}

template <class NT>
Sign SignOf(const NT& q) {
  return static_cast<Sign>(static_cast<int>(CGAL::sign(q)));
}

// The oriented normal of a great circle seen from x: (a - x) x (b - x), or n.
template <class NT>
V<NT> Normal(const V<NT>& x, const GreatCircle& c) {
  if (c.is_plane()) return Exact<NT>(c.n());
  return Cross(Sub(Exact<NT>(c.a()), x), Sub(Exact<NT>(c.b()), x));
}

// det(a - x, b - x, c - x) = ((a - x) x (b - x)) . (c - x)
template <class NT>
NT OrientValue(const OrientCase& k) {
  const V<NT> x = Exact<NT>(k.x);
  return Dot(Cross(Sub(Exact<NT>(k.a), x), Sub(Exact<NT>(k.b), x)), Sub(Exact<NT>(k.c), x));
}
// n . (v - x)
template <class NT>
NT PlaneSideValue(const PlaneSideCase& k) {
  return Dot(Exact<NT>(k.n), Sub(Exact<NT>(k.v), Exact<NT>(k.x)));
}
// (n1 x n2) . n3
template <class NT>
NT ImplicitSideValue(const ImplicitSideCase& k) {
  const V<NT> x = Exact<NT>(k.x);
  return Dot(Cross(Normal(x, k.c1), Normal(x, k.c2)), Normal(x, k.c3));
}

template <class NT>
CompareAlongArcReference CompareAlongArcValue(const CompareAlongArcCase& k) {
  const V<NT> x = Exact<NT>(k.x);
  const V<NT> A = Sub(Exact<NT>(k.a), x);
  const V<NT> B = Sub(Exact<NT>(k.b), x);
  // t_i = (n_i . A) / (n_i . A - n_i . B): where the line a + t (b - a) meets the plane of d_i.
  Q t[2];
  const GreatCircle* d[2] = {&k.d1, &k.d2};
  for (int i = 0; i < 2; ++i) {
    const V<NT> n = Normal(x, *d[i]);
    const NT na = Dot(n, A);
    const NT nb = Dot(n, B);
    // Precondition: CircleSide(x, d_i, a) != CircleSide(x, d_i, b).
    if (CGAL::sign(na) == CGAL::sign(nb)) return {false, Sign::Zero};
    const Q qa = static_cast<Q>(na);
    const Q qb = static_cast<Q>(nb);
    t[i] = qa / (qa - qb);  // the denominator is nonzero: na and nb differ in sign
  }
  return {true, SignOf(t[0] - t[1])};
}

using M = CGAL::Mpzf;

ErrorBoundCheck Check(const M& exact, double value, double bound) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!std::isfinite(value)) {
    // An overflowed value claims nothing only with an infinite or NaN bound.
    return {std::isinf(bound), inf, std::isinf(bound) ? 0.0 : inf, CGAL::to_double(exact)};
  }
  M error = exact - M(value);
  if (CGAL::sign(error) == CGAL::NEGATIVE) error = -error;
  ErrorBoundCheck out{};
  out.error = CGAL::to_double(error);
  out.exact = CGAL::to_double(exact);
  if (std::isnan(bound)) {
    out.holds = false;
    out.error_over_bound = std::numeric_limits<double>::quiet_NaN();
  } else if (std::isinf(bound)) {
    out.holds = true;
    out.error_over_bound = 0.0;
  } else {
    out.holds = !(M(bound) < error);
    if (CGAL::sign(error) == CGAL::ZERO) {
      out.error_over_bound = 0.0;
    } else if (bound == 0.0) {
      out.error_over_bound = inf;
    } else {
      out.error_over_bound = CGAL::to_double(static_cast<Q>(error) / Q(bound));
    }
  }
  return out;
}

}  // namespace

Sign ReferenceOrient(const OrientCase& k) { return SignOf(OrientValue<M>(k)); }
Sign ReferencePlaneSide(const PlaneSideCase& k) { return SignOf(PlaneSideValue<M>(k)); }
Sign ReferenceImplicitSide(const ImplicitSideCase& k) { return SignOf(ImplicitSideValue<M>(k)); }
CompareAlongArcReference ReferenceCompareAlongArc(const CompareAlongArcCase& k) {
  return CompareAlongArcValue<M>(k);
}

Sign ReferenceCircleSide(const Vec3& x, const GreatCircle& c, const Vec3& v) {
  const V<M> qx = Exact<M>(x);
  return SignOf(Dot(Normal(qx, c), Sub(Exact<M>(v), qx)));
}

Sign ReferenceOrientGmpq(const OrientCase& k) { return SignOf(OrientValue<Q>(k)); }
Sign ReferencePlaneSideGmpq(const PlaneSideCase& k) { return SignOf(PlaneSideValue<Q>(k)); }
Sign ReferenceImplicitSideGmpq(const ImplicitSideCase& k) {
  return SignOf(ImplicitSideValue<Q>(k));
}
CompareAlongArcReference ReferenceCompareAlongArcGmpq(const CompareAlongArcCase& k) {
  return CompareAlongArcValue<Q>(k);
}

ErrorBoundCheck CheckOrientErrorBound(const OrientCase& k, double value, double bound) {
  return Check(OrientValue<M>(k), value, bound);
}
ErrorBoundCheck CheckPlaneSideErrorBound(const PlaneSideCase& k, double value, double bound) {
  return Check(PlaneSideValue<M>(k), value, bound);
}
ErrorBoundCheck CheckImplicitSideErrorBound(const ImplicitSideCase& k, double value, double bound) {
  return Check(ImplicitSideValue<M>(k), value, bound);
}

Sign EpeckOrient(const OrientCase& k) {
  using K = CGAL::Exact_predicates_exact_constructions_kernel;
  const K::Point_3 x(k.x.x, k.x.y, k.x.z);
  const K::Point_3 a(k.a.x, k.a.y, k.a.z);
  const K::Point_3 b(k.b.x, k.b.y, k.b.z);
  const K::Point_3 c(k.c.x, k.c.y, k.c.z);
  // CGAL::orientation(p, q, r, s) is the sign of det(q - p, r - p, s - p).
  return static_cast<Sign>(static_cast<int>(CGAL::orientation(x, a, b, c)));
}

}  // namespace nusselt::verify
