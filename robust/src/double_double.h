// robust/src/double_double.h — internal: double-word arithmetic for the refine stage.
//
// A DD value is hi + lo with |lo| <= u |hi| (u = 2^-53). The differences of input doubles are
// represented exactly (Two-Diff); products and sums are rounded with a relative error of at most
// 8u^2 (product: the algorithm DWTimesDW1 of M. Joldes, J.-M. Muller, V. Popescu, "Tight and
// rigorous error bounds for basic building blocks of double-word arithmetic", ACM TOMS 44(2),
// 2017, bound 7u^2; sum: their AccurateDWPlusDW, bound 3u^2 + 13u^3), provided nothing underflows
// or overflows; the refine stage runs only on expansion-safe inputs, where nothing does.
//
// Error propagation used by the refine stage: a polynomial evaluated by a tree of such operations
// in which every monomial passes through at most k operations has absolute error at most
// ((1 + 8u^2)^k - 1) * P, where P is the sum of the absolute values of its monomials in the
// (exact) inputs.
#pragma once

#include "expansion.h"

namespace nusselt::robust::internal::dd {

struct DD {
  double hi, lo;
};

inline DD Diff(double a, double b) {
  DD r;
  expansion::TwoDiff(a, b, r.hi, r.lo);
  return r;
}

inline DD FromDouble(double a) { return {a, 0.0}; }

inline DD Neg(const DD& a) { return {-a.hi, -a.lo}; }

inline DD Mul(const DD& a, const DD& b) {
  double p, e;
  expansion::TwoProduct(a.hi, b.hi, p, e);
  e += a.hi * b.lo + a.lo * b.hi;
  DD r;
  expansion::FastTwoSum(p, e, r.hi, r.lo);
  return r;
}

inline DD Add(const DD& a, const DD& b) {
  double s, t, u, v;
  expansion::TwoSum(a.hi, b.hi, s, t);
  expansion::TwoSum(a.lo, b.lo, u, v);
  t += u;
  expansion::FastTwoSum(s, t, s, t);
  t += v;
  DD r;
  expansion::FastTwoSum(s, t, r.hi, r.lo);
  return r;
}

inline DD Sub(const DD& a, const DD& b) { return Add(a, Neg(b)); }

}  // namespace nusselt::robust::internal::dd
