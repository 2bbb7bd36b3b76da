// tests/support/src/mpfr_number.cc — the MPFR wrapper of mpfr_number.h.
#include "nusselt/test_support/mpfr_number.h"

namespace nusselt::test_support {

MpfrNumber::MpfrNumber() {
  mpfr_init2(v_, kPrecision);
  mpfr_set_zero(v_, 1);
}
MpfrNumber::MpfrNumber(double d) {
  mpfr_init2(v_, kPrecision);
  mpfr_set_d(v_, d, MPFR_RNDN);
}
MpfrNumber::MpfrNumber(mpq_srcptr q) {
  mpfr_init2(v_, kPrecision);
  mpfr_set_q(v_, q, MPFR_RNDN);
}
MpfrNumber::MpfrNumber(const MpfrNumber& o) {
  mpfr_init2(v_, kPrecision);
  mpfr_set(v_, o.v_, MPFR_RNDN);
}
MpfrNumber& MpfrNumber::operator=(const MpfrNumber& o) {
  if (this != &o) mpfr_set(v_, o.v_, MPFR_RNDN);
  return *this;
}
MpfrNumber::~MpfrNumber() { mpfr_clear(v_); }
double MpfrNumber::Double() const { return mpfr_get_d(v_, MPFR_RNDN); }
int MpfrNumber::Sgn() const { return mpfr_sgn(v_); }

namespace {
using Binary = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t);
using Unary = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);
MpfrNumber Apply(Binary f, const MpfrNumber& a, const MpfrNumber& b) {
  MpfrNumber r;
  f(r.get(), a.get(), b.get(), MPFR_RNDN);
  return r;
}
MpfrNumber Apply(Unary f, const MpfrNumber& a) {
  MpfrNumber r;
  f(r.get(), a.get(), MPFR_RNDN);
  return r;
}
}  // namespace

MpfrNumber operator+(const MpfrNumber& a, const MpfrNumber& b) { return Apply(mpfr_add, a, b); }
MpfrNumber operator-(const MpfrNumber& a, const MpfrNumber& b) { return Apply(mpfr_sub, a, b); }
MpfrNumber operator*(const MpfrNumber& a, const MpfrNumber& b) { return Apply(mpfr_mul, a, b); }
MpfrNumber operator/(const MpfrNumber& a, const MpfrNumber& b) { return Apply(mpfr_div, a, b); }
bool operator<(const MpfrNumber& a, const MpfrNumber& b) { return mpfr_less_p(a.get(), b.get()); }
MpfrNumber Sqrt(const MpfrNumber& a) { return Apply(mpfr_sqrt, a); }
MpfrNumber Abs(const MpfrNumber& a) { return Apply(mpfr_abs, a); }
MpfrNumber Sin(const MpfrNumber& a) { return Apply(mpfr_sin, a); }
MpfrNumber Atan(const MpfrNumber& a) { return Apply(mpfr_atan, a); }
MpfrNumber Atan2(const MpfrNumber& y, const MpfrNumber& x) { return Apply(mpfr_atan2, y, x); }
MpfrNumber Pi() {
  MpfrNumber r;
  mpfr_const_pi(r.get(), MPFR_RNDN);
  return r;
}

MpfrVec ToMpfr(const robust::Vec3& v) {
  return {MpfrNumber(v.x), MpfrNumber(v.y), MpfrNumber(v.z)};
}
MpfrVec operator-(const MpfrVec& a, const MpfrVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
MpfrVec operator/(const MpfrVec& a, const MpfrNumber& s) { return {a.x / s, a.y / s, a.z / s}; }
MpfrNumber Dot(const MpfrVec& a, const MpfrVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
MpfrVec Cross(const MpfrVec& a, const MpfrVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
MpfrNumber Norm(const MpfrVec& a) { return Sqrt(Dot(a, a)); }
MpfrVec Unit(const MpfrVec& a) { return a / Norm(a); }

}  // namespace nusselt::test_support
