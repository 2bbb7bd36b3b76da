// robust/src/exact_expansion.cc — the expansion-arithmetic exact stage.
//
// Exactness argument. Every input coordinate used here is 0 or has magnitude in [2^-k, 2^k].
// Such a double is an integer multiple of 2^-(k+52), so every difference, product and sum formed
// from d of them is a multiple of 2^-d(k+52); as long as d(k+52) <= 1074 each such value, and in
// particular each low part of a Two-Product, is representable exactly (no underflow can lose a
// bit). Magnitudes stay below 2^(d(k+1) + 8), far from overflow for the k used. Under these
// conditions Two-Sum and Two-Product are error-free and the expansion algorithms are exact.
//   Orient       degree 3: k = 300 (3 * 352 = 1056 <= 1074)
//   PlaneSide    degree 2: k = 300
//   ImplicitSide degree 6: k = 120 (6 * 172 = 1032 <= 1074)
#include <cmath>

#include "expansion.h"
#include "stages.h"
#include "triage_inline.h"

namespace nusselt::robust::internal {
namespace {

namespace ex = expansion;

inline bool InRange(double v, double lo, double hi) {
  const double a = std::fabs(v);
  return a == 0.0 || (a >= lo && a <= hi);
}
inline bool InRange(const Vec3& v, double lo, double hi) {
  return InRange(v.x, lo, hi) && InRange(v.y, lo, hi) && InRange(v.z, lo, hi);
}
bool CircleInRange(const GreatCircle& c, double lo, double hi) {
  return c.is_plane() ? InRange(c.n(), lo, hi) : (InRange(c.a(), lo, hi) && InRange(c.b(), lo, hi));
}

constexpr double kLo3 = 0x1p-300, kHi3 = 0x1p300;
constexpr double kLo6 = 0x1p-120, kHi6 = 0x1p120;

// An exact difference a - b: at most two components.
struct Diff2 {
  double v[2];
  int n;
};
inline Diff2 D(double a, double b) {
  Diff2 d;
  d.n = ex::DiffExpansion(a, b, d.v);
  return d;
}
struct Diff3 {
  Diff2 c[3];
};
inline Diff3 D(const Vec3& a, const Vec3& x) { return {{D(a.x, x.x), D(a.y, x.y), D(a.z, x.z)}}; }

// h = e1 f1 - e2 f2 (capacity 16), compressed.
int Minor(const Diff2& e1, const Diff2& f1, const Diff2& e2, const Diff2& f2, double* h) {
  double p[8], q[8], scratch[32];
  const int np = ex::Product(e1.v, e1.n, f1.v, f1.n, p, scratch);
  const int nq = ex::Product(e2.v, e2.n, f2.v, f2.n, q, scratch);
  ex::Negate(q, nq);
  return ex::Compress(h, ex::Sum(p, np, q, nq, h));
}

// The exact normal of a circle: per component an expansion of at most 16 components.
struct Normal {
  double c[3][16];
  int n[3];
};

Normal EdgeNormal(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Diff3 e = D(a, x), f = D(b, x);
  Normal nrm;
  nrm.n[0] = Minor(e.c[1], f.c[2], e.c[2], f.c[1], nrm.c[0]);
  nrm.n[1] = Minor(e.c[2], f.c[0], e.c[0], f.c[2], nrm.c[1]);
  nrm.n[2] = Minor(e.c[0], f.c[1], e.c[1], f.c[0], nrm.c[2]);
  return nrm;
}

Normal PlaneNormal(const Vec3& n) {
  Normal nrm;
  const double v[3] = {n.x, n.y, n.z};
  for (int i = 0; i < 3; ++i) {
    nrm.n[i] = v[i] != 0.0 ? 1 : 0;
    nrm.c[i][0] = v[i];
  }
  return nrm;
}

Normal CircleNormal(const Vec3& x, const GreatCircle& c) {
  return c.is_plane() ? PlaneNormal(c.n()) : EdgeNormal(x, c.a(), c.b());
}

// h = d . n exactly (capacity 192), compressed.
int Dot(const Diff3& d, const Normal& nrm, double* h) {
  double t[3][64], scratch[128], s[128];
  int nt[3];
  for (int i = 0; i < 3; ++i) {
    nt[i] = ex::Product(d.c[i].v, d.c[i].n, nrm.c[i], nrm.n[i], t[i], scratch);
  }
  const int ns = ex::Sum(t[0], nt[0], t[1], nt[1], s);
  return ex::Compress(h, ex::Sum(s, ns, t[2], nt[2], h));
}

inline Sign ToSign(int s) { return static_cast<Sign>(s); }

}  // namespace

bool OrientExpansionSafe(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  return InRange(x, kLo3, kHi3) && InRange(a, kLo3, kHi3) && InRange(b, kLo3, kHi3) &&
         InRange(c, kLo3, kHi3);
}

bool PlaneSideExpansionSafe(const Vec3& x, const Vec3& n, const Vec3& v) {
  return InRange(x, kLo3, kHi3) && InRange(n, kLo3, kHi3) && InRange(v, kLo3, kHi3);
}

bool ImplicitSideExpansionSafe(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                               const GreatCircle& c3) {
  return InRange(x, kLo6, kHi6) && CircleInRange(c1, kLo6, kHi6) && CircleInRange(c2, kLo6, kHi6) &&
         CircleInRange(c3, kLo6, kHi6);
}

std::optional<Sign> OrientExpansion(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  // det(a - x, b - x, c - x) = (a - x) . ((b - x) x (c - x)).
  const Normal nrm = EdgeNormal(x, b, c);
  double h[192];
  const int n = Dot(D(a, x), nrm, h);
  return ToSign(ex::SignOf(h, n));
}

std::optional<Sign> PlaneSideExpansion(const Vec3& x, const Vec3& n, const Vec3& v) {
  double h[192];
  const int len = Dot(D(v, x), PlaneNormal(n), h);
  return ToSign(ex::SignOf(h, len));
}

std::optional<Sign> ImplicitSideExpansion(const Vec3& x, const GreatCircle& c1,
                                          const GreatCircle& c2, const GreatCircle& c3) {
  const GreatCircle *e, *o2, *o3;
  int sign;
  if (!triage::EdgeFirst(c1, c2, c3, e, o2, o3, sign)) {
    // Three planes: det(n1, n2, n3) with exact double entries.
    const std::optional<Sign> s = OrientExpansion(Vec3(0.0), c1.n(), c2.n(), c3.n());
    return s;
  }
  // det(n1, n2, n3) = L2(A) L3(B) - L2(B) L3(A), L_k(v) = n_k . (v - x), A = a1 - x, B = b1 - x.
  const Diff3 da = D(e->a(), x), db = D(e->b(), x);
  const Normal n2 = CircleNormal(x, *o2), n3 = CircleNormal(x, *o3);
  double l2a[192], l3b[192], l2b[192], l3a[192];
  const int n2a = Dot(da, n2, l2a), n3b = Dot(db, n3, l3b);
  const int n2b = Dot(db, n2, l2b), n3a = Dot(da, n3, l3a);
  // Products need 2 n m components and 4 n m scratch; more than this is left to GMP.
  constexpr int kMaxProductTerms = 256;
  if (n2a * n3b > kMaxProductTerms || n2b * n3a > kMaxProductTerms) return std::nullopt;
  double p[2 * kMaxProductTerms], q[2 * kMaxProductTerms], scratch[4 * kMaxProductTerms];
  const int np = ex::Product(l2a, n2a, l3b, n3b, p, scratch);
  const int nq = ex::Product(l2b, n2b, l3a, n3a, q, scratch);
  ex::Negate(q, nq);
  double d[4 * kMaxProductTerms];
  const int nd = ex::Sum(p, np, q, nq, d);
  return ToSign(sign * ex::SignOf(d, nd));
}

}  // namespace nusselt::robust::internal
