// python/tests/clip_areas.cc — the C++ API's clipper areas, for the pytest comparison
// (tests/test_region.py): the same region pairs through hemisphere/boolean.h directly, with no
// Python binding in between.
//
// stdin: whitespace-separated numbers (decimal or C99 hex floats, read exactly with strtod):
//   P                                   the number of pairs, then per pair:
//   x0 x1 x2  n0 n1 n2                  the centre and the hemisphere normal
//   L  (k  p0 p1 p2 ... (k points))*L   region A: L loops of k points each (RegionFromPoints)
//   L  (k  ...)*L                       region B
// stdout, one line per pair, every area as %a (exact):
//   valid(A) valid(B) area(A) area(B) area(A & B) area(A - B) area(A | B)
// Areas are hemisphere::SolidAngle(x, r, n); operations run only on pairs with both regions valid
// (else the three are printed as nan). Malformed input: a message and exit code 1.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "nusselt/hemisphere/boolean.h"

namespace {

namespace hs = nusselt::hemisphere;
using nusselt::robust::Vec3;

bool ReadDouble(double* v) {
  char buf[128];
  if (std::scanf("%127s", buf) != 1) return false;
  char* end = nullptr;
  *v = std::strtod(buf, &end);
  return end != buf && *end == '\0';
}

bool ReadVec(Vec3* v) { return ReadDouble(&v->x) && ReadDouble(&v->y) && ReadDouble(&v->z); }

bool ReadCount(long* k) {
  double v = 0;
  if (!ReadDouble(&v) || v < 0 || v != static_cast<double>(static_cast<long>(v))) return false;
  *k = static_cast<long>(v);
  return true;
}

bool ReadRegion(hs::Region* r) {
  long loops = 0;
  if (!ReadCount(&loops)) return false;
  for (long l = 0; l < loops; ++l) {
    long k = 0;
    if (!ReadCount(&k)) return false;
    std::vector<Vec3> p(static_cast<std::size_t>(k));
    for (Vec3& v : p) {
      if (!ReadVec(&v)) return false;
    }
    r->loops.push_back(hs::LoopFromPoints(p));
  }
  return true;
}

}  // namespace

int main() {
  long pairs = 0;
  if (!ReadCount(&pairs)) {
    std::fprintf(stderr, "clip_areas: bad-input: expected the number of pairs\n");
    return 1;
  }
  for (long i = 0; i < pairs; ++i) {
    Vec3 x, n;
    hs::Region a, b;
    if (!ReadVec(&x) || !ReadVec(&n) || !ReadRegion(&a) || !ReadRegion(&b)) {
      std::fprintf(stderr, "clip_areas: bad-input: pair %ld is malformed\n", i);
      return 1;
    }
    const bool va = hs::IsValid(x, a, nullptr, &n);
    const bool vb = hs::IsValid(x, b, nullptr, &n);
    const double nan = std::strtod("nan", nullptr);
    double ai = nan, ad = nan, au = nan;
    if (va && vb) {
      ai = hs::SolidAngle(x, hs::Intersection(x, a, b), n);
      ad = hs::SolidAngle(x, hs::Difference(x, a, b), n);
      au = hs::SolidAngle(x, hs::Union(x, a, b), n);
    }
    std::printf("%d %d %a %a %a %a %a\n", va ? 1 : 0, vb ? 1 : 0,
                va ? hs::SolidAngle(x, a, n) : nan, vb ? hs::SolidAngle(x, b, n) : nan, ai, ad, au);
  }
  return 0;
}
