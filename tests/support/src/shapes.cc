// tests/support/src/shapes.cc — the builders of shapes.h.
#include "nusselt/test_support/shapes.h"

namespace nusselt::test_support {

std::vector<std::vector<Vec3>> BoxQuads(const Vec3& lo, const Vec3& hi, bool inward, int nu,
                                        int nv) {
  std::vector<std::vector<Vec3>> quads;
  const Vec3 d = hi - lo;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      Vec3 origin = lo;
      origin[axis] = side ? hi[axis] : lo[axis];
      Vec3 u(0.0), v(0.0);
      u[a1] = d[a1] / nu;
      v[a2] = d[a2] / nv;
      // u x v points along +axis: the face at lo[axis] faces +axis (into the box) as it is.
      const bool flip = (side == 0) != inward;
      for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
          const Vec3 a = origin + double(i) * u + double(j) * v;
          quads.push_back(flip ? std::vector<Vec3>{a, a + v, a + u + v, a + u}
                               : std::vector<Vec3>{a, a + u, a + u + v, a + v});
        }
      }
    }
  }
  return quads;
}

hemisphere::Region Reversed(const hemisphere::Region& r) {
  hemisphere::Region out;
  for (const hemisphere::Loop& l : r.loops) {
    hemisphere::Loop m;
    const std::size_t n = l.size();
    for (std::size_t i = 0; i < n; ++i) {
      m.vertices.push_back(l.vertices[(n - i) % n]);
      m.edges.push_back(hemisphere::Reversed(l.edges[(2 * n - i - 1) % n]));
    }
    out.loops.push_back(m);
  }
  return out;
}

}  // namespace nusselt::test_support
