// hemisphere/src/boolean.cc — the set operations of boolean.h: one reused overlay per thread
// (overlay.h), built, classified and stitched for each operation.
#include "nusselt/hemisphere/boolean.h"

#include "overlay.h"

namespace nusselt::hemisphere {

using internal::Overlay;

Region Boolean(const Vec3& x, const Region& a, const Region& b, BooleanOp op) {
  if (a.empty() || b.empty()) {
    switch (op) {
      case BooleanOp::kIntersection:
        return Region{};
      case BooleanOp::kDifference:
        return a;
      case BooleanOp::kUnion:
        return a.empty() ? b : a;
    }
  }
  thread_local Overlay overlay;
  overlay.Run(x, a, b, op == BooleanOp::kDifference);
  return overlay.Select(op);
}

Region Intersection(const Vec3& x, const Region& a, const Region& b) {
  return Boolean(x, a, b, BooleanOp::kIntersection);
}
Region Difference(const Vec3& x, const Region& a, const Region& b) {
  return Boolean(x, a, b, BooleanOp::kDifference);
}
Region Union(const Vec3& x, const Region& a, const Region& b) {
  return Boolean(x, a, b, BooleanOp::kUnion);
}

}  // namespace nusselt::hemisphere
