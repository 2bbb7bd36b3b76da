// nusselt/test_support/mpfr_number.h — 256-bit MPFR numbers and vectors for the references of
// the tests and of verify/ (test-only: the core libraries never need MPFR).
//
// Every operation rounds to nearest at 256 bits, far below the 2^-53 level of the values they
// check: a reference evaluated this way on the same input doubles is correct to the last bit of
// a double unless the formula itself cancels by more than 2^-200, which the tests that use it
// state where it matters. Doubles and rationals convert exactly (256 bits hold every double;
// a rational rounds once).
#pragma once

#include <gmp.h>
#include <mpfr.h>

#include "nusselt/robust/predicates.h"

namespace nusselt::test_support {

class MpfrNumber {
 public:
  static constexpr mpfr_prec_t kPrecision = 256;

  MpfrNumber();  // zero
  explicit MpfrNumber(double d);
  explicit MpfrNumber(mpq_srcptr q);
  MpfrNumber(const MpfrNumber& o);
  MpfrNumber& operator=(const MpfrNumber& o);
  ~MpfrNumber();

  mpfr_ptr get() { return v_; }
  mpfr_srcptr get() const { return v_; }
  double Double() const;  // rounded to nearest
  int Sgn() const;        // -1, 0 or +1
  bool IsZero() const { return Sgn() == 0; }

 private:
  mpfr_t v_;
};

MpfrNumber operator+(const MpfrNumber& a, const MpfrNumber& b);
MpfrNumber operator-(const MpfrNumber& a, const MpfrNumber& b);
MpfrNumber operator*(const MpfrNumber& a, const MpfrNumber& b);
MpfrNumber operator/(const MpfrNumber& a, const MpfrNumber& b);
bool operator<(const MpfrNumber& a, const MpfrNumber& b);
MpfrNumber Sqrt(const MpfrNumber& a);
MpfrNumber Abs(const MpfrNumber& a);
MpfrNumber Sin(const MpfrNumber& a);
MpfrNumber Atan(const MpfrNumber& a);
MpfrNumber Atan2(const MpfrNumber& y, const MpfrNumber& x);
MpfrNumber Pi();

struct MpfrVec {
  MpfrNumber x, y, z;
};
MpfrVec ToMpfr(const robust::Vec3& v);
MpfrVec operator-(const MpfrVec& a, const MpfrVec& b);
MpfrVec operator/(const MpfrVec& a, const MpfrNumber& s);
MpfrNumber Dot(const MpfrVec& a, const MpfrVec& b);
MpfrVec Cross(const MpfrVec& a, const MpfrVec& b);
MpfrNumber Norm(const MpfrVec& a);
MpfrVec Unit(const MpfrVec& a);  // a / |a|; a must not be zero

}  // namespace nusselt::test_support
