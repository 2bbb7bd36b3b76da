// robust/src/triage.cc — triage stages (double evaluation with a rigorous error bound) and the
// naive double references.
//
// Notation: u = 2^-53 is the unit roundoff of binary64 with round-to-nearest; every basic
// operation returns fl(a op b) = (a op b)(1 + d) with |d| <= u, except that a product whose
// result is subnormal may in addition be off by an absolute eta, |eta| <= 2^-1075 (sums and
// differences of doubles are exact when their result is subnormal). This file is compiled with
// -ffp-contract=off, so every operation below is rounded exactly as written.
//
// Each bound is an honest bound on |exact - computed| (not only a sign test), so that triage
// values can be combined (ImplicitSide combines four side values). The constants carry a few u^2
// of slack for the roundings made while computing the bound itself.
#include <cmath>

#include "triage_inline.h"

namespace nusselt::robust::internal {

TriageValue OrientTriageValue(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  return triage::Orient(x, a, b, c);
}

std::optional<Sign> OrientTriage(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  return triage::Certain(triage::Orient(x, a, b, c));
}

TriageValue PlaneSideTriageValue(const Vec3& x, const Vec3& n, const Vec3& v) {
  return triage::PlaneSide(x, n, v);
}

std::optional<Sign> PlaneSideTriage(const Vec3& x, const Vec3& n, const Vec3& v) {
  return triage::Certain(triage::PlaneSide(x, n, v));
}

TriageValue ImplicitSideTriageValue(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                                    const GreatCircle& c3) {
  return triage::ImplicitSide(x, c1, c2, c3);
}

std::optional<Sign> ImplicitSideTriage(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                                       const GreatCircle& c3) {
  return triage::Certain(triage::ImplicitSide(x, c1, c2, c3));
}

std::optional<Sign> CompareAlongArcTriage(const Vec3& x, const Vec3& a, const Vec3& b,
                                          const GreatCircle& d1, const GreatCircle& d2) {
  const triage::CompareAlongArcTriage t = triage::CompareAlongArc(x, a, b, d1, d2);
  if (!t.certain) return std::nullopt;
  return t.sign;
}

double OrientNaive(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 d = a - x, e = b - x, f = c - x;
  return d.x * (e.y * f.z - e.z * f.y) + d.y * (e.z * f.x - e.x * f.z) +
         d.z * (e.x * f.y - e.y * f.x);
}

double PlaneSideNaive(const Vec3& x, const Vec3& n, const Vec3& v) {
  return n.x * (v.x - x.x) + n.y * (v.y - x.y) + n.z * (v.z - x.z);
}

namespace {
Vec3 NaiveNormal(const Vec3& x, const GreatCircle& c) {
  if (c.is_plane()) return c.n();
  const Vec3 p = c.a() - x, q = c.b() - x;
  return Vec3(p.y * q.z - p.z * q.y, p.z * q.x - p.x * q.z, p.x * q.y - p.y * q.x);
}
}  // namespace

double ImplicitSideNaive(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2,
                         const GreatCircle& c3) {
  const Vec3 n1 = NaiveNormal(x, c1), n2 = NaiveNormal(x, c2), n3 = NaiveNormal(x, c3);
  const Vec3 m(n1.y * n2.z - n1.z * n2.y, n1.z * n2.x - n1.x * n2.z, n1.x * n2.y - n1.y * n2.x);
  return m.x * n3.x + m.y * n3.y + m.z * n3.z;
}

}  // namespace nusselt::robust::internal
