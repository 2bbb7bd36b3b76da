// nusselt/test_support/shapes.h — scene and region builders shared by tests, harnesses and
// benchmarks (test-only).
#pragma once

#include <vector>

#include "nusselt/hemisphere/boolean.h"
#include "nusselt/robust/predicates.h"

namespace nusselt::test_support {

using robust::Vec3;

// The six faces of the axis-aligned box [lo, hi], each split into nu x nv equal quads (nu along
// the axis after the face's normal axis, nv along the one after that, cyclically). Every quad
// is counter-clockwise seen from the side it faces: the inside of the box when inward, else
// the outside. Faces come in the order -x, +x, -y, +y, -z, +z; corners are lo + i d / n exactly
// when d / n is.
std::vector<std::vector<Vec3>> BoxQuads(const Vec3& lo, const Vec3& hi, bool inward, int nu = 1,
                                        int nv = 1);

// The same set with every loop traversed backwards (so the region is its closure's complement
// in the sphere): vertex i of a loop of n becomes vertex (n - i) % n, and each edge is its
// reversed circle.
hemisphere::Region Reversed(const hemisphere::Region& r);

}  // namespace nusselt::test_support
