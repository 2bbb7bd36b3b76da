// robust/src/constructions.cc — rounded constructions (see constructions.h).
#include "nusselt/robust/constructions.h"

#include "double_double.h"

namespace nusselt::robust {
namespace {

using internal::dd::DD;

struct DDVec {
  DD x, y, z;
};

DDVec Normal(const Vec3& x, const GreatCircle& c) {
  namespace dd = internal::dd;
  if (c.is_plane()) {
    return {dd::FromDouble(c.n().x), dd::FromDouble(c.n().y), dd::FromDouble(c.n().z)};
  }
  const DD ex = dd::Diff(c.a().x, x.x), ey = dd::Diff(c.a().y, x.y), ez = dd::Diff(c.a().z, x.z);
  const DD fx = dd::Diff(c.b().x, x.x), fy = dd::Diff(c.b().y, x.y), fz = dd::Diff(c.b().z, x.z);
  return {dd::Sub(dd::Mul(ey, fz), dd::Mul(ez, fy)), dd::Sub(dd::Mul(ez, fx), dd::Mul(ex, fz)),
          dd::Sub(dd::Mul(ex, fy), dd::Mul(ey, fx))};
}

inline double Round(const DD& v) { return v.hi + v.lo; }

}  // namespace

Vec3 CircleNormal(const Vec3& x, const GreatCircle& c) {
  const DDVec n = Normal(x, c);
  return Vec3(Round(n.x), Round(n.y), Round(n.z));
}

Vec3 ImplicitDirection(const Vec3& x, const GreatCircle& c1, const GreatCircle& c2) {
  namespace dd = internal::dd;
  const DDVec a = Normal(x, c1), b = Normal(x, c2);
  return Vec3(Round(dd::Sub(dd::Mul(a.y, b.z), dd::Mul(a.z, b.y))),
              Round(dd::Sub(dd::Mul(a.z, b.x), dd::Mul(a.x, b.z))),
              Round(dd::Sub(dd::Mul(a.x, b.y), dd::Mul(a.y, b.x))));
}

}  // namespace nusselt::robust
