// robust/src/expansion.h — internal: exact floating-point expansion arithmetic.
//
// An expansion is an unevaluated sum of doubles e[0] + e[1] + ... + e[n-1], stored in order of
// increasing magnitude, whose components are (strongly) nonoverlapping, so that its sign is the
// sign of its last (largest) component and an empty expansion is zero. The algorithms are those
// of J. R. Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
// Predicates", Discrete Comput. Geom. 18 (1997): Two-Sum, Two-Product (Veltkamp/Dekker split),
// Fast-Expansion-Sum and Scale-Expansion with zero elimination, and Compress. They are exact
// under IEEE 754 binary64 round-to-nearest-even provided that no operation overflows and no
// product's low part underflows: callers guarantee this by an input range check (see
// *ExpansionSafe in exact_expansion.cc). Written for nusselt from the paper's descriptions.
//
// Every function writes its result to h and returns the number of components; h must not alias
// the inputs unless stated. Capacities are the caller's responsibility and are stated per
// function (worst case before zero elimination).
#pragma once

#include <cmath>

#if defined(__FAST_MATH__)
#error "nusselt/robust must not be compiled with -ffast-math: it breaks every error bound"
#endif

namespace nusselt::robust::internal::expansion {

// s + e == a + b exactly, s = fl(a + b) (Knuth's Two-Sum: no precondition on magnitudes).
inline void TwoSum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}

// s + e == a - b exactly, s = fl(a - b).
inline void TwoDiff(double a, double b, double& s, double& e) {
  s = a - b;
  const double bv = a - s;
  const double av = s + bv;
  e = (a - av) + (bv - b);
}

// s + e == a + b exactly; precondition |a| >= |b| or a == 0 (Dekker's Fast-Two-Sum).
inline void FastTwoSum(double a, double b, double& s, double& e) {
  s = a + b;
  e = b - (s - a);
}

// p + e == a * b exactly, p = fl(a * b). With hardware FMA the low part is fma(a, b, -p);
// otherwise Veltkamp's split into 26-bit halves (valid for |a|, |b| < 2^996).
inline void TwoProduct(double a, double b, double& p, double& e) {
  p = a * b;
#if defined(__FMA__)
  e = std::fma(a, b, -p);
#else
  constexpr double kSplitter = 134217729.0;  // 2^27 + 1
  const double ca = kSplitter * a;
  const double ahi = ca - (ca - a);
  const double alo = a - ahi;
  const double cb = kSplitter * b;
  const double bhi = cb - (cb - b);
  const double blo = b - bhi;
  const double err1 = p - ahi * bhi;
  const double err2 = err1 - alo * bhi;
  const double err3 = err2 - ahi * blo;
  e = alo * blo - err3;
#endif
}

// h = a - b as an expansion of at most 2 components (zeros eliminated).
inline int DiffExpansion(double a, double b, double* h) {
  double s, e;
  TwoDiff(a, b, s, e);
  int n = 0;
  if (e != 0.0) h[n++] = e;
  if (s != 0.0) h[n++] = s;
  return n;
}

// h = e + f. Capacity ne + nf. Fast-Expansion-Sum with zero elimination: merge by magnitude,
// then propagate with Two-Sum (Two-Sum in every step keeps it valid without the magnitude
// precondition of Fast-Two-Sum).
// GCC 12 cannot see that callers initialise the first ne / nf components of their stack
// buffers and warns inside the merge; the warning is a false positive.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
inline int Sum(const double* e, int ne, const double* f, int nf, double* h) {
  if (ne == 0) {
    for (int i = 0; i < nf; ++i) h[i] = f[i];
    return nf;
  }
  if (nf == 0) {
    for (int i = 0; i < ne; ++i) h[i] = e[i];
    return ne;
  }
  int i = 0, j = 0, n = 0;
  // Next component in order of increasing magnitude.
  auto next = [&]() -> double {
    if (j >= nf || (i < ne && std::fabs(e[i]) < std::fabs(f[j]))) return e[i++];
    return f[j++];
  };
  double q = next();
  const int total = ne + nf;
  for (int k = 1; k < total; ++k) {
    const double g = next();
    double s = 0.0, err = 0.0;
    TwoSum(q, g, s, err);
    if (err != 0.0) h[n++] = err;
    q = s;
  }
  if (q != 0.0) h[n++] = q;
  return n;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

// h = -e (in place allowed).
inline void Negate(double* e, int n) {
  for (int i = 0; i < n; ++i) e[i] = -e[i];
}

// h = e * b. Capacity 2 * ne. Scale-Expansion with zero elimination.
inline int Scale(const double* e, int ne, double b, double* h) {
  if (ne == 0 || b == 0.0) return 0;
  int n = 0;
  double q, hh;
  TwoProduct(e[0], b, q, hh);
  if (hh != 0.0) h[n++] = hh;
  for (int i = 1; i < ne; ++i) {
    double p1, p0, s;
    TwoProduct(e[i], b, p1, p0);
    TwoSum(q, p0, s, hh);
    if (hh != 0.0) h[n++] = hh;
    FastTwoSum(p1, s, q, hh);
    if (hh != 0.0) h[n++] = hh;
  }
  if (q != 0.0) h[n++] = q;
  return n;
}

// h = e * f. Capacity 2 * ne * nf; scratch needs 2 * (2 * ne * nf) doubles.
inline int Product(const double* e, int ne, const double* f, int nf, double* h, double* scratch) {
  if (ne == 0 || nf == 0) return 0;
  // Scale the longer expansion by each component of the shorter one and accumulate.
  if (nf > ne) {
    const double* t = e;
    e = f;
    f = t;
    const int tn = ne;
    ne = nf;
    nf = tn;
  }
  double* acc = h;
  double* part = scratch;
  double* tmp = scratch + 2 * ne * nf;
  int nacc = Scale(e, ne, f[0], acc);
  for (int j = 1; j < nf; ++j) {
    const int np = Scale(e, ne, f[j], part);
    const int nt = Sum(acc, nacc, part, np, tmp);
    for (int k = 0; k < nt; ++k) acc[k] = tmp[k];
    nacc = nt;
  }
  return nacc;
}

// Compress e in place (Shewchuk's Compress): same value, fewer components, largest component
// within one ulp of the value. Returns the new length.
inline int Compress(double* e, int ne) {
  if (ne <= 1) return ne;
  int bottom = ne - 1;
  double q = e[bottom];
  for (int i = ne - 2; i >= 0; --i) {
    double s, small;
    FastTwoSum(q, e[i], s, small);
    if (small != 0.0) {
      e[bottom--] = s;
      q = small;
    } else {
      q = s;
    }
  }
  int top = 0;
  for (int i = bottom + 1; i < ne; ++i) {
    double s, small;
    FastTwoSum(e[i], q, s, small);
    if (small != 0.0) e[top++] = small;
    q = s;
  }
  if (q != 0.0 || top == 0) e[top++] = q;
  if (top == 1 && e[0] == 0.0) return 0;
  return top;
}

// Sign of an expansion: the sign of its largest (last) component; 0 for the empty expansion.
inline int SignOf(const double* e, int n) {
  if (n == 0) return 0;
  return e[n - 1] > 0.0 ? 1 : (e[n - 1] < 0.0 ? -1 : 0);
}

}  // namespace nusselt::robust::internal::expansion
